#include "app/bench/planning_bench.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "planning/engine.h"
#include "planning/generator.h"
#include "planning/model.h"
#include "planning/text_format.h"
#include "planning/traversal.h"

namespace conchrc::app::bench {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

double Since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

template <typename F>
double BestSeconds(int repetitions, F&& f) {
  double best = HUGE_VAL;
  for (int r = 0; r < repetitions; ++r) {
    const auto start = Clock::now();
    f();
    best = std::min(best, Since(start));
  }
  return best;
}

}  // namespace

// The original library's format and figures: 9 legs took 311 s to load, 10 legs did not load in
// 400 s (the paper's planning library).
json PlanningText(int legs) {
  const std::string text = planning::ToTextFormat(planning::TableAssemblyGraph(legs));
  std::size_t nodes = 0;
  const double seconds = BestSeconds(3, [&] {
    planning::ModelSpec spec;
    spec.name = "table";
    spec.graphs.push_back(planning::ParseTextGraph(text, "table.txt"));
    planning::Engine engine(std::make_shared<const planning::Model>(planning::BuildModel(spec)));
    nodes = engine.model().nodes().size();
  });
  return {{"benchmark", "planning_text_load"},
          {"legs", legs},
          {"nodes", nodes},
          {"load_ms", 1e3 * seconds}};
}

// The generated table assembly: load, then a run following the engine's first suggestion.
json PlanningScaling(int legs, int max_events) {
  const planning::ModelSpec spec = planning::TableAssembly(legs);
  std::shared_ptr<const planning::Model> model;
  const double load = BestSeconds(1, [&] {
    model = std::make_shared<const planning::Model>(planning::BuildModel(spec));
    planning::Engine engine(model);
  });
  planning::Engine engine(model, planning::EngineOptions{true});
  double suggest = 0, events = 0;
  int count = 0;
  while (count < max_events && !engine.solved()) {
    auto start = Clock::now();
    const std::vector<planning::Step> steps = planning::SuggestUpTo(engine, 8);
    suggest += Since(start);
    if (steps.empty() || steps.front().kind == planning::StepKind::kWait) break;
    const planning::Step& s = steps.front();
    start = Clock::now();
    planning::EventResult result;
    if (s.kind == planning::StepKind::kMeetNode) result = engine.MeetNode(s.node);
    if (s.kind == planning::StepKind::kSolveArc) result = engine.SolveArc(s.arc);
    if (s.kind == planning::StepKind::kDoAction) {
      result = engine.DoAction(s.action, s.agents.empty() ? planning::kNone : s.agents[0].agent);
    }
    events += Since(start);
    if (!result.ok()) break;
    ++count;
  }
  if (count == 0) throw std::runtime_error("planning: the table assembly suggested no event");
  return {{"benchmark", "planning_scaling"},
          {"shape", "table"},
          {"nodes", model->nodes().size()},
          {"load_ms", 1e3 * load},
          {"events", count},
          {"event_us", 1e6 * events / count},
          {"suggest8_us", 1e6 * suggest / count}};
}

}  // namespace conchrc::app::bench
