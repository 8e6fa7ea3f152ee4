#include "perception/gesture_model.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <utility>

#include "perception/gmr.h"
#include "perception/invariant.h"
#include "perception/output_file.h"

namespace conchrc::perception {
namespace {

// [samples] the longest gesture window a model file may ask for: 100000 samples are about 52 min
// at the dataset's 32 Hz, far beyond any gesture (the trained windows are a few seconds).
constexpr int kMaxWindowSamples = 100000;

constexpr int kFeatureDimension = 4;  // (t, x, y, z)

using internal::Demand;

ExpectedCurve MakeCurve(const Gmm& gmm, int window, double rate) {
  std::vector<double> times(static_cast<std::size_t>(window));
  for (int k = 0; k < window; ++k) times[static_cast<std::size_t>(k)] = k / rate;
  const std::vector<GmrPoint> points = RegressCurve(gmm, times);
  ExpectedCurve curve;
  curve.mean.resize(3, window);
  for (int k = 0; k < window; ++k) {
    const GmrPoint& p = points[static_cast<std::size_t>(k)];
    curve.mean.col(k) = p.mean;
    const Eigen::Matrix3d cov = p.covariance;
    curve.covariance.push_back(cov);
    curve.inverse_covariance.push_back(cov.inverse());
  }
  return curve;
}

double MeanMahalanobis(const Eigen::Ref<const Eigen::Matrix3Xd>& x, const ExpectedCurve& curve,
                       const Eigen::Vector3d& offset) {
  const Eigen::Index window = curve.mean.cols();
  const Eigen::Index n = x.cols();
  double sum = 0.0;
  for (Eigen::Index k = 0; k < window; ++k) {
    const Eigen::Vector3d r = x.col(std::min(k, n - 1)) - offset - curve.mean.col(k);
    sum +=
        std::sqrt(std::max(0.0, r.dot(curve.inverse_covariance[static_cast<std::size_t>(k)] * r)));
  }
  return sum / static_cast<double>(window);
}

}  // namespace

GestureModel::GestureModel(std::string name, LowPassConfig filter, int window_samples, Gmm gravity,
                           Gmm body, double threshold, double watch_bias_sd_g)
    : name_(std::move(name)),
      filter_(filter),
      window_samples_(window_samples),
      gravity_gmm_(std::move(gravity)),
      body_gmm_(std::move(body)),
      threshold_(threshold),
      watch_bias_sd_g_(watch_bias_sd_g) {
  Demand(window_samples_ >= 1, "gesture model window >= 1");
  Demand(ValidWatchBiasSd(watch_bias_sd_g_), "watch bias spread 0 or within its bounds");
  Demand(
      gravity_gmm_.dimension() == kFeatureDimension && body_gmm_.dimension() == kFeatureDimension,
      "gesture GMMs are over (t, x, y, z)");
  gravity_curve_ = MakeCurve(gravity_gmm_, window_samples_, filter_.sample_rate_hz);
  body_curve_ = MakeCurve(body_gmm_, window_samples_, filter_.sample_rate_hz);
  if (watch_bias_sd_g_ > 0.0) {
    Eigen::Matrix3d information =
        Eigen::Matrix3d::Identity() / (watch_bias_sd_g_ * watch_bias_sd_g_);
    for (const Eigen::Matrix3d& inverse : gravity_curve_.inverse_covariance) information += inverse;
    bias_gain_ = information.inverse();
  }
}

double GestureModel::WindowDistance(const Eigen::Ref<const Eigen::Matrix3Xd>& gravity,
                                    const Eigen::Ref<const Eigen::Matrix3Xd>& body) const {
  Demand(gravity.cols() >= 1 && body.cols() == gravity.cols(), "window has samples");
  Eigen::Vector3d bias = Eigen::Vector3d::Zero();
  if (watch_bias_sd_g_ > 0.0) {
    const Eigen::Index n = gravity.cols();
    Eigen::Vector3d weighted = Eigen::Vector3d::Zero();
    for (Eigen::Index k = 0; k < gravity_curve_.mean.cols(); ++k) {
      weighted += gravity_curve_.inverse_covariance[static_cast<std::size_t>(k)] *
                  (gravity.col(std::min(k, n - 1)) - gravity_curve_.mean.col(k));
    }
    bias = bias_gain_ * weighted;
  }
  return 0.5 * (MeanMahalanobis(gravity, gravity_curve_, bias) +
                MeanMahalanobis(body, body_curve_, Eigen::Vector3d::Zero()));
}

double GestureModel::RawWindowDistance(const Eigen::Ref<const Eigen::Matrix3Xd>& accel_g,
                                       GravityBodySplitter* splitter, Eigen::Matrix3Xd* gravity_g,
                                       Eigen::Matrix3Xd* body_g) const {
  const Eigen::Index n = accel_g.cols();
  Demand(n >= 1 && gravity_g->cols() >= n && body_g->cols() >= n, "window buffers hold it");
  SplitGravityBodyWindow(accel_g, splitter, gravity_g, body_g);
  return WindowDistance(gravity_g->leftCols(n), body_g->leftCols(n));
}

double GestureModel::TrialDistance(const AccelTrial& trial) const {
  Demand(trial.size() >= 1, "trial has samples");
  const Eigen::Index w = std::min<Eigen::Index>(window_samples_, trial.size());
  GravityBodySplitter splitter(filter_);
  Eigen::Matrix3Xd gravity(3, w), body(3, w);
  double best = std::numeric_limits<double>::infinity();
  for (Eigen::Index start = 0; start + w <= trial.size(); ++start) {
    best = std::min(
        best, RawWindowDistance(trial.accel_g.middleCols(start, w), &splitter, &gravity, &body));
  }
  return best;
}

Eigen::MatrixXd GestureTrainingData(const std::vector<FilteredTrial>& trials, int window_samples,
                                    double sample_rate_hz, bool use_body) {
  Eigen::MatrixXd data(kFeatureDimension,
                       static_cast<Eigen::Index>(trials.size()) * window_samples);
  Eigen::Index column = 0;
  for (const FilteredTrial& trial : trials) {
    const Eigen::Matrix3Xd& x = use_body ? trial.body_g : trial.gravity_g;
    for (Eigen::Index k = 0; k < window_samples; ++k, ++column) {
      data(0, column) = static_cast<double>(k) / sample_rate_hz;
      data.block<3, 1>(1, column) = x.col(std::min(k, x.cols() - 1));
    }
  }
  return data;
}

namespace {

// The number of Gaussians that best predicts held-out trials: for K = min, min + 1, ... the
// conditional log-likelihood log p(x | t) of each fold's trials under a GMM fitted to the other
// folds, summed; the search stops after two K in a row that do not improve it. Trials, not
// samples, are held out because the samples of one trial are strongly correlated (the gravity
// part is smooth over the low-pass's ~1 s time constant): BIC, which counts every sample as
// independent, keeps adding Gaussians up to any cap on such data.
int SelectComponents(const std::vector<FilteredTrial>& trials, int window, double rate,
                     bool use_body, const GestureTrainingConfig& config,
                     const GmmFitConfig& gmm_config) {
  const std::size_t folds =
      std::min(static_cast<std::size_t>(config.selection_folds), trials.size());
  std::vector<Eigen::MatrixXd> train(folds), held_out(folds);
  for (std::size_t fold = 0; fold < folds; ++fold) {
    std::vector<FilteredTrial> in, out;
    for (std::size_t i = 0; i < trials.size(); ++i)
      (i % folds == fold ? out : in).push_back(trials[i]);
    train[fold] = GestureTrainingData(in, window, rate, use_body);
    held_out[fold] = GestureTrainingData(out, window, rate, use_body);
  }
  int best_k = config.min_components;
  double best = -std::numeric_limits<double>::infinity();
  int worse = 0;
  for (int k = config.min_components; k <= config.max_components && worse < 2; ++k) {
    double total = 0.0;
    bool feasible = true;
    for (std::size_t fold = 0; fold < folds && feasible; ++fold) {
      if (train[fold].cols() < 4 * k) {
        feasible = false;
        break;
      }
      const Gmm gmm = FitGmm(train[fold], k, gmm_config,
                             config.seed + 1000 * static_cast<std::uint64_t>(k) + fold);
      total += gmm.ConditionalLogLikelihood(held_out[fold]);
    }
    if (!feasible) break;
    if (total > best) {
      best = total;
      best_k = k;
      worse = 0;
    } else {
      ++worse;
    }
  }
  return best_k;
}

}  // namespace

GestureModel TrainGestureModel(const std::string& name, const std::vector<AccelTrial>& trials,
                               const GestureTrainingConfig& config, GestureTrainingReport* report) {
  const auto fail = [&name](const std::string& what) {
    throw std::invalid_argument("gesture '" + name + "': " + what);
  };
  if (trials.size() < 3) {
    fail("needs at least 3 training trials, got " + std::to_string(trials.size()));
  }
  if (!(config.window_quantile > 0.0 && config.window_quantile <= 1.0))
    fail("window_quantile must be in (0, 1]");
  if (config.threshold_folds < 2) fail("threshold_folds must be >= 2");
  if (config.selection_folds < 2) fail("selection_folds must be >= 2");
  if (config.min_components < 1 || config.max_components < config.min_components)
    fail("components must satisfy 1 <= min_components <= max_components");
  if (!(config.threshold_margin >= 1.0)) fail("threshold_margin must be >= 1");
  if (!(config.threshold_quantile > 0.0 && config.threshold_quantile <= 1.0))
    fail("threshold_quantile must be in (0, 1]");
  if (!(config.accel_variance_floor_g2 > 0.0)) fail("accel_variance_floor_g2 must be > 0");
  if (!ValidWatchBiasSd(config.watch_bias_sd_g)) fail("watch_bias_sd_g must be 0 or in [1e-06, 1]");

  // the same causal pipeline as the stream, trial by trial.
  std::vector<FilteredTrial> filtered;
  std::vector<Eigen::Index> lengths;
  for (const AccelTrial& trial : trials) {
    if (trial.size() < 2) fail(trial.source + ": a trial needs at least 2 samples");
    filtered.push_back(SplitGravityBody(trial, config.filter));
    lengths.push_back(trial.size());
  }
  std::sort(lengths.begin(), lengths.end());
  const auto index = static_cast<std::size_t>(
      std::ceil(config.window_quantile * static_cast<double>(lengths.size())) - 1.0);
  const int window = static_cast<int>(lengths[std::min(index, lengths.size() - 1)]);
  const double rate = config.filter.sample_rate_hz;

  GmmFitConfig gmm_config = config.gmm;
  gmm_config.min_variance =
      Eigen::Vector4d(0.0, config.accel_variance_floor_g2, config.accel_variance_floor_g2,
                      config.accel_variance_floor_g2);

  const Eigen::MatrixXd gravity_data = GestureTrainingData(filtered, window, rate, false);
  const Eigen::MatrixXd body_data = GestureTrainingData(filtered, window, rate, true);
  const int gravity_components =
      SelectComponents(filtered, window, rate, false, config, gmm_config);
  const int body_components = SelectComponents(filtered, window, rate, true, config, gmm_config);
  Gmm gravity = FitGmm(gravity_data, gravity_components, gmm_config, config.seed);
  Gmm body = FitGmm(body_data, body_components, gmm_config, config.seed + 1);

  // threshold: k-fold cross-validated distances, with the component counts chosen above.
  const std::size_t folds =
      std::min(static_cast<std::size_t>(config.threshold_folds), filtered.size());
  std::vector<double> distances(trials.size(), 0.0);
  for (std::size_t fold = 0; fold < folds; ++fold) {
    std::vector<FilteredTrial> train;
    std::vector<std::size_t> held_out;
    for (std::size_t i = 0; i < filtered.size(); ++i) {
      if (i % folds == fold)
        held_out.push_back(i);
      else
        train.push_back(filtered[i]);
    }
    const std::uint64_t seed = config.seed + 2 + 2 * fold;
    const Eigen::MatrixXd g = GestureTrainingData(train, window, rate, false);
    const Eigen::MatrixXd b = GestureTrainingData(train, window, rate, true);
    const GestureModel partial(
        name, config.filter, window, FitGmm(g, gravity_components, gmm_config, seed),
        FitGmm(b, body_components, gmm_config, seed + 1), 1.0, config.watch_bias_sd_g);
    for (const std::size_t i : held_out) distances[i] = partial.TrialDistance(trials[i]);
  }
  std::vector<double> sorted = distances;
  std::sort(sorted.begin(), sorted.end());
  const auto rank = static_cast<std::size_t>(
      std::ceil(config.threshold_quantile * static_cast<double>(sorted.size())) - 1.0);
  const double threshold = config.threshold_margin * sorted[std::min(rank, sorted.size() - 1)];
  if (report != nullptr) {
    report->gravity_components = gravity_components;
    report->body_components = body_components;
    report->cv_distances = distances;
  }
  return GestureModel(name, config.filter, window, std::move(gravity), std::move(body), threshold,
                      config.watch_bias_sd_g);
}

// ---------------------------------------------------------------------------------------------
// Model files.

namespace {

std::string FormatNumber(double value) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

void WriteGmm(std::ostream& out, const char* which, const Gmm& gmm) {
  out << "gmm " << which << ' ' << gmm.components().size() << '\n';
  for (const GmmComponent& c : gmm.components()) {
    out << "component " << FormatNumber(c.weight);
    for (Eigen::Index i = 0; i < c.mean.size(); ++i) out << ' ' << FormatNumber(c.mean[i]);
    for (Eigen::Index r = 0; r < c.covariance.rows(); ++r)
      for (Eigen::Index col = 0; col < c.covariance.cols(); ++col)
        out << ' ' << FormatNumber(c.covariance(r, col));
    out << '\n';
  }
}

// Reads the file line by line, skipping blank and comment lines, and reports errors with the
// file, the line and the key.
class ModelReader {
 public:
  explicit ModelReader(const std::filesystem::path& path) : path_(path), in_(path) {
    if (!in_) throw ModelFileError(path_.string() + ": cannot open the model file");
  }

  // The next meaningful line's tokens, or false at the end of the file.
  bool Next() {
    std::string line;
    while (std::getline(in_, line)) {
      ++line_number_;
      std::istringstream stream(line);
      tokens_.clear();
      for (std::string token; stream >> token;) tokens_.push_back(token);
      if (!tokens_.empty() && tokens_.front().front() != '#') return true;
    }
    tokens_.clear();
    return false;
  }

  [[noreturn]] void Fail(const std::string& key, const std::string& what) const {
    std::ostringstream message;
    message << path_.string() << ':' << line_number_ << ": " << key << ": " << what;
    throw ModelFileError(message.str());
  }

  // Requires the next line to be `key` followed by `values` values.
  void Expect(const std::string& key, std::size_t values) {
    if (!Next()) {
      ++line_number_;
      Fail(key, "expected '" + key + "', found the end of the file");
    }
    if (tokens_.front() != key)
      Fail(key, "expected '" + key + "', found '" + tokens_.front() + "'");
    if (tokens_.size() != values + 1)
      Fail(key, "expected " + std::to_string(values) + " value(s), found " +
                    std::to_string(tokens_.size() - 1));
  }

  double Number(const std::string& key, std::size_t i) const {
    const std::string& token = tokens_.at(i);
    std::size_t used = 0;
    double value = 0.0;
    try {
      value = std::stod(token, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != token.size() || !std::isfinite(value))
      Fail(key, "expected a finite number, found '" + token + "'");
    return value;
  }

  int Integer(const std::string& key, std::size_t i, int min) const {
    const std::string& token = tokens_.at(i);
    std::size_t used = 0;
    long value = 0;
    try {
      value = std::stol(token, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != token.size() || value < min || value > std::numeric_limits<int>::max())
      Fail(key, "expected an integer >= " + std::to_string(min) + ", found '" + token + "'");
    return static_cast<int>(value);
  }

  const std::vector<std::string>& tokens() const { return tokens_; }

 private:
  std::filesystem::path path_;
  std::ifstream in_;
  int line_number_ = 0;
  std::vector<std::string> tokens_;
};

Gmm ReadGmm(ModelReader& reader, const std::string& which) {
  reader.Expect("gmm", 2);
  if (reader.tokens()[1] != which)
    reader.Fail("gmm", "expected 'gmm " + which + "', found 'gmm " + reader.tokens()[1] + "'");
  const int count = reader.Integer("gmm", 2, 1);
  constexpr int d = kFeatureDimension;
  std::vector<GmmComponent> components;
  double total = 0.0;
  for (int c = 0; c < count; ++c) {
    reader.Expect("component", 1 + d + d * d);
    GmmComponent comp;
    comp.weight = reader.Number("component", 1);
    if (!(comp.weight > 0.0)) reader.Fail("component", "expected a weight > 0");
    comp.mean.resize(d);
    comp.covariance.resize(d, d);
    for (int i = 0; i < d; ++i) comp.mean[i] = reader.Number("component", 2 + i);
    for (int r = 0; r < d; ++r)
      for (int col = 0; col < d; ++col)
        comp.covariance(r, col) =
            reader.Number("component", static_cast<std::size_t>(2 + d + r * d + col));
    const double scale = comp.covariance.cwiseAbs().maxCoeff();
    if ((comp.covariance - comp.covariance.transpose()).cwiseAbs().maxCoeff() > 1e-9 * scale)
      reader.Fail("component", "expected a symmetric covariance");
    const Eigen::LLT<Eigen::MatrixXd> llt(comp.covariance);
    if (llt.info() != Eigen::Success ||
        !(llt.matrixL().toDenseMatrix().diagonal().minCoeff() > 0.0))
      reader.Fail("component", "expected a positive definite covariance");
    total += comp.weight;
    components.push_back(std::move(comp));
  }
  if (std::abs(total - 1.0) > 1e-6)
    reader.Fail("component", "expected the weights of 'gmm " + which +
                                 "' to sum to 1, they sum to " + FormatNumber(total));
  return Gmm(std::move(components));
}

}  // namespace

void SaveGestureModels(const std::filesystem::path& path, const std::vector<GestureModel>& models) {
  std::ostringstream out;
  out << "# conchrc HAR gesture models: two GMMs over (t [s], x, y, z [g]) per gesture\n";
  out << "conchrc_har_models 2\n";
  for (const GestureModel& m : models) {
    out << "model " << m.name() << '\n'
        << "sample_rate_hz " << FormatNumber(m.filter().sample_rate_hz) << '\n'
        << "filter_order " << m.filter().order << '\n'
        << "filter_ripple_db " << FormatNumber(m.filter().ripple_db) << '\n'
        << "filter_cutoff_hz " << FormatNumber(m.filter().cutoff_hz) << '\n'
        << "window_samples " << m.window_samples() << '\n'
        << "threshold " << FormatNumber(m.threshold()) << '\n'
        << "watch_bias_sd_g " << FormatNumber(m.watch_bias_sd_g()) << '\n';
    WriteGmm(out, "gravity", m.gravity_gmm());
    WriteGmm(out, "body", m.body_gmm());
    out << "end_model\n";
  }
  // all or nothing, every write checked; never renamed over a device or folder (issue 20: as
  // root `--out /dev/full` turned the device into a regular file)
  try {
    WriteFileAtomically(path, out.str());
  } catch (const OutputFileError& error) {
    throw ModelFileError(path.string() + ": cannot write the model file: " + error.what());
  }
}

std::vector<GestureModel> LoadGestureModels(const std::filesystem::path& path) {
  ModelReader reader(path);
  reader.Expect("conchrc_har_models", 1);
  const int version = reader.Integer("conchrc_har_models", 1, 1);
  if (version != 1 && version != 2)
    reader.Fail("conchrc_har_models", "expected format version 1 or 2");
  std::vector<GestureModel> models;
  std::set<std::string> names;
  while (reader.Next()) {
    if (reader.tokens().front() != "model")
      reader.Fail("model", "expected 'model <name>', found '" + reader.tokens().front() + "'");
    if (reader.tokens().size() != 2) reader.Fail("model", "expected exactly one name");
    const std::string name = reader.tokens()[1];
    if (!names.insert(name).second) reader.Fail("model", "duplicate model name '" + name + "'");
    LowPassConfig filter;
    reader.Expect("sample_rate_hz", 1);
    filter.sample_rate_hz = reader.Number("sample_rate_hz", 1);
    reader.Expect("filter_order", 1);
    filter.order = reader.Integer("filter_order", 1, 1);
    reader.Expect("filter_ripple_db", 1);
    filter.ripple_db = reader.Number("filter_ripple_db", 1);
    reader.Expect("filter_cutoff_hz", 1);
    filter.cutoff_hz = reader.Number("filter_cutoff_hz", 1);
    try {
      (void)DesignChebyshev1LowPass(filter);
    } catch (const std::invalid_argument& error) {
      reader.Fail("filter_cutoff_hz", error.what());
    }
    reader.Expect("window_samples", 1);
    const int window = reader.Integer("window_samples", 1, 1);
    // the model's curves hold window x dims values: 2e9 samples asked for 15 GB (issue 20)
    if (window > kMaxWindowSamples) {
      reader.Fail("window_samples", "expected at most " + std::to_string(kMaxWindowSamples) +
                                        ", found " + std::to_string(window));
    }
    reader.Expect("threshold", 1);
    const double threshold = reader.Number("threshold", 1);
    if (!(threshold > 0.0)) reader.Fail("threshold", "expected a threshold > 0");
    double watch_bias_sd_g = 0.0;  // format 1: no bias factored out
    if (version >= 2) {
      reader.Expect("watch_bias_sd_g", 1);
      watch_bias_sd_g = reader.Number("watch_bias_sd_g", 1);
      if (!ValidWatchBiasSd(watch_bias_sd_g))
        reader.Fail("watch_bias_sd_g", "expected a spread of 0 or 1e-06 .. 1 g");
    }
    Gmm gravity = ReadGmm(reader, "gravity");
    Gmm body = ReadGmm(reader, "body");
    reader.Expect("end_model", 0);
    models.emplace_back(name, filter, window, std::move(gravity), std::move(body), threshold,
                        watch_bias_sd_g);
  }
  return models;
}

}  // namespace conchrc::perception
