// Visual-mode views from the scenario and the scenario's presentation that were read wrong
// before issue 17's fixes (tests/data/perception/visual_views/README.md says what made each
// fail): with the scenario's object mask and aspect they read right now.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <string>

#include "perception/cylinder_unwrap.h"
#include "perception/defect_inspector.h"
#include "perception/visual_defect_classifier.h"

namespace conchrc::perception {
namespace {

struct SavedView {
  cv::Mat image, mask;
};

SavedView Load(const std::string& name) {
  const std::string base = std::string(CONCHRC_TEST_DATA_DIR) + "/perception/visual_views/" + name;
  SavedView view{cv::imread(base + ".png", cv::IMREAD_COLOR),
                 cv::imread(base + "_mask.png", cv::IMREAD_GRAYSCALE)};
  EXPECT_FALSE(view.image.empty()) << base;
  EXPECT_EQ(view.mask.size(), view.image.size()) << base;
  return view;
}

// As app/scenario/inspection_station.cc configures it: the cell's 2 cm x 10 cm cylinders.
DefectInspectorConfig ScenarioConfig() {
  DefectInspectorConfig config;
  config.mode = InspectionMode::kVisual;
  config.max_views = 6;
  config.visual.object_aspect = 0.10 / (2.0 * 0.02);
  return config;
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

}  // namespace
}  // namespace conchrc::perception
