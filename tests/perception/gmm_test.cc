#include "perception/gmm.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <random>

namespace conchrc::perception {
namespace {

// Samples n points of a two-Gaussian mixture in 2-D.
Eigen::MatrixXd TwoClusters(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal;
  const Eigen::Vector2d mean_a(0.0, 0.0), mean_b(5.0, 3.0);
  Eigen::Matrix2d cov_a, cov_b;
  cov_a << 1.0, 0.6, 0.6, 0.8;
  cov_b << 0.5, -0.2, -0.2, 0.3;
  const Eigen::Matrix2d la = cov_a.llt().matrixL(), lb = cov_b.llt().matrixL();
  Eigen::MatrixXd data(2, n);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d z(normal(rng), normal(rng));
    data.col(i) =
        (i % 10 < 7) ? Eigen::Vector2d(mean_a + la * z) : Eigen::Vector2d(mean_b + lb * z);
  }
  return data;
}

TEST(Gmm, EmRecoversTheParametersOfAKnownMixture) {
  const Eigen::MatrixXd data = TwoClusters(4000, 7);
  const Gmm gmm = FitGmm(data, 2, {}, 1);
  ASSERT_EQ(gmm.components().size(), 2u);
  std::vector<GmmComponent> c = gmm.components();
  std::sort(c.begin(), c.end(), [](const auto& a, const auto& b) { return a.mean[0] < b.mean[0]; });
  EXPECT_NEAR(c[0].weight, 0.7, 0.02);
  EXPECT_NEAR(c[1].weight, 0.3, 0.02);
  EXPECT_LT((c[0].mean - Eigen::Vector2d(0.0, 0.0)).norm(), 0.06);
  EXPECT_LT((c[1].mean - Eigen::Vector2d(5.0, 3.0)).norm(), 0.06);
  Eigen::Matrix2d cov_a, cov_b;
  cov_a << 1.0, 0.6, 0.6, 0.8;
  cov_b << 0.5, -0.2, -0.2, 0.3;
  EXPECT_LT((c[0].covariance - cov_a).cwiseAbs().maxCoeff(), 0.08);
  EXPECT_LT((c[1].covariance - cov_b).cwiseAbs().maxCoeff(), 0.05);
}

TEST(Gmm, FitIsDeterministicForASeed) {
  const Eigen::MatrixXd data = TwoClusters(500, 3);
  const Gmm a = FitGmm(data, 3, {}, 42);
  const Gmm b = FitGmm(data, 3, {}, 42);
  ASSERT_EQ(a.components().size(), b.components().size());
  for (std::size_t i = 0; i < a.components().size(); ++i) {
    EXPECT_EQ(a.components()[i].weight, b.components()[i].weight);
    EXPECT_EQ(a.components()[i].mean, b.components()[i].mean);
    EXPECT_EQ(a.components()[i].covariance, b.components()[i].covariance);
  }
}

TEST(Gmm, BicChoosesTheTrueNumberOfGaussians) {
  const Eigen::MatrixXd data = TwoClusters(2000, 11);
  const GmmSelection selection = FitGmmSelectingComponents(data, 1, 6, {}, 5);
  EXPECT_EQ(selection.components, 2);
  EXPECT_EQ(selection.bic.size(), 6u);
}

TEST(Gmm, RegularisationKeepsDegenerateDataInvertible) {
  // every point on a line: without regularisation the covariance would be singular.
  Eigen::MatrixXd data(2, 100);
  for (int i = 0; i < 100; ++i) data.col(i) = Eigen::Vector2d(i, 2.0 * i);
  const Gmm gmm = FitGmm(data, 2, {}, 1);
  EXPECT_TRUE(std::isfinite(gmm.LogLikelihood(data)));
}

TEST(Gmm, RejectsTooFewPoints) {
  EXPECT_THROW(FitGmm(Eigen::MatrixXd::Zero(2, 2), 3, {}, 1), std::invalid_argument);
  EXPECT_THROW(FitGmm(Eigen::MatrixXd::Zero(2, 2), 0, {}, 1), std::invalid_argument);
}

}  // namespace
}  // namespace conchrc::perception
