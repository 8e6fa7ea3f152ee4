// Gaussian Mixture Models with full covariances: k-means++ / Lloyd initialisation, then
// Expectation-Maximisation, in Eigen. Deterministic for a given seed (our own uniform draws from
// std::mt19937_64 bits, no std:: distributions whose output differs between standard libraries).
// The number of Gaussians is chosen from the data by the Bayesian Information Criterion.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace conchrc::perception {

struct GmmComponent {
  double weight = 0.0;         // mixing weight, the weights sum to 1
  Eigen::VectorXd mean;        // d
  Eigen::MatrixXd covariance;  // d x d, symmetric positive definite
};

class Gmm {
 public:
  Gmm() = default;
  // Takes the components as they are; aborts if their dimensions disagree or a covariance is not
  // positive definite (callers validate user input, e.g. a model file, before constructing).
  explicit Gmm(std::vector<GmmComponent> components);

  [[nodiscard]] int dimension() const { return dimension_; }
  [[nodiscard]] const std::vector<GmmComponent>& components() const { return components_; }
  // log p(x) for one point (d).
  [[nodiscard]] double LogDensity(const Eigen::VectorXd& x) const;
  // sum of log p(x_i) over the columns of data (d x n).
  [[nodiscard]] double LogLikelihood(const Eigen::MatrixXd& data) const;
  // sum of log p(x_i[1..d-1] | x_i[0]): the likelihood of the outputs given the input (time),
  // the quantity a GMR model is used for. Requires dimension >= 2.
  [[nodiscard]] double ConditionalLogLikelihood(const Eigen::MatrixXd& data) const;
  // number of free parameters: (K - 1) weights, K d means, K d (d + 1) / 2 covariances.
  [[nodiscard]] int FreeParameters() const;

 private:
  std::vector<GmmComponent> components_;
  int dimension_ = 0;
};

// EM settings. Defaults, and valid values:
// - max_iterations (>= 1), tolerance (> 0): EM stops when the log-likelihood per point improves
//   by less than tolerance.
// - kmeans_iterations (>= 1): Lloyd iterations of the initialisation (on standardised data).
// - restarts (>= 1): independent initialisations; the fit with the best likelihood is kept.
// - relative_regularization (>= 0): added to every covariance's diagonal as this fraction of the
//   data's variance in that dimension, so a component collapsing on a few points stays
//   invertible.
// - min_variance (empty, or d entries >= 0): an absolute floor added to the diagonal, in the
//   data's units squared (e.g. the sensor's noise variance).
struct GmmFitConfig {
  int max_iterations = 100;
  double tolerance = 1e-5;
  int kmeans_iterations = 30;
  int restarts = 2;
  double relative_regularization = 1e-3;
  Eigen::VectorXd min_variance;
};

// Fits a GMM of `components` Gaussians to data (d x n, one point per column, n >= components).
// Throws std::invalid_argument for too few points or invalid config values.
Gmm FitGmm(const Eigen::MatrixXd& data, int components, const GmmFitConfig& config,
           std::uint64_t seed);

// BIC = -2 log L + p log n; lower is better. With conditional, L is the likelihood of the
// outputs given the input (dimension 0, time): a GMM over (time, signal) would otherwise keep
// adding Gaussians only to shape the time marginal, which is uniform over a window, not
// Gaussian, and says nothing about the gesture.
double BayesianInformationCriterion(const Gmm& gmm, const Eigen::MatrixXd& data,
                                    bool conditional = false);

struct GmmSelection {
  Gmm gmm;  // the fit with the lowest BIC
  int components = 0;
  std::vector<double> bic;  // bic[k - min_components] for k = min .. max tried
};

// Fits min_components .. max_components Gaussians (max capped so that every Gaussian has at least
// 2 (d + d(d+1)/2) points on average) and keeps the lowest BIC (conditional: see above).
GmmSelection FitGmmSelectingComponents(const Eigen::MatrixXd& data, int min_components,
                                       int max_components, const GmmFitConfig& config,
                                       std::uint64_t seed, bool conditional = false);

}  // namespace conchrc::perception
