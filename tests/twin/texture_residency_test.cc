// A renderer of the cell holds the full image of an object's texture only while a frame may show
// the object, a few beyond: the pictures stay those of the full compile while its texture memory
// stops growing with the object count.
#include "twin/texture_residency.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <opencv2/core.hpp>
#include <span>
#include <string>

#include "tests/mujoco_fixture.h"
#include "twin/cell.h"
#include "twin/egl_context.h"
#include "twin/mujoco_handles.h"
#include "twin/offscreen_renderer.h"

namespace conchrc::twin {
namespace {

// The shipped cell with 12 objects: three times the default run's.
const Cell& TwelveObjectCell() {
  static const Cell* cell = [] {
    CellConfig config = LoadCellConfig(DefaultCellPath());
    config.objects.count = 12;
    config.objects.labels.clear();
    return new Cell(Cell::Build(config));
  }();
  return *cell;
}

// The same cell compiled from its full files, each texture image its own.
MjModelPtr FullCompile(const Cell& cell) {
  const AssembledCell assembled = cell.Assemble();
  Vfs vfs;
  for (const auto& [name, bytes] : assembled.assets) {
    vfs.AddFile(name, std::as_bytes(std::span<const unsigned char>(bytes.data(), bytes.size())));
  }
  vfs.AddFile("cell.xml", assembled.mjcf);
  return LoadModel(vfs, "cell.xml", "the assembled cell");
}

// Puts object `index` at `lateral` metres to the right of the inspection camera's axis, 0.3 m in
// front of it; the others stay where the data has them.
void PlaceBeforeInspectionCamera(const Cell& cell, const mjModel& m, mjData* d, std::size_t index,
                                 double lateral) {
  const int camera = cell.CameraId("inspection_camera");
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> rotation(d->cam_xmat +
                                                                                9 * camera);
  const Eigen::Vector3d position(d->cam_xpos + 3 * camera);
  const Eigen::Vector3d at = position + rotation * Eigen::Vector3d(lateral, 0, -0.3);
  const int adr = m.jnt_qposadr[cell.objects()[index].joint];
  for (int i = 0; i < 3; ++i) d->qpos[adr + i] = at[i];
}

class TextureResidencyTest : public testing::MujocoTest {};

// Every camera of the 12-object cell, at home (the objects in the warehouse) and with objects
// swept across the inspection camera's view through both edges, at two aspect ratios: the
// pixels and depth are the full compile's, while no more full images are held than the frame
// needs or the budget keeps.
TEST_F(TextureResidencyTest, PixelsAreTheFullCompilesWithAFewImagesResident) {
  const Cell& cell = TwelveObjectCell();
  ASSERT_EQ(cell.objects().size(), 12u);
  const MjModelPtr full = FullCompile(cell);
  MjDataPtr data = cell.MakeHomeData();
  mj_forward(&cell.model(), data.get());
  EglContext context;
  OffscreenRenderer lazy(context, cell.render_model(), 320, 240);
  OffscreenRenderer reference(context, *full, 320, 240);
  ASSERT_NE(lazy.textures(), nullptr);
  EXPECT_EQ(reference.textures(), nullptr);
  EXPECT_EQ(lazy.textures()->resident(), 0);  // nothing before the first frame

  const auto same = [&](const std::string& camera, int width, int height, const std::string& what) {
    const Frame a = lazy.Render(data.get(), camera, width, height, /*with_depth=*/true);
    const Frame b = reference.Render(data.get(), camera, width, height, /*with_depth=*/true);
    EXPECT_EQ(cv::norm(a.bgr, b.bgr, cv::NORM_INF), 0.0) << camera << ", " << what;
    EXPECT_EQ(cv::norm(a.depth, b.depth, cv::NORM_INF), 0.0) << camera << ", " << what;
  };
  for (const std::string& camera : cell.CameraNames()) same(camera, 320, 240, "home");
  const std::int64_t home_uploads = lazy.textures()->uploads();

  // Half the view's width at 0.3 m is about 5 cm (20 degrees of fovy at 4:3); an object's radius
  // is 3 cm: from -12 to +12 cm it enters, crosses and leaves, with frames across both edges.
  int shown = 0;
  for (std::size_t index : {std::size_t{3}, std::size_t{8}}) {
    for (double lateral = -0.12; lateral <= 0.12 + 1e-9; lateral += 0.015) {
      PlaceBeforeInspectionCamera(cell, cell.model(), data.get(), index, lateral);
      mj_forward(&cell.model(), data.get());
      same("inspection_camera", 320, 240,
           "object " + std::to_string(index) + " at " + std::to_string(lateral) + " m");
      same("inspection_camera", 320, 100, "wide view");
      ++shown;
      EXPECT_LE(lazy.textures()->resident(), TextureResidency::kDefaultBudget + 1);
    }
    data = cell.MakeHomeData();  // the object goes back to the warehouse
  }
  EXPECT_GT(shown, 0);
  // The inspection camera sees no warehouse object: each swept object was uploaded at most a few
  // times, not once per frame.
  EXPECT_LE(lazy.textures()->uploads() - home_uploads, 4);
}

// Ten objects shown one after another to the inspection camera: once the budget is full, each
// new one gives the least recently shown image back, so residency stays at the budget; showing
// an object again uploads it again and draws it as before.
TEST_F(TextureResidencyTest, TheLeastRecentlyShownImagesAreGivenBackBeyondTheBudget) {
  const Cell& cell = TwelveObjectCell();
  const MjModelPtr full = FullCompile(cell);
  EglContext context;
  OffscreenRenderer lazy(context, cell.render_model(), 160, 120);
  OffscreenRenderer reference(context, *full, 160, 120);
  for (std::size_t index = 0; index < 10; ++index) {
    MjDataPtr data = cell.MakeHomeData();
    PlaceBeforeInspectionCamera(cell, cell.model(), data.get(), index, 0.0);
    mj_forward(&cell.model(), data.get());
    lazy.Render(data.get(), "inspection_camera", 160, 120);
    EXPECT_LE(lazy.textures()->resident(), TextureResidency::kDefaultBudget) << index;
  }
  EXPECT_EQ(lazy.textures()->resident(), TextureResidency::kDefaultBudget);
  const std::int64_t before = lazy.textures()->uploads();
  MjDataPtr data = cell.MakeHomeData();
  PlaceBeforeInspectionCamera(cell, cell.model(), data.get(), 0, 0.0);
  mj_forward(&cell.model(), data.get());
  const Frame again = lazy.Render(data.get(), "inspection_camera", 160, 120);
  const Frame expected = reference.Render(data.get(), "inspection_camera", 160, 120);
  EXPECT_EQ(lazy.textures()->uploads(), before + 1);
  EXPECT_EQ(cv::norm(again.bgr, expected.bgr, cv::NORM_INF), 0.0);
}

}  // namespace
}  // namespace conchrc::twin
