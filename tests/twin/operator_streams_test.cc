// Common random numbers in the simulated operator: a behaviour's drawn durations depend on the
// seed, its kind and how many of its kind came before, not on how many numbers the plans before
// it drew. A small change to the cell (a table spot moved, so a put-down needs one more motion)
// then changes the run where it acts, not every later draw.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <memory>
#include <random>

#include "tests/mujoco_fixture.h"
#include "twin/cell.h"
#include "twin/operator_model.h"
#include "twin/physics_loop.h"

namespace conchrc::twin {
namespace {

class OperatorStreamsTest : public conchrc::testing::MujocoTest {
 protected:
  static void SetUpTestSuite() { cell_ = new Cell(Cell::Build(LoadCellConfig(DefaultCellPath()))); }
  static void TearDownTestSuite() {
    delete cell_;
    cell_ = nullptr;
  }

  // A fresh cell and operator from `seed`.
  struct Run {
    explicit Run(std::uint64_t seed) : rng(seed), loop(*cell_) {
      op = &loop.controllers().Add(std::make_unique<OperatorModel>(OperatorModelConfig{}, rng),
                                   loop.model(), *loop.data());
    }
    OperatorAck Do(const OperatorRequest& request) {
      const StartResult start = op->Start(request, *loop.data());
      EXPECT_TRUE(start.accepted) << start.reason;
      for (double end = loop.time() + 30.0; loop.time() < end;) {
        EXPECT_TRUE(loop.Step()) << loop.warnings();
        if (auto ack = op->PopAck()) return *ack;
      }
      ADD_FAILURE() << "no acknowledgement";
      return {};
    }
    std::mt19937_64 rng;
    PhysicsLoop loop;
    OperatorModel* op = nullptr;
  };

  static OperatorRequest Request(Behaviour behaviour) {
    OperatorRequest request;
    request.behaviour = behaviour;
    return request;
  }

  static Cell* cell_;
};

Cell* OperatorStreamsTest::cell_ = nullptr;

// One run reaches out first (a reaction, the trunk and a Fitts'-law arm motion drawn), the other
// only waits (a reaction); both then make a gesture and a final check. The gesture's stroke and
// hold, and the final check's duration with its reaction, are the same in both.
TEST_F(OperatorStreamsTest, LaterDrawsDoNotDependOnHowManyMotionsAnEarlierPlanHad) {
  Run reaching(5), waiting(5);
  OperatorRequest reach = Request(Behaviour::kReach);
  reach.point = Eigen::Vector3d(1.1, 0.2, 0.95);  // in front of the right hand, over the table
  ASSERT_EQ(reaching.Do(reach).result, AckResult::kDone);
  OperatorRequest idle = Request(Behaviour::kIdle);
  idle.duration = 1.0;
  ASSERT_EQ(waiting.Do(idle).result, AckResult::kDone);
  // both back to the same arm pose, so the gesture's lead-in starts alike
  for (Run* run : {&reaching, &waiting}) {
    OperatorRequest retract = Request(Behaviour::kRetract);
    retract.side = Side::kRight;
    ASSERT_EQ(run->Do(retract).result, AckResult::kDone);
    run->loop.StepFor(0.5);
  }

  const OperatorAck gesture_a = reaching.Do(Request(Behaviour::kPickUpGesture));
  const OperatorAck gesture_b = waiting.Do(Request(Behaviour::kPickUpGesture));
  ASSERT_EQ(gesture_a.result, AckResult::kDone) << gesture_a.reason;
  ASSERT_EQ(gesture_b.result, AckResult::kDone) << gesture_b.reason;
  const double step = reaching.loop.model().opt.timestep;
  EXPECT_NEAR(gesture_a.motion_start - gesture_a.start_time,
              gesture_b.motion_start - gesture_b.start_time, 1.5 * step);  // the reaction
  EXPECT_NEAR(gesture_a.gesture_end - gesture_a.gesture_start,
              gesture_b.gesture_end - gesture_b.gesture_start, 1.5 * step);  // stroke, hold, return
  EXPECT_EQ(gesture_a.sloppy, gesture_b.sloppy);

  const OperatorAck check_a = reaching.Do(Request(Behaviour::kFinalCheck));
  const OperatorAck check_b = waiting.Do(Request(Behaviour::kFinalCheck));
  ASSERT_EQ(check_a.result, AckResult::kDone) << check_a.reason;
  EXPECT_NEAR(check_a.duration, check_b.duration, 1.5 * step);
  EXPECT_NEAR(check_a.motion_start - check_a.start_time, check_b.motion_start - check_b.start_time,
              1.5 * step);

  // a second final check draws anew (its own ordinal), and another seed draws otherwise
  const OperatorAck again = waiting.Do(Request(Behaviour::kFinalCheck));
  EXPECT_GT(std::abs(again.duration - check_b.duration), 10 * step);
  Run other(6);
  const OperatorAck check_c = other.Do(Request(Behaviour::kFinalCheck));
  EXPECT_GT(std::abs(check_c.duration - check_b.duration), 10 * step);
}

// The operator's own draws no longer come from the caller's generator: after the model is made,
// behaviours leave it where it was, so the caller's later draws (a deviation from a suggestion)
// do not move with the plans either.
TEST_F(OperatorStreamsTest, BehavioursLeaveTheCallersGeneratorAlone) {
  Run run(9);
  const std::mt19937_64 before = run.rng;
  OperatorRequest walk = Request(Behaviour::kWalk);
  walk.base = Eigen::Vector3d(1.45, 0.7, 1.5708);
  ASSERT_EQ(run.Do(walk).result, AckResult::kDone);
  ASSERT_EQ(run.Do(Request(Behaviour::kPutDownGesture)).result, AckResult::kDone);
  EXPECT_TRUE(run.rng == before);
}

}  // namespace
}  // namespace conchrc::twin
