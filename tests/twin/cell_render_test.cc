// The cell's cameras render headless, upright, and show the tags well enough to decode.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <span>
#include <string>

#include "perception/defect_inspector.h"
#include "tests/mujoco_fixture.h"
#include "twin/cell.h"
#include "twin/egl_context.h"
#include "twin/mujoco_handles.h"
#include "twin/offscreen_renderer.h"
#include "twin/physics_loop.h"

namespace conchrc::twin {
namespace {

const Cell& DefaultCell() {
  static const Cell* cell = new Cell(Cell::Build(LoadCellConfig(DefaultCellPath())));
  return *cell;
}

// Pixel (column, row from the top) where a world point appears in a MuJoCo camera: the camera
// looks along its -z with +y up; fovy is vertical.
cv::Point2d Project(const mjModel& m, const mjData& d, int camera, const Eigen::Vector3d& world,
                    int width, int height) {
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> rotation(d.cam_xmat +
                                                                                9 * camera);
  const Eigen::Vector3d position(d.cam_xpos + 3 * camera);
  const Eigen::Vector3d local = rotation.transpose() * (world - position);
  const double focal = 0.5 * height / std::tan(0.5 * m.cam_fovy[camera] * M_PI / 180.0);
  return {0.5 * width + focal * local.x() / -local.z(),
          0.5 * height - focal * local.y() / -local.z()};
}

// Holds object `index` 0.3 m in front of the inspection camera (control::kPresentingDistance),
// its axis across the image and a tag (object +x) towards the camera, as the right arm presents
// it during `check object status` (nearer, the two rows of tags towards the ends fall outside
// the 20 degree view); every other object is parked far away. Kinematics not recomputed.
void PresentToInspectionCamera(const Cell& cell, const mjModel& m, mjData* d, std::size_t index) {
  const int camera = cell.CameraId("inspection_camera");
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> rotation(d->cam_xmat +
                                                                                9 * camera);
  const Eigen::Vector3d position(d->cam_xpos + 3 * camera);
  const Eigen::Vector3d at = position + rotation * Eigen::Vector3d(0, 0, -0.3);
  Eigen::Matrix3d pose;
  pose.col(0) = rotation.col(2);  // object x: towards the camera
  pose.col(2) = rotation.col(0);  // object axis: along the image rows
  pose.col(1) = pose.col(2).cross(pose.col(0));
  const Eigen::Quaterniond q(pose);
  for (const CellObject& other : cell.objects()) d->qpos[m.jnt_qposadr[other.joint] + 2] = -5.0;
  const int adr = m.jnt_qposadr[cell.objects()[index].joint];
  d->qpos[adr + 0] = at.x();
  d->qpos[adr + 1] = at.y();
  d->qpos[adr + 2] = at.z();
  d->qpos[adr + 3] = q.w();
  d->qpos[adr + 4] = q.x();
  d->qpos[adr + 5] = q.y();
  d->qpos[adr + 6] = q.z();
}

class CellRenderTest : public testing::MujocoTest {};

TEST_F(CellRenderTest, EveryCameraRendersAnUprightNonEmptyImage) {
  const Cell& cell = DefaultCell();
  PhysicsLoop loop(cell);
  mj_forward(&loop.model(), loop.data());
  EglContext context;
  OffscreenRenderer renderer(context, loop.cell().render_model());
  // The table top's centre is in view of the table, head and inspection cameras; the youBot
  // in the overview. Its colour where the projection puts it proves the image is not flipped.
  const Eigen::Vector3d table_top(cell.config().table_position.x() - 0.15,
                                  cell.config().table_position.y() - 0.2,
                                  cell.config().table_size.z());
  const int youbot = cell.BodyId("base_link");
  const Eigen::Vector3d youbot_base(loop.data()->xpos + 3 * youbot);
  const Eigen::Vector3d operator_chest = cell.config().human.position + Eigen::Vector3d(0, 0, 1.2);
  for (const std::string& name : cell.CameraNames()) {
    if (name == "left_hand_camera" || name == "right_hand_camera") continue;  // see the floor
    const int width = 320, height = 240;
    const Frame frame = renderer.Render(loop.data(), name, width, height);
    cv::Scalar mean, deviation;
    cv::meanStdDev(frame.bgr, mean, deviation);
    EXPECT_GT(deviation[0] + deviation[1] + deviation[2], 10.0) << name << " looks uniform";
    const bool overview = name == "overview";
    const bool head = name == "head_camera";
    const Eigen::Vector3d target = overview ? youbot_base : head ? operator_chest : table_top;
    const cv::Point2d pixel =
        Project(loop.model(), *loop.data(), cell.CameraId(name), target, width, height);
    ASSERT_GE(pixel.x, 0) << name;
    ASSERT_LT(pixel.x, width) << name;
    ASSERT_GE(pixel.y, 0) << name;
    ASSERT_LT(pixel.y, height) << name;
    const cv::Vec3b bgr =
        frame.bgr.at<cv::Vec3b>(static_cast<int>(pixel.y), static_cast<int>(pixel.x));
    if (overview) {
      // youBot orange: red well above blue.
      EXPECT_GT(bgr[2], bgr[0] + 60) << name << " at " << pixel;
    } else if (head) {
      // the operator's blue shirt
      EXPECT_GT(bgr[0], bgr[2]) << name << " at " << pixel;
    } else {
      // table brown (0.55 0.4 0.28): red above green above blue.
      EXPECT_GT(bgr[2], bgr[1]) << name << " at " << pixel;
      EXPECT_GT(bgr[1], bgr[0]) << name << " at " << pixel;
    }
  }
}

// Cell::model() holds 8x8 stand-ins for the object textures; its render_model() uploads the
// full images from the PNG assets: every camera's pixels and depth must be those of the model
// compiled from the full files, and without the upload the held object must look different.
TEST_F(CellRenderTest, RenderModelDrawsThePixelsOfTheFullCompile) {
  const Cell& cell = DefaultCell();
  const AssembledCell assembled = cell.Assemble();
  Vfs vfs;
  for (const auto& [name, bytes] : assembled.assets) {
    vfs.AddFile(name, std::as_bytes(std::span<const unsigned char>(bytes.data(), bytes.size())));
  }
  vfs.AddFile("cell.xml", assembled.mjcf);
  const MjModelPtr full = LoadModel(vfs, "cell.xml", "the assembled cell");
  MjDataPtr data = cell.MakeHomeData();
  PresentToInspectionCamera(cell, cell.model(), data.get(), 0);
  mj_forward(&cell.model(), data.get());
  EglContext context;
  OffscreenRenderer uploaded(context, cell.render_model(), 320, 240);
  OffscreenRenderer reference(context, *full, 320, 240);
  OffscreenRenderer stand_ins(context, cell.model(), 320, 240);
  for (const std::string& name : cell.CameraNames()) {
    const Frame a = uploaded.Render(data.get(), name, 320, 240, /*with_depth=*/true);
    const Frame b = reference.Render(data.get(), name, 320, 240, /*with_depth=*/true);
    EXPECT_EQ(cv::norm(a.bgr, b.bgr, cv::NORM_INF), 0.0) << name;
    EXPECT_EQ(cv::norm(a.depth, b.depth, cv::NORM_INF), 0.0) << name;
  }
  const Frame grey = stand_ins.Render(data.get(), "inspection_camera", 320, 240);
  const Frame wood = uploaded.Render(data.get(), "inspection_camera", 320, 240);
  EXPECT_GT(cv::norm(grey.bgr, wood.bgr, cv::NORM_L1), 320.0 * 240.0);  // > 1 level a pixel
}

TEST_F(CellRenderTest, TagOnACylinderUnderTheInspectionCameraDecodesToItsPayload) {
  const Cell& cell = DefaultCell();
  PhysicsLoop loop(cell);
  const mjModel& m = loop.model();
  mj_forward(&m, loop.data());
  EglContext context;
  OffscreenRenderer renderer(context, cell.render_model());
  for (std::size_t i = 0; i < cell.objects().size(); ++i) {
    const CellObject& object = cell.objects()[i];
    mjData* d = loop.data();
    PresentToInspectionCamera(cell, m, d, i);
    mj_forward(&m, d);
    perception::DefectInspector inspector;
    for (int view = 0; view < 4 && !inspector.Done(); ++view) {
      const Frame frame = renderer.Render(d, "inspection_camera", 640, 480);
      inspector.AddView(frame.bgr, view);
      cv::imwrite("/tmp/insp_" + object.name + ".png", frame.bgr);
    }
    const perception::InspectionResult result = inspector.Result();
    EXPECT_EQ(result.label, object.label) << object.name << ": " << result.reason;
    if (object.label != perception::InspectionLabel::kNa) {
      EXPECT_GE(result.confidence, 0.7) << object.name;
    }
    // The answer must come from reading the tag, an NA tag included (na is also the answer
    // when nothing decodes).
    bool read = false;
    for (const perception::InspectionView& view : inspector.views()) {
      for (const perception::QrSymbol& symbol : view.symbols)
        read = read || symbol.payload == perception::Payload(object.label);
    }
    EXPECT_TRUE(read) << object.name << ": no view decoded " << perception::Payload(object.label);
  }
}

}  // namespace
}  // namespace conchrc::twin
