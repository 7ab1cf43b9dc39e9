#include "results/seed_statistics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "common/rng.hpp"

namespace micarl {

double mean_of(const std::vector<double>& x) {
  if (x.empty()) return NAN;
  double sum = 0;
  for (double v : x) sum += v;
  return sum / static_cast<double>(x.size());
}

double quantile_of_sorted(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return NAN;
  const double position = q * static_cast<double>(sorted.size() - 1);
  const size_t below = static_cast<size_t>(std::floor(position));
  const size_t above = std::min(below + 1, sorted.size() - 1);
  const double fraction = position - static_cast<double>(below);
  if (fraction == 0 || sorted[below] == sorted[above]) return sorted[below];  // exact, also when infinite
  return sorted[below] + fraction * (sorted[above] - sorted[below]);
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

Interval bootstrap_interval(const std::vector<int>& sizes, const std::function<double(const SeedDraw&)>& statistic,
                            int resamples, double level) {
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
  std::sort(values.begin(), values.end());
  const double tail = (1 - level) / 2;
  return {quantile_of_sorted(values, tail), quantile_of_sorted(values, 1 - tail)};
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
  s.mean_interval = bootstrap_mean_interval(values);
  s.iqm_interval = bootstrap_interval({static_cast<int>(values.size())},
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
  c.difference_interval =
      bootstrap_interval(sizes, [&](const SeedDraw& d) { return mean_of(pick(x, d[0])) - mean_of(pick(y, d[1])); });
  c.improvement = probability_of_improvement(x, y);
  c.improvement_interval = bootstrap_interval(
      sizes, [&](const SeedDraw& d) { return probability_of_improvement(pick(x, d[0]), pick(y, d[1])); });
  return c;
}

}  // namespace micarl
