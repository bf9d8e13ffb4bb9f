#include "experiments/harness/gmm.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <set>

#include "core/error.hpp"

namespace mcvo::harness {

using Eigen::MatrixXd;
using Eigen::VectorXd;

GmmInit parse_gmm_init(const std::string& s, const std::string& what) {
  if (s == "paper") return GmmInit::kPaper;
  if (s == "kmeans++") return GmmInit::kKmeansPP;
  throw InputError("", 0, what, "paper|kmeans++, got '" + s + "'");
}
std::string to_string(GmmInit i) { return i == GmmInit::kPaper ? "paper" : "kmeans++"; }

std::string GmmOptions::check() const {
  if (k < 1) return "k must be >= 1";
  if (restarts < 1) return "restarts must be >= 1";
  if (max_iter < 1) return "max_iter must be >= 1";
  if (!(tol > 0)) return "tol must be > 0";
  if (!(reg_covar >= 0)) return "reg_covar must be >= 0";
  return "";
}

namespace {

constexpr double kLog2Pi = 1.8378770664093453;

uint64_t splitmix(uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

struct Params {
  VectorXd w;
  std::vector<VectorXd> mu;
  std::vector<MatrixXd> cov;
};

// log w_j + log N(z_i | mu_j, cov_j) for all i, j. Covariances are PD by regularisation; if a
// Cholesky still fails the diagonal is raised until it succeeds.
MatrixXd weighted_log_prob(const MatrixXd& Z, const Params& p) {
  const int n = static_cast<int>(Z.rows()), d = static_cast<int>(Z.cols()), k = static_cast<int>(p.w.size());
  MatrixXd L(n, k);
  for (int j = 0; j < k; ++j) {
    MatrixXd C = p.cov[j];
    Eigen::LLT<MatrixXd> llt(C);
    double bump = 1e-10;
    while (llt.info() != Eigen::Success && bump < 1e3) {
      C = p.cov[j] + bump * MatrixXd::Identity(d, d);
      llt.compute(C);
      bump *= 10;
    }
    const MatrixXd& Lc = llt.matrixL();
    double logdet = 0;
    for (int a = 0; a < d; ++a) logdet += 2.0 * std::log(Lc(a, a));
    const MatrixXd diff = (Z.rowwise() - p.mu[j].transpose()).transpose();  // d x n
    const MatrixXd sol = llt.matrixL().solve(diff);
    const VectorXd maha = sol.colwise().squaredNorm().transpose();
    const double lw = p.w(j) > 0 ? std::log(p.w(j)) : -1e300;
    L.col(j) = (-0.5 * (d * kLog2Pi + logdet) + lw) - 0.5 * maha.array();
  }
  return L;
}

// Row-wise log-sum-exp; fills resp with normalised responsibilities.
VectorXd log_sum_exp(const MatrixXd& L, MatrixXd* resp) {
  const int n = static_cast<int>(L.rows());
  VectorXd out(n);
  if (resp) resp->resize(L.rows(), L.cols());
  for (int i = 0; i < n; ++i) {
    const double m = L.row(i).maxCoeff();
    const double s = (L.row(i).array() - m).exp().sum();
    out(i) = m + std::log(s);
    if (resp) resp->row(i) = (L.row(i).array() - out(i)).exp();
  }
  return out;
}

void m_step(const MatrixXd& Z, const MatrixXd& R, double reg, Params* p, int* reinit) {
  const int n = static_cast<int>(Z.rows()), d = static_cast<int>(Z.cols()), k = static_cast<int>(R.cols());
  const VectorXd Nk = R.colwise().sum().transpose();
  p->w.resize(k);
  p->mu.assign(k, VectorXd::Zero(d));
  p->cov.assign(k, MatrixXd::Identity(d, d));
  for (int j = 0; j < k; ++j) {
    // A component with (almost) no responsibility is re-seeded: identity covariance, mean at
    // data row j, weight 1/n; counted and reported (reinitialised_components).
    if (Nk(j) < 1e-8 * n + 1e-12) {
      if (reinit) ++*reinit;
      p->w(j) = 1.0 / n;
      p->mu[j] = Z.row(j % n).transpose();
      continue;
    }
    p->w(j) = Nk(j) / n;
    p->mu[j] = (R.col(j).transpose() * Z).transpose() / Nk(j);
    const MatrixXd D = Z.rowwise() - p->mu[j].transpose();
    p->cov[j] = (D.transpose() * R.col(j).asDiagonal() * D) / Nk(j);
    p->cov[j].diagonal().array() += reg;
  }
  p->w /= p->w.sum();
}

Params init_paper(const MatrixXd& Z, const VectorXd& center, const VectorXd& scale,
                  const std::vector<std::string>& cols, const GmmOptions& o, std::mt19937_64* rng,
                  bool jitter) {
  const int d = static_cast<int>(Z.cols()), k = o.k;
  int obs = 0;
  for (int c = 0; c < d; ++c) if (cols[c] == o.obs_column) obs = c;
  const double lo = Z.col(obs).minCoeff(), hi = Z.col(obs).maxCoeff();
  Params p;
  p.w = VectorXd::Constant(k, 1.0 / k);
  std::normal_distribution<double> nd(0.0, 0.1);
  for (int j = 0; j < k; ++j) {
    VectorXd m = VectorXd::Zero(d);
    for (int c = 0; c < d; ++c) {
      if (std::find(o.error_columns.begin(), o.error_columns.end(), cols[c]) != o.error_columns.end()) {
        m(c) = (0.0 - center(c)) / scale(c);  // zero error
      }
    }
    m(obs) = lo + (j + 0.5) / k * (hi - lo);
    if (jitter) for (int c = 0; c < d; ++c) m(c) += nd(*rng);
    p.mu.push_back(m);
    p.cov.push_back(MatrixXd::Identity(d, d));
  }
  return p;
}

Params init_kmeanspp(const MatrixXd& Z, int k, double reg, std::mt19937_64* rng) {
  const int n = static_cast<int>(Z.rows()), d = static_cast<int>(Z.cols());
  std::vector<VectorXd> c;
  std::uniform_int_distribution<int> pick(0, n - 1);
  c.push_back(Z.row(pick(*rng)).transpose());
  VectorXd d2(n);
  for (int j = 1; j < k; ++j) {
    for (int i = 0; i < n; ++i) {
      double best = 1e300;
      for (const auto& cc : c) best = std::min(best, (Z.row(i).transpose() - cc).squaredNorm());
      d2(i) = best;
    }
    const double total = d2.sum();
    if (!(total > 0)) {
      c.push_back(Z.row(pick(*rng)).transpose());
      continue;
    }
    std::uniform_real_distribution<double> u(0.0, total);
    double r = u(*rng), acc = 0;
    int chosen = n - 1;
    for (int i = 0; i < n; ++i) {
      acc += d2(i);
      if (acc >= r) { chosen = i; break; }
    }
    c.push_back(Z.row(chosen).transpose());
  }
  // A few Lloyd iterations, then parameters from the hard labels.
  std::vector<int> label(n, 0);
  for (int it = 0; it < 20; ++it) {
    for (int i = 0; i < n; ++i) {
      double best = 1e300;
      for (int j = 0; j < k; ++j) {
        const double dd = (Z.row(i).transpose() - c[j]).squaredNorm();
        if (dd < best) { best = dd; label[i] = j; }
      }
    }
    std::vector<VectorXd> sum(k, VectorXd::Zero(d));
    std::vector<int> cnt(k, 0);
    for (int i = 0; i < n; ++i) { sum[label[i]] += Z.row(i).transpose(); ++cnt[label[i]]; }
    for (int j = 0; j < k; ++j) if (cnt[j] > 0) c[j] = sum[j] / cnt[j];
  }
  MatrixXd R = MatrixXd::Zero(n, k);
  for (int i = 0; i < n; ++i) R(i, label[i]) = 1.0;
  Params p;
  m_step(Z, R, reg, &p, nullptr);
  for (int j = 0; j < k; ++j) if (R.col(j).sum() < 1) p.mu[j] = c[j];
  return p;
}

}  // namespace

VectorXd GmmModel::mean(int j) const { return center + scale.cwiseProduct(means_z[j]); }
MatrixXd GmmModel::covariance(int j) const { return scale.asDiagonal() * covs_z[j] * scale.asDiagonal(); }

VectorXd GmmModel::log_density(const MatrixXd& X) const {
  const MatrixXd Z = (X.rowwise() - center.transpose()).array().rowwise() / scale.transpose().array();
  Params p{weights, means_z, covs_z};
  // Change of variables: p_x(x) = p_z(z) / prod(scale).
  return log_sum_exp(weighted_log_prob(Z, p), nullptr).array() - scale.array().log().sum();
}

MatrixXd GmmModel::responsibilities(const MatrixXd& X) const {
  const MatrixXd Z = (X.rowwise() - center.transpose()).array().rowwise() / scale.transpose().array();
  Params p{weights, means_z, covs_z};
  MatrixXd R;
  log_sum_exp(weighted_log_prob(Z, p), &R);
  return R;
}

double GmmModel::mean_loglik(const MatrixXd& X) const { return X.rows() ? log_density(X).mean() : 0.0; }

int GmmModel::num_parameters() const {
  const int d = dim();
  return (k() - 1) + k() * d + k() * d * (d + 1) / 2;
}

GmmModel fit_gmm(const MatrixXd& X, const std::vector<std::string>& columns, const GmmOptions& o,
                 const std::string& source) {
  if (const std::string why = o.check(); !why.empty()) throw InputError(source, 0, "gmm", why);
  const int n = static_cast<int>(X.rows()), d = static_cast<int>(X.cols());
  if (static_cast<int>(columns.size()) != d) throw InputError(source, 0, "columns", "one name per column");
  if (d < 1) throw InputError(source, 0, "columns", "at least one column");
  // A repeated column makes every covariance singular: refuse it instead of fitting noise.
  for (int a = 0; a < d; ++a)
    for (int b = a + 1; b < d; ++b)
      if (columns[a] == columns[b])
        throw InputError(source, 0, "columns", "distinct column names; '" + columns[a] + "' is given twice");
  if (!X.allFinite()) throw InputError(source, 0, "gmm", "finite values in every chosen column");
  const int need = o.k * (d + 1);
  if (n < need) {
    throw InputError(source, 0, "rows",
                     "at least K*(dimension+1) = " + std::to_string(need) + " rows for K=" +
                         std::to_string(o.k) + " in " + std::to_string(d) + " dimensions, got " +
                         std::to_string(n));
  }
  GmmModel m;
  m.columns = columns;
  m.n_train = static_cast<size_t>(n);
  m.center = X.colwise().mean().transpose();
  m.scale.resize(d);
  for (int c = 0; c < d; ++c) {
    const double var = (X.col(c).array() - m.center(c)).square().mean();
    const double sd = std::sqrt(var);
    if (!(sd > 1e-12 * std::max(1.0, std::abs(m.center(c))))) {
      throw InputError(source, 0, columns[c],
                       "a column that varies; '" + columns[c] + "' is constant (" +
                           std::to_string(m.center(c)) + "), so it carries no information and its "
                           "covariance is singular: leave it out of --columns");
    }
    m.scale(c) = sd;
  }
  {
    std::set<std::vector<double>> distinct;
    for (int i = 0; i < n && static_cast<int>(distinct.size()) < need; ++i) {
      std::vector<double> row(d);
      for (int c = 0; c < d; ++c) row[c] = X(i, c);
      distinct.insert(row);
    }
    if (static_cast<int>(distinct.size()) < need) {
      throw InputError(source, 0, "rows",
                       "at least K*(dimension+1) = " + std::to_string(need) +
                           " distinct rows (the data has only " + std::to_string(distinct.size()) +
                           " distinct rows: duplicated rows make the covariances singular)");
    }
  }
  const MatrixXd Z = (X.rowwise() - m.center.transpose()).array().rowwise() / m.scale.transpose().array();
  double best = -1e300;
  Params best_p;
  for (int r = 0; r < o.restarts; ++r) {
    std::mt19937_64 rng(splitmix(o.seed ^ splitmix(static_cast<uint64_t>(r) + 0x51ED)));
    Params p = o.init == GmmInit::kPaper ? init_paper(Z, m.center, m.scale, columns, o, &rng, r > 0)
                                         : init_kmeanspp(Z, o.k, o.reg_covar, &rng);
    double prev = -1e300, ll = -1e300;
    bool conv = false;
    int it = 0, reinit = 0;
    MatrixXd R;
    for (it = 1; it <= o.max_iter; ++it) {
      ll = log_sum_exp(weighted_log_prob(Z, p), &R).mean();
      if (std::abs(ll - prev) < o.tol) { conv = true; break; }
      prev = ll;
      m_step(Z, R, o.reg_covar, &p, &reinit);
    }
    if (std::isfinite(ll) && ll > best) {
      best = ll;
      best_p = p;
      m.iterations = std::min(it, o.max_iter);
      m.converged = conv;
      m.best_restart = r;
      m.reinitialised_components = reinit;
    }
  }
  if (best_p.w.size() == 0) throw InputError(source, 0, "gmm", "data on which EM gives a finite likelihood");
  m.weights = best_p.w;
  m.means_z = best_p.mu;
  m.covs_z = best_p.cov;
  m.train_mean_loglik = m.mean_loglik(X);
  m.bic = -2.0 * m.train_mean_loglik * n + m.num_parameters() * std::log(double(n));
  return m;
}

MatrixXd table_matrix(const Table& t, const std::vector<std::string>& columns, std::vector<size_t>* kept) {
  std::vector<size_t> idx;
  for (const auto& c : columns) idx.push_back(t.col(c));
  std::vector<std::vector<double>> rows;
  if (kept) kept->clear();
  for (size_t r = 0; r < t.rows(); ++r) {
    std::vector<double> row;
    bool ok = true;
    for (size_t c : idx) {
      const auto v = t.number(r, c);
      if (!v) { ok = false; break; }
      row.push_back(*v);
    }
    if (!ok) continue;
    rows.push_back(std::move(row));
    if (kept) kept->push_back(r);
  }
  MatrixXd X(static_cast<long>(rows.size()), static_cast<long>(idx.size()));
  for (size_t r = 0; r < rows.size(); ++r)
    for (size_t c = 0; c < idx.size(); ++c) X(static_cast<long>(r), static_cast<long>(c)) = rows[r][c];
  return X;
}

namespace {
std::vector<double> ranks(const std::vector<double>& v) {
  std::vector<size_t> o(v.size());
  std::iota(o.begin(), o.end(), 0);
  std::sort(o.begin(), o.end(), [&](size_t a, size_t b) { return v[a] < v[b]; });
  std::vector<double> r(v.size());
  for (size_t i = 0; i < o.size();) {
    size_t j = i;
    while (j + 1 < o.size() && v[o[j + 1]] == v[o[i]]) ++j;
    for (size_t k = i; k <= j; ++k) r[o[k]] = 0.5 * double(i + j);  // ties get the mean rank
    i = j + 1;
  }
  return r;
}
bool pearson_of(const std::vector<double>& a, const std::vector<double>& b, double* out) {
  const size_t n = a.size();
  if (n < 2 || b.size() != n) return false;
  double ma = 0, mb = 0;
  for (size_t i = 0; i < n; ++i) { ma += a[i]; mb += b[i]; }
  ma /= n;
  mb /= n;
  double sab = 0, saa = 0, sbb = 0;
  for (size_t i = 0; i < n; ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  if (!(saa > 0) || !(sbb > 0)) return false;
  *out = sab / std::sqrt(saa * sbb);
  return true;
}
}  // namespace

bool correlation(const std::vector<double>& a, const std::vector<double>& b, double* pearson, double* spearman) {
  double p = 0, s = 0;
  if (!pearson_of(a, b, &p)) return false;
  if (!pearson_of(ranks(a), ranks(b), &s)) return false;
  *pearson = p;
  *spearman = s;
  return true;
}

}  // namespace mcvo::harness
