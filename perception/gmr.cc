#include "perception/gmr.h"

#include <cmath>
#include <limits>
#include <numbers>

#include "perception/invariant.h"

namespace conchrc::perception {

GmrPoint Regress(const Gmm& gmm, double t) {
  const int d = gmm.dimension();
  internal::Demand(d >= 2, "GMR needs dimension >= 2");
  const Eigen::Index m = d - 1;
  const auto& comps = gmm.components();
  const auto k = comps.size();

  // responsibilities of each Gaussian for this input, in log space.
  std::vector<double> log_h(k);
  double max = -std::numeric_limits<double>::infinity();
  for (std::size_t c = 0; c < k; ++c) {
    const double var = comps[c].covariance(0, 0);
    const double diff = t - comps[c].mean[0];
    log_h[c] = std::log(comps[c].weight) - 0.5 * std::log(2.0 * std::numbers::pi * var) -
               0.5 * diff * diff / var;
    max = std::max(max, log_h[c]);
  }
  double sum = 0.0;
  for (double& value : log_h) {
    value = std::exp(value - max);
    sum += value;
  }

  GmrPoint out;
  out.mean = Eigen::VectorXd::Zero(m);
  out.covariance = Eigen::MatrixXd::Zero(m, m);
  for (std::size_t c = 0; c < k; ++c) {
    const double h = log_h[c] / sum;
    const Eigen::MatrixXd& cov = comps[c].covariance;
    const double var = cov(0, 0);
    const Eigen::VectorXd cross = cov.block(1, 0, m, 1);
    const Eigen::VectorXd mean = comps[c].mean.tail(m) + cross * ((t - comps[c].mean[0]) / var);
    const Eigen::MatrixXd conditional = cov.block(1, 1, m, m) - cross * cross.transpose() / var;
    out.mean += h * mean;
    out.covariance += h * (conditional + mean * mean.transpose());
  }
  out.covariance -= out.mean * out.mean.transpose();
  out.covariance = 0.5 * (out.covariance + out.covariance.transpose());
  return out;
}

std::vector<GmrPoint> RegressCurve(const Gmm& gmm, const std::vector<double>& inputs) {
  std::vector<GmrPoint> curve;
  curve.reserve(inputs.size());
  for (const double t : inputs) curve.push_back(Regress(gmm, t));
  return curve;
}

}  // namespace conchrc::perception
