#include "results/report.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "environment.hpp"
#include "io/provenance.hpp"
#include "results/results_table.hpp"
#include "results/seed_statistics.hpp"

namespace micarl {

namespace {

const char* kMissing = "–";  // a cell without a value

// ---------------------------------------------------------------------------------------------
// Cells.

std::string formatted(const char* format, double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, x);
  return buf;
}
std::string number(double x) { return formatted("%.4g", x); }

// "mean ± std" of the values that are not NaN (population std, as the mean CSVs' NAME_std), or
// "–" when none is.
std::string mean_std(const std::vector<double>& values) {
  std::vector<double> present;
  for (double x : values)
    if (!std::isnan(x)) present.push_back(x);
  if (present.empty()) return kMissing;
  const double mean = mean_of(present);
  double var = 0;
  for (double x : present) var += (x - mean) * (x - mean);
  return number(mean) + " ± " + formatted("%.2g", std::sqrt(var / static_cast<double>(present.size())));
}

// "31 s", "9.1 min", "2.3 h".
std::string duration(double seconds) {
  if (seconds < 120) return formatted("%.0f s", seconds);
  if (seconds < 7200) return formatted("%.1f min", seconds / 60);
  return formatted("%.1f h", seconds / 3600);
}

std::string joined(const std::vector<std::string>& words, const std::string& separator) {
  std::string s;
  for (const auto& w : words) s += (s.empty() ? "" : separator) + w;
  return s;
}
std::string joined(const std::vector<int>& numbers, const std::string& separator) {
  std::vector<std::string> words;
  for (int x : numbers) words.push_back(std::to_string(x));
  return joined(words, separator);
}

// "| a | b |\n".
std::string row(const std::vector<std::string>& cells) { return "| " + joined(cells, " | ") + " |\n"; }
// The header and its rule.
std::string header(const std::vector<std::string>& cells) {
  std::string rule = "|";
  for (size_t k = 0; k < cells.size(); ++k) rule += "---|";
  return row(cells) + rule + "\n";
}

std::string runs_word(int n) { return std::to_string(n) + (n == 1 ? " run" : " runs"); }

bool stored(const std::string& path) { return std::filesystem::is_regular_file(path); }

// RESULTS/runs/CONFIG/seedK with EXT (".csv": the run, ".provenance": its provenance).
std::string run_path(const ReportSources& s, const std::string& config, int seed, const std::string& ext) {
  return s.inputs.results_dir + "/runs/" + config + "/seed" + std::to_string(seed) + ext;
}

// Each of the seeds of CONFIG (ReportSources' seeds, in order): its run, read once, or nothing
// when it is not stored (a malformed stored file is an error).
using StoredSeeds = std::vector<std::optional<ResultsTable>>;
StoredSeeds stored_seeds(const ReportSources& s, const std::string& config) {
  StoredSeeds seeds;
  for (int seed : s.inputs.seeds) {
    const std::string path = run_path(s, config, seed, ".csv");
    seeds.push_back(stored(path) ? std::optional<ResultsTable>(read_results(path)) : std::nullopt);
  }
  return seeds;
}

// The final value of COLUMN in each stored seed.
std::vector<double> finals_of(const StoredSeeds& seeds, const std::string& column) {
  std::vector<double> finals;
  for (const auto& run : seeds)
    if (run) finals.push_back(final_value(*run, column));
  return finals;
}

// The final reward of each seed, "–" for one not stored.
std::string per_seed_rewards(const StoredSeeds& seeds) {
  std::vector<std::string> cells;
  for (const auto& run : seeds) cells.push_back(run ? number(final_value(*run, "reward")) : kMissing);
  return joined(cells, ", ");
}

// ---------------------------------------------------------------------------------------------
// The kinds.

using Args = std::vector<std::string>;

void takes_no_arguments(const std::string& kind, const Args& args) {
  if (!args.empty()) throw std::invalid_argument(kind + " takes no arguments (got '" + joined(args, " ") + "')");
}

// summary: the verdict counts, as results/claims.md gives them.
std::string summary_block(const Args& args, const ReportSources& s) {
  takes_no_arguments("summary", args);
  return verdict_summary(s.checks) + ".\n";
}

// verdicts C1 C3 ...: the checks of those claims, in the report's order, each with its criterion
// (a verdict cannot be read without it: "lowest 471.9" holds against "never below 450").
std::string verdicts_block(const Args& args, const ReportSources& s) {
  if (args.empty()) throw std::invalid_argument("verdicts takes the claims to show (verdicts C1 C3 ...)");
  for (const auto& claim : args)
    if (std::none_of(s.checks.begin(), s.checks.end(), [&](const ClaimCheck& c) { return c.claim == claim; }))
      throw std::invalid_argument("verdicts: no check of claim '" + claim + "'");
  return claims_table_markdown(s.checks, args);
}

// A statement without the protocol in its parentheses ("CartPole: MicaRL oscillates less than DQN").
std::string statement_base(const std::string& what) { return what.substr(0, what.find(" (")); }

// changes protocol: each like-for-like check (on eval_end) beside the checks of the same statement
// on the paper's curves and on each algorithm's own evaluation reward, at seeds 1-5: which verdicts
// one evaluation protocol for every algorithm changes. changes seeds: the checks whose verdict at
// seeds 1-10 is of another kind than at seeds 1-5.
std::string changes_block(const Args& args, const ReportSources& s) {
  if (args.size() != 1 || (args[0] != "protocol" && args[0] != "seeds"))
    throw std::invalid_argument("changes takes protocol or seeds (changes protocol)");
  std::string md;
  if (args[0] == "protocol") {
    md = header({"claim", "statement", "on the paper's curves", "on each one's own evaluation reward", "like for like (eval_end)", "changed"});
    int like = 0, made = 0, changed = 0;
    for (const auto& c : s.checks) {
      if (c.what.find("eval_end") == std::string::npos) continue;
      ++like;
      const std::string base = statement_base(c.what);
      std::string paper = kMissing, own = kMissing;
      for (const auto& d : s.checks) {
        if (d.claim != c.claim || d.what.find("eval_end") != std::string::npos || statement_base(d.what) != base) continue;
        (d.what.find("the paper's curves") != std::string::npos ? paper : own) = verdict_kind(d.verdict);
      }
      const std::string end = verdict_kind(c.verdict);
      std::string differs = kMissing;
      if (end != "not run") {
        ++made;
        const bool other = (paper != kMissing && paper != end) || (own != kMissing && own != end);
        changed += other;
        differs = other ? "**yes**" : "no";
      }
      md += row({c.claim, table_cell(base), paper, own, end, differs});
    }
    md += "\n" + std::to_string(made) + " of the " + std::to_string(like) + " like-for-like checks are made" +
          (made ? "; " + std::to_string(changed) + " of them " + (changed == 1 ? "gives" : "give") +
                      " another verdict than the same statement on the paper's curves or on each one's own evaluation reward"
                : std::string(" (their runs have no eval_end column yet)")) +
          ".\n";
    return md;
  }
  md = header({"claim", "statement", "at seeds 1-5", "at seeds 1-10"});
  int made = 0, changed = 0;
  for (const auto& c : s.checks) {
    if (c.claim == "L" || c.verdict10.rfind("as at seeds 1-5", 0) == 0) continue;  // no seeds 6-10 (the longer runs, the grid)
    const std::string ten = verdict_kind(c.verdict10);
    if (ten == "not run") continue;
    ++made;
    if (ten == verdict_kind(c.verdict)) continue;
    ++changed;
    md += row({c.claim, table_cell(c.what), "**" + table_cell(c.verdict) + "**", "**" + table_cell(c.verdict10) + "**"});
  }
  if (!changed) md = "";
  md += (md.empty() ? "" : "\n") + std::string(made ? std::to_string(made) + (made == 1 ? " check is" : " checks are") +
                                                          " made at seeds 1-10; " + std::to_string(changed) + " of them " +
                                                          (changed == 1 ? "changes its" : "change their") + " verdict" +
                                                          (changed ? " (above)" : "")
                                                    : std::string("No check is made at seeds 1-10 yet (seeds 6-10 are not all stored)")) +
        ".\n";
  return md;
}

// coverage: the coverage study of the intervals, as results/claims.md ends with it.
std::string coverage_block(const Args& args, const ReportSources& s) {
  takes_no_arguments("coverage", args);
  if (s.coverage.empty()) throw std::invalid_argument("coverage: the coverage study was not computed");
  return s.coverage;
}

// final-values CONFIG...: each configuration's final values over its stored seeds.
std::string final_values_block(const Args& args, const ReportSources& s) {
  if (args.empty()) throw std::invalid_argument("final-values takes the configurations to show (final-values CONFIG ...)");
  const auto& seeds = s.inputs.seeds;
  std::string md = header({"configuration", "seeds", "final reward: mean ± std", "per seed", "final evaluation reward",
                           "final eval_end", "final loss", "final entropy", "final KL"});
  for (const auto& config : args) {
    const StoredSeeds runs = stored_seeds(s, config);
    const size_t found = static_cast<size_t>(std::count_if(runs.begin(), runs.end(), [](const auto& run) { return run.has_value(); }));
    std::vector<std::string> cells = {"`" + config + "`"};
    if (found == 0) {
      cells.resize(9, "not run");
    } else {
      const auto finals = [&runs](const std::string& column) { return mean_std(finals_of(runs, column)); };
      cells.push_back(found == seeds.size() ? std::to_string(seeds.size())
                                            : std::to_string(found) + " of " + std::to_string(seeds.size()));
      // eval_end (every algorithm's policy on the same episodes): only when every stored seed has it,
      // so that a mean is never over some seeds only.
      const bool all_end = std::all_of(runs.begin(), runs.end(), [](const auto& run) {
        return !run || has_column(*run, "eval_end");
      });
      cells.insert(cells.end(), {finals("reward"), per_seed_rewards(runs), finals("eval_reward"),
                                 all_end ? finals("eval_end") : std::string(kMissing), finals("loss"), finals("entropy"),
                                 finals("kl")});
    }
    md += row(cells);
  }
  return md;
}

// sweep ENV: the grid's seed's (sweep_seed) final training reward, eta by rows, (n, E) by columns.
std::string sweep_block(const Args& args, const ReportSources& s) {
  if (args.size() != 1) throw std::invalid_argument("sweep takes one environment id (sweep CartPole-v1)");
  const std::string& env = args[0];
  const auto& known = environment_ids();
  if (std::find(known.begin(), known.end(), env) == known.end())
    throw std::invalid_argument("sweep: unknown environment '" + env + "'");
  const ClaimInputs& in = s.inputs;
  std::vector<std::string> columns = {"eta"};
  for (int n : in.sweep_n)
    for (int e : in.sweep_epochs) columns.push_back("n = " + std::to_string(n) + ", E = " + std::to_string(e));
  std::string md = header(columns);
  int found = 0, settings = 0;
  std::map<std::string, double> at_64;  // "nN-etaX" -> final reward, the settings at E = 64
  for (const auto& eta : in.sweep_eta) {
    std::vector<std::string> cells = {eta};
    for (int n : in.sweep_n)
      for (int e : in.sweep_epochs) {
        const std::string path = run_path(s, sweep_config(env, n, eta, e), in.sweep_seed, ".csv");
        ++settings;
        if (!stored(path)) {
          cells.push_back(kMissing);
          continue;
        }
        ++found;
        const double reward = final_value(read_results(path), "reward");
        if (e == in.paper_epochs) at_64["n" + std::to_string(n) + "-eta" + eta] = reward;
        cells.push_back(number(reward));
      }
    md += row(cells);
  }
  md += "\n" + std::to_string(found) + " of " + std::to_string(settings) + " settings stored.";
  // Where the paper's setting stands among the grid's at E = 64 (one seed each: a reading, not a check).
  const auto paper = s.inputs.best.find(env);
  const std::size_t at_64_total = in.sweep_n.size() * in.sweep_eta.size();
  if (paper != s.inputs.best.end() && at_64.size() == at_64_total && at_64.count(paper->second)) {
    const double mine = at_64.at(paper->second);
    int higher = 0;
    double most = mine;
    for (const auto& [setting, reward] : at_64) higher += reward > mine, most = std::max(most, reward);
    md += " At E = 64 the paper's setting (" + paper->second + ") gives " + number(mine) + "; " +
          (higher == 0 ? "none of the other " + std::to_string(at_64_total - 1) + " gives more."
                       : std::to_string(higher) + " of the other " + std::to_string(at_64_total - 1) +
                             (higher == 1 ? " gives" : " give") + " more (the most: " + number(most) + ").");
  }
  return md + "\n";
}

// The class of runs each configuration's folder belongs to: its name, except in the grid, whose
// eta of one (env, n, E) make one class, "sweep micarl-ENV-nN-EE" (composed from the registry's
// axes, as the folders' names are).
std::map<std::string, std::string> grid_classes(const ClaimInputs& in) {
  std::map<std::string, std::string> classes;
  for (const auto& env : in.envs)
    for (int n : in.sweep_n)
      for (const auto& eta : in.sweep_eta)
        for (int e : in.sweep_epochs)
          classes[sweep_config(env, n, eta, e)] =
              "sweep micarl-" + env + "-n" + std::to_string(n) + "-E" + std::to_string(e);
  return classes;
}

// "median (min–max)" and the total of some wall times, "–" for none.
std::vector<std::string> time_cells(std::vector<double> seconds) {
  if (seconds.empty()) return {kMissing, kMissing};
  const auto [low, high] = std::minmax_element(seconds.begin(), seconds.end());
  double total = 0;
  for (double x : seconds) total += x;
  return {duration(median_of(seconds)) + " (" + duration(*low) + "–" + duration(*high) + ")", duration(total)};
}

// The wall time of each stored seed of CONFIG that has one in its provenance.
std::vector<double> stored_wall_times(const ReportSources& s, const std::string& config) {
  std::vector<double> seconds;
  for (int seed : s.inputs.seeds) {
    const std::string path = run_path(s, config, seed, ".provenance");
    if (const auto wall = wall_seconds(read_provenance(path), path)) seconds.push_back(*wall);
  }
  return seconds;
}

// cost: the wall time of the stored runs, per class of runs, from their provenance files.
std::string cost_block(const Args& args, const ReportSources& s) {
  takes_no_arguments("cost", args);
  struct RunClass {
    int stored = 0;
    std::vector<double> seconds;  // of those with a provenance that gives one
  };
  std::map<std::string, RunClass> classes;
  std::map<std::string, int> cpus;
  int resumed = 0, copied = 0;
  const auto grid = grid_classes(s.inputs);
  for (const auto& [config, files] : stored_configurations(s.inputs.results_dir + "/runs")) {
    const auto in_grid = grid.find(config);
    RunClass& c = classes[in_grid == grid.end() ? config : in_grid->second];
    for (const auto& file : files) {
      ++c.stored;
      const std::string path = provenance_path(file.second);
      const auto provenance = read_provenance(path);
      if (provenance.count("copied_from")) {  // a grid run copied from its twin (scripts/copy-same-run): no time
        ++copied;
        continue;
      }
      const auto wall = wall_seconds(provenance, path);
      if (!wall) continue;
      c.seconds.push_back(*wall);
      const auto cpu = provenance.find("cpu");
      if (cpu != provenance.end()) ++cpus[cpu->second];
      const auto again = provenance.find("resumed_from_checkpoint");
      resumed += again != provenance.end() && again->second == "yes";
    }
  }
  std::string md = header({"runs of", "stored", "timed", "wall time per run: median (min–max)", "total"});
  RunClass all;
  for (const auto& [name, c] : classes) {
    const auto times = time_cells(c.seconds);
    md += row({"`" + name + "`", std::to_string(c.stored), std::to_string(c.seconds.size()), times[0], times[1]});
    all.stored += c.stored;
    all.seconds.insert(all.seconds.end(), c.seconds.begin(), c.seconds.end());
  }
  const auto times = time_cells(all.seconds);
  md += row({"**all**", std::to_string(all.stored), std::to_string(all.seconds.size()), times[0], times[1]});
  std::vector<std::string> seen;
  for (const auto& [cpu, n] : cpus) seen.push_back(cpu + " (" + runs_word(n) + ")");
  md += "\n" + (seen.empty() ? std::string("No provenance names a CPU.") : (seen.size() == 1 ? "CPU: " : "CPUs: ") + joined(seen, ", ") + ".");
  md += resumed ? " " + runs_word(resumed) + " resumed from a checkpoint: the wall time of each counts its work before and after the checkpoint, not the work lost after it."
                : std::string(" No run resumed from a checkpoint.");
  if (copied)
    md += " " + runs_word(copied) + " of the grid " + (copied == 1 ? "is a copy" : "are copies") +
          " of the paper's run with the same settings (" + (copied == 1 ? "its" : "each one's") +
          " provenance says which): no time, not timed.";
  return md + "\n";
}

// status: how far the re-runs that the verdicts wait for have come. The stored runs outside the
// grid that have no eval_end column (what `make eval-end` runs again: the grid keeps its files),
// and the later seeds (the registry's more_seeds) of `make runs`' configurations that are stored.
std::string status_block(const Args& args, const ReportSources& s) {
  takes_no_arguments("status", args);
  const auto grid = grid_classes(s.inputs);
  int outside = 0, without = 0;
  for (const auto& [config, files] : stored_configurations(s.inputs.results_dir + "/runs")) {
    if (grid.count(config)) continue;
    for (const auto& file : files) {
      ++outside;
      std::ifstream in(file.second);
      std::string first;
      std::getline(in, first);
      const bool has = first.size() >= 9 && first.compare(first.size() - 9, 9, ",eval_end") == 0;
      without += !has;
    }
  }
  const std::vector<std::string> configs = paper_run_configurations(s.inputs);
  int later = 0, later_stored = 0;
  for (const auto& c : configs)
    for (int seed : s.inputs.later_seeds) {
      ++later;
      later_stored += stored(run_path(s, c, seed, ".csv"));
    }
  const auto& more = s.inputs.later_seeds;
  const bool run_of_seeds = !more.empty() && more.back() - more.front() + 1 == static_cast<int>(more.size());
  const std::string seeds = run_of_seeds ? std::to_string(more.front()) + "-" + std::to_string(more.back()) : joined(more, ", ");
  return "Of the " + runs_word(outside) + " stored outside the grid, " + std::to_string(without) +
         (without == 1 ? " has" : " have") + " no `eval_end` column (`make eval-end` runs " + (without == 1 ? "it" : "them") +
         " again). Of the " + runs_word(later) + " of seeds " + seeds + " of `make runs` (" + std::to_string(configs.size()) +
         " configurations), " + std::to_string(later_stored) + (later_stored == 1 ? " is" : " are") + " stored.\n";
}

// ablations: the package's own choices against the authors', the table of results/claims.md.
// With arguments, only the pairs whose variant's suffix begins with one of them (`ablations fan`:
// the fan-in comparisons).
std::string ablations_block(const Args& args, const ReportSources& s) {
  if (s.ablations.empty()) throw std::invalid_argument("ablations: no --ablation given to claims");
  if (args.empty()) return ablations_markdown(s.ablations);
  std::vector<AblationCheck> chosen;
  for (const auto& a : s.ablations) {
    const std::string suffix = a.variant.substr(a.baseline.size() + 1);
    for (const auto& prefix : args)
      if (suffix.rfind(prefix, 0) == 0) {
        chosen.push_back(a);
        break;
      }
  }
  if (chosen.empty()) throw std::invalid_argument("ablations " + joined(args, " ") + ": no ablation's suffix begins so");
  return ablations_markdown(chosen);
}

// anchors: the authors' own numbers beside ours. Their code run on this machine (CartPole-v1,
// n = 10, eta = 0.1, each of their seeds), and the curves of their repository's figures (the
// final value of each algorithm's curve), against the same configurations here.
std::string anchors_block(const Args& args, const ReportSources& s) {
  takes_no_arguments("anchors", args);
  const std::string dir = anchors_dir_of(s.inputs);
  const auto best = [&s](const std::string& env) {
    const auto it = s.inputs.best.find(env);
    if (it == s.inputs.best.end()) throw std::invalid_argument("anchors: no --best setting for " + env);
    return "micarl-" + env + "-" + it->second;
  };
  // Their KL averages over the actions: times |A| (2 on CartPole) it is ours, up to their 1e-12.
  const double kCartPoleActions = 2;
  std::string md = header({"CartPole-v1, n = 10, eta = 0.1", "seeds", "final reward: mean ± std", "per seed", "final loss",
                           "final entropy", "final KL (ours: summed over actions)", "wall time per run: median (min–max)"});
  std::vector<double> reward, loss, entropy, kl, seconds;
  std::vector<std::string> per_seed;
  for (const ResultsTable& run : authors_cartpole_runs(dir)) {
    reward.push_back(final_value(run, "reward"));
    per_seed.push_back(number(reward.back()));
    loss.push_back(final_value(run, "loss"));
    entropy.push_back(final_value(run, "entropy"));
    kl.push_back(kCartPoleActions * final_value(run, "kl"));
    double total = 0;
    for (double x : run.values("seconds")) total += x;
    seconds.push_back(total);
  }
  if (reward.empty()) throw std::invalid_argument("anchors: no authors-code/authors-cartpole-n10-eta0.1-seedK.csv under " + dir);
  md += row({"the authors' code, run on this machine", std::to_string(reward.size()), mean_std(reward), joined(per_seed, ", "),
             mean_std(loss), mean_std(entropy), mean_std(kl), time_cells(seconds)[0]});
  const std::string ours = best("CartPole-v1");
  const StoredSeeds ours_runs = stored_seeds(s, ours);
  const auto ours_reward = finals_of(ours_runs, "reward");
  std::vector<std::string> ours_seeds;
  for (double x : ours_reward) ours_seeds.push_back(number(x));
  md += row({"this package, `" + ours + "`", std::to_string(ours_reward.size()), mean_std(ours_reward), joined(ours_seeds, ", "),
             mean_std(finals_of(ours_runs, "loss")), mean_std(finals_of(ours_runs, "entropy")),
             mean_std(finals_of(ours_runs, "kl")), time_cells(stored_wall_times(s, ours))[0]});
  // Their repository's figures: what each curve ends at (the last 10 of its 100 points), against
  // the curve the paper plots here (MicaRL's training reward, the baselines' evaluation reward).
  md += "\n" + header({"the authors' repository figure, final reward", "MicaRL: figure", "MicaRL: here", "DQN: figure",
                       "DQN: here", "A2C: figure", "A2C: here"});
  for (const std::string& env : s.inputs.envs) {  // those of which their repository has a figure
    const std::string path = dir + "/authors-repository-figures/" + env + ".csv";
    if (!stored(path)) continue;
    const ResultsTable figure = read_results(path, ResultsKind::any);
    std::vector<std::string> cells = {env};
    for (const auto& [algo, config, column] : {std::tuple<std::string, std::string, std::string>{"MicaRL", best(env), "reward"},
                                               {"DQN", "dqn-" + env, "eval_reward"},
                                               {"A2C", "a2c-" + env, "eval_reward"}}) {
      cells.push_back(number(final_value(figure, "reward_" + algo)));
      cells.push_back(mean_std(finals_of(stored_seeds(s, config), column)));
    }
    md += row(cells);
  }
  return md;
}

// The leading number of a provenance value such as "4278.3 (sum of ...)", or nothing.
std::optional<double> leading_seconds(const std::map<std::string, std::string>& provenance, const std::string& key) {
  const auto it = provenance.find(key);
  if (it == provenance.end()) return std::nullopt;
  char* end = nullptr;
  const double x = std::strtod(it->second.c_str(), &end);
  if (end == it->second.c_str() || !std::isfinite(x) || x < 0 || (*end != '\0' && *end != ' ')) return std::nullopt;
  return x;
}

// authors-runs: the runs of the authors' own code (make authors-runs, results/authors/CONFIG/), one
// row per configuration stored or in progress, its settings read from the runs' provenance files.
std::string authors_runs_block(const Args& args, const ReportSources& s) {
  takes_no_arguments("authors-runs", args);
  namespace fs = std::filesystem;
  const std::string root = s.inputs.results_dir + "/authors";
  std::string md = header({"their code (`results/authors/`)", "settings", "seeds stored (of those planned)", "iterations",
                           "final reward per seed", "MountainCar: first iteration above -190", "wall time per run",
                           "CPU time per run", "in progress"});
  std::vector<fs::path> dirs;
  if (fs::is_directory(root))
    for (const auto& entry : fs::directory_iterator(root))
      if (entry.is_directory()) dirs.push_back(entry.path());
  std::sort(dirs.begin(), dirs.end());
  if (dirs.empty()) return md + row({"none stored yet (`make authors-runs`)", kMissing, "0", kMissing, kMissing, kMissing,
                                     kMissing, kMissing, kMissing});
  for (const auto& dir : dirs) {
    std::vector<std::string> finals, first_learning;
    std::vector<int> seeds;
    std::vector<double> wall, cpu;
    std::string settings = kMissing, iterations = kMissing;
    bool mountain_car = false;
    for (const auto& [seed, path] : seed_files_in(dir.string())) {
      const ResultsTable run = read_results(path, ResultsKind::any);
      const std::string prov_path = fs::path(path).replace_extension(".provenance").string();
      const auto prov = read_provenance(prov_path);
      const auto field = [&](const std::string& key) {
        const auto it = prov.find(key);
        if (it == prov.end()) throw ResultsFileError(prov_path + ": no " + key);
        return it->second;
      };
      const std::string env = field("env_id"), n = field("nb_add_neurone_per_iter"), eta = field("eta");
      settings = "`" + env + "`, n = " + n + ", eta = " + eta;
      mountain_car = env == "MountainCar-v0";
      iterations = std::to_string(run.values("reward").size());
      seeds.push_back(seed);
      finals.push_back(std::to_string(seed) + ": " + number(final_value(run, "reward")));
      const long first = first_row_above(run, "reward", kMountainCarLearnsAbove);
      first_learning.push_back(std::to_string(seed) + ": " + (first ? std::to_string(first) : "never"));
      if (const auto w = leading_seconds(prov, "wall_seconds")) wall.push_back(*w);
      if (const auto c = leading_seconds(prov, "cpu_seconds")) cpu.push_back(*c);
    }
    const auto in_progress = runs_in_progress(dir.string());
    // No seed stored yet: the settings of a run in progress that keeps them.
    for (const auto& run : in_progress)
      if (settings == kMissing && run.progress.count("env_id") && run.progress.count("nb_add_neurone_per_iter") &&
          run.progress.count("eta")) {
        const std::string env = run.progress.at("env_id");
        settings = "`" + env + "`, n = " + run.progress.at("nb_add_neurone_per_iter") + ", eta = " + run.progress.at("eta");
        mountain_car = env == "MountainCar-v0";
      }
    // The seeds the registry's authors_plan gives this folder, beside those stored.
    std::string stored = seeds.empty() ? "none" : joined(seeds, ", ");
    if (const auto plan = s.inputs.authors_seeds.find(dir.filename().string()); plan != s.inputs.authors_seeds.end()) {
      stored += authors_seeds_not_stored(s.inputs, plan->first, seeds).empty() ? " (all planned)"
                                                                                : " (of " + joined(plan->second, ", ") + ")";
    }
    md += row({"`" + dir.filename().string() + "`", settings, stored, iterations,
               finals.empty() ? kMissing : joined(finals, "; "),
               mountain_car && !first_learning.empty() ? joined(first_learning, "; ") : kMissing, time_cells(wall)[0], time_cells(cpu)[0],
               in_progress.empty() ? kMissing : runs_in_progress_words(in_progress, mountain_car)});
  }
  return md;
}

// bench FILE [NAME...]: a stored `make bench-log` log (RESULTS/bench/FILE): the machine it was
// taken on, how busy it was, and its figures (NAME...: only those, in that order; a figure's
// `_of_peak` ratio beside it when the log has one).
// A stored bench log (make bench-log): its provenance lines (# KEY = VALUE) and its figures.
struct BenchLog {
  std::string path;
  std::map<std::string, std::string> about;
  std::vector<std::pair<std::string, std::pair<std::string, std::string>>> figures;  // name -> (value, unit)
  const std::pair<std::string, std::string>* find(const std::string& name) const {
    for (const auto& f : figures)
      if (f.first == name) return &f.second;
    return nullptr;
  }
  // A figure the block names: (value, unit), or an error naming the log.
  const std::pair<std::string, std::string>& figure(const std::string& name) const {
    const auto* f = find(name);
    if (!f) throw ResultsFileError(path + ": no figure " + name);
    return *f;
  }
  std::string field(const std::string& key) const { return about.count(key) ? about.at(key) : std::string(kMissing); }
};

BenchLog read_bench_log(const std::string& file, const ReportSources& s) {
  BenchLog log;
  log.path = s.inputs.results_dir + "/bench/" + file;
  std::ifstream in(log.path);
  if (!in) throw ResultsFileError(log.path + ": no such stored bench log (make bench-log)");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("# ", 0) == 0) {
      const size_t eq = line.find(" = ");
      if (eq != std::string::npos) log.about[line.substr(2, eq - 2)] = line.substr(eq + 3);
    } else if (line.rfind("bench: ", 0) == 0) {
      std::istringstream words(line.substr(7));
      std::string name, value, unit;
      if (!(words >> name >> value >> unit)) throw ResultsFileError(log.path + ": a bench line without NAME VALUE UNIT: " + line);
      log.figures.push_back({name, {value, unit}});
    }
  }
  if (!log.find("fma_peak_fp32")) throw ResultsFileError(log.path + ": no fma_peak_fp32 figure");
  return log;
}

// The log's line of provenance: the machine, the build, how quiet the machine was.
std::string bench_about(const std::string& file, const BenchLog& log) {
  return "`results/bench/" + file + "`: " + log.field("cpu") + ", " + log.field("march") + " (" + log.field("compiler") +
         "), commit " + log.field("source_commit").substr(0, 7) + ", " + log.field("date") + "; load average before " +
         log.field("load_average_before") + "; other processes: " + log.field("other_processes_cpu") + ".\n\n";
}

// bench-targets FILE NAME OP LIMIT...: targets set on a log's figures (OP: <, <=, >= or >), each
// row the figure, its value and whether the target is met, so that no verdict is typed by hand.
std::string bench_targets_block(const Args& args, const ReportSources& s) {
  if (args.size() < 4 || (args.size() - 1) % 3 != 0)
    throw std::invalid_argument("bench-targets takes a stored log and triples NAME OP LIMIT (OP: <, <=, >= or >)");
  const BenchLog log = read_bench_log(args[0], s);
  std::string md = bench_about(args[0], log) + header({"figure", "target", "value", "met"});
  for (size_t k = 1; k < args.size(); k += 3) {
    const std::string &name = args[k], &op = args[k + 1];
    if (op != "<" && op != "<=" && op != ">=" && op != ">")
      throw std::invalid_argument("bench-targets: OP is <, <=, >= or >, not " + op);
    const auto& f = log.figure(name);
    char* end = nullptr;
    const double limit = std::strtod(args[k + 2].c_str(), &end);
    if (args[k + 2].empty() || *end != '\0') throw std::invalid_argument("bench-targets: the limit '" + args[k + 2] + "' is not a number");
    const double value = std::strtod(f.first.c_str(), nullptr);
    const bool met = op == "<" ? value < limit : op == "<=" ? value <= limit : op == ">=" ? value >= limit : value > limit;
    md += row({"`" + name + "`", op + " " + args[k + 2] + " " + f.second, number(value) + " " + f.second,
               met ? "**met**" : "**not met**"});
  }
  return md;
}

std::string bench_block(const Args& args, const ReportSources& s) {
  if (args.empty()) throw std::invalid_argument("bench takes a stored log of results/bench/ (bench FILE [NAME...])");
  const BenchLog log = read_bench_log(args[0], s);
  std::string md = bench_about(args[0], log);
  md += header({"figure", "value", "unit", "of the FP32 peak (same run)"});
  std::vector<std::string> names(args.begin() + 1, args.end());
  if (names.empty())
    for (const auto& f : log.figures)
      if (f.first.size() < 8 || f.first.compare(f.first.size() - 8, 8, "_of_peak") != 0) names.push_back(f.first);
  for (const auto& name : names) {
    const auto& f = log.figure(name);
    const std::string base = name.size() > 7 && name.compare(name.size() - 7, 7, "_gflops") == 0 ? name.substr(0, name.size() - 7) : name;
    // The ratio the bench printed, else (a GFLOP/s figure) this figure over the same run's peak.
    const auto* ratio = log.find(base + "_of_peak");
    const double value = std::strtod(f.first.c_str(), nullptr), peak = std::strtod(log.figure("fma_peak_fp32").first.c_str(), nullptr);
    const std::string of_peak = ratio                                                        ? number(std::strtod(ratio->first.c_str(), nullptr))
                                : f.second == "GFLOP/s" && name != "fma_peak_fp32" && peak > 0 ? number(value / peak)
                                                                                              : std::string(kMissing);
    md += row({"`" + name + "`", number(value), f.second, of_peak});
  }
  return md;
}

using Renderer = std::string (*)(const Args&, const ReportSources&);
const std::map<std::string, Renderer>& renderers() {
  static const std::map<std::string, Renderer> kinds = {{"summary", summary_block},
                                                         {"verdicts", verdicts_block},
                                                         {"coverage", coverage_block},
                                                         {"final-values", final_values_block},
                                                         {"sweep", sweep_block},
                                                         {"cost", cost_block},
                                                         {"ablations", ablations_block},
                                                         {"anchors", anchors_block},
                                                         {"authors-runs", authors_runs_block},
                                                         {"bench", bench_block}, {"bench-targets", bench_targets_block},
                                                         {"status", status_block},
                                                         {"changes", changes_block}};
  return kinds;
}

// ---------------------------------------------------------------------------------------------
// The markers.

const std::string kBegin = "<!-- begin generated:", kBeginWord = "<!-- begin generated", kEnd = "<!-- end generated -->",
                  kEndWord = "<!-- end generated", kClose = "-->";

std::string trimmed(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r\n"), last = s.find_last_not_of(" \t\r\n");
  return first == std::string::npos ? std::string() : s.substr(first, last - first + 1);
}

bool starts_with(const std::string& s, const std::string& prefix) { return s.rfind(prefix, 0) == 0; }

}  // namespace

std::string ReportPart::name() const { return args.empty() ? kind : kind + " " + joined(args, " "); }

Report parse_report(const std::string& file, const std::string& text) {
  Report report{file, {}};
  const auto where = [&file](int line) { return file + ":" + std::to_string(line) + ": "; };
  const auto add_text = [&report](const std::string& line) {
    if (report.parts.empty() || report.parts.back().block) report.parts.push_back({});
    report.parts.back().text += line;
  };
  int open = 0;  // the line of the begin marker of the block being read, 0 outside blocks
  int number = 0;
  for (size_t at = 0; at < text.size();) {
    const size_t newline = text.find('\n', at);
    const size_t next = newline == std::string::npos ? text.size() : newline + 1;
    const std::string line = text.substr(at, next - at), marker = trimmed(line);
    at = next;
    ++number;
    if (starts_with(marker, kBeginWord)) {
      if (open) throw std::invalid_argument(where(number) + "a begin marker inside the block begun at line " + std::to_string(open) + " (blocks do not nest)");
      if (!starts_with(marker, kBegin) || marker.size() < kBegin.size() + kClose.size() ||
          marker.compare(marker.size() - kClose.size(), kClose.size(), kClose) != 0)
        throw std::invalid_argument(where(number) + "a begin marker reads '" + kBegin + " KIND ARG... " + kClose + "'");
      std::istringstream words(marker.substr(kBegin.size(), marker.size() - kBegin.size() - kClose.size()));
      ReportPart block;
      block.block = true;
      block.line = number;
      if (!(words >> block.kind)) throw std::invalid_argument(where(number) + "a begin marker without a KIND");
      if (!renderers().count(block.kind)) {
        std::vector<std::string> known;
        for (const auto& k : renderers()) known.push_back(k.first);
        throw std::invalid_argument(where(number) + "unknown generated block '" + block.kind + "' (known: " + joined(known, ", ") + ")");
      }
      for (std::string arg; words >> arg;) block.args.push_back(arg);
      add_text(line);
      report.parts.push_back(block);
      open = number;
    } else if (starts_with(marker, kEndWord)) {
      if (marker != kEnd) throw std::invalid_argument(where(number) + "an end marker reads '" + kEnd + "'");
      if (!open) throw std::invalid_argument(where(number) + "an end marker without a begin marker");
      open = 0;
      add_text(line);
    } else if (open) {
      report.parts.back().text += line;
    } else {
      add_text(line);
    }
  }
  if (open) throw std::invalid_argument(where(open) + "the block '" + report.parts.back().name() + "' begun here has no end marker");
  return report;
}

std::string render_block(const std::string& kind, const std::vector<std::string>& args, const ReportSources& sources) {
  const auto it = renderers().find(kind);
  if (it == renderers().end()) throw std::invalid_argument("unknown generated block '" + kind + "'");
  return it->second(args, sources);
}

std::string render_report(const Report& report, const ReportSources& sources, std::vector<std::string>* stale) {
  std::string out;
  for (const auto& part : report.parts) {
    if (!part.block) {
      out += part.text;
      continue;
    }
    std::string fresh;
    try {
      fresh = render_block(part.kind, part.args, sources);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(report.file + ":" + std::to_string(part.line) + ": " + e.what());
    }
    if (stale && fresh != part.text) stale->push_back(part.name());
    out += fresh;
  }
  return out;
}

std::string read_report_file(const std::string& option, const std::string& path) {
  struct stat st;
  if (::stat(path.c_str(), &st) != 0) throw std::invalid_argument(option + " " + path + ": " + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) throw std::invalid_argument(option + " " + path + " is not a regular file");
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in) throw std::invalid_argument(option + " " + path + ": cannot be read");
  return text.str();
}

std::string stale_line(const std::string& file, const std::string& subject, const std::string& remedy) {
  return file + ": " + subject + " is not what the stored results give (run " + remedy + ")";
}

}  // namespace micarl
