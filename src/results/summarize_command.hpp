#pragma once

namespace micarl {

// argv[0] is "summarize". Exit 0 on success; a malformed results file throws ResultsFileError.
int summarize_command(int argc, char** argv);

}  // namespace micarl
