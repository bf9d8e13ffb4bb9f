#pragma once
// Spread over seeds: the mean of a group's runs with a two-sided 95 % Student-t interval,
// mean ± t_{0.975, n-1} s / sqrt(n) (s the sample standard deviation). It assumes the runs are
// independent draws (each seed is another city, other noise) of a roughly normal figure; with
// n = 1 there is no interval, and tables say "n=1".
#include <string>
#include <vector>

namespace mcvo::runner {

// P(|T| <= t) for Student's t with dof degrees of freedom (dof >= 1), exact for integer dof
// (the finite series of Abramowitz & Stegun 26.7.3-4 in theta = atan(t / sqrt(dof))).
double student_t_two_sided_cdf(double t, int dof);

// The t with P(|T| <= t) = coverage (0 < coverage < 1): t_{(1+coverage)/2, dof}.
double student_t_two_sided_quantile(double coverage, int dof);

struct MeanInterval {
  int n = 0;                // finite values used
  double mean = 0.0;        // NaN when n = 0
  double stddev = 0.0;      // sample standard deviation (n - 1 in the denominator), NaN when n < 2
  double half_width = 0.0;  // t_{0.975, n-1} * stddev / sqrt(n), NaN when n < 2
};

// Mean and 95 % Student-t interval of the finite values (NaN values are skipped).
MeanInterval mean_interval_95(const std::vector<double>& values);

// The median of the finite values (the mean of the middle two for an even count); NaN when none.
double median(std::vector<double> values);

// "0.63 ± 0.12" (both to `digits` significant digits of the mean's scale), "0.63 (n=1)", or ""
// when n = 0.
std::string format_mean_interval(const MeanInterval& m);

}  // namespace mcvo::runner
