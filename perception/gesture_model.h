// One gesture's model for Human Activity Recognition (Bruno, Mastrogiovanni, Sgorbissa et al.):
// two GMMs, over (time, gravity xyz) and (time, body xyz), trained from the gesture's trials;
// Gaussian Mixture Regression gives the expected gravity and body curves with their covariance at
// every time step of the model's window; a window of a signal is compared with the model by the
// mean Mahalanobis distance to the expected curves; the model accepts a window whose distance is
// under its threshold, which is set from its own training trials.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "perception/gmm.h"
#include "perception/imu_trial.h"
#include "perception/signal_filter.h"

namespace conchrc::perception {

// Training settings. Defaults, and valid values:
// - filter: the gravity/body split (see LowPassConfig); its sample rate must be the trials'.
// - min_components .. max_components (1 <= min <= max), selection_folds (>= 2): the number of
//   Gaussians of each GMM is chosen from the data, by cross-validation over the trials (the K
//   whose GMM best predicts held-out trials; see TrainGestureModel). max is only a safety cap.
// - window_quantile (0 .. 1]: the model's window length is this quantile of the training trials'
//   lengths (1: the longest). Shorter trials are padded with their last sample (the arm holds
//   still after a gesture), longer ones truncated: time runs from the trial's start, at the
//   gesture's natural speed, exactly as a sliding window sees it in a stream. The longest, so
//   that every trial's return stroke and the stillness after it are inside the window: with the
//   median, half the trials' returns are cut and the model cannot tell a gesture from the arm
//   moving one way and staying there (lowering the arm from the ready pose and keeping it down
//   passed for put_down on the live twin stream).
// - accel_variance_floor_g2 (> 0): added to the acceleration covariances (g^2), the noise a
//   model must tolerate even when its training trials agree exactly; 1e-4 is 0.01 g rms, below
//   the dataset format's quantisation step (0.048 g).
// - threshold_folds (>= 2): the threshold comes from a k-fold cross-validation over the training
//   trials (each trial's distance to a model trained without it), so that it reflects unseen
//   performances, not the ones the model was fitted to. Capped at the number of trials.
// - threshold_quantile (0 .. 1], threshold_margin (>= 1): threshold = margin * this quantile of
//   the cross-validated distances (1: the largest). Below 1 a few atypical training trials do
//   not widen the threshold for everything else (unrelated motion then passes too); the price is
//   that performances as atypical as those are rejected (the operator repeats the gesture).
//   0.9: on twin trials the largest cross-validated distance was 1.6 .. 2x the 0.9 quantile, and
//   with it a still arm in the gesture's ready pose passed for pick_up on the live stream.
// - watch_bias_sd_g (0, or 1e-6 .. 1): the prior spread of a watch's constant accelerometer bias
// per axis
//   (g), which the model's distance then factors out (GestureModel::WindowDistance); 0, the
//   default, factors nothing out. Every watch has its own bias, unknown to the model:
//   smartwatch MEMS accelerometers specify a zero-g offset of about +-40 mg (e.g. Bosch
//   BMI160, ST LSM6DS3), hence 0.04 for the scenario's models (models/har/README.md). The
//   value itself hardly matters (0.03 and 0.06 gave thresholds 1.729 and 1.732 on the twin's
//   trials). It pays where the training trials are many and start from one pose (60 per
//   gesture from the twin's ready pose: a bias of 0.03-0.06 g on one axis had put a third of a
//   session's gestures over their thresholds); on few trials, or trials whose start pose varies
//   by tens of degrees, the offset it allows absorbs real differences (8 twin trials per gesture:
//   idling at the ready pose passed for pick_up; synthetic trials: 34 instead of 37 of 40
//   put_down recognised), so it is not the default.
// - seed: every random choice (k-means seeding) derives from it.
struct GestureTrainingConfig {
  LowPassConfig filter;
  GmmFitConfig gmm;
  int min_components = 1;
  int max_components = 20;
  int selection_folds = 3;
  double window_quantile = 1.0;
  double accel_variance_floor_g2 = 1e-4;
  int threshold_folds = 5;
  double threshold_quantile = 0.9;
  double threshold_margin = 1.1;
  double watch_bias_sd_g = 0.0;
  std::uint64_t seed = 1;
};

// The GMR expectation of a model at each time step k = 0 .. W-1 (t = k / sample rate).
struct ExpectedCurve {
  Eigen::Matrix3Xd mean;                            // 3 x W, g
  std::vector<Eigen::Matrix3d> covariance;          // W, g^2
  std::vector<Eigen::Matrix3d> inverse_covariance;  // W, for the Mahalanobis distance
};

// The bias spreads a model accepts besides 0: below the minimum its square underflows towards 0
// and the bias estimate's gain is no longer finite; a bias of more than 1 g is no watch's.
inline constexpr double kMinWatchBiasSdG = 1e-6;
inline constexpr double kMaxWatchBiasSdG = 1.0;

// Whether `sd` is a valid watch bias spread: 0 (nothing factored out) or within the bounds.
inline bool ValidWatchBiasSd(double sd) {
  return sd == 0.0 || (sd >= kMinWatchBiasSdG && sd <= kMaxWatchBiasSdG);
}

class GestureModel {
 public:
  // Aborts on broken invariants (GMMs not of dimension 4, window < 1, a bias spread that is not 0
  // or in [kMinWatchBiasSdG, kMaxWatchBiasSdG]); callers validate input.
  GestureModel(std::string name, LowPassConfig filter, int window_samples, Gmm gravity, Gmm body,
               double threshold, double watch_bias_sd_g = 0.0);

  [[nodiscard]] const std::string& name() const { return name_; }
  [[nodiscard]] const LowPassConfig& filter() const { return filter_; }
  [[nodiscard]] double sample_rate_hz() const { return filter_.sample_rate_hz; }
  [[nodiscard]] int window_samples() const { return window_samples_; }
  [[nodiscard]] const Gmm& gravity_gmm() const { return gravity_gmm_; }
  [[nodiscard]] const Gmm& body_gmm() const { return body_gmm_; }
  [[nodiscard]] double threshold() const { return threshold_; }
  [[nodiscard]] double watch_bias_sd_g() const { return watch_bias_sd_g_; }
  void set_threshold(double threshold) { threshold_ = threshold; }
  [[nodiscard]] const ExpectedCurve& gravity_curve() const { return gravity_curve_; }
  [[nodiscard]] const ExpectedCurve& body_curve() const { return body_curve_; }

  // Mean Mahalanobis distance of a window to the expected curves:
  //   D = ( mean_k |g_k - o - mu_g(k)|_{Sg(k)} + mean_k |b_k - mu_b(k)|_{Sb(k)} ) / 2,
  // where o is the watch's constant bias as the window shows it: the most probable offset of the
  // gravity curve under a normal prior of spread watch_bias_sd_g per axis,
  //   o = (sum_k Sg(k)^-1 + I / sd^2)^-1 sum_k Sg(k)^-1 (g_k - mu_g(k)),
  // (o = 0 when the spread is 0). The body part is high-passed: a constant bias is not in it.
  // gravity and body are 3 x n filtered samples starting at the window's first sample; if n <
  // window_samples the last column stands for the missing ones. Precondition: n >= 1.
  [[nodiscard]] double WindowDistance(const Eigen::Ref<const Eigen::Matrix3Xd>& gravity,
                                      const Eigen::Ref<const Eigen::Matrix3Xd>& body) const;

  // The distance of a window of raw samples (3 x n, g, n >= 1): filtered from its first sample
  // (SplitGravityBodyWindow, with the caller's splitter and buffers of >= n columns, so a stream
  // allocates nothing), then WindowDistance. The splitter must use this model's filter.
  [[nodiscard]] double RawWindowDistance(const Eigen::Ref<const Eigen::Matrix3Xd>& accel_g,
                                         GravityBodySplitter* splitter, Eigen::Matrix3Xd* gravity_g,
                                         Eigen::Matrix3Xd* body_g) const;

  // The smallest raw window distance over every window of a trial (each window filtered from its
  // own first sample; one shorter window if the trial is shorter than the model's). The trial's
  // rate must be the model's (callers check). Precondition: trial.size() >= 1.
  [[nodiscard]] double TrialDistance(const AccelTrial& trial) const;

 private:
  std::string name_;
  LowPassConfig filter_;
  int window_samples_ = 0;
  Gmm gravity_gmm_;
  Gmm body_gmm_;
  double threshold_ = 0.0;
  ExpectedCurve gravity_curve_;
  ExpectedCurve body_curve_;
  double watch_bias_sd_g_ = 0.0;
  // (sum_k Sg(k)^-1 + I / sd^2)^-1, the bias estimate's gain; zero when the spread is 0
  Eigen::Matrix3d bias_gain_ = Eigen::Matrix3d::Zero();
};

// Trains one gesture's model from its trials: filter each trial; window W from the lengths; for
// gravity and body, the number of Gaussians K maximising the held-out trials' conditional
// log-likelihood log p(x | t) (selection_folds folds over trials; BIC is not used because a
// trial's samples are not independent); EM fits with K on all trials; the threshold from
// threshold_folds cross-validation.
// Trains one gesture's model from its trials (at least 3, each at least 2 samples, all at the
// filter's sample rate). Throws std::invalid_argument naming the gesture and the problem.
// What training chose, for reports: the component counts and every training trial's
// cross-validated distance (in trial order), from which the threshold was taken.
struct GestureTrainingReport {
  int gravity_components = 0;
  int body_components = 0;
  std::vector<double> cv_distances;
};
GestureModel TrainGestureModel(const std::string& name, const std::vector<AccelTrial>& trials,
                               const GestureTrainingConfig& config = {},
                               GestureTrainingReport* report = nullptr);

// The filtered training data of a GMM: 4 x (trials * W) columns (t, x, y, z), t = k / rate, x
// from gravity (use_body false) or body; trials shorter than W padded with their last sample.
Eigen::MatrixXd GestureTrainingData(const std::vector<FilteredTrial>& trials, int window_samples,
                                    double sample_rate_hz, bool use_body);

// A model file that cannot be read or is invalid; the message names file, line and key.
class ModelFileError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// Model file format (text, one key and its values per line, '#' starts a comment line):
//   conchrc_har_models 2             (1 is read too)
//   model <name>                      (then, in this order:)
//   sample_rate_hz <Hz>
//   filter_order <n>
//   filter_ripple_db <dB>
//   filter_cutoff_hz <Hz>
//   window_samples <W>
//   threshold <mean Mahalanobis distance>
//   watch_bias_sd_g <g>               (0, or 1e-6 .. 1; format 2 only, format 1 models have 0)
//   gmm gravity <K>                   (then K lines:)
//   component <weight> <mean: 4 numbers> <covariance: 16 numbers, row-major>
//   gmm body <K>                      (then K component lines)
//   end_model
// Any number of models; names unique. Loading checks every value (finite numbers, positive
// weights summing to 1, symmetric positive definite covariances, a valid filter, W >= 1,
// threshold > 0, bias spread >= 0) and throws ModelFileError "file:line: key: expected ...". Saving
// writes a temporary file then renames it, so a failed save leaves no half-written file.
void SaveGestureModels(const std::filesystem::path& path, const std::vector<GestureModel>& models);
std::vector<GestureModel> LoadGestureModels(const std::filesystem::path& path);

}  // namespace conchrc::perception
