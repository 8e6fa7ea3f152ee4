// Visual-mode views from the scenario and the scenario's presentation that were read wrong
// before issue 17's fixes (tests/data/perception/visual_views/README.md says what made each
// fail): with the scenario's object mask and aspect they read right now.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "perception/cylinder_unwrap.h"
#include "perception/defect_inspector.h"
#include "perception/visual_defect_classifier.h"
#include "tests/include/saved_inspection_view.h"

namespace conchrc::perception {
namespace {

using SavedView = testing::SavedInspectionView;

SavedView Load(const std::string& name) {
  return testing::LoadSavedInspectionView("visual_views", name);
}

DefectInspectorConfig ScenarioConfig() {
  return testing::ScenarioInspectorConfig(InspectionMode::kVisual);
}

// The masks carry the fingers' outline (the silhouette fitted to them as given is far wider
// than the 181 px object); the classifier fits the object alone and finds sound wood.
TEST(VisualViewDataTest, TheFingersOutlineInTheMaskIsNotTakenForTheObject) {
  const VisualDefectClassifier classifier(ScenarioConfig().visual);
  for (const std::string name :
       {"sound_finger_outline", "sound_finger_strands", "faulty_defect_out_of_view"}) {
    const SavedView view = Load(name);
    const auto as_given = FitCylinderSilhouette(view.mask);
    ASSERT_TRUE(as_given.has_value()) << name;
    EXPECT_GT(as_given->radius_px, 110.0) << name;  // what the classifier used to unwrap
    const ViewDefectEvidence evidence = classifier.Analyse(view.image, view.mask);
    ASSERT_TRUE(evidence.object_found) << name;
    EXPECT_NEAR(evidence.object_box.height, 181, 8) << name;  // the object's diameter
    EXPECT_LT(evidence.defect_probability, 0.1)
        << name << ": largest blob " << evidence.largest_blob_area;
  }
}

// A stain at the object's end, facing the camera: seen, and one view ends the inspection.
TEST(VisualViewDataTest, AStainAtTheEndOfAnAxisAcrossTheImageIsSeen) {
  const SavedView view = Load("stain_at_the_end");
  DefectInspector inspector(ScenarioConfig());
  const InspectionView& read = inspector.AddView(view.image, 1, view.mask);
  EXPECT_GT(read.visual.defect_probability, 0.97) << read.visual.largest_blob_area;
  EXPECT_TRUE(inspector.Done());
  EXPECT_EQ(inspector.Result().label, InspectionLabel::kFaulty) << inspector.Result().reason;
}

// The sound views of one object, through the inspector: never `faulty`.
TEST(VisualViewDataTest, SoundViewsNeverMakeAFaultyAnswer) {
  DefectInspector inspector(ScenarioConfig());
  int index = 0;
  for (const std::string name : {"sound_finger_outline", "sound_finger_strands"}) {
    const SavedView view = Load(name);
    inspector.AddView(view.image, index++, view.mask);
  }
  EXPECT_NE(inspector.Result().label, InspectionLabel::kFaulty) << inspector.Result().reason;
}

// A faint stain (severity 0.3) that crosses no defect threshold in any of its six views, but
// whose faint evidence is plain: before, it was called sound with confidence 1.00; now it goes
// to the operator (na), while a sound view alone stays sound.
TEST(VisualViewDataTest, AFaintStainIsSentToTheOperatorNotCalledSound) {
  DefectInspector inspector(ScenarioConfig());
  double defect = 0.0, faint = 0.0;
  for (int k = 0; k < 6; ++k) {
    const SavedView view = Load("faint_stain_view_" + std::to_string(k));
    const InspectionView& read = inspector.AddView(view.image, k, view.mask);
    ASSERT_TRUE(read.visual.object_found) << k;
    defect = std::max(defect, read.visual.defect_probability);
    faint = std::max(faint, read.visual.faint_probability);
  }
  EXPECT_LT(defect, 0.5);                                   // no view shows a defect
  EXPECT_GT(faint, 1.0 - ScenarioConfig().min_confidence);  // but one nearly does
  const InspectionResult result = inspector.Result();
  EXPECT_EQ(result.label, InspectionLabel::kNa) << result.reason;
  EXPECT_LT(result.confidence, ScenarioConfig().min_confidence);

  DefectInspectorConfig one_view = ScenarioConfig();
  one_view.min_views_visual = 1;
  DefectInspector sound(one_view);
  const SavedView view = Load("sound_finger_outline");
  sound.AddView(view.image, 0, view.mask);
  EXPECT_EQ(sound.Result().label, InspectionLabel::kNonFaulty) << sound.Result().reason;
}

}  // namespace
}  // namespace conchrc::perception
