#include "results/seed_statistics.hpp"

#include <algorithm>
#include <array>
#include <map>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "common/rng.hpp"

namespace micarl {

double mean_of(const std::vector<double>& x) {
  if (x.empty()) return NAN;
  double sum = 0;
  for (double v : x) sum += v;
  return sum / static_cast<double>(x.size());
}

namespace {
// The quantile a fraction of the way from one order statistic to the next (exact, also when
// infinite, where the fraction is 0 or the two are equal).
double between_order_statistics(double low, double high, double fraction) {
  if (fraction == 0 || low == high) return low;
  return low + fraction * (high - low);
}
}  // namespace

double quantile_of_sorted(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return NAN;
  const double position = q * static_cast<double>(sorted.size() - 1);
  const size_t below = static_cast<size_t>(std::floor(position));
  const size_t above = std::min(below + 1, sorted.size() - 1);
  return between_order_statistics(sorted[below], sorted[above], position - static_cast<double>(below));
}

double quantile_selected(std::vector<double>& values, double q) {
  if (values.empty()) return NAN;
  const double position = q * static_cast<double>(values.size() - 1);
  const size_t below = static_cast<size_t>(std::floor(position));
  const auto at = values.begin() + static_cast<std::ptrdiff_t>(below);
  std::nth_element(values.begin(), at, values.end());
  const double low = *at;
  // The next order statistic: the smallest of those after it (all at least as large).
  const double high = below + 1 < values.size() ? *std::min_element(at + 1, values.end()) : low;
  return between_order_statistics(low, high, position - static_cast<double>(below));
}

double median_of(std::vector<double> x) {
  std::sort(x.begin(), x.end());
  return quantile_of_sorted(x, 0.5);
}

double interquartile_mean(std::vector<double> x) {
  if (x.empty()) return NAN;
  std::sort(x.begin(), x.end());
  const size_t cut = x.size() / 4;
  return mean_of(std::vector<double>(x.begin() + static_cast<long>(cut), x.end() - static_cast<long>(cut)));
}

SeedDraw all_seeds(const std::vector<int>& sizes) {
  SeedDraw draw(sizes.size());
  for (size_t g = 0; g < sizes.size(); ++g)
    for (int k = 0; k < sizes[g]; ++k) draw[g].push_back(k);
  return draw;
}

std::vector<double> pick(const std::vector<double>& values, const std::vector<int>& indices) {
  std::vector<double> out;
  out.reserve(indices.size());
  for (int k : indices) out.push_back(values[static_cast<size_t>(k)]);
  return out;
}

namespace {

// The statistic on `resamples` stratified resamples of the groups, sorted.
std::vector<double> bootstrap_values(const std::vector<int>& sizes, const std::function<double(const SeedDraw&)>& statistic,
                                     int resamples) {
  for (int n : sizes)
    if (n <= 0) throw std::invalid_argument("bootstrap_interval: a group without seeds");
  Rng rng(kBootstrapSeed);
  SeedDraw draw = all_seeds(sizes);
  std::vector<double> values;
  values.reserve(static_cast<size_t>(resamples));
  for (int r = 0; r < resamples; ++r) {
    for (size_t g = 0; g < sizes.size(); ++g)
      for (int& k : draw[g]) k = rng.uniform_int(sizes[g]);
    values.push_back(statistic(draw));
  }
  // NaN (a statistic undefined on some resample) sorts last and would shift the quantiles: it
  // is not allowed.
  for (double v : values)
    if (std::isnan(v)) throw std::invalid_argument("bootstrap_interval: the statistic is NaN on a resample");
  return values;  // unsorted: quantile_selected picks the order statistics
}

}  // namespace

Interval bootstrap_interval(const std::vector<int>& sizes, const std::function<double(const SeedDraw&)>& statistic,
                            int resamples, double level) {
  std::vector<double> values = bootstrap_values(sizes, statistic, resamples);
  const double tail = (1 - level) / 2;
  return {quantile_selected(values, tail), quantile_selected(values, 1 - tail)};
}

Interval expanded_bootstrap_interval(const std::vector<int>& sizes, const std::function<double(const SeedDraw&)>& statistic,
                                     int resamples, double level) {
  std::vector<double> values = bootstrap_values(sizes, statistic, resamples);
  const int fewest = sizes.empty() ? 0 : *std::min_element(sizes.begin(), sizes.end());
  if (fewest < 2) {  // one seed: nothing to expand (the statistic's only value)
    const auto [low, high] = std::minmax_element(values.begin(), values.end());
    return {*low, *high};
  }
  const double tail = expanded_tail(fewest, level);
  return {quantile_selected(values, tail), quantile_selected(values, 1 - tail)};
}

Interval bootstrap_mean_interval(const std::vector<double>& values, int resamples) {
  const double n = static_cast<double>(values.size());
  return bootstrap_interval({static_cast<int>(values.size())}, [&](const SeedDraw& d) {
    double sum = 0;
    for (int k : d[0]) sum += values[static_cast<size_t>(k)];
    return sum / n;
  }, resamples);
}

SeedSummary summarize_seeds(const std::vector<double>& values) {
  SeedSummary s;
  s.values = values;
  s.mean = mean_of(values);
  s.median = median_of(values);
  s.iqm = interquartile_mean(values);
  s.mean_interval = values.size() >= 2 ? t_interval(values) : Interval{NAN, NAN};
  s.iqm_interval = expanded_bootstrap_interval({static_cast<int>(values.size())},
                                      [&](const SeedDraw& d) { return interquartile_mean(pick(values, d[0])); });
  return s;
}

double probability_of_improvement(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.empty() || y.empty()) return NAN;
  double wins = 0;
  for (double a : x)
    for (double b : y) wins += a > b ? 1.0 : a == b ? 0.5 : 0.0;
  return wins / static_cast<double>(x.size() * y.size());
}

Comparison compare_seeds(const std::vector<double>& x, const std::vector<double>& y) {
  const std::vector<int> sizes = {static_cast<int>(x.size()), static_cast<int>(y.size())};
  Comparison c;
  c.difference = mean_of(x) - mean_of(y);
  c.difference_interval = x.size() >= 2 && y.size() >= 2 ? welch_interval(x, y) : Interval{NAN, NAN};
  c.improvement = probability_of_improvement(x, y);
  c.improvement_interval = expanded_bootstrap_interval(
      sizes, [&](const SeedDraw& d) { return probability_of_improvement(pick(x, d[0]), pick(y, d[1])); });
  return c;
}

// ---------------------------------------------------------------------------------------------
// Distributions.

double normal_cdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

namespace {

// The continued fraction of the incomplete beta function (modified Lentz), for x < (a+1)/(a+b+2).
double beta_continued_fraction(double a, double b, double x) {
  const double tiny = 1e-300, eps = 1e-16;
  const double qab = a + b, qap = a + 1, qam = a - 1;
  double c = 1, d = 1 - qab * x / qap;
  if (std::fabs(d) < tiny) d = tiny;
  d = 1 / d;
  double h = d;
  for (int m = 1; m <= 100000; ++m) {
    const double m2 = 2.0 * m;
    double aa = m * (b - m) * x / ((qam + m2) * (a + m2));
    d = 1 + aa * d;
    if (std::fabs(d) < tiny) d = tiny;
    c = 1 + aa / c;
    if (std::fabs(c) < tiny) c = tiny;
    d = 1 / d;
    h *= d * c;
    aa = -(a + m) * (qab + m) * x / ((a + m2) * (qap + m2));
    d = 1 + aa * d;
    if (std::fabs(d) < tiny) d = tiny;
    c = 1 + aa / c;
    if (std::fabs(c) < tiny) c = tiny;
    d = 1 / d;
    const double step = d * c;
    h *= step;
    if (std::fabs(step - 1) < eps) break;
  }
  return h;
}

}  // namespace

double incomplete_beta(double a, double b, double x) {
  if (!(a > 0) || !(b > 0)) throw std::invalid_argument("incomplete_beta: a and b must be positive");
  if (x <= 0) return 0;
  if (x >= 1) return 1;
  const double front = std::exp(std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x));
  if (x < (a + 1) / (a + b + 2)) return front * beta_continued_fraction(a, b, x) / a;
  return 1 - front * beta_continued_fraction(b, a, 1 - x) / b;
}

double beta_quantile(double p, double a, double b) {
  if (p <= 0) return 0;
  if (p >= 1) return 1;
  // A pure function asked again and again for the same few arguments (the t quantile of each
  // number of seeds, Clopper-Pearson's bounds of each count): each answer is kept (a bounded
  // table: Welch's fractional degrees of freedom rarely repeat).
  static std::map<std::array<double, 3>, double> known;
  const std::array<double, 3> key{p, a, b};
  if (const auto it = known.find(key); it != known.end()) return it->second;
  double low = 0, high = 1;  // I_x is increasing in x: bisection to the last bit
  for (int k = 0; k < 200 && high - low > 0; ++k) {
    const double mid = 0.5 * (low + high);
    if (mid == low || mid == high) break;
    (incomplete_beta(a, b, mid) < p ? low : high) = mid;
  }
  if (known.size() >= 100000) known.clear();
  return known[key] = 0.5 * (low + high);
}

double student_t_cdf(double t, double df) {
  if (!(df > 0)) throw std::invalid_argument("student_t_cdf: df must be positive");
  if (std::isinf(t)) return t > 0 ? 1 : 0;
  const double tail = 0.5 * incomplete_beta(df / 2, 0.5, df / (df + t * t));  // P(T > |t|)
  return t > 0 ? 1 - tail : tail;
}

double student_t_quantile(double p, double df) {
  if (!(p > 0 && p < 1)) throw std::invalid_argument("student_t_quantile: p must be in (0, 1)");
  if (!(df > 0)) throw std::invalid_argument("student_t_quantile: df must be positive");
  if (p == 0.5) return 0;
  if (p < 0.5) return -student_t_quantile(1 - p, df);
  if (std::isinf(df)) {  // the normal quantile, by bisection on normal_cdf
    double low = 0, high = 40;
    for (int k = 0; k < 200; ++k) (normal_cdf(0.5 * (low + high)) < p ? low : high) = 0.5 * (low + high);
    return 0.5 * (low + high);
  }
  // P(T > t) = I_x(df/2, 1/2) / 2 with x = df / (df + t^2): solve for x, then t.
  const double x = beta_quantile(2 * (1 - p), df / 2, 0.5);
  return std::sqrt(df * (1 - x) / x);
}

// ---------------------------------------------------------------------------------------------
// Intervals.

double sample_variance(const std::vector<double>& x) {
  if (x.size() < 2) return NAN;
  const double m = mean_of(x);
  double ss = 0;
  for (double v : x) ss += (v - m) * (v - m);
  return ss / static_cast<double>(x.size() - 1);
}

Interval t_interval(const std::vector<double>& x, double level) {
  if (x.size() < 2) throw std::invalid_argument("t_interval: fewer than two values");
  const double n = static_cast<double>(x.size()), m = mean_of(x), s = std::sqrt(sample_variance(x));
  const double half = student_t_quantile((1 + level) / 2, n - 1) * s / std::sqrt(n);
  return {m - half, m + half};
}

double welch_df(double var_x, double n_x, double var_y, double n_y) {
  const double a = var_x / n_x, b = var_y / n_y;
  if (a + b == 0) return INFINITY;
  return (a + b) * (a + b) / (a * a / (n_x - 1) + b * b / (n_y - 1));
}

Interval welch_interval(const std::vector<double>& x, const std::vector<double>& y, double level) {
  if (x.size() < 2 || y.size() < 2) throw std::invalid_argument("welch_interval: fewer than two values in a group");
  const double nx = static_cast<double>(x.size()), ny = static_cast<double>(y.size());
  const double vx = sample_variance(x), vy = sample_variance(y), d = mean_of(x) - mean_of(y);
  const double se = std::sqrt(vx / nx + vy / ny);
  if (se == 0) return {d, d};
  const double half = student_t_quantile((1 + level) / 2, welch_df(vx, nx, vy, ny)) * se;
  return {d - half, d + half};
}

Interval clopper_pearson(int passes, int n, double level) {
  if (n < 1 || passes < 0 || passes > n) throw std::invalid_argument("clopper_pearson: need 0 <= passes <= n, n >= 1");
  const double tail = (1 - level) / 2, k = passes, total = n;
  return {passes == 0 ? 0.0 : beta_quantile(tail, k, total - k + 1),
          passes == n ? 1.0 : beta_quantile(1 - tail, k + 1, total - k)};
}

Interval wilson_interval(int passes, int n, double level) {
  if (n < 1 || passes < 0 || passes > n) throw std::invalid_argument("wilson_interval: need 0 <= passes <= n, n >= 1");
  const double z = student_t_quantile((1 + level) / 2, INFINITY), nn = n, p = passes / nn;  // the normal quantile
  const double centre = (p + z * z / (2 * nn)) / (1 + z * z / nn);
  const double half = z / (1 + z * z / nn) * std::sqrt(p * (1 - p) / nn + z * z / (4 * nn * nn));
  return {std::max(0.0, centre - half), std::min(1.0, centre + half)};
}

Interval newcombe_interval(int passes_a, int n_a, int passes_b, int n_b, double level) {
  const Interval a = wilson_interval(passes_a, n_a, level), b = wilson_interval(passes_b, n_b, level);
  const double pa = static_cast<double>(passes_a) / n_a, pb = static_cast<double>(passes_b) / n_b, d = pa - pb;
  return {d - std::sqrt((pa - a.low) * (pa - a.low) + (b.high - pb) * (b.high - pb)),
          d + std::sqrt((a.high - pa) * (a.high - pa) + (pb - b.low) * (pb - b.low))};
}

double newcombe_coverage_at(int n_a, int n_b, double p_a, double p_b, double level) {
  if (n_a < 1 || n_b < 1) throw std::invalid_argument("newcombe_coverage_at: a group without seeds");
  // P(k of n) for k = 0..n, by the recurrence P(k+1) = P(k) (n-k)/(k+1) p/(1-p) (p inside (0, 1)).
  const auto binomial = [](int n, double p) {
    std::vector<double> pk(static_cast<size_t>(n) + 1);
    pk[0] = std::pow(1 - p, n);
    for (int k = 0; k < n; ++k) pk[static_cast<size_t>(k) + 1] = pk[static_cast<size_t>(k)] * (n - k) / (k + 1) * p / (1 - p);
    return pk;
  };
  if (!(p_a > 0 && p_a < 1 && p_b > 0 && p_b < 1)) throw std::invalid_argument("newcombe_coverage_at: shares must be inside (0, 1)");
  const auto pa = binomial(n_a, p_a), pb = binomial(n_b, p_b);
  const double truth = p_a - p_b, slack = 1e-12;  // (the interval's ends are sums of floats)
  double covered = 0;
  for (int a = 0; a <= n_a; ++a)
    for (int b = 0; b <= n_b; ++b) {
      const Interval i = newcombe_interval(a, n_a, b, n_b, level);
      if (i.low - slack <= truth && truth <= i.high + slack) covered += pa[static_cast<size_t>(a)] * pb[static_cast<size_t>(b)];
    }
  return covered;
}

ShareCoverage newcombe_coverage(int n_a, int n_b, double level) {
  ShareCoverage c{1, 1};
  for (int i = 1; i <= 19; ++i)
    for (int j = 1; j <= 19; ++j) {
      const double x = newcombe_coverage_at(n_a, n_b, i / 20.0, j / 20.0, level);
      c.any_shares = std::min(c.any_shares, x);
      if (i == j) c.equal_shares = std::min(c.equal_shares, x);
    }
  return c;
}

double expanded_tail(int n, double level) {
  if (n < 2) throw std::invalid_argument("expanded_tail: fewer than two values");
  const double nn = n;
  return normal_cdf(-std::sqrt(nn / (nn - 1)) * student_t_quantile((1 + level) / 2, nn - 1));
}

// ---------------------------------------------------------------------------------------------
// The coverage study.

namespace {

double standard_normal(Rng& rng) {  // Box-Muller, one of the pair
  const double u = 1 - rng.uniform(), v = rng.uniform();
  return std::sqrt(-2 * std::log(u)) * std::cos(2 * M_PI * v);
}

struct Population {
  std::string name;
  double mean;
  std::function<double(Rng&)> draw;
  bool binary;
};

// The percentile and the expanded percentile intervals of the bootstrap mean (or difference of
// means, with a second group) of x (and y), from one set of resamples.
void bootstrap_both(const std::vector<double>& x, const std::vector<double>* y, int resamples, Rng& rng,
                    std::vector<double>& scratch, Interval& plain, Interval& expanded, double expanded_at) {
  scratch.clear();
  const int nx = static_cast<int>(x.size());
  for (int r = 0; r < resamples; ++r) {
    double sx = 0;
    for (int k = 0; k < nx; ++k) sx += x[static_cast<size_t>(rng.uniform_int(nx))];
    double value = sx / nx;
    if (y) {
      const int ny = static_cast<int>(y->size());
      double sy = 0;
      for (int k = 0; k < ny; ++k) sy += (*y)[static_cast<size_t>(rng.uniform_int(ny))];
      value -= sy / ny;
    }
    scratch.push_back(value);
  }
  plain = {quantile_selected(scratch, 0.025), quantile_selected(scratch, 0.975)};
  expanded = {quantile_selected(scratch, expanded_at), quantile_selected(scratch, 1 - expanded_at)};
}

bool covers(const Interval& i, double truth) { return i.low <= truth && truth <= i.high; }

}  // namespace

SpreadCoverage welch_coverage(int n_a, int n_b, int trials, double level) {
  if (n_a < 2 || n_b < 2 || trials < 1) throw std::invalid_argument("welch_coverage: two groups of at least two values, trials >= 1");
  SpreadCoverage c{1, 1};
  Rng rng(kCoverageSeed);
  std::vector<double> x(n_a), y(n_b);
  for (const double r : {0.25, 0.5, 1.0, 2.0, 4.0}) {
    int hits = 0;
    for (int t = 0; t < trials; ++t) {
      for (auto& v : x) v = standard_normal(rng);
      for (auto& v : y) v = r * standard_normal(rng);
      hits += covers(welch_interval(x, y, level), 0.0);  // both means 0
    }
    const double share = static_cast<double>(hits) / trials;
    c.any_spread = std::min(c.any_spread, share);
    if (r == 1.0) c.equal_spreads = share;
  }
  return c;
}

CoverageStudy coverage_study(int trials, int seeds, int resamples, std::uint64_t seed) {
  if (trials < 1 || seeds < 2 || resamples < 1) throw std::invalid_argument("coverage_study: bad sizes");
  const std::vector<Population> populations = {
      {"normal(0, 1)", 0.0, [](Rng& r) { return standard_normal(r); }, false},
      {"lognormal(0, 1)", std::exp(0.5), [](Rng& r) { return std::exp(standard_normal(r)); }, false},
      {"two-point: 1 with probability 0.3, else 0", 0.3, [](Rng& r) { return r.uniform() < 0.3 ? 1.0 : 0.0; }, true}};
  const std::vector<std::string> methods = {"Student t, mean",
                                            "expanded percentile bootstrap, mean",
                                            "percentile bootstrap (the old interval), mean",
                                            "Welch, difference of two means (Y = 2 x a draw)",
                                            "expanded percentile bootstrap, difference",
                                            "percentile bootstrap (the old interval), difference",
                                            "Clopper-Pearson, share of seeds at 1",
                                            "Newcombe, difference of two shares (Y / 2 against X)"};
  CoverageStudy study{trials, seeds, resamples, {}};
  const double tail = expanded_tail(seeds);
  Rng rng(seed);
  std::vector<double> scratch;
  scratch.reserve(static_cast<size_t>(resamples));
  for (const Population& pop : populations) {
    std::vector<int> hits(methods.size(), 0);
    for (int t = 0; t < trials; ++t) {
      std::vector<double> x, y;
      for (int k = 0; k < seeds; ++k) x.push_back(pop.draw(rng));
      for (int k = 0; k < seeds; ++k) y.push_back(2 * pop.draw(rng));
      const double truth_difference = pop.mean - 2 * pop.mean;
      Interval plain, expanded;
      hits[0] += covers(t_interval(x), pop.mean);
      bootstrap_both(x, nullptr, resamples, rng, scratch, plain, expanded, tail);
      hits[1] += covers(expanded, pop.mean);
      hits[2] += covers(plain, pop.mean);
      hits[3] += covers(welch_interval(x, y), truth_difference);
      bootstrap_both(x, &y, resamples, rng, scratch, plain, expanded, tail);
      hits[4] += covers(expanded, truth_difference);
      hits[5] += covers(plain, truth_difference);
      if (pop.binary) {
        int ones = 0;
        for (double v : x) ones += v == 1;
        hits[6] += covers(clopper_pearson(ones, seeds), pop.mean);
        // Y / 2 is a second sample of the same share (no extra draw: the other rows' stream stays).
        int ones_y = 0;
        for (double v : y) ones_y += v == 2;
        hits[7] += covers(newcombe_interval(ones, seeds, ones_y, seeds), 0.0);
      }
    }
    for (size_t m = 0; m < methods.size(); ++m)
      study.rows.push_back({pop.name, methods[m], m >= 6 && !pop.binary ? NAN : static_cast<double>(hits[m]) / trials});
  }
  return study;
}

std::string coverage_markdown(const CoverageStudy& study) {
  std::vector<std::string> populations, methods;
  for (const auto& r : study.rows) {
    if (std::find(populations.begin(), populations.end(), r.population) == populations.end()) populations.push_back(r.population);
    if (std::find(methods.begin(), methods.end(), r.method) == methods.end()) methods.push_back(r.method);
  }
  std::string md = "| 95% interval, " + std::to_string(study.seeds) + " seeds |";
  for (const auto& p : populations) md += " " + p + " |";
  md += "\n|---|";
  for (size_t k = 0; k < populations.size(); ++k) md += "---|";
  md += "\n";
  for (const auto& m : methods) {
    md += "| " + m + " |";
    for (const auto& p : populations)
      for (const auto& r : study.rows)
        if (r.method == m && r.population == p) {
          char cell[32];
          if (std::isnan(r.coverage))
            std::snprintf(cell, sizeof cell, " – |");
          else
            std::snprintf(cell, sizeof cell, " %.1f%% |", 100 * r.coverage);
          md += cell;
        }
    md += "\n";
  }
  char legend[400];
  std::snprintf(legend, sizeof legend,
                "\nEach cell: the share of %d samples of %d values (a fixed random stream) whose interval holds the "
                "population's true mean (or difference of means); each bootstrap interval from %d resamples (the "
                "checks use %d). The expanded percentile interval takes its tails at %.3g%% instead of 2.5%%.\n",
                study.trials, study.seeds, study.resamples, kBootstrapResamples, 100 * expanded_tail(study.seeds));
  return md + legend;
}

}  // namespace micarl
