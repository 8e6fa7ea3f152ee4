#include "perception/signal_filter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace conchrc::perception {
namespace {

constexpr double kRate = 32.0;

// Amplitude of the steady-state response to a unit sine at frequency_hz, measured by a least-
// squares fit of sin and cos over whole periods after the transient.
double MeasuredGain(const std::vector<Biquad>& sections, double frequency_hz) {
  SosFilter filter(sections);
  const double w = 2.0 * std::numbers::pi * frequency_hz / kRate;
  const int settle = 4000;
  const int periods = 20;
  const int n = static_cast<int>(std::round(periods * kRate / frequency_hz));
  for (int k = 0; k < settle; ++k) filter.Push(std::sin(w * k));
  double s = 0.0, c = 0.0;
  for (int k = settle; k < settle + n; ++k) {
    const double y = filter.Push(std::sin(w * k));
    s += y * std::sin(w * k);
    c += y * std::cos(w * k);
  }
  return 2.0 * std::hypot(s, c) / n;
}

TEST(Chebyshev1LowPass, DefaultDesignIsThirdOrderWithUnityDcGain) {
  const std::vector<Biquad> sections = DesignChebyshev1LowPass({});
  ASSERT_EQ(sections.size(), 2u);  // one biquad and one first-order section
  EXPECT_NEAR(MagnitudeResponse(sections, 0.0, kRate), 1.0, 1e-12);
  // the pass-band edge sits at the bottom of the ripple: -0.5 dB.
  EXPECT_NEAR(MagnitudeResponse(sections, 0.25, kRate), std::pow(10.0, -0.5 / 20.0), 1e-9);
}

TEST(Chebyshev1LowPass, ResponseMatchesAnalyticMagnitude) {
  for (const int order : {2, 3, 4, 5}) {
    const LowPassConfig config{order, 0.5, 0.25, kRate};
    const std::vector<Biquad> sections = DesignChebyshev1LowPass(config);
    for (const double f : {0.0, 0.05, 0.1, 0.2, 0.25, 0.3, 0.5, 1.0, 2.0, 5.0, 10.0, 15.0}) {
      const double analytic = Chebyshev1AnalyticMagnitude(config, f);
      EXPECT_NEAR(MagnitudeResponse(sections, f, kRate), analytic, 1e-9 + 1e-7 * analytic)
          << "order " << order << " at " << f << " Hz";
    }
  }
}

TEST(Chebyshev1LowPass, FilteringASineGivesTheAnalyticGain) {
  const LowPassConfig config;
  const std::vector<Biquad> sections = DesignChebyshev1LowPass(config);
  for (const double f : {0.1, 0.25, 0.5, 1.0, 2.0}) {
    const double analytic = Chebyshev1AnalyticMagnitude(config, f);
    EXPECT_NEAR(MeasuredGain(sections, f), analytic, 1e-3 * analytic + 1e-6) << f << " Hz";
  }
}

TEST(Chebyshev1LowPass, RejectsInvalidDesigns) {
  EXPECT_THROW(DesignChebyshev1LowPass({0, 0.5, 0.25, 32.0}), std::invalid_argument);
  EXPECT_THROW(DesignChebyshev1LowPass({3, 0.0, 0.25, 32.0}), std::invalid_argument);
  EXPECT_THROW(DesignChebyshev1LowPass({3, 0.5, 16.0, 32.0}), std::invalid_argument);
}

TEST(Median3, RemovesAnIsolatedSpikeWithOneSampleDelay) {
  Median3 median;
  median.Reset(0.0);
  const std::vector<double> in = {0, 0, 5, 0, 0, 1, 1, 1};
  std::vector<double> out;
  for (const double x : in) out.push_back(median.Push(x));
  EXPECT_EQ(out, (std::vector<double>{0, 0, 0, 0, 0, 0, 1, 1}));
}

TEST(GravityBodySplitter, StillWatchGivesGravityFromTheFirstSample) {
  GravityBodySplitter splitter;
  const Eigen::Vector3d g(0.2, -0.3, 0.932);
  for (int k = 0; k < 100; ++k) {
    const GravityBody split = splitter.Push(g);
    EXPECT_LT((split.gravity_g - g).norm(), 1e-12);
    EXPECT_LT(split.body_g.norm(), 1e-12);
  }
}

// Constant gravity plus a 1 Hz body oscillation: after the transient, gravity is the constant
// within the filter's analytic attenuation of the oscillation, and body is the oscillation
// delayed by the median's one sample, within the median's distortion of a sine sampled 32 times
// a period (A (1 - cos(2 pi / 32)) at the peaks) plus the leak into gravity.
TEST(GravityBodySplitter, SeparatesConstantGravityFromBodyOscillation) {
  const Eigen::Vector3d gravity(0.0, 0.6, 0.8);
  const Eigen::Vector3d direction = Eigen::Vector3d(1.0, 0.5, -0.2).normalized();
  const double amplitude = 0.4;
  const double f = 1.0;
  const LowPassConfig config;
  const double leak = amplitude * Chebyshev1AnalyticMagnitude(config, f);
  const double median_error = amplitude * (1.0 - std::cos(2.0 * std::numbers::pi * f / kRate));
  AccelTrial trial;
  trial.sample_rate_hz = kRate;
  const int n = 40 * 32;
  trial.accel_g.resize(3, n);
  for (int k = 0; k < n; ++k) {
    trial.accel_g.col(k) =
        gravity + direction * amplitude * std::sin(2 * std::numbers::pi * f * k / kRate);
  }
  const FilteredTrial split = SplitGravityBody(trial, config);
  double worst_gravity = 0.0, worst_body = 0.0;
  for (int k = 20 * 32; k < n; ++k) {
    const Eigen::Vector3d body =
        direction * amplitude * std::sin(2 * std::numbers::pi * f * (k - 1) / kRate);
    worst_gravity = std::max(worst_gravity, (split.gravity_g.col(k) - gravity).norm());
    worst_body = std::max(worst_body, (split.body_g.col(k) - body).norm());
  }
  EXPECT_LT(worst_gravity, 1.05 * leak + 1e-3);
  EXPECT_GT(worst_gravity, 0.5 * leak);  // the leak is really the filter's, not zero
  EXPECT_LT(worst_body, 1.05 * (leak + median_error));
}

TEST(GravityBodySplitter, RejectsATrialAtAnotherRate) {
  AccelTrial trial;
  trial.sample_rate_hz = 50.0;
  trial.accel_g = Eigen::Matrix3Xd::Zero(3, 4);
  EXPECT_THROW(SplitGravityBody(trial), std::invalid_argument);
}

}  // namespace
}  // namespace conchrc::perception
