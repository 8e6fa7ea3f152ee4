#include "app/evaluation/inspection_evaluation.h"

#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "tests/mujoco_fixture.h"
#include "twin/cell_config.h"
#include "twin/tag_texture.h"

namespace conchrc::app {

using twin::Cell;
using twin::CellConfig;
using twin::DefaultCellPath;
using twin::GenerateSurfaceTexture;
using twin::LoadCellConfig;
using twin::MjModelPtr;
using twin::SurfaceDefectKind;
using twin::SurfaceTextureSpec;

namespace {

class InspectionEvaluationTest : public testing::MujocoTest {};

TEST_F(InspectionEvaluationTest, ReplacedSurfacesChangeOnlyThoseObjectsTextures) {
  CellConfig config = LoadCellConfig(DefaultCellPath());
  config.objects.count = 2;
  config.objects.labels = {"FAULTY", "NA"};
  const Cell cell = Cell::Build(config);
  SurfaceTextureSpec spec;
  spec.defects = {SurfaceDefectKind::kKnot};
  const MjModelPtr model =
      CompileWithObjectSurfaces(cell, {{1, GenerateSurfaceTexture(spec, 3).image}});
  const mjModel& original = cell.model();
  ASSERT_EQ(model->nbody, original.nbody);
  ASSERT_EQ(model->ntex, original.ntex);
  ASSERT_EQ(model->ntexdata, original.ntexdata);
  for (int i = 0; i < 2; ++i) {
    const std::string name = "object_" + std::to_string(i) + "_tex";
    const int tex = mj_name2id(model.get(), mjOBJ_TEXTURE, name.c_str());
    ASSERT_GE(tex, 0) << name;
    const int size = 3 * model->tex_width[tex] * model->tex_height[tex];
    const bool same = std::memcmp(model->tex_rgb + model->tex_adr[tex],
                                  original.tex_rgb + original.tex_adr[tex], size) == 0;
    EXPECT_EQ(same, i == 0) << name;
  }
  EXPECT_THROW(CompileWithObjectSurfaces(cell, {{2, GenerateSurfaceTexture(spec, 3).image}}),
               std::invalid_argument);
}

// The visual defect mode on the twin's renders: a small set (the full measurement, >= 200
// objects, is `conchrc perception eval-visual`, see docs/benchmarks.md).
TEST_F(InspectionEvaluationTest, VisualDefectsOnRenderedObjectsAreClassifiedWellAboveChance) {
  InspectionEvaluationConfig config;
  config.views = 4;
  const InspectionEvaluation result =
      EvaluateInspection(LoadCellConfig(DefaultCellPath()), config, 12, 7);
  ASSERT_EQ(result.objects.size(), 12u);
  int faulty = 0, total = 0;
  for (int t = 0; t < 3; ++t) {
    for (int a = 0; a < 3; ++a) total += result.confusion[t][a];
  }
  for (const EvaluatedObject& o : result.objects) {
    faulty += o.truth == perception::InspectionLabel::kFaulty ? 1 : 0;
    EXPECT_EQ(o.truth == perception::InspectionLabel::kFaulty, !o.defects.empty());
  }
  EXPECT_EQ(total, 12);
  EXPECT_EQ(result.confusion[2][0] + result.confusion[2][1] + result.confusion[2][2], 0);
  EXPECT_GT(faulty, 0);
  EXPECT_LT(faulty, 12);
  EXPECT_GE(result.views, 12);
  EXPECT_EQ(result.render_ms.size(), static_cast<std::size_t>(result.views));
  // chance is 0.5 (half the objects carry defects)
  EXPECT_GE(result.accuracy(), 10.0 / 12.0)
      << "confusion faulty row " << result.confusion[0][0] << " " << result.confusion[0][1] << " "
      << result.confusion[0][2];
}

// Tag mode on the twin's renders. At the scenario's presentation (0.45 m, 640x480, seen from
// above) no tag is readable (docs/benchmarks.md); closer and at the offscreen buffer's full size
// some are, and an unread object is `na`, never a wrong label.
TEST_F(InspectionEvaluationTest, TagsOnRenderedObjectsAreReadAsTheirPayloadOrNa) {
  InspectionEvaluationConfig config;
  config.mode = perception::InspectionMode::kTag;
  config.views = 6;
  config.distance_m = 0.5;  // the camera's 20 degree view: as near as 0.2 m with 50 degrees
  config.width = 1280;
  config.height = 960;
  const InspectionEvaluation result =
      EvaluateInspection(LoadCellConfig(DefaultCellPath()), config, 6, 11);
  ASSERT_EQ(result.objects.size(), 6u);
  int read = 0;
  for (const EvaluatedObject& o : result.objects) {
    if (o.result.label != perception::InspectionLabel::kNa) {
      EXPECT_EQ(o.result.label, o.truth) << o.index << ": " << o.result.reason;
      ++read;
    }
  }
  EXPECT_GE(read, 1);
}

TEST_F(InspectionEvaluationTest, BadConfigIsBadInputNamingTheField) {
  const CellConfig cell = LoadCellConfig(DefaultCellPath());
  InspectionEvaluationConfig config;
  config.views = 0;
  try {
    EvaluateInspection(cell, config, 1, 1);
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("views"), std::string::npos) << error.what();
  }
  config = {};
  config.camera = "nowhere";
  EXPECT_THROW(EvaluateInspection(cell, config, 1, 1), std::invalid_argument);
  EXPECT_THROW(EvaluateInspection(cell, InspectionEvaluationConfig{}, 0, 1), std::invalid_argument);
}

}  // namespace
}  // namespace conchrc::app
