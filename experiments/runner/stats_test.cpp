#include "experiments/runner/stats.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace mcvo::runner {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Closed forms of the two-sided 95 % quantile: dof 1 (Cauchy) t = tan(0.95 pi / 2); dof 2
// (A = t / sqrt(2 + t^2)) t = 0.95 sqrt(2 / (1 - 0.95^2)); dof 4 solves A = s (1 + c^2 / 2)
// with s = sin(theta), c = cos(theta), theta = atan(t / 2). Tables give 12.706, 4.303, 2.776.
TEST(Stats, StudentTQuantileMatchesClosedFormsForSmallDof) {
  EXPECT_NEAR(student_t_two_sided_quantile(0.95, 1), std::tan(0.95 * kPi / 2), 1e-9);
  EXPECT_NEAR(student_t_two_sided_quantile(0.95, 2), 0.95 * std::sqrt(2.0 / (1.0 - 0.95 * 0.95)), 1e-10);
  const double t4 = student_t_two_sided_quantile(0.95, 4);
  const double th = std::atan(t4 / 2.0);
  EXPECT_NEAR(std::sin(th) * (1.0 + 0.5 * std::cos(th) * std::cos(th)), 0.95, 1e-12);
  EXPECT_NEAR(t4, 2.776445105, 1e-8);
  // Odd dof through the other series: dof 3, A = (2/pi)(theta + sin cos), table 3.182446305.
  EXPECT_NEAR(student_t_two_sided_quantile(0.95, 3), 3.182446305, 1e-8);
  // Many dof: the normal's 1.959963985 (t_{0.975, 1000} = 1.962339).
  EXPECT_NEAR(student_t_two_sided_quantile(0.95, 1000), 1.962339081, 1e-6);
}

TEST(Stats, StudentTCdfIsAProbability) {
  for (int dof : {1, 2, 3, 4, 7, 30}) {
    EXPECT_DOUBLE_EQ(student_t_two_sided_cdf(0.0, dof), 0.0);
    EXPECT_DOUBLE_EQ(student_t_two_sided_cdf(std::numeric_limits<double>::infinity(), dof), 1.0);
    double prev = 0.0;
    // Up to t = 8, where even dof 30 is still below 1 in double precision.
    for (double t = 0.1; t < 8; t *= 1.5) {
      const double a = student_t_two_sided_cdf(t, dof);
      EXPECT_GT(a, prev) << "dof " << dof << " t " << t;
      EXPECT_LT(a, 1.0);
      prev = a;
    }
  }
  // Symmetric: P(|T| <= t) does not depend on the sign of t.
  EXPECT_DOUBLE_EQ(student_t_two_sided_cdf(-2.0, 5), student_t_two_sided_cdf(2.0, 5));
}

TEST(Stats, MeanIntervalOfThreeValues) {
  // {1, 2, 3}: mean 2, s = 1, half-width t_{0.975,2} / sqrt(3) = 4.302652730 / 1.732050808.
  const MeanInterval m = mean_interval_95({1.0, 2.0, 3.0});
  EXPECT_EQ(m.n, 3);
  EXPECT_DOUBLE_EQ(m.mean, 2.0);
  EXPECT_NEAR(m.stddev, 1.0, 1e-15);
  EXPECT_NEAR(m.half_width, 4.302652730 / std::sqrt(3.0), 1e-8);
}

TEST(Stats, NonFiniteValuesAreSkippedAndOneValueHasNoInterval) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const MeanInterval one = mean_interval_95({nan, 0.5, nan});
  EXPECT_EQ(one.n, 1);
  EXPECT_DOUBLE_EQ(one.mean, 0.5);
  EXPECT_TRUE(std::isnan(one.half_width));
  EXPECT_EQ(format_mean_interval(one), "0.5 (n=1)");
  const MeanInterval none = mean_interval_95({nan});
  EXPECT_EQ(none.n, 0);
  EXPECT_TRUE(std::isnan(none.mean));
  EXPECT_EQ(format_mean_interval(none), "");
  // Five equal seeds: no spread, a zero-width interval (not "n=1").
  const MeanInterval same = mean_interval_95({0.25, 0.25, 0.25, 0.25, 0.25});
  EXPECT_EQ(same.n, 5);
  EXPECT_DOUBLE_EQ(same.half_width, 0.0);
  EXPECT_EQ(format_mean_interval(same), "0.25 ± 0");
}

TEST(Stats, LargeMeanSmallSpreadKeepsItsPrecision) {
  // One pass (sum of squares minus n mean^2) loses the spread of values near 1e9 entirely.
  const MeanInterval m = mean_interval_95({1e9 + 1, 1e9 + 2, 1e9 + 3});
  EXPECT_NEAR(m.stddev, 1.0, 1e-6);
}

}  // namespace
}  // namespace mcvo::runner

namespace mcvo::runner {
namespace {

TEST(Stats, MedianOfOddEvenAndNonFiniteValues) {
  EXPECT_DOUBLE_EQ(median({3, 1, 2}), 2.0);
  EXPECT_DOUBLE_EQ(median({4, 1, 3, 2}), 2.5);
  EXPECT_DOUBLE_EQ(median({std::nan(""), 5, 1}), 3.0);  // NaN skipped
  EXPECT_TRUE(std::isnan(median({})));
}

}  // namespace
}  // namespace mcvo::runner
