// The statistics over seeds (src/results/seed_statistics.*) against hand-computed cases and an exact
// enumeration of the bootstrap distribution.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <tuple>
#include <vector>

#include "common/rng.hpp"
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
  const Interval i = bootstrap_mean_interval({0, 1});
  CHECK(i.low == 0);
  CHECK(i.high == 1);
  CHECK(summarize_seeds({0, 1}).median == 0.5);
  // The t interval of two seeds is far wider: 0.5 +- t_{1, 0.975} * 0.7071 / sqrt(2) = 0.5 +- 6.353.
  const SeedSummary s = summarize_seeds({0, 1});
  CHECK(s.mean_interval.low == doctest::Approx(0.5 - 12.706204736 * 0.5));
  CHECK(s.mean_interval.high == doctest::Approx(0.5 + 12.706204736 * 0.5));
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
  const Interval s = bootstrap_mean_interval(x);
  // 10 000 resamples: the Monte Carlo quantiles are within one step (0.2) of the exact ones.
  CHECK(std::fabs(s.low - low) <= 0.2 + 1e-12);
  CHECK(std::fabs(s.high - high) <= 0.2 + 1e-12);
  CHECK(s.low < 4);
  CHECK(s.high > 4);
  // Its own stream: the same inputs give the same interval, whatever ran in between.
  bootstrap_mean_interval({5, 6, 9});
  const Interval again = bootstrap_mean_interval(x);
  CHECK(again.low == s.low);
  CHECK(again.high == s.high);
  // The expanded interval takes the same resamples at the 0.095% and 99.905% points: wider, and
  // within one step of the exact quantiles there too.
  const double tail = expanded_tail(5);
  const Interval e = expanded_bootstrap_interval({5}, [&](const SeedDraw& d) { return mean_of(pick(x, d[0])); });
  CHECK(std::fabs(e.low - quantile_of_sorted(means, tail)) <= 0.2 + 1e-12);
  CHECK(std::fabs(e.high - quantile_of_sorted(means, 1 - tail)) <= 0.2 + 1e-12);
  CHECK(e.low <= s.low);
  CHECK(e.high >= s.high);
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

TEST_CASE("Student-t quantiles against the tables, and the t CDF inverts them") {
  // Tabulated values (e.g. NIST/SEMATECH e-Handbook, Table 1.3.6.7.2), to the digits given.
  CHECK(student_t_quantile(0.975, 1) == doctest::Approx(12.706204736).epsilon(1e-9));
  CHECK(student_t_quantile(0.975, 2) == doctest::Approx(4.302652730).epsilon(1e-9));
  CHECK(student_t_quantile(0.975, 4) == doctest::Approx(2.776445105).epsilon(1e-9));
  CHECK(student_t_quantile(0.975, 9) == doctest::Approx(2.262157163).epsilon(1e-9));
  CHECK(student_t_quantile(0.975, 30) == doctest::Approx(2.042272456).epsilon(1e-9));
  CHECK(student_t_quantile(0.995, 4) == doctest::Approx(4.604094871).epsilon(1e-9));
  CHECK(student_t_quantile(0.95, 10) == doctest::Approx(1.812461123).epsilon(1e-9));
  CHECK(student_t_quantile(0.9995, 1) == doctest::Approx(636.6192487).epsilon(1e-8));
  CHECK(student_t_quantile(0.025, 4) == doctest::Approx(-2.776445105).epsilon(1e-9));
  CHECK(student_t_quantile(0.5, 3) == 0);
  CHECK(student_t_quantile(0.975, 1e7) == doctest::Approx(1.959963985).epsilon(1e-6));
  CHECK(student_t_quantile(0.975, INFINITY) == doctest::Approx(1.959963985).epsilon(1e-9));
  // Welch's fractional degrees of freedom lie between the integers' quantiles.
  const double q = student_t_quantile(0.975, 4.5);
  CHECK(q < student_t_quantile(0.975, 4));
  CHECK(q > student_t_quantile(0.975, 5));
  for (double df : {1.0, 2.5, 4.0, 9.0, 100.0})
    for (double p : {0.6, 0.9, 0.975, 0.999}) CHECK(student_t_cdf(student_t_quantile(p, df), df) == doctest::Approx(p).epsilon(1e-12));
  CHECK(student_t_cdf(0, 4) == 0.5);
  CHECK(student_t_cdf(1, 1) == doctest::Approx(0.75));  // Cauchy: 1/2 + atan(1)/pi
  CHECK_THROWS(student_t_quantile(1, 4));
  CHECK_THROWS(student_t_quantile(0.5, 0));
}

TEST_CASE("the incomplete beta function and its inverse, by hand") {
  CHECK(incomplete_beta(2, 3, 0.5) == doctest::Approx(11.0 / 16));  // sum_{j>=2} C(4, j) / 16
  CHECK(incomplete_beta(1, 1, 0.3) == doctest::Approx(0.3));        // the uniform
  CHECK(incomplete_beta(5, 1, 0.9) == doctest::Approx(std::pow(0.9, 5)));
  CHECK(incomplete_beta(2, 3, 0) == 0);
  CHECK(incomplete_beta(2, 3, 1) == 1);
  CHECK(beta_quantile(11.0 / 16, 2, 3) == doctest::Approx(0.5).epsilon(1e-12));
  CHECK(beta_quantile(0.025, 5, 1) == doctest::Approx(std::pow(0.025, 0.2)).epsilon(1e-12));
}

TEST_CASE("Clopper-Pearson intervals against known values") {
  // R: binom.test(k, n)$conf.int.
  const Interval two_of_five = clopper_pearson(2, 5);
  CHECK(two_of_five.low == doctest::Approx(0.05274495).epsilon(1e-7));
  CHECK(two_of_five.high == doctest::Approx(0.85336720).epsilon(1e-7));
  const Interval none = clopper_pearson(0, 5), all = clopper_pearson(5, 5);
  CHECK(none.low == 0);
  CHECK(none.high == doctest::Approx(1 - std::pow(0.025, 0.2)).epsilon(1e-10));  // 0.5218
  CHECK(all.low == doctest::Approx(std::pow(0.025, 0.2)).epsilon(1e-10));         // 0.4782
  CHECK(all.high == 1);
  const Interval half = clopper_pearson(5, 10);
  CHECK(half.low == doctest::Approx(0.1870860).epsilon(1e-6));
  CHECK(half.high == doctest::Approx(0.8129140).epsilon(1e-6));
  const Interval one = clopper_pearson(1, 10);
  CHECK(one.low == doctest::Approx(0.002528579).epsilon(1e-6));
  CHECK(one.high == doctest::Approx(0.4450161).epsilon(1e-6));
  // All of 6 seeds: the first number of seeds whose exact interval clears one half.
  CHECK(clopper_pearson(6, 6).low > 0.5);
  CHECK_THROWS(clopper_pearson(6, 5));
}

TEST_CASE("Wilson and Newcombe intervals against known values") {
  // Wilson: p = k/n, z = 1.959964: (p + z^2/2n +- z sqrt(p(1-p)/n + z^2/4n^2)) / (1 + z^2/n).
  const double z2 = 1.959963984540054 * 1.959963984540054;
  const Interval none = wilson_interval(0, 5), all = wilson_interval(5, 5);
  CHECK(none.low == 0);
  CHECK(none.high == doctest::Approx(z2 / (5 + z2)).epsilon(1e-9));  // 0.4345
  CHECK(all.low == doctest::Approx(5 / (5 + z2)).epsilon(1e-9));     // 0.5655
  CHECK(all.high == doctest::Approx(1.0).epsilon(1e-12));
  const Interval three_of_ten = wilson_interval(3, 10);  // R: prop.test(3, 10, correct = FALSE)$conf.int
  CHECK(three_of_ten.low == doctest::Approx(0.1077913).epsilon(1e-6));
  CHECK(three_of_ten.high == doctest::Approx(0.6032219).epsilon(1e-6));
  // Newcombe (1998), Table II, method 10: 56/70 - 48/80 = 0.2, interval [0.0524, 0.3339].
  const Interval example = newcombe_interval(56, 70, 48, 80);
  CHECK(example.low == doctest::Approx(0.0524).epsilon(2e-3));
  CHECK(example.high == doctest::Approx(0.3339).epsilon(2e-3));
  // No spread in either group still gives a wide interval (a bootstrap would give [0, 0]).
  const Interval nothing = newcombe_interval(0, 5, 0, 5);
  CHECK(nothing.low == doctest::Approx(-z2 / (5 + z2)).epsilon(1e-9));
  CHECK(nothing.high == doctest::Approx(z2 / (5 + z2)).epsilon(1e-9));
  // Five of five against none of five: a difference the interval decides.
  CHECK(newcombe_interval(5, 5, 0, 5).low > 0.2);
  CHECK_THROWS(wilson_interval(6, 5));
}

TEST_CASE("Newcombe's exact coverage: the binomial sum against a simulation, and its minima at 5 against 1 seed") {
  // A simulation of the same probability, independent of the sum: 200 000 draws of both groups.
  for (const auto& [n_a, n_b, p_a, p_b] : std::vector<std::tuple<int, int, double, double>>{{5, 1, 0.3, 0.3}, {5, 1, 0.6, 0.95}, {5, 5, 0.3, 0.3}}) {
    CAPTURE(n_a);
    CAPTURE(n_b);
    CAPTURE(p_a);
    CAPTURE(p_b);
    micarl::Rng rng(7);
    const int draws = 200000;
    int covered = 0;
    for (int t = 0; t < draws; ++t) {
      int a = 0, b = 0;
      for (int k = 0; k < n_a; ++k) a += rng.uniform() < p_a;
      for (int k = 0; k < n_b; ++k) b += rng.uniform() < p_b;
      const Interval i = newcombe_interval(a, n_a, b, n_b);
      covered += i.low - 1e-12 <= p_a - p_b && p_a - p_b <= i.high + 1e-12;
    }
    const double exact = newcombe_coverage_at(n_a, n_b, p_a, p_b), seen = static_cast<double>(covered) / draws;
    CHECK(std::fabs(seen - exact) < 4 * std::sqrt(exact * (1 - exact) / draws));
  }
  // The minima, as an independent sum (Python, math.comb) gives them: 93.3% and 84.9% at 5 against 1.
  const ShareCoverage c = newcombe_coverage(5, 1);
  CHECK(c.equal_shares == doctest::Approx(0.933).epsilon(1e-3 / 0.933));
  CHECK(c.any_shares == doctest::Approx(0.849).epsilon(1e-3 / 0.849));
  CHECK(newcombe_coverage_at(5, 5, 0.3, 0.3) == doctest::Approx(0.942).epsilon(1e-3 / 0.942));
  CHECK_THROWS(newcombe_coverage_at(5, 0, 0.3, 0.3));
  CHECK_THROWS(newcombe_coverage_at(5, 1, 0.0, 0.3));
}

TEST_CASE("Welch's coverage at unequal sizes: the simulation against an independent one") {
  // numpy and scipy (200 000 pairs each, Welch-Satterthwaite degrees of freedom, t quantile):
  // at 5 against 2, 93.50% at equal spreads and 89.55% at the lowest (theirs 4 times as spread);
  // at 5 against 4, 95.66% and 94.35%. Here 20 000 pairs: a standard error of about 0.2%.
  const SpreadCoverage two = welch_coverage(5, 2), four = welch_coverage(5, 4);
  CHECK(std::fabs(two.equal_spreads - 0.9350) < 0.007);
  CHECK(std::fabs(two.any_spread - 0.8955) < 0.007);
  CHECK(std::fabs(four.equal_spreads - 0.9566) < 0.007);
  CHECK(std::fabs(four.any_spread - 0.9435) < 0.007);
  CHECK(std::fabs(welch_coverage(30, 30, 4000).equal_spreads - 0.95) < 0.012);  // large groups: the level
  CHECK_THROWS(welch_coverage(5, 1));
}

TEST_CASE("t and Welch intervals by hand") {
  // 1..5: mean 3, s = sqrt(2.5), half-width 2.776445105 * sqrt(2.5 / 5).
  const Interval t = t_interval({1, 2, 3, 4, 5});
  CHECK(t.low == doctest::Approx(3 - 2.776445105 * std::sqrt(0.5)));
  CHECK(t.high == doctest::Approx(3 + 2.776445105 * std::sqrt(0.5)));
  // Equal variances and sizes: Welch's df is 2 (n - 1) = 8, its interval the pooled one.
  CHECK(welch_df(2.5, 5, 2.5, 5) == doctest::Approx(8));
  const Interval w = welch_interval({1, 2, 3, 4, 5}, {11, 12, 13, 14, 15});
  CHECK(w.low == doctest::Approx(-10 - student_t_quantile(0.975, 8) * 1.0));
  CHECK(w.high == doctest::Approx(-10 + student_t_quantile(0.975, 8) * 1.0));
  // One constant group: the other's variance alone, its n - 1 degrees of freedom.
  CHECK(welch_df(2.5, 5, 0, 5) == doctest::Approx(4));
  CHECK(expanded_tail(5) == doctest::Approx(0.0009541005526).epsilon(1e-8));
  CHECK_THROWS(t_interval({1}));
}

namespace {

// The coverage of the study's row whose population and method start with these words.
double coverage_of(const CoverageStudy& study, const std::string& population, const std::string& method) {
  for (const auto& r : study.rows)
    if (r.population.rfind(population, 0) == 0 && r.method.rfind(method, 0) == 0) return r.coverage;
  FAIL("no row " << population << " / " << method);
  return 0.0;
}

// The five-seed study (4 000 trials, fixed stream), made once for the cases that read it.
const CoverageStudy& five_seed_study() {
  static const CoverageStudy study = coverage_study();
  return study;
}

}  // namespace

TEST_CASE("coverage at five seeds: the t interval covers a normal mean at least 93% of the time") {
  const CoverageStudy& study = five_seed_study();
  CHECK(study.trials == 4000);
  CHECK(study.seeds == 5);
  auto coverage = [&](const std::string& population, const std::string& method) { return coverage_of(study, population, method); };
  for (const auto& r : study.rows) {
    if (std::isnan(r.coverage)) continue;  // Clopper-Pearson: the two-point population only
    char line[200];
    std::snprintf(line, sizeof line, "coverage: %-45s %-55s %.1f%%", r.population.c_str(), r.method.c_str(), 100 * r.coverage);
    MESSAGE(line);
  }
  CHECK(coverage("normal", "Student t, mean") >= 0.93);
  CHECK(coverage("normal", "Welch") >= 0.93);
  CHECK(coverage("two-point", "Clopper-Pearson") >= 0.95);  // exact: never below the level
  CHECK(coverage("two-point", "Newcombe") >= 0.93);
  // The old percentile interval under-covers at five seeds, the expanded one less so.
  CHECK(coverage("normal", "percentile bootstrap") < 0.9);
  CHECK(coverage("normal", "expanded percentile bootstrap, mean") > coverage("normal", "percentile bootstrap (the old interval), mean"));
  // A smaller study from the same stream starts with the same samples: its figures are its own,
  // but fixed (REPRODUCE.md quotes the full study's, regenerated by `micarl claims`).
  CHECK(coverage_markdown(coverage_study(50, 5, 200)) == coverage_markdown(coverage_study(50, 5, 200)));
}

TEST_CASE("coverage at ten seeds (the verdicts with seeds 6-10): t and Welch cover a normal mean, the bootstrap nearly") {
  const CoverageStudy study = coverage_study(kCoverageTrials, 10);
  CHECK(study.seeds == 10);
  auto coverage = [&](const std::string& population, const std::string& method) { return coverage_of(study, population, method); };
  CHECK(coverage("normal", "Student t, mean") >= 0.93);
  CHECK(coverage("normal", "Welch") >= 0.93);
  CHECK(coverage("two-point", "Clopper-Pearson") >= 0.95);
  CHECK(coverage("two-point", "Newcombe") >= 0.93);
  // At ten seeds the expanded bootstrap comes closer to 95% than at five.
  CHECK(coverage("normal", "expanded percentile bootstrap, mean") >
        coverage_of(five_seed_study(), "normal", "expanded percentile bootstrap, mean"));
  CHECK(coverage("normal", "expanded percentile bootstrap, mean") >= 0.93);
}

TEST_CASE("quantile_selected: the quantile by selection equals the sorted values' quantile, bit for bit") {
  micarl::Rng rng(7);
  for (int size : {1, 2, 3, 10, 2000, 10000}) {
    std::vector<double> values;
    for (int k = 0; k < size; ++k) values.push_back(k % 7 == 0 ? 1.5 : rng.uniform(-3, 3));  // ties too
    if (size > 3) values[1] = INFINITY, values[2] = -INFINITY;
    std::vector<double> sorted = values;
    std::sort(sorted.begin(), sorted.end());
    for (double q : {0.0, 0.000954, 0.025, 0.25, 0.5, 0.8, 0.975, 0.999046, 1.0}) {
      CAPTURE(size);
      CAPTURE(q);
      std::vector<double> copy = values;
      const double selected = quantile_selected(copy, q), reference = quantile_of_sorted(sorted, q);
      CHECK(std::memcmp(&selected, &reference, sizeof(double)) == 0);
    }
  }
  std::vector<double> none;
  CHECK(std::isnan(quantile_selected(none, 0.5)));
}
