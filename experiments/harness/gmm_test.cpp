#include "experiments/harness/gmm.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <cmath>
#include <cstdio>
#include <random>

#include "core/test_support.hpp"
#include "experiments/harness/gmm_report.hpp"

namespace mcvo::harness {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

struct Truth {
  std::vector<double> w;
  std::vector<VectorXd> mu;
  std::vector<MatrixXd> cov;
};

Truth three_components() {
  Truth t;
  t.w = {0.5, 0.3, 0.2};
  VectorXd m(3);
  m << 200, 0.05, 0.2;  t.mu.push_back(m);
  m << 80, 0.4, 1.0;    t.mu.push_back(m);
  m << 20, 2.0, 5.0;    t.mu.push_back(m);
  MatrixXd c(3, 3);
  c << 400, -0.2, -0.5, -0.2, 0.0004, 0.0002, -0.5, 0.0002, 0.01;  t.cov.push_back(c);
  c << 225, -0.5, -1.0, -0.5, 0.01, 0.01, -1.0, 0.01, 0.04;       t.cov.push_back(c);
  c << 25, -1.0, -2.0, -1.0, 0.25, 0.3, -2.0, 0.3, 1.0;           t.cov.push_back(c);
  return t;
}

MatrixXd sample(const Truth& t, int n, uint64_t seed, std::vector<int>* labels = nullptr) {
  std::mt19937_64 rng(seed);
  std::discrete_distribution<int> comp(t.w.begin(), t.w.end());
  std::normal_distribution<double> nd(0, 1);
  MatrixXd X(n, 3);
  for (int i = 0; i < n; ++i) {
    const int k = comp(rng);
    if (labels) labels->push_back(k);
    const MatrixXd L = t.cov[k].llt().matrixL();
    VectorXd z(3);
    for (int a = 0; a < 3; ++a) z(a) = nd(rng);
    X.row(i) = (t.mu[k] + L * z).transpose();
  }
  return X;
}

const std::vector<std::string> kCols = {"num_observations", "pos_err_m", "rot_err_deg"};
// |held-out mean log-likelihood - the true density's| in StudyIsDeterministicAndReportsAllKeys:
// measured 0.038 nats (held-out -3.3491, true -3.3107; the training rows score -3.2017, 0.11
// above the truth: scoring the training set against itself flatters the model), 2x margin.
constexpr double kHeldOutTolerance = 0.08;

TEST(Gmm, EmRecoversSampledThreeComponentMixture) {
  const Truth t = three_components();
  const int n = 6000;
  const MatrixXd X = sample(t, n, 7);
  for (GmmInit init : {GmmInit::kKmeansPP, GmmInit::kPaper}) {
    GmmOptions o;
    o.k = 3;
    o.init = init;
    o.restarts = 4;
    const GmmModel m = fit_gmm(X, kCols, o);
    ASSERT_EQ(m.k(), 3);
    EXPECT_TRUE(m.converged) << to_string(init);
    for (int j = 0; j < 3; ++j) {
      // Match the fitted component by its observation-count mean (well separated).
      int best = 0;
      for (int c = 1; c < 3; ++c)
        if (std::abs(m.mean(c)(0) - t.mu[j](0)) < std::abs(m.mean(best)(0) - t.mu[j](0))) best = c;
      const double nk = t.w[j] * n;
      // Tolerances: 5 standard errors. Weight: sqrt(w(1-w)/n); mean: sqrt(S_aa/n_k);
      // covariance entry: sqrt((S_aa S_bb + S_ab^2) / n_k) (Wishart variance).
      EXPECT_NEAR(m.weights(best), t.w[j], 5 * std::sqrt(t.w[j] * (1 - t.w[j]) / n)) << j;
      for (int a = 0; a < 3; ++a) {
        EXPECT_NEAR(m.mean(best)(a), t.mu[j](a), 5 * std::sqrt(t.cov[j](a, a) / nk)) << j << "," << a;
        for (int b = 0; b < 3; ++b) {
          const double se = std::sqrt((t.cov[j](a, a) * t.cov[j](b, b) + t.cov[j](a, b) * t.cov[j](a, b)) / nk);
          EXPECT_NEAR(m.covariance(best)(a, b), t.cov[j](a, b), 5 * se) << j << "," << a << "," << b;
        }
      }
    }
    // Held-out data from the same mixture scores about as well as the training data
    // (difference of two means of ~6000 log-densities with sd ~2: 5 SE ~ 0.2).
    const MatrixXd Xt = sample(t, n, 99);
    EXPECT_NEAR(m.mean_loglik(Xt), m.train_mean_loglik, 0.2);
  }
}

TEST(Gmm, SingleComponentDensityIsTheGaussianMleInOriginalUnits) {
  // K = 1: EM gives the sample mean and (population) covariance, and the reported density must be
  // that Gaussian's in the data's own units (standardisation Jacobian included).
  Truth t = three_components();
  t.w = {1.0, 0.0, 0.0};
  const MatrixXd X = sample(t, 500, 3);
  GmmOptions o;
  o.k = 1;
  o.reg_covar = 0;
  const GmmModel m = fit_gmm(X, kCols, o);
  const VectorXd mu = X.colwise().mean().transpose();
  const MatrixXd D = X.rowwise() - mu.transpose();
  const MatrixXd S = D.transpose() * D / X.rows();
  EXPECT_LT((m.mean(0) - mu).norm(), 1e-9 * mu.norm());
  EXPECT_LT((m.covariance(0) - S).norm(), 1e-9 * S.norm());
  Eigen::LLT<MatrixXd> llt(S);
  const MatrixXd L = llt.matrixL();
  const double logdet = 2 * L.diagonal().array().log().sum();
  double expect = 0;
  for (int i = 0; i < X.rows(); ++i) {
    const VectorXd z = L.triangularView<Eigen::Lower>().solve(D.row(i).transpose());
    expect += -0.5 * (3 * std::log(2 * M_PI) + logdet + z.squaredNorm());
  }
  expect /= X.rows();
  EXPECT_NEAR(m.train_mean_loglik, expect, 1e-9 * std::abs(expect));
  EXPECT_NEAR(m.bic, -2 * expect * X.rows() + 9 * std::log(500.0), 1e-6 * std::abs(m.bic));
}

TEST(Gmm, ConstantColumnIsAClearError) {
  MatrixXd X = sample(three_components(), 200, 1);
  X.col(1).setConstant(0.25);
  test::expect_input_error([&] { fit_gmm(X, kCols, GmmOptions{}, "frames.csv"); },
                           {"frames.csv", "pos_err_m", "constant"});
}

TEST(Gmm, DuplicatedRowsAreAClearError) {
  const MatrixXd base = sample(three_components(), 5, 1);
  MatrixXd X(500, 3);
  for (int i = 0; i < 500; ++i) X.row(i) = base.row(i % 5);
  test::expect_input_error([&] { fit_gmm(X, kCols, GmmOptions{}, "frames.csv"); },
                           {"frames.csv", "distinct", "duplicated"});
}

TEST(Gmm, RepeatedColumnIsAClearError) {
  MatrixXd X = sample(three_components(), 200, 1);
  X.col(1) = X.col(0);
  test::expect_input_error([&] { fit_gmm(X, {"num_observations", "num_observations", "rot_err_deg"}, GmmOptions{}, "frames.csv"); },
                           {"frames.csv", "columns", "num_observations", "twice"});
}

TEST(Gmm, TooFewRowsIsAClearError) {
  const MatrixXd X = sample(three_components(), 15, 1);  // K=4, d=3 needs 16
  test::expect_input_error([&] { fit_gmm(X, kCols, GmmOptions{}, "frames.csv"); },
                           {"frames.csv", "K*(dimension+1) = 16", "got 15"});
}

TEST(Gmm, NonFiniteAndMissingColumnsAreClearErrors) {
  MatrixXd X = sample(three_components(), 100, 1);
  X(3, 2) = std::nan("");
  test::expect_input_error([&] { fit_gmm(X, kCols, GmmOptions{}, "frames.csv"); }, {"frames.csv", "finite"});
  Table t({"t_ns", "num_observations"});
  t.add_row({"1", "5"}, 2);
  test::expect_input_error([&] { table_matrix(t, kCols); }, {"pos_err_m"});
  Table m({"t_ns", "photometric_rmse"});
  m.add_row({"1", "nan"}, 2);  // the VO's "no value" is a missing cell, not an error
  m.add_row({"2", "3.5"}, 3);
  std::vector<size_t> kept;
  EXPECT_EQ(table_matrix(m, {"photometric_rmse"}, &kept).rows(), 1);
  EXPECT_EQ(kept, std::vector<size_t>{1});
  t.add_row({"2", "inf"}, 3);
  test::expect_input_error([&] { table_matrix(t, {"num_observations"}); }, {"num_observations", "inf"});
}

TEST(Gmm, StudyIsDeterministicAndReportsAllKeys) {
  const Truth tr = three_components();
  std::vector<int> labels;
  const MatrixXd X = sample(tr, 400, 5, &labels);
  Table t({"t_ns", "num_observations", "pos_err_m", "rot_err_deg", "inliers"});
  for (int i = 0; i < X.rows(); ++i) {
    t.add_row({std::to_string(i), std::to_string(X(i, 0)), std::to_string(X(i, 1)), std::to_string(X(i, 2)),
               std::to_string(0.5 * X(i, 0))}, i + 2);
  }
  // Held-out rows: another sample of the same mixture.
  const MatrixXd Y = sample(tr, 400, 6);
  Table held({"t_ns", "num_observations", "pos_err_m", "rot_err_deg"});
  for (int i = 0; i < Y.rows(); ++i)
    held.add_row({std::to_string(i), std::to_string(Y(i, 0)), std::to_string(Y(i, 1)), std::to_string(Y(i, 2))}, i + 2);
  GmmOptions o;
  const GmmStudy a = run_gmm_study(t, kCols, o, &held);
  const GmmStudy b = run_gmm_study(t, kCols, o, &held);
  EXPECT_EQ(a.json.dump(), b.json.dump());
  for (const char* key : {"weights", "means", "covariances", "train_mean_loglik", "test_mean_loglik", "bic",
                          "correlations", "bic_by_k", "outlier_threshold", "test_outliers"}) {
    EXPECT_TRUE(a.json.contains(key)) << key;
  }
  // The fitted model scores held-out data as well as the true density does, up to the fit's
  // excess risk (about p / 2n = 29 / 800 = 0.036 nats for this K = 3, d = 3 model and n = 400)
  // and the held-out sample's noise. The true mean log density of the held-out rows:
  double true_ll = 0;
  for (int i = 0; i < Y.rows(); ++i) {
    double p = 0;
    for (size_t k = 0; k < tr.w.size(); ++k) {
      const Eigen::LLT<MatrixXd> llt(tr.cov[k]);
      const VectorXd z = llt.matrixL().solve((Y.row(i).transpose() - tr.mu[k]).eval());
      const double logdet = 2 * llt.matrixL().toDenseMatrix().diagonal().array().log().sum();
      p += tr.w[k] * std::exp(-0.5 * z.squaredNorm() - 0.5 * logdet - 1.5 * std::log(2 * M_PI));
    }
    true_ll += std::log(p);
  }
  true_ll /= double(Y.rows());
  const double test_ll = a.json["test_mean_loglik"].get<double>();
  std::printf("GMM held-out mean log-likelihood %.4f, true density %.4f, train %.4f\n", test_ll, true_ll,
              a.json["train_mean_loglik"].get<double>());
  EXPECT_NEAR(test_ll, true_ll, kHeldOutTolerance);
  EXPECT_NE(test_ll, a.json["train_mean_loglik"].get<double>());  // it did score other rows
  // More observations <-> smaller error in this mixture.
  EXPECT_LT(a.json["correlations"]["num_observations"]["pos_err_m"]["spearman"].get<double>(), -0.5);
  EXPECT_NEAR(a.json["correlations"]["inliers"]["pos_err_m"]["pearson"].get<double>(),
              a.json["correlations"]["num_observations"]["pos_err_m"]["pearson"].get<double>(), 1e-6);
}

}  // namespace
}  // namespace mcvo::harness
