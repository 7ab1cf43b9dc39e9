#include "cli/replay.hpp"
#include "io/run_log.hpp"

#include <boost/program_options.hpp>
#include <cerrno>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>
#include <limits>
#include <vector>

#include "common/command_line.hpp"
#include "environment.hpp"
#include "common/input_checks.hpp"

namespace micarl {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// |a - b|, with a NaN on either side counting as infinitely far (unless both are NaN).
double deviation(double a, double b) {
  if (std::isnan(a) && std::isnan(b)) return 0;
  const double d = std::fabs(a - b);
  return std::isnan(d) ? kInfinity : d;
}

// Distance in float32 ulps: the number of representable floats between a and b.
double ulps(float a, float b) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b) ? 0 : kInfinity;
  auto ordered = [](float f) {
    std::int32_t i;
    std::memcpy(&i, &f, sizeof i);
    // Negative floats count down from -0 (= +0), so the integers are ordered like the floats.
    return i < 0 ? -static_cast<std::int64_t>(i & 0x7fffffff) : static_cast<std::int64_t>(i);
  };
  return static_cast<double>(std::llabs(ordered(a) - ordered(b)));
}

class Parser {
 public:
  Parser(const std::string& path, long line) : path_(path), line_(line) {}

  [[noreturn]] void fail(const std::string& message) const {
    throw ReplayError(path_ + ":" + std::to_string(line_) + ": " + message);
  }

  double real(const std::string& field, const char* column) const {
    const char* begin = field.c_str();
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(begin, &end);
    if (field.empty() || std::isspace(static_cast<unsigned char>(field[0])) || end != begin + field.size() || errno == ERANGE)
      fail(std::string("bad number '") + printable(field) + "' in column " + column);
    return v;
  }

  long integer(const std::string& field, const char* column) const {
    const char* begin = field.c_str();
    char* end = nullptr;
    errno = 0;
    const long v = std::strtol(begin, &end, 10);
    if (field.empty() || std::isspace(static_cast<unsigned char>(field[0])) || end != begin + field.size() || errno == ERANGE)
      fail(std::string("bad integer '") + printable(field) + "' in column " + column);
    return v;
  }

  bool flag(const std::string& field, const char* column) const {
    if (field == "0") return false;
    if (field == "1") return true;
    fail(std::string("bad flag '") + printable(field) + "' in column " + column + " (expected 0 or 1)");
  }

 private:
  const std::string& path_;
  long line_;
};

std::string expected_header(int state_size, int observation_size) {
  std::string h = "episode,t,action";
  for (int k = 0; k < state_size; ++k) h += ",s" + std::to_string(k);
  for (int k = 0; k < observation_size; ++k) h += ",o" + std::to_string(k);
  return h + ",reward,terminated,truncated";
}

}  // namespace

std::string environment_from_file_name(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
  const std::string suffix = ".csv";
  if (name.size() > suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0)
    name.resize(name.size() - suffix.size());
  return name;
}

namespace {

// One environment replaying the file in one mode, and what it found.
struct Replayer {
  std::unique_ptr<Environment> env;
  ReplayDeviations found;
  std::vector<double> state;
  std::vector<float> observation;

  void compare_observation(const std::vector<double>& reference, long line) {
    env->observe(observation.data());
    for (std::size_t k = 0; k < observation.size(); ++k) {
      const double u = ulps(observation[k], static_cast<float>(reference[k]));
      if (u > found.max_observation_ulps) found.max_observation_ulps = u, found.observation_line = line;
      found.max_observation_deviation = std::max(found.max_observation_deviation, deviation(observation[k], reference[k]));
    }
  }

  void step_and_compare(int action, const std::vector<double>& reference_state,
                        const std::vector<double>& reference_observation, double reward, bool terminated,
                        bool truncated, long line) {
    const Step step = env->step(action);
    env->get_state(state.data());
    for (std::size_t k = 0; k < state.size(); ++k) {
      if (std::memcmp(&state[k], &reference_state[k], sizeof(double)) != 0) ++found.state_values_not_identical;
      const double d = deviation(state[k], reference_state[k]);
      if (d > found.max_state_deviation) found.max_state_deviation = d, found.state_line = line;
    }
    const double dr = deviation(step.reward, reward);
    if (dr > found.max_reward_deviation) found.max_reward_deviation = dr, found.reward_line = line;
    found.terminated_mismatches += step.terminated != terminated;
    found.truncated_mismatches += step.truncated != truncated;
    if ((step.terminated != terminated || step.truncated != truncated) && found.first_flag_mismatch_line == 0)
      found.first_flag_mismatch_line = line;
    compare_observation(reference_observation, line);
  }
};

}  // namespace

ReplayReport replay_reference(const std::string& path, const std::string& env_id) {
  ReplayReport report;
  report.path = path;
  report.env_id = env_id.empty() ? environment_from_file_name(path) : env_id;

  Replayer per_step, chained;
  try {
    per_step.env = make_environment(report.env_id);
    chained.env = make_environment(report.env_id);
  } catch (const std::invalid_argument& e) {
    throw ReplayError(path + ": " + e.what());
  }
  // Read whole first: a FIFO or device is refused before it is opened for reading (no hang), and
  // the file is at most kReferenceFileLimit bytes.
  std::istringstream in;
  try {
    in.str(read_input_file(path, kReferenceFileLimit));
  } catch (const InputFileError& e) {
    if (e.error) throw ReplayError(path + ": cannot open the file (" + std::strerror(e.error) + ")");
    throw ReplayError(e.what());
  }

  const int S = per_step.env->state_size(), O = per_step.env->observation_size(), A = per_step.env->action_count();
  const std::size_t columns = 3 + S + O + 3;
  for (Replayer* r : {&per_step, &chained}) r->state.resize(S), r->observation.resize(O);
  std::vector<double> reference_state(S), previous_reference_state(S), reference_observation(O);

  std::string line;
  long number = 0;
  bool after_reset = false;  // a reset row was seen
  bool in_episode = false;   // ... and the reference's episode has not ended since
  long episode = 0, t = 0;
  bool prefix = false;     // the file ended with kReplayPrefixLine: its last episode may be cut

  while (std::getline(in, line)) {
    ++number;
    const Parser p(path, number);
    if (in.eof()) p.fail("the last line has no final newline: the file is cut short");
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (prefix) p.fail(std::string("a line after '") + kReplayPrefixLine + "', which must be the last line");
    if (line == kReplayPrefixLine && number > 1) {
      prefix = true;
      continue;
    }
    if (number == 1) {
      const std::string header = expected_header(S, O);
      if (line != header)
        p.fail("header does not match " + report.env_id + " (" + std::to_string(S) + " state, " +
               std::to_string(O) + " observation values): expected '" + header + "'");
      continue;
    }
    const std::vector<std::string> f = csv_fields(line);
    if (f.size() != columns)
      p.fail("expected " + std::to_string(columns) + " columns, found " + std::to_string(f.size()));

    const long row_episode = p.integer(f[0], "episode");
    const long row_t = p.integer(f[1], "t");
    const long action = p.integer(f[2], "action");
    for (int k = 0; k < S; ++k) reference_state[k] = p.real(f[3 + k], ("s" + std::to_string(k)).c_str());
    for (int k = 0; k < O; ++k)
      reference_observation[k] = p.real(f[3 + S + k], ("o" + std::to_string(k)).c_str());
    const double reward = p.real(f[3 + S + O], "reward");
    const bool terminated = p.flag(f[4 + S + O], "terminated");
    const bool truncated = p.flag(f[5 + S + O], "truncated");

    if (action == -1 || row_t == 0) {
      if (action != -1 || row_t != 0) p.fail("a reset row needs t = 0 and action = -1");
      // Episodes are numbered 0, 1, 2, ... in order (a reset row out of sequence is refused).
      if (row_episode != (after_reset ? episode + 1 : 0))
        p.fail("a reset row of episode " + std::to_string(row_episode) + " where episode " +
               std::to_string(after_reset ? episode + 1 : 0) + " comes next");
      for (Replayer* r : {&per_step, &chained}) {
        r->env->set_state(reference_state.data());
        r->env->set_elapsed_steps(0);
        r->compare_observation(reference_observation, number);
      }
      episode = row_episode, t = 0;
      after_reset = in_episode = true;
      ++report.episodes;
    } else {
      if (!after_reset) p.fail("step row before any reset row");
      if (!in_episode) p.fail("step row after the episode ended, without a reset row");
      if (row_episode != episode)
        p.fail("step row of episode " + std::to_string(row_episode) + " inside episode " + std::to_string(episode));
      if (row_t != t + 1) p.fail("t = " + std::to_string(row_t) + " after t = " + std::to_string(t));
      if (action < 0 || action >= A)
        p.fail("action " + std::to_string(action) + " is outside 0.." + std::to_string(A - 1));
      t = row_t;
      ++report.steps;
      report.state_values += S;

      per_step.env->set_state(previous_reference_state.data());
      per_step.env->set_elapsed_steps(static_cast<int>(t - 1));
      for (Replayer* r : {&per_step, &chained})
        r->step_and_compare(static_cast<int>(action), reference_state, reference_observation, reward, terminated,
                            truncated, number);
      if (terminated || truncated) in_episode = false;
    }
    previous_reference_state.swap(reference_state);
  }
  if (in.bad()) throw ReplayError(path + ":" + std::to_string(number) + ": read error");
  if (number == 0) throw ReplayError(path + ":1: empty file (expected the header)");
  if (report.episodes == 0) throw ReplayError(path + ":" + std::to_string(number) + ": no episode in the file");
  if (in_episode && !prefix)
    throw ReplayError(path + ":" + std::to_string(number) + ": the last episode (" + std::to_string(episode) +
                      ") stops at t = " + std::to_string(t) + ", neither terminated nor truncated: the file is cut short "
                      "(a file cut on purpose says so with a last line '" + kReplayPrefixLine + "')");
  report.per_step = per_step.found;
  report.chained = chained.found;
  return report;
}

void print_replay_report(std::ostream& out, const ReplayReport& r, ReplayMode mode) {
  char buffer[2048];
  int n = std::snprintf(buffer, sizeof buffer, "replay %s on %s: %ld episodes, %ld steps\n", r.path.c_str(),
                        r.env_id.c_str(), r.episodes, r.steps);
  const struct {
    const char* title;
    const ReplayDeviations& d;
  } parts[] = {{"per step (each step from the reference's state before it)", r.per_step},
               {"chained (state carried over from our own steps since each reset)", r.chained}};
  for (const auto& part : parts) {
    const ReplayDeviations& d = part.d;
    n += std::snprintf(
        buffer + n, sizeof buffer - n,
        "%s: %s\n"
        "  state        max |deviation| %.3g (line %ld); %ld of %ld values not bit-identical  [tolerance %g]\n"
        "  observation  max %.0f float32 ulps (line %ld), max |deviation| %.3g  [tolerance %g ulp]\n"
        "  reward       max |deviation| %.3g (line %ld)  [tolerance %g]\n"
        "  flags        %ld mismatches (terminated %ld, truncated %ld; first at line %ld)\n",
        part.title, d.exact() ? "exact" : "NOT exact", d.max_state_deviation, d.state_line,
        d.state_values_not_identical, r.state_values, kReplayStateTolerance, d.max_observation_ulps,
        d.observation_line, d.max_observation_deviation, kReplayObservationUlpTolerance, d.max_reward_deviation,
        d.reward_line, kReplayRewardTolerance, d.flag_mismatches(), d.terminated_mismatches,
        d.truncated_mismatches, d.first_flag_mismatch_line);
  }
  std::snprintf(buffer + n, sizeof buffer - n, "result (%s): %s\n",
                mode == ReplayMode::chained ? "chained" : "per step", r.exact(mode) ? "exact" : "NOT exact");
  out << buffer;
}

int replay_command(int argc, char** argv) {
  namespace po = boost::program_options;
  std::string reference, env_id;
  bool chained = false;
  po::options_description options("micarl replay: replay a Gymnasium reference trajectory file");
  options.add_options()
      ("help,h", "this list")
      ("reference", po::value(&reference)->required(), "reference CSV (tests/data/gymnasium/ID.csv)")
      ("env", po::value(&env_id), "environment id (default: the file's base name without .csv)")
      ("chained", po::bool_switch(&chained),
       "the exit status follows the chained replay (state carried over from our own steps) "
       "instead of the per-step one");
  try {
    po::variables_map vm;
    if (!parse_command_line(argc, argv, options, vm)) return 0;
  } catch (const po::error& e) {
    std::cerr << "micarl replay: " << e.what() << "\n";
    return 2;
  }
  try {
    const ReplayMode mode = chained ? ReplayMode::chained : ReplayMode::per_step;
    const ReplayReport report = replay_reference(reference, env_id);
    print_replay_report(std::cout, report, mode);
    return report.exact(mode) ? 0 : 1;
  } catch (const ReplayError& e) {
    std::cerr << "micarl replay: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace micarl
