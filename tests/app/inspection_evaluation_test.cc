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
  config.objects.labels = {perception::InspectionLabel::kFaulty, perception::InspectionLabel::kNa};
  const Cell cell = Cell::Build(config);
  SurfaceTextureSpec spec;
  spec.defects = {SurfaceDefectKind::kKnot};
  const MjModelPtr model =
      CompileWithObjectSurfaces(cell, {{1, GenerateSurfaceTexture(spec, 3).image}});
  // the cell's own full compile (Cell::model() holds 8x8 stand-ins: twin/render_model.h)
  const MjModelPtr full = CompileWithObjectSurfaces(cell, {});
  const mjModel& original = *full;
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

// Tag mode on the twin's renders at the scenario's presentation (0.3 m, 640x480, the axis across
// the image): every object read as its payload (NA tags as na), each view with its reason, and
// the inspection ends at the first confident view. The full measurement (48 objects) is in
// docs/benchmarks.md.
TEST_F(InspectionEvaluationTest, TagsOnRenderedObjectsAreReadAsTheirPayload) {
  InspectionEvaluationConfig config;
  config.mode = perception::InspectionMode::kTag;
  config.views = 6;
  const InspectionEvaluation result =
      EvaluateInspection(LoadCellConfig(DefaultCellPath()), config, 6, 11);
  ASSERT_EQ(result.objects.size(), 6u);
  for (const EvaluatedObject& o : result.objects) {
    EXPECT_EQ(o.result.label, o.truth) << o.index << ": " << o.result.reason;
    ASSERT_EQ(static_cast<int>(o.views.size()), o.result.views_seen);
    // the last view taken is the one that read; every earlier one says why it did not
    EXPECT_EQ(o.views.back().reason.rfind("read (", 0), 0u) << o.views.back().reason;
    for (std::size_t k = 0; k + 1 < o.views.size(); ++k) {
      EXPECT_TRUE(o.views[k].label.empty()) << o.views[k].reason;
      EXPECT_NE(o.views[k].reason.rfind("read (", 0), 0u);
    }
    for (const EvaluatedView& v : o.views) {
      EXPECT_GE(v.tag_off_deg, 0.0);
      EXPECT_LE(v.tag_off_deg, 60.5);  // three tags: one within 60 degrees at any angle
      EXPECT_NEAR(v.module_px, 4.5, 0.2);
    }
  }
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
