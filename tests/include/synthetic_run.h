// A synthetic run for the report and batch tests: a deterministic event sequence in the schema
// of docs/scenario.md (seeded, like a scenario run), with the youBot fetching `objects` objects
// for the operator and Baxter inspecting them, concurrently or one agent at a time, and
// deterministic module times. It exercises the reports without the physics.
#ifndef CONCHRC_TESTS_SYNTHETIC_RUN_H_
#define CONCHRC_TESTS_SYNTHETIC_RUN_H_

#include <algorithm>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "app/report/run_recorder.h"

namespace conchrc::testing {

// The events of a synthetic run, in time order.
inline std::vector<nlohmann::json> SyntheticEvents(std::uint64_t seed, const std::string& mode,
                                                   int objects = 3) {
  using nlohmann::json;
  std::mt19937_64 rng(seed);
  const auto draw = [&](double low, double high) {
    return std::uniform_real_distribution<double>(low, high)(rng);
  };
  const bool sequential = mode == "sequential";
  struct Timed {
    double t;
    int order;  // finishes (0) before starts (1) at one time; then insertion order
    int sequence;
    json event;
  };
  std::vector<Timed> timed;
  int sequence = 0;
  const auto add = [&](double t, int order, json event) {
    event["t"] = t;
    timed.push_back({t, order, sequence++, std::move(event)});
  };
  double cursor = 0.0;  // sequential: the one agent acting ends here
  double youbot_free = 0.0;
  double baxter_free = 0.0;
  const auto act = [&](const std::string& agent, const std::string& action,
                       const std::string& graph, int object, double earliest, double duration,
                       bool failed = false) {
    const double start = sequential ? std::max(cursor, earliest) : earliest;
    const double end = start + duration;
    add(start, 1,
        {{"type", "action_started"},
         {"agent", agent},
         {"action", action},
         {"graph", graph},
         {"arc", action},
         {"object", object}});
    add(end, 0,
        {{"type", "action_finished"},
         {"agent", agent},
         {"action", action},
         {"graph", graph},
         {"arc", action},
         {"object", object},
         {"result", failed ? "failed" : "done"},
         {"reason", failed ? "grasp_failed" : ""},
         {"duration", duration}});
    cursor = std::max(cursor, end);
    return end;
  };
  json object_list = json::array();
  for (int k = 0; k < objects; ++k) {
    object_list.push_back({{"name", "cylinder_" + std::to_string(k)},
                           {"label", k % 2 == 0 ? "faulty" : "non_faulty"}});
  }
  add(0.0, 0, {{"type", "run_started"}, {"mode", mode}, {"seed", seed}, {"objects", object_list}});
  double end = 0.0;
  for (int k = 0; k < objects; ++k) {
    const std::string g1 = "youbot#" + std::to_string(k + 1);
    const std::string g2 = "baxter#" + std::to_string(k + 1);
    double t = act("youbot_base", "move to object", g1, k, youbot_free, draw(15.0, 25.0));
    t = act("youbot_arm", "approach", g1, k, t, draw(4.0, 8.0));
    if (draw(0.0, 1.0) < 0.3) {
      t = act("youbot_arm", "grasp", g1, k, t, draw(1.0, 3.0), true);
      add(t, 0,
          {{"type", "fault"}, {"kind", "grasp_failed"}, {"agent", "youbot_arm"}, {"object", k}});
    }
    t = act("youbot_arm", "grasp", g1, k, t, draw(1.0, 3.0));
    t = act("youbot_base", "move to operator", g1, k, t, draw(15.0, 25.0));
    t = act("operator", "pick up gesture", g1, k, t, draw(1.5, 3.0));
    add(t, 0,
        {{"type", "gesture"},
         {"gesture", "pick_up"},
         {"performed", true},
         {"recognised", "pick_up"},
         {"attempt", 1}});
    t = act("youbot_arm", "open gripper", g1, k, t, draw(0.5, 1.5));
    t = act("operator", "put down", g1, k, t, draw(2.0, 4.0));
    youbot_free = t;
    // Baxter: the right arm inspects; the left arm takes non-faulty objects (a hand-over).
    double b =
        act("baxter_right", "approach object", g2, k, std::max(t, baxter_free), draw(6.0, 10.0));
    b = act("baxter_right", "check object status", g2, k, b, draw(4.0, 6.0));
    const bool faulty = k % 2 == 0;
    add(b, 0,
        {{"type", "perception"},
         {"object", k},
         {"result", faulty ? "faulty" : "non_faulty"},
         {"confidence", draw(0.8, 1.0)},
         {"views", 3},
         {"truth", faulty ? "faulty" : "non_faulty"}});
    if (faulty) {
      b = act("baxter_right", "approach faulty box", g2, k, b, draw(5.0, 7.0));
    } else {
      // Both arms move to the hand-over pose at once.
      const double right = act("baxter_right", "right to hand-over pose", g2, k, b, draw(5.0, 7.0));
      const double left = act("baxter_left", "left to hand-over pose", g2, k,
                              sequential ? right : b, draw(5.0, 7.0));
      b = act("baxter_left", "approach non-faulty box", g2, k, std::max(right, left),
              draw(5.0, 7.0));
    }
    add(b, 0,
        {{"type", "object_final"},
         {"object", k},
         {"label", faulty ? "faulty" : "non_faulty"},
         {"where", faulty ? "faulty_box" : "non_faulty_box"},
         {"why", ""}});
    baxter_free = b;
    end = std::max(end, b);
  }
  end = act("operator", "final check", "end", -1, end, draw(8.0, 12.0));
  add(end, 0, {{"type", "run_finished"}, {"total", end}, {"status", "completed"}, {"reason", ""}});
  std::stable_sort(timed.begin(), timed.end(), [](const Timed& a, const Timed& b) {
    if (a.t != b.t) return a.t < b.t;
    if (a.order != b.order) return a.order < b.order;
    return a.sequence < b.sequence;
  });
  std::vector<json> events;
  for (Timed& entry : timed) events.push_back(std::move(entry.event));
  return events;
}

// Writes a synthetic run into `recorder`, with module times that depend only on the seed.
inline void SyntheticRun(std::uint64_t seed, report::PlanningMode mode,
                         report::RunRecorder& recorder, int objects = 3) {
  for (const nlohmann::json& event : SyntheticEvents(seed, report::ToString(mode), objects))
    recorder.Event(event);
  const double scale = 1.0 + static_cast<double>(seed % 5) * 0.1;
  recorder.AddModuleTime(report::Side::kBaxter, report::Module::kTaskRepresentation, 0.5 * scale);
  recorder.AddModuleTime(report::Side::kBaxter, report::Module::kTaskPlanner, 0.02 * scale);
  recorder.AddModuleTime(report::Side::kBaxter, report::Module::kSimulator, 3.5 * scale);
  recorder.AddModuleTime(report::Side::kYoubot, report::Module::kTaskRepresentation, 0.4 * scale);
  recorder.AddModuleTime(report::Side::kYoubot, report::Module::kTaskPlanner, 0.02 * scale);
  recorder.AddModuleTime(report::Side::kYoubot, report::Module::kSimulator, 2.7 * scale);
  recorder.SetModelHash("synthetic-model");
}

}  // namespace conchrc::testing

#endif  // CONCHRC_TESTS_SYNTHETIC_RUN_H_
