// `micarl replay`: replays Gymnasium reference trajectories and reports the largest deviations.
#pragma once

namespace micarl {

// argv[0] is "replay". Exit 0 when exact, 1 when not, 2 for a malformed or missing file.
int replay_command(int argc, char** argv);

}  // namespace micarl
