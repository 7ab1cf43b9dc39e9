// `micarl claims`: a verdict on each of the paper's claims (Sec. 4 and the appendix), computed
// from the stored runs, and on each of the package's own choices (the ablations).
//
// Each claim is split into checks, a row each of a table in claims.cpp (claim_table): the
// statement, a measurable criterion fixed before the runs it judges, and the function that
// measures it: the estimate on the stored seeds with its 95% interval over seeds
// (src/results/seed_statistics: t for a mean, Welch for a difference of means, exact
// Clopper-Pearson for a share of seeds, the expanded percentile bootstrap for anything else), and
// a three-way verdict: "holds" when the whole interval satisfies the criterion, "does not hold"
// when none of it does, "inconclusive at 5 seeds" otherwise (with how many seeds would decide it,
// for the interval actually used). Each check is made at the paper's seeds 1-5 and at seeds 1-10
// (the registry's later seeds added; "not run" until one of them is stored). A check whose runs or columns are
// not all stored says so instead of guessing.
#pragma once
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "results/registry.hpp"
#include "results/results_table.hpp"

namespace micarl {

struct ClaimCheck {
  std::string claim;      // "C1"
  std::string what;       // the paper's statement, in our words
  std::string criterion;  // the measurable test we apply
  std::string measured;   // the estimate, its interval and the numbers behind it
  std::string verdict;    // "holds", "does not hold", "inconclusive at 5 seeds ...", "not run"
  std::string measured10;  // the same at seeds 1-10 ("" when not run)
  std::string verdict10;
};

// The paper's statements that no check decides, each with why (results/claims.md lists them).
std::vector<std::pair<std::string, std::string>> unchecked_statements();

// One of the package's choices against the authors': the default configuration and
// the variant that makes the authors' choice, compared on final reward, loss and entropy.
struct AblationCheck {
  std::string choice;    // what the variant changes, in words
  std::string baseline;  // configuration with the package's default
  std::string variant;   // the same with the authors' choice
  std::vector<std::string> metrics;  // one cell per metric: difference, interval, P(variant > default)
  std::string wall_time;  // each side's mean wall time per run, and their ratio where like for like
  std::string verdict;   // "makes a difference", "makes no difference at 5 seeds", "not run"
  bool fan_in = false;   // one of the registry's fan_in_ablations (the article's own table)
};

// What the claims are checked on: the stored runs and the experiment registry's lists
// (apply_registry), none of which the checks hold themselves.
struct ClaimInputs {
  std::string results_dir = "results";          // holds runs/CONFIG/seedK.csv
  std::string anchors_dir;                      // the authors' own numbers (default RESULTS/anchors)
  std::vector<std::string> envs;                // the paper's environments, in its order
  std::map<std::string, std::string> best;      // env id -> "nN-etaX", the paper's best MicaRL setting
  std::map<std::string, int> best_n;            // its n and eta, as the registry gives them
  std::map<std::string, std::string> best_eta;
  std::vector<std::string> baselines;           // the paper's baselines: BASELINE-ENV is a configuration
  std::vector<int> seeds;                       // the paper's seeds
  std::vector<int> later_seeds;                 // the seeds added for the second column of verdicts
  std::vector<int> figure_n;                    // Fig. 5's n (claim C4), at each environment's best eta
  // The grid of `make sweep` (Sec. 4, claim C5): one seed (sweep_seed) of every n, eta and E
  // (epochs) per environment, stored as RESULTS/runs/sweep_config(...)/seedK.csv; paper_epochs is
  // the E of the paper's own configurations, compared with the grid's other E.
  std::vector<int> sweep_n;
  std::vector<std::string> sweep_eta;           // as the registry spells them (the folders' names)
  std::vector<int> sweep_epochs;
  int paper_epochs = 0;
  int sweep_seed = 0;
  std::vector<std::string> ablations;           // "CONFIG:SUFFIX": CONFIG against CONFIG-SUFFIX
  std::vector<std::string> fan_in_pairs;        // the fan-in comparisons among them (CONFIG:fanM)
  std::string config_dir;                       // the configurations, CONFIG.ini: the registry's folder
  // The longer runs (beyond the paper, the checks L), per environment: "CONFIG:SUFFIX", the
  // paper's 1M-step full cascade CONFIG beside CONFIG-SUFFIX, its run of 300 iterations with the
  // fan-in that the registry's rule picks from fan_in_pairs.
  std::map<std::string, std::vector<std::string>> long_runs;
  std::map<std::string, std::string> long_asks;  // env id -> what its longer runs are asked (claims.cpp, long_questions)
  // The authors' own code run here (the registry's authors_plan, `make authors-runs`): their runs'
  // folder under RESULTS/authors (authors_config) -> the seeds planned there, in the plan's order.
  std::map<std::string, std::vector<int>> authors_seeds;
};

// Sets every list of IN from the registry: the environments, their best settings (best, best_n,
// best_eta), the seeds, figure_n, the grid and the ablations (the precision configurations'
// CONFIG:bf16 after the others). std::invalid_argument naming the file and key when one is missing.
void apply_registry(ClaimInputs& in, const ExperimentRegistry& registry);

// Where the authors' numbers are: inputs.anchors_dir, or RESULTS/anchors when none is given.
std::string anchors_dir_of(const ClaimInputs& inputs);
// The authors' code run on this machine (CartPole-v1, n = 10, eta = 0.1): each of their seeds
// stored as ANCHORS/authors-code/authors-cartpole-n10-eta0.1-seedK.csv (K = 1..10), in seed
// order; a malformed file is a ResultsFileError naming it.
std::vector<ResultsTable> authors_cartpole_runs(const std::string& anchors_dir);
// Runs in progress, in words, for the report: "seed 100 at iteration 45 (reward -200 at its last
// row, never above -190 so far)" (MOUNTAIN_CAR: the first iteration above -190, as C3 counts a
// seed that learns), "seed 7 (a checkpoint)" for one whose rows so far are not kept.
std::string runs_in_progress_words(const std::vector<RunInProgress>& runs, bool mountain_car);

// "authors-ENV-nN-etaX", the folder of the authors' runs at that setting under RESULTS/authors.
std::string authors_config(const std::string& env, int n, const std::string& eta);
// The seeds that in.authors_seeds plans for CONFIG (an authors_config) and STORED lacks, in the
// plan's order; none when the plan does not name CONFIG.
std::vector<int> authors_seeds_not_stored(const ClaimInputs& in, const std::string& config, const std::vector<int>& stored);

// "sweep/micarl-ENV-nN-etaX-EE", the setting's folder under RESULTS/runs.
std::string sweep_config(const std::string& env, int n, const std::string& eta, int epochs);
// The grid's E other than the paper's (the first one; 0 when there is none).
int other_epochs(const ClaimInputs& in);

// The grid's E = 64 against E = 128 (paper_epochs against other_epochs), as the C5 check on E measures it: over the (env, n, eta)
// settings, |final(128) - final(64)| / |final(64)|, how many differ by more than 10% (per
// environment) and, on MountainCar, how many learn (final > -199) at one E only. `complete`
// false (and the rest empty) until the whole grid is stored.
struct EpochGrid {
  bool complete = false;
  std::string missing;                  // a missing path of the grid, when not complete
  std::vector<double> relative;         // one per setting, environment by environment
  int differ = 0;                       // settings with relative > 10%
  std::vector<std::pair<std::string, int>> differ_by_env;
  int learn_64_only = 0, learn_128_only = 0;  // MountainCar-v0
};
EpochGrid epoch_grid(const ClaimInputs& inputs);

std::vector<ClaimCheck> evaluate_claims(const ClaimInputs& inputs);
// `make runs`' configurations, each once: the Makefile's MAIN_CONFIGS and N_CONFIGS, read from the
// same registry (tests/test_registry.cpp compares the two).
std::vector<std::string> paper_run_configurations(const ClaimInputs& inputs);
std::vector<AblationCheck> evaluate_ablations(const ClaimInputs& inputs);
// "N checks hold, N do not hold, N are inconclusive, N not run; N of these verdicts are
// provisional (...)" (without a final period).
std::string verdict_summary(const std::vector<ClaimCheck>& checks);
// The kind of a verdict, its explanation dropped: "holds", "does not hold", "inconclusive" or
// "not run" (what verdict_summary counts).
std::string verdict_kind(const std::string& verdict);
// A Markdown table cell's text: a "|" of the text (|DQN|, an absolute value) escaped, so that it
// does not end the cell.
std::string table_cell(const std::string& text);
// `coverage` (optional): the coverage study of the intervals (seed_statistics), shown at the end.
std::string claims_markdown(const std::vector<ClaimCheck>& checks, const std::vector<AblationCheck>& ablations = {},
                            const std::string& coverage = "");
// The checks' table of that report, only the rows of `claims` (all when empty); the
// statements no check decides, as a table.
std::string claims_table_markdown(const std::vector<ClaimCheck>& checks, const std::vector<std::string>& claims);
std::string unchecked_markdown();
// The ablations' table of that report (also a block of REPRODUCE.md, src/results/report.hpp).
std::string ablations_markdown(const std::vector<AblationCheck>& ablations);
// The same rows as LaTeX longtables (booktabs), for paper/article.tex.
std::string claims_latex(const std::vector<ClaimCheck>& checks, const std::vector<AblationCheck>& ablations = {});

// argv[0] is "claims": --results DIR [--registry FILE (default configs/experiments.mk)] [--best ENV=nN-etaX ...: the
// registry's environments and best settings replaced] [--ablation CONFIG:SUFFIX ...: its ablations replaced] --out FILE.md
// [--report REPORT.md | --check-report REPORT.md] (the generated blocks of src/results/report.hpp: rewritten,
// or compared with --out's file too, exit 1 when one is stale).
int claims_command(int argc, char** argv);

}  // namespace micarl
