// Statistics over the few seeds of a configuration: mean, median and interquartile mean of the
// seeds' values (Agarwal et al., NeurIPS 2021, and its library rliable), their intervals, and the
// probability of improvement P(X > Y) of one configuration over another.
//
// Five seeds are few, and an interval must still cover at five. So:
//   - a mean has the Student-t interval, a difference of two means Welch's (t_interval,
//     welch_interval; student_t_quantile is written here, no dependency);
//   - a share of seeds (k of n pass a line) has the exact Clopper-Pearson interval;
//   - any other statistic (a ratio, a spread, a minimum, the IQM, P(X > Y)) has the expanded
//     percentile bootstrap (Hesterberg 2015, "What teachers should know about the bootstrap",
//     Sec. 5.2): the percentile interval taken at the tail alpha'/2 = Phi(-sqrt(n/(n-1)) t_{n-1,
//     1-alpha/2}) instead of alpha/2, which corrects the percentile interval's narrowness by the
//     factor a t interval has over a normal one (n: the smallest group). It still under-covers at
//     five seeds, less than the plain percentile interval (`coverage_study` measures both).
//
// The bootstrap resamples seeds with replacement, separately within each configuration (a
// stratified bootstrap: a comparison of X and Y resamples X's seeds and Y's seeds), recomputes
// the statistic on each resample, and takes quantiles of those values. Its random stream is its
// own and starts afresh at every interval: the same inputs always give the same interval,
// whatever was computed before.
#pragma once
#include <cstdint>
#include <functional>
#include <string>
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
// The same quantile of unsorted values, found by selection (std::nth_element: linear time, where
// sorting the bootstrap's 10 000 resamples was the slowest step of `micarl claims`); `values` is
// reordered. Equal to quantile_of_sorted of the sorted values, bit for bit (the same two order
// statistics, the same formula).
double quantile_selected(std::vector<double>& values, double q);

// One resample: for each group (configuration), the indices of its drawn seeds.
using SeedDraw = std::vector<std::vector<int>>;

// The percentile bootstrap interval (level 0.95: the 2.5% and 97.5% quantiles) of `statistic`
// over groups of `sizes[g]` seeds each, drawn with replacement within each group.
Interval bootstrap_interval(const std::vector<int>& sizes, const std::function<double(const SeedDraw&)>& statistic,
                            int resamples = kBootstrapResamples, double level = 0.95);

// bootstrap_interval of the mean of `values`, without a copy per resample (the plain percentile
// interval: kept for contrast, and for results_table's mean files).
Interval bootstrap_mean_interval(const std::vector<double>& values, int resamples = kBootstrapResamples);

// ---------------------------------------------------------------------------------------------
// Distributions.

double normal_cdf(double x);
// I_x(a, b), the regularized incomplete beta function (a, b > 0, x in [0, 1]).
double incomplete_beta(double a, double b, double x);
// Its inverse in x: the p-quantile of Beta(a, b), p in [0, 1].
double beta_quantile(double p, double a, double b);
// Student's t with `df` > 0 degrees of freedom (df may be fractional, as Welch's).
double student_t_cdf(double t, double df);
double student_t_quantile(double p, double df);  // p in (0, 1)

// ---------------------------------------------------------------------------------------------
// Intervals that cover at five seeds.

// The Student-t interval of the mean: mean +- t_{n-1, (1+level)/2} s / sqrt(n) (n >= 2).
Interval t_interval(const std::vector<double>& x, double level = 0.95);
// Welch's interval of mean(x) - mean(y), with the Welch-Satterthwaite degrees of freedom (each
// of x, y at least 2 values). Both samples constant: the zero-width interval at the difference.
Interval welch_interval(const std::vector<double>& x, const std::vector<double>& y, double level = 0.95);
double welch_df(double var_x, double n_x, double var_y, double n_y);
// The sample variance (n - 1 in the denominator).
double sample_variance(const std::vector<double>& x);
// The exact Clopper-Pearson interval of a share: `passes` of `n` (0 <= passes <= n, n >= 1).
Interval clopper_pearson(int passes, int n, double level = 0.95);
// The Wilson score interval of a share (Wilson 1927): the shares p whose score test accepts
// passes/n; the building block of Newcombe's interval below.
Interval wilson_interval(int passes, int n, double level = 0.95);
// A difference of two shares, passes_a/n_a - passes_b/n_b: Newcombe's hybrid score interval
// (his method 10, 1998), from each share's Wilson interval (l, u):
//   [d - sqrt((p_a - l_a)^2 + (u_b - p_b)^2),  d + sqrt((u_a - p_a)^2 + (p_b - l_b)^2)].
// Unlike a bootstrap it does not collapse to a point when both groups are all 0 or all 1 (five
// seeds that all fail against five that all fail give about [-0.43, 0.43]); its coverage at five
// seeds is in the coverage table.
Interval newcombe_interval(int passes_a, int n_a, int passes_b, int n_b, double level = 0.95);
// Newcombe's interval's exact coverage at n_a against n_b seeds (no simulation: the binomial sum
// over every outcome): the probability that it holds p_a - p_b when the groups' true shares are
// p_a and p_b. newcombe_coverage: its smallest value over shares 0.05, 0.10, ..., 0.95, with both
// shares equal and over every pair, for a comparison whose groups are not the coverage table's.
double newcombe_coverage_at(int n_a, int n_b, double p_a, double p_b, double level = 0.95);
struct ShareCoverage {
  double equal_shares, any_shares;
};
ShareCoverage newcombe_coverage(int n_a, int n_b, double level = 0.95);
// Welch's interval's coverage at n_a against n_b seeds, by simulation (`trials` pairs of normal
// samples from a fixed stream, the second group's spread r times the first's): at r = 1, and its
// smallest over r = 1/4, 1/2, 1, 2, 4, for a comparison whose groups are not the coverage
// table's. (Of the difference of means: a row that divides it by a group's mean adds that mean's
// own error, which is not simulated.)
struct SpreadCoverage {
  double equal_spreads, any_spread;
};
constexpr int kWelchCoverageTrials = 20000;
SpreadCoverage welch_coverage(int n_a, int n_b, int trials = kWelchCoverageTrials, double level = 0.95);
// The tail of the expanded percentile bootstrap for a sample of n (n >= 2): Phi(-sqrt(n/(n-1))
// t_{n-1, (1+level)/2}); 0.00095 for n = 5 at level 0.95 (against 0.025 for the plain one).
double expanded_tail(int n, double level = 0.95);
// The expanded percentile bootstrap interval of `statistic` (the smallest group's size sets the
// tail); otherwise as bootstrap_interval.
Interval expanded_bootstrap_interval(const std::vector<int>& sizes, const std::function<double(const SeedDraw&)>& statistic,
                                     int resamples = kBootstrapResamples, double level = 0.95);

// ---------------------------------------------------------------------------------------------
// How often each interval covers the truth at a few seeds: `trials` samples of `seeds` values
// from each population (normal, lognormal, two-point), from a fixed stream.

struct CoverageRow {
  std::string population;  // "normal(0, 1)", ...
  std::string method;      // "Student t (mean)", ...
  double coverage = 0;     // share of the trials whose interval holds the true value
};
struct CoverageStudy {
  int trials = 0, seeds = 0, resamples = 0;
  std::vector<CoverageRow> rows;
};
constexpr int kCoverageTrials = 4000;
constexpr int kCoverageResamples = 2000;  // per bootstrap interval of the study (the checks: 10 000)
constexpr std::uint64_t kCoverageSeed = 20261217;
constexpr int kCoverageSeeds = 5;  // the coverage table's sample size: the paper's five seeds
CoverageStudy coverage_study(int trials = kCoverageTrials, int seeds = kCoverageSeeds, int resamples = kCoverageResamples,
                             std::uint64_t seed = kCoverageSeed);
// The study as a Markdown table (a row per method, a column per population) and its one-line
// legend.
std::string coverage_markdown(const CoverageStudy& study);

// The identity draw: every group's seeds once, in order (the statistic's own estimate).
SeedDraw all_seeds(const std::vector<int>& sizes);

// The values at the drawn indices.
std::vector<double> pick(const std::vector<double>& values, const std::vector<int>& indices);

// A statistic of one group's values, with its interval.
struct SeedSummary {
  std::vector<double> values;  // one per seed
  double mean = 0, median = 0, iqm = 0;
  Interval mean_interval;  // Student-t interval of the mean
  Interval iqm_interval;   // expanded percentile bootstrap interval of the IQM (what rliable draws)
};
SeedSummary summarize_seeds(const std::vector<double>& values);

// P(X > Y): the probability that a seed of X beats a seed of Y, ties counting one half.
double probability_of_improvement(const std::vector<double>& x, const std::vector<double>& y);

// Two configurations compared: mean(X) - mean(Y) with Welch's interval, and P(X > Y) with its
// expanded percentile (stratified) bootstrap interval.
struct Comparison {
  double difference = 0;
  Interval difference_interval;
  double improvement = 0;
  Interval improvement_interval;
};
Comparison compare_seeds(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace micarl
