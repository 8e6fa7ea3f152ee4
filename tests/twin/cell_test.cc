#include "twin/cell.h"

#include <gtest/gtest.h>
#include <mujoco/mjxmacro.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include "tests/mujoco_fixture.h"
#include "twin/cell_assembly.h"
#include "twin/cell_config.h"
#include "twin/cell_textures.h"
#include "twin/mujoco_handles.h"
#include "twin/physics_loop.h"

namespace conchrc::twin {
namespace {

// One compiled default cell for the whole suite: assembling it costs a few hundred ms.
const Cell& DefaultCell() {
  static const Cell* cell = new Cell(Cell::Build(LoadCellConfig(DefaultCellPath())));
  return *cell;
}

class CellTest : public testing::MujocoTest {};

struct ReferenceFrame {
  std::string robot, link, pose;
  Eigen::Vector3d position;
};

std::vector<ReferenceFrame> ReadReferenceFrames() {
  std::ifstream file(std::string(CONCHRC_TEST_DATA_DIR) + "/models/reference_frames.txt");
  std::vector<ReferenceFrame> frames;
  std::string line;
  while (std::getline(file, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    ReferenceFrame frame;
    fields >> frame.robot >> frame.link >> frame.pose >> frame.position.x() >> frame.position.y() >>
        frame.position.z();
    if (fields) frames.push_back(frame);
  }
  return frames;
}

Eigen::Vector3d BodyPosition(const mjData& d, int body) {
  return {d.xpos[3 * body], d.xpos[3 * body + 1], d.xpos[3 * body + 2]};
}

TEST_F(CellTest, CompilesWithBothRobotsTheOperatorAndTheObjects) {
  const Cell& cell = DefaultCell();
  const mjModel& m = cell.model();
  EXPECT_EQ(cell.robots().size(), 3u);  // baxter, youbot, operator
  EXPECT_EQ(cell.objects().size(), 4u);
  EXPECT_GE(cell.home_key(), 0);
  for (const char* camera : {"head_camera", "inspection_camera", "overview", "table_top"}) {
    EXPECT_GE(cell.CameraId(camera), 0) << camera;
  }
  EXPECT_GE(cell.SensorId("operator_wrist_acc"), 0);
  EXPECT_GE(cell.SensorId("operator_wrist_gyro"), 0);
  // Every object can be held by each gripper and each operator hand.
  for (int object = 0; object < 4; ++object) {
    for (const char* site : {"left_gripper_site", "right_gripper_site", "youbot_gripper_site",
                             "operator_right_hand_site"}) {
      const int weld = cell.WeldId(site, object);
      ASSERT_GE(weld, 0) << site;
      EXPECT_EQ(m.eq_active[weld], 0);
    }
  }
}

TEST_F(CellTest, BaxterHasItsJointsRangesAndServos) {
  const Cell& cell = DefaultCell();
  const mjModel& m = cell.model();
  const CellRobot& baxter = cell.robot("baxter");
  // 2 x 7 arm joints, head pan, 2 x 2 fingers.
  EXPECT_EQ(baxter.joints.size(), 19u);
  const std::map<std::string, std::pair<double, double>> ranges = {
      {"s0", {-1.70168, 1.70168}}, {"s1", {-2.147, 1.047}}, {"e0", {-3.05418, 3.05418}},
      {"e1", {-0.05, 2.618}},      {"w0", {-3.059, 3.059}}, {"w1", {-1.5708, 2.094}},
      {"w2", {-3.059, 3.059}}};
  for (const char* side : {"left_", "right_"}) {
    for (const auto& [joint, range] : ranges) {
      const int id = cell.JointId(side + joint);
      ASSERT_GE(id, 0) << side << joint;
      EXPECT_NEAR(m.jnt_range[2 * id], range.first, 1e-6) << side << joint;
      EXPECT_NEAR(m.jnt_range[2 * id + 1], range.second, 1e-6) << side << joint;
      EXPECT_GE(cell.ActuatorId(side + joint), 0);
    }
    EXPECT_GE(cell.JointId(std::string(side) + "gripper_l_finger_joint"), 0);
    EXPECT_GE(cell.JointId(std::string(side) + "gripper_r_finger_joint"), 0);
  }
  EXPECT_GE(cell.JointId("head_pan"), 0);
}

TEST_F(CellTest, YoubotHasAHolonomicBaseArmAndGripper) {
  const Cell& cell = DefaultCell();
  const mjModel& m = cell.model();
  EXPECT_EQ(m.jnt_type[cell.JointId("base_x")], mjJNT_SLIDE);
  EXPECT_EQ(m.jnt_type[cell.JointId("base_y")], mjJNT_SLIDE);
  EXPECT_EQ(m.jnt_type[cell.JointId("base_theta")], mjJNT_HINGE);
  EXPECT_EQ(m.jnt_bodyid[cell.JointId("base_x")], m.jnt_bodyid[cell.JointId("base_theta")]);
  for (int i = 1; i <= 5; ++i) {
    EXPECT_GE(cell.ActuatorId("arm_joint_" + std::to_string(i)), 0);
  }
  EXPECT_NEAR(m.jnt_range[2 * cell.JointId("arm_joint_3")], -5.18363, 1e-5);
  EXPECT_GE(cell.JointId("gripper_finger_joint_l"), 0);
  EXPECT_GE(cell.JointId("gripper_finger_joint_r"), 0);
}

TEST_F(CellTest, ForwardKinematicsMatchesTheRobotFacts) {
  const Cell& cell = DefaultCell();
  const mjModel& m = cell.model();
  MjDataPtr d = MakeData(m);  // qpos0: every robot joint at 0
  // The candle pose for the youBot.
  const double candle[] = {2.96706, 1.13446, -2.54818, 1.78896, 2.92343};
  for (int i = 0; i < 5; ++i) {
    d->qpos[m.jnt_qposadr[cell.JointId("arm_joint_" + std::to_string(i + 1))]] = candle[i];
  }
  mj_forward(&m, d.get());
  const int torso = cell.BodyId("base");
  const int youbot_base = cell.BodyId("base_link");
  ASSERT_GE(torso, 0);
  ASSERT_GE(youbot_base, 0);
  const std::vector<ReferenceFrame> frames = ReadReferenceFrames();
  ASSERT_GE(frames.size(), 20u);
  for (const ReferenceFrame& frame : frames) {
    const int body = cell.BodyId(frame.link);
    ASSERT_GE(body, 0) << frame.link;
    const int root = frame.robot == "baxter" ? torso : youbot_base;
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> rotation(d->xmat +
                                                                                  9 * root);
    const Eigen::Vector3d local =
        rotation.transpose() * (BodyPosition(*d, body) - BodyPosition(*d, root));
    EXPECT_LT((local - frame.position).norm(), 0.005)
        << frame.robot << " " << frame.link << ": twin " << local.transpose() << ", facts "
        << frame.position.transpose();
  }
  // Baxter's torso frame stands 0.93 m above the floor.
  EXPECT_NEAR(d->xpos[3 * torso + 2], 0.93, 1e-9);
}

TEST_F(CellTest, EveryRobotRestsAtHomeForTenSeconds) {
  const Cell& cell = DefaultCell();
  PhysicsLoop loop(cell);
  const mjModel& m = cell.model();
  std::vector<double> home(loop.data()->qpos, loop.data()->qpos + m.nq);
  ASSERT_TRUE(loop.StepFor(10.0)) << loop.warnings();
  for (const CellRobot& robot : cell.robots()) {
    for (const int joint : robot.joints) {
      const int adr = m.jnt_qposadr[joint];
      const double tolerance = m.jnt_type[joint] == mjJNT_SLIDE ? 0.001 : 0.001;
      EXPECT_NEAR(loop.data()->qpos[adr], home[static_cast<std::size_t>(adr)], tolerance)
          << robot.name << " " << mj_id2name(&m, mjOBJ_JOINT, joint);
    }
  }
  // The tagged objects stay where they were placed.
  for (const CellObject& object : cell.objects()) {
    const Eigen::Vector3d position = BodyPosition(*loop.data(), object.body);
    EXPECT_LT((position - object.home_position).norm(), 0.002) << object.name;
  }
}

TEST_F(CellTest, ExportedMjcfReloadsWithTheSameStructure) {
  const Cell& cell = DefaultCell();
  const std::string directory =
      (std::filesystem::temp_directory_path() / "conchrc_cell_export_test").string();
  std::filesystem::remove_all(directory);
  cell.Export(directory);
  MjModelPtr reloaded = LoadModelFromFile(directory + "/cell.xml");
  EXPECT_EQ(reloaded->nbody, cell.model().nbody);
  EXPECT_EQ(reloaded->njnt, cell.model().njnt);
  EXPECT_EQ(reloaded->nu, cell.model().nu);
  EXPECT_EQ(reloaded->ntex, cell.model().ntex);
  std::filesystem::remove_all(directory);
}

// What the assembled cell compiles to with its full texture files: what Cell::model() stood for
// before its stand-ins, and what its renderers must draw.
MjModelPtr CompileWithFullTextures(const Cell& cell) {
  const AssembledCell assembled = cell.Assemble();
  Vfs vfs;
  for (const auto& [name, bytes] : assembled.assets) {
    vfs.AddFile(name, std::as_bytes(std::span<const unsigned char>(bytes.data(), bytes.size())));
  }
  vfs.AddFile("cell.xml", assembled.mjcf);
  return LoadModel(vfs, "cell.xml", "the assembled cell");
}

// Physics, the controllers and the predictor's copies read model(): it must be the full compile
// in every array but the texture images, or they would simulate another cell (Cell::Build gives
// its force-limited servos their exact saturation after compiling, as it does here).
TEST_F(CellTest, ModelIsTheFullCompileButItsTextureImages) {
  const MjModelPtr full = CompileWithFullTextures(DefaultCell());
  MoveServoDampingIntoJoints(full.get());
  const mjModel& a = *full;
  const mjModel& b = DefaultCell().model();
  EXPECT_LT(b.ntexdata, a.ntexdata / 20);  // the floor's checker stays
  EXPECT_EQ(std::memcmp(&a.opt, &b.opt, sizeof(mjOption)), 0);
  // the size fields and arrays of mjxmacro.h, compared one by one
#define X(name) [[maybe_unused]] const int name = a.name;
  MJMODEL_INTS
#undef X
  std::vector<std::string> differing;
#define X(type, name, rows, columns)                                                    \
  if (a.rows != b.rows || std::memcmp(a.name, b.name,                                   \
                                      sizeof(type) * static_cast<std::size_t>(a.rows) * \
                                          static_cast<std::size_t>(columns)) != 0) {    \
    differing.push_back(#name);                                                         \
  }
  MJMODEL_POINTERS
#undef X
  const std::vector<std::string> textures = {"tex_height", "tex_width", "tex_adr", "tex_rgb"};
  EXPECT_EQ(differing, textures);
}

// A renderer uploads textures() in place of model()'s stand-ins: each object texture's image is
// the full compile's, byte for byte and of its size; the floor's checker is model()'s own.
TEST_F(CellTest, TexturesAreTheFullCompilesImages) {
  const Cell& cell = DefaultCell();
  const MjModelPtr full = CompileWithFullTextures(cell);
  int images = 0;
  for (int id = 0; id < full->ntex; ++id) {
    const std::optional<TextureImage> image = cell.textures().Image(id);
    if (!image) {
      const std::size_t size = 3 * static_cast<std::size_t>(full->tex_width[id]) *
                               static_cast<std::size_t>(full->tex_height[id]);
      ASSERT_EQ(cell.model().tex_width[id], full->tex_width[id]) << "texture " << id;
      ASSERT_EQ(cell.model().tex_height[id], full->tex_height[id]) << "texture " << id;
      EXPECT_EQ(std::memcmp(cell.model().tex_rgb + cell.model().tex_adr[id],
                            full->tex_rgb + full->tex_adr[id], size),
                0)
          << "texture " << id;
      continue;
    }
    ++images;
    ASSERT_EQ(image->width, full->tex_width[id]) << "texture " << id;
    ASSERT_EQ(image->height, full->tex_height[id]) << "texture " << id;
    ASSERT_EQ(image->rgb.size(),
              3 * static_cast<std::size_t>(image->width) * static_cast<std::size_t>(image->height));
    EXPECT_EQ(std::memcmp(image->rgb.data(), full->tex_rgb + full->tex_adr[id], image->rgb.size()),
              0)
        << "texture " << id;
  }
  EXPECT_EQ(images, static_cast<int>(cell.objects().size()));
  EXPECT_FALSE(cell.textures().Image(full->ntex).has_value());
}

// The physics loop steps a copy of model(), stand-ins and all; renderers take render_model()
// with the loop's data (CellRenderTest, the inspection station).
TEST_F(CellTest, PhysicsLoopStepsTheCellsModel) {
  const PhysicsLoop loop(DefaultCell());
  EXPECT_EQ(loop.model().ntexdata, DefaultCell().model().ntexdata);
  EXPECT_EQ(loop.model().nq, DefaultCell().model().nq);
  EXPECT_EQ(DefaultCell().render_model().model, &DefaultCell().model());
  EXPECT_EQ(DefaultCell().render_model().textures, &DefaultCell().textures());
}

TEST_F(CellTest, ObjectPlacementFollowsTheSeed) {
  CellConfig config = LoadCellConfig(DefaultCellPath());
  const Cell first = Cell::Build(config);
  const Cell same = Cell::Build(config);
  config.objects.seed = 2;
  const Cell other = Cell::Build(config);
  EXPECT_EQ(first.objects()[0].home_position, same.objects()[0].home_position);
  EXPECT_NE(first.objects()[0].home_position, other.objects()[0].home_position);
  EXPECT_EQ(first.ModelHash(), same.ModelHash());
  for (const CellObject& object : first.objects()) {
    EXPECT_LE(std::abs(object.home_position.x() - config.warehouse_center.x()),
              config.warehouse_size.x() / 2);
  }
}

TEST_F(CellTest, ImpossibleObjectCountIsAClearError) {
  CellConfig config = LoadCellConfig(DefaultCellPath());
  config.objects.count = 30;
  config.objects.labels.clear();
  config.objects.min_separation = 1.0;
  try {
    Cell::Build(config);
    FAIL();
  } catch (const CellConfigError& error) {
    EXPECT_NE(std::string(error.what()).find("objects.count"), std::string::npos);
  }
}

// The cell keeps no PNG face (1.1 MB an object): a renderer's full image of an object is made
// again from its recipe, pixel for pixel what MuJoCo decodes from the face files an export writes.
TEST_F(CellTest, ObjectImagesAreMadeAgainAsTheirPngFacesDecode) {
  const Cell& cell = DefaultCell();
  const AssembledCell assembled = cell.Assemble();
  EXPECT_EQ(assembled.mjcf, cell.mjcf());
  EXPECT_EQ(assembled.assets.size(), 6 * cell.objects().size());
  for (const CellObject& object : cell.objects()) {
    const int id = mj_name2id(&cell.model(), mjOBJ_TEXTURE, (object.name + "_tex").c_str());
    ASSERT_TRUE(cell.textures().HasImage(id));
    const std::optional<TextureImage> image = cell.textures().Image(id);
    ASSERT_TRUE(image.has_value());
    std::vector<unsigned char> decoded;
    for (const char* face : {"px", "nx", "py", "ny", "pz", "nz"}) {
      const std::string file = object.name + "_" + face + ".png";
      const TextureImage png = DecodePngRgb(assembled.assets.at(file), file);
      decoded.insert(decoded.end(), png.rgb.begin(), png.rgb.end());
    }
    EXPECT_EQ(image->width, 512);
    EXPECT_EQ(image->height, 6 * 512);
    EXPECT_TRUE(image->rgb == decoded) << object.name;
  }
}

// A camera on a body no robot has was dropped without a word (issue 20).
TEST_F(CellTest, ACameraOnAnUnknownBodyIsAnError) {
  CellConfig config = LoadCellConfig(DefaultCellPath());
  CameraConfig camera;
  camera.name = "extra_camera";
  camera.body = "no_such_link";
  camera.position = Eigen::Vector3d(0, 0, 1);
  camera.look_at = Eigen::Vector3d(1, 0, 1);
  config.cameras.push_back(camera);
  try {
    Cell::Build(config);
    FAIL();
  } catch (const CellConfigError& error) {
    EXPECT_NE(std::string(error.what()).find("].body: no body 'no_such_link'"), std::string::npos)
        << error.what();
  }
}

TEST_F(CellTest, MissingUrdfNamesTheFile) {
  CellConfig config = LoadCellConfig(DefaultCellPath());
  config.robots[0].urdf = "no_such_robot.urdf";
  try {
    Cell::Build(config);
    FAIL();
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("no_such_robot.urdf"), std::string::npos);
  }
}

// The operator lets an object go 15 cm above a box's rim (twin/operator_behaviours.cc): it falls
// 0.7 m to the bottom at about 3.7 m/s, 7 mm per 2 ms step. It must stay in the box at any
// tilt: through a 1 cm bottom it could pass, and the solver pushed it out through a wall
// (campaign seed 1197).
TEST_F(CellTest, AnObjectDroppedIntoABoxFromAboveTheRimStaysInIt) {
  const Cell& cell = DefaultCell();
  const mjModel& m = cell.model();
  const BoxConfig& box = cell.config().boxes.front();
  const CellObject& object = cell.objects().front();
  for (const double tilt_deg : {0.0, 30.0, 60.0, 90.0, 120.0, 150.0, 180.0}) {
    for (const double offset : {-0.05, 0.0, 0.05}) {
      MjDataPtr data = cell.MakeHomeData();
      double* q = data->qpos + m.jnt_qposadr[object.joint];
      const double half = tilt_deg * M_PI / 360.0;
      const double pose[7] = {box.position.x() + offset,
                              box.position.y() - offset,
                              box.size.z() + 0.15,
                              std::cos(half),
                              std::sin(half),
                              0,
                              0};
      std::copy(pose, pose + 7, q);
      for (int step = 0; step < 750; ++step) mj_step(&m, data.get());  // 1.5 s
      const Eigen::Vector3d p = BodyPosition(*data, object.body);
      EXPECT_LT(std::abs(p.x() - box.position.x()), box.size.x() / 2)
          << "tilt " << tilt_deg << " deg, offset " << offset << ": at " << p.transpose();
      EXPECT_LT(std::abs(p.y() - box.position.y()), box.size.y() / 2)
          << "tilt " << tilt_deg << " deg, offset " << offset << ": at " << p.transpose();
      EXPECT_GT(p.z(), box.position.z())
          << "tilt " << tilt_deg << " deg, offset " << offset << ": at " << p.transpose();
    }
  }
}

}  // namespace
}  // namespace conchrc::twin
