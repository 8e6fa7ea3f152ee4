#include "perception/defect_inspector.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <utility>

#include "perception/cylinder_unwrap.h"

namespace conchrc::perception {
namespace {

std::string Format(const char* format, double a, double b = 0.0) {
  char buffer[160];
  std::snprintf(buffer, sizeof(buffer), format, a, b);
  return buffer;
}

// The object's bounding box in `mask` grown by a margin (the quiet zone of a tag at the
// silhouette's edge lies on the object's wood and the background around it), as a view of
// `image`; the whole image without a mask or object.
cv::Mat ObjectCrop(const cv::Mat& image, const cv::Mat& mask) {
  if (mask.empty()) return image;
  const cv::Rect box = cv::boundingRect(mask);
  if (box.area() == 0) return image;
  constexpr int kMargin = 16;  // pixels: more than a module of the smallest tag zbar reads here
  const cv::Rect grown(box.x - kMargin, box.y - kMargin, box.width + 2 * kMargin,
                       box.height + 2 * kMargin);
  return image(grown & cv::Rect(0, 0, image.cols, image.rows));
}

}  // namespace

DefectInspector::DefectInspector(DefectInspectorConfig config)
    : config_(config), classifier_(config.visual) {
  const auto require = [](bool ok, const std::string& what) {
    if (!ok) throw std::invalid_argument("DefectInspectorConfig: " + what);
  };
  require(config_.max_views >= 1, "max_views must be >= 1");
  require(config_.min_confidence >= 0.0 && config_.min_confidence <= 1.0,
          "min_confidence must be in [0, 1]");
  require(config_.read_reliability > 0.0 && config_.read_reliability < 1.0,
          "read_reliability must be in (0, 1)");
  require(config_.agreeing_views_to_stop >= 1, "agreeing_views_to_stop must be >= 1");
  require(config_.min_views_visual >= 1, "min_views_visual must be >= 1");
  require(config_.stop_defect_probability > 0.0 && config_.stop_defect_probability <= 1.0,
          "stop_defect_probability must be in (0, 1]");
}

const InspectionView& DefectInspector::AddView(const cv::Mat& image, int view_index,
                                               const cv::Mat& object_mask) {
  if (!object_mask.empty() && (object_mask.size() != image.size() || object_mask.type() != CV_8U)) {
    throw std::invalid_argument(
        "DefectInspector::AddView: object_mask must be 8-bit and the image's size");
  }
  InspectionView view;
  view.view_index = view_index;
  if (config_.mode == InspectionMode::kTag) {
    DecodeTags(image, object_mask, &view);
    for (const QrSymbol& symbol : view.symbols) {
      const auto label = LabelFromPayload(symbol.payload);
      if (label && std::find(view.labels.begin(), view.labels.end(), *label) == view.labels.end()) {
        view.labels.push_back(*label);
      }
    }
  } else {
    view.visual = classifier_.Analyse(image, object_mask);
  }
  views_.push_back(std::move(view));
  return views_.back();
}

void DefectInspector::DecodeTags(const cv::Mat& image, const cv::Mat& object_mask,
                                 InspectionView* view) {
  // the first attempt that reads a label wins; a foreign QR code does not end the search
  const auto attempt = [&](const cv::Mat& input, const std::string& method) {
    ++view->attempts;
    std::vector<QrSymbol> symbols = decoder_.Decode(input);
    const bool labelled = std::any_of(symbols.begin(), symbols.end(), [](const QrSymbol& s) {
      return LabelFromPayload(s.payload).has_value();
    });
    if (symbols.empty() || (!labelled && !view->symbols.empty())) return false;
    view->symbols = std::move(symbols);
    view->method = method;
    return labelled;
  };
  // `window_of`: the image whose size sets the threshold's window (the whole view for a crop)
  const auto binarised = [](const cv::Mat& input, const cv::Mat& window_of) {
    cv::Mat grey, out;
    if (input.channels() == 3) {
      cv::cvtColor(input, grey, cv::COLOR_BGR2GRAY);
    } else {
      grey = input;
    }
    // a window of a few modules; the constant keeps flat wood from turning into noise
    const int block = 2 * (std::max(window_of.cols, window_of.rows) / 40) + 1;
    cv::adaptiveThreshold(grey, out, 255, cv::ADAPTIVE_THRESH_MEAN_C, cv::THRESH_BINARY,
                          std::max(block, 15), 6);
    return out;
  };
  // zbar's time grows with the pixels it scans, and a tag lies on the object: with a mask the
  // whole-view attempts scan the object's bounding box and a margin, not the background
  const cv::Mat object_view = ObjectCrop(image, object_mask);
  if (attempt(object_view, "image")) return;
  if (!config_.unwrap_cylinder || image.type() != CV_8UC3) {
    if (config_.binarise) attempt(binarised(object_view, image), "image binarised");
    return;
  }
  const auto silhouette = FitCylinderSilhouette(
      object_mask.empty() ? SegmentWoodObject(image, config_.wood) : cv::Mat(object_mask != 0));
  if (!silhouette || silhouette->radius_px < 8.0) {
    if (config_.binarise) attempt(binarised(object_view, image), "image binarised");
    return;
  }
  view->radius_px = silhouette->radius_px;
  // curved tags: decode on the view unwrapped to uniform arc length, as a side view and, when
  // the silhouette's proportions say the axis is turned towards the camera, as that oblique view
  const double aspect = config_.visual.object_aspect;
  const double axis_cos = aspect > 0.0 ? EstimateAxisViewCos(*silhouette, aspect) : 0.0;
  std::vector<std::pair<double, std::string>> unwraps = {{0.0, "unwrapped side view"}};
  if (axis_cos > 0.05) unwraps.emplace_back(axis_cos, "unwrapped oblique");
  std::vector<cv::Mat> unwrapped;
  for (const auto& [cos, method] : unwraps) {
    unwrapped.push_back(UnwrapCylinder(image, *silhouette, 1.25, config_.unwrap_scale, cos));
    if (attempt(unwrapped.back(), method)) {
      view->unwrapped = true;
      return;
    }
  }
  if (!config_.binarise) return;
  if (attempt(binarised(object_view, image), "image binarised")) return;
  for (std::size_t i = 0; i < unwraps.size(); ++i) {
    if (attempt(binarised(unwrapped[i], unwrapped[i]), unwraps[i].second + " binarised")) {
      view->unwrapped = true;
      return;
    }
  }
}

bool DefectInspector::Done() const {
  if (static_cast<int>(views_.size()) >= config_.max_views) return true;
  if (config_.mode == InspectionMode::kTag) {
    std::array<int, 3> votes{};
    for (const InspectionView& v : views_) {
      for (InspectionLabel l : v.labels) ++votes[static_cast<int>(l)];
    }
    const int nonzero =
        static_cast<int>(std::count_if(votes.begin(), votes.end(), [](int n) { return n > 0; }));
    return nonzero == 1 &&
           *std::max_element(votes.begin(), votes.end()) >= config_.agreeing_views_to_stop;
  }
  return std::any_of(views_.begin(), views_.end(), [this](const InspectionView& v) {
    return v.visual.defect_probability >= config_.stop_defect_probability;
  });
}

InspectionResult DefectInspector::Result() const {
  InspectionResult result = config_.mode == InspectionMode::kTag ? TagResult() : VisualResult();
  result.views_seen = static_cast<int>(views_.size());
  return result;
}

InspectionResult DefectInspector::TagResult() const {
  InspectionResult result;
  // one vote per label per view (several tags of one object in one view are one observation)
  std::array<int, 3> votes{};
  int total = 0;
  for (const InspectionView& v : views_) {
    for (InspectionLabel l : v.labels) {
      ++votes[static_cast<int>(l)];
      ++total;
    }
  }
  if (total == 0) {
    result.label = InspectionLabel::kNa;
    result.confidence = 0.0;
    result.reason = "no tag read in " + std::to_string(views_.size()) + " view(s)";
    return result;
  }
  const int best = static_cast<int>(std::max_element(votes.begin(), votes.end()) - votes.begin());
  const auto leading = static_cast<InspectionLabel>(best);
  const int reads = votes[best];
  const double agreement = static_cast<double>(reads) / total;
  const double confidence = agreement * (1.0 - std::pow(1.0 - config_.read_reliability, reads));
  for (const InspectionView& v : views_) {
    if (std::find(v.labels.begin(), v.labels.end(), leading) != v.labels.end()) {
      result.views_used.push_back(v.view_index);
    }
  }
  result.confidence = confidence;
  if (confidence < config_.min_confidence) {
    result.label = InspectionLabel::kNa;
    result.reason = "leading tag " + ToString(leading) + " read in " + std::to_string(reads) +
                    " of " + std::to_string(total) + " label reads: confidence " +
                    Format("%.2f below %.2f", confidence, config_.min_confidence);
    return result;
  }
  result.label = leading;
  result.reason = "tag " + ToString(leading) + " read in " + std::to_string(reads) + " of " +
                  std::to_string(total) + " label reads" +
                  (leading == InspectionLabel::kNa ? " (the tag asks for a manual check)" : "");
  return result;
}

InspectionResult DefectInspector::VisualResult() const {
  InspectionResult result;
  std::vector<int> seen;
  double worst = 0.0;
  double faint = 0.0;  // the strongest faint evidence (VisualDefectConfig::faint_fraction)
  int worst_view = -1;
  for (const InspectionView& v : views_) {
    if (!v.visual.object_found) continue;
    seen.push_back(v.view_index);
    faint = std::max(faint, v.visual.faint_probability);
    if (v.visual.defect_probability > worst || worst_view < 0) {
      worst = v.visual.defect_probability;
      worst_view = v.view_index;
    }
  }
  if (seen.empty()) {
    result.reason = "object not found in " + std::to_string(views_.size()) + " view(s)";
    return result;
  }
  // faulty if any view shows a defect (a defect is visible from one side only); non-faulty
  // only if every view is clean and enough views covered the circumference
  InspectionLabel leading = InspectionLabel::kNonFaulty;
  double confidence = 0.0;
  if (worst >= 0.5) {
    leading = InspectionLabel::kFaulty;
    confidence = worst;
    for (const InspectionView& v : views_) {
      if (v.visual.object_found && v.visual.defect_probability >= 0.5) {
        result.views_used.push_back(v.view_index);
      }
    }
  } else {
    const double coverage =
        std::min(1.0, static_cast<double>(seen.size()) / config_.min_views_visual);
    // as sure as the views are far from showing a defect: faint evidence near the thresholds
    // (a defect a person would look at twice) lowers it
    confidence = (1.0 - faint) * coverage;
    result.views_used = seen;
  }
  result.confidence = confidence;
  if (confidence < config_.min_confidence) {
    result.label = InspectionLabel::kNa;
    result.reason = "visual evidence for " + ToString(leading) + " too weak: confidence " +
                    Format("%.2f below %.2f", confidence, config_.min_confidence) +
                    " (max defect probability " +
                    Format("%.2f, faint evidence %.2f)", worst, faint);
    return result;
  }
  result.label = leading;
  result.reason = "visual: " + ToString(leading) + ", max defect probability " +
                  Format("%.2f in view ", worst) + std::to_string(worst_view) + " of " +
                  std::to_string(seen.size()) + " view(s) with the object" +
                  Format(", faint evidence %.2f", faint);
  return result;
}

void DefectInspector::Reset() { views_.clear(); }

}  // namespace conchrc::perception
