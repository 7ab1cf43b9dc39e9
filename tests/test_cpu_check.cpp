// The instruction-set check: a binary started on a CPU without an extension it was
// built for stops at once, with exit status 4 and a message naming what is missing.
#include <doctest/doctest.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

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

// The provenance's CPU: family and model numbers beside the model name (a cloud names two
// generations "AMD EPYC" alike), the first core's paragraph only, "model" not taken for "model name".
TEST_CASE("provenance: the CPU's model name with its family and model, and its vector extensions") {
  const std::string path = "build/test_cpuinfo.txt";
  std::ofstream(path) << "processor\t: 0\nvendor_id\t: AuthenticAMD\ncpu family\t: 25\nmodel\t\t: 1\n"
                         "model name\t: AMD EPYC Test\nflags\t\t: fpu sse2 fma avx2 avx512vl bmi2\n\n"
                         "processor\t: 1\ncpu family\t: 99\nmodel\t\t: 9\nmodel name\t: Other\n"
                         "flags\t\t: avx512f avx512_bf16\n\n";
  const CpuDescription cpu = describe_cpu(path);
  CHECK(cpu.model == "AMD EPYC Test (family 25, model 1)");
  CHECK(cpu.vector_extensions == "fma avx2 avx512vl");
  const CpuDescription none = describe_cpu("build/no_such_cpuinfo");
  CHECK(none.model == "unknown");
  CHECK(none.vector_extensions.rfind("none of ", 0) == 0);

#if defined(__x86_64__)
  // On this machine: the extensions named are exactly those the CPU reports having.
  __builtin_cpu_init();
  const CpuDescription here = describe_cpu();
  std::istringstream words(here.vector_extensions);
  std::vector<std::string> listed;
  for (std::string w; words >> w;) listed.push_back(w);
  const auto has = [&](const char* x) { return std::find(listed.begin(), listed.end(), x) != listed.end(); };
  CHECK(has("avx2") == (__builtin_cpu_supports("avx2") != 0));
  CHECK(has("fma") == (__builtin_cpu_supports("fma") != 0));
  CHECK(has("avx512f") == (__builtin_cpu_supports("avx512f") != 0));
  CHECK(has("avx512bw") == (__builtin_cpu_supports("avx512bw") != 0));
  CHECK(here.model.find("(family ") != std::string::npos);
  const std::string text = provenance_text(1.0, false);
  CHECK(text.find("\ncpu = " + here.model + "\n") != std::string::npos);
  CHECK(text.find("\ncpu_vector_extensions = " + here.vector_extensions + "\n") != std::string::npos);
#endif
}
