#include "perception/gmm.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <random>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "perception/invariant.h"

namespace conchrc::perception {
namespace {

using internal::Demand;

// A uniform double in [0, 1) from the top 53 bits: the same sequence on every standard library.
double Uniform(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0);
}

// log N(x; mean, cov) for every column of data, from the covariance's Cholesky factor.
struct Factored {
  Eigen::LLT<Eigen::MatrixXd> llt;
  double log_norm = 0.0;  // -0.5 (d log 2 pi + log det)
  bool ok = false;
};

Factored Factor(const Eigen::MatrixXd& covariance) {
  Factored f;
  f.llt.compute(covariance);
  if (f.llt.info() != Eigen::Success) return f;
  const Eigen::MatrixXd& l = f.llt.matrixL();
  double log_det = 0.0;
  for (Eigen::Index i = 0; i < l.rows(); ++i) {
    if (!(l(i, i) > 0.0)) return f;
    log_det += 2.0 * std::log(l(i, i));
  }
  f.log_norm =
      -0.5 * (static_cast<double>(covariance.rows()) * std::log(2.0 * std::numbers::pi) + log_det);
  f.ok = std::isfinite(f.log_norm);
  return f;
}

Eigen::VectorXd LogGaussian(const Eigen::MatrixXd& data, const Eigen::VectorXd& mean,
                            const Factored& f) {
  const Eigen::MatrixXd centred = data.colwise() - mean;
  const Eigen::MatrixXd solved = f.llt.matrixL().solve(centred);
  return (f.log_norm - 0.5 * solved.colwise().squaredNorm().array()).matrix().transpose();
}

Eigen::VectorXd Regularizer(const Eigen::MatrixXd& data, const GmmFitConfig& config) {
  const Eigen::VectorXd mean = data.rowwise().mean();
  const Eigen::VectorXd variance =
      (data.colwise() - mean).array().square().rowwise().mean().matrix();
  Eigen::VectorXd reg = config.relative_regularization * variance;
  if (config.min_variance.size() == data.rows()) reg += config.min_variance;
  // a dimension with no spread at all still needs a positive diagonal.
  for (Eigen::Index i = 0; i < reg.size(); ++i) reg[i] = std::max(reg[i], 1e-12);
  return reg;
}

// k-means++ seeding then Lloyd iterations, on data standardised per dimension so that time (s)
// and acceleration (g) weigh alike. Returns the label of every point.
std::vector<int> KMeans(const Eigen::MatrixXd& data, int k, int iterations, std::mt19937_64& rng) {
  const Eigen::Index n = data.cols();
  const Eigen::VectorXd mean = data.rowwise().mean();
  Eigen::VectorXd scale = (data.colwise() - mean).array().square().rowwise().mean().sqrt().matrix();
  for (Eigen::Index i = 0; i < scale.size(); ++i) scale[i] = scale[i] > 1e-12 ? scale[i] : 1.0;
  const Eigen::MatrixXd z = (data.colwise() - mean).array().colwise() / scale.array();

  Eigen::MatrixXd centres(z.rows(), k);
  centres.col(0) = z.col(static_cast<Eigen::Index>(Uniform(rng) * static_cast<double>(n)));
  Eigen::VectorXd nearest = (z.colwise() - centres.col(0)).colwise().squaredNorm().transpose();
  for (int c = 1; c < k; ++c) {
    const double total = nearest.sum();
    Eigen::Index pick = n - 1;
    if (total > 0.0) {
      double target = Uniform(rng) * total;
      for (Eigen::Index i = 0; i < n; ++i) {
        target -= nearest[i];
        if (target < 0.0) {
          pick = i;
          break;
        }
      }
    } else {
      pick = static_cast<Eigen::Index>(Uniform(rng) * static_cast<double>(n));
    }
    centres.col(c) = z.col(pick);
    nearest = nearest.cwiseMin((z.colwise() - centres.col(c)).colwise().squaredNorm().transpose());
  }

  std::vector<int> labels(static_cast<std::size_t>(n), 0);
  for (int iteration = 0; iteration < iterations; ++iteration) {
    bool changed = false;
    for (Eigen::Index i = 0; i < n; ++i) {
      Eigen::Index best = 0;
      (centres.colwise() - z.col(i)).colwise().squaredNorm().minCoeff(&best);
      if (labels[static_cast<std::size_t>(i)] != static_cast<int>(best)) {
        labels[static_cast<std::size_t>(i)] = static_cast<int>(best);
        changed = true;
      }
    }
    Eigen::MatrixXd sums = Eigen::MatrixXd::Zero(z.rows(), k);
    Eigen::VectorXd counts = Eigen::VectorXd::Zero(k);
    for (Eigen::Index i = 0; i < n; ++i) {
      sums.col(labels[static_cast<std::size_t>(i)]) += z.col(i);
      counts[labels[static_cast<std::size_t>(i)]] += 1.0;
    }
    for (int c = 0; c < k; ++c) {
      if (counts[c] > 0.0) centres.col(c) = sums.col(c) / counts[c];
    }
    if (!changed && iteration > 0) break;
  }
  return labels;
}

struct FitResult {
  std::vector<GmmComponent> components;
  double log_likelihood = -std::numeric_limits<double>::infinity();
};

FitResult FitOnce(const Eigen::MatrixXd& data, int k, const GmmFitConfig& config,
                  const Eigen::VectorXd& reg, std::mt19937_64& rng) {
  const Eigen::Index n = data.cols();
  const std::vector<int> labels = KMeans(data, k, config.kmeans_iterations, rng);

  // responsibilities from the hard k-means labels start the M-step.
  Eigen::MatrixXd resp = Eigen::MatrixXd::Zero(k, n);
  for (Eigen::Index i = 0; i < n; ++i) resp(labels[static_cast<std::size_t>(i)], i) = 1.0;

  std::vector<GmmComponent> comps(static_cast<std::size_t>(k));
  const Eigen::VectorXd global_mean = data.rowwise().mean();
  const Eigen::MatrixXd global_cov = (data.colwise() - global_mean) *
                                     (data.colwise() - global_mean).transpose() /
                                     static_cast<double>(n);

  double previous = -std::numeric_limits<double>::infinity();
  FitResult result;
  for (int iteration = 0; iteration <= config.max_iterations; ++iteration) {
    // M-step: weights, means, full covariances (+ regularisation).
    for (int c = 0; c < k; ++c) {
      GmmComponent& comp = comps[static_cast<std::size_t>(c)];
      const double nk = resp.row(c).sum();
      if (nk < 1e-8) {
        // an empty Gaussian: restart it on a random point with the data's spread.
        const auto worst = static_cast<Eigen::Index>(Uniform(rng) * static_cast<double>(n));
        comp.weight = 1.0 / static_cast<double>(n);
        comp.mean = data.col(worst);
        comp.covariance = global_cov;
        comp.covariance.diagonal() += reg;
        continue;
      }
      comp.weight = nk / static_cast<double>(n);
      comp.mean = data * resp.row(c).transpose() / nk;
      const Eigen::MatrixXd centred = data.colwise() - comp.mean;
      comp.covariance =
          (centred.array().rowwise() * resp.row(c).array()).matrix() * centred.transpose() / nk;
      comp.covariance = 0.5 * (comp.covariance + comp.covariance.transpose());
      comp.covariance.diagonal() += reg;
    }
    double weight_sum = 0.0;
    for (const GmmComponent& comp : comps) weight_sum += comp.weight;
    for (GmmComponent& comp : comps) comp.weight /= weight_sum;

    // E-step in log space (log-sum-exp), which also gives the log-likelihood.
    Eigen::MatrixXd log_p(k, n);
    for (int c = 0; c < k; ++c) {
      const GmmComponent& comp = comps[static_cast<std::size_t>(c)];
      const Factored f = Factor(comp.covariance);
      Demand(f.ok, "regularised covariance is positive definite");
      log_p.row(c) = (LogGaussian(data, comp.mean, f).array() + std::log(comp.weight)).transpose();
    }
    const Eigen::RowVectorXd max = log_p.colwise().maxCoeff();
    const Eigen::RowVectorXd log_sum =
        max.array() + (log_p.rowwise() - max).array().exp().colwise().sum().log();
    const double log_likelihood = log_sum.sum();
    resp = (log_p.rowwise() - log_sum).array().exp();

    result.components = comps;
    result.log_likelihood = log_likelihood;
    if (std::abs(log_likelihood - previous) < config.tolerance * static_cast<double>(n)) break;
    previous = log_likelihood;
  }
  return result;
}

void ValidateFit(const Eigen::MatrixXd& data, int components, const GmmFitConfig& config) {
  std::ostringstream problem;
  if (components < 1)
    problem << "a GMM needs at least 1 component, got " << components;
  else if (data.cols() < components)
    problem << "a GMM of " << components << " components needs at least as many points, got "
            << data.cols();
  else if (data.rows() < 1)
    problem << "GMM data has no dimensions";
  else if (config.max_iterations < 1 || config.kmeans_iterations < 1 || config.restarts < 1)
    problem << "GMM max_iterations, kmeans_iterations and restarts must be >= 1";
  else if (!(config.tolerance > 0.0))
    problem << "GMM tolerance must be > 0";
  else if (!(config.relative_regularization >= 0.0))
    problem << "GMM relative_regularization must be >= 0";
  else if (config.min_variance.size() != 0 && config.min_variance.size() != data.rows())
    problem << "GMM min_variance has " << config.min_variance.size() << " entries, data has "
            << data.rows() << " dimensions";
  else if (!data.allFinite())
    problem << "GMM data contains a non-finite value";
  if (!problem.str().empty()) throw std::invalid_argument(problem.str());
}

}  // namespace

Gmm::Gmm(std::vector<GmmComponent> components) : components_(std::move(components)) {
  Demand(!components_.empty(), "a GMM has at least one component");
  dimension_ = static_cast<int>(components_.front().mean.size());
  for (const GmmComponent& c : components_) {
    Demand(c.mean.size() == dimension_ && c.covariance.rows() == dimension_ &&
               c.covariance.cols() == dimension_,
           "GMM component dimensions agree");
    Demand(Factor(c.covariance).ok, "GMM covariance is positive definite");
  }
}

double Gmm::LogDensity(const Eigen::VectorXd& x) const {
  Eigen::MatrixXd column = x;
  return LogLikelihood(column);
}

double Gmm::LogLikelihood(const Eigen::MatrixXd& data) const {
  const auto k = static_cast<Eigen::Index>(components_.size());
  Eigen::MatrixXd log_p(k, data.cols());
  for (Eigen::Index c = 0; c < k; ++c) {
    const GmmComponent& comp = components_[static_cast<std::size_t>(c)];
    log_p.row(c) =
        (LogGaussian(data, comp.mean, Factor(comp.covariance)).array() + std::log(comp.weight))
            .transpose();
  }
  const Eigen::RowVectorXd max = log_p.colwise().maxCoeff();
  return (max.array() + (log_p.rowwise() - max).array().exp().colwise().sum().log()).sum();
}

double Gmm::ConditionalLogLikelihood(const Eigen::MatrixXd& data) const {
  Demand(dimension_ >= 2, "conditional likelihood needs an input and an output");
  // log p(t) of the mixture's time marginal: 1-D Gaussians with the same weights.
  const auto k = static_cast<Eigen::Index>(components_.size());
  Eigen::MatrixXd log_p(k, data.cols());
  for (Eigen::Index c = 0; c < k; ++c) {
    const GmmComponent& comp = components_[static_cast<std::size_t>(c)];
    const double var = comp.covariance(0, 0);
    log_p.row(c) = (std::log(comp.weight) - 0.5 * std::log(2.0 * std::numbers::pi * var) -
                    0.5 * (data.row(0).array() - comp.mean[0]).square() / var)
                       .matrix();
  }
  const Eigen::RowVectorXd max = log_p.colwise().maxCoeff();
  const double marginal =
      (max.array() + (log_p.rowwise() - max).array().exp().colwise().sum().log()).sum();
  return LogLikelihood(data) - marginal;
}

int Gmm::FreeParameters() const {
  const int k = static_cast<int>(components_.size());
  const int d = dimension_;
  return (k - 1) + k * d + k * d * (d + 1) / 2;
}

Gmm FitGmm(const Eigen::MatrixXd& data, int components, const GmmFitConfig& config,
           std::uint64_t seed) {
  ValidateFit(data, components, config);
  const Eigen::VectorXd reg = Regularizer(data, config);
  std::mt19937_64 rng(seed);
  FitResult best;
  for (int restart = 0; restart < config.restarts; ++restart) {
    FitResult fit = FitOnce(data, components, config, reg, rng);
    if (fit.log_likelihood > best.log_likelihood) best = std::move(fit);
  }
  return Gmm(std::move(best.components));
}

double BayesianInformationCriterion(const Gmm& gmm, const Eigen::MatrixXd& data, bool conditional) {
  const double log_likelihood =
      conditional ? gmm.ConditionalLogLikelihood(data) : gmm.LogLikelihood(data);
  return -2.0 * log_likelihood + gmm.FreeParameters() * std::log(static_cast<double>(data.cols()));
}

GmmSelection FitGmmSelectingComponents(const Eigen::MatrixXd& data, int min_components,
                                       int max_components, const GmmFitConfig& config,
                                       std::uint64_t seed, bool conditional) {
  if (min_components < 1 || max_components < min_components) {
    std::ostringstream message;
    message << "GMM component range must satisfy 1 <= min <= max, got " << min_components << " .. "
            << max_components;
    throw std::invalid_argument(message.str());
  }
  const auto d = static_cast<int>(data.rows());
  const int per_component = d + d * (d + 1) / 2;
  const int cap = std::max(1, static_cast<int>(data.cols()) / (2 * per_component));
  const int top = std::max(min_components, std::min(max_components, cap));
  GmmSelection selection;
  double best = std::numeric_limits<double>::infinity();
  for (int k = min_components; k <= top; ++k) {
    // every candidate gets its own seed derived from the caller's, so results do not depend on
    // the range tried.
    Gmm gmm = FitGmm(data, k, config, seed + 0x9E3779B97F4A7C15ULL * static_cast<std::uint64_t>(k));
    const double bic = BayesianInformationCriterion(gmm, data, conditional);
    selection.bic.push_back(bic);
    if (bic < best) {
      best = bic;
      selection.gmm = std::move(gmm);
      selection.components = k;
    }
  }
  return selection;
}

}  // namespace conchrc::perception
