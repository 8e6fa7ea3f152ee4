// Perception benchmarks (Google Benchmark): conchrc_perception_bench.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>

#include "perception/defect_inspector.h"
#include "perception/gesture_classifier.h"
#include "perception/gesture_model.h"
#include "tests/include/cylinder_view.h"
#include "tests/perception/har_synthetic_wrist.h"

namespace {

// ---------------------------------------------------------------------------------------------
// Human activity recognition (wrist accelerometer, GMM/GMR), on the synthetic right-wrist
// generator of the tests: 20 training trials per gesture at 32 Hz.

namespace p = conchrc::perception;
using p::testing::WristMotion;

std::vector<p::AccelTrial> HarTrials(WristMotion motion, int count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<p::AccelTrial> trials;
  for (int i = 0; i < count; ++i) trials.push_back(p::testing::MakeWristTrial(motion, rng));
  return trials;
}

const std::vector<p::GestureModel>& HarModels() {
  static const std::vector<p::GestureModel> models = {
      p::TrainGestureModel("pick_up", HarTrials(WristMotion::kPickUp, 20, 1)),
      p::TrainGestureModel("put_down", HarTrials(WristMotion::kPutDown, 20, 2))};
  return models;
}

// Training one gesture's model: filtering, the cross-validated choice of the number of
// Gaussians, EM fits, the cross-validated threshold.
void BM_HarTrainGesture(benchmark::State& state) {
  const std::vector<p::AccelTrial> trials =
      HarTrials(WristMotion::kPickUp, static_cast<int>(state.range(0)), 3);
  for (auto _ : state) {
    benchmark::DoNotOptimize(p::TrainGestureModel("pick_up", trials));
  }
  state.SetLabel(std::to_string(state.range(0)) + " trials");
}
BENCHMARK(BM_HarTrainGesture)->Arg(20)->Unit(benchmark::kMillisecond);

// One window's mean Mahalanobis distance to one model (gravity and body curves).
void BM_HarWindowDistance(benchmark::State& state) {
  const p::GestureModel& model = HarModels().front();
  std::mt19937_64 rng(4);
  const p::FilteredTrial trial =
      p::SplitGravityBody(p::testing::MakeWristTrial(WristMotion::kPickUp, rng));
  for (auto _ : state) {
    benchmark::DoNotOptimize(model.WindowDistance(trial.gravity_g, trial.body_g));
  }
  state.SetLabel("W = " + std::to_string(model.window_samples()) + " samples");
}
BENCHMARK(BM_HarWindowDistance);

// One window of raw samples classified as the stream does it: filtered from its first sample
// (median 3, gravity low-pass, body), then the distance to one model.
void BM_HarRawWindowDistance(benchmark::State& state) {
  const p::GestureModel& model = HarModels().front();
  std::mt19937_64 rng(4);
  const p::AccelTrial trial = p::testing::MakeWristTrial(WristMotion::kPickUp, rng);
  // a full window: the trial, then its last sample held (the arm still)
  const Eigen::Index w = model.window_samples();
  Eigen::Matrix3Xd window(3, w);
  for (Eigen::Index k = 0; k < w; ++k)
    window.col(k) = trial.accel_g.col(std::min<Eigen::Index>(k, trial.size() - 1));
  p::GravityBodySplitter splitter(model.filter());
  Eigen::Matrix3Xd gravity(3, w), body(3, w);
  for (auto _ : state) {
    benchmark::DoNotOptimize(model.RawWindowDistance(window, &splitter, &gravity, &body));
  }
  state.SetLabel("W = " + std::to_string(w) + " samples");
}
BENCHMARK(BM_HarRawWindowDistance);

// The streaming classifier's cost per sample pushed: filtering plus one window per model (2
// models), the latency the twin or the bridge pays per watch sample.
void BM_HarStreamPushSample(benchmark::State& state) {
  p::StreamingGestureClassifier classifier(HarModels());
  std::mt19937_64 rng(5);
  const p::AccelTrial stream = p::testing::MakeWristTrial(WristMotion::kIdle, rng);
  Eigen::Index k = 0;
  double t = 0.0;
  for (auto _ : state) {
    p::ImuSample sample;
    sample.time_s = t;
    sample.accel_g = stream.accel_g.col(k);
    benchmark::DoNotOptimize(classifier.Push(sample));
    k = (k + 1) % stream.size();
    t += 1.0 / 32.0;
  }
  state.SetLabel("2 models");
}
BENCHMARK(BM_HarStreamPushSample);

// ---------------------------------------------------------------------------------------------
// Product defect detection, on 640x480 views of a tagged or plain wooden cylinder ray-cast by the
// tests' helper (tests/include/cylinder_view.h). The bench builds its own simple textures (the
// twin's generators are not linked here): flat wood tone with vertical grain bands, QR codes from
// cv::QRCodeEncoder with a 4-module white quiet zone, 4 tags around the circumference.

namespace inspect {

constexpr double kPi = 3.14159265358979323846;

cv::Mat BenchWood(int width, int height) {
  cv::Mat wood(height, width, CV_8UC3);
  for (int c = 0; c < width; ++c) {
    const double band = 0.5 + 0.5 * std::sin(2.0 * kPi * 18.0 * c / width);
    const double shade = 1.0 - 0.1 * band * band * band * band;
    wood.col(c).setTo(cv::Scalar(100 * shade, 150 * shade, 205 * shade));
  }
  return wood;
}

// Unwrapped texture of a 3 cm x 10 cm cylinder at 5400 px/m with 4 tags (the layout of
// twin/tag_texture.h before 2026-12-14; a fixed input keeps the benchmark comparable).
cv::Mat BenchTagTexture(const std::string& payload) {
  cv::Mat wood = BenchWood(1018, 540);
  cv::Mat code;
  cv::QRCodeEncoder::create()->encode(payload, code);  // 2-module border included
  const int module_px = 6;
  cv::Mat tag;
  cv::resize(code, tag, cv::Size(), module_px, module_px, cv::INTER_NEAREST);
  cv::copyMakeBorder(tag, tag, 2 * module_px, 2 * module_px, 2 * module_px, 2 * module_px,
                     cv::BORDER_CONSTANT, cv::Scalar(255));
  cv::cvtColor(tag, tag, cv::COLOR_GRAY2BGR);
  for (int k = 0; k < 4; ++k) {
    const int left = k * wood.cols / 4 + (wood.cols / 4 - tag.cols) / 2;
    tag.copyTo(wood(cv::Rect(left, (wood.rows - tag.rows) / 2, tag.cols, tag.rows)));
  }
  return wood;
}

cv::Mat TagView(double off_axis_rad) {
  static const cv::Mat texture = BenchTagTexture("NON_FAULTY");
  conchrc::testing::CylinderViewParams view;  // 640x480, focal 700 px, 0.25 m
  // tag 0 is centred at a quarter share: turn it to the front, then off by the given angle
  view.spin_rad = -kPi / 4.0 + off_axis_rad;
  return conchrc::testing::RenderCylinderView(texture, view);
}

}  // namespace inspect

// zbar alone on one 640x480 view with a tag facing the camera.
void BM_InspectionQrDecodeView(benchmark::State& state) {
  const cv::Mat view = inspect::TagView(0.0);
  p::QrDecoder decoder;
  if (decoder.Decode(view).size() != 1) state.SkipWithError("the bench view does not decode");
  for (auto _ : state) benchmark::DoNotOptimize(decoder.Decode(view));
  state.SetLabel("640x480, tag facing");
}
BENCHMARK(BM_InspectionQrDecodeView)->Unit(benchmark::kMillisecond);

// The inspector's per-view cost in tag mode: facing tag (zbar once); tag 25 degrees off axis
// (zbar fails, wood segmentation, unwrapping at 2x, zbar again); no tag at all (both paths).
void BM_InspectionTagModeView(benchmark::State& state) {
  const int which = static_cast<int>(state.range(0));
  const cv::Mat view = which == 0   ? inspect::TagView(0.0)
                       : which == 1 ? inspect::TagView(25.0 * inspect::kPi / 180.0)
                                    : conchrc::testing::RenderCylinderView(
                                          inspect::BenchWood(1018, 540), {});
  p::DefectInspector inspector;
  const bool reads = !inspector.AddView(view, 0).labels.empty();
  if (reads != (which < 2)) state.SkipWithError("unexpected read result on the bench view");
  for (auto _ : state) {
    inspector.Reset();
    benchmark::DoNotOptimize(inspector.AddView(view, 0));
  }
  state.SetLabel(which == 0 ? "640x480, tag facing" : which == 1 ? "640x480, tag 25 deg off"
                                                                 : "640x480, no tag");
}
BENCHMARK(BM_InspectionTagModeView)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

// The visual defect classifier on one 640x480 view (segmentation, unwrapping, separable
// background, anomaly blobs).
void BM_InspectionVisualClassifyView(benchmark::State& state) {
  const cv::Mat view = conchrc::testing::RenderCylinderView(inspect::BenchWood(512, 272), {});
  p::VisualDefectClassifier classifier;
  if (!classifier.Analyse(view).object_found) state.SkipWithError("object not found");
  for (auto _ : state) benchmark::DoNotOptimize(classifier.Analyse(view));
  state.SetLabel("640x480");
}
BENCHMARK(BM_InspectionVisualClassifyView)->Unit(benchmark::kMillisecond);

}  // namespace
