// The package stands alone: a clone has no folder of the project's shared material and no issue
// tracker, so no file of the repository may send a reader to either. Every setting's source is
// paper/settings.md; .ci/run alone may hand CI the third-party copies that stand beside it there.
#include <doctest/doctest.h>

#include <string>

#include "cli_helpers.hpp"

using namespace micarl::testing;

TEST_CASE("no tracked file names the project's shared folder, its facts file or an issue as a source") {
  // The patterns are spelled in pieces, so that this file does not match them itself.
  const std::string shared = std::string("sha") + "red/", facts = std::string("FAC") + "TS\\.md",
                    issue = std::string("[Ii]ss") + "ue [0-9]";
  // The tracked files (a git checkout), else every file below the repository (a tarball).
  // (run_shell's commands take no single quotes.)
  const std::string files =
      "{ git ls-files 2>/dev/null || find . -type f -not -path \"./.git/*\" -not -path \"./build*\" | sed \"s|^\\./||\"; }";
  const std::string pattern = "\"" + shared + "|" + facts + "|" + issue + "\"";
  const std::string out = "build/test_standalone.out";
  REQUIRE(run_shell(files + " > " + out + ".list") == 0);
  CHECK(read_text(out + ".list").find("README.md\n") != std::string::npos);  // the list is the repository's
  run_shell("grep -vx .ci/run " + out + ".list | tr \"\\n\" \"\\0\" | xargs -0 grep -lE " + pattern + " > " + out + " 2>/dev/null");
  const std::string found = read_text(out);
  CHECK_MESSAGE(found.empty(), "these files cite a source a clone does not have:\n" << found);
  // And the check can fail: a file that does cite one is found.
  REQUIRE(run_shell("mkdir -p build/test_standalone && echo see ../" + shared + "spec > build/test_standalone/x.md") == 0);
  run_shell("grep -vx .ci/run " + out + ".list | sed \"s|^|./|\" | cat - <(echo build/test_standalone/x.md) | tr \"\\n\" \"\\0\" | xargs -0 grep -lE " +
            pattern + " > " + out + " 2>/dev/null");
  CHECK(read_text(out) == "build/test_standalone/x.md\n");
  run_shell("rm -rf build/test_standalone " + out + " " + out + ".list");
}
