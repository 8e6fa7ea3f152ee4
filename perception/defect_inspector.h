// Product Defect Detection (paper Section III): multi-view inspection of one object while the
// robot's arm rotates it before the inspection camera. Views go in one by one; the answer is
// `faulty`, `non_faulty` or `na` (the object goes to the operator for a manual check) with a
// confidence and the views that supported it. Pure perception: it takes images, never the twin,
// so the same code serves rendered frames and real camera frames in the bridge.
//
// Tag mode (the paper's surrogate): the object carries QR tags whose payload is FAULTY,
// NON_FAULTY or NA. Visual mode (beyond the paper): the object carries no tag and the surface is
// judged by the VisualDefectClassifier.
#pragma once

#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "perception/inspection_label.h"
#include "perception/qr_decoder.h"
#include "perception/visual_defect_classifier.h"

namespace conchrc::perception {

struct DefectInspectorConfig {
  InspectionMode mode = InspectionMode::kTag;
  // Views after which the inspection is over; in tag mode, if no tag was read by then the answer
  // is `na`. >= 1.
  int max_views = 8;
  // Confidence under which the answer is `na`, in [0, 1].
  double min_confidence = 0.7;
  // Tag mode: probability that one tag read is right; the confidence of the leading label is
  // agreement * (1 - (1 - read_reliability)^reads), where agreement is the leading label's share
  // of all label reads, so conflicting reads lower it. In (0, 1).
  double read_reliability = 0.9;
  // Tag mode: the inspection is done early once this many views agree with no conflict. >= 1.
  // One: a tag's payload is protected by its Reed-Solomon code and must be one of the three
  // labels, so one clean read is a confident reading (confidence read_reliability, above
  // min_confidence by default) and ends the inspection.
  int agreeing_views_to_stop = 1;
  // Tag mode: when nothing decodes in a view as taken, decode again on the unwrapped view of the
  // wooden cylinder (see cylinder_unwrap.h); tags up to ~60 degrees off the camera then read.
  bool unwrap_cylinder = true;
  // Output pixels per image pixel of the unwrapped view (> 0; 2 helps with small modules).
  double unwrap_scale = 2.0;
  // Tag mode: when the view as taken and its unwraps read nothing, decode their binarised
  // copies too (a local-mean threshold: specular highlights and shading across the curved tag
  // defeat zbar's own global one).
  bool binarise = true;
  WoodColourRange wood;
  // Visual mode: a `non_faulty` answer needs the object seen in at least this many views (to
  // have covered its circumference); fewer scale the confidence down proportionally. >= 1.
  int min_views_visual = 4;
  // Visual mode: the inspection is done early once a view's defect probability reaches this.
  double stop_defect_probability = 0.97;
  VisualDefectConfig visual;
};

// What one view contributed.
struct InspectionView {
  int view_index = 0;
  std::vector<QrSymbol> symbols;        // tag mode: every QR symbol decoded in the view
  std::vector<InspectionLabel> labels;  // tag mode: distinct labels read in the view
  // tag mode: true if the symbols were read on the unwrapped view of the cylinder (their
  // corners are then in that view's pixels, not the camera image's)
  bool unwrapped = false;
  // tag mode: the decoding that read the symbols ("image", "image binarised", "unwrapped side
  // view", "unwrapped oblique", each possibly "binarised"); empty if nothing was read
  std::string method;
  // tag mode: zbar scans run on this view (each attempt and its contrast-stretched retry count
  // as one)
  int attempts = 0;
  // tag mode: the object's silhouette was found (from the mask or by wood colour); its radius
  // in image pixels (0 if not found)
  double radius_px = 0.0;
  ViewDefectEvidence visual;  // visual mode
};

struct InspectionResult {
  InspectionLabel label = InspectionLabel::kNa;
  double confidence = 0.0;      // in [0, 1]: of `label`, or of the rejected leading label if na
  std::vector<int> views_used;  // view indices whose evidence supports the answer
  int views_seen = 0;
  std::string reason;  // one line for the log and the run report
};

class DefectInspector {
 public:
  // Throws std::invalid_argument for a config outside the documented ranges.
  explicit DefectInspector(DefectInspectorConfig config = {});

  // Adds one view (8-bit grey, BGR or BGRA for tags; BGR for visual mode) taken at view
  // `view_index` of the rotation. `object_mask` (optional; 8-bit, the image's size, non-zero on
  // the object, e.g. from an RGB-D camera's depth band or a known presentation pose) replaces
  // the segmentation by wood colour, which fails when the background is wood-coloured too.
  // Throws std::invalid_argument for a bad image or mask.
  const InspectionView& AddView(const cv::Mat& image, int view_index,
                                const cv::Mat& object_mask = cv::Mat());

  // True once more views would not change the answer usefully: max_views seen, or (tag) enough
  // agreeing views without conflict, or (visual) a clear defect seen.
  bool Done() const;

  // The answer on the views so far (callable at any time; `na` before any evidence).
  InspectionResult Result() const;

  // Forgets the views: ready for the next object.
  void Reset();

  const std::vector<InspectionView>& views() const { return views_; }
  const DefectInspectorConfig& config() const { return config_; }

 private:
  InspectionResult TagResult() const;
  // Tag mode: decodes the view's tags into `view` (symbols, method, attempts, radius_px).
  void DecodeTags(const cv::Mat& image, const cv::Mat& object_mask, InspectionView* view);
  InspectionResult VisualResult() const;

  DefectInspectorConfig config_;
  QrDecoder decoder_;
  VisualDefectClassifier classifier_;
  std::vector<InspectionView> views_;
};

}  // namespace conchrc::perception
