#include "results/claims.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <boost/program_options.hpp>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <regex>
#include <sstream>

#include "common/command_line.hpp"
#include "environment.hpp"
#include "common/input_checks.hpp"
#include "results/latex.hpp"
#include "io/output_file.hpp"
#include "results/report.hpp"
#include "results/results_table.hpp"
#include "results/seed_statistics.hpp"

namespace micarl {

namespace {

const char* kHolds = "holds";
const char* kFails = "does not hold";
const char* kNotRun = "not run";
const char* kInconclusive = "inconclusive";

// ---------------------------------------------------------------------------------------------
// The stored seeds of one configuration.

struct SeedCurves {
  std::string config;
  std::vector<ResultsTable> seeds;
  std::string missing;  // the paths of the seeds not stored, "" when all are
  size_t wanted = 0;    // seeds asked for
  bool complete() const { return missing.empty(); }
  int size() const { return static_cast<int>(seeds.size()); }
};

bool file_exists(const std::string& path) { return std::ifstream(path).good(); }

SeedCurves load(const std::string& results_dir, const std::string& config, const std::vector<int>& seeds) {
  SeedCurves c;
  c.config = config;
  c.wanted = seeds.size();
  std::string absent;
  for (int seed : seeds) {
    const std::string path = results_dir + "/runs/" + config + "/seed" + std::to_string(seed) + ".csv";
    if (!file_exists(path)) {
      absent += (absent.empty() ? "" : ",") + std::to_string(seed);
      continue;
    }
    c.seeds.push_back(read_results(path));  // a malformed stored file is an error, not a verdict
  }
  if (!absent.empty()) c.missing = results_dir + "/runs/" + config + "/seed{" + absent + "}.csv";
  return c;
}

// ---------------------------------------------------------------------------------------------
// Per-seed quantities, and their mean over the seeds of a draw.

// The standard deviation of a seed's curve over its last `rows` rows: how much it oscillates.
double oscillation_of(const ResultsTable& seed, const std::string& column, size_t rows = 50) {
  const auto v = seed.values(column);
  const size_t from = v.size() - std::min(rows, v.size());
  double mean = 0, var = 0;
  for (size_t k = from; k < v.size(); ++k) mean += v[k];
  mean /= static_cast<double>(v.size() - from);
  for (size_t k = from; k < v.size(); ++k) var += (v[k] - mean) * (v[k] - mean);
  return std::sqrt(var / static_cast<double>(v.size() - from));
}

using PerSeed = std::function<double(const ResultsTable&)>;
PerSeed final_of(const std::string& column) {
  return [column](const ResultsTable& s) { return final_value(s, column); };
}
PerSeed window_of(const std::string& column, long first, long last) {
  return [=](const ResultsTable& s) { return window_mean(s, column, first, last); };
}
PerSeed oscillation(const std::string& column) {
  return [column](const ResultsTable& s) { return oscillation_of(s, column); };
}

// The per-seed values of a configuration (every stored seed, in order).
std::vector<double> per_seed(const SeedCurves& c, const PerSeed& f) {
  std::vector<double> out;
  for (const auto& s : c.seeds) out.push_back(f(s));
  return out;
}

// Mean over the drawn seeds of a per-seed quantity.
double mean_over(const SeedCurves& c, const std::vector<int>& draw, const PerSeed& f) {
  double sum = 0;
  for (int k : draw) sum += f(c.seeds[static_cast<size_t>(k)]);
  return sum / static_cast<double>(draw.size());
}

// The mean curve of COLUMN over the drawn seeds, row by row.
std::vector<double> mean_curve(const SeedCurves& c, const std::vector<int>& draw, const std::string& column) {
  std::vector<double> curve;
  for (int k : draw) {
    const auto v = c.seeds[static_cast<size_t>(k)].values(column);
    if (curve.empty()) curve.assign(v.size(), 0.0);
    for (size_t r = 0; r < v.size() && r < curve.size(); ++r) curve[r] += v[r] / static_cast<double>(draw.size());
  }
  return curve;
}

std::string fmt(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", x);
  return buf;
}
std::string fmt(const Interval& i) { return "[" + fmt(i.low) + ", " + fmt(i.high) + "]"; }

// ---------------------------------------------------------------------------------------------
// Criteria and verdicts.

// The values that satisfy a criterion: an interval of the real line, each end open or closed.
struct Criterion {
  double low = -INFINITY, high = INFINITY;
  bool low_open = false, high_open = false;
  bool accepts(double x) const {
    return (low_open ? x > low : x >= low) && (high_open ? x < high : x <= high);
  }
  // No value of [a, b] satisfies it.
  bool rejects_all(const Interval& i) const {
    return (low_open ? i.high <= low : i.high < low) || (high_open ? i.low >= high : i.low > high);
  }
  // Distance from x to the nearest end.
  double margin(double x) const {
    return std::min(std::isfinite(low) ? std::fabs(x - low) : INFINITY, std::isfinite(high) ? std::fabs(x - high) : INFINITY);
  }
};
Criterion at_least(double t) { return {t, INFINITY, false, false}; }
Criterion above(double t) { return {t, INFINITY, true, false}; }
Criterion at_most(double t) { return {-INFINITY, t, false, false}; }
Criterion below(double t) { return {-INFINITY, t, false, true}; }
Criterion between(double a, double b) { return {a, b, false, false}; }

// The three-way verdict of an estimate with its interval over `seeds` seeds. Inconclusive: the
// interval's half-width shrinks about as 1/sqrt(seeds), so about seeds * (half-width / margin)^2
// seeds would bring it clear of the criterion's nearest end.
std::string verdict_of(const Criterion& c, double estimate, const Interval& i, int seeds) {
  if (c.accepts(i.low) && c.accepts(i.high)) return kHolds;
  if (c.rejects_all(i)) return kFails;
  const double half = (i.high - i.low) / 2, margin = c.margin(estimate);
  std::string v = std::string(kInconclusive) + " at " + std::to_string(seeds) + " seeds";
  if (!std::isfinite(half)) return v + " (some resamples are unbounded: more seeds needed, how many is not estimated)";
  const double needed = margin > 0 ? std::ceil(seeds * (half / margin) * (half / margin)) : INFINITY;
  return v + (needed <= 1000 ? " (about " + fmt(std::max<double>(needed, seeds + 1)) + " seeds would likely decide it)"
                             : " (the estimate sits on the criterion's edge: no practical number of seeds decides it)");
}

// One row of the report: the statistic is computed on a draw of the seeds of `reads` (one group
// per configuration, in that order); the estimate uses every stored seed once.
struct CheckRow {
  std::string claim, what, criterion;
  Criterion accepts;
  std::vector<const SeedCurves*> reads;
  std::function<double(const SeedDraw&)> statistic;
  std::string label;                    // what the statistic is, in a word or two
  std::function<std::string()> detail;  // more numbers, on every stored seed (may be empty)
  std::string anchor;                   // the authors' own value, where there is one
};

ClaimCheck evaluate(const CheckRow& row) {
  ClaimCheck c{row.claim, row.what, row.criterion, "", ""};
  std::string missing;
  int fewest = 1 << 30;
  size_t wanted = 0;
  std::vector<int> sizes;
  for (const SeedCurves* curves : row.reads) {
    if (!curves->complete()) missing += (missing.empty() ? "" : "; ") + curves->missing;
    fewest = std::min(fewest, curves->size());
    wanted = curves->wanted;
    sizes.push_back(curves->size());
  }
  if (fewest < 2) {  // one seed has no spread to resample
    c.measured = "missing: " + missing;
    c.verdict = fewest == 0 ? kNotRun : std::string(kNotRun) + " (1 of " + std::to_string(wanted) + " seeds stored)";
    return c;
  }
  const double estimate = row.statistic(all_seeds(sizes));
  const Interval interval = bootstrap_interval(sizes, row.statistic);
  c.measured = row.label + " " + fmt(estimate) + ", 95% interval " + fmt(interval);
  if (row.detail) c.measured += "; " + row.detail();
  if (!row.anchor.empty()) c.measured += "; " + row.anchor;
  c.verdict = verdict_of(row.accepts, estimate, interval, fewest);
  if (!missing.empty()) {
    c.verdict += " (provisional: " + std::to_string(fewest) + " of " + std::to_string(wanted) + " seeds)";
    c.measured += "; on the stored seeds only, missing: " + missing;
  }
  return c;
}

// ---------------------------------------------------------------------------------------------
// The authors' own numbers (results/anchors, copied from the project's shared anchors).

bool has_column(const ResultsTable& table, const std::string& name) {
  return std::find(table.columns.begin(), table.columns.end(), name) != table.columns.end();
}

// "the authors' code on this machine: final X [interval] over their N seeds; their repository's
// figure: Y" for CartPole-v1 n = 10, eta = 0.1, or "" when no anchor is stored (a file without
// the column is left out).
std::string cartpole_anchor(const ClaimInputs& in, const std::string& column, const std::string& figure_column) {
  std::vector<double> finals;
  for (const auto& run : authors_cartpole_runs(in.anchors_dir))
    if (has_column(run, column)) finals.push_back(final_value(run, column));
  std::string text;
  if (finals.size() >= 2) {
    const SeedSummary s = summarize_seeds(finals);
    text = "the authors' code run on this machine: " + fmt(s.mean) + " " + fmt(s.mean_interval) + " over their " +
           std::to_string(finals.size()) + " seeds";
  }
  const std::string figure_path = in.anchors_dir + "/authors-repository-figures/CartPole-v1.csv";
  if (file_exists(figure_path)) {
    const ResultsTable figure = read_results(figure_path, ResultsKind::any);
    if (has_column(figure, figure_column))
      text += (text.empty() ? "" : "; ") + std::string("their repository's figure: ") + fmt(final_value(figure, figure_column));
  }
  return text;
}

std::string micarl_config(const ClaimInputs& in, const std::string& env) {
  auto it = in.best.find(env);
  if (it == in.best.end()) throw std::invalid_argument("no --best setting for " + env);
  return "micarl-" + env + "-" + it->second;
}
std::string eta_of(const ClaimInputs& in, const std::string& env) {
  const std::string best = in.best.at(env);
  return best.substr(best.find('-') + 1);
}

// The reward each algorithm is judged on: as the paper plots it (MicaRL's training reward, the
// baselines' evaluation reward) or like for like (every algorithm's evaluation reward).
struct Quantity {
  std::string micarl_column, words;
};
const Quantity kPaperCurves{"reward", " (the paper's curves: MicaRL's training reward, the baselines' evaluation reward)"};
const Quantity kLikeForLike{"eval_reward", " (like for like: the evaluation reward of both)"};

}  // namespace

std::string anchors_dir_of(const ClaimInputs& inputs) {
  return inputs.anchors_dir.empty() ? inputs.results_dir + "/anchors" : inputs.anchors_dir;
}

std::vector<ResultsTable> authors_cartpole_runs(const std::string& anchors_dir) {
  std::vector<ResultsTable> runs;
  for (int seed = 1; seed <= 10; ++seed) {
    const std::string path = anchors_dir + "/authors-code/authors-cartpole-n10-eta0.1-seed" + std::to_string(seed) + ".csv";
    if (file_exists(path)) runs.push_back(read_results(path, ResultsKind::any));
  }
  return runs;
}

std::vector<ClaimCheck> evaluate_claims(const ClaimInputs& given) {
  ClaimInputs in = given;
  in.anchors_dir = anchors_dir_of(given);
  std::vector<ClaimCheck> out;
  auto curves = [&](const std::string& config) { return load(in.results_dir, config, in.seeds); };
  auto add = [&](std::string claim, std::string what, std::string criterion, Criterion accepts,
                 std::vector<const SeedCurves*> reads, std::function<double(const SeedDraw&)> statistic, std::string label,
                 std::function<std::string()> detail = nullptr, std::string anchor = "") {
    out.push_back(evaluate({std::move(claim), std::move(what), std::move(criterion), accepts, std::move(reads),
                            std::move(statistic), std::move(label), std::move(detail), std::move(anchor)}));
  };
  // Helpers for the statistics of the rows below: the mean over a draw's seeds.
  auto mean_final = [](const SeedCurves& c, const std::string& column) {
    return [&c, column](const std::vector<int>& d) { return mean_over(c, d, final_of(column)); };
  };
  // MicaRL's mean of `fm` minus a baseline's mean of `fb` (groups 0 and 1 of the draw), and the
  // two means on every stored seed, in words.
  auto difference = [](const SeedCurves& m, PerSeed fm, const SeedCurves& b, PerSeed fb) {
    return [&m, &b, fm, fb](const SeedDraw& d) { return mean_over(m, d[0], fm) - mean_over(b, d[1], fb); };
  };
  auto both = [](const SeedCurves& m, PerSeed fm, const SeedCurves& b, PerSeed fb, const std::string& name) {
    return [&m, &b, fm, fb, name] {
      return "MicaRL " + fmt(mean_of(per_seed(m, fm))) + ", " + name + " " + fmt(mean_of(per_seed(b, fb)));
    };
  };

  // C1 CartPole-v1.
  {
    const SeedCurves m = curves(micarl_config(in, "CartPole-v1")), dqn = curves("dqn-CartPole-v1"),
                     a2c = curves("a2c-CartPole-v1");
    for (const Quantity& q : {kPaperCurves, kLikeForLike}) {
      const std::string column = q.micarl_column, which = q.micarl_column == "reward" ? "training" : "evaluation";
      const auto final_reward = mean_final(m, column);
      add("C1", "CartPole: MicaRL reaches 500 after a brief phase (its " + which + " reward)",
           "final reward (mean of the last 10 rows, mean over seeds) >= 475", at_least(475), {&m},
           [=](const SeedDraw& d) { return final_reward(d[0]); }, "final reward");
      add("C1", "CartPole: MicaRL then stays at 500 (its " + which + " reward)",
           "the seed-mean curve never falls below 450 after its first row >= 475 (no such row: -inf)", at_least(450),
           {&m},
           [&m, column](const SeedDraw& d) {
             const auto r = mean_curve(m, d[0], column);
             const auto first = std::find_if(r.begin(), r.end(), [](double x) { return x >= 475; });
             return first == r.end() ? -INFINITY : *std::min_element(first, r.end());
           },
           "lowest once at 475 or more:");
    }
    add("C1", "CartPole: MicaRL's Bellman residual falls to about 1e-3", "final loss <= 1e-2 (within a factor 10 of 1e-3)",
         at_most(1e-2), {&m}, [=](const SeedDraw& d) { return mean_final(m, "loss")(d[0]); }, "final loss", nullptr,
         cartpole_anchor(in, "loss", "loss_MicaRL"));
    add("C1", "CartPole: the KL between successive MicaRL policies goes to zero",
         "final KL <= 5% of the largest row of the seed-mean KL curve", at_most(0.05), {&m},
         [&m](const SeedDraw& d) {
           const auto kl = mean_curve(m, d[0], "kl");
           return mean_over(m, d[0], final_of("kl")) / *std::max_element(kl.begin(), kl.end());
         },
         "final KL / largest");
    add("C1", "CartPole: MicaRL's normalised entropy stays high, about 0.65", "final normalised entropy in [0.5, 0.8]",
         between(0.5, 0.8), {&m}, [=](const SeedDraw& d) { return mean_final(m, "entropy")(d[0]); }, "final entropy",
         nullptr, cartpole_anchor(in, "entropy", "entropy_MicaRL"));
    // "reach 500 at times but oscillate": the share of seeds whose evaluation reward reaches 475
    // and later falls below 400; MicaRL's evaluation reward is put to the same test.
    auto falls_back = [](const SeedCurves& c, const std::string& column) {
      return [&c, column](const SeedDraw& d) {
        return mean_over(c, d[0], [column](const ResultsTable& s) {
          const auto r = s.values(column);
          const auto first = std::find_if(r.begin(), r.end(), [](double x) { return x >= 475; });
          return first != r.end() && *std::min_element(first, r.end()) < 400 ? 1.0 : 0.0;
        });
      };
    };
    for (const SeedCurves* b : {&dqn, &a2c}) {
      const std::string name = b == &dqn ? "DQN" : "A2C";
      add("C1", "CartPole: " + name + " reaches 500 at times but oscillates",
           "share of seeds whose evaluation reward reaches >= 475 and later falls below 400 > 1/2", above(0.5), {b},
           falls_back(*b, "eval_reward"), "share of seeds");
    }
    add("C1", "CartPole: MicaRL does not fall back like them (like for like: its evaluation reward)",
         "share of seeds whose evaluation reward reaches >= 475 and later falls below 400 < 1/2", below(0.5), {&m},
         falls_back(m, "eval_reward"), "share of seeds");
  }

  // C2 Acrobot-v1 and Pendulum-v1, on the paper's curves and like for like.
  for (const std::string env : {"Acrobot-v1", "Pendulum-v1"}) {
    const SeedCurves m = curves(micarl_config(in, env)), dqn = curves("dqn-" + env), a2c = curves("a2c-" + env);
    for (const Quantity& q : {kPaperCurves, kLikeForLike}) {
      const std::string column = q.micarl_column;
      add("C2", env + ": MicaRL about as good as DQN" + q.words,
          "(MicaRL's final reward - DQN's) / |DQN's| >= -10%", at_least(-0.1), {&m, &dqn},
          [&m, &dqn, column](const SeedDraw& d) {
            const double a = mean_over(m, d[0], final_of(column)), b = mean_over(dqn, d[1], final_of("eval_reward"));
            return (a - b) / std::fabs(b);
          },
          "relative difference", both(m, final_of(column), dqn, final_of("eval_reward"), "DQN"));
      add("C2", env + ": MicaRL clearly better than A2C" + q.words,
          "MicaRL's final reward - A2C's > 0, with the whole interval", above(0), {&m, &a2c},
          difference(m, final_of(column), a2c, final_of("eval_reward")), "difference",
          [&m, &a2c, column] {
            const Comparison c = compare_seeds(per_seed(m, final_of(column)), per_seed(a2c, final_of("eval_reward")));
            return "P(MicaRL > A2C) " + fmt(c.improvement) + " " + fmt(c.improvement_interval);
          });
      add("C2", env + ": MicaRL oscillates less than DQN" + q.words,
          "mean over seeds of a seed curve's std over its last 50 rows: MicaRL's - DQN's < 0", below(0), {&m, &dqn},
          difference(m, oscillation(column), dqn, oscillation("eval_reward")), "difference",
          both(m, oscillation(column), dqn, oscillation("eval_reward"), "DQN"));
    }
    add("C2", env + ": a Bellman error persists as the network grows",
         "MicaRL's final loss / its mean loss over rows 11-20 >= 0.25", at_least(0.25), {&m},
         [&m](const SeedDraw& d) { return mean_over(m, d[0], final_of("loss")) / mean_over(m, d[0], window_of("loss", 10, 20)); },
         "ratio");
  }

  // C3 MountainCar-v0, for both sampling schemes of MicaRL (16 copies; the authors' one).
  {
    const std::string env = "MountainCar-v0";
    const SeedCurves m = curves(micarl_config(in, env)), m1 = curves(micarl_config(in, env) + "-envs1"),
                     dqn = curves("dqn-" + env), a2c = curves("a2c-" + env);
    for (const SeedCurves* c : {&m, &m1}) {
      const std::string sampling = c == &m ? "" : " (--envs 1, the authors' sampling)";
      add("C3", "MountainCar: MicaRL learns nothing" + sampling, "final reward <= -199", at_most(-199), {c},
           [=](const SeedDraw& d) { return mean_final(*c, "reward")(d[0]); }, "final reward");
      add("C3", "MountainCar: MicaRL's entropy stays near 1" + sampling, "final normalised entropy >= 0.95",
           at_least(0.95), {c}, [=](const SeedDraw& d) { return mean_final(*c, "entropy")(d[0]); }, "final entropy");
    }
    add("C3", "MountainCar: A2C learns nothing", "final evaluation reward <= -199", at_most(-199), {&a2c},
         [=](const SeedDraw& d) { return mean_final(a2c, "eval_reward")(d[0]); }, "final reward");
    add("C3", "MountainCar: DQN does learn", "final evaluation reward > -190", above(-190), {&dqn},
         [=](const SeedDraw& d) { return mean_final(dqn, "eval_reward")(d[0]); }, "final reward");
  }

  // C4 n in {10, 20, 50} at each environment's best eta.
  for (const std::string env : {"CartPole-v1", "Acrobot-v1", "Pendulum-v1", "MountainCar-v0"}) {
    const std::string eta = eta_of(in, env);
    const SeedCurves n10 = curves("micarl-" + env + "-n10-" + eta), n20 = curves("micarl-" + env + "-n20-" + eta),
                     n50 = curves("micarl-" + env + "-n50-" + eta);
    const std::vector<const SeedCurves*> all = {&n10, &n20, &n50};
    auto by_n = [&all](const PerSeed& f) {
      return [&all, f](const SeedDraw& d) {
        return std::vector<double>{mean_over(*all[0], d[0], f), mean_over(*all[1], d[1], f), mean_over(*all[2], d[2], f)};
      };
    };
    auto describe = [&all](const PerSeed& f) {
      return [&all, f] {
        return "n10 " + fmt(mean_of(per_seed(*all[0], f))) + ", n20 " + fmt(mean_of(per_seed(*all[1], f))) + ", n50 " +
               fmt(mean_of(per_seed(*all[2], f)));
      };
    };
    if (env != "MountainCar-v0") {
      const auto early = by_n(window_of("reward", 0, 10));
      add("C4", env + ": larger n learns faster at first",
           "mean reward over the first 10 rows increases with n: min(n20 - n10, n50 - n20) > 0", above(0), all,
           [=](const SeedDraw& d) {
             const auto v = early(d);
             return std::min(v[1] - v[0], v[2] - v[1]);
           },
           "smaller step", describe(window_of("reward", 0, 10)));
    }
    const auto finals = by_n(final_of("reward"));
    add("C4", env + ": final rewards about the same for n = 10, 20, 50",
         "spread of the three final rewards / their mean magnitude <= 10%", at_most(0.1), all,
         [=](const SeedDraw& d) {
           const auto v = finals(d);
           const double spread = *std::max_element(v.begin(), v.end()) - *std::min_element(v.begin(), v.end());
           return spread / ((std::fabs(v[0]) + std::fabs(v[1]) + std::fabs(v[2])) / 3);
         },
         "relative spread", describe(final_of("reward")));
    add("C4", env + ": the Bellman residual may grow with time for larger n (n = 50)",
         "n = 50: final loss / its mean loss over rows 11-20 > 1.5", above(1.5), {&n50},
         [&n50](const SeedDraw& d) {
           return mean_over(n50, d[0], final_of("loss")) / mean_over(n50, d[0], window_of("loss", 10, 20));
         },
         "ratio");
  }

  // C5 needs the grid of Sec. 5 (`make sweep`, seed 1 of each setting). With one seed per
  // setting there is nothing to resample over seeds: the E check resamples the grid's settings
  // instead, and the eta-against-n check gives its estimate alone.
  {
    ClaimCheck eta_vs_n{"C5", "MicaRL is more sensitive to eta than to n",
                        "per environment, over the sweep at E = 64: mean over n of the final-reward range across eta "
                        "exceeds the mean over eta of the range across n, in at least 3 of 4 environments",
                        "", ""};
    ClaimCheck epochs{"C5", "E = 64 and E = 128 give similar results",
                      "median over (env, n, eta) of |final(E=128) - final(E=64)| / |final(E=64)| <= 10%", "", ""};
    const std::vector<int>& ns = kSweepN;
    const std::vector<std::string>& etas = kSweepEta;
    const std::vector<std::string>& envs = environment_ids();  // the grid's, in the Makefile's ENVS order
    std::string missing;
    std::map<std::string, double> final_reward;
    auto key = [](const std::string& env, int n, const std::string& eta, int e) {
      return env + "/" + std::to_string(n) + "/" + eta + "/" + std::to_string(e);
    };
    for (const auto& env : envs)
      for (int n : ns)
        for (const auto& eta : etas)
          for (int e : kSweepEpochs) {
            const SeedCurves c = load(in.results_dir, sweep_config(env, n, eta, e), {1});
            if (!c.complete()) {
              missing = c.missing;
              continue;
            }
            final_reward[key(env, n, eta, e)] = final_value(c.seeds[0], "reward");
          }
    if (!missing.empty()) {
      for (ClaimCheck* c : {&eta_vs_n, &epochs}) {
        c->measured = "the sweep is not complete (for example " + missing + " is missing): run `make sweep`";
        c->verdict = kNotRun;
      }
    } else {
      auto f = [&](const std::string& env, int n, const std::string& eta, int e) { return final_reward.at(key(env, n, eta, e)); };
      int eta_wins = 0;
      for (const auto& env : envs) {
        double by_eta = 0, by_n = 0;
        for (int n : ns) {
          double lo = INFINITY, hi = -INFINITY;
          for (const auto& eta : etas) lo = std::min(lo, f(env, n, eta, 64)), hi = std::max(hi, f(env, n, eta, 64));
          by_eta += (hi - lo) / static_cast<double>(ns.size());
        }
        for (const auto& eta : etas) {
          double lo = INFINITY, hi = -INFINITY;
          for (int n : ns) lo = std::min(lo, f(env, n, eta, 64)), hi = std::max(hi, f(env, n, eta, 64));
          by_n += (hi - lo) / static_cast<double>(etas.size());
        }
        eta_vs_n.measured += env + ": eta " + fmt(by_eta) + " vs n " + fmt(by_n) + "; ";
        eta_wins += by_eta > by_n;
      }
      eta_vs_n.measured += std::to_string(eta_wins) + " of 4 environments; no interval (one seed per setting)";
      eta_vs_n.verdict = std::string(eta_wins >= 3 ? kHolds : kFails) + " (estimate only: one seed per setting)";
      std::vector<double> relative;
      for (const auto& env : envs)
        for (int n : ns)
          for (const auto& eta : etas)
            relative.push_back(std::fabs(f(env, n, eta, 128) - f(env, n, eta, 64)) / std::max(1e-9, std::fabs(f(env, n, eta, 64))));
      const int cells = static_cast<int>(relative.size());
      const auto median_of_draw = [&](const SeedDraw& d) { return median_of(pick(relative, d[0])); };
      const double estimate = median_of(relative);
      const Interval interval = bootstrap_interval({cells}, median_of_draw);
      epochs.measured = "median relative difference " + fmt(estimate) + ", 95% interval over the " + std::to_string(cells) +
                        " settings " + fmt(interval);
      epochs.verdict = verdict_of(at_most(0.1), estimate, interval, cells);
      if (epochs.verdict.rfind(kInconclusive, 0) == 0) epochs.verdict = "inconclusive over the grid's settings";
    }
    out.push_back(eta_vs_n);
    out.push_back(epochs);
  }
  return out;
}

std::string sweep_config(const std::string& env, int n, const std::string& eta, int epochs) {
  return "sweep/micarl-" + env + "-n" + std::to_string(n) + "-eta" + eta + "-E" + std::to_string(epochs);
}

namespace {

// "envs1" -> the choice in words.
std::string choice_words(const std::string& suffix) {
  if (suffix == "envs1") return "`--envs 1` (the authors' one environment) against 16 copies";
  if (suffix == "scale-s") return "`--scale-states s` (new units scaled over the transitions' states s, as the authors) against all stored states";
  if (suffix == "E65") return "E = 65 (the authors' code) against E = 64 (the paper)";
  if (suffix == "bf16") return "`--precision bf16` against fp32";
  return suffix;
}

}  // namespace

std::vector<AblationCheck> evaluate_ablations(const ClaimInputs& in) {
  std::vector<AblationCheck> out;
  for (const auto& a : in.ablations) {
    const auto colon = a.find(':');
    AblationCheck c;
    c.baseline = a.substr(0, colon);
    const std::string suffix = colon == std::string::npos ? "" : a.substr(colon + 1);
    c.variant = c.baseline + "-" + suffix;
    c.choice = choice_words(suffix);
    const SeedCurves base = load(in.results_dir, c.baseline, in.seeds), variant = load(in.results_dir, c.variant, in.seeds);
    if (base.size() < 2 || variant.size() < 2) {
      c.verdict = kNotRun;
      c.metrics.assign(3, "missing: " + (base.complete() ? variant.missing : base.missing));
      out.push_back(c);
      continue;
    }
    bool differs = false;
    for (const std::string column : {"reward", "loss", "entropy"}) {
      const Comparison cmp = compare_seeds(per_seed(variant, final_of(column)), per_seed(base, final_of(column)));
      const bool shown = cmp.difference_interval.low > 0 || cmp.difference_interval.high < 0;
      differs |= shown;
      c.metrics.push_back(fmt(mean_of(per_seed(variant, final_of(column)))) + " vs " +
                          fmt(mean_of(per_seed(base, final_of(column)))) + ": difference " + fmt(cmp.difference) + " " +
                          fmt(cmp.difference_interval) + ", P(variant > default) " + fmt(cmp.improvement) +
                          (shown ? " (**differs**)" : ""));
    }
    const int fewest = std::min(base.size(), variant.size());
    c.verdict = differs ? "makes a difference" : "makes no difference at " + std::to_string(fewest) + " seeds";
    if (!base.complete() || !variant.complete())
      c.verdict += " (provisional: " + std::to_string(fewest) + " of " + std::to_string(in.seeds.size()) + " seeds)";
    out.push_back(c);
  }
  return out;
}

std::string verdict_summary(const std::vector<ClaimCheck>& checks) {
  int holds = 0, fails = 0, inconclusive = 0, not_run = 0, provisional = 0;
  for (const auto& c : checks) {
    if (c.verdict.find("provisional") != std::string::npos) ++provisional;
    if (c.verdict.rfind(kHolds, 0) == 0)
      ++holds;
    else if (c.verdict.rfind(kFails, 0) == 0)
      ++fails;
    else if (c.verdict.rfind(kInconclusive, 0) == 0)
      ++inconclusive;
    else
      ++not_run;
  }
  std::string s = std::to_string(holds) + " checks hold, " + std::to_string(fails) + " do not hold, " +
                  std::to_string(inconclusive) + " are inconclusive, " + std::to_string(not_run) + " not run";
  if (provisional) s += "; " + std::to_string(provisional) + " of these verdicts are provisional (some seeds still missing)";
  return s;
}

std::string claims_markdown(const std::vector<ClaimCheck>& checks, const std::vector<AblationCheck>& ablations) {
  std::ostringstream md;
  md << "# Verdicts on the paper's claims\n\n"
     << "Computed by `build/micarl claims` from the runs stored under `results/runs/` (five seeds each; the "
        "sweep, seed 1). \"final\" is a seed's mean over its last 10 rows (the last 100 000 steps); estimates are "
        "means over seeds. Each estimate comes with a 95% percentile bootstrap interval over seeds ("
     << kBootstrapResamples
     << " resamples of the seeds with replacement, within each configuration). A check **holds** when the whole "
        "interval satisfies its criterion, **does not hold** when none of it does, and is **inconclusive** "
        "otherwise: five seeds cannot tell, and the verdict says about how many would. The paper plots MicaRL's "
        "training reward against the baselines' evaluation reward; the checks that compare them are made both on "
        "those curves and like for like, on the evaluation reward of both. The criteria are ours: the paper states "
        "its claims in words.\n\n"
     << verdict_summary(checks) << ".\n\n| claim | statement | criterion | measured | verdict |\n|---|---|---|---|---|\n";
  for (const auto& c : checks)
    md << "| " << c.claim << " | " << c.what << " | " << c.criterion << " | " << c.measured << " | **" << c.verdict << "** |\n";
  if (!ablations.empty()) {
    md << "\n## The package's own choices against the authors'\n\n"
       << "Each row compares a configuration of the paper run with one of the package's defaults against the same "
          "configuration with the authors' choice, on the seeds' final reward, loss and entropy: the variant's "
          "mean against the default's, the difference of means with its 95% bootstrap interval, and the "
          "probability that a seed of the variant beats a seed of the default. A difference is shown when its "
          "interval excludes 0; a choice **makes a difference** when one of the three does.\n\n"
       << ablations_markdown(ablations);
  }
  return md.str();
}

std::string ablations_markdown(const std::vector<AblationCheck>& ablations) {
  std::string md = "| choice | configuration | final reward | final loss | final entropy | verdict |\n|---|---|---|---|---|---|\n";
  for (const auto& a : ablations)
    md += "| " + a.choice + " | " + a.baseline + " | " + a.metrics[0] + " | " + a.metrics[1] + " | " + a.metrics[2] +
          " | **" + a.verdict + "** |\n";
  return md;
}

std::string claims_latex(const std::vector<ClaimCheck>& checks, const std::vector<AblationCheck>& ablations) {
  // Generated by `micarl claims --latex`: the rows of results/claims.md as three commands for
  // paper/article.tex: \claimsummary, \claimtable and \ablationtable.
  std::ostringstream tex;
  tex << "% Generated by `build/micarl claims --latex` from results/runs: do not edit.\n"
      << "\\newcommand{\\claimsummary}{" << latex_text(verdict_summary(checks)) << "}\n"
      << "\\newcommand{\\claimtable}{%\n"
      << "\\begin{longtable}{@{}p{0.045\\linewidth}p{0.25\\linewidth}p{0.2\\linewidth}p{0.3\\linewidth}p{0.13\\linewidth}@{}}\n"
      << "\\toprule claim & statement & criterion & measured & verdict \\\\ \\midrule\\endhead\n";
  for (const auto& c : checks)
    tex << latex_text(c.claim) << " & " << latex_text(c.what) << " & " << latex_text(c.criterion) << " & "
        << latex_text(c.measured) << " & \\textbf{" << latex_text(c.verdict) << "} \\\\\n";
  tex << "\\bottomrule\n\\end{longtable}}\n"
      << "\\newcommand{\\ablationtable}{%\n"
      << "\\begin{longtable}{@{}p{0.17\\linewidth}p{0.16\\linewidth}p{0.17\\linewidth}p{0.17\\linewidth}p{0.17\\linewidth}p{0.1\\linewidth}@{}}\n"
      << "\\toprule choice & configuration & final reward & final loss & final entropy & verdict \\\\ \\midrule\\endhead\n";
  for (const auto& a : ablations)
    tex << latex_text(a.choice) << " & " << latex_text(a.baseline) << " & " << latex_text(a.metrics[0]) << " & "
        << latex_text(a.metrics[1]) << " & " << latex_text(a.metrics[2]) << " & \\textbf{" << latex_text(a.verdict)
        << "} \\\\\n";
  tex << "\\bottomrule\n\\end{longtable}}\n";
  return tex.str();
}

namespace {

// --results is a directory and some --best names a configuration with a stored run: otherwise
// the report would be all "not run" and replace a real one.
void check_inputs(ClaimInputs& in, const std::vector<std::string>& best) {
  struct stat dir;
  if (::stat(in.results_dir.c_str(), &dir) != 0)
    throw std::invalid_argument("--results " + in.results_dir + ": " + std::strerror(errno));
  if (!S_ISDIR(dir.st_mode)) throw std::invalid_argument("--results " + in.results_dir + " is not a directory");
  const std::regex setting("n[0-9]+-eta[0-9]+(\\.[0-9]+)?");
  bool any_stored = false;
  std::string configs;
  for (const auto& b : best) {
    const auto eq = b.find('=');
    const std::string env = b.substr(0, eq), value = eq == std::string::npos ? "" : b.substr(eq + 1);
    if (eq == std::string::npos || !std::regex_match(value, setting))
      throw std::invalid_argument("--best takes ENV=nN-etaX (got '" + printable(b) + "')");
    const auto& known = environment_ids();
    if (std::find(known.begin(), known.end(), env) == known.end())
      throw std::invalid_argument("--best: unknown environment '" + printable(env) + "'");
    in.best[env] = value;
    const std::string config = "micarl-" + env + "-" + value;
    for (int seed : in.seeds) any_stored |= file_exists(in.results_dir + "/runs/" + config + "/seed" + std::to_string(seed) + ".csv");
    configs += (configs.empty() ? "" : ", ") + config;
  }
  if (!any_stored)  // (some may be missing: their checks say "not run")
    throw std::invalid_argument("--best: no stored run of " + configs + " under " + in.results_dir + "/runs/");
  const std::regex ablation("[A-Za-z0-9.-]+:[A-Za-z0-9.-]+");
  for (const auto& a : in.ablations)
    if (!std::regex_match(a, ablation)) throw std::invalid_argument("--ablation takes CONFIG:SUFFIX (got '" + printable(a) + "')");
}

// Some of the report's blocks for paper/article.tex too: \costtable (the wall time of the stored
// runs), \anchortable (the authors' numbers beside ours; empty when none is stored) and
// \sweeptable (the grid, one table per environment).
std::string report_latex(const ReportSources& sources) {
  const std::string anchors = anchors_dir_of(sources.inputs);
  std::string sweep;
  for (const auto& env : environment_ids())
    sweep += "\\par\\medskip\\noindent\\textbf{" + env + "}\\par\n" +
             markdown_table_latex(render_block("sweep", {env}, sources));
  return "\\newcommand{\\costtable}{%\n" + markdown_table_latex(render_block("cost", {}, sources)) + "}\n" +
         "\\newcommand{\\anchortable}{%\n" +
         (std::filesystem::is_directory(anchors + "/authors-code") ? markdown_table_latex(render_block("anchors", {}, sources)) : "") +
         "}\n" + "\\newcommand{\\sweeptable}{%\n" + sweep + "}\n";
}

}  // namespace

int claims_command(int argc, char** argv) {
  namespace po = boost::program_options;
  ClaimInputs in;
  std::vector<std::string> best;
  std::string out;
  po::options_description options("micarl claims: a verdict on each claim of the paper from the stored runs");
  options.add_options()("help,h", "this list")("results", po::value(&in.results_dir)->default_value("results"),
                                                "folder holding runs/CONFIG/seedK.csv")(
      "anchors", po::value(&in.anchors_dir), "the authors' own numbers (default: RESULTS/anchors)")(
      "best", po::value(&best)->multitoken()->required(), "ENV=nN-etaX, the paper's best MicaRL setting per environment")(
      "ablation", po::value(&in.ablations)->multitoken(), "CONFIG:SUFFIX, a choice compared: CONFIG against CONFIG-SUFFIX")(
      "out", po::value(&out)->default_value(""), "Markdown file (default: standard output)")(
      "latex", po::value<std::string>(), "also the same tables as a LaTeX fragment (paper/)")(
      "report", po::value<std::string>(), "also rewrite the generated blocks of this Markdown file (REPRODUCE.md)")(
      "check-report", po::value<std::string>(),
      "instead: write nothing, exit 1 if a generated block of this file (or the --out file) is not what the stored "
      "results give");
  po::variables_map vm;
  if (!parse_command_line(argc, argv, options, vm)) return 0;
  check_inputs(in, best);
  const auto given = [&vm](const char* name) { return vm.count(name) ? vm[name].as<std::string>() : std::string(); };
  const std::string latex = given("latex"), report_path = given("report"), check_path = given("check-report");
  if (!report_path.empty() && !check_path.empty()) throw std::invalid_argument("--report and --check-report exclude each other");
  if (check_path.empty()) {  // each output against the others, the stored runs and anchors read, the binary
    std::vector<OutputPath> outputs;
    for (const auto& [option, path] : {std::pair<const char*, std::string>{"--out", out}, {"--latex", latex}, {"--report", report_path}})
      if (!path.empty()) outputs.push_back({option, path});
    check_outputs(outputs, {}, {in.results_dir + "/runs", anchors_dir_of(in)});
  }
  // The report's markers are checked before the (slower) verdicts.
  const std::string report_option = check_path.empty() ? "--report" : "--check-report";
  const std::string report_file = check_path.empty() ? report_path : check_path;
  const std::string report_text = report_file.empty() ? "" : read_report_file(report_option, report_file);
  const Report report = parse_report(report_file, report_text);
  const auto checks = evaluate_claims(in);
  const auto ablations = evaluate_ablations(in);
  const ReportSources sources{checks, ablations, in};
  const std::string md = claims_markdown(checks, ablations);
  std::vector<std::string> stale;  // the blocks of the report that differ from the new ones
  const std::string rendered = render_report(report, sources, &stale);  // before any write: a bad block writes nothing
  if (!check_path.empty()) {  // --check-report: one line per stale file or block, nothing written
    bool current = stale.empty();
    if (!out.empty() && (!std::ifstream(out) || read_report_file("--out", out) != md)) {
      std::cout << stale_line(out, "the claims report") << "\n";
      current = false;
    }
    for (const auto& block : stale) std::cout << stale_line(check_path, "the generated block '" + block + "'") << "\n";
    if (stale.empty()) std::cout << check_path << ": every generated block is current\n";
    return current ? 0 : 1;
  }
  if (!out.empty()) write_file_atomically(out, md);  // checked to the last byte: a full disk leaves the old report
  if (!latex.empty()) write_file_atomically(latex, claims_latex(checks, ablations) + report_latex(sources));
  if (!report_path.empty() && !stale.empty()) write_file_atomically(report_path, rendered);  // unchanged: left alone
  std::cout << md;
  return 0;
}

}  // namespace micarl
