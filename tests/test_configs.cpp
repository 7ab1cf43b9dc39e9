// Every experiment file in configs/ is accepted by the trainer (a tiny run of each, so that a
// misspelt key or a bad value in a configuration fails here, not hours into `make reproduce`).
#include <doctest/doctest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "micarl/bf16.hpp"

namespace fs = std::filesystem;

TEST_CASE("every configuration in configs/ runs (shortened)") {
  int checked = 0;
  for (const auto& entry : fs::directory_iterator("configs")) {
    if (entry.path().extension() != ".ini") continue;
    const std::string name = entry.path().filename().string();
    std::string shorten;
    if (name.rfind("micarl-", 0) == 0)
      shorten = "--iterations 1 --samples 128 --epochs 1";
    else if (name.rfind("dqn-", 0) == 0 || name.rfind("a2c-", 0) == 0)
      shorten = "--steps 6000 --row-steps 6000 --learning-starts 100 --eval-interval 6000";
    else if (name == "sweep.ini")
      shorten = "--env CartPole-v1 --n 2 --eta 1 --epochs 1 --iterations 1 --samples 128";
    else
      FAIL("configs/" << name << " is not a known kind of configuration");
    if (name.rfind("a2c-", 0) == 0) shorten = "--steps 6000 --row-steps 6000 --eval-interval 6000";
    // A binary built for a CPU without AVX512_BF16 refuses --precision bf16 (exit 2, a clear
    // message): the bf16 configurations run only where they can.
    if (name.find("-bf16.ini") != std::string::npos && !micarl::kBf16Kernels) continue;
    const std::string command = "build/micarl train --quiet --eval-episodes 1 --config configs/" + name + " " + shorten +
                                " --out build/test_config_run.csv > build/test_config_run.log 2>&1";
    INFO(command);
    CHECK(std::system(command.c_str()) == 0);
    ++checked;
  }
  CHECK(checked >= 21);
  fs::remove("build/test_config_run.csv");
}
