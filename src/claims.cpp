#include "claims.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <regex>
#include <cstdint>
#include <boost/program_options.hpp>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <numeric>
#include <sstream>

#include "command_line.hpp"
#include "environment.hpp"
#include "input_checks.hpp"
#include "output_file.hpp"
#include "results_table.hpp"

namespace micarl {

namespace {

const char* kHolds = "holds";
const char* kFails = "does not hold";
const char* kNotRun = "not run";

// The seeds of one configuration, and the mean curve of those stored; `missing` names the others.
struct Curves {
  std::string config;
  std::vector<ResultsTable> seeds;
  ResultsTable mean;
  std::string missing;
  size_t wanted = 0;  // seeds asked for
  bool complete() const { return missing.empty(); }
};

bool file_exists(const std::string& path) { return std::ifstream(path).good(); }

Curves load(const ClaimInputs& in, const std::string& config, const std::vector<int>& seeds) {
  Curves c;
  c.config = config;
  c.wanted = seeds.size();
  std::string absent;
  for (int seed : seeds) {
    const std::string path = in.results_dir + "/runs/" + config + "/seed" + std::to_string(seed) + ".csv";
    if (!file_exists(path)) {
      absent += (absent.empty() ? "" : ",") + std::to_string(seed);
      continue;
    }
    c.seeds.push_back(read_results(path));  // a malformed stored file is an error, not a verdict
  }
  if (!absent.empty()) c.missing = in.results_dir + "/runs/" + config + "/seed{" + absent + "}.csv";
  if (!c.seeds.empty()) c.mean = mean_over_runs(c.seeds);
  return c;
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

// Mean of column NAME_mean over rows [first, last) of the seed-mean curve (negative: from the end).
double window_mean(const Curves& c, const std::string& name, long first, long last) {
  const auto v = c.mean.values(name + "_mean");
  const long n = static_cast<long>(v.size());
  if (first < 0) first += n;
  if (last <= 0) last += n;
  first = std::max(0L, first);
  last = std::min(n, last);
  double sum = 0;
  long count = 0;
  for (long k = first; k < last; ++k)
    if (!std::isnan(v[k])) sum += v[k], ++count;
  return count ? sum / count : NAN;
}
double final_value(const Curves& c, const std::string& name) { return window_mean(c, name, -10, 0); }
double final_std(const Curves& c, const std::string& name) {
  const auto v = c.mean.values(name + "_std");
  double sum = 0;
  for (size_t k = v.size() - std::min<size_t>(10, v.size()); k < v.size(); ++k) sum += v[k];
  return sum / std::min<size_t>(10, v.size());
}

// Mean over seeds of the standard deviation of a seed's curve over its last `rows` rows.
double late_oscillation(const Curves& c, const std::string& name, size_t rows) {
  double total = 0;
  for (const auto& seed : c.seeds) {
    const auto v = seed.values(name);
    const size_t from = v.size() - std::min(rows, v.size());
    double mean = 0, var = 0;
    for (size_t k = from; k < v.size(); ++k) mean += v[k];
    mean /= (v.size() - from);
    for (size_t k = from; k < v.size(); ++k) var += (v[k] - mean) * (v[k] - mean);
    total += std::sqrt(var / (v.size() - from));
  }
  return total / c.seeds.size();
}

std::string fmt(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", x);
  return buf;
}

ClaimCheck check(const std::string& claim, const std::string& what, const std::string& criterion) {
  return ClaimCheck{claim, what, criterion, "", ""};
}

// A check that needs these curves, computed by `body` on the seeds that are stored. With none of
// a curve's seeds stored the verdict is "not run"; with only some, the verdict is marked
// provisional and says how many seeds it rests on.
template <class Body>
ClaimCheck with(const std::vector<const Curves*>& needed, ClaimCheck c, Body&& body) {
  std::string missing;
  size_t fewest = SIZE_MAX, wanted = 0;
  for (const Curves* curves : needed) {
    if (!curves->complete()) missing += (missing.empty() ? "" : "; ") + curves->missing;
    fewest = std::min(fewest, curves->seeds.size());
    wanted = curves->wanted;
  }
  if (fewest == 0) {
    c.measured = "missing: " + missing;
    c.verdict = kNotRun;
    return c;
  }
  const bool ok = body(c.measured);
  c.verdict = ok ? kHolds : kFails;
  if (!missing.empty()) {
    c.verdict += " (provisional: " + std::to_string(fewest) + " of " + std::to_string(wanted) + " seeds)";
    c.measured += "; on the stored seeds only, missing: " + missing;
  }
  return c;
}

}  // namespace

std::vector<ClaimCheck> evaluate_claims(const ClaimInputs& in) {
  std::vector<ClaimCheck> out;
  auto curves = [&](const std::string& config) { return load(in, config, in.seeds); };

  // C1 CartPole-v1.
  {
    const Curves m = curves(micarl_config(in, "CartPole-v1")), dqn = curves("dqn-CartPole-v1"), a2c = curves("a2c-CartPole-v1");
    out.push_back(with({&m}, check("C1", "CartPole: MicaRL reaches 500 after a brief phase and stays there",
                                   "final reward (mean of the last 10 rows of the 5-seed mean) >= 475, and after the first row "
                                   "whose 5-seed mean is >= 475 it never falls below 450"),
                       [&](std::string& s) {
                         const auto r = m.mean.values("reward_mean");
                         const auto first = std::find_if(r.begin(), r.end(), [](double x) { return x >= 475; });
                         const double after = first == r.end() ? NAN : *std::min_element(first, r.end());
                         const double fin = final_value(m, "reward");
                         s = "final " + fmt(fin) + "; first row >= 475: " +
                             (first == r.end() ? std::string("never") : std::to_string(first - r.begin() + 1)) +
                             "; lowest after it " + fmt(after);
                         return fin >= 475 && first != r.end() && after >= 450;
                       }));
    out.push_back(with({&m}, check("C1", "CartPole: MicaRL's Bellman residual falls to about 1e-3",
                                   "final loss <= 1e-2 (within a factor 10 of 1e-3)"),
                       [&](std::string& s) {
                         const double fin = final_value(m, "loss");
                         s = "final loss " + fmt(fin);
                         return fin <= 1e-2;
                       }));
    out.push_back(with({&m}, check("C1", "CartPole: the KL between successive MicaRL policies goes to zero",
                                   "final KL <= 5% of the largest row's KL"),
                       [&](std::string& s) {
                         const auto kl = m.mean.values("kl_mean");
                         const double top = *std::max_element(kl.begin(), kl.end()), fin = final_value(m, "kl");
                         s = "final KL " + fmt(fin) + ", largest " + fmt(top);
                         return fin <= 0.05 * top;
                       }));
    out.push_back(with({&m}, check("C1", "CartPole: MicaRL's normalised entropy stays high, about 0.65",
                                   "final normalised entropy in [0.5, 0.8]"),
                       [&](std::string& s) {
                         const double fin = final_value(m, "entropy");
                         s = "final entropy " + fmt(fin);
                         return fin >= 0.5 && fin <= 0.8;
                       }));
    for (const Curves* b : {&dqn, &a2c}) {
      const std::string name = b == &dqn ? "DQN" : "A2C";
      out.push_back(with({b}, check("C1", "CartPole: " + name + " reaches 500 at times but oscillates",
                                    "some seed's evaluation reward reaches >= 475, and most seeds that reach it later fall "
                                    "below 400"),
                         [&](std::string& s) {
                           int reached = 0, fell = 0;
                           for (const auto& seed : b->seeds) {
                             const auto r = seed.values("eval_reward");
                             const auto first = std::find_if(r.begin(), r.end(), [](double x) { return x >= 475; });
                             if (first == r.end()) continue;
                             ++reached;
                             if (*std::min_element(first, r.end()) < 400) ++fell;
                           }
                           s = std::to_string(reached) + " of " + std::to_string(b->seeds.size()) + " seeds reach 475; " +
                               std::to_string(fell) + " of those fall below 400 later";
                           return reached > 0 && 2 * fell > reached;
                         }));
    }
  }

  // C2 Acrobot-v1 and Pendulum-v1.
  for (const std::string env : {"Acrobot-v1", "Pendulum-v1"}) {
    const Curves m = curves(micarl_config(in, env)), dqn = curves("dqn-" + env), a2c = curves("a2c-" + env);
    out.push_back(with({&m, &dqn}, check("C2", env + ": MicaRL about as good as DQN",
                                         "MicaRL's final reward >= DQN's final evaluation reward - 10% of its magnitude"),
                       [&](std::string& s) {
                         const double a = final_value(m, "reward"), b = final_value(dqn, "eval_reward");
                         s = "MicaRL " + fmt(a) + ", DQN " + fmt(b);
                         return a >= b - 0.1 * std::fabs(b);
                       }));
    out.push_back(with({&m, &a2c}, check("C2", env + ": MicaRL clearly better than A2C",
                                         "MicaRL's final reward exceeds A2C's by more than the sum of their final seed stds"),
                       [&](std::string& s) {
                         const double a = final_value(m, "reward"), b = final_value(a2c, "eval_reward");
                         const double gap = final_std(m, "reward") + final_std(a2c, "eval_reward");
                         s = "MicaRL " + fmt(a) + ", A2C " + fmt(b) + ", stds summed " + fmt(gap);
                         return a - b > gap;
                       }));
    out.push_back(with({&m, &dqn}, check("C2", env + ": MicaRL oscillates less than DQN",
                                         "mean over seeds of a seed curve's std over its last 50 rows: MicaRL < DQN"),
                       [&](std::string& s) {
                         const double a = late_oscillation(m, "reward", 50), b = late_oscillation(dqn, "eval_reward", 50);
                         s = "MicaRL " + fmt(a) + ", DQN " + fmt(b);
                         return a < b;
                       }));
    out.push_back(with({&m}, check("C2", env + ": a Bellman error persists as the network grows",
                                   "MicaRL's final loss >= 25% of its mean loss over rows 11-20"),
                       [&](std::string& s) {
                         const double fin = final_value(m, "loss"), early = window_mean(m, "loss", 10, 20);
                         s = "final " + fmt(fin) + ", rows 11-20 " + fmt(early);
                         return fin >= 0.25 * early;
                       }));
  }

  // C3 MountainCar-v0.
  {
    const std::string env = "MountainCar-v0";
    const Curves m = curves(micarl_config(in, env)), dqn = curves("dqn-" + env), a2c = curves("a2c-" + env);
    out.push_back(with({&m}, check("C3", "MountainCar: MicaRL learns nothing, with entropy near 1",
                                   "final reward <= -199 and final normalised entropy >= 0.95"),
                       [&](std::string& s) {
                         const double r = final_value(m, "reward"), h = final_value(m, "entropy");
                         s = "final reward " + fmt(r) + ", entropy " + fmt(h);
                         return r <= -199 && h >= 0.95;
                       }));
    out.push_back(with({&a2c}, check("C3", "MountainCar: A2C learns nothing", "final evaluation reward <= -199"),
                       [&](std::string& s) {
                         const double r = final_value(a2c, "eval_reward");
                         s = "final " + fmt(r);
                         return r <= -199;
                       }));
    out.push_back(with({&dqn}, check("C3", "MountainCar: DQN does learn", "final evaluation reward > -190"),
                       [&](std::string& s) {
                         const double r = final_value(dqn, "eval_reward");
                         s = "final " + fmt(r);
                         return r > -190;
                       }));
  }

  // C4 n in {10, 20, 50} at each environment's best eta.
  for (const std::string env : {"CartPole-v1", "Acrobot-v1", "Pendulum-v1", "MountainCar-v0"}) {
    const std::string eta = eta_of(in, env);
    const Curves n10 = curves("micarl-" + env + "-n10-" + eta), n20 = curves("micarl-" + env + "-n20-" + eta),
                 n50 = curves("micarl-" + env + "-n50-" + eta);
    if (env != "MountainCar-v0")
      out.push_back(with({&n10, &n20, &n50}, check("C4", env + ": larger n learns faster at first",
                                                   "mean reward over the first 10 rows increases with n (10 < 20 < 50)"),
                         [&](std::string& s) {
                           const double a = window_mean(n10, "reward", 0, 10), b = window_mean(n20, "reward", 0, 10),
                                        c = window_mean(n50, "reward", 0, 10);
                           s = "n10 " + fmt(a) + ", n20 " + fmt(b) + ", n50 " + fmt(c);
                           return a < b && b < c;
                         }));
    out.push_back(with({&n10, &n20, &n50}, check("C4", env + ": final rewards about the same for n = 10, 20, 50",
                                                 "spread of the three final rewards <= 10% of their mean magnitude"),
                       [&](std::string& s) {
                         const double a = final_value(n10, "reward"), b = final_value(n20, "reward"), c = final_value(n50, "reward");
                         const double spread = std::max({a, b, c}) - std::min({a, b, c});
                         const double scale = (std::fabs(a) + std::fabs(b) + std::fabs(c)) / 3;
                         s = "n10 " + fmt(a) + ", n20 " + fmt(b) + ", n50 " + fmt(c) + "; spread " + fmt(spread);
                         return spread <= 0.1 * scale;
                       }));
    out.push_back(with({&n50}, check("C4", env + ": the Bellman residual may grow with time for larger n (n = 50)",
                                     "n = 50: final loss > 1.5 x its mean loss over rows 11-20"),
                       [&](std::string& s) {
                         const double fin = final_value(n50, "loss"), early = window_mean(n50, "loss", 10, 20);
                         s = "final " + fmt(fin) + ", rows 11-20 " + fmt(early);
                         return fin > 1.5 * early;
                       }));
  }

  // C5 needs the grid of Sec. 5 (`make sweep`, seed 1 of each setting).
  {
    ClaimCheck eta_vs_n = check("C5", "MicaRL is more sensitive to eta than to n",
                                "per environment, over the sweep at E = 64: mean over n of the final-reward range across "
                                "eta exceeds the mean over eta of the range across n, in at least 3 of 4 environments");
    ClaimCheck epochs = check("C5", "E = 64 and E = 128 give similar results",
                              "median over (env, n, eta) of |final(E=128) - final(E=64)| / |final(E=64)| <= 10%");
    const std::vector<int> ns = {10, 20, 50};
    const std::vector<std::string> etas = {"0.01", "0.1", "0.5", "1", "5"};
    const std::vector<std::string> envs = {"CartPole-v1", "Acrobot-v1", "Pendulum-v1", "MountainCar-v0"};
    auto sweep = [&](const std::string& env, int n, const std::string& eta, int epochs_count) {
      return load(in, "sweep/micarl-" + env + "-n" + std::to_string(n) + "-eta" + eta + "-E" + std::to_string(epochs_count), {1});
    };
    std::string missing;
    std::map<std::string, double> final_reward;
    for (const auto& env : envs)
      for (int n : ns)
        for (const auto& eta : etas)
          for (int e : {64, 128}) {
            const Curves c = sweep(env, n, eta, e);
            if (!c.complete()) {
              missing = c.missing;
              continue;
            }
            final_reward[env + "/" + std::to_string(n) + "/" + eta + "/" + std::to_string(e)] = final_value(c, "reward");
          }
    if (!missing.empty()) {
      for (ClaimCheck* c : {&eta_vs_n, &epochs}) {
        c->measured = "the sweep is not complete (for example " + missing + " is missing): run `make sweep`";
        c->verdict = kNotRun;
      }
    } else {
      auto f = [&](const std::string& env, int n, const std::string& eta, int e) {
        return final_reward.at(env + "/" + std::to_string(n) + "/" + eta + "/" + std::to_string(e));
      };
      int eta_wins = 0;
      for (const auto& env : envs) {
        double by_eta = 0, by_n = 0;
        for (int n : ns) {
          double lo = INFINITY, hi = -INFINITY;
          for (const auto& eta : etas) lo = std::min(lo, f(env, n, eta, 64)), hi = std::max(hi, f(env, n, eta, 64));
          by_eta += (hi - lo) / ns.size();
        }
        for (const auto& eta : etas) {
          double lo = INFINITY, hi = -INFINITY;
          for (int n : ns) lo = std::min(lo, f(env, n, eta, 64)), hi = std::max(hi, f(env, n, eta, 64));
          by_n += (hi - lo) / etas.size();
        }
        eta_vs_n.measured += env + ": eta " + fmt(by_eta) + " vs n " + fmt(by_n) + "; ";
        eta_wins += by_eta > by_n;
      }
      eta_vs_n.verdict = eta_wins >= 3 ? kHolds : kFails;
      std::vector<double> rel;
      for (const auto& env : envs)
        for (int n : ns)
          for (const auto& eta : etas)
            rel.push_back(std::fabs(f(env, n, eta, 128) - f(env, n, eta, 64)) / std::max(1e-9, std::fabs(f(env, n, eta, 64))));
      std::sort(rel.begin(), rel.end());
      const double median = rel[rel.size() / 2];
      epochs.measured = "median relative difference " + fmt(median);
      epochs.verdict = median <= 0.1 ? kHolds : kFails;
    }
    out.push_back(eta_vs_n);
    out.push_back(epochs);
  }
  return out;
}

std::string claims_markdown(const std::vector<ClaimCheck>& checks) {
  std::ostringstream md;
  int holds = 0, fails = 0, not_run = 0;
  int provisional = 0;
  for (const auto& c : checks) {
    if (c.verdict.find("provisional") != std::string::npos)
      ++provisional;
    else
      (c.verdict == kHolds ? holds : c.verdict == kFails ? fails : not_run)++;
  }
  md << "# Verdicts on the paper's claims\n\n"
     << "Computed by `build/micarl claims` from the runs stored under `results/runs/` (five seeds each; the "
        "sweep, seed 1). \"final\" is the mean of the last 10 rows (the last 100 000 steps) of the five-seed mean "
        "curve; MicaRL is judged on its training reward and the baselines on their evaluation reward, as the paper "
        "plots them. The criteria are ours: the paper states its claims in words.\n\n"
     << holds << " checks hold, " << fails << " do not hold, " << provisional
     << " have a provisional verdict (some seeds still missing), " << not_run << " not run.\n\n"
     << "| claim | statement | criterion | measured | verdict |\n|---|---|---|---|---|\n";
  for (const auto& c : checks)
    md << "| " << c.claim << " | " << c.what << " | " << c.criterion << " | " << c.measured << " | **" << c.verdict << "** |\n";
  return md.str();
}

namespace {

// --results is a directory and every --best names a configuration with a stored run: otherwise
// the report would be all "not run" and replace a real one.
void check_inputs(ClaimInputs& in, const std::vector<std::string>& best) {
  struct stat dir;
  if (::stat(in.results_dir.c_str(), &dir) != 0)
    throw std::invalid_argument("--results " + in.results_dir + ": " + std::strerror(errno));
  if (!S_ISDIR(dir.st_mode)) throw std::invalid_argument("--results " + in.results_dir + " is not a directory");
  const std::regex setting("n[0-9]+-eta[0-9]+(\\.[0-9]+)?");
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
    bool stored = false;
    for (int seed : in.seeds) stored |= file_exists(in.results_dir + "/runs/" + config + "/seed" + std::to_string(seed) + ".csv");
    if (!stored)
      throw std::invalid_argument("--best " + b + ": no stored run of " + config + " under " + in.results_dir + "/runs/");
  }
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
      "best", po::value(&best)->multitoken()->required(), "ENV=nN-etaX, the paper's best MicaRL setting per environment")(
      "out", po::value(&out)->default_value(""), "Markdown file (default: standard output)");
  po::variables_map vm;
  if (!parse_command_line(argc, argv, options, vm)) return 0;
  check_inputs(in, best);
  if (!out.empty()) check_output_path("--out", out, {});
  const std::string md = claims_markdown(evaluate_claims(in));
  if (out.empty()) {
    std::cout << md;
    return 0;
  }
  write_file_atomically(out, md);  // checked to the last byte: a full disk leaves the old report
  std::cout << md;
  return 0;
}

}  // namespace micarl
