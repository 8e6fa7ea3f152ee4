#include "perception/gmr.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

namespace conchrc::perception {
namespace {

// A known 3-D curve of time, like a gesture's expected gravity.
Eigen::Vector3d Curve(double t) {
  return {std::sin(2.0 * std::numbers::pi * t / 2.0), 0.5 * std::cos(std::numbers::pi * t / 2.0),
          0.3 * t - 0.2};
}

// Noisy samples of the curve at t in [0, 2] s from several "trials", fitted with a GMM whose
// size BIC chooses: GMR recovers the curve within a fraction of the noise, and its covariance is
// of the order of the noise.
TEST(Gmr, RecoversAKnownCurveFromAFittedGmm) {
  constexpr double kNoise = 0.05;
  std::mt19937_64 rng(17);
  std::normal_distribution<double> noise(0.0, kNoise);
  const int trials = 20, steps = 64;
  Eigen::MatrixXd data(4, trials * steps);
  for (int r = 0; r < trials; ++r) {
    for (int k = 0; k < steps; ++k) {
      const double t = 2.0 * k / (steps - 1);
      data.col(r * steps + k) << t, Curve(t) + Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    }
  }
  const GmmSelection selection = FitGmmSelectingComponents(data, 1, 10, {}, 3);
  EXPECT_GE(selection.components, 4);  // a curved path needs several Gaussians

  double worst = 0.0;
  for (int k = 0; k <= 40; ++k) {
    const double t = 0.1 + 1.8 * k / 40.0;  // inside the data's time range
    const GmrPoint p = Regress(selection.gmm, t);
    ASSERT_EQ(p.mean.size(), 3);
    ASSERT_EQ(p.covariance.rows(), 3);
    worst = std::max(worst, (p.mean - Curve(t)).norm());
    // the conditional spread is the noise (plus the linear pieces' approximation error).
    for (int axis = 0; axis < 3; ++axis) {
      EXPECT_GT(std::sqrt(p.covariance(axis, axis)), 0.5 * kNoise) << t;
      EXPECT_LT(std::sqrt(p.covariance(axis, axis)), 3.0 * kNoise) << t;
    }
  }
  EXPECT_LT(worst, 0.05);
}

// For one Gaussian, GMR is the exact Gaussian conditional.
TEST(Gmr, SingleGaussianGivesTheExactConditional) {
  GmmComponent c;
  c.weight = 1.0;
  c.mean = Eigen::Vector3d(1.0, 2.0, -1.0);
  c.covariance.resize(3, 3);
  c.covariance << 2.0, 0.5, -0.4, 0.5, 1.0, 0.1, -0.4, 0.1, 0.7;
  const Gmm gmm({c});
  const GmrPoint p = Regress(gmm, 3.0);
  const Eigen::Vector2d expected_mean =
      c.mean.tail<2>() + c.covariance.block<2, 1>(1, 0) * (3.0 - 1.0) / 2.0;
  const Eigen::Matrix2d expected_cov =
      c.covariance.block<2, 2>(1, 1) -
      c.covariance.block<2, 1>(1, 0) * c.covariance.block<1, 2>(0, 1) / 2.0;
  EXPECT_LT((p.mean - expected_mean).norm(), 1e-12);
  EXPECT_LT((p.covariance - expected_cov).norm(), 1e-12);
}

}  // namespace
}  // namespace conchrc::perception
