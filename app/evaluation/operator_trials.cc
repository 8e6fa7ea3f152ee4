#include "app/evaluation/operator_trials.h"

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>

#include "app/evaluation/operator_session.h"

namespace conchrc::app {

using twin::Behaviour;
using twin::Cell;
using twin::ImuSampler;
using twin::ImuSamplerConfig;
using twin::OperatorAck;
using twin::OperatorModel;
using twin::OperatorModelConfig;
using twin::OperatorRequest;
using twin::PhysicsLoop;
using twin::StartResult;
using twin::ToString;

namespace {

// One session's trials appended to out (see RecordOperatorTrials).
void RecordSession(const Cell& cell, const OperatorTrialsConfig& config, std::uint64_t seed,
                   const std::string& tag, std::vector<perception::ActivityTrials>& out) {
  OperatorModelConfig operator_config = config.operator_config;
  operator_config.sloppy_gesture_probability = 0.0;
  OperatorSession session(cell, seed, config.imu, operator_config);
  const Eigen::Vector3d station = session.op().BasePose(session.data());
  const double facing = station.z();

  const auto pause = [&] {
    OperatorRequest idle;
    idle.behaviour = Behaviour::kIdle;
    idle.react = false;
    idle.duration = session.Uniform(0.3, 1.0);
    session.Run(idle);
  };
  // `lowered`: from the hanging arm (a retract first), else from where the last motion left it
  const auto gesture = [&](int activity, bool model, bool lowered) {
    if (lowered) {
      OperatorRequest lower;
      lower.behaviour = Behaviour::kRetract;
      session.Run(lower);
    }
    OperatorRequest request;
    request.behaviour = activity == 1 ? Behaviour::kPickUpGesture : Behaviour::kPutDownGesture;
    const OperatorAck ack = session.Run(request);
    const double lead = session.Uniform(0.0, config.lead_s);
    // let the tail be recorded
    while (session.time() < ack.gesture_end + config.tail_s + 0.05) session.Step();
    auto& trials = model ? out[static_cast<std::size_t>(activity)].model_trials
                         : out[static_cast<std::size_t>(activity)].test_trials;
    trials.push_back(session.Cut(ack.gesture_start - lead, ack.gesture_end + config.tail_s,
                                 "twin operator " + tag +
                                     out[static_cast<std::size_t>(activity)].activity + " " +
                                     std::to_string(trials.size())));
    pause();
  };

  // the gestures, interleaved so both see the same range of starting states: each starts from
  // the hanging arm every other time (alternating, not drawn: with a few trials a coin could give
  // a model one such start in eight, an outlier that loosens its threshold)
  for (int i = 0; i < config.model_trials + config.test_trials; ++i) {
    const bool model = i < config.model_trials;
    gesture(1, model, i % 2 == 0);
    gesture(2, model, i % 2 == 1);
  }
  for (int i = 0; i < config.test_trials; ++i) {
    // idle: standing with the arm where the last motion left it
    {
      const double from = session.time();
      OperatorRequest idle;
      idle.behaviour = Behaviour::kIdle;
      idle.react = false;
      idle.duration = session.Uniform(2.0, 3.5);
      session.Run(idle);
      out[0].test_trials.push_back(
          session.Cut(from, session.time(), "twin operator " + tag + "idle " + std::to_string(i)));
    }
    // reach to a point on the table in front of the operator, and back
    {
      const Eigen::Vector3d base = session.op().BasePose(session.data());
      std::optional<OperatorAck> there;
      for (int attempt = 0; attempt < 20 && !there; ++attempt) {
        // a point on the right-hand side of the table edge (a draw out of reach is drawn again)
        const double ahead = session.Uniform(0.2, 0.4), aside = session.Uniform(-0.3, -0.1);
        OperatorRequest reach;
        reach.behaviour = Behaviour::kReach;
        reach.point =
            Eigen::Vector3d(base.x() + ahead * std::cos(facing) - aside * std::sin(facing),
                            base.y() + ahead * std::sin(facing) + aside * std::cos(facing),
                            session.Uniform(0.85, 1.1));
        there = session.TryRun(reach);
      }
      if (!there) {
        std::fprintf(stderr, "operator trials: no reachable reach target drawn\n");
        std::abort();
      }
      OperatorRequest back;
      back.behaviour = Behaviour::kRetract;
      const OperatorAck end = session.Run(back);
      out[3].test_trials.push_back(
          session.Cut(there->motion_start, end.end_time,
                      "twin operator " + tag + "reach " + std::to_string(i)));
    }
    // walk sideways along the table edge and back
    {
      const double side = session.Uniform(0.5, 1.0) * (i % 2 == 0 ? 1.0 : -1.0);
      OperatorRequest walk;
      walk.behaviour = Behaviour::kWalk;
      walk.base = Eigen::Vector3d(station.x(), station.y() + side, facing);
      const OperatorAck there = session.Run(walk);
      walk.base = station;
      const OperatorAck end = session.Run(walk);
      out[4].test_trials.push_back(session.Cut(
          there.motion_start, end.end_time, "twin operator " + tag + "walk " + std::to_string(i)));
    }
    pause();
  }
}

}  // namespace

std::vector<perception::ActivityTrials> RecordOperatorTrials(const Cell& cell,
                                                             const OperatorTrialsConfig& config) {
  if (config.model_trials < 0 || config.test_trials < 0 || config.sessions < 1 ||
      !(config.lead_s >= 0) || !(config.tail_s >= 0)) {
    throw std::invalid_argument(
        "operator trials: trial counts and lead/tail must be >= 0, sessions >= 1");
  }
  std::vector<perception::ActivityTrials> out(5);
  out[0].activity = "idle";
  out[1].activity = "pick_up";
  out[2].activity = "put_down";
  out[3].activity = "reach";
  out[4].activity = "walk";
  for (int s = 0; s < config.sessions; ++s) {
    const std::uint64_t seed = config.seed + static_cast<std::uint64_t>(s);
    RecordSession(cell, config, seed, "session " + std::to_string(seed) + " ", out);
  }
  return out;
}

void WriteOperatorTrials(const std::vector<perception::ActivityTrials>& trials,
                         const std::string& root) {
  char name[32];
  for (const auto& activity : trials) {
    for (std::size_t i = 0; i < activity.model_trials.size(); ++i) {
      std::snprintf(name, sizeof name, "model_%03zu.txt", i);
      perception::WriteAccelTrialFile(
          std::filesystem::path(root) / (activity.activity + "_MODEL") / name,
          activity.model_trials[i]);
    }
    for (std::size_t i = 0; i < activity.test_trials.size(); ++i) {
      std::snprintf(name, sizeof name, "test_%03zu.txt", i);
      perception::WriteAccelTrialFile(std::filesystem::path(root) / activity.activity / name,
                                      activity.test_trials[i]);
    }
  }
}

LiveSession RecordLiveSession(const Cell& cell, const LiveSessionConfig& config) {
  if (config.rounds < 1) throw std::invalid_argument("live session: rounds must be >= 1");
  OperatorSession session(cell, config.seed, config.imu, config.operator_config);
  LiveSession out;
  const auto label = [&out](std::string activity, double from, double to) {
    if (to > from) out.labels.push_back({std::move(activity), from, to});
  };
  // runs a behaviour and labels its reaction time, its motion (and a gesture's parts)
  const auto run = [&](const OperatorRequest& request) {
    const OperatorAck ack = session.Run(request);
    label("wait", ack.start_time, ack.motion_start);
    if (ack.behaviour == Behaviour::kPickUpGesture || ack.behaviour == Behaviour::kPutDownGesture) {
      label("ready", ack.motion_start, ack.gesture_start);
      label(std::string(ToString(ack.behaviour)), ack.gesture_start, ack.gesture_end);
      label("ready", ack.gesture_end, ack.end_time);
      out.sloppy_gestures += ack.sloppy ? 1 : 0;
    } else {
      label(std::string(ToString(ack.behaviour)), ack.motion_start, ack.end_time);
    }
    return ack;
  };
  const Eigen::Vector3d station = session.op().BasePose(session.data());
  const double facing = station.z();
  const auto table_point = [&](double ahead_lo, double ahead_hi) {
    const Eigen::Vector3d base = session.op().BasePose(session.data());
    const double ahead = session.Uniform(ahead_lo, ahead_hi), aside = session.Uniform(-0.3, -0.1);
    return Eigen::Vector3d(base.x() + ahead * std::cos(facing) - aside * std::sin(facing),
                           base.y() + ahead * std::sin(facing) + aside * std::cos(facing),
                           session.Uniform(0.85, 1.05));
  };
  const auto reach_and_retract = [&] {
    for (int attempt = 0; attempt < 20; ++attempt) {
      OperatorRequest reach;
      reach.behaviour = Behaviour::kReach;
      reach.point = table_point(0.2, 0.4);
      if (!session.op().Start(reach, session.data()).accepted) continue;
      for (;;) {
        session.Step();
        if (auto ack = session.op().PopAck()) {
          label("wait", ack->start_time, ack->motion_start);
          label("reach", ack->motion_start, ack->end_time);
          break;
        }
      }
      OperatorRequest back;
      back.behaviour = Behaviour::kRetract;
      run(back);
      return;
    }
    std::fprintf(stderr, "live session: no reachable reach target drawn\n");
    std::abort();
  };
  const auto walk_to = [&](double side) {
    OperatorRequest walk;
    walk.behaviour = Behaviour::kWalk;
    walk.base = Eigen::Vector3d(station.x(), station.y() + side, facing);
    run(walk);
  };
  const auto gesture = [&](Behaviour behaviour) {
    OperatorRequest request;
    request.behaviour = behaviour;
    run(request);
  };
  for (int round = 0; round < config.rounds; ++round) {
    OperatorRequest idle;
    idle.behaviour = Behaviour::kIdle;
    idle.react = round > 0;
    idle.duration = session.Uniform(1.0, 3.0);
    run(idle);
    gesture(Behaviour::kPickUpGesture);
    const double side = session.Uniform(0.5, 1.0) * (round % 2 == 0 ? 1.0 : -1.0);
    if (round % 2 == 1) {
      // the arm still in the ready pose the gesture left it in: walk, then reach from there
      walk_to(side);
      reach_and_retract();
    } else {
      OperatorRequest back;
      back.behaviour = Behaviour::kRetract;
      run(back);
      walk_to(side);
      reach_and_retract();
    }
    walk_to(0.0);
    reach_and_retract();
    gesture(Behaviour::kPutDownGesture);
    if (round % 3 == 2) {
      OperatorRequest check;
      check.behaviour = Behaviour::kFinalCheck;
      run(check);
    }
    if (round % 2 == 0) {
      // a walk with the arm in the ready pose, then back to the hanging arm
      walk_to(-side * 0.5);
      walk_to(0.0);
      OperatorRequest back;
      back.behaviour = Behaviour::kRetract;
      run(back);
    }
  }
  // let the last windows be classified
  const double end = session.time() + 2.0;
  while (session.time() < end) session.Step();
  label("idle", out.labels.empty() ? 0.0 : out.labels.back().end_s, session.time());
  out.samples = session.TakeSamples();
  return out;
}

}  // namespace conchrc::app
