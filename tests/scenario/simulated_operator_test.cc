// The simulated operator (app/scenario/simulated_operator.h) on the twin's loop, driven one
// task at a time the way the run drives it: the final check finds what the boxes lack.
#include "app/scenario/simulated_operator.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <random>
#include <string>
#include <vector>

#include "app/scenario/run_audit.h"
#include "app/scenario/scenario_config.h"
#include "app/scenario/twin_backend.h"
#include "twin/cell.h"
#include "twin/yaml_reader.h"

namespace conchrc::app {
namespace {

const twin::BoxConfig& Box(const twin::Cell& cell, const std::string& name) {
  for (const twin::BoxConfig& box : cell.config().boxes) {
    if (box.name == name) return box;
  }
  ADD_FAILURE() << "no box " << name;
  return cell.config().boxes.front();
}

// Puts object `index`'s free joint at `position` with orientation `quat` (w, x, y, z).
void Place(const twin::Cell& cell, mjData* data, int index, const Eigen::Vector3d& position,
           const Eigen::Vector4d& quat) {
  const int joint = cell.objects()[static_cast<std::size_t>(index)].joint;
  double* q = data->qpos + cell.model().jnt_qposadr[joint];
  for (int i = 0; i < 3; ++i) q[i] = position[i];
  for (int i = 0; i < 4; ++i) q[3 + i] = quat[i];
  double* v = data->qvel + cell.model().jnt_dofadr[joint];
  for (int i = 0; i < 6; ++i) v[i] = 0;
}

// Campaign seed 1194 (docs/reliability.md): the operator dropped the object over the box's rim
// and it fell beside the box, lying on its side; the final check looked only into the boxes and
// the run read completed with the object on the floor. Now the check picks it up and puts it in.
TEST(SimulatedOperatorTest, TheFinalCheckPutsAnObjectLyingBesideItsBoxIntoIt) {
  twin::CellConfig cell_config = twin::LoadCellConfig(twin::DefaultCellPath());
  twin::ApplyOverride(&cell_config, "objects.labels=NON_FAULTY,FAULTY");
  const twin::Cell cell = twin::Cell::Build(cell_config);
  ScenarioConfig config = LoadScenarioConfig("");
  ApplyScenarioOverride(&config, "operator.deviation=0");
  TwinBackend twin(cell, config.control_period);
  ScenarioBackend backend = twin.backend();
  ScenarioLoop& loop = backend.loop;

  const twin::BoxConfig& good = Box(cell, "non_faulty_box");
  const twin::BoxConfig& bad = Box(cell, "faulty_box");
  const double half_turn = std::sqrt(0.5);  // 90 degrees about x: lying on its side
  Place(cell, loop.data(), 0, good.position + Eigen::Vector3d(0, good.size.y() / 2 + 0.12, 0.021),
        Eigen::Vector4d(half_turn, half_turn, 0, 0));
  Place(cell, loop.data(), 1, bad.position + Eigen::Vector3d(0, 0, 0.06),
        Eigen::Vector4d(1, 0, 0, 0));  // already where it belongs
  mj_forward(&loop.model(), loop.data());

  std::vector<nlohmann::json> faults;
  bool finished = false, done = false;
  std::string reason;
  std::mt19937_64 body(11), judgement(12);
  const std::unique_ptr<OperatorAgent> person = SimulatedOperatorFactory()(
      loop, OperatorContext{config, body, judgement, 13,
                            [&](const std::string& type, nlohmann::json fields) {
                              if (type == "fault") faults.push_back(std::move(fields));
                            },
                            [&](int, bool ok, const std::string& why, double) {
                              finished = true;
                              done = ok;
                              reason = why;
                            }});
  for (int i = 0; i < 250; ++i) loop.Step();  // the objects settle where they were put
  ASSERT_EQ(BoxHolding(cell, *loop.data(), 0), "");
  ASSERT_EQ(BoxHolding(cell, *loop.data(), 1), "faulty_box");

  person->Start(OperatorTask{1, OperatorAction::kFinalCheck, -1, "final check"});
  person->Advance();
  const double deadline = loop.time() + 60.0;
  while (!finished && loop.time() < deadline) {
    ASSERT_NE(loop.Step(), LoopStatus::kFailed) << loop.status_text();
    person->Sense();
    person->PollActions();
    person->PollGestures();
  }
  for (int i = 0; i < 500; ++i) loop.Step();  // whatever it dropped comes to rest

  ASSERT_TRUE(finished);
  EXPECT_TRUE(done) << reason;
  ASSERT_EQ(faults.size(), 1u);
  EXPECT_EQ(faults[0]["kind"], "not_in_box");
  EXPECT_EQ(faults[0]["object"], 0);
  EXPECT_EQ(BoxHolding(cell, *loop.data(), 0), "non_faulty_box");
  EXPECT_EQ(BoxHolding(cell, *loop.data(), 1), "faulty_box");
  EXPECT_EQ(Holder(cell, loop.model(), 0), "");
}

// Issue 20, visual mode seed 9: a failed approach of Baxter's knocked the object off the table to
// the floor (at 1.516, -0.355 m), and the operator's `take from table`, reached from the
// station, was out of reach five times. Now the operator goes to it where it lies and takes it.
TEST(SimulatedOperatorTest, ATakeFromTheTableOfAnObjectOnTheFloorFetchesItFromThere) {
  twin::CellConfig cell_config = twin::LoadCellConfig(twin::DefaultCellPath());
  twin::ApplyOverride(&cell_config, "objects.labels=NON_FAULTY");
  const twin::Cell cell = twin::Cell::Build(cell_config);
  ScenarioConfig config = LoadScenarioConfig("");
  ApplyScenarioOverride(&config, "operator.deviation=0");
  TwinBackend twin(cell, config.control_period);
  ScenarioBackend backend = twin.backend();
  ScenarioLoop& loop = backend.loop;
  const double half_turn = std::sqrt(0.5);  // lying on its side, as it fell
  Place(cell, loop.data(), 0, {1.516, -0.355, 0.021}, Eigen::Vector4d(half_turn, half_turn, 0, 0));
  mj_forward(&loop.model(), loop.data());

  bool finished = false, done = false;
  std::string reason;
  std::mt19937_64 body(11), judgement(12);
  const std::unique_ptr<OperatorAgent> person = SimulatedOperatorFactory()(
      loop, OperatorContext{config, body, judgement, 13, [](const std::string&, nlohmann::json) {},
                            [&](int, bool ok, const std::string& why, double) {
                              finished = true;
                              done = ok;
                              reason = why;
                            }});
  for (int i = 0; i < 250; ++i) loop.Step();  // it comes to rest on the floor
  person->Start(OperatorTask{1, OperatorAction::kTakeAtStation, 0, "take from table"});
  person->Advance();
  const double deadline = loop.time() + 60.0;
  while (!finished && loop.time() < deadline) {
    ASSERT_NE(loop.Step(), LoopStatus::kFailed) << loop.status_text();
    person->Sense();
    person->PollActions();
    person->PollGestures();
  }
  ASSERT_TRUE(finished);
  EXPECT_TRUE(done) << reason;
  EXPECT_EQ(Holder(cell, loop.model(), 0), "operator");
}

}  // namespace
}  // namespace conchrc::app
