// `micarl replay`: replays Gymnasium reference trajectories and reports the largest deviations.
//
// A reference file (tests/data/gymnasium/README.md) holds, per episode, a reset row (t = 0,
// action = -1, the internal state the reset drew) and one row per step. The replay sets the
// environment's state from each reset row, applies each step row's action and compares the
// state after the step, the observation, the reward and both flags with the row.
#pragma once
#include <iosfwd>
#include <stdexcept>
#include <string>

namespace micarl {

// A reference file that is cut on purpose (a test, an excerpt) ends with this line: its last
// episode may then stop before it terminates or is truncated. Without it, such a file is refused
// as cut short, like a file whose last line has no final newline.
constexpr const char* kReplayPrefixLine = "# prefix";

// A malformed or unreadable reference: "FILE:LINE: message" (or "FILE: message" when no line
// is involved: missing file, unknown environment).
struct ReplayError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// What counts as exact.
constexpr double kReplayStateTolerance = 1e-9;         // absolute, on the float64 state
constexpr double kReplayObservationUlpTolerance = 1;   // float32 ulps
constexpr double kReplayRewardTolerance = 1e-9;        // absolute

// Two ways of replaying, both always computed:
//  per_step  every step starts from the reference's own state before it (the previous row's s*):
//            checks each transition of the dynamics on its own. Decides the exit status unless
//            --chained is given.
//  chained   the state is set only on reset rows and then carried over from our own steps, so
//            differences accumulate; on CartPole and Acrobot (open-loop unstable, chaotic) a
//            1-ulp difference in cos/sin grows to O(1) within an episode.
enum class ReplayMode { per_step, chained };

struct ReplayDeviations {
  double max_state_deviation = 0;       // max |s - s_ref| over every step row
  long state_line = 0;                  // the line where it occurs (0: none)
  long state_values_not_identical = 0;  // s values whose bits differ from the reference

  double max_observation_ulps = 0;       // float32 ulps, reset and step rows
  double max_observation_deviation = 0;  // absolute
  long observation_line = 0;

  double max_reward_deviation = 0;
  long reward_line = 0;

  long terminated_mismatches = 0;
  long truncated_mismatches = 0;
  long first_flag_mismatch_line = 0;

  long flag_mismatches() const { return terminated_mismatches + truncated_mismatches; }
  bool exact() const {
    return max_state_deviation <= kReplayStateTolerance &&
           max_observation_ulps <= kReplayObservationUlpTolerance &&
           max_reward_deviation <= kReplayRewardTolerance && flag_mismatches() == 0;
  }
};

struct ReplayReport {
  std::string path;
  std::string env_id;
  long episodes = 0;      // reset rows
  long steps = 0;         // step rows
  long state_values = 0;  // s values compared (steps x state size)
  ReplayDeviations per_step;
  ReplayDeviations chained;

  const ReplayDeviations& of(ReplayMode mode) const { return mode == ReplayMode::chained ? chained : per_step; }
  bool exact(ReplayMode mode = ReplayMode::per_step) const { return of(mode).exact(); }
};

// The environment a reference file is for: its base name without ".csv".
std::string environment_from_file_name(const std::string& path);

// Replays every episode of `path` on `env_id` (empty: from the file name). Throws ReplayError
// for a missing or malformed file or an unknown environment. Deviations are NaN-safe: a NaN
// counts as an infinite deviation.
ReplayReport replay_reference(const std::string& path, const std::string& env_id = "");

// The human-readable summary that `micarl replay` prints; the verdict is for `mode`.
void print_replay_report(std::ostream& out, const ReplayReport& report, ReplayMode mode = ReplayMode::per_step);

// argv[0] is "replay". Exit 0 when exact (per step, or chained with --chained), 1 when not,
// 2 for a malformed or missing file or a bad option.
int replay_command(int argc, char** argv);

}  // namespace micarl
