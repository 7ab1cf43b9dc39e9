// Replays of Gymnasium's own trajectories (tests/data/gymnasium) through replay_reference, the
// function `micarl replay` uses; tampered and malformed files; the command's exit statuses.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "cli/replay.hpp"

using namespace micarl;

namespace {

namespace fs = std::filesystem;

// The repository's root, found from this file's path (tests/test_replay.cpp, as make compiles it).
fs::path repository() {
  const fs::path root = fs::path(__FILE__).parent_path().parent_path();
  return root.empty() ? fs::path(".") : root;
}

std::string reference(const std::string& id) {
  return (repository() / "tests" / "data" / "gymnasium" / (id + ".csv")).string();
}

std::vector<std::string> lines_of(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// A scratch file under build/ with the given name and lines; with more than the header, it
// declares itself a prefix (its last episode is usually cut).
std::string scratch(const std::string& name, const std::vector<std::string>& lines, bool prefix = true) {
  const fs::path dir = repository() / "build" / "test_replay_tmp";
  fs::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream out(path);
  for (const auto& line : lines) out << line << "\n";
  if (prefix && lines.size() > 1) out << kReplayPrefixLine << "\n";
  return path;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream in(line);
  for (std::string f; std::getline(in, f, ',');) fields.push_back(f);
  return fields;
}

std::string join(const std::vector<std::string>& fields) {
  std::string line;
  for (std::size_t k = 0; k < fields.size(); ++k) line += (k ? "," : "") + fields[k];
  return line;
}

std::string with_field(const std::string& line, int column, const std::string& value) {
  auto f = split(line);
  f.at(column) = value;
  return join(f);
}

// The message of the ReplayError that replaying `path` throws ("" if none).
std::string replay_error(const std::string& path, const std::string& env_id = "") {
  try {
    replay_reference(path, env_id);
  } catch (const ReplayError& e) {
    return e.what();
  }
  return "";
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// Runs `micarl replay ARGS...`, capturing what it prints.
int run_command(std::vector<std::string> args, std::string* out = nullptr, std::string* err = nullptr) {
  args.insert(args.begin(), "replay");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  std::ostringstream captured_out, captured_err;
  auto* old_out = std::cout.rdbuf(captured_out.rdbuf());
  auto* old_err = std::cerr.rdbuf(captured_err.rdbuf());
  const int status = replay_command(static_cast<int>(argv.size()), argv.data());
  std::cout.rdbuf(old_out);
  std::cerr.rdbuf(old_err);
  if (out) *out = captured_out.str();
  if (err) *err = captured_err.str();
  return status;
}

const char* const kIds[] = {"CartPole-v1", "Acrobot-v1", "Pendulum-v1", "MountainCar-v0"};

}  // namespace

TEST_SUITE("replay") {

TEST_CASE("every Gymnasium reference file replays exactly, step by step") {
  for (const char* id : kIds) {
    CAPTURE(id);
    const auto lines = lines_of(reference(id));
    REQUIRE(lines.size() > 100);
    long resets = 0, terminated = 0, truncated = 0;
    for (std::size_t n = 1; n < lines.size(); ++n) {
      const auto f = split(lines[n]);
      resets += f[2] == "-1";
      terminated += f[f.size() - 2] == "1";
      truncated += f.back() == "1";
    }
    const ReplayReport r = replay_reference(reference(id));
    CHECK(r.env_id == id);
    CHECK(r.episodes == resets);
    CHECK(r.steps == static_cast<long>(lines.size()) - 1 - resets);
    CHECK(r.per_step.max_state_deviation <= kReplayStateTolerance);
    CHECK(r.per_step.max_observation_ulps <= kReplayObservationUlpTolerance);
    CHECK(r.per_step.max_reward_deviation <= kReplayRewardTolerance);
    CHECK(r.per_step.flag_mismatches() == 0);
    CHECK(r.exact(ReplayMode::per_step));
    // The files exercise both ways an episode ends (Pendulum never terminates).
    CHECK(truncated > 0);
    if (std::string(id) != "Pendulum-v1") CHECK(terminated > 0);
  }
}

TEST_CASE("per step, most state values are bit-identical to Gymnasium's") {
  // Tolerances hide a changed order of operations; the number of values whose bits differ does
  // not. Today's differences all come from NumPy's np.cos/np.sin, which are 1-2 ulps away from
  // glibc's at times: CartPole 1451, Acrobot 3428, Pendulum 280 differing values, MountainCar
  // (math.cos, no NumPy trig) none. The bounds allow 0.2% more of the values: regrouping one
  // product in CartPole's xacc already adds 29 (0.23%) and fails. (With a C library other than
  // glibc 2.36 the counts may move and the bounds need a look.)
  const struct {
    const char* id;
    long today;
  } counts[] = {{"CartPole-v1", 1451}, {"Acrobot-v1", 3428}, {"Pendulum-v1", 280}, {"MountainCar-v0", 0}};
  for (const auto& c : counts) {
    CAPTURE(c.id);
    const ReplayReport r = replay_reference(reference(c.id));
    const long bound = c.today + (c.today == 0 ? 0 : r.state_values / 500);
    MESSAGE(c.id << ": " << r.per_step.state_values_not_identical << " of " << r.state_values
                 << " state values not bit-identical per step (bound " << bound << ")");
    CHECK(r.per_step.state_values_not_identical <= bound);
  }
}

TEST_CASE("MountainCar and Pendulum also replay exactly chained; MountainCar bit for bit") {
  const ReplayReport car = replay_reference(reference("MountainCar-v0"));
  CHECK(car.exact(ReplayMode::chained));
  CHECK(car.per_step.state_values_not_identical == 0);
  CHECK(car.chained.state_values_not_identical == 0);
  CHECK(car.chained.max_observation_ulps == 0);
  const ReplayReport pendulum = replay_reference(reference("Pendulum-v1"));
  CHECK(pendulum.exact(ReplayMode::chained));
  CHECK(pendulum.per_step.max_reward_deviation == 0);  // the reward's pow(x, 2) matches exactly
}

TEST_CASE("a tampered reference is caught, at the right line") {
  const auto lines = lines_of(reference("CartPole-v1"));
  std::vector<std::string> head(lines.begin(), lines.begin() + 40);
  REQUIRE(split(head[1])[2] == "-1");  // line 2 is a reset row, line 3 its first step

  SUBCASE("state") {
    const double s = std::stod(split(head[10])[4]);
    head[10] = with_field(head[10], 4, std::to_string(s + 1e-6));
    const ReplayReport r = replay_reference(scratch("CartPole-v1.csv", head));
    CHECK_FALSE(r.exact());
    CHECK(r.per_step.max_state_deviation == doctest::Approx(1e-6).epsilon(0.01));
    CHECK(r.per_step.state_line == 11);
  }
  SUBCASE("observation, by two float32 ulps") {
    float o = std::stof(split(head[5])[7]);
    o = std::nextafter(std::nextafter(o, 10.0f), 10.0f);
    std::ostringstream text;
    text.precision(9);
    text << o;
    head[5] = with_field(head[5], 7, text.str());
    const ReplayReport r = replay_reference(scratch("CartPole-v1.csv", head));
    CHECK_FALSE(r.exact());
    CHECK(r.per_step.max_observation_ulps == 2);
    CHECK(r.per_step.observation_line == 6);
  }
  SUBCASE("reward") {
    head[7] = with_field(head[7], 11, "0.5");
    const ReplayReport r = replay_reference(scratch("CartPole-v1.csv", head));
    CHECK_FALSE(r.exact());
    CHECK(r.per_step.max_reward_deviation == 0.5);
    CHECK(r.per_step.reward_line == 8);
  }
  SUBCASE("terminated flag") {
    head[4] = with_field(head[4], 12, "1");
    head.resize(5);  // the episode ends there in the file
    const ReplayReport r = replay_reference(scratch("CartPole-v1.csv", head));
    CHECK_FALSE(r.exact());
    CHECK(r.per_step.terminated_mismatches == 1);
    CHECK(r.per_step.first_flag_mismatch_line == 5);
  }
  SUBCASE("the wrong environment's dynamics") {
    // A MountainCar file replayed with --env MountainCar-v0 is exact; the same numbers under a
    // file name that is not its own environment are refused by the header check instead.
    CHECK(replay_reference(reference("MountainCar-v0"), "MountainCar-v0").exact());
    CHECK(contains(replay_error(reference("MountainCar-v0"), "Pendulum-v1"), ":1: header does not match"));
  }
}

TEST_CASE("malformed files give FILE:LINE: message") {
  const auto lines = lines_of(reference("Pendulum-v1"));
  std::vector<std::string> head(lines.begin(), lines.begin() + 6);

  SUBCASE("bad number") {
    auto bad = head;
    bad[3] = with_field(bad[3], 4, "0.5x");
    const std::string path = scratch("Pendulum-v1.csv", bad);
    const std::string e = replay_error(path);
    CHECK(contains(e, path + ":4: bad number '0.5x' in column s1"));
  }
  SUBCASE("empty number") {
    auto bad = head;
    bad[2] = with_field(bad[2], 8, "");
    const std::string path = scratch("Pendulum-v1.csv", bad);
    CHECK(contains(replay_error(path), path + ":3: bad number '' in column reward"));
  }
  SUBCASE("wrong column count") {
    auto bad = head;
    bad[4] += ",7";
    const std::string path = scratch("Pendulum-v1.csv", bad);
    CHECK(contains(replay_error(path), path + ":5: expected 11 columns, found 12"));
  }
  SUBCASE("header not matching the environment") {
    auto bad = head;
    bad[0] = "episode,t,action,s0,s1,s2,o0,o1,o2,reward,terminated,truncated";
    const std::string path = scratch("Pendulum-v1.csv", bad);
    CHECK(contains(replay_error(path), path + ":1: header does not match Pendulum-v1"));
  }
  SUBCASE("unknown environment") {
    const std::string path = scratch("Pong-v5.csv", head);
    const std::string e = replay_error(path);
    CHECK(contains(e, path + ": unknown environment 'Pong-v5'"));
    CHECK(contains(replay_error(reference("Pendulum-v1"), "Pong-v5"), "unknown environment 'Pong-v5'"));
  }
  SUBCASE("missing file") {
    const std::string path = (repository() / "build" / "test_replay_tmp" / "CartPole-v1-missing.csv").string();
    CHECK(contains(replay_error(path, "CartPole-v1"), path + ": cannot open the file"));
  }
  SUBCASE("a step row before any reset") {
    std::vector<std::string> bad = {head[0], head[2], head[3]};
    const std::string path = scratch("Pendulum-v1.csv", bad);
    CHECK(contains(replay_error(path), path + ":2: step row before any reset row"));
  }
  SUBCASE("an action outside the environment's range") {
    auto bad = head;
    bad[3] = with_field(bad[3], 2, "3");
    const std::string path = scratch("Pendulum-v1.csv", bad);
    CHECK(contains(replay_error(path), path + ":4: action 3 is outside 0..2"));
  }
  SUBCASE("a gap in t") {
    auto bad = head;
    bad.erase(bad.begin() + 3);
    const std::string path = scratch("Pendulum-v1.csv", bad);
    CHECK(contains(replay_error(path), path + ":4: t = 3 after t = 1"));
  }
  SUBCASE("a flag that is not 0 or 1") {
    auto bad = head;
    bad[2] = with_field(bad[2], 10, "2");
    const std::string path = scratch("Pendulum-v1.csv", bad);
    CHECK(contains(replay_error(path), path + ":3: bad flag '2' in column truncated"));
  }
  SUBCASE("a file cut at a line boundary inside an episode, unless it says it is a prefix") {
    const std::string path = scratch("Pendulum-v1.csv", head, /*prefix=*/false);
    CHECK(contains(replay_error(path), path + ":6: the last episode (0) stops at t = 4, neither terminated nor truncated"));
    CHECK(replay_reference(scratch("Pendulum-v1.csv", head)).exact());  // with the "# prefix" line
  }
  SUBCASE("a file cut inside its last line") {
    const std::string path = scratch("Pendulum-v1.csv", {}, false);
    std::ofstream(path) << head[0] << "\n" << head[1] << "\n" << head[2].substr(0, 20);
    CHECK(contains(replay_error(path), path + ":3: the last line has no final newline"));
  }
  SUBCASE("unprintable bytes are escaped in messages") {
    auto bad = head;
    bad[3] = with_field(bad[3], 4, "0.5\x01");
    const std::string path = scratch("Pendulum-v1.csv", bad);
    CHECK(contains(replay_error(path), path + ":4: bad number '0.5\\x01' in column s1"));
  }
  SUBCASE("empty file and header only") {
    std::string path = scratch("Pendulum-v1.csv", {});
    CHECK(contains(replay_error(path), path + ":1: empty file"));
    path = scratch("Pendulum-v1.csv", {head[0]});
    CHECK(contains(replay_error(path), path + ":1: no episode in the file"));
  }
}

TEST_CASE("environment_from_file_name takes the base name without .csv") {
  CHECK(environment_from_file_name("tests/data/gymnasium/Acrobot-v1.csv") == "Acrobot-v1");
  CHECK(environment_from_file_name("MountainCar-v0.csv") == "MountainCar-v0");
  CHECK(environment_from_file_name("/x/y/CartPole-v1") == "CartPole-v1");
}

TEST_CASE("micarl replay: exit 0 when exact, 1 when not, 2 for bad input, one-line errors") {
  std::string out, err;
  CHECK(run_command({"--reference", reference("MountainCar-v0")}, &out, &err) == 0);
  CHECK(contains(out, "1932 steps"));
  CHECK(contains(out, "result (per step): exact"));
  CHECK(err.empty());
  CHECK(run_command({"--reference", reference("MountainCar-v0"), "--chained"}) == 0);
  CHECK(run_command({"--reference", reference("Pendulum-v1"), "--env", "Pendulum-v1"}) == 0);

  auto lines = lines_of(reference("CartPole-v1"));
  lines.resize(30);
  lines[12] = with_field(lines[12], 3, "0.25");
  CHECK(run_command({"--reference", scratch("CartPole-v1.csv", lines)}, &out) == 1);
  CHECK(contains(out, "NOT exact"));

  const std::string missing = (repository() / "build" / "test_replay_tmp" / "Acrobot-v1-none.csv").string();
  CHECK(run_command({"--reference", missing, "--env", "Acrobot-v1"}, &out, &err) == 2);
  CHECK(contains(err, missing + ": cannot open the file"));
  CHECK(std::count(err.begin(), err.end(), '\n') == 1);

  CHECK(run_command({}, &out, &err) == 2);  // --reference is required
  CHECK(contains(err, "reference"));
  CHECK(run_command({"--reference", reference("CartPole-v1"), "--bogus"}, &out, &err) == 2);
  CHECK(run_command({"--help"}, &out) == 0);
  CHECK(contains(out, "--chained"));
}

}  // TEST_SUITE
