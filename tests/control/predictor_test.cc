// The predictor: full closed-loop predictions on a model copy match the durations then measured
// in the twin, and do not disturb the twin. Also: the execution manager's loop does not allocate.
#include "control/predictor.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <vector>

#include "tests/control/allocation_counter.h"
#include "tests/control/cell_fixture.h"
#include "tests/mujoco_fixture.h"

namespace conchrc::control {
namespace {

using testing::SharedCell;
using testing::TableSpot;
using testing::Twin;
using PredictorTest = conchrc::testing::MujocoTest;

PredictorConfig ConfigFor(const twin::Cell& cell) {
  PredictorConfig config;
  config.gravity_compensated_dofs = cell.gravity_compensated_dofs();
  return config;
}

TEST_F(PredictorTest, PredictedDurationsMatchTheTwin) {
  Twin twin(SharedCell(0.02));
  twin.PlaceObject(0, TableSpot(twin.cell));
  Predictor predictor(*twin.model, *twin.loop.data(), ConfigFor(twin.cell));
  const std::vector<std::pair<Agent, ActionRequest>> sequence = {
      {Agent::kBaxterRight, {ActionKind::kApproach, Target::kObject, 0}},
      {Agent::kBaxterRight, {ActionKind::kGrasp, Target::kObject, 0}},
      {Agent::kBaxterRight, {ActionKind::kCheckStatus, Target::kInspection, 0}},
      {Agent::kBaxterRight, {ActionKind::kApproach, Target::kFaultyBox, 0}},
      {Agent::kYoubotBase, {ActionKind::kMoveTo, Target::kObject, 2}},
      {Agent::kYoubotBase, {ActionKind::kMoveTo, Target::kOperator, 2}},
  };
  for (const auto& [agent, request] : sequence) {
    const std::vector<double> qpos(twin.loop.data()->qpos, twin.loop.data()->qpos + twin.model->nq);
    const auto wall = std::chrono::steady_clock::now();
    const Prediction p =
        predictor.Simulate(*twin.model, *twin.loop.data(), *twin.manager, agent, request);
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - wall).count();
    // the twin is untouched
    for (int i = 0; i < twin.model->nq; ++i) ASSERT_EQ(twin.loop.data()->qpos[i], qpos[i]);
    ASSERT_TRUE(p.accepted);
    ASSERT_TRUE(p.finished);
    EXPECT_EQ(p.result, ActionResult::kDone);
    const auto ack = twin.Run(agent, request);
    ASSERT_TRUE(ack.has_value());
    EXPECT_EQ(ack->result, ActionResult::kDone);
    std::printf("  %-12s %-12s %-14s predicted %6.2f s measured %6.2f s (%lld steps, %.1f ms)\n",
                std::string(ToString(agent)).c_str(), std::string(ToString(request.kind)).c_str(),
                std::string(ToString(request.target)).c_str(), p.duration, ack->duration, p.steps,
                ms);
    EXPECT_NEAR(p.duration, ack->duration, 0.1 * ack->duration + 0.02);
  }
}

TEST_F(PredictorTest, ExecutionLoopDoesNotAllocate) {
  Twin twin(SharedCell(0.02));
  twin.PlaceObject(0, TableSpot(twin.cell));
  int views = 0;
  twin.manager->SetViewCallback([&](const InspectionView&) { ++views; });
  long allocations = 0;
  {
    testing::ScopedAllocationCounter counter;
    ExecutionManager& em = *twin.manager;
    em.Start(Agent::kBaxterRight, {ActionKind::kApproach, Target::kObject, 0}, twin.loop.time());
    em.Start(Agent::kYoubotBase, {ActionKind::kMoveTo, Target::kObject, 1}, twin.loop.time());
    Acknowledgement ack;
    for (int i = 0; i < 3000; ++i) {
      twin.loop.Step();
      while (em.PollAcknowledgement(&ack)) {
        if (ack.agent == Agent::kBaxterRight && ack.request.kind == ActionKind::kApproach) {
          em.Start(Agent::kBaxterRight, {ActionKind::kGrasp, Target::kObject, 0}, twin.loop.time());
        }
      }
    }
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(twin.manager->held_object(Agent::kBaxterRight), 0);  // the loop really worked
}

}  // namespace
}  // namespace conchrc::control
