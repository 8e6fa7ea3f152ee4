#include "app/scenario/inspection_station.h"

#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "app/report/event_log.h"
#include "app/scenario/object_mask.h"
#include "control/knowledge.h"
#include "perception/output_file.h"
#include "twin/tag_texture.h"

namespace conchrc::app {
using report::Round6;
namespace {

void WritePng(const std::filesystem::path& path, const cv::Mat& image) {
  const std::vector<unsigned char> png = twin::EncodePng(image);
  perception::WriteFileAtomically(
      path, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()),
      /*create_folders=*/true);
}

}  // namespace

InspectionStation::InspectionStation(const twin::Cell& cell, CameraSource& camera,
                                     const ScenarioConfig& config, std::mt19937_64& faults,
                                     EventFn event)
    : cell_(cell), camera_(camera), config_(config), faults_(faults), event_(std::move(event)) {
  const twin::CellConfig& cell_config = cell.config();
  visual_ = cell_config.objects.surface == twin::ObjectSurface::kVisual;
  presenting_depth_ = control::kPresentingDistance;
  perception::DefectInspectorConfig inspection;
  // tagged objects are read by their QR tags, visual ones classified from their surface
  inspection.mode =
      visual_ ? perception::InspectionMode::kVisual : perception::InspectionMode::kTag;
  inspection.max_views = config.views;
  inspection.min_confidence = config.min_confidence;
  // the cylinder's proportions tell how far its axis is turned from the image plane (unwrap)
  inspection.visual.object_aspect = cell_config.objects.height / (2.0 * cell_config.objects.radius);
  inspector_ = std::make_unique<perception::DefectInspector>(inspection);
  readings_.assign(cell.objects().size(), std::nullopt);
}

InspectionStation::~InspectionStation() = default;

void InspectionStation::Begin(int object) {
  inspector_->Reset();
  inspecting_ = object;
}

// Runs inside the control tick (the execution manager's view callback).
std::optional<bool> InspectionStation::TakeView(int view) {
  if (inspecting_ < 0) return true;
  if (!camera_.Ready()) return std::nullopt;
  const twin::Frame frame =
      camera_.View(config_.inspection_camera, config_.view_width, config_.view_height);
  if (frame.bgr.empty()) return false;  // no image: the next view
  ++views_rendered_;
  const cv::Mat mask = PresentedObjectMask(frame, presenting_depth_, !visual_);
  if (!config_.save_views.empty()) {
    const std::string name = "seed-" + std::to_string(cell_.config().objects.seed) + "_object_" +
                             std::to_string(inspecting_) + "_view_" + std::to_string(view);
    WritePng(std::filesystem::path(config_.save_views) / (name + ".png"), frame.bgr);
    WritePng(std::filesystem::path(config_.save_views) / (name + "_mask.png"), mask);
  }
  inspector_->AddView(frame.bgr, view, mask);
  return inspector_->Done();
}

void InspectionStation::Finish(int object) {
  if (object < 0) return;
  perception::InspectionResult result = inspector_->Result();
  perception::InspectionLabel label = result.label;
  const std::string truth =
      perception::Payload(cell_.objects()[static_cast<std::size_t>(object)].label);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  if (uniform(faults_) < config_.misclassification) {
    // An injected wrong answer: the next label in faulty -> non_faulty -> na -> faulty.
    label = label == perception::InspectionLabel::kFaulty ? perception::InspectionLabel::kNonFaulty
            : label == perception::InspectionLabel::kNonFaulty
                ? perception::InspectionLabel::kNa
                : perception::InspectionLabel::kFaulty;
    event_("fault", {{"kind", "misclassified"}, {"agent", "perception"}, {"object", object}});
  }
  nlohmann::json views = nlohmann::json::array();
  for (const int v : result.views_used) views.push_back(v);
  event_("perception", {{"object", object},
                        {"result", perception::ToString(label)},
                        {"confidence", Round6(result.confidence)},
                        {"views", views},
                        {"views_taken", result.views_seen},
                        {"truth", truth}});
  readings_[static_cast<std::size_t>(object)] = label;
  inspecting_ = -1;
}

}  // namespace conchrc::app
