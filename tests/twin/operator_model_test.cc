// The simulated operator in the real cell: each behaviour completes and moves the body where
// intended, a held object follows the hand and is released where it is put down, the watch reads
// 1 g at rest, one seed gives one run, and the operator's loop does not allocate.
#include "twin/operator_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <random>
#include <vector>

#include "tests/control/allocation_counter.h"
#include "tests/mujoco_fixture.h"
#include "twin/cell.h"
#include "twin/imu_sampler.h"
#include "twin/operator_body.h"
#include "twin/physics_loop.h"

namespace conchrc::twin {
namespace {

constexpr double kPi = 3.14159265358979323846;

class OperatorModelTest : public conchrc::testing::MujocoTest {
 protected:
  static void SetUpTestSuite() { cell_ = new Cell(Cell::Build(LoadCellConfig(DefaultCellPath()))); }
  static void TearDownTestSuite() {
    delete cell_;
    cell_ = nullptr;
  }

  void SetUp() override {
    MujocoTest::SetUp();
    loop_ = std::make_unique<PhysicsLoop>(*cell_);
    // the welds switch in the loop's own model (MuJoCo 2.2.2 keeps eq_active there)
    welds_ = MakeOperatorWelds(*cell_, loop_->mutable_model());
    op_ = &loop_->controllers().Add(std::make_unique<OperatorModel>(config_, rng_, welds_),
                                    loop_->model(), *loop_->data());
  }

  // Runs `request` to its acknowledgement (or `limit` simulated seconds).
  OperatorAck Run(const OperatorRequest& request, double limit = 30.0) {
    const StartResult start = op_->Start(request, *loop_->data());
    EXPECT_TRUE(start.accepted) << start.reason;
    const double end = loop_->time() + limit;
    while (loop_->time() < end) {
      EXPECT_TRUE(loop_->Step()) << loop_->warnings();
      if (auto ack = op_->PopAck()) return *ack;
    }
    ADD_FAILURE() << "no acknowledgement within " << limit << " s";
    return {};
  }

  // Puts object `i` upright at `position` (world, centre), at rest.
  // `lying`: on its side, the axis along the world's y
  void PlaceObject(int i, const Eigen::Vector3d& position, bool lying = false) {
    const CellObject& object = cell_->objects()[static_cast<std::size_t>(i)];
    const mjModel& m = loop_->model();
    mjData* d = loop_->data();
    const int q = m.jnt_qposadr[object.joint], v = m.jnt_dofadr[object.joint];
    for (int k = 0; k < 3; ++k) d->qpos[q + k] = position[k];
    d->qpos[q + 3] = 1, d->qpos[q + 4] = d->qpos[q + 5] = d->qpos[q + 6] = 0;
    if (lying) d->qpos[q + 3] = d->qpos[q + 4] = std::sqrt(0.5);
    for (int k = 0; k < 6; ++k) d->qvel[v + k] = 0;
    mj_forward(&m, d);
  }
  // Object `i` put on the table in front of the operator's right hand, then taken with it.
  OperatorAck TakeFromTheTable(int i) {
    PlaceObject(i, Eigen::Vector3d(1.0, 0.1, 0.8));
    loop_->StepFor(0.2);
    OperatorRequest take;
    take.behaviour = Behaviour::kTake;
    take.object = i;
    return Run(take);
  }
  // The object's axis from the vertical (up or down: a cylinder stands either way), degrees.
  double ObjectTilt(int i) const {
    const int body = cell_->objects()[static_cast<std::size_t>(i)].body;
    return std::acos(std::min(std::abs(loop_->data()->xmat[9 * body + 8]), 1.0)) * 180.0 / M_PI;
  }
  Eigen::Vector3d ObjectPosition(int i) const {
    const int body = cell_->objects()[static_cast<std::size_t>(i)].body;
    const mjData& d = *loop_->data();
    return Eigen::Vector3d(d.xpos[3 * body], d.xpos[3 * body + 1], d.xpos[3 * body + 2]);
  }

  static Cell* cell_;
  OperatorModelConfig config_;
  std::mt19937_64 rng_{7};
  OperatorWelds welds_;
  std::unique_ptr<PhysicsLoop> loop_;
  OperatorModel* op_ = nullptr;
};

Cell* OperatorModelTest::cell_ = nullptr;

TEST_F(OperatorModelTest, WalksToAPlaceAroundTheTable) {
  OperatorRequest walk;
  walk.behaviour = Behaviour::kWalk;
  walk.base = Eigen::Vector3d(1.45, 0.7, kPi / 2);
  OperatorAck ack = Run(walk);
  EXPECT_EQ(ack.result, AckResult::kDone) << ack.reason;
  Eigen::Vector3d base = op_->BasePose(*loop_->data());
  EXPECT_LT((base.head<2>() - walk.base.head<2>()).norm(), 0.02);
  EXPECT_NEAR(base.z(), walk.base.z(), 0.03);
  // about 0.7 m at ~1 m/s with turns and a reaction time: seconds, not tens of seconds
  EXPECT_GT(ack.duration, 1.0);
  EXPECT_LT(ack.duration, 6.0);
  EXPECT_GT(ack.motion_start, ack.start_time);  // a reaction time came first

  // to the other side of the table: the path goes around it, never across the table top
  walk.base = Eigen::Vector3d(0.45, -1.2, kPi / 2);
  const StartResult start = op_->Start(walk, *loop_->data());
  ASSERT_TRUE(start.accepted) << start.reason;
  double closest = 1e9;
  while (op_->busy()) {
    ASSERT_TRUE(loop_->Step()) << loop_->warnings();
    const Eigen::Vector3d here = op_->BasePose(*loop_->data());
    const double dx = std::max(std::abs(here.x() - 0.85) - 0.3, 0.0);
    const double dy = std::max(std::abs(here.y()) - 0.6, 0.0);
    closest = std::min(closest, std::hypot(dx, dy));
  }
  ack = *op_->PopAck();
  EXPECT_EQ(ack.result, AckResult::kDone) << ack.reason;
  base = op_->BasePose(*loop_->data());
  EXPECT_LT((base.head<2>() - walk.base.head<2>()).norm(), 0.02);
  EXPECT_GT(closest, 0.15);  // the body's centre stayed off the table's edge
}

// Issue 16: a step along the table's edge (from the station to the youBot's hand-over place) is
// a side step at human speed, turning on the way, not a detour round the table's corner.
TEST_F(OperatorModelTest, SideStepsAlongTheTableEdgeAtHumanSpeed) {
  const Eigen::Vector3d home = op_->BasePose(*loop_->data());
  OperatorRequest walk;
  walk.behaviour = Behaviour::kWalk;
  walk.base = Eigen::Vector3d(home.x(), home.y() + 0.4, kPi / 2);
  walk.react = false;
  const StartResult start = op_->Start(walk, *loop_->data());
  ASSERT_TRUE(start.accepted) << start.reason;
  double off_line = 0.0, fastest = 0.0;
  Eigen::Vector3d previous = home;
  while (op_->busy()) {
    ASSERT_TRUE(loop_->Step()) << loop_->warnings();
    const Eigen::Vector3d here = op_->BasePose(*loop_->data());
    off_line = std::max(off_line, std::abs(here.x() - home.x()));
    fastest = std::max(fastest, (here - previous).head<2>().norm() / loop_->model().opt.timestep);
    previous = here;
  }
  const OperatorAck ack = *op_->PopAck();
  EXPECT_EQ(ack.result, AckResult::kDone) << ack.reason;
  EXPECT_LT(off_line, 0.03);  // straight along the edge
  EXPECT_LE(fastest, 1.0);    // a side step, slower than walking
  EXPECT_GT(ack.duration, 0.5);
  EXPECT_LT(ack.duration, 2.0);  // the turn (a quarter) during the step
  EXPECT_NEAR(op_->BasePose(*loop_->data()).z(), kPi / 2, 0.03);
}

// Fitts' law: the same target width, twice the distance, a longer reach; both within the
// durations of human aimed arm movements (a few tenths of a second to about a second).
TEST_F(OperatorModelTest, AFartherReachLastsLongerAsFittsLawSays) {
  const Eigen::Vector3d hand = op_->HandPosition(*loop_->data(), Side::kRight);
  const Eigen::Vector3d base = op_->BasePose(*loop_->data());
  const Eigen::Vector3d forward(std::cos(base.z()), std::sin(base.z()), 0.0);
  std::vector<double> durations;
  for (const double distance : {0.15, 0.3}) {
    OperatorRequest retract;
    retract.behaviour = Behaviour::kRetract;
    retract.react = false;
    ASSERT_EQ(Run(retract).result, AckResult::kDone);
    OperatorRequest reach;
    reach.behaviour = Behaviour::kReach;
    reach.react = false;
    reach.point = hand + distance * forward + Eigen::Vector3d(0, 0, 0.25);
    const OperatorAck ack = Run(reach);
    ASSERT_EQ(ack.result, AckResult::kDone) << ack.reason;
    durations.push_back(ack.duration);
  }
  EXPECT_GT(durations[1], durations[0]);
  EXPECT_GT(durations[0], 0.25);
  EXPECT_LT(durations[1], 1.5);
}

TEST_F(OperatorModelTest, ReachesAPointWithEitherHand) {
  for (const Side side : {Side::kRight, Side::kLeft}) {
    OperatorRequest reach;
    reach.behaviour = Behaviour::kReach;
    reach.side = side;
    // the operator faces -x: their right hand is on the +y side
    reach.point = Eigen::Vector3d(1.1, side == Side::kRight ? 0.2 : -0.2, 0.95);
    const OperatorAck ack = Run(reach);
    EXPECT_EQ(ack.result, AckResult::kDone) << ack.reason;
    loop_->StepFor(0.3);
    EXPECT_LT((op_->HandPosition(*loop_->data(), side) - reach.point).norm(), 0.03);
  }
  // the floor: the operator squats and bends over to reach it
  OperatorRequest floor;
  floor.behaviour = Behaviour::kReach;
  floor.point = Eigen::Vector3d(1.2, 0.2, 0.1);
  const OperatorAck low = Run(floor);
  EXPECT_EQ(low.result, AckResult::kDone) << low.reason;
  loop_->StepFor(0.3);
  EXPECT_LT((op_->HandPosition(*loop_->data(), Side::kRight) - floor.point).norm(), 0.03);
  // beyond a step and a bend: rejected with the reason
  OperatorRequest far;
  far.behaviour = Behaviour::kReach;
  far.point = Eigen::Vector3d(2.6, 0.0, 0.1);
  const StartResult start = op_->Start(far, *loop_->data());
  EXPECT_FALSE(start.accepted);
  EXPECT_NE(start.reason.find("out of reach"), std::string::npos) << start.reason;
}

TEST_F(OperatorModelTest, TakesAnObjectAndPutsItDownWhereAsked) {
  OperatorAck ack = TakeFromTheTable(0);
  ASSERT_EQ(ack.result, AckResult::kDone) << ack.reason;
  EXPECT_EQ(op_->held(Side::kRight), 0);
  // carried: off the table, and it keeps its place in the hand
  const Eigen::Vector3d offset =
      ObjectPosition(0) - op_->HandPosition(*loop_->data(), Side::kRight);
  EXPECT_GT(ObjectPosition(0).z(), 0.85);
  EXPECT_LT(offset.norm(), 0.05);
  // in the hand it is part of the operator's body, which touches nothing
  const int geom = loop_->model().body_geomadr[cell_->objects()[0].body];
  const int contype = 1, conaffinity = 3;  // the cell's object bitmasks (twin/cell.cc)
  EXPECT_EQ(loop_->model().geom_contype[geom], 0);
  EXPECT_EQ(loop_->model().geom_conaffinity[geom], 0);
  OperatorRequest walk;
  walk.behaviour = Behaviour::kWalk;
  walk.base = Eigen::Vector3d(1.45, 0.3, kPi);
  ASSERT_EQ(Run(walk).result, AckResult::kDone);
  const Eigen::Vector3d carried =
      ObjectPosition(0) - op_->HandPosition(*loop_->data(), Side::kRight);
  EXPECT_LT((carried - offset).norm(), 0.01);

  OperatorRequest put;
  put.behaviour = Behaviour::kPutDown;
  // in front of the right shoulder (body at y 0.3, right shoulder at y 0.49), on the table
  put.point = Eigen::Vector3d(1.02, 0.5, 0.8);
  ack = Run(put);
  ASSERT_EQ(ack.result, AckResult::kDone) << ack.reason;
  EXPECT_EQ(op_->held(Side::kRight), -1);
  loop_->StepFor(0.5);
  // within the reach tolerance (3 cm) plus the settling of the released object
  EXPECT_LT((ObjectPosition(0) - put.point).norm(), 0.07);
  // the hand went away and the object stayed
  EXPECT_GT((op_->HandPosition(*loop_->data(), Side::kRight) - ObjectPosition(0)).norm(), 0.1);
  EXPECT_LT(ObjectTilt(0), 5.0) << "standing";
  EXPECT_EQ(loop_->model().geom_contype[geom], contype);
  EXPECT_EQ(loop_->model().geom_conaffinity[geom], conaffinity);
  std::printf("  put down: %.3f m from the point, tilted %.1f deg\n",
              (ObjectPosition(0) - put.point).norm(), ObjectTilt(0));
}

TEST_F(OperatorModelTest, FetchesAnObjectFromTheFloorAndComesBack) {
  // a dropped object on the floor beside the table: walk there, squat, take it, walk back
  PlaceObject(0, Eigen::Vector3d(1.9, 0.9, 0.05));
  loop_->StepFor(0.2);
  const Eigen::Vector3d home = op_->BasePose(*loop_->data());
  OperatorRequest fetch;
  fetch.behaviour = Behaviour::kFetch;
  fetch.object = 0;
  fetch.base = home;
  double lowest_hand = 1e9;
  ASSERT_TRUE(op_->Start(fetch, *loop_->data()).accepted);
  while (op_->busy()) {
    ASSERT_TRUE(loop_->Step()) << loop_->warnings();
    lowest_hand = std::min(lowest_hand, op_->HandPosition(*loop_->data(), Side::kRight).z());
  }
  const OperatorAck ack = *op_->PopAck();
  ASSERT_EQ(ack.result, AckResult::kDone) << ack.reason;
  EXPECT_EQ(op_->held(Side::kRight), 0);
  EXPECT_LT(lowest_hand, 0.15);
  EXPECT_GT(ObjectPosition(0).z(), 0.6) << "carried, not on the floor";
  const Eigen::Vector3d back = op_->BasePose(*loop_->data());
  EXPECT_LT((back.head<2>() - home.head<2>()).norm(), 0.03);
  // standing upright again
  const mjModel& m = loop_->model();
  const int crouch = m.jnt_qposadr[mj_name2id(&m, mjOBJ_JOINT, "operator_crouch")];
  const int bend = m.jnt_qposadr[mj_name2id(&m, mjOBJ_JOINT, "operator_bend")];
  EXPECT_NEAR(loop_->data()->qpos[crouch], 0.0, 0.01);
  EXPECT_NEAR(loop_->data()->qpos[bend], 0.0, 0.02);
  std::printf("  fetch from the floor: %.2f s, lowest hand %.3f m\n", ack.duration, lowest_hand);
}

TEST_F(OperatorModelTest, AnObjectLyingOnTheFloorIsCarriedAndPutDownStanding) {
  PlaceObject(0, Eigen::Vector3d(1.9, 0.9, 0.025), /*lying=*/true);
  loop_->StepFor(0.3);
  ASSERT_GT(ObjectTilt(0), 80.0);
  OperatorRequest fetch;
  fetch.behaviour = Behaviour::kFetch;
  fetch.object = 0;
  fetch.base = op_->BasePose(*loop_->data());
  OperatorAck ack = Run(fetch);
  ASSERT_EQ(ack.result, AckResult::kDone) << ack.reason;
  EXPECT_LT(ObjectTilt(0), 10.0) << "carried upright";
  OperatorRequest put;
  put.behaviour = Behaviour::kPutDown;
  put.object = 0;
  put.point = Eigen::Vector3d(1.02, 0.5, 0.8);
  ack = Run(put);
  ASSERT_EQ(ack.result, AckResult::kDone) << ack.reason;
  loop_->StepFor(1.0);
  EXPECT_LT(ObjectTilt(0), 10.0) << "standing on the table";
  EXPECT_LT((ObjectPosition(0) - put.point).norm(), 0.07);
}

TEST_F(OperatorModelTest, TheLeftHandTakesAnObjectHeldOutOnTheRightBySteppingAlongTheTable) {
  // The right hand holds an object; Baxter holds another out in front of the operator's right
  // shoulder (the cell's hand-back point). Standing on the table's inflated edge, the operator
  // cannot step towards it: they step sideways.
  ASSERT_EQ(TakeFromTheTable(0).result, AckResult::kDone);
  OperatorRequest take;
  take.behaviour = Behaviour::kTake;
  const Eigen::Vector3d held_out(0.80, -0.07, 1.0);
  const Eigen::Vector3d before = op_->BasePose(*loop_->data());
  PlaceObject(1, held_out);
  take.object = 1;
  take.side = Side::kLeft;
  ASSERT_TRUE(op_->Start(take, *loop_->data()).accepted);
  std::optional<OperatorAck> ack;
  while (!ack && loop_->time() < 60.0) {
    ASSERT_TRUE(loop_->Step());
    if (op_->held(Side::kLeft) < 0) PlaceObject(1, held_out);  // the gripper holds it there
    ack = op_->PopAck();
  }
  ASSERT_TRUE(ack.has_value());
  ASSERT_EQ(ack->result, AckResult::kDone) << ack->reason;
  EXPECT_EQ(op_->held(Side::kLeft), 1);
  EXPECT_EQ(op_->held(Side::kRight), 0);
  // back where they stood, never closer to the table
  const Eigen::Vector3d after = op_->BasePose(*loop_->data());
  EXPECT_LT((after - before).head<2>().norm(), 0.03);
}

TEST_F(OperatorModelTest, GesturesMoveTheWristUpAndDown) {
  const int site = cell_->SiteId(kOperatorWristSite);
  for (const Behaviour gesture : {Behaviour::kPickUpGesture, Behaviour::kPutDownGesture}) {
    // a sloppy gesture (drawn with probability 0.05) is too small: the operator makes it again
    for (int attempt = 0; attempt < 4; ++attempt) {
      OperatorRequest request;
      request.behaviour = gesture;
      ASSERT_TRUE(op_->Start(request, *loop_->data()).accepted);
      double lowest = 1e9, highest = -1e9;
      while (op_->busy()) {
        ASSERT_TRUE(loop_->Step());
        const double z = loop_->data()->site_xpos[3 * site + 2];
        lowest = std::min(lowest, z);
        highest = std::max(highest, z);
      }
      const OperatorAck ack = *op_->PopAck();
      EXPECT_EQ(ack.result, AckResult::kDone);
      EXPECT_GT(ack.gesture_end, ack.gesture_start);
      EXPECT_GT(ack.gesture_start, ack.motion_start);
      // the stroke: up by tens of centimetres above the ready pose, or down below it; a sloppy
      // one stays short of that
      const bool full = gesture == Behaviour::kPickUpGesture ? highest > 1.45 : lowest < 0.95;
      EXPECT_EQ(full, !ack.sloppy) << "wrist from " << lowest << " to " << highest;
      if (!ack.sloppy) break;
      EXPECT_LT(attempt, 2) << "three sloppy gestures in a row";
    }
  }
  OperatorRequest left;
  left.behaviour = Behaviour::kPickUpGesture;
  left.side = Side::kLeft;
  EXPECT_FALSE(op_->Start(left, *loop_->data()).accepted);
}

// kPose (the HAR look-alike trials' building block): the trunk and the arm reach the asked
// posture and pose together, in the asked time, and stay there; a pose without a positive
// duration or with a non-finite joint value is rejected.
TEST_F(OperatorModelTest, APoseMovesTrunkAndArmTogetherInTheAskedTimeAndHolds) {
  const auto qpos = [&](const char* joint) {
    const int id = mj_name2id(&loop_->model(), mjOBJ_JOINT, joint);
    EXPECT_GE(id, 0) << joint;
    return loop_->data()->qpos[loop_->model().jnt_qposadr[id]];
  };
  OperatorRequest pose;
  pose.behaviour = Behaviour::kPose;
  pose.react = false;
  pose.posture = {-0.35, 0.5};
  pose.arm = {0.9, 0.1, 0.6, -0.8};
  pose.duration = 1.2;
  const OperatorAck ack = Run(pose);
  EXPECT_EQ(ack.result, AckResult::kDone);
  EXPECT_NEAR(ack.end_time - ack.motion_start, 1.2, 0.05);
  loop_->StepFor(1.0);
  EXPECT_NEAR(qpos("operator_crouch"), -0.35, 0.02);
  EXPECT_NEAR(qpos("operator_bend"), 0.5, 0.03);
  EXPECT_NEAR(qpos("operator_right_shoulder_flex"), 0.9, 0.03);
  EXPECT_NEAR(qpos("operator_right_wrist"), -0.8, 0.03);
  // an idle that follows keeps the pose (nothing stands the operator up on its own)
  OperatorRequest idle;
  idle.behaviour = Behaviour::kIdle;
  idle.react = false;
  idle.duration = 0.5;
  Run(idle);
  EXPECT_NEAR(qpos("operator_crouch"), -0.35, 0.02);

  pose.duration = 0.0;
  EXPECT_FALSE(op_->Start(pose, *loop_->data()).accepted);
  pose.duration = 1.0;
  pose.arm[3] = std::nan("");
  EXPECT_FALSE(op_->Start(pose, *loop_->data()).accepted);
}

TEST_F(OperatorModelTest, BusyRejectsHaltStopsAndAcknowledges) {
  OperatorRequest walk;
  walk.behaviour = Behaviour::kWalk;
  walk.base = Eigen::Vector3d(1.45, 1.0, kPi);
  ASSERT_TRUE(op_->Start(walk, *loop_->data()).accepted);
  loop_->StepFor(1.0);
  const StartResult second = op_->Start(walk, *loop_->data());
  EXPECT_FALSE(second.accepted);
  EXPECT_NE(second.reason.find("busy"), std::string::npos);
  op_->Halt(*loop_->data());
  op_->Halt(*loop_->data());  // safe twice
  const auto ack = op_->PopAck();
  ASSERT_TRUE(ack.has_value());
  EXPECT_EQ(ack->result, AckResult::kFailed);
  EXPECT_EQ(ack->reason, "halted");
  EXPECT_FALSE(op_->PopAck().has_value());
  // it holds where it stopped
  const Eigen::Vector3d stopped = op_->BasePose(*loop_->data());
  loop_->StepFor(1.0);
  EXPECT_LT((op_->BasePose(*loop_->data()) - stopped).head<2>().norm(), 0.25);
  EXPECT_LT(op_->BasePose(*loop_->data()).y(), 0.9);
  // holding needs welds; a take without them is rejected
  std::mt19937_64 rng(1);
  OperatorModel bare(config_, rng);
  OperatorRequest take;
  take.behaviour = Behaviour::kTake;
  take.object = 0;
  EXPECT_FALSE(bare.Start(take, *loop_->data()).accepted);
}

TEST_F(OperatorModelTest, InspectsAndPutsIntoTheBox) {
  ASSERT_EQ(TakeFromTheTable(1).result, AckResult::kDone);
  OperatorRequest inspect;
  inspect.behaviour = Behaviour::kInspect;
  const OperatorAck inspected = Run(inspect, 40.0);
  EXPECT_EQ(inspected.result, AckResult::kDone);
  EXPECT_GT(inspected.duration, 1.5);
  EXPECT_EQ(op_->held(Side::kRight), 1);
  const Eigen::Vector3d box = cell_->config().boxes[0].position;  // faulty box
  OperatorRequest into;
  into.behaviour = Behaviour::kPutIntoBox;
  into.point = Eigen::Vector3d(box.x(), box.y(), cell_->config().boxes[0].size.z());
  const OperatorAck ack = Run(into, 60.0);
  ASSERT_EQ(ack.result, AckResult::kDone) << ack.reason;
  loop_->StepFor(1.0);
  const Eigen::Vector3d object = ObjectPosition(1);
  EXPECT_LT(std::abs(object.x() - box.x()), 0.15);
  EXPECT_LT(std::abs(object.y() - box.y()), 0.15);
  EXPECT_LT(object.z(), cell_->config().boxes[0].size.z() + 0.05);
  // and back at the station
  EXPECT_LT(
      (op_->BasePose(*loop_->data()).head<2>() - cell_->config().human.position.head<2>()).norm(),
      0.02);
}

TEST_F(OperatorModelTest, WatchAtRestReadsOneG) {
  ImuSamplerConfig quiet;
  quiet.accel_noise_sd_g = quiet.accel_bias_sd_g = 0;
  ImuSampler imu(cell_->model(), quiet, loop_->time());
  loop_->StepFor(0.5);
  const Eigen::Vector3d a = imu.AccelG(*loop_->data());
  EXPECT_NEAR(a.norm(), 1.0, 0.01);
  // the arm hangs (forearm 0.5 rad off vertical at home): the watch's x axis points to the hand,
  // down, and reads -cos(0.5) g: the floor's push is up
  EXPECT_NEAR(a.x(), -std::cos(0.5), 0.03);
  EXPECT_LT(imu.Gyro(*loop_->data()).norm(), 0.01);
  // 32 Hz on simulated time
  std::vector<perception::ImuSample> samples;
  ImuSampler noisy(cell_->model(), {}, loop_->time());
  const double from = loop_->time();
  while (loop_->time() < from + 2.0) {
    loop_->Step();
    if (auto s = noisy.Poll(*loop_->data())) samples.push_back(*s);
  }
  ASSERT_GE(samples.size(), 63u);
  ASSERT_LE(samples.size(), 65u);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (std::size_t i = 1; i < samples.size(); ++i) {
    EXPECT_NEAR(samples[i].time_s - samples[i - 1].time_s, 1.0 / 32.0, 1e-9);
  }
  for (const auto& s : samples) mean += s.accel_g;
  mean /= static_cast<double>(samples.size());
  EXPECT_NEAR(mean.norm(), 1.0, 0.08);  // bias ~0.02 g per axis
}

TEST_F(OperatorModelTest, OneSeedGivesIdenticalSamples) {
  const auto run = [&](std::uint64_t seed) {
    PhysicsLoop loop(*cell_);
    std::mt19937_64 rng(seed);
    auto& op = loop.controllers().Add(std::make_unique<OperatorModel>(config_, rng), loop.model(),
                                      *loop.data());
    ImuSamplerConfig imu_config;
    imu_config.seed = seed;
    ImuSampler imu(loop.model(), imu_config, loop.time());
    std::vector<double> values;
    OperatorRequest request;
    request.behaviour = Behaviour::kPickUpGesture;
    EXPECT_TRUE(op.Start(request, *loop.data()).accepted);
    while (op.busy()) {
      loop.Step();
      if (auto s = imu.Poll(*loop.data())) {
        for (int k = 0; k < 3; ++k) values.push_back(s->accel_g[k]);
      }
    }
    return values;
  };
  const std::vector<double> a = run(3), b = run(3), c = run(4);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST_F(OperatorModelTest, OperatorLoopDoesNotAllocate) {
  CONCHRC_SKIP_WITHOUT_ALLOCATION_COUNTER();
  ImuSampler imu(cell_->model(), {}, loop_->time());
  OperatorRequest walk;
  walk.behaviour = Behaviour::kWalk;
  walk.base = Eigen::Vector3d(1.45, 0.6, kPi);
  ASSERT_TRUE(op_->Start(walk, *loop_->data()).accepted);
  long allocations = 0;
  int samples = 0;
  {
    control::testing::ScopedAllocationCounter counter;
    for (int i = 0; i < 2000 && op_->busy(); ++i) {
      loop_->Step();
      if (imu.Poll(*loop_->data())) ++samples;
      if (auto ack = op_->PopAck()) (void)ack;
    }
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_GT(samples, 50);
}

}  // namespace
}  // namespace conchrc::twin
