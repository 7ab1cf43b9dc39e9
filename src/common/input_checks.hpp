// Checks of a command's inputs made before any work an output path that cannot be
// written or would destroy an input, a seed that is not a non-negative integer, a real value that
// float arithmetic cannot hold, a run bigger than the machine's memory. Each failure throws
// ConfigError with one line naming the option and the value: the command exits 2.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "common/algorithms.hpp"

namespace micarl {

// `option` (e.g. "--out") names `path`, an output: refused when it is a directory, when it is
// the same file as one of `inputs` (compared by device and inode: "a.csv" and "./a.csv" alias),
// or when its directory does not exist or is not writable.
void check_output_path(const std::string& option, const std::string& path, const std::vector<std::string>& inputs);

// --seed: decimal digits only (no sign, no exponent), at most 2^64 - 1. "-1" is refused instead
// of wrapping around to 18446744073709551615.
std::uint64_t parse_seed(const std::string& text);

// Every real-valued option in `vm` is finite and representable as a float (the networks compute
// in float): |x| <= FLT_MAX, and a non-zero x is not below FLT_MIN in magnitude (it would round
// to zero or lose its precision).
void check_real_options(const po::variables_map& vm);

// MemTotal of /proc/meminfo in bytes (0 when it cannot be read).
double machine_memory_bytes();

// Printable form of bytes read from a file: "\r", "\t", control and non-ASCII bytes as \xNN, so
// that an error message stays one readable line. Applying it twice changes nothing more.
std::string printable(const std::string& bytes);

}  // namespace micarl
