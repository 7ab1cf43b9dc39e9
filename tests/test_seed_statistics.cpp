// The statistics over seeds (src/results/seed_statistics.*) against hand-computed cases and an exact
// enumeration of the bootstrap distribution.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "results/seed_statistics.hpp"

using namespace micarl;

TEST_CASE("mean, median and IQM of a few seeds, by hand") {
  CHECK(mean_of({1, 2, 3, 4, 100}) == 22);
  CHECK(median_of({4, 1, 3, 2}) == 2.5);
  CHECK(median_of({5, 1, 3}) == 3);
  CHECK(interquartile_mean({100, 1, 2, 3, 4}) == 3);               // 5 seeds: the middle 3
  CHECK(interquartile_mean({4, 3, 2, 1}) == 2.5);                  // 4: cut one from each end
  CHECK(interquartile_mean({8, 1, 7, 2, 6, 3, 5, 4}) == 4.5);      // 8: cut two
  CHECK(interquartile_mean({2, 9, 4}) == doctest::Approx(5));      // 3: nothing cut
  CHECK(quantile_of_sorted({0, 10}, 0.25) == 2.5);
  CHECK(quantile_of_sorted({0, 10, 20}, 0.5) == 10);
}

TEST_CASE("constant seeds give a zero-width interval at the constant") {
  const SeedSummary s = summarize_seeds({7, 7, 7, 7, 7});
  CHECK(s.mean == 7);
  CHECK(s.median == 7);
  CHECK(s.iqm == 7);
  CHECK(s.mean_interval.low == 7);
  CHECK(s.mean_interval.high == 7);
  CHECK(s.iqm_interval.low == 7);
  CHECK(s.iqm_interval.high == 7);
  const Comparison c = compare_seeds({12, 12, 12}, {7, 7, 7, 7, 7});
  CHECK(c.difference == 5);
  CHECK(c.difference_interval.low == 5);
  CHECK(c.difference_interval.high == 5);
  CHECK(c.improvement == 1);
  CHECK(c.improvement_interval.low == 1);
  CHECK(c.improvement_interval.high == 1);
}

TEST_CASE("two seeds: the bootstrap mean is one of them or their midpoint, so the interval is both") {
  // P(mean* = 0) = 1/4, P(0.5) = 1/2, P(1) = 1/4: the 2.5% and 97.5% quantiles are 0 and 1.
  const SeedSummary s = summarize_seeds({0, 1});
  CHECK(s.mean_interval.low == 0);
  CHECK(s.mean_interval.high == 1);
  CHECK(s.median == 0.5);
}

TEST_CASE("five seeds: the interval matches the exact bootstrap distribution, and is the same every time") {
  // Every one of the 5^5 equally likely resamples, enumerated: the exact quantiles of the mean.
  const std::vector<double> x = {1, 2, 3, 4, 10};
  std::vector<double> means;
  for (int code = 0; code < 3125; ++code) {
    double sum = 0;
    for (int k = 0, c = code; k < 5; ++k, c /= 5) sum += x[c % 5];
    means.push_back(sum / 5);
  }
  std::sort(means.begin(), means.end());
  const double low = quantile_of_sorted(means, 0.025), high = quantile_of_sorted(means, 0.975);
  const SeedSummary s = summarize_seeds(x);
  // 10 000 resamples: the Monte Carlo quantiles are within one step (0.2) of the exact ones.
  CHECK(std::fabs(s.mean_interval.low - low) <= 0.2 + 1e-12);
  CHECK(std::fabs(s.mean_interval.high - high) <= 0.2 + 1e-12);
  CHECK(s.mean_interval.low < s.mean);
  CHECK(s.mean_interval.high > s.mean);
  // Its own stream: the same inputs give the same interval, whatever ran in between.
  summarize_seeds({5, 6, 9});
  const SeedSummary again = summarize_seeds(x);
  CHECK(again.mean_interval.low == s.mean_interval.low);
  CHECK(again.mean_interval.high == s.mean_interval.high);
}

TEST_CASE("probability of improvement counts pairs, ties one half") {
  CHECK(probability_of_improvement({1, 2, 3}, {2}) == 0.5);
  CHECK(probability_of_improvement({3, 4}, {1, 2}) == 1);
  CHECK(probability_of_improvement({1, 2}, {3, 4}) == 0);
  CHECK(probability_of_improvement({1, 5}, {2, 3}) == 0.5);
  // Overlapping seeds: the interval contains the estimate and stays within [0, 1].
  const Comparison c = compare_seeds({1, 3, 5, 7, 9}, {2, 4, 6, 8, 10});
  CHECK(c.improvement == doctest::Approx(10.0 / 25));
  CHECK(c.improvement_interval.low <= c.improvement);
  CHECK(c.improvement_interval.high >= c.improvement);
  CHECK(c.improvement_interval.low >= 0);
  CHECK(c.improvement_interval.high <= 1);
  CHECK(c.difference == -1);
  CHECK(c.difference_interval.low < -1);
  CHECK(c.difference_interval.high > -1);
}

TEST_CASE("the stratified bootstrap resamples each group within itself") {
  // Group 0 holds only zeros and group 1 only ones: a draw that mixed them would show here.
  const std::vector<double> zeros = {0, 0, 0}, ones = {1, 1, 1, 1};
  const Interval i = bootstrap_interval({3, 4}, [&](const SeedDraw& d) {
    return mean_of(pick(ones, d[1])) - mean_of(pick(zeros, d[0]));
  });
  CHECK(i.low == 1);
  CHECK(i.high == 1);
  CHECK_THROWS(bootstrap_interval({0}, [](const SeedDraw&) { return 0.0; }));
  CHECK_THROWS(bootstrap_interval({2}, [](const SeedDraw&) { return NAN; }));
}
