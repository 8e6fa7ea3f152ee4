// The cell's cameras render headless, upright, and show the tags well enough to decode.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "perception/defect_inspector.h"
#include "tests/mujoco_fixture.h"
#include "twin/cell.h"
#include "twin/egl_context.h"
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

class CellRenderTest : public testing::MujocoTest {};

TEST_F(CellRenderTest, EveryCameraRendersAnUprightNonEmptyImage) {
  const Cell& cell = DefaultCell();
  PhysicsLoop loop(cell);
  mj_forward(&loop.model(), loop.data());
  EglContext context;
  OffscreenRenderer renderer(context, loop.cell().model());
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

TEST_F(CellRenderTest, TagOnACylinderUnderTheInspectionCameraDecodesToItsPayload) {
  const Cell& cell = DefaultCell();
  PhysicsLoop loop(cell);
  const mjModel& m = loop.model();
  mj_forward(&m, loop.data());
  const int camera = cell.CameraId("inspection_camera");
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> rotation(
      loop.data()->cam_xmat + 9 * camera);
  const Eigen::Vector3d position(loop.data()->cam_xpos + 3 * camera);
  EglContext context;
  OffscreenRenderer renderer(context, cell.model());  // textured (twin/physics_loop.h)
  for (std::size_t i = 0; i < cell.objects().size(); ++i) {
    const CellObject& object = cell.objects()[i];
    // Hold the object 0.3 m in front of the camera (control::kPresentingDistance), its axis
    // across the image and a tag (object +x) towards the camera, as the right arm presents it
    // during `check object status` (nearer, the two rows of tags towards the ends fall outside
    // the 20 degree view).
    const Eigen::Vector3d at = position + rotation * Eigen::Vector3d(0, 0, -0.3);
    Eigen::Matrix3d pose;
    pose.col(0) = rotation.col(2);  // object x: towards the camera
    pose.col(2) = rotation.col(0);  // object axis: along the image rows
    pose.col(1) = pose.col(2).cross(pose.col(0));
    const Eigen::Quaterniond q(pose);
    mjData* d = loop.data();
    const int adr = m.jnt_qposadr[object.joint];
    // Park every object far away, then place this one.
    for (const CellObject& other : cell.objects()) {
      const int other_adr = m.jnt_qposadr[other.joint];
      d->qpos[other_adr + 2] = -5.0;
    }
    d->qpos[adr + 0] = at.x();
    d->qpos[adr + 1] = at.y();
    d->qpos[adr + 2] = at.z();
    d->qpos[adr + 3] = q.w();
    d->qpos[adr + 4] = q.x();
    d->qpos[adr + 5] = q.y();
    d->qpos[adr + 6] = q.z();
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
