// Where a stored result comes from: RESULT.provenance beside each results CSV.
//
// Plain "key = value" lines (an INI file without sections): the source the binary was built from
// (git commit, whether the tree had uncommitted changes, and a hash of the source files), the
// compiler and its flags, the instruction set the binary was built for, the CPU the run ran
// on, when it ran and for how long, and the exact command line. `make check-results` reads
// `isa` to decide whether a byte-for-byte comparison is expected on this machine.
#pragma once
#include <map>
#include <string>

namespace micarl {

// The command line of this process, recorded once by main().
void record_command_line(int argc, char** argv);

// The instruction-set level this binary was compiled for ("x86-64+avx2+fma+avx512f+...", from
// the compiler's predefined macros): two binaries with the same level and source compute the
// same bytes.
std::string build_isa();

// The build's part of it: source commit and hash, compiler, flags, -march, instruction set
// (`micarl build-info` prints it).
std::string build_info_text();

// The CPU a run ran on, from CPUINFO (/proc/cpuinfo): `model` is the first core's model name with
// its family and model numbers ("AMD EPYC (family 26, model 2)"), `vector_extensions` those of
// fma, avx2, avx512f, avx512bw, avx512vl, avx512_bf16 it lists, in that order. A file that does
// not exist or lacks the lines gives "unknown" and none.
struct CpuDescription {
  std::string model;
  std::string vector_extensions;
};
CpuDescription describe_cpu(const std::string& cpuinfo_path = "/proc/cpuinfo");

// The provenance text of a run that took `wall_seconds` (resumed: it went on from a checkpoint).
std::string provenance_text(double wall_seconds, bool resumed);

// RESULT.csv -> RESULT.provenance (any other name: NAME.provenance).
std::string provenance_path(const std::string& results_path);

// A provenance file read back: its `key = value` lines (spaces around both trimmed; blank lines
// and `#` comments skipped). Empty when the file does not exist; a line without "=" throws
// std::invalid_argument("FILE:LINE: ...").
std::map<std::string, std::string> read_provenance(const std::string& path);
// A settings file read back (configs/*.ini, the registry configs/experiments.mk): the same lines,
// and a comment after a value ("fan-in = 50  # one block") cut off, as the trainer's INI parser
// and make cut it.
std::map<std::string, std::string> read_settings(const std::string& path);

}  // namespace micarl
