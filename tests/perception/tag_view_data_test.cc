// Inspection views from the scenario that did not read before issue 17's changes
// (tests/data/perception/tag_views/README.md says what made each fail): they read now, with the
// scenario's object mask and aspect, and an NA tag is never read as another label.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "perception/defect_inspector.h"
#include "tests/include/saved_inspection_view.h"

namespace conchrc::perception {
namespace {

using TagView = testing::SavedInspectionView;

TagView Load(const std::string& name) {
  return testing::LoadSavedInspectionView("tag_views", name);
}

DefectInspectorConfig ScenarioConfig() { return testing::ScenarioInspectorConfig(); }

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
// (non_faulty_binarised, saved as one of them, reads from the side-view unwrap since every decode
// reads its image alone: README.md.)
TEST(TagViewDataTest, WithoutBinarisationTheyDoNotRead) {
  DefectInspectorConfig config = ScenarioConfig();
  config.binarise = false;
  DefectInspector inspector(config);
  for (const std::string name : {"na_soft_edges", "na_thirty_degrees"}) {
    const TagView view = Load(name);
    EXPECT_TRUE(inspector.AddView(view.image, 0, view.mask).labels.empty()) << name;
  }
}

// A view reads the same, by the same attempt, whatever was decoded before it: zbar's QR reader
// draws from a random generator, and a scanner kept across decodes made one view's reading
// depend on every image before it (perception/qr_decoder.h).
TEST(TagViewDataTest, AViewReadsTheSameWhateverWasDecodedBeforeIt) {
  const std::vector<std::string> names = {"na_soft_edges", "na_thirty_degrees",
                                          "non_faulty_top_row_under_finger", "non_faulty_binarised",
                                          "na_under_finger"};
  std::vector<InspectionView> alone;
  for (const std::string& name : names) {
    DefectInspector inspector(ScenarioConfig());
    const TagView view = Load(name);
    alone.push_back(inspector.AddView(view.image, 0, view.mask));
  }
  DefectInspector inspector(ScenarioConfig());
  for (int round = 0; round < 2; ++round) {
    for (std::size_t i = 0; i < names.size(); ++i) {
      const TagView view = Load(names[i]);
      inspector.Reset();
      const InspectionView& read = inspector.AddView(view.image, 0, view.mask);
      EXPECT_EQ(read.labels, alone[i].labels) << names[i] << ", round " << round;
      EXPECT_EQ(read.method, alone[i].method) << names[i] << ", round " << round;
      EXPECT_EQ(read.attempts, alone[i].attempts) << names[i] << ", round " << round;
    }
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
