// The forecast worker: forecasts on its own thread, from the state captured at the Submit, equal
// to a predictor's on the twin's thread from that state, while the twin steps on; one forecast
// at a time.
#include "control/forecast_worker.h"

#include <gtest/gtest.h>

#include <vector>

#include "tests/control/cell_fixture.h"
#include "tests/mujoco_fixture.h"

namespace conchrc::control {
namespace {

using ForecastWorkerTest = conchrc::testing::MujocoTest;
using testing::PredictorConfigFor;
using testing::SharedCell;
using testing::Twin;

void ExpectSame(const Prediction& a, const Prediction& b, std::size_t plan, std::size_t step) {
  EXPECT_EQ(a.accepted, b.accepted) << plan << "/" << step;
  EXPECT_EQ(a.result, b.result) << plan << "/" << step;
  EXPECT_EQ(a.reason, b.reason) << plan << "/" << step;
  EXPECT_EQ(a.duration, b.duration) << plan << "/" << step;
  EXPECT_EQ(a.success_probability, b.success_probability) << plan << "/" << step;
  EXPECT_EQ(a.steps, b.steps) << plan << "/" << step;
}

TEST_F(ForecastWorkerTest, ForecastsTheCapturedStateWhileTheTwinStepsOn) {
  ExecutionConfig faults;
  faults.youbot_drop = 0.01;  // reported as a probability: the start carries the twin's rates
  Twin twin(SharedCell(0.02), faults);
  twin.PlaceObject(0, testing::TableSpot(twin.cell));
  const std::vector<std::vector<PlannedAction>> plans = {
      {{Agent::kBaxterRight, {ActionKind::kApproach, Target::kObject, 0}},
       {Agent::kBaxterRight, {ActionKind::kGrasp, Target::kObject, 0}},
       {Agent::kBaxterRight, {ActionKind::kApproach, Target::kInspection, 0}}},
      {{Agent::kYoubotBase, {ActionKind::kMoveTo, Target::kObject, 1}},
       {Agent::kYoubotArm, {ActionKind::kApproach, Target::kObject, 1}},
       {Agent::kYoubotArm, {ActionKind::kGrasp, Target::kObject, 1}},
       {Agent::kYoubotBase, {ActionKind::kMoveTo, Target::kOperator, 1}}},
  };
  // what a predictor on the twin's thread says from the present state
  Predictor here(*twin.model, *twin.loop.data(), PredictorConfigFor(twin.cell));
  std::vector<std::vector<Prediction>> expected;
  for (const std::vector<PlannedAction>& plan : plans) {
    std::vector<Prediction> out(plan.size());
    out.resize(here.PredictSequence(*twin.model, *twin.loop.data(), *twin.manager, plan, out));
    expected.push_back(out);
  }
  ASSERT_EQ(expected[0].size(), plans[0].size());
  ASSERT_EQ(expected[1].size(), plans[1].size());

  ForecastWorker worker(*twin.model, *twin.loop.data(), PredictorConfigFor(twin.cell));
  EXPECT_FALSE(worker.pending());
  EXPECT_FALSE(worker.Take().has_value());  // nothing submitted
  ASSERT_TRUE(worker.Submit(*twin.model, *twin.loop.data(), *twin.manager,
                            twin.manager->knowledge(), plans));
  EXPECT_TRUE(worker.pending());
  EXPECT_FALSE(worker.Submit(*twin.model, *twin.loop.data(), *twin.manager,
                             twin.manager->knowledge(), plans))
      << "a second forecast while one is pending";
  // the twin goes on meanwhile: Baxter takes the object (what the forecast started from changes)
  const auto approach = twin.Run(Agent::kBaxterRight, {ActionKind::kApproach, Target::kObject, 0});
  ASSERT_TRUE(approach.has_value());
  const auto grasp = twin.Run(Agent::kBaxterRight, {ActionKind::kGrasp, Target::kObject, 0});
  ASSERT_TRUE(grasp.has_value());
  ASSERT_EQ(twin.manager->held_object(Agent::kBaxterRight), 0);

  const std::optional<std::vector<PlanForecast>> got = worker.Wait();
  ASSERT_TRUE(got.has_value());
  EXPECT_FALSE(worker.pending());
  ASSERT_EQ(got->size(), plans.size());
  for (std::size_t p = 0; p < plans.size(); ++p) {
    ASSERT_EQ((*got)[p].predictions.size(), expected[p].size()) << p;
    EXPECT_GE((*got)[p].seconds, 0.0);
    for (std::size_t s = 0; s < expected[p].size(); ++s) {
      ExpectSame((*got)[p].predictions[s], expected[p][s], p, s);
    }
  }
  EXPECT_EQ(got->at(1).predictions.back().success_probability, 1.0 - 0.01);
  EXPECT_FALSE(worker.Take().has_value());  // taken once

  // the next forecast starts from the state at its own Submit: the object held
  ASSERT_TRUE(worker.Submit(*twin.model, *twin.loop.data(), *twin.manager,
                            twin.manager->knowledge(), {{plans[0][2]}}));
  const std::optional<std::vector<PlanForecast>> next = worker.Wait();
  ASSERT_TRUE(next.has_value());
  std::vector<Prediction> now(1);
  const std::vector<PlannedAction> last = {plans[0][2]};
  ASSERT_EQ(here.PredictSequence(*twin.model, *twin.loop.data(), *twin.manager, last, now), 1u);
  ASSERT_EQ(next->at(0).predictions.size(), 1u);
  ExpectSame(next->at(0).predictions[0], now[0], 0, 2);
  EXPECT_EQ(now[0].result, ActionResult::kDone);
}

// A worker destroyed with a forecast under way ends (after the plan it is predicting).
TEST_F(ForecastWorkerTest, DestroyedWhilePendingEnds) {
  Twin twin(SharedCell(0.02));
  ForecastWorker worker(*twin.model, *twin.loop.data(), PredictorConfigFor(twin.cell));
  ASSERT_TRUE(worker.Submit(*twin.model, *twin.loop.data(), *twin.manager,
                            twin.manager->knowledge(),
                            {{{Agent::kYoubotBase, {ActionKind::kMoveTo, Target::kObject, 1}}},
                             {{Agent::kYoubotBase, {ActionKind::kMoveTo, Target::kObject, 2}}}}));
}

}  // namespace
}  // namespace conchrc::control
