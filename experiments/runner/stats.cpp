#include "experiments/runner/stats.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace mcvo::runner {
namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPi = 3.14159265358979323846;

std::string sig(double v, int digits) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}
}  // namespace

double student_t_two_sided_cdf(double t, int dof) {
  if (dof < 1) throw std::invalid_argument("student_t_two_sided_cdf: dof must be >= 1");
  if (std::isnan(t)) return kNaN;
  t = std::fabs(t);
  if (std::isinf(t)) return 1.0;
  const double theta = std::atan(t / std::sqrt(static_cast<double>(dof)));
  const double c = std::cos(theta), s = std::sin(theta), c2 = c * c;
  if (dof % 2 == 1) {
    // (2/pi) [theta + sin(theta) (cos + 2/3 cos^3 + ... + (2*4*..*(dof-3))/(1*3*..*(dof-2)) cos^(dof-2))]
    double sum = 0.0, term = c;
    for (int k = 3; k <= dof; k += 2) {
      sum += term;
      term *= c2 * (k - 1) / static_cast<double>(k);
    }
    return (2.0 / kPi) * (theta + s * sum);
  }
  // sin(theta) [1 + 1/2 cos^2 + (1*3)/(2*4) cos^4 + ... + (1*3*..*(dof-3))/(2*4*..*(dof-2)) cos^(dof-2)]
  double sum = 0.0, term = 1.0;
  for (int k = 2; k <= dof; k += 2) {
    sum += term;
    term *= c2 * (k - 1) / static_cast<double>(k);
  }
  return s * sum;
}

double student_t_two_sided_quantile(double coverage, int dof) {
  if (!(coverage > 0.0 && coverage < 1.0)) throw std::invalid_argument("coverage must be in (0, 1)");
  // The CDF rises monotonically from 0 at t = 0; bracket, then bisect to double precision.
  double lo = 0.0, hi = 1.0;
  while (student_t_two_sided_cdf(hi, dof) < coverage) hi *= 2.0;
  for (int i = 0; i < 200 && hi - lo > 1e-15 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (student_t_two_sided_cdf(mid, dof) < coverage ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

MeanInterval mean_interval_95(const std::vector<double>& values) {
  MeanInterval m;
  double sum = 0.0;
  for (double v : values) {
    if (std::isfinite(v)) {
      sum += v;
      ++m.n;
    }
  }
  if (m.n == 0) {
    m.mean = m.stddev = m.half_width = kNaN;
    return m;
  }
  m.mean = sum / m.n;
  if (m.n < 2) {
    m.stddev = m.half_width = kNaN;
    return m;
  }
  double ss = 0.0;  // two passes: no cancellation for figures with a large mean and a small spread
  for (double v : values) {
    if (std::isfinite(v)) ss += (v - m.mean) * (v - m.mean);
  }
  m.stddev = std::sqrt(ss / (m.n - 1));
  m.half_width = student_t_two_sided_quantile(0.95, m.n - 1) * m.stddev / std::sqrt(static_cast<double>(m.n));
  return m;
}

std::string format_mean_interval(const MeanInterval& m) {
  if (m.n == 0 || !std::isfinite(m.mean)) return "";
  if (m.n == 1) return sig(m.mean, 4) + " (n=1)";
  return sig(m.mean, 4) + " ± " + sig(m.half_width, 2);
}

double median(std::vector<double> values) {
  values.erase(std::remove_if(values.begin(), values.end(), [](double v) { return !std::isfinite(v); }), values.end());
  if (values.empty()) return std::nan("");
  std::sort(values.begin(), values.end());
  const size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

}  // namespace mcvo::runner
