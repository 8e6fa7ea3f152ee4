#include "perception/defect_inspector.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "tests/include/cylinder_view.h"
#include "twin/tag_texture.h"

namespace conchrc::perception {
namespace {

constexpr double kPi = std::numbers::pi;

// The inspection rotation: `views` renders of the tagged cylinder, spun evenly over a turn.
// Only the first `render` views are rendered (rendering dominates the test time).
std::vector<cv::Mat> RotationViews(const std::string& payload, int views, bool cube_layout,
                                   int render = 1000) {
  twin::TagTextureSpec spec;
  spec.payload = payload;
  // four tags 90 degrees apart on the helper's 3 cm cylinder: a tag faces the camera within 40
  // degrees at every view of the rotation, which the early-stop and voting cases rely on (the
  // cell's own layout, three tags, reads at every other view)
  spec.tags = 4;
  spec.quiet_zone_modules = 4;
  spec.pixels_per_metre = 5400.0;
  spec.tag_side_m = 0.7 * 2.0 * kPi * spec.radius_m / spec.tags;
  const cv::Mat texture = twin::MakeTagTexture(spec);
  const auto faces = twin::CylinderCubeFaces(texture);
  testing::CylinderViewParams p;
  p.tilt_rad = 0.12;  // the arm holds the object slightly tipped under the head camera
  std::vector<cv::Mat> out;
  for (int k = 0; k < std::min(views, render); ++k) {
    p.spin_rad = 0.2 + 2.0 * kPi * k / views;
    out.push_back(cube_layout ? testing::RenderCylinderViewCube(faces, p)
                              : testing::RenderCylinderView(texture, p));
  }
  return out;
}

InspectionResult Inspect(DefectInspector& inspector, const std::vector<cv::Mat>& views) {
  inspector.Reset();
  for (int i = 0; i < static_cast<int>(views.size()) && !inspector.Done(); ++i) {
    inspector.AddView(views[i], i);
  }
  return inspector.Result();
}

TEST(DefectInspectorTest, PayloadsMapToLabels) {
  EXPECT_EQ(LabelFromPayload("FAULTY"), InspectionLabel::kFaulty);
  EXPECT_EQ(LabelFromPayload("NON_FAULTY\n"), InspectionLabel::kNonFaulty);
  EXPECT_EQ(LabelFromPayload("NA"), InspectionLabel::kNa);
  EXPECT_EQ(LabelFromPayload("faulty"), std::nullopt);
  EXPECT_EQ(LabelFromPayload("http://example.com"), std::nullopt);
  EXPECT_EQ(ToString(InspectionLabel::kNonFaulty), "non_faulty");
}

// Each payload is read from views of its tag texture wrapped on a cylinder as the arm rotates
// it, in both texture layouts (mesh cylinder with the unwrapped texture, primitive cylinder with
// the cube faces).
TEST(DefectInspectorTest, EachPayloadIsReadFromARotationSequence) {
  const std::vector<std::pair<std::string, InspectionLabel>> cases = {
      {"FAULTY", InspectionLabel::kFaulty},
      {"NON_FAULTY", InspectionLabel::kNonFaulty},
      {"NA", InspectionLabel::kNa}};
  DefectInspector inspector;
  for (bool cube : {false, true}) {
    for (const auto& [payload, label] : cases) {
      const InspectionResult r = Inspect(inspector, RotationViews(payload, 6, cube, 3));
      EXPECT_EQ(r.label, label) << payload << (cube ? " cube" : " mesh") << ": " << r.reason;
      EXPECT_GE(r.confidence, 0.9 - 1e-12) << payload;
      // done at the first confident view: one clean read is enough
      EXPECT_EQ(r.views_seen, 1) << payload;
      EXPECT_EQ(r.views_used.size(), 1u) << payload;
    }
  }
}

TEST(DefectInspectorTest, AtLeastHalfOfTheRotationViewsRead) {
  DefectInspector inspector;
  const auto views = RotationViews("NON_FAULTY", 8, false);
  int read = 0;
  for (int i = 0; i < 8; ++i) {
    if (!inspector.AddView(views[i], i).labels.empty()) ++read;
  }
  EXPECT_GE(read, 4);
  const InspectionResult r = inspector.Result();
  EXPECT_EQ(r.label, InspectionLabel::kNonFaulty);
  EXPECT_EQ(static_cast<int>(r.views_used.size()), read);
  EXPECT_GT(r.confidence, 0.99);
}

// Blurred, occluded or blank view sequences read no tag: `na` after max_views, confidence 0.
TEST(DefectInspectorTest, UnreadableSequencesGiveNa) {
  const auto sharp = RotationViews("FAULTY", 6, false);
  std::vector<cv::Mat> blurred, occluded, blank;
  for (const cv::Mat& v : sharp) {
    cv::Mat b;
    cv::GaussianBlur(v, b, cv::Size(0, 0), 6.0);
    blurred.push_back(b);
    cv::Mat o = v.clone();
    // a gripper finger in front of the tag band
    cv::rectangle(o, cv::Rect(240, 120, 160, 240), cv::Scalar(40, 40, 40), cv::FILLED);
    occluded.push_back(o);
    blank.push_back(cv::Mat(v.size(), CV_8UC3, cv::Scalar(90, 90, 90)));
  }
  DefectInspectorConfig config;
  config.max_views = 6;
  DefectInspector inspector(config);
  for (const auto* sequence : {&blurred, &occluded, &blank}) {
    const InspectionResult r = Inspect(inspector, *sequence);
    EXPECT_TRUE(inspector.Done());
    EXPECT_EQ(r.views_seen, 6);
    EXPECT_EQ(r.label, InspectionLabel::kNa) << r.reason;
    EXPECT_EQ(r.confidence, 0.0);
    EXPECT_TRUE(r.views_used.empty());
  }
  // before max_views with nothing read, the answer is still na and the inspection not done
  inspector.Reset();
  inspector.AddView(blank[0], 0);
  EXPECT_FALSE(inspector.Done());
  EXPECT_EQ(inspector.Result().label, InspectionLabel::kNa);
}

// Views of differently tagged objects in one sequence: the confidence drops, and a tie is na.
TEST(DefectInspectorTest, ConflictingReadsLowerTheConfidence) {
  const auto faulty = RotationViews("FAULTY", 8, false);
  const auto sound = RotationViews("NON_FAULTY", 8, false);
  DefectInspectorConfig config;
  config.agreeing_views_to_stop = 100;  // look at every view
  DefectInspector inspector(config);
  // find views that read
  std::vector<cv::Mat> faulty_reads, sound_reads;
  for (int i = 0; i < 8; ++i) {
    if (!inspector.AddView(faulty[i], i).labels.empty()) faulty_reads.push_back(faulty[i]);
    if (!inspector.AddView(sound[i], i).labels.empty()) sound_reads.push_back(sound[i]);
  }
  ASSERT_GE(faulty_reads.size(), 3u);
  ASSERT_GE(sound_reads.size(), 2u);

  const InspectionResult clean =
      Inspect(inspector, {faulty_reads[0], faulty_reads[1], faulty_reads[2]});
  const InspectionResult three_one =
      Inspect(inspector, {faulty_reads[0], faulty_reads[1], faulty_reads[2], sound_reads[0]});
  const InspectionResult tie =
      Inspect(inspector, {faulty_reads[0], sound_reads[0], faulty_reads[1], sound_reads[1]});
  EXPECT_EQ(clean.label, InspectionLabel::kFaulty);
  EXPECT_EQ(three_one.label, InspectionLabel::kFaulty);
  EXPECT_LT(three_one.confidence, clean.confidence);
  EXPECT_NEAR(three_one.confidence, 0.75 * (1.0 - 1e-3), 1e-9);
  EXPECT_EQ(three_one.views_used, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(tie.label, InspectionLabel::kNa) << tie.reason;
  EXPECT_LT(tie.confidence, three_one.confidence);
}

TEST(DefectInspectorTest, RejectsBadConfigs) {
  DefectInspectorConfig c;
  c.max_views = 0;
  EXPECT_THROW(DefectInspector{c}, std::invalid_argument);
  c = {};
  c.min_confidence = 1.5;
  EXPECT_THROW(DefectInspector{c}, std::invalid_argument);
  c = {};
  c.read_reliability = 1.0;
  EXPECT_THROW(DefectInspector{c}, std::invalid_argument);
  c = {};
  c.visual.normalised_width = 4;
  EXPECT_THROW(DefectInspector{c}, std::invalid_argument);
  c = {};
  c.visual.object_aspect = -1.0;
  EXPECT_THROW(DefectInspector{c}, std::invalid_argument);
}

TEST(DefectInspectorTest, AnObjectMaskOfTheWrongSizeOrTypeIsBadInput) {
  DefectInspectorConfig c;
  c.mode = InspectionMode::kVisual;
  DefectInspector inspector(c);
  const cv::Mat image(120, 160, CV_8UC3, cv::Scalar(90, 90, 90));
  EXPECT_THROW(inspector.AddView(image, 0, cv::Mat(60, 80, CV_8U, cv::Scalar(255))),
               std::invalid_argument);
  EXPECT_THROW(inspector.AddView(image, 0, cv::Mat(120, 160, CV_32F, cv::Scalar(1))),
               std::invalid_argument);
  EXPECT_TRUE(inspector.views().empty());
  // an empty mask on a plain grey image: no object, no evidence
  EXPECT_FALSE(
      inspector.AddView(image, 0, cv::Mat(120, 160, CV_8U, cv::Scalar(0))).visual.object_found);
}

}  // namespace
}  // namespace conchrc::perception
