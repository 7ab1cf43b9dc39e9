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
#include <set>
#include <sstream>

#include "common/command_line.hpp"
#include "environment.hpp"
#include "common/input_checks.hpp"
#include "results/latex.hpp"
#include "io/output_file.hpp"
#include "io/provenance.hpp"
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
  std::vector<int> seed_ids;  // the seed of each stored run
  std::string missing;        // the paths of the seeds not stored, "" when all are
  size_t wanted = 0;          // seeds asked for
  bool complete() const { return missing.empty(); }
  int size() const { return static_cast<int>(seeds.size()); }
};

bool file_exists(const std::string& path) { return std::ifstream(path).good(); }

// The files of some seeds of one folder: dir/seed5.csv, or dir/seed{6,7,8}.csv (the shell's braces).
std::string seed_files(const std::string& dir, const std::string& seeds) {
  return dir + "/seed" + (seeds.find(',') == std::string::npos ? seeds : "{" + seeds + "}") + ".csv";
}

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
    c.seed_ids.push_back(seed);
  }
  if (!absent.empty()) c.missing = seed_files(results_dir + "/runs/" + config, absent);
  return c;
}

// The stored runs of one set of seeds (1-5, the paper's; 1-10), each configuration read once.
// `touched` records the configurations a check reads, so that the 10-seed column can say "not
// run" when none of them has any of seeds 6-10 yet.
class Runs {
 public:
  Runs(const ClaimInputs& in, std::vector<int> seeds) : in_(in), seeds_(std::move(seeds)) {}
  const SeedCurves& operator()(const std::string& config) {
    touched.insert(config);
    auto it = cache_.find(config);
    if (it == cache_.end()) it = cache_.emplace(config, load(in_.results_dir, config, seeds_)).first;
    return it->second;
  }
  const ClaimInputs& inputs() const { return in_; }
  // Whether a configuration read since the last clear has a stored seed beyond `first` seeds.
  bool touched_has_seed_beyond(int first) const {
    for (const auto& config : touched) {
      const auto it = cache_.find(config);
      if (it != cache_.end())
        for (int id : it->second.seed_ids)
          if (id > first) return true;
    }
    return false;
  }
  std::set<std::string> touched;

 private:
  const ClaimInputs& in_;
  std::vector<int> seeds_;
  std::map<std::string, SeedCurves> cache_;
};

// ---------------------------------------------------------------------------------------------
// Per-seed quantities.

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
using Passes = std::function<bool(const ResultsTable&)>;
PerSeed final_of(const std::string& column) {
  return [column](const ResultsTable& s) { return final_value(s, column); };
}
PerSeed window_of(const std::string& column, long first, long last) {
  return [=](const ResultsTable& s) { return window_mean(s, column, first, last); };
}
PerSeed oscillation(const std::string& column) {
  return [column](const ResultsTable& s) { return oscillation_of(s, column); };
}
// Reaches `reach` and later falls below `fall`.
Passes falls_back(const std::string& column, double reach = 475, double fall = 400) {
  return [=](const ResultsTable& s) {
    const auto r = s.values(column);
    const auto first = std::find_if(r.begin(), r.end(), [&](double x) { return x >= reach; });
    return first != r.end() && *std::min_element(first, r.end()) < fall;
  };
}

std::vector<double> per_seed(const SeedCurves& c, const PerSeed& f) {
  std::vector<double> out;
  for (const auto& s : c.seeds) out.push_back(f(s));
  return out;
}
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
// Criteria.

// The values that satisfy a criterion: an interval of the real line, each end open or closed.
struct Criterion {
  double low = -INFINITY, high = INFINITY;
  bool low_open = false, high_open = false;
  bool accepts(double x) const { return (low_open ? x > low : x >= low) && (high_open ? x < high : x <= high); }
  bool rejects_all(const Interval& i) const {
    return (low_open ? i.high <= low : i.high < low) || (high_open ? i.low >= high : i.low > high);
  }
  bool decides(const Interval& i) const { return (accepts(i.low) && accepts(i.high)) || rejects_all(i); }
  double margin(double x) const {
    return std::min(std::isfinite(low) ? std::fabs(x - low) : INFINITY, std::isfinite(high) ? std::fabs(x - high) : INFINITY);
  }
};
Criterion at_least(double t) { return {t, INFINITY, false, false}; }
Criterion above(double t) { return {t, INFINITY, true, false}; }
Criterion at_most(double t) { return {-INFINITY, t, false, false}; }
Criterion below(double t) { return {-INFINITY, t, false, true}; }
Criterion between(double a, double b) { return {a, b, false, false}; }

// ---------------------------------------------------------------------------------------------
// Measurements: an estimate on every stored seed, its 95% interval, and what the interval is.

enum class Method { t, welch, exact, newcombe, bootstrap, verdict_given };
const char* method_words(Method m) {
  switch (m) {
    case Method::t: return "95% t interval";
    case Method::welch: return "95% Welch interval";
    case Method::exact: return "95% exact (Clopper-Pearson) interval";
    case Method::newcombe: return "95% Newcombe hybrid score interval (the coverage table)";
    case Method::bootstrap: return "95% expanded percentile bootstrap interval (under-covers at few seeds: the coverage tables)";
    case Method::verdict_given: return "";
  }
  return "";
}

struct Measurement {
  std::string not_run;  // non-empty: the check cannot be made, and why
  double estimate = NAN;
  Interval interval;
  Method method = Method::bootstrap;
  std::string label, detail;
  int seeds = 0;               // the fewest stored seeds of a configuration read
  int most_seeds = 0;          // the most (a verdict on groups of unequal sizes names both)
  size_t wanted = 0;           // seeds asked for
  std::string missing;         // seeds not stored (with at least two stored: a provisional verdict)
  double sd = NAN, sd_other = NAN;  // t: the seeds' standard deviation; Welch: both groups'
  int passes = 0;              // exact: how many seeds pass
  double share = NAN, share_other = NAN;  // Newcombe: each group's share
  std::string verdict;         // Method::verdict_given: the check's own verdict
  std::string unit = "seeds";  // what is sampled: seeds, or the grid's settings
};

// What a check reads: configurations, and the columns it needs in them.
struct Read {
  const SeedCurves* curves;
  std::vector<std::string> columns;
};

// Whether the reads can be measured: a "not run" measurement when not (fewer than two seeds, or
// a column that a stored run does not have yet), else one with the seeds filled in.
Measurement prepare(const std::vector<Read>& reads, int least_seeds = 2) {
  Measurement m;
  std::string missing;
  int fewest = 1 << 30;
  for (const Read& r : reads) {
    if (!r.curves->complete()) missing += (missing.empty() ? "" : "; ") + r.curves->missing;
    fewest = std::min(fewest, r.curves->size());
    m.most_seeds = std::max(m.most_seeds, r.curves->size());
    m.wanted = r.curves->wanted;
  }
  m.seeds = fewest;
  m.missing = missing;
  if (fewest < least_seeds) {  // one seed has no spread
    m.not_run = fewest == 0 ? "missing: " + missing
                            : "1 of " + std::to_string(m.wanted) + " seeds stored" + (missing.empty() ? " (a spread needs two)" : "; missing: " + missing);
    return m;
  }
  for (const Read& r : reads)
    for (const auto& column : r.columns) {
      int without = 0;
      for (const auto& s : r.curves->seeds) without += !has_column(s, column);
      if (without)
        m.not_run = std::to_string(without) + " of the " + std::to_string(r.curves->size()) + " stored runs of " +
                    r.curves->config + (without == 1 ? " has" : " have") + " no column " + column +
                    (column == "eval_end" ? " yet (it waits for the runs re-made with it)" : "");
    }
  return m;
}

// The mean over seeds of a per-seed quantity: the t interval.
Measurement mean_measure(const Read& read, const PerSeed& f, const std::string& label) {
  Measurement m = prepare({read});
  if (!m.not_run.empty()) return m;
  const auto v = per_seed(*read.curves, f);
  m.method = Method::t;
  m.estimate = mean_of(v);
  m.interval = t_interval(v);
  m.sd = std::sqrt(sample_variance(v));
  m.label = label;
  return m;
}

// mean(a) - mean(b) of per-seed quantities: Welch's interval.
Measurement welch_measure(const Read& a, const PerSeed& fa, const Read& b, const PerSeed& fb, const std::string& label,
                          const std::string& name_a, const std::string& name_b) {
  Measurement m = prepare({a, b});
  if (!m.not_run.empty()) return m;
  const auto va = per_seed(*a.curves, fa), vb = per_seed(*b.curves, fb);
  m.method = Method::welch;
  m.estimate = mean_of(va) - mean_of(vb);
  m.interval = welch_interval(va, vb);
  m.sd = std::sqrt(sample_variance(va));
  m.sd_other = std::sqrt(sample_variance(vb));
  m.label = label;
  m.detail = name_a + " " + fmt(mean_of(va)) + ", " + name_b + " " + fmt(mean_of(vb));
  return m;
}

// The share of seeds that pass: the exact interval.
Measurement share_measure(const Read& read, const Passes& pass, const std::string& label) {
  Measurement m = prepare({read});
  if (!m.not_run.empty()) return m;
  m.method = Method::exact;
  for (const auto& s : read.curves->seeds) m.passes += pass(s);
  m.estimate = static_cast<double>(m.passes) / read.curves->size();
  m.interval = clopper_pearson(m.passes, read.curves->size());
  m.label = label;
  m.detail = std::to_string(m.passes) + " of " + std::to_string(read.curves->size()) + " seeds";
  return m;
}

// Any other statistic of a draw of the seeds of `reads` (one group per read, in order): the
// expanded percentile bootstrap.
Measurement bootstrap_measure(const std::vector<Read>& reads, const std::function<double(const SeedDraw&)>& statistic,
                              const std::string& label) {
  Measurement m = prepare(reads);
  if (!m.not_run.empty()) return m;
  std::vector<int> sizes;
  for (const Read& r : reads) sizes.push_back(r.curves->size());
  m.method = Method::bootstrap;
  m.estimate = statistic(all_seeds(sizes));
  m.interval = expanded_bootstrap_interval(sizes, statistic);
  m.label = label;
  return m;
}

// ---------------------------------------------------------------------------------------------
// Verdicts, and how many seeds would decide an inconclusive one.

constexpr int kMostSeeds = 1000;  // "how many seeds" looks no further

// The number of seeds at which the interval of the statistic actually used, with the estimate
// and spread seen, would clear the criterion (0: none up to kMostSeeds).
int seeds_to_decide(const Criterion& c, const Measurement& m) {
  const double margin = c.margin(m.estimate);
  for (int n = m.seeds + 1; n <= kMostSeeds; ++n) {
    switch (m.method) {
      case Method::t:
        if (student_t_quantile(0.975, n - 1) * m.sd / std::sqrt(n) < margin) return n;
        break;
      case Method::welch: {  // n seeds of each configuration
        const double va = m.sd * m.sd, vb = m.sd_other * m.sd_other;
        if (student_t_quantile(0.975, welch_df(va, n, vb, n)) * std::sqrt((va + vb) / n) < margin) return n;
        break;
      }
      case Method::exact: {  // the share seen, kept
        const int passes = static_cast<int>(std::lround(m.estimate * n));
        if (c.decides(clopper_pearson(passes, n))) return n;
        break;
      }
      case Method::newcombe: {  // both shares seen, kept, at n seeds each
        const int a = static_cast<int>(std::lround(m.share * n)), b = static_cast<int>(std::lround(m.share_other * n));
        if (c.decides(newcombe_interval(a, n, b, n))) return n;
        break;
      }
      case Method::bootstrap: {  // the half-width shrinks about as 1/sqrt(seeds)
        const double half = (m.interval.high - m.interval.low) / 2;
        if (half * std::sqrt(static_cast<double>(m.seeds) / n) < margin) return n;
        break;
      }
      case Method::verdict_given: return 0;
    }
  }
  return 0;
}

std::string verdict_of(const Criterion& c, const Measurement& m) {
  if (!m.not_run.empty()) return kNotRun;
  if (m.method == Method::verdict_given) return m.verdict;
  std::string v;
  if (c.accepts(m.interval.low) && c.accepts(m.interval.high)) {
    v = kHolds;
  } else if (c.rejects_all(m.interval)) {
    v = kFails;
  } else {
    // ("at 5 against 1 seed": a share's comparison can stand on groups of unequal sizes, one seed
    // in one of them)
    v = std::string(kInconclusive) + " at " + (m.most_seeds > m.seeds ? std::to_string(m.most_seeds) + " against " : "") +
        std::to_string(m.seeds) + " " + (m.seeds == 1 ? m.unit.substr(0, m.unit.size() - 1) : m.unit);
    if (!std::isfinite(m.interval.high - m.interval.low)) {
      v += " (some resamples are unbounded: more seeds needed, how many is not estimated)";
    } else if (c.margin(m.estimate) == 0) {
      v += " (the estimate sits on the criterion's edge: no number of seeds decides it)";
    } else {
      const int n = seeds_to_decide(c, m);
      const std::string as = m.method == Method::exact      ? "if the share stays " + fmt(m.estimate)
                             : m.method == Method::newcombe ? "if both shares stay"
                                                            : "if the estimate and the spread stay";
      const std::string each = m.method == Method::welch || m.method == Method::newcombe ? " of each configuration" : "";
      v += n ? " (" + std::string(m.method == Method::bootstrap ? "about " : "") + std::to_string(n) + " " + m.unit + each +
                   " would decide it, " + as + ")"
             : " (none: no number of " + m.unit + " up to " + std::to_string(kMostSeeds) + " would decide it, " + as + ")";
    }
  }
  if (!m.missing.empty()) v += " (provisional: " + std::to_string(m.seeds) + " of " + std::to_string(m.wanted) + " seeds)";
  return v;
}

std::string measured_text(const Measurement& m) {
  if (!m.not_run.empty()) return m.not_run;
  std::string s = m.label + " " + fmt(m.estimate);
  if (m.method != Method::verdict_given) s += ", " + std::string(method_words(m.method)) + " " + fmt(m.interval);
  if (!m.detail.empty()) s += "; " + m.detail;
  if (!m.missing.empty()) s += "; on the stored seeds only, missing: " + m.missing;
  return s;
}

// ---------------------------------------------------------------------------------------------
// The checks: a claim is a list of rows, each its statement, its criterion (in words and as the
// set of values that satisfy it) and the function that measures it on a set of seeds.

struct Check {
  std::string claim, what, criterion;
  Criterion accepts;
  std::function<Measurement(Runs&)> measure;
  bool one_seed_grid = false;  // C5: the grid has one seed per setting, whatever the seed set
  bool five_seeds_only = false;  // L: the longer runs are planned for the paper's seeds alone
};

std::string micarl_config(const ClaimInputs& in, const std::string& env) {
  auto it = in.best.find(env);
  if (it == in.best.end()) throw std::invalid_argument("no --best setting for " + env);
  return "micarl-" + env + "-" + it->second;
}
// "etaX", the best setting's eta as a configuration's name spells it.
std::string eta_of(const ClaimInputs& in, const std::string& env) {
  const auto it = in.best_eta.find(env);
  if (it == in.best_eta.end()) throw std::invalid_argument("no best setting for " + env);
  return "eta" + it->second;
}

// The reward each algorithm is judged on: as the paper plots it (MicaRL's training reward, the
// baselines' evaluation reward), like for like on the evaluation reward, or like for like on
// eval_end (every algorithm's policy at the end of the row on the same 100 fresh episodes).
struct Quantity {
  std::string micarl_column, baseline_column, words;
};
const Quantity kPaperCurves{"reward", "eval_reward",
                            " (the paper's curves: MicaRL's training reward, the baselines' evaluation reward)"};
const Quantity kLikeForLike{"eval_reward", "eval_reward", " (each one's evaluation reward, its own protocol: not like for like, a baseline's row averages 10 evaluations)"};
const Quantity kEvalEnd{"eval_end", "eval_end",
                        " (like for like: eval_end, each policy at the row's end on the same 100 episodes)"};

// "the authors' code on this machine: final X [interval] over their N seeds; their repository's
// figure: Y" for CartPole-v1 n = 10, eta = 0.1, or "" when no anchor is stored.
std::string cartpole_anchor(const ClaimInputs& in, const std::string& column, const std::string& figure_column) {
  std::vector<double> finals;
  for (const auto& run : authors_cartpole_runs(in.anchors_dir))
    if (has_column(run, column)) finals.push_back(final_value(run, column));
  std::string text;
  if (finals.size() >= 2)
    text = "the authors' code run on this machine: " + fmt(mean_of(finals)) + " " + fmt(t_interval(finals)) + " over their " +
           std::to_string(finals.size()) + " seeds";
  const std::string figure_path = in.anchors_dir + "/authors-repository-figures/CartPole-v1.csv";
  if (file_exists(figure_path)) {
    const ResultsTable figure = read_results(figure_path, ResultsKind::any);
    if (has_column(figure, figure_column))
      text += (text.empty() ? "" : "; ") + std::string("their repository's figure: ") + fmt(final_value(figure, figure_column));
  }
  return text;
}

Measurement with_detail(Measurement m, const std::string& more) {
  if (m.not_run.empty() && !more.empty()) m.detail += (m.detail.empty() ? "" : "; ") + more;
  return m;
}

// The first row's steps at which the seed-mean curve of COLUMN reaches `level` (infinite: never).
double steps_to_reach(const SeedCurves& c, const std::vector<int>& draw, const std::string& column, double level) {
  const auto r = mean_curve(c, draw, column);
  const auto steps = c.seeds[static_cast<size_t>(draw[0])].values("steps");
  for (size_t k = 0; k < r.size(); ++k)
    if (r[k] >= level) return steps[k];
  return INFINITY;
}

// The ratio of two configurations' mean final COLUMN (a over b), on a draw.
std::function<double(const SeedDraw&)> ratio_of_finals(const SeedCurves& a, const SeedCurves& b, const std::string& column) {
  return [&a, &b, column](const SeedDraw& d) { return mean_over(a, d[0], final_of(column)) / mean_over(b, d[1], final_of(column)); };
}

// The seeds the parts rest on, in a verdict's words: "5 seeds", or "5-10 seeds" when the parts'
// environments have different numbers stored (the ten-seed column, seeds 6-10 for some only).
std::string seeds_of_parts(const std::vector<std::pair<std::string, std::pair<Criterion, Measurement>>>& parts) {
  int low = 0, high = 0;
  for (const auto& part : parts) {
    const int k = part.second.second.seeds;
    low = low == 0 ? k : std::min(low, k), high = std::max(high, k);
  }
  return low == high ? std::to_string(low) + " seeds" : std::to_string(low) + "-" + std::to_string(high) + " seeds";
}

// A check combined over environments: holds in at least `needed` of them. Its verdict is
// "holds" when that many hold, "does not hold" when too few could (holds + inconclusive <
// needed), "inconclusive" otherwise; not run when any is.
Measurement count_of(const std::vector<std::pair<std::string, std::pair<Criterion, Measurement>>>& parts, int needed) {
  Measurement m;
  m.method = Method::verdict_given;
  int holds = 0, open = 0;
  for (const auto& [name, part] : parts) {
    const std::string v = verdict_of(part.first, part.second);
    if (!part.second.not_run.empty()) {
      m.not_run = name + ": " + part.second.not_run;
      return m;
    }
    holds += v.rfind(kHolds, 0) == 0;
    open += v.rfind(kInconclusive, 0) == 0;
    m.detail += (m.detail.empty() ? "" : "; ") + name + " " + fmt(part.second.estimate) + " " + fmt(part.second.interval) +
                " (" + v.substr(0, v.find(" (")) + ")";
    m.seeds = part.second.seeds;
  }
  m.estimate = holds;
  m.label = "holds in";
  m.verdict = holds >= needed ? kHolds
              : holds + open < needed ? kFails
                                      : std::string(kInconclusive) + " at " + seeds_of_parts(parts) + " (" +
                                            std::to_string(holds) + " hold, " + std::to_string(open) + " inconclusive)";
  m.label = "environments where it holds:";
  return m;
}

// ---- C1, CartPole-v1 ------------------------------------------------------------------------

// The relative difference (MicaRL's final - DQN's) / |DQN's|: "about as good as DQN".
Measurement as_good_as_dqn(Runs& runs, const std::string& env, const Quantity& q) {
  const SeedCurves &m = runs(micarl_config(runs.inputs(), env)), &dqn = runs("dqn-" + env);
  const std::string mc = q.micarl_column, bc = q.baseline_column;
  Measurement out = bootstrap_measure({{&m, {mc}}, {&dqn, {bc}}}, [&m, &dqn, mc, bc](const SeedDraw& d) {
    const double a = mean_over(m, d[0], final_of(mc)), b = mean_over(dqn, d[1], final_of(bc));
    return (a - b) / std::fabs(b);
  }, "relative difference");
  if (out.not_run.empty())
    out.detail = "MicaRL " + fmt(mean_of(per_seed(m, final_of(mc)))) + ", DQN " + fmt(mean_of(per_seed(dqn, final_of(bc))));
  return out;
}
Measurement better_than(Runs& runs, const std::string& env, const std::string& baseline, const Quantity& q) {
  const SeedCurves &m = runs(micarl_config(runs.inputs(), env)), &b = runs(baseline + "-" + env);
  const std::string name = baseline == "dqn" ? "DQN" : "A2C";
  Measurement out = welch_measure({&m, {q.micarl_column}}, final_of(q.micarl_column), {&b, {q.baseline_column}},
                                  final_of(q.baseline_column), "difference", "MicaRL", name);
  if (out.not_run.empty()) {
    const Comparison c = compare_seeds(per_seed(m, final_of(q.micarl_column)), per_seed(b, final_of(q.baseline_column)));
    out.detail += "; P(MicaRL > " + name + ") " + fmt(c.improvement) + " " + fmt(c.improvement_interval) + " (bootstrap)";
  }
  return out;
}
Measurement oscillates_less(Runs& runs, const std::string& env, const std::string& baseline, const Quantity& q) {
  const SeedCurves &m = runs(micarl_config(runs.inputs(), env)), &b = runs(baseline + "-" + env);
  return welch_measure({&m, {q.micarl_column}}, oscillation(q.micarl_column), {&b, {q.baseline_column}},
                       oscillation(q.baseline_column), "difference", "MicaRL", baseline == "dqn" ? "DQN" : "A2C");
}
Measurement loss_ratio(Runs& runs, const std::string& env, const std::string& baseline) {
  const SeedCurves &m = runs(micarl_config(runs.inputs(), env)), &b = runs(baseline + "-" + env);
  Measurement out = bootstrap_measure({{&m, {"loss"}}, {&b, {"loss"}}}, ratio_of_finals(m, b, "loss"), "ratio");
  if (out.not_run.empty())
    out.detail = "MicaRL " + fmt(mean_of(per_seed(m, final_of("loss")))) + ", " + (baseline == "dqn" ? "DQN " : "A2C ") +
                 fmt(mean_of(per_seed(b, final_of("loss"))));
  return out;
}

const std::string kDifferenceBelowZero = "MicaRL's - DQN's < 0";

void add_c1(std::vector<Check>& t, const ClaimInputs& in) {
  const std::string env = "CartPole-v1", m = micarl_config(in, env);
  for (const Quantity& q : {kPaperCurves, kLikeForLike}) {
    const std::string column = q.micarl_column, which = column == "reward" ? "training" : "evaluation";
    t.push_back({"C1", "CartPole: MicaRL reaches 500 after a brief phase (its " + which + " reward)",
                 "final reward (mean of the last 10 rows, mean over seeds) >= 475", at_least(475), [m, column](Runs& r) {
                   return mean_measure({&r(m), {column}}, final_of(column), "final reward");
                 }});
    // "Brief": within the first quarter of the 1M steps, the longest phase that leaves the run
    // mostly at 500, as the paper's Fig. 3 shows it.
    t.push_back({"C1", "CartPole: the phase before MicaRL reaches 500 is brief (its " + which + " reward)",
                 "steps until the seed-mean curve first reaches 475 <= 250 000 (a quarter of the run; never: inf)",
                 at_most(250000), [m, column](Runs& r) {
                   const SeedCurves& c = r(m);
                   return bootstrap_measure({{&c, {column}}}, [&c, column](const SeedDraw& d) {
                     return steps_to_reach(c, d[0], column, 475);
                   }, "steps to 475");
                 }});
    t.push_back({"C1", "CartPole: MicaRL then stays at 500 (its " + which + " reward)",
                 "the seed-mean curve never falls below 450 after its first row >= 475 (no such row: -inf)", at_least(450),
                 [m, column](Runs& r) {
                   const SeedCurves& c = r(m);
                   return bootstrap_measure({{&c, {column}}}, [&c, column](const SeedDraw& d) {
                     const auto v = mean_curve(c, d[0], column);
                     const auto first = std::find_if(v.begin(), v.end(), [](double x) { return x >= 475; });
                     return first == v.end() ? -INFINITY : *std::min_element(first, v.end());
                   }, "lowest once at 475 or more:");
                 }});
  }
  t.push_back({"C1", "CartPole: MicaRL's Bellman residual falls to about 1e-3", "final loss <= 1e-2 (within a factor 10 of 1e-3)",
               at_most(1e-2), [m](Runs& r) {
                 return with_detail(mean_measure({&r(m), {"loss"}}, final_of("loss"), "final loss"),
                                    cartpole_anchor(r.inputs(), "loss", "loss_MicaRL"));
               }});
  // "Far below": an order of magnitude, what a log-scale loss plot shows as far.
  for (const std::string& baseline : in.baselines)
    t.push_back({"C1", "CartPole: MicaRL's residual is far below " + std::string(baseline == "dqn" ? "DQN's" : "A2C's") + " loss",
                 "MicaRL's mean final loss / the baseline's <= 0.1 (an order of magnitude; the losses measure different "
                 "things, Sec. 4)",
                 at_most(0.1), [env, baseline](Runs& r) { return loss_ratio(r, env, baseline); }});
  t.push_back({"C1", "CartPole: the KL between successive MicaRL policies goes to zero",
               "final KL <= 5% of the largest row of the seed-mean KL curve", at_most(0.05), [m](Runs& r) {
                 const SeedCurves& c = r(m);
                 return bootstrap_measure({{&c, {"kl"}}}, [&c](const SeedDraw& d) {
                   const auto kl = mean_curve(c, d[0], "kl");
                   return mean_over(c, d[0], final_of("kl")) / *std::max_element(kl.begin(), kl.end());
                 }, "final KL / largest");
               }});
  t.push_back({"C1", "CartPole: MicaRL's normalised entropy stays high, about 0.65", "final normalised entropy in [0.5, 0.8]",
               between(0.5, 0.8), [m](Runs& r) {
                 return with_detail(mean_measure({&r(m), {"entropy"}}, final_of("entropy"), "final entropy"),
                                    cartpole_anchor(r.inputs(), "entropy", "entropy_MicaRL"));
               }});
  t.push_back({"C1", "CartPole: A2C's entropy is even higher than MicaRL's", "A2C's final entropy - MicaRL's > 0", above(0),
               [m](Runs& r) {
                 return welch_measure({&r("a2c-CartPole-v1"), {"entropy"}}, final_of("entropy"), {&r(m), {"entropy"}},
                                      final_of("entropy"), "difference", "A2C", "MicaRL");
               }});
  // "Reach 500 at times but oscillate": a seed either falls back or not, so the share of seeds.
  for (const Quantity& q : {kLikeForLike, kEvalEnd}) {
    const std::string column = q.baseline_column, words = column == "eval_end" ? " (eval_end)" : "";
    for (const std::string& baseline : in.baselines) {
      const std::string name = baseline == "dqn" ? "DQN" : "A2C", config = baseline + "-" + env;
      t.push_back({"C1", "CartPole: " + name + " reaches 500 at times but oscillates" + words,
                   "share of seeds whose " + std::string(column == "eval_end" ? "eval_end" : "evaluation reward") + " reaches >= 475 and later falls below 400 > 1/2", above(0.5),
                   [config, column](Runs& r) { return share_measure({&r(config), {column}}, falls_back(column), "share of seeds"); }});
    }
    t.push_back({"C1", "CartPole: MicaRL does not fall back like them" + std::string(column == "eval_end" ? kEvalEnd.words : " (its evaluation reward, its own protocol)"),
                 "share of seeds whose " + std::string(column == "eval_end" ? "eval_end" : "evaluation reward") +
                     " reaches >= 475 and later falls below 400 < 1/2",
                 below(0.5),
                 [m, column](Runs& r) { return share_measure({&r(m), {column}}, falls_back(column), "share of seeds"); }});
  }
  for (const std::string& baseline : in.baselines) {
    const std::string name = baseline == "dqn" ? "DQN" : "A2C", config = baseline + "-" + env;
    t.push_back({"C1", "CartPole: " + name + " does not keep 500 on average", "mean final evaluation reward < 475", below(475),
                 [config](Runs& r) { return mean_measure({&r(config), {"eval_reward"}}, final_of("eval_reward"), "final reward"); }});
  }
  for (const Quantity& q : {kPaperCurves, kEvalEnd})
    for (const std::string& baseline : in.baselines)
      t.push_back({"C1", "CartPole: MicaRL achieves the best results, above " + std::string(baseline == "dqn" ? "DQN" : "A2C") + q.words,
                   "MicaRL's final reward - the baseline's > 0", above(0),
                   [env, baseline, q](Runs& r) { return better_than(r, env, baseline, q); }});
  for (const Quantity& q : {kPaperCurves, kEvalEnd})
    for (const std::string& baseline : in.baselines)
      t.push_back({"C1", "CartPole: MicaRL oscillates less than " + std::string(baseline == "dqn" ? "DQN" : "A2C") + q.words,
                   "mean over seeds of a seed curve's std over its last 50 rows: MicaRL's - the baseline's < 0", below(0),
                   [env, baseline, q](Runs& r) { return oscillates_less(r, env, baseline, q); }});
}

// ---- C2, Acrobot-v1 and Pendulum-v1 ---------------------------------------------------------
// The paper's statements on each of the two environments (the same ones, but for the loss).

void add_c2_env(std::vector<Check>& t, const ClaimInputs& in, const std::string& env) {
  {
    for (const Quantity& q : {kPaperCurves, kLikeForLike, kEvalEnd}) {
      t.push_back({"C2", env + ": MicaRL about as good as DQN" + q.words, "(MicaRL's final reward - DQN's) / |DQN's| >= -10%",
                   at_least(-0.1), [env, q](Runs& r) { return as_good_as_dqn(r, env, q); }});
      t.push_back({"C2", env + ": MicaRL clearly better than A2C" + q.words,
                   "MicaRL's final reward - A2C's > 0, with the whole interval", above(0),
                   [env, q](Runs& r) { return better_than(r, env, "a2c", q); }});
      t.push_back({"C2", env + ": MicaRL oscillates less than DQN" + q.words,
                   "mean over seeds of a seed curve's std over its last 50 rows: " + kDifferenceBelowZero, below(0),
                   [env, q](Runs& r) { return oscillates_less(r, env, "dqn", q); }});
    }
    for (const Quantity& q : {kPaperCurves, kEvalEnd})
      t.push_back({"C2", env + ": MicaRL oscillates less than A2C" + q.words,
                   "mean over seeds of a seed curve's std over its last 50 rows: MicaRL's - A2C's < 0", below(0),
                   [env, q](Runs& r) { return oscillates_less(r, env, "a2c", q); }});
    const std::string m = micarl_config(in, env);
    t.push_back({"C2", env + ": a Bellman error persists as the network grows",
                 "MicaRL's final loss / its mean loss over rows 11-20 >= 0.25", at_least(0.25), [m](Runs& r) {
                   const SeedCurves& c = r(m);
                   return bootstrap_measure({{&c, {"loss"}}}, [&c](const SeedDraw& d) {
                     return mean_over(c, d[0], final_of("loss")) / mean_over(c, d[0], window_of("loss", 10, 20));
                   }, "ratio");
                 }});
    if (env == "Acrobot-v1")
      t.push_back({"C2", env + ": MicaRL's and DQN's loss curves are very similar",
                   "MicaRL's mean final loss / DQN's in [0.5, 2] (within a factor 2)", between(0.5, 2),
                   [env](Runs& r) { return loss_ratio(r, env, "dqn"); }});
    else
      t.push_back({"C2", env + ": MicaRL fits the loss much better than DQN",
                   "MicaRL's mean final loss / DQN's <= 0.1 (an order of magnitude, as C1's \"far below\")", at_most(0.1),
                   [env](Runs& r) { return loss_ratio(r, env, "dqn"); }});
  }
}

void add_c2(std::vector<Check>& t, const ClaimInputs& in) {
  add_c2_env(t, in, "Acrobot-v1");
  add_c2_env(t, in, "Pendulum-v1");
}

// ---- C3, MountainCar-v0 ---------------------------------------------------------------------

// A seed learns nothing when its final return stays at -199 or below (-200 is every step's -1
// for 200 steps); a seed learns when its final return is above -190. The outcomes have two
// modes (a seed learns or it does not), so each check is the share of seeds on one side, with
// its exact interval, against a majority.
Passes final_at_most(const std::string& column, double line) {
  return [=](const ResultsTable& s) { return final_value(s, column) <= line; };
}
Passes final_above(const std::string& column, double line) {
  return [=](const ResultsTable& s) { return final_value(s, column) > line; };
}
Passes entropy_always_at_least(double line) {
  return [=](const ResultsTable& s) {
    const auto e = s.values("entropy");
    return std::all_of(e.begin(), e.end(), [&](double x) { return x >= line; });
  };
}

Measurement grid_not_run(const std::string& missing);  // (with the grid's checks, below)

void add_c3(std::vector<Check>& t, const ClaimInputs& in) {
  const std::string env = "MountainCar-v0", base = micarl_config(in, env);
  for (const std::string& m : {base, base + "-envs1"}) {
    const std::string sampling = m == base ? "" : " (--envs 1, the authors' sampling)";
    t.push_back({"C3", "MountainCar: MicaRL learns nothing" + sampling,
                 "share of seeds whose final reward <= -199 (learns nothing) > 1/2", above(0.5),
                 [m](Runs& r) { return share_measure({&r(m), {"reward"}}, final_at_most("reward", -199), "share of seeds"); }});
    t.push_back({"C3", "MountainCar: MicaRL's entropy stays near 1" + sampling,
                 "share of seeds whose final normalised entropy >= 0.95 > 1/2", above(0.5), [m](Runs& r) {
                   return share_measure({&r(m), {"entropy"}}, [](const ResultsTable& s) { return final_value(s, "entropy") >= 0.95; },
                                        "share of seeds");
                 }});
  }
  t.push_back({"C3", "MountainCar: MicaRL's policies at all iterations are close to uniform",
               "share of seeds whose normalised entropy is >= 0.95 at every row > 1/2", above(0.5),
               [base](Runs& r) { return share_measure({&r(base), {"entropy"}}, entropy_always_at_least(0.95), "share of seeds"); }});
  t.push_back({"C3", "MountainCar: A2C learns nothing", "share of seeds whose final evaluation reward <= -199 > 1/2", above(0.5),
               [](Runs& r) {
                 return share_measure({&r("a2c-MountainCar-v0"), {"eval_reward"}}, final_at_most("eval_reward", -199), "share of seeds");
               }});
  t.push_back({"C3", "MountainCar: DQN does learn", "share of seeds whose final evaluation reward > -190 > 1/2", above(0.5),
               [](Runs& r) {
                 return share_measure({&r("dqn-MountainCar-v0"), {"eval_reward"}}, final_above("eval_reward", kMountainCarLearnsAbove), "share of seeds");
               }});
  // "The results for all the other hyperparameters are very similar": the grid at E = 64 (the E
  // the paper kept), one seed per setting, a setting learning or not.
  t.push_back({"C3", "MountainCar: MicaRL's results for all other settings of n and eta are very similar (learn nothing)",
               "share of the grid's " + std::to_string(in.sweep_n.size() * in.sweep_eta.size()) + " (n, eta) settings at E = " +
                   std::to_string(in.paper_epochs) + " (seed " + std::to_string(in.sweep_seed) + " each) whose final reward <= -199 > 1/2",
               above(0.5),
               [env](Runs& r) {
                 Measurement m;
                 std::string missing;
                 for (int n : r.inputs().sweep_n)
                   for (const auto& eta : r.inputs().sweep_eta) {
                     const SeedCurves c = load(r.inputs().results_dir, sweep_config(env, n, eta, r.inputs().paper_epochs),
                                               {r.inputs().sweep_seed});
                     if (!c.complete()) {
                       missing = c.missing;
                       continue;
                     }
                     m.passes += final_value(c.seeds.front(), "reward") <= -199;
                     ++m.seeds;
                   }
                 if (!missing.empty()) return grid_not_run(missing);
                 if (m.seeds == 0) return grid_not_run("the grid (the registry gives none)");
                 m.method = Method::exact;
                 m.unit = "settings";
                 m.estimate = static_cast<double>(m.passes) / m.seeds;
                 m.interval = clopper_pearson(m.passes, m.seeds);
                 m.label = "share of settings";
                 m.detail = std::to_string(m.passes) + " of " + std::to_string(m.seeds) + " settings";
                 return m;
               }, true});
}

// ---- C4, the n of Fig. 5 (the appendix: 10, 20, 50) -----------------------------------------
// The criteria compare three values of n (the registry's figure_n, smallest first).

void add_c4(std::vector<Check>& t, const ClaimInputs& in) {
  if (in.figure_n.empty()) return;  // (no registry: --best alone)
  if (in.figure_n.size() != 3) throw std::invalid_argument("claims: C4 compares three n (the registry's figure_n)");
  for (const std::string& env : in.envs) {
    const std::string eta = eta_of(in, env);
    std::vector<std::string> configs, names;
    std::string n_words;  // the n, comma-separated
    for (int n : in.figure_n) {
      configs.push_back("micarl-" + env + "-n" + std::to_string(n) + "-" + eta);
      names.push_back("n" + std::to_string(n));
      n_words += (n_words.empty() ? "" : ", ") + std::to_string(n);
    }
    // The three configurations' means of f on a draw, and on every stored seed in words.
    auto by_n = [configs, names](Runs& r, const PerSeed& f, const std::string& column, const std::string& label,
                                 const std::function<double(const std::vector<double>&)>& combine) {
      const SeedCurves &a = r(configs[0]), &b = r(configs[1]), &c = r(configs[2]);
      Measurement m = bootstrap_measure({{&a, {column}}, {&b, {column}}, {&c, {column}}}, [&a, &b, &c, f, combine](const SeedDraw& d) {
        return combine({mean_over(a, d[0], f), mean_over(b, d[1], f), mean_over(c, d[2], f)});
      }, label);
      if (m.not_run.empty())
        m.detail = names[0] + " " + fmt(mean_of(per_seed(a, f))) + ", " + names[1] + " " + fmt(mean_of(per_seed(b, f))) + ", " +
                   names[2] + " " + fmt(mean_of(per_seed(c, f)));
      return m;
    };
    if (env != "MountainCar-v0")
      t.push_back({"C4", env + ": larger n learns faster at first",
                   "mean reward over the first 10 rows increases with n: min(n20 - n10, n50 - n20) > 0", above(0),
                   [by_n](Runs& r) {
                     return by_n(r, window_of("reward", 0, 10), "reward", "smaller step",
                                 [](const std::vector<double>& v) { return std::min(v[1] - v[0], v[2] - v[1]); });
                   }});
    t.push_back({"C4", env + ": final rewards about the same for n = " + n_words,
                 "spread of the three final rewards / their mean magnitude <= 10%", at_most(0.1), [by_n](Runs& r) {
                   return by_n(r, final_of("reward"), "reward", "relative spread", [](const std::vector<double>& v) {
                     const double spread = *std::max_element(v.begin(), v.end()) - *std::min_element(v.begin(), v.end());
                     return spread / ((std::fabs(v[0]) + std::fabs(v[1]) + std::fabs(v[2])) / 3);
                   });
                 }});
    const std::string n50 = configs[2];
    t.push_back({"C4", env + ": the Bellman residual may grow with time for larger n (n = 50)",
                 "n = 50: final loss / its mean loss over rows 11-20 > 1.5", above(1.5), [n50](Runs& r) {
                   const SeedCurves& c = r(n50);
                   return bootstrap_measure({{&c, {"loss"}}}, [&c](const SeedDraw& d) {
                     return mean_over(c, d[0], final_of("loss")) / mean_over(c, d[0], window_of("loss", 10, 20));
                   }, "ratio");
                 }});
  }
}

// ---- C5, the grid of Sec. 4 -----------------------------------------------------------------

// Seed 1's final reward at every setting of the grid, or the first missing path.
struct Grid {
  std::map<std::string, double> final_reward;
  std::string missing;
  double at(const std::string& env, int n, const std::string& eta, int e) const {
    return final_reward.at(env + "/" + std::to_string(n) + "/" + eta + "/" + std::to_string(e));
  }
};
Grid load_grid(const ClaimInputs& in) {
  Grid g;
  if (in.sweep_n.empty() || in.sweep_eta.empty() || in.sweep_epochs.empty()) g.missing = "the grid (the registry gives none)";
  for (const auto& env : in.envs)
    for (int n : in.sweep_n)
      for (const auto& eta : in.sweep_eta)
        for (int e : in.sweep_epochs) {
          const SeedCurves c = load(in.results_dir, sweep_config(env, n, eta, e), {in.sweep_seed});
          if (!c.complete()) {
            g.missing = c.missing;
            continue;
          }
          g.final_reward[env + "/" + std::to_string(n) + "/" + eta + "/" + std::to_string(e)] = final_value(c.seeds[0], "reward");
        }
  return g;
}
// A grid check before the sweep is complete: `missing` names a run it lacks.
Measurement grid_not_run(const std::string& missing) {
  Measurement m;
  m.not_run = "the sweep is not complete (for example " + missing + " is missing): run `make sweep`";
  return m;
}

Measurement eta_against_n(Runs& r) {
  const Grid g = load_grid(r.inputs());
  if (!g.missing.empty()) return grid_not_run(g.missing);
  Measurement m;
  m.method = Method::verdict_given;
  int eta_wins = 0;
  const ClaimInputs& in = r.inputs();
  const int e = in.paper_epochs;
  for (const auto& env : in.envs) {
    double by_eta = 0, by_n = 0;
    for (int n : in.sweep_n) {
      double lo = INFINITY, hi = -INFINITY;
      for (const auto& eta : in.sweep_eta) lo = std::min(lo, g.at(env, n, eta, e)), hi = std::max(hi, g.at(env, n, eta, e));
      by_eta += (hi - lo) / static_cast<double>(in.sweep_n.size());
    }
    for (const auto& eta : in.sweep_eta) {
      double lo = INFINITY, hi = -INFINITY;
      for (int n : in.sweep_n) lo = std::min(lo, g.at(env, n, eta, e)), hi = std::max(hi, g.at(env, n, eta, e));
      by_n += (hi - lo) / static_cast<double>(in.sweep_eta.size());
    }
    m.detail += env + ": eta " + fmt(by_eta) + " vs n " + fmt(by_n) + "; ";
    eta_wins += by_eta > by_n;
  }
  m.detail += std::to_string(eta_wins) + " of 4 environments; no interval (one seed per setting)";
  m.label = "environments where eta matters more:";
  m.estimate = eta_wins;
  m.verdict = std::string(eta_wins >= 3 ? kHolds : kFails) + " (estimate only: one seed per setting)";
  return m;
}

Measurement epochs_similar(Runs& r) {
  const EpochGrid g = epoch_grid(r.inputs());
  if (!g.complete) return grid_not_run(g.missing);
  std::string per_env;
  for (const auto& [env, count] : g.differ_by_env) per_env += (per_env.empty() ? "" : ", ") + env + " " + std::to_string(count);
  const int cells = static_cast<int>(g.relative.size());
  const std::vector<double>& relative = g.relative;
  Measurement m;
  m.method = Method::bootstrap;
  m.unit = "settings";
  m.seeds = cells;
  m.estimate = median_of(relative);
  m.interval = expanded_bootstrap_interval({cells}, [&](const SeedDraw& d) { return median_of(pick(relative, d[0])); });
  m.label = "median relative difference";
  m.detail = "the interval resamples the " + std::to_string(cells) + " settings; " + std::to_string(g.differ) + " of the " +
             std::to_string(cells) + " settings differ by more than 10% (" + per_env + "); on MountainCar-v0 " +
             std::to_string(g.learn_64_only) + " learn (final > -199) at E = 64 only, " + std::to_string(g.learn_128_only) +
             " at E = 128 only";
  return m;
}

// The paper "reports separately for each environment the best choice of n and eta": at E = 64,
// how far the grid's best setting ends above the paper's (seed 1 each).
Measurement reported_setting_best(Runs& r) {
  const Grid g = load_grid(r.inputs());
  if (!g.missing.empty()) return grid_not_run(g.missing);
  Measurement m;
  m.method = Method::verdict_given;
  int within = 0;
  const ClaimInputs& in = r.inputs();
  const int e = in.paper_epochs;
  for (const auto& env : in.envs) {
    const auto best = in.best.find(env);
    if (best == in.best.end()) continue;
    const std::string setting = best->second;  // nN-etaX
    const int n = in.best_n.at(env);
    const std::string eta = in.best_eta.at(env);
    if (std::find(in.sweep_eta.begin(), in.sweep_eta.end(), eta) == in.sweep_eta.end()) continue;
    const double mine = g.at(env, n, eta, e);
    double most = mine;
    for (int k : in.sweep_n)
      for (const auto& x : in.sweep_eta) most = std::max(most, g.at(env, k, x, e));
    const double gap = (most - mine) / std::max(1e-9, std::fabs(mine));
    within += gap <= 0.1;
    m.detail += (m.detail.empty() ? "" : "; ") + env + " " + setting + " " + fmt(mine) + ", the grid's best " + fmt(most) +
                " (" + fmt(100 * gap) + "% above)";
  }
  m.estimate = within;
  m.label = "environments within 10% of the grid's best:";
  m.detail += "; no interval (one seed per setting)";
  m.verdict = std::string(within == static_cast<int>(in.envs.size()) ? kHolds : kFails) + " (estimate only: one seed per setting)";
  return m;
}

void add_c5(std::vector<Check>& t, const ClaimInputs&) {
  t.push_back({"C5", "MicaRL is more sensitive to eta than to n",
               "per environment, over the sweep at E = 64: mean over n of the final-reward range across eta exceeds the "
               "mean over eta of the range across n, in at least 3 of 4 environments",
               at_least(3), eta_against_n, true});
  t.push_back({"C5", "E = 64 and E = 128 give similar results",
               "median over (env, n, eta) of |final(E=128) - final(E=64)| / |final(E=64)| <= 10%", at_most(0.1), epochs_similar,
               true});
  t.push_back({"C5", "The reported n and eta are each environment's best",
               "in each environment, no setting of the grid at E = 64 ends more than 10% (of |final|) above the paper's "
               "setting (seed 1 each)",
               at_least(4), reported_setting_best, true});
}

// ---- C6, Sec. 4's statements over all environments ------------------------------------------

void add_c6(std::vector<Check>& t, const ClaimInputs& in) {
  const std::vector<std::string> envs = in.envs;
  for (const Quantity& q : {kPaperCurves, kEvalEnd}) {
    t.push_back({"C6", "MicaRL is superior or comparable to DQN on three of the four environments" + q.words,
                 "the C2 check \"about as good as DQN\" ((MicaRL - DQN) / |DQN| >= -10%) holds in at least 3 of 4 environments",
                 at_least(3), [envs, q](Runs& r) {
                   std::vector<std::pair<std::string, std::pair<Criterion, Measurement>>> parts;
                   for (const auto& env : envs) parts.push_back({env, {at_least(-0.1), as_good_as_dqn(r, env, q)}});
                   return count_of(parts, 3);
                 }});
    t.push_back({"C6", "MicaRL is in general more stable than both A2C and DQN" + q.words,
                 "its oscillation (std over the last 50 rows) is below DQN's and below A2C's (Welch, both) in at least 3 of 4 "
                 "environments",
                 at_least(3), [envs, q, baselines = in.baselines](Runs& r) {
                   std::vector<std::pair<std::string, std::pair<Criterion, Measurement>>> parts;
                   for (const auto& env : envs)
                     for (const std::string& b : baselines)
                       parts.push_back({env + " vs " + (b == "dqn" ? "DQN" : "A2C"), {below(0), oscillates_less(r, env, b, q)}});
                   // An environment counts when both of its comparisons hold.
                   Measurement all = count_of(parts, 2 * 3);
                   if (!all.not_run.empty()) return all;
                   int holds = 0, open = 0;
                   for (size_t k = 0; k < parts.size(); k += 2) {
                     const std::string a = verdict_of(parts[k].second.first, parts[k].second.second),
                                       b = verdict_of(parts[k + 1].second.first, parts[k + 1].second.second);
                     const bool fa = a.rfind(kFails, 0) == 0, fb = b.rfind(kFails, 0) == 0;
                     holds += a.rfind(kHolds, 0) == 0 && b.rfind(kHolds, 0) == 0;
                     open += !fa && !fb && !(a.rfind(kHolds, 0) == 0 && b.rfind(kHolds, 0) == 0);
                   }
                   all.estimate = holds;
                   all.verdict = holds >= 3 ? kHolds
                                 : holds + open < 3 ? kFails
                                                    : std::string(kInconclusive) + " at " + seeds_of_parts(parts) + " (" +
                                                          std::to_string(holds) + " hold, " + std::to_string(open) + " inconclusive)";
                   return all;
                 }});
  }
  t.push_back({"C6", "The final architecture holds I x n hidden units (I = 100 iterations)",
               "every stored seed's last row has hidden = 100 n, in each of the paper's MicaRL configurations", at_least(1),
               [envs](Runs& r) {
                 Measurement m;
                 m.method = Method::verdict_given;
                 int right = 0, all = 0;
                 for (const auto& env : envs) {
                   const std::string config = micarl_config(r.inputs(), env);
                   const SeedCurves& c = r(config);
                   const int n = r.inputs().best_n.at(env);
                   for (const auto& s : c.seeds) ++all, right += s.values("hidden").back() == 100.0 * n;
                   if (c.seeds.empty()) m.not_run = "missing: " + c.missing;
                 }
                 m.estimate = all ? static_cast<double>(right) / all : NAN;
                 m.label = "share of runs";
                 m.detail = std::to_string(right) + " of " + std::to_string(all) + " runs; exact (no sampling: the network's size)";
                 m.verdict = right == all ? kHolds : kFails;
                 return m;
               }});
}

// ---- A, the authors' own code against this package --------------------------------------------

}  // namespace

std::string runs_in_progress_words(const std::vector<RunInProgress>& runs, bool mountain_car) {
  std::string text;
  for (const auto& run : runs) {
    text += (text.empty() ? "" : "; ") + std::string("seed ") + std::to_string(run.seed);
    const auto rewards = run.column("reward");
    if (rewards.empty()) {
      text += " (a checkpoint)";
      continue;
    }
    text += " at iteration " + std::to_string(rewards.size()) + " (reward " + fmt(rewards.back()) + " at its last row";
    if (mountain_car) {
      const long first = first_row_above(rewards, kMountainCarLearnsAbove);
      text += first ? ", above -190 from iteration " + std::to_string(first) : ", never above -190 so far";
    }
    text += ")";
  }
  return text;
}

namespace {

// Their runs (`make authors-runs`): results/authors/authors-ENV-nN-etaETA/seedK.csv, the seeds of
// their own grid, whichever are stored. `in_progress`: the seeds with only a checkpoint so far
// (never counted in a verdict; their rows so far are quoted).
struct AuthorsRuns {
  std::string env;  // Gymnasium's id
  SeedCurves curves;
  std::vector<RunInProgress> in_progress;
};
AuthorsRuns load_authors(const ClaimInputs& in, const std::string& env, int n, const std::string& eta) {
  AuthorsRuns a;
  a.env = env;
  const std::string config = authors_config(env, n, eta), dir = in.results_dir + "/authors/" + config;
  a.curves.config = dir;
  if (std::filesystem::is_directory(dir)) {
    for (const auto& [seed, path] : seed_files_in(dir)) {
      a.curves.seeds.push_back(read_results(path, ResultsKind::any));
      a.curves.seed_ids.push_back(seed);
    }
  }
  a.in_progress = runs_in_progress(dir);
  // Wanted: the seeds the registry's authors_plan gives this setting (and any other stored).
  const std::vector<int> not_stored = authors_seeds_not_stored(in, config, a.curves.seed_ids);
  std::string absent;
  for (int seed : not_stored) absent += (absent.empty() ? "" : ",") + std::to_string(seed);
  a.curves.wanted = a.curves.seeds.size() + not_stored.size();
  if (!absent.empty())
    a.curves.missing = seed_files(dir, absent) + " (make authors-runs)";
  else if (a.curves.seeds.empty())
    a.curves.missing = dir + "/seedK.csv (make authors-runs)";
  return a;
}
std::string in_progress_words(const AuthorsRuns& a) {
  if (a.in_progress.empty()) return "";
  return "; of theirs in progress, not counted: " + runs_in_progress_words(a.in_progress, a.env == "MountainCar-v0");
}

// A MountainCar seed learns when its final reward is above kMountainCarLearnsAbove (as C3); the
// first iteration whose reward is above it, per seed: "seed 3 from iteration 57, seed 1 not".
bool learns(const ResultsTable& seed) { return final_value(seed, "reward") > kMountainCarLearnsAbove; }
std::string learning_iterations(const SeedCurves& c) {
  std::string text;
  for (size_t k = 0; k < c.seeds.size(); ++k)
    text += (text.empty() ? "" : ", ") + std::string("seed ") + std::to_string(c.seed_ids[k]) +
            (learns(c.seeds[k]) ? " from iteration " + std::to_string(first_row_above(c.seeds[k], "reward", kMountainCarLearnsAbove))
                                : " not");
  return text;
}

// Ours - theirs in the share of seeds that learn MountainCar: Newcombe's interval (at five seeds
// against five it cannot be narrower than about +-0.4, so agreement within one seed in five is
// never shown; a disagreement of 5 of 5 against 0 of 5 is).
Measurement learns_as_often(const SeedCurves& ours, const AuthorsRuns& theirs) {
  // A share needs no spread: one stored seed gives a (provisional) interval.
  Measurement m = prepare({{&ours, {"reward"}}, {&theirs.curves, {"reward"}}}, 1);
  if (!m.not_run.empty()) {
    m.not_run += in_progress_words(theirs);  // how far their runs are, while too few are stored
    return m;
  }
  int a = 0, b = 0;
  for (const auto& s : ours.seeds) a += learns(s);
  for (const auto& s : theirs.curves.seeds) b += learns(s);
  m.method = Method::newcombe;
  m.share = static_cast<double>(a) / ours.size();
  m.share_other = static_cast<double>(b) / theirs.curves.size();
  m.estimate = m.share - m.share_other;
  m.interval = newcombe_interval(a, ours.size(), b, theirs.curves.size());
  m.label = "difference of shares";
  m.detail = "ours " + std::to_string(a) + " of " + std::to_string(ours.size()) + " (" + learning_iterations(ours) +
             "); theirs " + std::to_string(b) + " of " + std::to_string(theirs.curves.size()) + " (" +
             learning_iterations(theirs.curves) + ")";
  // Groups of other sizes than the coverage table's: the interval's exact coverage at these.
  if (ours.size() != kCoverageSeeds || theirs.curves.size() != kCoverageSeeds) {
    const ShareCoverage c = newcombe_coverage(ours.size(), theirs.curves.size());
    m.detail += "; Newcombe's exact coverage at " + std::to_string(ours.size()) + " against " +
                std::to_string(theirs.curves.size()) + (theirs.curves.size() == 1 ? " seed" : " seeds") + ": at least " +
                fmt(100 * c.equal_shares) + "% when both shares are equal, " + fmt(100 * c.any_shares) +
                "% over all pairs (shares 0.05 to 0.95)";
  }
  m.detail += in_progress_words(theirs);  // (last: the article's \inprogress reads to the end)
  return m;
}

// (ours - theirs) / |theirs| of the mean reward over rows [first, last) (0-based; last 0: the
// final rows), as C2's "about as good as DQN": Welch's interval of the difference over |their
// mean| (their mean taken as exact). Welch rather than a bootstrap: with two seeds of theirs a
// bootstrap of two values covers far below its level, while Welch's t widens with the few
// degrees of freedom.
Measurement same_reward(const SeedCurves& ours, const AuthorsRuns& theirs, long first, long last) {
  const PerSeed f = last == 0 ? final_of("reward") : window_of("reward", first, last);
  Measurement m = welch_measure({&ours, {"reward"}}, f, {&theirs.curves, {"reward"}}, f, "relative difference", "ours", "theirs");
  if (!m.not_run.empty()) {
    m.not_run += in_progress_words(theirs);
    return m;
  }
  const double scale = std::fabs(mean_of(per_seed(theirs.curves, f)));
  m.estimate /= scale;
  m.interval = {m.interval.low / scale, m.interval.high / scale};
  m.sd /= scale;
  m.sd_other /= scale;
  m.detail = "ours " + fmt(mean_of(per_seed(ours, f))) + " over " + std::to_string(ours.size()) + " seeds, theirs " +
             fmt(mean_of(per_seed(theirs.curves, f))) + " over " + std::to_string(theirs.curves.size()) +
             " (Welch's interval of the difference over |their mean|)";
  // Groups of other sizes than the coverage table's: the interval's coverage at these.
  if (ours.size() != kCoverageSeeds || theirs.curves.size() != kCoverageSeeds) {
    static std::map<std::pair<int, int>, SpreadCoverage> simulated;  // (seconds each: once per pair of sizes)
    const std::pair<int, int> sizes{ours.size(), theirs.curves.size()};
    if (!simulated.count(sizes)) simulated[sizes] = welch_coverage(sizes.first, sizes.second);
    const SpreadCoverage c = simulated.at(sizes);
    m.detail += "; Welch's coverage of the difference at " + std::to_string(ours.size()) + " against " + std::to_string(theirs.curves.size()) +
                " seeds (" + std::to_string(kWelchCoverageTrials) + " pairs of normal samples): " + fmt(100 * c.equal_spreads) +
                "% at equal spreads, at least " + fmt(100 * c.any_spread) + "% with theirs 1/4 to 4 times as spread";
  }
  m.detail += in_progress_words(theirs);  // (last: the article's \inprogress reads to the end)
  return m;
}

void add_authors(std::vector<Check>& t, const ClaimInputs& in) {
  const std::string mc = "MountainCar-v0", base = micarl_config(in, mc);
  // MountainCar where the grid learns at n = 10 (E = 64: their 10 000 gradient steps of 64 over
  // 10 000 samples), and at the paper's setting with both samplings.
  struct Setting { int n; std::string eta, ours, words; };
  const std::vector<Setting> settings = {
      {10, "1", sweep_config(mc, 10, "1", 64), "n = 10, eta = 1 (the grid, E = 64)"},
      {10, "5", sweep_config(mc, 10, "5", 64), "n = 10, eta = 5 (the grid, E = 64)"},
      {50, "0.1", base, "n = 50, eta = 0.1 (the paper's setting)"},
      {50, "0.1", base + "-envs1", "n = 50, eta = 0.1 (the paper's setting; ours with --envs 1, their sampling)"}};
  for (const auto& s : settings)
    t.push_back({"A", "MountainCar " + s.words + ": the authors' code learns on as many seeds as this package",
                 "ours - theirs in the share of seeds whose final reward > -190, within +-0.2 (one seed in five)",
                 between(-0.2, 0.2), [s, mc](Runs& r) {
                   return learns_as_often(r(s.ours), load_authors(r.inputs(), mc, s.n, s.eta));
                 }});
  // CartPole: their runs stored with the anchors (100 iterations, n = 10, eta = 0.1).
  t.push_back({"A", "CartPole n = 10, eta = 0.1: the authors' code reaches this package's final reward",
               "(ours - theirs) / |theirs| of the final training reward (mean of the last 10 rows) within +-10%",
               between(-0.1, 0.1), [](Runs& r) {
                 AuthorsRuns theirs;
                 theirs.env = "CartPole-v1";
                 theirs.curves.config = anchors_dir_of(r.inputs()) + "/authors-code";
                 theirs.curves.seeds = authors_cartpole_runs(anchors_dir_of(r.inputs()));
                 theirs.curves.wanted = theirs.curves.seeds.size();
                 if (theirs.curves.seeds.size() < 2) theirs.curves.missing = theirs.curves.config + "/authors-cartpole-*.csv";
                 return same_reward(r(micarl_config(r.inputs(), "CartPole-v1")), theirs, 0, 0);
               }});
  // Their Acrobot and Pendulum (torques -2, 0, 2) runs stop after 20 iterations: rows 11-20.
  for (const auto& [env, n, eta] : {std::tuple<std::string, int, std::string>{"Acrobot-v1", 50, "1"},
                                    std::tuple<std::string, int, std::string>{"Pendulum-v1", 50, "0.1"}})
    t.push_back({"A", env.substr(0, env.find('-')) + " n = " + std::to_string(n) + ", eta = " + eta +
                          ": the authors' code reaches this package's reward over iterations 11-20",
                 "(ours - theirs) / |theirs| of the mean training reward over rows 11-20 within +-10%", between(-0.1, 0.1),
                 [env, n, eta](Runs& r) {
                   return same_reward(r(micarl_config(r.inputs(), env)), load_authors(r.inputs(), env, n, eta), 10, 20);
                 }});
}

// ---- L, the longer runs (ours, beyond the paper) ---------------------------------------------

// "CONFIG:SUFFIX" (an ablation, a fan-in pair, a longer run): CONFIG and its variant CONFIG-SUFFIX.
std::string config_of_pair(const std::string& pair) { return pair.substr(0, pair.find(':')); }
std::string suffix_of_pair(const std::string& pair) {
  const auto colon = pair.find(':');
  return colon == std::string::npos ? "" : pair.substr(colon + 1);
}
std::string variant_of_pair(const std::string& pair) { return config_of_pair(pair) + "-" + suffix_of_pair(pair); }

// A stored run's own record of its settings (RESULTS/runs/CONFIG/seedK.settings, key=value lines):
// the first stored seed's; empty when no seed is stored with one. (A run in progress has its
// record already: it is not read, so that a verdict never rests on a run not stored.)
std::map<std::string, std::string> run_settings(const std::string& results_dir, const std::string& config,
                                                const std::vector<int>& seeds) {
  for (int seed : seeds) {
    const std::string stem = results_dir + "/runs/" + config + "/seed" + std::to_string(seed);
    if (!file_exists(stem + ".csv")) continue;
    // The same key=value lines as a provenance file, read by its reader (empty when missing).
    auto settings = read_provenance(stem + ".settings");
    if (!settings.empty()) return settings;
  }
  return {};
}

// A run's fan-in in blocks of its n (0: the full cascade, or no record), from its settings.
double fan_in_blocks(const std::map<std::string, std::string>& settings) {
  const auto fan = settings.find("fan-in"), n = settings.find("n");
  if (fan == settings.end() || n == settings.end() || fan->second == "all") return 0;
  return std::stod(fan->second) / std::stod(n->second);
}

// The registry's rule for a longer run's fan-in, fixed before those runs: one block (a fan-in of
// n) unless one block's comparison with the full cascade (fan_in_pairs, the same environment,
// the same n when there is one) makes a difference and that of four blocks (4n) does not; then
// four. The verdict says whether the stored longer run's fan-in is the one the rule picks.
Measurement follows_fan_in_rule(const ClaimInputs& in, const std::string& long_config) {
  Measurement m;
  m.method = Method::verdict_given;
  m.seeds = static_cast<int>(in.seeds.size());
  const auto settings = run_settings(in.results_dir, long_config, in.seeds);
  if (settings.empty()) {
    m.not_run = "missing: " + in.results_dir + "/runs/" + long_config + "/seedK.csv with its seedK.settings";
    return m;
  }
  const std::string env = settings.at("env"), n = settings.at("n");
  // The comparisons of this environment at this n, else at any n (counted in blocks).
  std::map<double, std::pair<std::string, std::string>> same_n, any_n;  // blocks -> (pair, verdict)
  for (const auto& pair : in.fan_in_pairs) {
    // (The variant's settings first: only this environment's comparisons are evaluated.)
    const auto variant = run_settings(in.results_dir, variant_of_pair(pair), in.seeds);
    if (variant.empty() || variant.at("env") != env) continue;
    ClaimInputs one = in;
    one.ablations = {pair};
    (variant.at("n") == n ? same_n : any_n)[fan_in_blocks(variant)] = {pair, evaluate_ablations(one).front().verdict};
  }
  const auto& by_blocks = same_n.empty() ? any_n : same_n;
  const auto complete = [](const std::pair<std::string, std::string>& side) {
    return side.second != kNotRun && side.second.find("provisional") == std::string::npos;
  };
  // One block's comparison decides alone when it makes no difference; else four blocks' too.
  if (!by_blocks.count(1) || !complete(by_blocks.at(1))) {
    m.not_run = "the comparison of one block on " + env + " is not complete" +
                (by_blocks.count(1) ? " (" + by_blocks.at(1).first + ": " + by_blocks.at(1).second + ")" : "");
    return m;
  }
  const auto& one = by_blocks.at(1);
  const bool differs1 = one.second == "makes a difference";
  std::string four_words;
  double chosen = 1;
  if (differs1) {
    if (!by_blocks.count(4) || !complete(by_blocks.at(4))) {
      m.not_run = "one block makes a difference on " + env + " and the comparison of four blocks is not complete" +
                  (by_blocks.count(4) ? " (" + by_blocks.at(4).first + ": " + by_blocks.at(4).second + ")" : "");
      return m;
    }
    const auto& four = by_blocks.at(4);
    chosen = four.second == "makes a difference" ? 1 : 4;
    four_words = ", four (" + four.first + ") " + four.second;
  }
  const double blocks = fan_in_blocks(settings);
  m.estimate = blocks;
  m.label = "blocks of n:";
  m.verdict = blocks == chosen ? kHolds : kFails;
  m.detail = "fan-in " + settings.at("fan-in") + "; one block (" + one.first + ") " + one.second + four_words +
             ": the rule picks " + fmt(chosen);
  return m;
}

// The lowest mean of `rows` consecutive rows of COLUMN from row `from` (0-based) on.
double lowest_window(const ResultsTable& seed, const std::string& column, long from, long rows = kFinalRows) {
  const auto v = seed.values(column);
  double lowest = INFINITY;
  for (long k = from; k + rows <= static_cast<long>(v.size()); ++k) lowest = std::min(lowest, window_mean(seed, column, k, k + rows));
  return lowest;
}

// The paper's run length, 100 iterations of 10 000 steps: its last 10 rows are rows 91-100.
constexpr long kPaperRows = 100;
PerSeed at_paper_end(const std::string& column) { return window_of(column, kPaperRows - kFinalRows, kPaperRows); }
// A seed's final COLUMN minus its COLUMN at the paper's end: what the longer run adds.
PerSeed gain_of(const std::string& column) {
  return [final = final_of(column), at_1m = at_paper_end(column)](const ResultsTable& s) { return final(s) - at_1m(s); };
}
// The mean over seeds of gain_of(COLUMN) (t interval), with both levels and the final COLUMN of
// the paper's 1M-step full cascade beside it.
Measurement gain_measure(const SeedCurves& longer, const SeedCurves& paper, const std::string& column) {
  return with_detail(mean_measure({&longer, {column}}, gain_of(column), "change of " + column),
                     "rows 91-100 " + fmt(mean_of(per_seed(longer, at_paper_end(column)))) + ", last 10 rows " +
                         fmt(mean_of(per_seed(longer, final_of(column)))) + "; the 1M-step full cascade " +
                         fmt(mean_of(per_seed(paper, final_of(column)))));
}
std::string counts_of(const SeedCurves& c, const Passes& pass) {
  int k = 0;
  for (const auto& s : c.seeds) k += pass(s);
  return std::to_string(k) + " of " + std::to_string(c.size());
}

// The questions of the longer runs, per environment: does the
// residual that the paper calls persistent fall with more iterations (Acrobot, Pendulum), does
// MicaRL learn MountainCar given time, does CartPole stay at 500. Each row reads the longer run
// (300 iterations) and, for its detail, the 1M-step full cascade CONFIG beside it.
struct LongQuestion {
  std::string asks;  // the question's name, as the registry's long_asks.ENV gives it
  std::string what, criterion;
  Criterion accepts;
  std::function<Measurement(const SeedCurves& longer, const SeedCurves& paper)> measure;
};
const std::vector<LongQuestion>& long_questions() {
  static const std::vector<LongQuestion> rows = {
      {"keeps-500", "keeps 500 to the end", "final reward (mean of the last 10 rows, mean over seeds) >= 475", at_least(475),
       [](const SeedCurves& l, const SeedCurves& p) {
         return with_detail(mean_measure({&l, {"reward"}}, final_of("reward"), "final reward"),
                            "the 1M-step full cascade " + fmt(mean_of(per_seed(p, final_of("reward")))));
       }},
      {"keeps-500", "does not fall back after the paper's 1M steps",
       "the lowest mean of 10 consecutive rows after row 100, mean over seeds >= 450", at_least(450),
       [](const SeedCurves& l, const SeedCurves&) {
         return mean_measure({&l, {"reward"}}, [](const ResultsTable& s) { return lowest_window(s, "reward", kPaperRows); },
                             "lowest 10-row mean");
       }},
      {"residual", "the Bellman residual falls with more iterations",
       "per seed, loss over the last 10 rows - loss over rows 91-100 (at 1M steps), mean < 0", below(0),
       [](const SeedCurves& l, const SeedCurves& p) { return gain_measure(l, p, "loss"); }},
      {"residual", "the return improves with more iterations",
       "per seed, final reward - reward over rows 91-100 (at 1M steps), mean > 0", above(0),
       [](const SeedCurves& l, const SeedCurves& p) { return gain_measure(l, p, "reward"); }},
      {"learns", "MicaRL learns given three times the steps",
       "share of seeds whose final reward > -190 (learns) > 1/2", above(0.5), [](const SeedCurves& l, const SeedCurves& p) {
         const Passes at_1m = [](const ResultsTable& s) { return at_paper_end("reward")(s) > kMountainCarLearnsAbove; };
         return with_detail(share_measure({&l, {"reward"}}, final_above("reward", kMountainCarLearnsAbove), "share of seeds"),
                            learning_iterations(l) + "; at 1M steps (rows 91-100) " + counts_of(l, at_1m) +
                                "; the 1M-step full cascade " + counts_of(p, final_above("reward", kMountainCarLearnsAbove)));
       }},
  };
  return rows;
}

void add_long(std::vector<Check>& t, const ClaimInputs& in) {
  for (const auto& env : in.envs) {
    const auto it = in.long_runs.find(env);
    if (it == in.long_runs.end()) continue;
    for (const auto& pair : it->second) {
      const std::string paper = config_of_pair(pair), longer = variant_of_pair(pair);
      const std::string name = env.substr(0, env.find('-')) + " " + longer;
      t.push_back({"L", name + ": its fan-in is the rule's (fixed before the runs)",
                   "one block (fan-in n) unless one block's comparison with the full cascade makes a difference and four "
                   "blocks' (4n) does not",
                   between(0, 0), [longer](Runs& r) { return follows_fan_in_rule(r.inputs(), longer); }, false, true});
      const auto asks = in.long_asks.find(env);
      for (const auto& q : long_questions())
        if (asks != in.long_asks.end() && q.asks == asks->second)
          t.push_back({"L", name + ": " + q.what, q.criterion, q.accepts, [q, paper, longer](Runs& r) {
                         return q.measure(r(longer), r(paper));
                       }, false, true});
    }
  }
}

// The whole table, in the report's order.
std::vector<Check> claim_table(const ClaimInputs& in) {
  std::vector<Check> t;
  add_c1(t, in);
  add_c2(t, in);
  add_c3(t, in);
  add_c4(t, in);
  add_c5(t, in);
  add_c6(t, in);
  add_authors(t, in);
  add_long(t, in);
  return t;
}

// The paper's statements that no check can decide, and why.
const std::vector<std::pair<std::string, std::string>>& unchecked() {
  static const std::vector<std::pair<std::string, std::string>> rows = {
      {"\"The strong stability of MicaRL is probably due to the second term in Eq. (mirror) that acts as a regularizer\" (Sec. 4)",
       "an explanation: testing it needs MicaRL without the KL term, which the paper's protocol does not run"},
      {"\"Using small n, e.g. n = 1, would often lead to dead neurons and ... poor local optima\" (Sec. 4)",
       "no run with n < 10 is in the paper's protocol, and dead units are not logged"},
      {"CartPole: \"A2C and DQN loss curves are plateauing and oscillating, proving them to be unstable\" (Sec. 4)",
       "their losses measure different things (Sec. 4 says so), and no level or oscillation of a TD or critic loss "
       "separates instability from its ordinary noise without a reference; their returns' oscillation is checked (C1)"},
      {"CartPole: \"there are a lot of states where both actions are viable ... not only finds an optimal policy, but several\" (Sec. 4)",
       "an interpretation of the entropy (checked, C1): it needs each state's action values, which are not logged"},
      {"CartPole: A2C's entropy is higher, \"but since its reward is still oscillating, one cannot draw the same conclusions\" (Sec. 4)",
       "a caveat, not a result (A2C's entropy and oscillation are checked, C1)"},
      {"MountainCar: \"the learned Q-function is a completely flat function\" (Sec. 4)",
       "the Q-function is not logged; its consequence, an entropy near 1, is checked (C3)"},
      {"\"Entropy regularization ... does not fully address the exploration problem\" and \"other exploration methods might "
       "still be necessary\" (Sec. 4)",
       "a conclusion drawn from C3, not a measurement"},
      {"\"On par with the state-of-the-art\" (Sec. 4, summary)", "the state of the art is DQN here: checked as C2 and C6"},
      {"\"We expect better performance as we increase the number of neurons\" (appendix)",
       "an expectation; what the appendix says it confirms (faster learning at first) is checked (C4)"},
      {"Hyper-parameters were searched with Ray Tune (Sec. 4)",
       "a method: here every setting of the grid runs to its end instead (C5)"},
  };
  return rows;
}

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

std::vector<std::pair<std::string, std::string>> unchecked_statements() { return unchecked(); }

EpochGrid epoch_grid(const ClaimInputs& in) {
  const Grid grid = load_grid(in);
  EpochGrid g;
  if (!grid.missing.empty()) {
    g.missing = grid.missing;
    return g;
  }
  g.complete = true;
  for (const auto& env : in.envs) {
    int here = 0;
    for (int n : in.sweep_n)
      for (const auto& eta : in.sweep_eta) {
        const double a = grid.at(env, n, eta, in.paper_epochs), b = grid.at(env, n, eta, other_epochs(in));
        g.relative.push_back(std::fabs(b - a) / std::max(1e-9, std::fabs(a)));
        here += g.relative.back() > 0.1;
        if (env == "MountainCar-v0") g.learn_64_only += a > -199 && b <= -199, g.learn_128_only += b > -199 && a <= -199;
      }
    g.differ += here;
    g.differ_by_env.push_back({env, here});
  }
  return g;
}

std::vector<ClaimCheck> evaluate_claims(const ClaimInputs& given) {
  ClaimInputs in = given;
  in.anchors_dir = anchors_dir_of(given);
  std::vector<int> ten = in.seeds;
  for (int s : in.later_seeds)
    if (std::find(ten.begin(), ten.end(), s) == ten.end()) ten.push_back(s);
  Runs five_runs(in, in.seeds), ten_runs(in, ten);
  std::vector<ClaimCheck> out;
  for (const Check& check : claim_table(in)) {
    ClaimCheck c{check.claim, check.what, check.criterion, "", "", "", ""};
    const Measurement m = check.measure(five_runs);
    c.measured = measured_text(m);
    c.verdict = verdict_of(check.accepts, m);
    if (check.one_seed_grid) {
      c.verdict10 = "as at seeds 1-5 (the grid has one seed per setting)";
    } else if (check.five_seeds_only) {
      // (Its 1M-step side may have seeds 6-10; the longer runs do not, and none is planned.)
      c.verdict10 = std::string(kNotRun) + " (the longer runs are planned for seeds 1-5 only)";
    } else {
      ten_runs.touched.clear();
      const Measurement m10 = check.measure(ten_runs);
      if (!ten_runs.touched_has_seed_beyond(static_cast<int>(in.seeds.size()))) {
        c.verdict10 = std::string(kNotRun) + " (seeds 6-10 not stored)";
      } else {
        c.measured10 = measured_text(m10);
        c.verdict10 = verdict_of(check.accepts, m10);
      }
    }
    out.push_back(c);
  }
  return out;
}

int other_epochs(const ClaimInputs& in) {
  for (int e : in.sweep_epochs)
    if (e != in.paper_epochs) return e;
  return 0;
}

void apply_registry(ClaimInputs& in, const ExperimentRegistry& registry) {
  in.envs = registry.words("envs");
  for (const auto& env : in.envs) {
    in.best_n[env] = registry.numbers("best_n." + env).at(0);
    in.best_eta[env] = registry.word("best_eta." + env);
    in.best[env] = "n" + std::to_string(in.best_n[env]) + "-eta" + in.best_eta[env];
  }
  in.baselines = registry.words("baselines");
  in.seeds = registry.numbers("seeds");
  in.later_seeds = registry.numbers("more_seeds");
  in.figure_n = registry.numbers("figure_n");
  in.sweep_n = registry.numbers("sweep_n");
  in.sweep_eta = registry.words("sweep_eta");
  in.sweep_epochs = registry.numbers("sweep_e");
  in.paper_epochs = std::stoi(registry.word("paper_e"));
  in.sweep_seed = std::stoi(registry.word("sweep_seed"));
  in.ablations = registry.words("ablations");
  for (const auto& config : registry.words("precision_configs")) in.ablations.push_back(config + ":bf16");
  in.fan_in_pairs = registry.words("fan_in_ablations");
  in.config_dir = directory_of(registry.path);
  for (const auto& pair : in.fan_in_pairs) in.ablations.push_back(pair);
  for (const auto& env : in.envs) {
    in.long_runs[env] = registry.words("long_runs." + env);
    in.long_asks[env] = registry.word("long_asks." + env);
  }
  // ENV:N:ETA:ITERATIONS:SEEDS, the seeds joined by commas.
  for (const auto& entry : registry.words("authors_plan")) {
    const auto bad = [&](const std::string& why) {
      return std::invalid_argument(registry.path + ": authors_plan entry '" + entry + "': " + why +
                                   " (ENV:N:ETA:ITERATIONS:SEEDS, the seeds joined by commas)");
    };
    const auto split = [](const std::string& text, char separator) {
      std::vector<std::string> parts;
      for (size_t from = 0;;) {
        const size_t at = text.find(separator, from);
        parts.push_back(text.substr(from, at == std::string::npos ? std::string::npos : at - from));
        if (at == std::string::npos) return parts;
        from = at + 1;
      }
    };
    const std::vector<std::string> fields = split(entry, ':');
    if (fields.size() != 5) throw bad("not five fields");
    const auto whole = [&](const std::string& word) {
      if (word.empty() || word.find_first_not_of("0123456789") != std::string::npos) throw bad("'" + word + "' is not a whole number");
      return std::stoi(word);
    };
    std::vector<int> seeds;
    for (const auto& seed : split(fields[4], ',')) seeds.push_back(whole(seed));
    whole(fields[3]);  // (the iterations: make's, checked here all the same)
    const std::string config = authors_config(fields[0], whole(fields[1]), fields[2]);
    if (in.authors_seeds.count(config)) throw bad(config + " is planned twice");
    in.authors_seeds[config] = seeds;
  }
}

std::string authors_config(const std::string& env, int n, const std::string& eta) {
  return "authors-" + env + "-n" + std::to_string(n) + "-eta" + eta;
}

std::vector<int> authors_seeds_not_stored(const ClaimInputs& in, const std::string& config, const std::vector<int>& stored) {
  std::vector<int> absent;
  if (const auto plan = in.authors_seeds.find(config); plan != in.authors_seeds.end())
    for (int seed : plan->second)
      if (std::find(stored.begin(), stored.end(), seed) == stored.end()) absent.push_back(seed);
  return absent;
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

// A fan-in pair's choice in words, its M from the variant's configuration (CONFIG_DIR/VARIANT.ini,
// the file its runs are made from), not from the pair's name.
std::string fan_in_words(const ClaimInputs& in, const std::string& variant) {
  const std::string path = in.config_dir + "/" + variant + ".ini";
  const auto config = read_settings(path);
  const auto fan = config.find("fan-in");
  if (fan == config.end() || fan->second.empty())
    throw std::invalid_argument("claims: the fan-in pair's configuration " + path + " is missing or sets no fan-in");
  const std::string& m = fan->second;
  return "`--fan-in " + m + "` (a new block reads the inputs and the last " + m + " units) against the full cascade";
}

// The instruction set of a run's build, in a word (its provenance's isa).
std::string isa_word(const std::string& isa) {
  if (isa.find("avx512f") != std::string::npos) return "AVX-512";
  if (isa.find("avx2") != std::string::npos) return "AVX2";
  return "portable";
}

// Each side's mean wall time per run (from the runs' provenance; a grid copy has none), and the
// variant's over the default's when both sides' runs were built for one instruction set: across
// two machines the times are not like for like (`make bench`'s cost part times one iteration of
// both on one machine).
std::string wall_time_cell(const std::string& results_dir, const std::string& base, const std::string& variant,
                           const std::vector<int>& seeds) {
  struct Side { std::vector<double> seconds; std::set<std::string> isas; };
  const auto side = [&](const std::string& config) {
    Side s;
    for (int seed : seeds) {
      const std::string path = results_dir + "/runs/" + config + "/seed" + std::to_string(seed) + ".provenance";
      if (!std::ifstream(path)) continue;
      const auto provenance = read_provenance(path);
      if (provenance.count("copied_from")) continue;
      if (const auto wall = wall_seconds(provenance, path)) {
        s.seconds.push_back(*wall);
        const auto isa = provenance.find("isa");
        s.isas.insert(isa_word(isa == provenance.end() ? "" : isa->second));
      }
    }
    return s;
  };
  const Side v = side(variant), b = side(base);
  if (v.seconds.empty() || b.seconds.empty()) return "no timed run";
  const double mv = mean_of(v.seconds), mb = mean_of(b.seconds);
  char text[200];
  std::snprintf(text, sizeof text, "%.1f vs %.1f min", mv / 60, mb / 60);
  std::string cell = text;
  if (v.isas.size() == 1 && v.isas == b.isas) {
    std::snprintf(text, sizeof text, ": %.2f times", mv / mb);
    return cell + text;
  }
  const auto names = [](const std::set<std::string>& isas) {
    std::string out;
    for (const auto& w : isas) out += (out.empty() ? "" : "+") + w;
    return out;
  };
  return cell + " (" + names(v.isas) + " against " + names(b.isas) + " builds: not like for like)";
}

}  // namespace

std::vector<AblationCheck> evaluate_ablations(const ClaimInputs& in) {
  std::vector<AblationCheck> out;
  for (const auto& a : in.ablations) {
    AblationCheck c;
    c.baseline = config_of_pair(a);
    c.variant = variant_of_pair(a);
    c.fan_in = std::find(in.fan_in_pairs.begin(), in.fan_in_pairs.end(), a) != in.fan_in_pairs.end();
    c.choice = c.fan_in ? fan_in_words(in, c.variant) : choice_words(suffix_of_pair(a));
    const SeedCurves base = load(in.results_dir, c.baseline, in.seeds), variant = load(in.results_dir, c.variant, in.seeds);
    if (base.size() < 2 || variant.size() < 2) {
      c.verdict = kNotRun;
      c.metrics.assign(3, "missing: " + (base.complete() ? variant.missing : base.missing));
      c.wall_time = "–";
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
    c.wall_time = wall_time_cell(in.results_dir, c.baseline, c.variant, in.seeds);
    const int fewest = std::min(base.size(), variant.size());
    c.verdict = differs ? "makes a difference" : "makes no difference at " + std::to_string(fewest) + " seeds";
    if (!base.complete() || !variant.complete())
      c.verdict += " (provisional: " + std::to_string(fewest) + " of " + std::to_string(in.seeds.size()) + " seeds)";
    out.push_back(c);
  }
  return out;
}

namespace {

// "N hold, N do not hold, N are inconclusive, N not run" of one column of verdicts.
// "30 checks hold, 1 does not hold, ...": each count with its verb in number (with_noun: the
// first names the checks).
std::string verdict_counts(const std::vector<std::string>& verdicts, bool with_noun) {
  int holds = 0, fails = 0, inconclusive = 0, not_run = 0, provisional = 0;
  for (const auto& v : verdicts) {
    if (v.find("provisional") != std::string::npos) ++provisional;
    const std::string kind = verdict_kind(v);
    ++(kind == kHolds ? holds : kind == kFails ? fails : kind == kInconclusive ? inconclusive : not_run);
  }
  const auto counted = [](int k, const std::string& one, const std::string& many) {
    return std::to_string(k) + " " + (k == 1 ? one : many);
  };
  std::string s = counted(holds, with_noun ? "check holds" : "holds", with_noun ? "checks hold" : "hold") + ", " +
                  counted(fails, "does not hold", "do not hold") + ", " +
                  counted(inconclusive, "is inconclusive", "are inconclusive") + ", " + std::to_string(not_run) + " not run";
  if (provisional)
    s += "; " + counted(provisional, "of these verdicts is provisional", "of these verdicts are provisional") +
         " (some seeds still missing)";
  return s;
}

}  // namespace

std::string verdict_summary(const std::vector<ClaimCheck>& checks) {
  // The checks L (the longer runs, ours: five seeds, no seeds 6-10) are counted on their own.
  std::vector<std::string> five, ten, longer;
  for (const auto& c : checks) {
    if (c.claim == "L") {
      longer.push_back(c.verdict);
      continue;
    }
    five.push_back(c.verdict);
    if (c.verdict10.rfind("as at seeds 1-5", 0) != 0) ten.push_back(c.verdict10);  // the grid: one seed, counted once
  }
  std::string s = "At seeds 1-5 (the paper's): " + verdict_counts(five, true) + ". At seeds 1-10 (the " +
                  std::to_string(ten.size()) + " checks over seeds): " + verdict_counts(ten, false);
  if (!longer.empty()) s += ". Beyond the paper, the longer runs (L): " + verdict_counts(longer, false);
  return s;
}

std::vector<std::string> paper_run_configurations(const ClaimInputs& in) {
  std::vector<std::string> configs;
  const auto add = [&configs](const std::string& c) {
    if (std::find(configs.begin(), configs.end(), c) == configs.end()) configs.push_back(c);
  };
  for (const auto& env : in.envs) {
    add("micarl-" + env + "-" + in.best.at(env));
    for (const auto& b : in.baselines) add(b + "-" + env);
    for (int n : in.figure_n) add("micarl-" + env + "-n" + std::to_string(n) + "-eta" + in.best_eta.at(env));
  }
  return configs;
}

std::string verdict_kind(const std::string& verdict) {
  for (const char* kind : {kHolds, kFails, kInconclusive})
    if (verdict.rfind(kind, 0) == 0) return kind;
  return kNotRun;
}

std::string table_cell(const std::string& text) {
  std::string out;
  for (char ch : text) out += ch == '|' ? std::string("\\|") : std::string(1, ch);
  return out;
}

namespace {

// The ten-seed column's text: its verdict in bold, then what was measured. Markdown escapes its
// bars (table_cell); LaTeX takes it as it is (latex_text escapes on its own).
std::string ten_seed_text(const ClaimCheck& c) {
  return "**" + c.verdict10 + "**" + (c.measured10.empty() ? "" : ": " + c.measured10);
}
std::string ten_seed_cell(const ClaimCheck& c) { return table_cell(ten_seed_text(c)); }

}  // namespace

std::string claims_table_markdown(const std::vector<ClaimCheck>& checks, const std::vector<std::string>& claims) {
  std::string md = "| claim | statement | criterion | measured at seeds 1-5 | verdict at seeds 1-5 | at seeds 1-10 |\n"
                   "|---|---|---|---|---|---|\n";
  for (const auto& c : checks)
    if (claims.empty() || std::find(claims.begin(), claims.end(), c.claim) != claims.end())
      md += "| " + c.claim + " | " + table_cell(c.what) + " | " + table_cell(c.criterion) + " | " + table_cell(c.measured) + " | **" + table_cell(c.verdict) + "** | " +
            ten_seed_cell(c) + " |\n";
  return md;
}

std::string unchecked_markdown() {
  std::string md = "| statement | why no check decides it |\n|---|---|\n";
  for (const auto& [statement, why] : unchecked_statements()) md += "| " + statement + " | " + why + " |\n";
  return md;
}

std::string claims_markdown(const std::vector<ClaimCheck>& checks, const std::vector<AblationCheck>& ablations,
                            const std::string& coverage) {
  std::ostringstream md;
  md << "# Verdicts on the paper's claims\n\n"
     << "Computed by `build/micarl claims` from the runs stored under `results/runs/` (the sweep: one seed per cell, the registry's sweep_seed). \"final\" is "
        "a seed's mean over its last 10 rows (the last 100 000 steps); estimates are over seeds. Each estimate comes with "
        "a 95% interval over seeds, named in its row: a mean of per-seed values has the Student-t interval, a difference "
        "of two configurations' means Welch's, a share of seeds (an outcome with two modes: a seed learns or it does "
        "not) the exact Clopper-Pearson interval, and any other statistic (a ratio, a spread, a minimum, a first "
        "passage, a median) the expanded percentile bootstrap ("
     << kBootstrapResamples
     << " resamples of the seeds with replacement, within each configuration), which under-covers at five seeds, "
        "less at ten (the coverage tables at the end). A check **holds** when the whole interval satisfies its criterion, **does not "
        "hold** when none of it does, and is **inconclusive** otherwise, with the number of seeds at which the same "
        "interval, with the estimate and spread seen, would decide it. At five seeds a share of seeds cannot hold "
        "against a majority: even 5 of 5 has the exact interval "
     << fmt(clopper_pearson(5, 5)) << "; 6 of 6 has " << fmt(clopper_pearson(6, 6)) << ". Each check is made at the "
        "paper's seeds 1-5 and again at seeds 1-10 (\"not run\" until seeds 6-10 are stored). The paper plots MicaRL's "
        "training reward against the baselines' evaluation reward; the checks that compare them are made on those curves, "
        "like for like on the evaluation reward, and like for like on `eval_end` (every algorithm's policy at the end of "
        "each row on the same 100 fresh episodes; \"not run\" until the runs have that column). The criteria are ours, "
        "fixed in `src/results/claims.cpp` before the runs they judge: the paper states its claims in words.\n\n"
     << verdict_summary(checks) << ".\n\n" << claims_table_markdown(checks, {});
  md << "\n## Statements of Sec. 4 and the appendix that no check decides\n\n" << unchecked_markdown();
  if (!ablations.empty()) {
    md << "\n## The package's own choices against the authors'\n\n"
       << "Each row compares a configuration of the paper run with one of the package's defaults against the same "
          "configuration with the authors' choice, on the seeds' final reward, loss and entropy: the variant's "
          "mean against the default's, the difference of means with its 95% Welch interval, and the "
          "probability that a seed of the variant beats a seed of the default (with its expanded percentile bootstrap "
          "interval). A difference is shown when its interval excludes 0; a choice **makes a difference** when one of the "
          "three does.\n\n"
       << ablations_markdown(ablations);
  }
  if (!coverage.empty())
    md << "\n## How often the intervals cover at five and at ten seeds\n\n" << coverage;
  return md.str();
}

std::string ablations_markdown(const std::vector<AblationCheck>& ablations) {
  std::string md = "| choice | configuration | final reward | final loss | final entropy | wall time per run | verdict |\n"
                   "|---|---|---|---|---|---|---|\n";
  for (const auto& a : ablations)
    md += "| " + a.choice + " | " + a.baseline + " | " + a.metrics[0] + " | " + a.metrics[1] + " | " + a.metrics[2] +
          " | " + a.wall_time + " | **" + a.verdict + "** |\n";
  return md;
}

std::string claims_latex(const std::vector<ClaimCheck>& checks, const std::vector<AblationCheck>& ablations) {
  // Generated by `micarl claims --latex`: the rows of results/claims.md as four commands for
  // paper/article.tex: \claimsummary, \claimtable, \ablationtable and \fanintable.
  std::ostringstream tex;
  tex << "% Generated by `build/micarl claims --latex` from results/runs: do not edit.\n"
      << "\\newcommand{\\claimsummary}{" << latex_text(verdict_summary(checks)) << "}\n"
      << "\\newcommand{\\claimtable}{%\n"
      // The last column holds the ten seeds' verdict and what it measured: as wide as the five's two.
      << "\\begin{longtable}{@{}p{0.04\\linewidth}p{0.16\\linewidth}p{0.15\\linewidth}p{0.24\\linewidth}p{0.11\\linewidth}p{0.22\\linewidth}@{}}\n"
      << "\\toprule claim & statement & criterion & measured at seeds 1-5 & verdict at seeds 1-5 & verdict at seeds 1-10, and what it measured \\\\ \\midrule\\endhead\n";
  for (const auto& c : checks)
    tex << latex_text(c.claim) << " & " << latex_text(c.what) << " & " << latex_text(c.criterion) << " & "
        << latex_text(c.measured) << " & \\textbf{" << latex_text(c.verdict) << "} & " << latex_text(ten_seed_text(c))
        << " \\\\\n";
  tex << "\\bottomrule\n\\end{longtable}}\n";
  // The package's choices (\ablationtable{CAPTION}) and the fan-in variant (\fanintable{CAPTION},
  // the registry's fan_in_ablations): each caption inside its longtable, above the first head (a caption set before a
  // longtable gets a stray head above it when the table starts on a new page).
  for (const bool fan_in : {false, true}) {
    const std::string head = "\\toprule choice & configuration & final reward & final loss & final entropy & wall time per run & verdict \\\\ \\midrule";
    tex << "\\newcommand{\\" << (fan_in ? "fanintable" : "ablationtable") << "}[1]{%\n"
        << "\\begin{longtable}{@{}p{0.14\\linewidth}p{0.13\\linewidth}p{0.15\\linewidth}p{0.15\\linewidth}p{0.15\\linewidth}p{0.1\\linewidth}p{0.08\\linewidth}@{}}\n"
        << "\\caption{#1}\\\\\n" << head << "\\endfirsthead\n" << head << "\\endhead\n";
    for (const auto& a : ablations)
      if (a.fan_in == fan_in) {
        // A pair not run: its cells say which runs are missing (results/claims.md has the paths).
        const auto cell = [&](const std::string& text) { return a.verdict == kNotRun ? std::string("–") : latex_text(text); };
        tex << latex_text(a.choice) << " & " << latex_text(a.baseline) << " & " << cell(a.metrics[0]) << " & "
            << cell(a.metrics[1]) << " & " << cell(a.metrics[2]) << " & " << cell(a.wall_time)
            << " & \\textbf{" << latex_text(a.verdict) << "} \\\\\n";
      }
    tex << "\\bottomrule\n\\end{longtable}}\n";
  }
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
  // --best's own syntax (a command-line value, not a stored folder's name): ENV=nN-etaX.
  const std::regex setting("n([0-9]+)-eta([0-9]+(\\.[0-9]+)?)");
  for (const auto& b : best) {
    const auto eq = b.find('=');
    const std::string env = b.substr(0, eq), value = eq == std::string::npos ? "" : b.substr(eq + 1);
    std::smatch parts;
    if (eq == std::string::npos || !std::regex_match(value, parts, setting))
      throw std::invalid_argument("--best takes ENV=nN-etaX (got '" + printable(b) + "')");
    const auto& known = environment_ids();
    if (std::find(known.begin(), known.end(), env) == known.end())
      throw std::invalid_argument("--best: unknown environment '" + printable(env) + "'");
    in.best[env] = value;
    in.best_n[env] = std::stoi(parts[1].str());
    in.best_eta[env] = parts[2].str();
    if (std::find(in.envs.begin(), in.envs.end(), env) == in.envs.end()) in.envs.push_back(env);
  }
  bool any_stored = false;
  std::string configs;
  for (const auto& env : in.envs) {
    const std::string config = "micarl-" + env + "-" + in.best.at(env);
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
  for (const auto& env : sources.inputs.envs)
    sweep += "\\par\\medskip\\needspace{8\\baselineskip}\\noindent\\textbf{" + env + "}\\par\n" +  // kept with its table
             markdown_table_latex(render_block("sweep", {env}, sources));
  // The C5 check on E, as numbers the article's text can quote (\gridEdiffer{} of
  // \gridEsettings{} ...): empty until the grid is complete.
  const EpochGrid g = epoch_grid(sources.inputs);
  std::string grid = "% The grid's E = 64 against E = 128 (the C5 check on E); empty until the grid is stored.\n";
  const auto macro = [&grid](const std::string& name, const std::string& value) {
    grid += "\\newcommand{\\" + name + "}{" + value + "}\n";
  };
  const auto count = [&g](const std::string& env) {
    for (const auto& [e, c] : g.differ_by_env)
      if (e == env) return std::to_string(c);
    return std::string("?");
  };
  char median[32];
  std::snprintf(median, sizeof median, "%.2g", g.complete ? 100 * median_of(g.relative) : NAN);
  macro("gridEsettings", g.complete ? std::to_string(g.relative.size()) : "?");
  macro("gridEdiffer", g.complete ? std::to_string(g.differ) : "?");
  for (const auto& env : sources.inputs.envs)  // \gridEdifferCartPole for CartPole-v1 (a macro's name has letters only)
    macro("gridEdiffer" + env.substr(0, env.find('-')), count(env));
  macro("gridElearnSixtyFourOnly", g.complete ? std::to_string(g.learn_64_only) : "?");
  macro("gridElearnOneTwentyEightOnly", g.complete ? std::to_string(g.learn_128_only) : "?");
  macro("gridEmedianPercent", g.complete ? median : "?");
  return grid + "\\newcommand{\\costtable}{%\n" + markdown_table_latex(render_block("cost", {}, sources)) + "}\n" +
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
      "registry", po::value<std::string>()->default_value("configs/experiments.mk"),
      "the experiment registry: the environments, their best settings, the seeds, the grid, the ablations")(
      "best", po::value(&best)->multitoken(), "ENV=nN-etaX, the paper's best MicaRL setting per environment (instead of the registry's)")(
      "ablation", po::value(&in.ablations)->multitoken(), "CONFIG:SUFFIX, a choice compared: CONFIG against CONFIG-SUFFIX")(
      "out", po::value(&out)->default_value(""), "Markdown file (default: standard output)")(
      "latex", po::value<std::string>(), "also the same tables as a LaTeX fragment (paper/)")(
      "report", po::value<std::string>(), "also rewrite the generated blocks of this Markdown file (REPRODUCE.md)")(
      "check-report", po::value<std::string>(),
      "instead: write nothing, exit 1 if a generated block of this file (or the --out file) is not what the stored "
      "results give");
  po::variables_map vm;
  if (!parse_command_line(argc, argv, options, vm)) return 0;
  {
    const std::vector<std::string> ablations = in.ablations;  // --ablation replaces the registry's
    apply_registry(in, read_registry(vm["registry"].as<std::string>()));
    if (vm.count("ablation")) in.ablations = ablations;
    if (!best.empty()) in.best.clear(), in.best_n.clear(), in.best_eta.clear(), in.envs.clear();  // --best's instead
  }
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
  // The coverage study at the verdicts' two numbers of seeds: the paper's, and with seeds 6-10.
  const int all_seeds = static_cast<int>(in.seeds.size() + in.later_seeds.size());
  const std::string coverage = coverage_markdown(coverage_study(kCoverageTrials, static_cast<int>(in.seeds.size()))) + "\n" +
                               coverage_markdown(coverage_study(kCoverageTrials, all_seeds));
  const ReportSources sources{checks, ablations, in, coverage};
  const std::string md = claims_markdown(checks, ablations, coverage);
  std::vector<std::string> stale;  // the blocks of the report that differ from the new ones
  const std::string rendered = render_report(report, sources, &stale);  // before any write: a bad block writes nothing
  if (!check_path.empty()) {  // --check-report: one line per stale file or block, nothing written
    bool current = stale.empty();
    if (!out.empty() && (!std::ifstream(out) || read_report_file("--out", out) != md)) {
      std::cout << stale_line(out, "the claims report") << "\n";
      current = false;
    }
    if (!latex.empty() &&
        (!std::ifstream(latex) || read_report_file("--latex", latex) != claims_latex(checks, ablations) + report_latex(sources))) {
      std::cout << stale_line(latex, "the article's generated LaTeX", "make paper") << "\n";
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
