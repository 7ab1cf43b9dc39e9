// Statistics over the few seeds of a configuration, as reviewers now ask for them (Agarwal et
// al., NeurIPS 2021, "Deep RL at the edge of the statistical precipice"; its library rliable):
// mean, median and interquartile mean of the seeds' values, percentile bootstrap intervals, and
// the probability of improvement P(X > Y) of one configuration over another.
//
// The bootstrap resamples seeds with replacement, separately within each configuration (a
// stratified bootstrap: a comparison of X and Y resamples X's seeds and Y's seeds), recomputes
// the statistic on each resample, and takes the 2.5% and 97.5% quantiles of those values. Its
// random stream is its own and starts afresh at every interval: the same inputs always give the
// same interval, whatever was computed before.
#pragma once
#include <cstdint>
#include <functional>
#include <vector>

namespace micarl {

constexpr int kBootstrapResamples = 10000;
constexpr std::uint64_t kBootstrapSeed = 20211206;  // the bootstrap's own stream (any fixed value)

struct Interval {
  double low = 0, high = 0;
};

double mean_of(const std::vector<double>& x);
double median_of(std::vector<double> x);
// rliable's IQM: the mean of what is left after cutting floor(n/4) values from each end of the
// sorted values (scipy.stats.trim_mean(x, 0.25)); for 5 seeds, the mean of the middle 3.
double interquartile_mean(std::vector<double> x);

// The q-quantile of sorted values with linear interpolation between order statistics (NumPy's
// default), q in [0, 1].
double quantile_of_sorted(const std::vector<double>& sorted, double q);

// One resample: for each group (configuration), the indices of its drawn seeds.
using SeedDraw = std::vector<std::vector<int>>;

// The percentile bootstrap interval (level 0.95: the 2.5% and 97.5% quantiles) of `statistic`
// over groups of `sizes[g]` seeds each, drawn with replacement within each group.
Interval bootstrap_interval(const std::vector<int>& sizes, const std::function<double(const SeedDraw&)>& statistic,
                            int resamples = kBootstrapResamples, double level = 0.95);

// bootstrap_interval of the mean of `values`, without a copy per resample (the figures' shading
// needs one per row and column).
Interval bootstrap_mean_interval(const std::vector<double>& values, int resamples = kBootstrapResamples);

// The identity draw: every group's seeds once, in order (the statistic's own estimate).
SeedDraw all_seeds(const std::vector<int>& sizes);

// The values at the drawn indices.
std::vector<double> pick(const std::vector<double>& values, const std::vector<int>& indices);

// A statistic of one group's values, with its interval.
struct SeedSummary {
  std::vector<double> values;  // one per seed
  double mean = 0, median = 0, iqm = 0;
  Interval mean_interval;  // bootstrap interval of the mean
  Interval iqm_interval;   // and of the IQM (what rliable draws)
};
SeedSummary summarize_seeds(const std::vector<double>& values);

// P(X > Y): the probability that a seed of X beats a seed of Y, ties counting one half.
double probability_of_improvement(const std::vector<double>& x, const std::vector<double>& y);

// Two configurations compared: mean(X) - mean(Y) and P(X > Y), each with its stratified
// bootstrap interval.
struct Comparison {
  double difference = 0;
  Interval difference_interval;
  double improvement = 0;
  Interval improvement_interval;
};
Comparison compare_seeds(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace micarl
