// Gaussian Mixture Regression: the GMM of a joint (input, output) density conditioned on the
// input. With time as input (dimension 0) and the gravity or body acceleration as output
// (dimensions 1 .. d-1), it gives the expected curve of a gesture and its covariance at every time
// step (Calinon; Bruno et al.).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "perception/gmm.h"

namespace conchrc::perception {

struct GmrPoint {
  Eigen::VectorXd mean;        // E[x | t], d - 1
  Eigen::MatrixXd covariance;  // Cov[x | t], (d - 1) x (d - 1)
};

// Conditions gmm (dimension d >= 2; input is dimension 0) on input value t:
//   h_k(t) = w_k N(t; mu_t,k, s_tt,k) / sum_j w_j N(t; mu_t,j, s_tt,j)
//   mu_k(t) = mu_x,k + S_xt,k (t - mu_t,k) / s_tt,k,  S_k = S_xx,k - S_xt,k S_tx,k / s_tt,k
//   mean = sum h_k mu_k(t),  covariance = sum h_k (S_k + mu_k mu_k^T) - mean mean^T
// (the law of total covariance: the spread between Gaussians counts, not only within them).
GmrPoint Regress(const Gmm& gmm, double t);

// Regress at every value of `inputs`.
std::vector<GmrPoint> RegressCurve(const Gmm& gmm, const std::vector<double>& inputs);

}  // namespace conchrc::perception
