// The execution manager in the inspection cell: Baxter's inspection, hand-over and placing;
// the youBot's fetch and carry; injected faults; rejections; the velocity limits at every step.
#include "control/execution_manager.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <optional>
#include <vector>

#include "control/attachment.h"
#include "tests/control/cell_fixture.h"
#include "tests/mujoco_fixture.h"

namespace conchrc::control {
namespace {

using testing::SharedCell;
using testing::TableSpot;
using testing::Twin;
using ExecutionManagerTest = conchrc::testing::MujocoTest;

void ExpectDone(const std::optional<Acknowledgement>& ack, const char* what) {
  ASSERT_TRUE(ack.has_value()) << what << ": no acknowledgement";
  EXPECT_EQ(ack->result, ActionResult::kDone)
      << what << ": " << ToString(ack->result) << " " << ToString(ack->reason);
  std::printf("  %-28s %6.2f s\n", what, ack->duration);
}

void ExpectLimits(const Twin& twin) {
  // The MEASURED speeds at every physics step (Twin::Track keeps the largest) hold the paper's
  // limits, with no numerical slack: the governors hold them near 0.97 x the limits.
  std::printf("  max speeds: arm joint %.3f rad/s, base %.3f m/s %.3f rad/s\n",
              twin.speeds.arm_joint, twin.speeds.base_linear, twin.speeds.base_angular);
  EXPECT_LE(twin.speeds.arm_joint, kArmJointSpeedLimit);
  EXPECT_LE(twin.speeds.base_linear, kBaseLinearSpeedLimit);
  EXPECT_LE(twin.speeds.base_angular, kBaseAngularSpeedLimit);
}

TEST_F(ExecutionManagerTest, RightInspectsHandsOverAndLeftPlacesInNonFaultyBox) {
  Twin twin(SharedCell(0.02));
  twin.PlaceObject(0, TableSpot(twin.cell));
  int views = 0;
  twin.manager->SetViewCallback([&](const InspectionView& view) {
    EXPECT_EQ(view.object, 0);
    EXPECT_EQ(view.index, views);
    ++views;
    return false;  // every view
  });
  ExpectDone(twin.Run(Agent::kBaxterRight, {ActionKind::kApproach, Target::kObject, 0}),
             "right approach object");
  ExpectDone(twin.Run(Agent::kBaxterRight, {ActionKind::kGrasp, Target::kObject, 0}),
             "right grasp");
  EXPECT_EQ(twin.manager->held_object(Agent::kBaxterRight), 0);
  ExpectDone(twin.Run(Agent::kBaxterRight, {ActionKind::kCheckStatus, Target::kInspection, 0}),
             "right check object status");
  EXPECT_EQ(views, twin.manager->config().inspection_views);
  ExpectDone(twin.Run(Agent::kBaxterRight, {ActionKind::kApproach, Target::kHandover, 0}),
             "right to hand-over pose");
  ExpectDone(twin.Run(Agent::kBaxterLeft, {ActionKind::kApproach, Target::kHandover, 0}),
             "left to hand-over pose");
  ExpectDone(twin.Run(Agent::kBaxterLeft, {ActionKind::kGrasp, Target::kObject, 0}), "left grasp");
  ExpectDone(twin.Run(Agent::kBaxterRight, {ActionKind::kUngrasp, Target::kNone, 0}),
             "right ungrasp");
  EXPECT_EQ(twin.manager->held_object(Agent::kBaxterRight), -1);
  EXPECT_EQ(twin.manager->held_object(Agent::kBaxterLeft), 0);
  ExpectDone(twin.Run(Agent::kBaxterLeft, {ActionKind::kApproach, Target::kNonFaultyBox, 0}),
             "left approach non-faulty box");
  ExpectDone(twin.Run(Agent::kBaxterLeft, {ActionKind::kUngrasp, Target::kNone, 0}),
             "left ungrasp");
  twin.loop.StepFor(1.5);
  const Eigen::Vector3d p = twin.ObjectPosition(0);
  const twin::BoxConfig& box = twin.cell.config().boxes[1];
  ASSERT_EQ(box.name, "non_faulty_box");
  EXPECT_LT(std::abs(p.x() - box.position.x()), box.size.x() / 2);
  EXPECT_LT(std::abs(p.y() - box.position.y()), box.size.y() / 2);
  EXPECT_LT(p.z(), box.position.z() + box.size.z());
  // Every step, the turn of the object to the camera included (`check object status`, where
  // the joint-space line hands over to the Cartesian law with the arm moving: one step measured
  // 0.687 rad/s on right_e0 before the command and the servo reference were made continuous
  // across such switches).
  ExpectLimits(twin);
}

// Object 0 on the table spot, grasped by Baxter's right arm.
void GraspFromTheTable(Twin& twin) {
  twin.PlaceObject(0, TableSpot(twin.cell));
  ExpectDone(twin.Run(Agent::kBaxterRight, {ActionKind::kApproach, Target::kObject, 0}),
             "right approach object");
  ExpectDone(twin.Run(Agent::kBaxterRight, {ActionKind::kGrasp, Target::kObject, 0}),
             "right grasp");
}

// The view callback's answer is honoured: once it says no more views are needed (a confident
// reading), check object status ends done at that view, rendering no more.
TEST_F(ExecutionManagerTest, AConfidentViewEndsTheInspectionWithoutTheRemainingViews) {
  Twin twin(SharedCell(0.02));
  GraspFromTheTable(twin);
  ASSERT_GE(twin.manager->config().inspection_views, 3);
  int renders = 0;
  twin.manager->SetViewCallback([&](const InspectionView& view) {
    EXPECT_EQ(view.index, renders);
    ++renders;
    return view.index == 1;  // confident at the second view
  });
  const double start = twin.loop.time();
  ExpectDone(twin.Run(Agent::kBaxterRight, {ActionKind::kCheckStatus, Target::kInspection, 0}),
             "right check object status");
  const double confident = twin.loop.time() - start;
  EXPECT_EQ(renders, 2);
  EXPECT_EQ(twin.manager->held_object(Agent::kBaxterRight), 0);
  // the same inspection taking every view lasts longer: each skipped view is a wrist turn and
  // a settle time
  renders = 0;
  twin.manager->SetViewCallback([&](const InspectionView&) {
    ++renders;
    return false;
  });
  const double again = twin.loop.time();
  ExpectDone(twin.Run(Agent::kBaxterRight, {ActionKind::kCheckStatus, Target::kInspection, 0}),
             "right check object status, every view");
  EXPECT_EQ(renders, twin.manager->config().inspection_views);
  EXPECT_GT(twin.loop.time() - again,
            confident + (renders - 2) * twin.manager->config().inspection_settle_time);
}

// A reading confident at the first view ends the inspection there: one render, and the wrist
// stays at that view's angle (every inspection ends at view 0's angle, so there is no turn
// back); the hand-over that follows is reached from there.
TEST_F(ExecutionManagerTest, AConfidentFirstViewIsOneRenderAndNoTurnBack) {
  Twin twin(SharedCell(0.02));
  GraspFromTheTable(twin);
  int renders = 0;
  double view_angle = 0.0, view_time = 0.0;
  twin.manager->SetViewCallback([&](const InspectionView& view) {
    ++renders;
    view_angle = view.angle;
    view_time = twin.loop.time();
    return true;  // confident at once
  });
  const ServoGroup& wrist = twin.manager->arm(Agent::kBaxterRight).group();
  const int w2 = wrist.qpos_address(wrist.size() - 1);
  ExpectDone(twin.Run(Agent::kBaxterRight, {ActionKind::kCheckStatus, Target::kInspection, 0}),
             "right check object status, view 0");
  EXPECT_EQ(renders, 1);
  // done within a tick or two of the render, the wrist where the view was taken
  EXPECT_LT(twin.loop.time() - view_time, 0.05);
  EXPECT_NEAR(twin.loop.data()->qpos[w2], view_angle, 0.01);
  ExpectDone(twin.Run(Agent::kBaxterRight, {ActionKind::kApproach, Target::kHandover, 0}),
             "right to hand-over pose");
  ExpectDone(twin.Run(Agent::kBaxterLeft, {ActionKind::kApproach, Target::kHandover, 0}),
             "left to hand-over pose");
}

// A view whose image is not there yet (std::nullopt: a real camera's image over ROS, stamped
// after the view, app/bridge_backend.h's BridgeCamera) holds the view: the callback is asked
// again at every control tick, the wrist stays at the view, and the inspection goes on once the
// image has come. So waiting for the image never holds the control cycle up inside a tick.
TEST_F(ExecutionManagerTest, AViewWhoseImageIsNotThereYetIsAskedAgainEachTickWhileTheArmHolds) {
  Twin twin(SharedCell(0.02));
  GraspFromTheTable(twin);
  const ServoGroup& wrist = twin.manager->arm(Agent::kBaxterRight).group();
  const int w2 = wrist.qpos_address(wrist.size() - 1);
  constexpr int kNotYet = 25;
  int asked = 0;
  double first_time = -1.0, answer_time = -1.0, first_angle = 0.0, drift = 0.0;
  twin.manager->SetViewCallback([&](const InspectionView& view) -> std::optional<bool> {
    EXPECT_EQ(view.index, 0);
    const double angle = twin.loop.data()->qpos[w2];
    if (asked == 0) {
      first_time = twin.loop.time();
      first_angle = angle;
    }
    drift = std::max(drift, std::abs(angle - first_angle));
    if (++asked <= kNotYet) return std::nullopt;
    answer_time = twin.loop.time();
    return true;  // confident at once, as in AConfidentFirstViewIsOneRenderAndNoTurnBack
  });
  ExpectDone(twin.Run(Agent::kBaxterRight, {ActionKind::kCheckStatus, Target::kInspection, 0}),
             "right check object status, image late");
  EXPECT_EQ(asked, kNotYet + 1);
  // once a tick: kNotYet control periods from the first ask to the answer
  EXPECT_NEAR(answer_time - first_time, kNotYet * twin.loop.controllers().control_period(), 1e-6);
  EXPECT_LT(drift, 0.01);  // the view held
  EXPECT_EQ(twin.manager->held_object(Agent::kBaxterRight), 0);
  ExpectDone(twin.Run(Agent::kBaxterRight, {ActionKind::kApproach, Target::kHandover, 0}),
             "right to hand-over pose");
}

// The calibration's timing keys (app/calibrate_fit.h): with inspection_min_views at every view
// a reading confident at once still takes them all; the youBot's gripper dwell holds its grasp
// (the close) that long more, the base's settle time each move.
TEST_F(ExecutionManagerTest, TheMinimumViewsAndTheYoubotsDwellsTakeTheirTime) {
  ExecutionConfig config;
  config.inspection_min_views = config.inspection_views;
  Twin twin(SharedCell(0.02), config);
  GraspFromTheTable(twin);
  int renders = 0;
  twin.manager->SetViewCallback([&](const InspectionView&) {
    ++renders;
    return true;  // confident at every view
  });
  ExpectDone(twin.Run(Agent::kBaxterRight, {ActionKind::kCheckStatus, Target::kInspection, 0}),
             "right check object status, min views");
  EXPECT_EQ(renders, config.inspection_views);

  const auto youbot = [](const ExecutionConfig& c) {
    Twin t(SharedCell(0.02), c);
    std::array<double, 2> durations{};
    std::optional<Acknowledgement> ack =
        t.Run(Agent::kYoubotBase, {ActionKind::kMoveTo, Target::kObject, 0});
    ExpectDone(ack, "youbot move to object");
    durations[0] = ack ? ack->duration : 0.0;
    ExpectDone(t.Run(Agent::kYoubotArm, {ActionKind::kApproach, Target::kObject, 0}),
               "youbot arm approach object");
    ack = t.Run(Agent::kYoubotArm, {ActionKind::kGrasp, Target::kObject, 0});
    ExpectDone(ack, "youbot arm grasp");
    durations[1] = ack ? ack->duration : 0.0;
    return durations;
  };
  const std::array<double, 2> plain = youbot(ExecutionConfig{});
  ExecutionConfig dwell;
  dwell.base_settle_time = 0.5;
  dwell.youbot_gripper_dwell = 1.0;
  const std::array<double, 2> held = youbot(dwell);
  EXPECT_NEAR(held[0] - plain[0], 0.5, 0.03);
  EXPECT_NEAR(held[1] - plain[1], 1.0, 0.03);
}

TEST_F(ExecutionManagerTest, YoubotFetchesAnObjectAndCarriesItToTheOperator) {
  Twin twin(SharedCell(0.02));
  const int k = 0;
  const Eigen::Vector3d start = twin.ObjectPosition(k);
  ExpectDone(twin.Run(Agent::kYoubotBase, {ActionKind::kMoveTo, Target::kObject, k}),
             "youbot move to object");
  // the object stands youbot_reach_ahead in front of the base, on its heading
  const PlanarPose at = twin.manager->BasePose(*twin.loop.data());
  const double ahead = twin.manager->config().youbot_reach_ahead;
  EXPECT_NEAR(at.x + ahead * std::cos(at.yaw), start.x(), 0.02);
  EXPECT_NEAR(at.y + ahead * std::sin(at.yaw), start.y(), 0.02);
  ExpectDone(twin.Run(Agent::kYoubotArm, {ActionKind::kApproach, Target::kObject, k}),
             "youbot arm approach object");
  ExpectDone(twin.Run(Agent::kYoubotArm, {ActionKind::kGrasp, Target::kObject, k}),
             "youbot arm grasp");
  EXPECT_EQ(twin.manager->held_object(Agent::kYoubotArm), k);
  EXPECT_GT(twin.ObjectPosition(k).z(), start.z() + 0.1) << "lifted into the carry pose";
  ExpectDone(twin.Run(Agent::kYoubotBase, {ActionKind::kMoveTo, Target::kOperator, k}),
             "youbot move to operator");
  const PlanarPose spot = twin.manager->knowledge().youbot_handover_spot;
  const PlanarPose base = twin.manager->BasePose(*twin.loop.data());
  EXPECT_NEAR(base.x, spot.x, 0.01);
  EXPECT_NEAR(base.y, spot.y, 0.01);
  ExpectDone(twin.Run(Agent::kYoubotArm, {ActionKind::kApproach, Target::kOperator, k}),
             "youbot arm to hand-over pose");
  EXPECT_EQ(twin.manager->held_object(Agent::kYoubotArm), k);
  // still in the gripper, now beside the operator
  const Eigen::Vector3d carried = twin.ObjectPosition(k);
  EXPECT_LT((carried.head<2>() - Eigen::Vector2d(spot.x, spot.y)).norm(), 0.6);
  EXPECT_GT(carried.z(), 0.3);
  // Every step, the approach to the pre-grasp pose included (on the Cartesian law, its inverse
  // kinematics unsolved, arm_joint_4 reaches its range margin and is locked: the re-solved
  // command stepped arm_joint_3 from 0.13 to 0.41 rad/s and one step measured 0.699 rad/s
  // before the command and the servo reference were made continuous across such switches).
  ExpectLimits(twin);
}

TEST_F(ExecutionManagerTest, InjectedGraspFailureIsAcknowledged) {
  ExecutionConfig config;
  config.youbot_grasp_failure = 1.0;
  Twin twin(SharedCell(0.02), config);
  const int k = 1;
  ExpectDone(twin.Run(Agent::kYoubotBase, {ActionKind::kMoveTo, Target::kObject, k}),
             "youbot move to object");
  auto ack = twin.Run(Agent::kYoubotArm, {ActionKind::kGrasp, Target::kObject, k});
  ASSERT_TRUE(ack.has_value());
  EXPECT_EQ(ack->result, ActionResult::kFailed);
  EXPECT_EQ(ack->reason, FailReason::kGraspFailed);
  EXPECT_TRUE(ack->injected_fault);
  EXPECT_EQ(twin.manager->injected_faults(), 1);
  EXPECT_EQ(twin.manager->held_object(Agent::kYoubotArm), -1);
}

TEST_F(ExecutionManagerTest, ADropDuringACarryIsAcknowledged) {
  // The object slips out of Baxter's right gripper on the way to the camera (the weld released
  // and the fingers opened, as the youBot's injected drop does): detected because the object
  // leaves the gripper.
  Twin twin(SharedCell(0.02));
  GraspFromTheTable(twin);
  ASSERT_TRUE(twin.manager->Start(
      Agent::kBaxterRight, {ActionKind::kApproach, Target::kInspection, 0}, twin.loop.time()));
  twin.loop.StepFor(1.0);
  DetachObject(twin.model, twin.cell.objects()[0].body);
  twin.manager->gripper(Agent::kBaxterRight).Open();
  auto ack = twin.Await(Agent::kBaxterRight);
  ASSERT_TRUE(ack.has_value());
  EXPECT_EQ(ack->result, ActionResult::kFailed);
  EXPECT_EQ(ack->reason, FailReason::kObjectDropped);
  EXPECT_EQ(twin.manager->held_object(Agent::kBaxterRight), -1);
}

TEST_F(ExecutionManagerTest, AnUngraspAfterAnotherHandTookTheObjectIsNotADrop) {
  // The hand-over: the operator takes hold and pulls the object away before the gripper opens.
  // The ungrasp that follows finds it gone from its gripper: that is its outcome, not a drop.
  Twin twin(SharedCell(0.02));
  GraspFromTheTable(twin);
  ASSERT_EQ(twin.manager->held_object(Agent::kBaxterRight), 0);
  // another hand has it, 20 cm away (the weld off, as the other hand's weld takes over)
  DetachObject(twin.model, twin.cell.objects()[0].body);
  twin.PlaceObject(0, TableSpot(twin.cell) + Eigen::Vector3d(0.2, 0.0, 0.0));
  const auto ack = twin.Run(Agent::kBaxterRight, {ActionKind::kUngrasp, Target::kNone, 0});
  ExpectDone(ack, "right ungrasp of a taken object");
  EXPECT_FALSE(ack->injected_fault);
  EXPECT_EQ(twin.manager->held_object(Agent::kBaxterRight), -1);
}

// Issue 20: an arm whose approach stalled (unreachable) stayed where its resolved-rate
// controller got stuck, and every next approach from there stalled too. The next approach
// after an unreachable one first turns the arm back to its starting joints.
TEST_F(ExecutionManagerTest, AnApproachAfterAnUnreachableOneStartsFromTheStartingJoints) {
  Twin twin(SharedCell(0.02));
  const ServoGroup& group = twin.manager->arm(Agent::kBaxterRight).group();
  std::vector<double> start;
  for (int j = 0; j < group.size(); ++j)
    start.push_back(twin.loop.data()->qpos[group.qpos_address(j)]);
  auto from_start = [&] {
    double sum = 0.0;
    for (int j = 0; j < group.size(); ++j) {
      const double d =
          twin.loop.data()->qpos[group.qpos_address(j)] - start[static_cast<size_t>(j)];
      sum += d * d;
    }
    return std::sqrt(sum);
  };
  const Eigen::Vector3d camera = twin.manager->knowledge().inspection_point;
  // a point 3 m away: the arm stretches towards it and stalls there
  twin.manager->knowledge().inspection_point = camera + Eigen::Vector3d(0.0, -3.0, 0.0);
  auto ack = twin.Run(Agent::kBaxterRight, {ActionKind::kApproach, Target::kInspection, -1});
  ASSERT_TRUE(ack.has_value());
  ASSERT_EQ(ack->reason, FailReason::kUnreachable);
  const double stuck = from_start();
  EXPECT_GT(stuck, 0.3) << "the stalled arm should have left its starting joints";
  // the next approach (of an object on the table) passes through the starting joints
  twin.manager->knowledge().inspection_point = camera;
  twin.PlaceObject(0, TableSpot(twin.cell));
  ASSERT_TRUE(twin.manager->Start(Agent::kBaxterRight, {ActionKind::kApproach, Target::kObject, 0},
                                  twin.loop.time()));
  double nearest = stuck;
  std::optional<Acknowledgement> done;
  for (int step = 0; step < 40000 && !done; ++step) {
    ASSERT_TRUE(twin.loop.Step());
    nearest = std::min(nearest, from_start());
    Acknowledgement next;
    while (twin.manager->PollAcknowledgement(&next)) {
      if (next.agent == Agent::kBaxterRight) done = next;
    }
  }
  ExpectDone(done, "right approach object after a stall");
  std::printf("  joints from the start: %.3f rad stalled, %.4f rad nearest after\n", stuck,
              nearest);
  EXPECT_LT(nearest, 0.05);
}

// Both arms inspect and sort two objects in turn. The left arm's second hand-over starts above
// the non-faulty box, where its retreat from the released object (held to a grasp's 2 mm) ended
// 2.1 mm off and stalled, `unreachable`, in 10 of 12 seeds of the default scenario: a retreat
// only clears the object and ends at rest within a centimetre.
TEST_F(ExecutionManagerTest, TheLeftArmTakesASecondHandOverStraightFromAboveTheBox) {
  Twin twin(SharedCell(0.02));
  for (int k = 0; k < 2; ++k) {
    twin.PlaceObject(k, TableSpot(twin.cell));
    ExpectDone(twin.Run(Agent::kBaxterRight, {ActionKind::kApproach, Target::kObject, k}),
               "right approach object");
    ExpectDone(twin.Run(Agent::kBaxterRight, {ActionKind::kGrasp, Target::kObject, k}),
               "right grasp");
    ExpectDone(twin.Run(Agent::kBaxterRight, {ActionKind::kApproach, Target::kHandover, k}),
               "right to hand-over pose");
    const auto left = twin.Run(Agent::kBaxterLeft, {ActionKind::kApproach, Target::kHandover, k});
    ExpectDone(left, k == 0 ? "left to hand-over pose" : "left to hand-over pose from the box");
    ExpectDone(twin.Run(Agent::kBaxterLeft, {ActionKind::kGrasp, Target::kObject, k}),
               "left grasp");
    ExpectDone(twin.Run(Agent::kBaxterRight, {ActionKind::kUngrasp, Target::kNone, k}),
               "right ungrasp");
    ExpectDone(twin.Run(Agent::kBaxterLeft, {ActionKind::kApproach, Target::kNonFaultyBox, k}),
               "left approach non-faulty box");
    ExpectDone(twin.Run(Agent::kBaxterLeft, {ActionKind::kUngrasp, Target::kNone, k}),
               "left ungrasp");
    twin.loop.StepFor(1.0);
  }
}

// The operator's put-down spots (the cell file's places) lie inside the reach of Baxter's right
// arm's top-down grasp with room for a person's placement: the spot 4 cm further out along
// either table axis is reached too. The spot at y 0, x 0.80 was 2 cm inside: the bridge's
// operator put an object down 1.7 cm beyond it, and the approach failed `unreachable`.
TEST_F(ExecutionManagerTest, EveryTableSpotLeavesTheRightArmRoomForAPersonsPlacement) {
  const twin::Cell& cell = SharedCell(0.02);
  const twin::CellPlaces places = cell.places();
  constexpr double kRoom = 0.04;  // m
  for (const Eigen::Vector3d& spot :
       {places.table_spot(0), places.table_spot(1), places.spare_table_spot()}) {
    for (const Eigen::Vector3d& off :
         {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(kRoom, 0, 0), Eigen::Vector3d(0, kRoom, 0),
          Eigen::Vector3d(0, -kRoom, 0)}) {
      Twin twin(cell);
      twin.PlaceObject(0, spot + off + Eigen::Vector3d(0, 0, 0.001));
      const auto ack =
          twin.Run(Agent::kBaxterRight, {ActionKind::kApproach, Target::kObject, 0}, 30.0);
      ASSERT_TRUE(ack.has_value());
      EXPECT_EQ(ack->result, ActionResult::kDone)
          << "object at (" << spot.x() + off.x() << ", " << spot.y() + off.y()
          << "): " << ToString(ack->reason);
    }
  }
}

// Control knows no names of the cell: without the cell's controllers it refuses to start,
// naming the first agent that has none.
TEST_F(ExecutionManagerTest, RefusesToRunWithoutTheCellsControllerNames) {
  twin::PhysicsLoop loop(SharedCell(0.02));
  std::mt19937_64 random(1);
  try {
    ExecutionManager manager(ExecutionConfig{}, loop.mutable_model(), *loop.data(),
                             &loop.controllers(), &random);
    ADD_FAILURE() << "built without names";
  } catch (const ControllerConfigError& error) {
    EXPECT_NE(std::string(error.what()).find("no controllers named for agent 'baxter_left'"),
              std::string::npos)
        << error.what();
  }
}

TEST_F(ExecutionManagerTest, RejectsBadRequestsAndHalts) {
  Twin twin(SharedCell(0.02));
  ExecutionManager& em = *twin.manager;
  EXPECT_EQ(
      em.Start(Agent::kBaxterLeft, {ActionKind::kCheckStatus, Target::kInspection, 0}, 0).reason,
      Rejection::kUnknownAction);
  EXPECT_EQ(em.Start(Agent::kYoubotBase, {ActionKind::kGrasp, Target::kObject, 0}, 0).reason,
            Rejection::kUnknownAction);
  EXPECT_EQ(em.Start(Agent::kBaxterRight, {ActionKind::kApproach, Target::kObject, 99}, 0).reason,
            Rejection::kBadParameter);
  EXPECT_EQ(em.Start(Agent::kBaxterRight, {ActionKind::kUngrasp, Target::kNone, 0}, 0).reason,
            Rejection::kNone);
  // ungrasp with nothing held is accepted (opens); a second action while busy is refused
  EXPECT_EQ(em.Start(Agent::kBaxterRight, {ActionKind::kHoldOn, Target::kNone, 0}, 0).reason,
            Rejection::kBusy);
  EXPECT_TRUE(
      em.Start(Agent::kBaxterLeft, {ActionKind::kApproach, Target::kInspection, 0}, 0).reason ==
      Rejection::kBadParameter);
  ASSERT_TRUE(em.Start(Agent::kBaxterLeft, {ActionKind::kApproach, Target::kHandover, 0}, 0));
  twin.loop.StepFor(0.5);
  em.Halt(Agent::kBaxterLeft, twin.loop.time());
  em.Halt(Agent::kBaxterLeft, twin.loop.time());  // safe twice
  Acknowledgement ack;
  bool stopped = false;
  while (em.PollAcknowledgement(&ack)) {
    if (ack.agent == Agent::kBaxterLeft) {
      EXPECT_FALSE(stopped) << "acknowledged twice";
      stopped = true;
      EXPECT_EQ(ack.reason, FailReason::kStopped);
    }
  }
  EXPECT_TRUE(stopped);
  EXPECT_FALSE(em.busy(Agent::kBaxterLeft));
  // (the graph's action names: app/scenario/action_table.h and its test)
}

}  // namespace
}  // namespace conchrc::control
