// Does this CPU have the instruction set the binary was compiled for? A binary built with
// -march=native (the default) or ARCH=... on one machine may be started on a cluster node that
// lacks some extension; it would then die of SIGILL somewhere in a run. The check runs before
// anything else (before main and every static initializer, which are compiled for that
// instruction set too) and stops the program with a message naming what is missing.
#pragma once
#include <cstddef>

namespace micarl {

// Exit status of a program started on a CPU without the binary's instruction set.
constexpr int kUnsupportedCpu = 4;

// An instruction-set extension by its name in GCC's __builtin_cpu_supports ("avx2", "avx512f"),
// with a test of this CPU for it.
struct CpuFeature {
  const char* name;
  bool (*present)();
};

// The extensions this build may use (the compiler's predefined macros: __AVX2__, __AVX512F__, ...),
// as many as `count`.
const CpuFeature* cpu_features_used(std::size_t& count);

// Writes into `missing` (room for `capacity`) the names of the features that this CPU lacks, among
// `count` of them; returns how many. Plain C underneath: it runs before the C++ runtime is set up.
std::size_t missing_cpu_features(const CpuFeature* features, std::size_t count, const char** missing,
                                 std::size_t capacity);

// The message for a CPU that lacks `missing` (needs: `features`), one line ending in a newline,
// into `out` (at most `size` bytes, cut short if longer); returns its length.
std::size_t unsupported_cpu_message(const char* const* missing, std::size_t missing_count, const CpuFeature* features,
                                    std::size_t count, char* out, std::size_t size);

}  // namespace micarl
