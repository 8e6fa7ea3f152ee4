#include "perception/visual_defect_classifier.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <stdexcept>

#include "perception/defect_inspector.h"
#include "tests/include/visual_inspection_set.h"

namespace conchrc::perception {
namespace {

testing::VisualSetOptions SmallViews() {
  testing::VisualSetOptions o;
  o.image_size = cv::Size(480, 360);  // smaller than the 640x480 evaluation: faster tests
  return o;
}

TEST(VisualDefectClassifierTest, SoundWoodIsCleanAndEachDefectKindIsSeen) {
  VisualDefectClassifier classifier;
  twin::SurfaceTextureSpec spec;
  spec.width = 512;
  spec.height = 272;
  testing::CylinderViewParams view;
  // sound wood, seen all around: no view has a defect
  const twin::SurfaceTexture sound = twin::GenerateSurfaceTexture(spec, 21);
  for (int k = 0; k < 6; ++k) {
    view.spin_rad = k * 1.047;
    const ViewDefectEvidence e = classifier.Analyse(testing::RenderCylinderView(sound.image, view));
    ASSERT_TRUE(e.object_found);
    EXPECT_LT(e.defect_probability, 0.3) << "view " << k << " largest blob " << e.largest_blob_area;
  }
  // each kind of defect, turned to face the camera, is seen
  for (twin::SurfaceDefectKind kind :
       {twin::SurfaceDefectKind::kCrack, twin::SurfaceDefectKind::kKnot,
        twin::SurfaceDefectKind::kStain}) {
    spec.defects = {kind};
    const twin::SurfaceTexture bad = twin::GenerateSurfaceTexture(spec, 21);
    view.spin_rad = -bad.defects[0].angle_rad;  // defect angle to the front
    const ViewDefectEvidence e = classifier.Analyse(testing::RenderCylinderView(bad.image, view));
    ASSERT_TRUE(e.object_found);
    EXPECT_GT(e.defect_probability, 0.7)
        << twin::ToString(kind) << " severity " << bad.defects[0].severity;
    EXPECT_FALSE(e.anomalies.empty());
  }
}

TEST(VisualDefectClassifierTest, NoObjectMeansNoEvidence) {
  VisualDefectClassifier classifier;
  const ViewDefectEvidence e =
      classifier.Analyse(cv::Mat(360, 480, CV_8UC3, cv::Scalar(90, 80, 70)));
  EXPECT_FALSE(e.object_found);
  EXPECT_EQ(e.defect_probability, 0.0);
  EXPECT_THROW(classifier.Analyse(cv::Mat(10, 10, CV_8UC1, cv::Scalar(0))), std::invalid_argument);
  EXPECT_THROW(classifier.Analyse(cv::Mat(10, 10, CV_8UC3, cv::Scalar(0)),
                                  cv::Mat(5, 5, CV_8UC1, cv::Scalar(0))),
               std::invalid_argument);
  VisualDefectConfig bad;
  bad.dark_threshold = 0.0;
  EXPECT_THROW(VisualDefectClassifier{bad}, std::invalid_argument);
}

// Accuracy of the visual mode on generated objects under random poses and lighting (seeds
// 1..24; the larger held-out evaluation is tests/perception/inspection_eval, see
// docs/benchmarks.md). Prints the confusion matrix.
TEST(VisualDefectClassifierTest, InspectorAccuracyOnAGeneratedSet) {
  DefectInspectorConfig config;
  config.mode = InspectionMode::kVisual;
  config.max_views = 6;
  DefectInspector inspector(config);
  int matrix[2][3] = {};
  const int objects = 24;
  for (int i = 1; i <= objects; ++i) {
    const auto object = testing::MakeVisualObject(i, SmallViews());
    inspector.Reset();
    for (int k = 0; k < 6 && !inspector.Done(); ++k) inspector.AddView(object.views[k], k);
    const InspectionResult r = inspector.Result();
    ++matrix[object.surface.faulty() ? 0 : 1][static_cast<int>(r.label)];
    if (r.label != InspectionLabel::kNa) {
      EXPECT_EQ(r.label == InspectionLabel::kFaulty, object.surface.faulty())
          << "seed " << i << ": " << r.reason;
    }
  }
  std::printf(
      "truth \\ answer  faulty non_faulty na\nfaulty         %6d %10d %2d\n"
      "non_faulty     %6d %10d %2d\n",
      matrix[0][0], matrix[0][1], matrix[0][2], matrix[1][0], matrix[1][1], matrix[1][2]);
  const int correct = matrix[0][0] + matrix[1][1];
  const int na = matrix[0][2] + matrix[1][2];
  EXPECT_GE(correct, objects - 2);  // at most two objects wrong or na
  EXPECT_LE(na, 2);
  EXPECT_GT(matrix[0][0], 0);
  EXPECT_GT(matrix[1][1], 0);
}

// Visual mode rules: a defect seen in one view is enough for faulty; non_faulty needs the
// object seen from enough sides; nothing seen is na.
TEST(VisualDefectClassifierTest, InspectorNeedsCoverageForNonFaulty) {
  DefectInspectorConfig config;
  config.mode = InspectionMode::kVisual;
  config.min_views_visual = 4;
  DefectInspector inspector(config);
  const auto sound = testing::MakeVisualObject(2, [] {
    auto o = SmallViews();
    o.defect_probability = 0.0;
    return o;
  }());
  inspector.AddView(sound.views[0], 0);
  inspector.AddView(sound.views[1], 1);
  InspectionResult r = inspector.Result();
  EXPECT_EQ(r.label, InspectionLabel::kNa) << r.reason;  // two sides only: confidence halved
  EXPECT_LT(r.confidence, 0.7);
  for (int k = 2; k < 6; ++k) inspector.AddView(sound.views[k], k);
  r = inspector.Result();
  EXPECT_EQ(r.label, InspectionLabel::kNonFaulty) << r.reason;
  EXPECT_EQ(r.views_used.size(), 6u);

  inspector.Reset();
  inspector.AddView(cv::Mat(360, 480, CV_8UC3, cv::Scalar(90, 80, 70)), 0);
  r = inspector.Result();
  EXPECT_EQ(r.label, InspectionLabel::kNa);
  EXPECT_EQ(r.confidence, 0.0);
}

}  // namespace
}  // namespace conchrc::perception
