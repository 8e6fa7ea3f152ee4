// Inspection views from the scenario that did not read before issue 17's changes
// (tests/data/perception/tag_views/README.md says what made each fail): they read now, with the
// scenario's object mask and aspect, and an NA tag is never read as another label.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "perception/defect_inspector.h"

namespace conchrc::perception {
namespace {

struct TagView {
  cv::Mat image, mask;
};

TagView Load(const std::string& name) {
  const std::string base = std::string(CONCHRC_TEST_DATA_DIR) + "/perception/tag_views/" + name;
  TagView view{cv::imread(base + ".png", cv::IMREAD_COLOR),
               cv::imread(base + "_mask.png", cv::IMREAD_GRAYSCALE)};
  EXPECT_FALSE(view.image.empty()) << base;
  EXPECT_EQ(view.mask.size(), view.image.size()) << base;
  return view;
}

// As app/scenario/inspection_station.cc configures it: the cell's 2 cm x 10 cm cylinders.
DefectInspectorConfig ScenarioConfig() {
  DefectInspectorConfig config;
  config.max_views = 6;
  config.visual.object_aspect = 0.10 / (2.0 * 0.02);
  return config;
}

TEST(TagViewDataTest, TheSavedFailingViewsRead) {
  const std::vector<std::pair<std::string, InspectionLabel>> cases = {
      {"na_soft_edges", InspectionLabel::kNa},
      {"na_thirty_degrees", InspectionLabel::kNa},
      {"non_faulty_top_row_under_finger", InspectionLabel::kNonFaulty},
      {"non_faulty_binarised", InspectionLabel::kNonFaulty}};
  DefectInspector inspector(ScenarioConfig());
  for (const auto& [name, label] : cases) {
    const TagView view = Load(name);
    inspector.Reset();
    const InspectionView& read = inspector.AddView(view.image, 0, view.mask);
    EXPECT_EQ(read.labels, std::vector<InspectionLabel>{label}) << name;
    EXPECT_FALSE(read.method.empty()) << name;
    const InspectionResult result = inspector.Result();
    EXPECT_EQ(result.label, label) << name << ": " << result.reason;
  }
}

// Without binarisation these views read nothing: what the decoder before the change lacked.
TEST(TagViewDataTest, WithoutBinarisationTheyDoNotRead) {
  DefectInspectorConfig config = ScenarioConfig();
  config.binarise = false;
  DefectInspector inspector(config);
  for (const std::string name : {"na_soft_edges", "na_thirty_degrees", "non_faulty_binarised"}) {
    const TagView view = Load(name);
    EXPECT_TRUE(inspector.AddView(view.image, 0, view.mask).labels.empty()) << name;
  }
}

// The NA tag covered by a finger reads no label, never another one; the inspection goes on to
// the next view and stops at the first confident one (two views taken, not six).
TEST(TagViewDataTest, ACoveredNaTagIsNeverAnotherLabelAndTheFirstReadEndsTheInspection) {
  DefectInspector inspector(ScenarioConfig());
  const TagView covered = Load("na_under_finger");
  const InspectionView& first = inspector.AddView(covered.image, 0, covered.mask);
  for (const InspectionLabel l : first.labels) EXPECT_EQ(l, InspectionLabel::kNa);
  if (first.labels.empty()) {
    EXPECT_FALSE(inspector.Done());
    const TagView next = Load("na_thirty_degrees");
    inspector.AddView(next.image, 1, next.mask);
  }
  EXPECT_TRUE(inspector.Done());
  const InspectionResult result = inspector.Result();
  EXPECT_EQ(result.label, InspectionLabel::kNa);
  EXPECT_LE(result.views_seen, 2);
  EXPECT_GE(result.confidence, 0.9 - 1e-12);
}

}  // namespace
}  // namespace conchrc::perception
