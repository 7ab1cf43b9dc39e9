// The instruction-set check: a binary started on a CPU without an extension it was
// built for stops at once, with exit status 4 and a message naming what is missing.
#include <doctest/doctest.h>

#include <cstdlib>
#include <fstream>
#include <string>

#include "cli_helpers.hpp"
#include "common/cpu_check.hpp"
#include "io/provenance.hpp"

using namespace micarl;
using namespace micarl::testing;

TEST_CASE("the features a CPU lacks, and the message that names them") {
  const CpuFeature features[] = {{"sse3", [] { return true; }}, {"avx9", [] { return false; }},
                                 {"avx2", [] { return true; }}, {"amx-zz", [] { return false; }}};
  const char* missing[4];
  REQUIRE(missing_cpu_features(features, 4, missing, 4) == 2);
  CHECK(std::string(missing[0]) == "avx9");
  CHECK(std::string(missing[1]) == "amx-zz");
  CHECK(missing_cpu_features(features, 4, missing, 1) == 1);  // no more than the room given

  char text[512];
  const std::size_t length = unsupported_cpu_message(missing, 2, features, 4, text, sizeof text);
  const std::string message(text, length);
  CHECK(message.rfind("micarl: this CPU lacks avx9 amx-zz, which this binary was built to use "
                      "(it needs sse3 avx9 avx2 amx-zz): build it on this machine (make), or for an instruction set",
                      0) == 0);
  CHECK(message.back() == '\n');
  char small[16];
  CHECK(unsupported_cpu_message(missing, 2, features, 4, small, sizeof small) == 15);  // cut short, terminated
  CHECK(std::string(small) == "micarl: this CP");
}

TEST_CASE("this build's features are those its provenance names, and this CPU has them all") {
  std::size_t count = 0;
  const CpuFeature* used = cpu_features_used(count);
  std::string isa = "x86-64";
  for (std::size_t i = 0; i < count; ++i) isa += std::string("+") + used[i].name;
  CHECK(build_isa().rfind(isa, 0) == 0);
  const char* missing[64];
  CHECK(missing_cpu_features(used, count, missing, 64) == 0);
#if defined(__x86_64__) && defined(__AVX2__)
  CHECK(isa.find("+avx2") != std::string::npos);
#endif
}

// For real: the check compiled for an extension this CPU lacks (AVX512-FP16, which no AMD CPU
// and few Intel ones have), in a program that does nothing else.
TEST_CASE("a program built for an extension this CPU lacks stops before main, exit status 4") {
#if defined(__x86_64__)
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512fp16")) {
    MESSAGE("this CPU has AVX512-FP16: nothing it lacks to test against");
    return;
  }
  const std::string dir = "build/test_cpu_check";
  REQUIRE(run_shell("mkdir -p " + dir) == 0);
  { std::ofstream(dir + "/main.cpp") << "#include <cstdio>\nint main() { std::puts(\"main ran\"); }\n"; }
  const char* cxx = std::getenv("CXX");
  const std::string compile = std::string(cxx && *cxx ? cxx : "g++") + " -std=c++17 -O2 -mavx512fp16 -Isrc -o " + dir +
                              "/probe src/common/cpu_check.cpp " + dir + "/main.cpp";
  REQUIRE(run_shell(compile) == 0);
  CHECK(run_shell(dir + "/probe >" + dir + "/out 2>" + dir + "/err") == kUnsupportedCpu);
  CHECK(read_text(dir + "/out").empty());
  const std::string err = read_text(dir + "/err");
  // It names what is missing: AVX512-FP16 at least (a CPU without AVX-512 at all lacks AVX512F and BW too).
  CHECK(err.rfind("micarl: this CPU lacks ", 0) == 0);
  CHECK(err.find("avx512fp16, which this binary was built to use (it needs ") != std::string::npos);
  CHECK(err.find(" avx512fp16): build it on this machine (make)") != std::string::npos);
#endif
}
