// The fault probe, in process: checkpoints that cannot lie (a SHA-256 over the payload, lengths bounded
// before allocating, saved rows parsed back), inputs read without hanging and in bounded memory,
// and the output checks. The command-line probe itself is tests/faults/run (make test-faults).
#include <doctest/doctest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include "cli_helpers.hpp"
#include "common/input_checks.hpp"
#include "io/checkpoint.hpp"
#include "io/run_log.hpp"
#include "io/sha256.hpp"

namespace fs = std::filesystem;
using namespace micarl::testing;

namespace {

const std::string kDir = "build/test_faults";

void fresh_dir() {
  fs::remove_all(kDir);
  fs::create_directories(kDir);
}

void write_bytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

// The message of the CheckpointError that `f` throws ("" if none).
template <class F>
std::string checkpoint_error(F&& f) {
  try {
    f();
  } catch (const micarl::CheckpointError& e) {
    return e.what();
  }
  return "";
}

// A payload as RunCheckpoint::save writes it: the two tags, `state`, the end marker.
std::string payload(const std::string& settings, const micarl::CheckpointWriter& state) {
  micarl::CheckpointWriter tags;
  tags.put_string(micarl::RunCheckpoint::binary_id());
  tags.put_string(settings);
  return tags.bytes() + state.bytes() + "end of checkpoint\n";
}

// A RunLog's saved part: rows text, row count, seconds.
micarl::CheckpointWriter saved_log(const std::string& rows, std::int64_t count, double seconds) {
  micarl::CheckpointWriter w;
  w.put_string(rows);
  w.put_value<std::int64_t>(count);
  w.put_value(seconds);
  return w;
}

// Loads a checkpoint of `bytes` for result kDir/run.csv and resumes a RunLog (no file) from it.
std::string resume_error(const std::string& bytes, long total_rows = 10) {
  write_bytes(kDir + "/run.csv.checkpoint", bytes);
  return checkpoint_error([&] {
    const micarl::RunCheckpoint checkpoint(kDir + "/run.csv", "seed=1\n");
    auto in = checkpoint.load();
    REQUIRE(in);
    micarl::RunLog log("", "test", total_rows, /*quiet=*/true);
    log.resume(*in);
    in->expect_end();
  });
}

const std::string kRow1 = "1,100,9.5,nan,0.25,0.5,0.01,3,0.100,12.5\n";
const std::string kRow2 = "2,200,10.5,nan,0.125,0.5,0.01,6,0.200,13.5\n";

}  // namespace

TEST_CASE("sha256 gives the FIPS 180-4 digests") {
  CHECK(micarl::sha256_hex("") == "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  CHECK(micarl::sha256_hex("abc") == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  CHECK(micarl::sha256_hex(std::string(56, 'a')) == "b35439a4ac6f0948b6d6f9e3c6af0f5f590ce20f1bde7090ef7970686ec6738a");
  CHECK(micarl::sha256_hex(std::string(1000000, 'a')) ==
        "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST_CASE("every byte and every bit of a checkpoint flipped, one at a time: each flip is refused as damaged before it is read") {
  fresh_dir();
  const std::string result = kDir + "/run.csv";
  micarl::CheckpointWriter state = saved_log(kRow1 + kRow2, 2, 0.25);
  state.put_vector(std::vector<double>{1.5, 2.5, 3.5});
  const Eigen::MatrixXf m = Eigen::MatrixXf::Constant(3, 2, 0.5f);
  state.put_matrix(m);
  const micarl::RunCheckpoint checkpoint(result, "seed=1\n");
  checkpoint.save(state);
  const std::string saved = read_text(result + ".checkpoint");
  REQUIRE(saved.size() > 100);
  REQUIRE(checkpoint_error([&] { REQUIRE(checkpoint.load()); }) == "");  // as saved: loads
  // Every byte inverted, then every single bit flipped (the probe's flips were of one bit).
  int refused = 0, flips = 0;
  for (int mask : {0xFF, 0x01, 0x02, 0x04, 0x08, 0x10, 0x20, 0x40, 0x80})
    for (std::size_t i = 0; i < saved.size(); ++i) {
      std::string damaged = saved;
      damaged[i] = static_cast<char>(damaged[i] ^ mask);
      write_bytes(result + ".checkpoint", damaged);
      const std::string message = checkpoint_error([&] { checkpoint.load(); });
      if (message.find("checkpoint " + result + ".checkpoint is damaged") != std::string::npos &&
          message.find("remove it to start the run over") != std::string::npos)
        ++refused;
      else
        FAIL_CHECK("byte " << i << " ^ " << mask << ": " << message);
      ++flips;
    }
  CHECK(refused == flips);
  CHECK(flips == 9 * static_cast<int>(saved.size()));
  fs::remove_all(kDir);
}

TEST_CASE("a forged checkpoint (its checksum recomputed) is bounded and its rows parsed back") {
  fresh_dir();
  const auto forged = [](const micarl::CheckpointWriter& state) {
    return micarl::RunCheckpoint::file_bytes(payload("seed=1\n", state));
  };
  CHECK(resume_error(forged(saved_log(kRow1 + kRow2, 2, 0.25))) == "");

  // A vector length of 3e8 in a 5 KB file: refused before anything is allocated.
  {
    micarl::CheckpointWriter w = saved_log(kRow1, 1, 0.25);
    w.put_value<std::uint64_t>(300'000'000);
    w.put_string(std::string(5000, 'x'));
    write_bytes(kDir + "/run.csv.checkpoint", forged(w));
    const std::string message = checkpoint_error([&] {
      auto in = micarl::RunCheckpoint(kDir + "/run.csv", "seed=1\n").load();
      micarl::RunLog log("", "test", 10, true);
      log.resume(*in);
      in->get_vector<double>();
    });
    CHECK(message.find("is damaged (a vector longer than the rest of the file)") != std::string::npos);
  }
  // A matrix whose rows * columns overflow, or exceed the file.
  for (const auto& [rows, cols] : {std::pair<std::int64_t, std::int64_t>{1LL << 40, 1LL << 40}, {100000, 100000}}) {
    micarl::CheckpointWriter w;
    w.put_value(rows);
    w.put_value(cols);
    write_bytes(kDir + "/run.csv.checkpoint", forged(w));
    const std::string message = checkpoint_error([&] {
      auto in = micarl::RunCheckpoint(kDir + "/run.csv", "seed=1\n").load();
      Eigen::MatrixXf m;
      in->get_matrix(m);
    });
    CHECK(message.find("is damaged (a matrix larger than the rest of the file)") != std::string::npos);
  }
  // Saved rows edited: each refused before it reaches a result.
  const std::string damaged = "is damaged (";
  CHECK(resume_error(forged(saved_log(kRow1, 1, 1e300))).find(damaged) != std::string::npos);  // seconds 1e300
  CHECK(resume_error(forged(saved_log(kRow1, 1, std::nan("")))).find(damaged) != std::string::npos);
  CHECK(resume_error(forged(saved_log(kRow1, 1, -1))).find(damaged) != std::string::npos);
  CHECK(resume_error(forged(saved_log("1,100,9.5,nan,0.25,0.5,0.01,3,1e300,12.5\n", 1, 0.25))).find(damaged) !=
        std::string::npos);
  CHECK(resume_error(forged(saved_log("1,100,9.5,nan,0.25,0.5,0.01,3,nan,12.5\n", 1, 0.25))).find(damaged) !=
        std::string::npos);
  CHECK(resume_error(forged(saved_log("1,100,97.20,nan,0.25,0.5,0.01,3,0.100,12.5\n", 1, 0.25))).find(damaged) !=
        std::string::npos);  // not as the trainer writes numbers
  CHECK(resume_error(forged(saved_log("1,100, 9.5,nan,0.25,0.5,0.01,3,0.100,12.5\n", 1, 0.25))).find(damaged) !=
        std::string::npos);
  CHECK(resume_error(forged(saved_log("1,100,inf,nan,0.25,0.5,0.01,3,0.100,12.5\n", 1, 0.25))).find(damaged) !=
        std::string::npos);
  CHECK(resume_error(forged(saved_log("1,100,9.5,nan,nan,0.5,0.01,3,0.100,12.5\n", 1, 0.25))).find(damaged) !=
        std::string::npos);  // a nan loss is a divergence, never saved
  CHECK(resume_error(forged(saved_log(kRow2 + kRow1, 2, 0.25))).find("iteration is not 1") != std::string::npos);
  CHECK(resume_error(forged(saved_log("1,4294969296,9.5,nan,0.25,0.5,0.01,3,0.100,12.5\n" + kRow2, 2, 0.25)))
            .find("steps do not increase") != std::string::npos);
  CHECK(resume_error(forged(saved_log(kRow1 + kRow2, 3, 0.25))).find("2 saved rows, the checkpoint states 3") !=
        std::string::npos);
  CHECK(resume_error(forged(saved_log(kRow1 + kRow2, 2, 0.25)), 1).find("a row count out of range") != std::string::npos);
  CHECK(resume_error(forged(saved_log(kRow1 + "2,200,10.5", 2, 0.25))).find("without its newline") != std::string::npos);
  CHECK(resume_error(forged(saved_log("1,100,9.5,nan,0.25,0.5,0.01,3,0.100\n", 1, 0.25))).find("fields") !=
        std::string::npos);
  fs::remove_all(kDir);
}

TEST_CASE("inputs are read whole without hanging and within a limit") {
  fresh_dir();
  const std::string fifo = kDir + "/fifo";
  REQUIRE(::mkfifo(fifo.c_str(), 0644) == 0);
  CHECK_THROWS_WITH_AS(micarl::read_input_file(fifo, 100), doctest::Contains("is a FIFO (named pipe)"),
                       micarl::InputFileError);
  CHECK_THROWS_WITH_AS(micarl::read_input_file("/dev/zero", 100), doctest::Contains("is a character device"),
                       micarl::InputFileError);
  CHECK_THROWS_WITH_AS(micarl::read_input_file(kDir, 100), doctest::Contains("is a directory"), micarl::InputFileError);
  write_bytes(kDir + "/f", std::string(101, 'x'));
  CHECK_THROWS_WITH_AS(micarl::read_input_file(kDir + "/f", 100), doctest::Contains("larger than the 100 bytes"),
                       micarl::InputFileError);
  CHECK(micarl::read_input_file(kDir + "/f", 101) == std::string(101, 'x'));
  try {
    micarl::read_input_file(kDir + "/missing", 100);
    CHECK(false);
  } catch (const micarl::InputFileError& e) {
    CHECK(e.error == ENOENT);
  }
  fs::remove_all(kDir);
}

TEST_CASE("outputs: never an input, another output, a link, the binary or a stored run read") {
  fresh_dir();
  fs::create_directories(kDir + "/R/runs/c");
  write_bytes(kDir + "/R/runs/c/seed1.csv", "x\n");
  write_bytes(kDir + "/in.ini", "algo = micarl\n");
  fs::create_hard_link(kDir + "/in.ini", kDir + "/hard.csv");
  fs::create_symlink("elsewhere.csv", kDir + "/link.csv");
  using micarl::check_outputs;
  using micarl::ConfigError;
  CHECK_THROWS_WITH_AS(check_outputs({{"--out", kDir + "/hard.csv"}}, {kDir + "/in.ini"}),
                       doctest::Contains("is the input"), ConfigError);
  CHECK_THROWS_WITH_AS(check_outputs({{"--out", kDir + "/link.csv"}}, {}), doctest::Contains("is a symbolic link"),
                       ConfigError);
  CHECK_THROWS_WITH_AS(check_outputs({{"--out", kDir + "/a.md"}, {"--latex", "./" + kDir + "/../test_faults/a.md"}}, {}),
                       doctest::Contains("is also the output --out"), ConfigError);
  CHECK_THROWS_WITH_AS(check_outputs({{"--final", kDir + "/R/runs/c/seed1.csv"}}, {}, {kDir + "/R/runs"}),
                       doctest::Contains("which this command reads"), ConfigError);
  CHECK_THROWS_WITH_AS(check_outputs({{"--final", kDir + "/R/runs/c/new.csv"}}, {}, {kDir + "/R/runs"}),
                       doctest::Contains("which this command reads"), ConfigError);
  write_bytes(kDir + "/x.csv.lock", "");
  CHECK_THROWS_WITH_AS(check_outputs({{"--out", kDir + "/x.csv"}}, {kDir + "/x.csv.lock"}), doctest::Contains("(its lock file)"),
                       ConfigError);
  CHECK_THROWS_WITH_AS(check_outputs({{"--out", "/dev/stdout"}}, {}), doctest::Contains("is a symbolic link"), ConfigError);
  CHECK_THROWS_WITH_AS(check_outputs({{"--out", "/proc/self/x.csv"}}, {}), doctest::Contains("special file system"),
                       ConfigError);
  CHECK_THROWS_WITH_AS(check_outputs({{"--out", kDir + "/" + std::string(250, 'a')}}, {}), doctest::Contains("too long"),
                       ConfigError);
  CHECK_NOTHROW(check_outputs({{"--out", kDir + "/R/final.csv"}, {"--seeds-out", kDir + "/R/seeds.csv"}}, {}, {kDir + "/R/runs"}));
  CHECK_THROWS_WITH_AS(micarl::check_distinct_inputs("summarize", {kDir + "/in.ini", "./" + kDir + "/hard.csv"}),
                       doctest::Contains("are the same file"), ConfigError);
  fs::remove_all(kDir);
}
