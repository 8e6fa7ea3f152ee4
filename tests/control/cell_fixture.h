// Shared helpers of the execution-manager and predictor tests: the inspection cell built once
// per test binary (with an object size option), a physics loop with an ExecutionManager, and a
// runner that steps until an acknowledgement arrives while checking the paper's velocity limits
// at every physics step.
#ifndef CONCHRC_TESTS_CONTROL_CELL_FIXTURE_H_
#define CONCHRC_TESTS_CONTROL_CELL_FIXTURE_H_

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <optional>
#include <random>

#include "control/execution_manager.h"
#include "control/knowledge.h"
#include "control/predictor.h"
#include "control/velocity_limits.h"
#include "twin/cell.h"
#include "twin/physics_loop.h"

namespace conchrc::control::testing {

// The cell, built once per object radius (m) and kept for the binary's lifetime.
inline const twin::Cell& SharedCell(double object_radius) {
  static std::map<double, std::unique_ptr<twin::Cell>> cells;
  auto& cell = cells[object_radius];
  if (!cell) {
    twin::CellConfig config = twin::LoadCellConfig(twin::DefaultCellPath());
    config.objects.radius = object_radius;
    cell = std::make_unique<twin::Cell>(twin::Cell::Build(config));
  }
  return *cell;
}

// Largest measured speeds over every step.
struct SpeedStats {
  double arm_joint = 0.0;     // rad/s, any arm joint of either robot
  double base_linear = 0.0;   // m/s
  double base_angular = 0.0;  // rad/s
};

// A twin loop with an execution manager over the loop's own model copy, where the twin's
// welds live (MuJoCo 2.2.2 keeps eq_active/eq_data in mjModel), as the app does.
struct Twin {
  explicit Twin(const twin::Cell& c, ExecutionConfig config = {}, std::uint64_t seed = 7)
      : cell(c), loop(c), random(seed) {
    config.names = c.controller_names();  // as the app does: the cell's names, always
    model = loop.mutable_model();
    manager = std::make_unique<ExecutionManager>(std::move(config), model, *loop.data(),
                                                 &loop.controllers(), &random);
    manager->knowledge() = DefaultKnowledge(*model, *loop.data(), c.places().robots);
    for (const twin::CellRobot& robot : cell.robots()) {
      for (size_t j = 0; j < robot.joints.size(); ++j) {
        const char* name = mj_id2name(model, mjOBJ_JOINT, robot.joints[j]);
        const std::string n = name ? name : "";
        if (n.rfind("base_", 0) == 0 || n.find("finger") != std::string::npos || n == "head_pan") {
          continue;
        }
        arm_dofs.push_back(robot.dofs[j]);
      }
    }
    base_x = model->jnt_dofadr[cell.JointId("base_x")];
    base_y = model->jnt_dofadr[cell.JointId("base_y")];
    base_theta = model->jnt_dofadr[cell.JointId("base_theta")];
  }

  // Puts object `k` standing at `position` (centre, world) at rest, and refreshes the knowledge.
  void PlaceObject(int k, const Eigen::Vector3d& position) {
    const int joint = cell.objects()[static_cast<size_t>(k)].joint;
    mjData* d = loop.data();
    const int q = model->jnt_qposadr[joint], v = model->jnt_dofadr[joint];
    for (int i = 0; i < 3; ++i) d->qpos[q + i] = position[i];
    d->qpos[q + 3] = 1;
    d->qpos[q + 4] = d->qpos[q + 5] = d->qpos[q + 6] = 0;
    for (int i = 0; i < 6; ++i) d->qvel[v + i] = 0;
    mj_forward(model, d);
    UpdateObjectPositions(*d, &manager->knowledge());
  }

  Eigen::Vector3d ObjectPosition(int k) const {
    const int body = cell.objects()[static_cast<size_t>(k)].body;
    return Eigen::Vector3d(loop.data().xpos + 3 * body);
  }

  void Track() {
    const mjData& d = *loop.data();
    for (int dof : arm_dofs) speeds.arm_joint = std::max(speeds.arm_joint, std::abs(d.qvel[dof]));
    speeds.base_linear = std::max(speeds.base_linear, std::hypot(d.qvel[base_x], d.qvel[base_y]));
    speeds.base_angular = std::max(speeds.base_angular, std::abs(d.qvel[base_theta]));
  }

  // Starts `request` on `agent` and steps until its acknowledgement (or `timeout` s).
  std::optional<Acknowledgement> Run(Agent agent, const ActionRequest& request,
                                     double timeout = 80.0) {
    const StartResult started = manager->Start(agent, request, loop.time());
    if (!started) return std::nullopt;
    return Await(agent, timeout);
  }

  std::optional<Acknowledgement> Await(Agent agent, double timeout = 80.0) {
    const double end = loop.time() + timeout;
    while (loop.time() < end) {
      if (!loop.Step()) return std::nullopt;
      Track();
      Acknowledgement ack;
      while (manager->PollAcknowledgement(&ack)) {
        acks.push_back(ack);
        if (ack.agent == agent) return ack;
      }
    }
    return std::nullopt;
  }

  const twin::Cell& cell;
  twin::PhysicsLoop loop;
  std::mt19937_64 random;
  mjModel* model = nullptr;
  std::unique_ptr<ExecutionManager> manager;
  std::vector<int> arm_dofs;
  int base_x = -1, base_y = -1, base_theta = -1;
  SpeedStats speeds;
  std::vector<Acknowledgement> acks;
};

// The predictor's configuration for `cell`, as the app makes it (its gravity-compensated dofs,
// its controllers' names).
inline PredictorConfig PredictorConfigFor(const twin::Cell& cell) {
  PredictorConfig config;
  config.gravity_compensated_dofs = cell.gravity_compensated_dofs();
  config.execution.names = cell.controller_names();
  return config;
}

// A table spot in front of Baxter's right arm (the operator's put-down place).
inline Eigen::Vector3d TableSpot(const twin::Cell& cell) {
  const mjModel& m = cell.model();
  const int table = cell.BodyId("table");
  const double top = m.body_pos[3 * table + 2] + 0.75;  // the table's top height (cell yaml)
  (void)top;
  const double h = 2 * m.geom_size[3 * m.body_geomadr[cell.objects()[0].body] + 1];
  return {0.75, -0.1, 0.75 + h / 2 + 0.001};
}

}  // namespace conchrc::control::testing

#endif  // CONCHRC_TESTS_CONTROL_CELL_FIXTURE_H_
