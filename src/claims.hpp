// `micarl claims`: a verdict on each of the paper's claims (FACTS §6), computed from the stored
// runs. Each claim is split into checks with a stated, measurable criterion; a check whose
// runs are not all stored says so instead of guessing.
#pragma once
#include <map>
#include <string>
#include <vector>

namespace micarl {

struct ClaimCheck {
  std::string claim;      // "C1"
  std::string what;       // the paper's statement, in our words
  std::string criterion;  // the measurable test we apply
  std::string measured;   // the numbers
  std::string verdict;    // "holds", "does not hold", "not run"
};

struct ClaimInputs {
  std::string results_dir = "results";          // holds runs/CONFIG/seedK.csv
  std::map<std::string, std::string> best;      // env id -> "nN-etaX", the paper's best MicaRL setting
  std::vector<int> seeds = {1, 2, 3, 4, 5};
};

std::vector<ClaimCheck> evaluate_claims(const ClaimInputs& inputs);
std::string claims_markdown(const std::vector<ClaimCheck>& checks);

// argv[0] is "claims": --results DIR --best ENV=nN-etaX ... --out FILE.md
int claims_command(int argc, char** argv);

}  // namespace micarl
