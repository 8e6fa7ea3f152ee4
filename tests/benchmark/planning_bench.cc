// Planning engine benchmarks: load time, per-event update time (eager and lazy costs) and
// suggestion time for generated graphs of 10 to 1,000,000 nodes (flat table assembly, wide and
// deep hierarchies, random graphs), with the heap held by the model and by the engine, and the
// original library's 9-leg and 10-leg flat table assemblies.
//
// Run: build-planning/tests/benchmark/conchrc_planning_bench
// (only the 10^5 and 10^6 rows: --benchmark_filter='/(100000|1000000)(/|$)')
#include <benchmark/benchmark.h>
#include <malloc.h>
#include <sched.h>
#include <sys/resource.h>

#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "planning/cost_forest.h"
#include "planning/engine.h"
#include "planning/generator.h"
#include "planning/huge_page_allocator.h"
#include "planning/text_format.h"
#include "planning/traversal.h"

namespace conchrc::planning {
namespace {

enum Shape { kTable = 0, kWide = 1, kDeep = 2, kRandom = 3 };
const char* kShapeNames[] = {"table", "wide", "deep", "random"};

ModelSpec Generate(int shape, int nodes) {
  switch (shape) {
    case kTable:
      return TableAssembly(std::max(1, (nodes - 3) / 3));
    case kWide:
      return WideHierarchy(std::max(1, nodes / 6));
    case kDeep: {
      const int chain = std::min(100, std::max(3, nodes));
      return DeepHierarchy(std::max(1, nodes / chain), chain);
    }
    default: {
      RandomGraphOptions options;
      options.nodes = nodes;
      options.window = 16;
      options.max_actions = 1;
      options.max_parents = 1;  // bounded sharing: per-use costs stay small (generator.h)
      return RandomModel(options, 7);
    }
  }
}

// Bytes the process's heap holds now (glibc's arena and its mapped chunks, and the model's blocks
// in huge pages): the difference around a construction is what it keeps allocated.
double HeapMiB() {
  const struct mallinfo2 info = mallinfo2();
  return static_cast<double>(info.uordblks + info.hblkhd + MappedHugePageBytes()) /
         (1024.0 * 1024.0);
}

// This thread's CPU time in the kernel (ms) and minor page faults so far (Linux).
struct KernelShare {
  double system_ms = 0;
  double faults = 0;
};
KernelShare KernelShareNow() {
  struct rusage usage {};
  getrusage(RUSAGE_THREAD, &usage);
  return {usage.ru_stime.tv_sec * 1e3 + usage.ru_stime.tv_usec * 1e-3,
          static_cast<double>(usage.ru_minflt)};
}

// AnonHugePages of the process now, MiB (/proc/self/smaps_rollup; 0 where it is unreadable).
double AnonHugeMiB() {
  std::ifstream in("/proc/self/smaps_rollup");
  std::string key;
  double kib = 0;
  while (in >> key) {
    if (key == "AnonHugePages:") {
      in >> kib;
      break;
    }
  }
  return kib / 1024.0;
}

// The first `limit` events of a run that follows the engine's first suggestion each time.
struct Script {
  std::vector<Step> events;
};
// With `frontier` the whole frontier is searched for a step that is not a leaf meet (the table's
// first 64 suggestions are all leaves: its scripted run would never move the frontier).
Script MakeScript(const Engine& start, std::size_t limit, bool frontier = false) {
  Engine e = start;
  Script script;
  while (script.events.size() < limit && !e.solved()) {
    // prefer steps that move the frontier (arcs, actions, reached states) over meeting leaves,
    // so that the script exercises cost propagation, not only leaf events
    const std::vector<Step> steps = frontier ? Suggest(e) : SuggestUpTo(e, 64);
    if (steps.empty()) break;
    // (all leaf meets: with `frontier` take the last, the deepest of the walk, which is the one
    // that unblocks an arc on the table's chain)
    const Step* pick = frontier ? &steps.back() : &steps.front();
    for (const Step& s : steps) {
      if (s.kind != StepKind::kMeetNode || !e.model().node(s.node).leaf) {
        pick = &s;
        break;
      }
    }
    const Step& s = *pick;
    EventResult result;
    if (s.kind == StepKind::kMeetNode) result = e.MeetNode(s.node);
    if (s.kind == StepKind::kSolveArc) result = e.SolveArc(s.arc);
    if (s.kind == StepKind::kDoAction)
      result = e.DoAction(s.action, s.agents.empty() ? kNone : s.agents.front().agent);
    if (s.kind == StepKind::kWait || !result.ok()) break;
    script.events.push_back(s);
  }
  return script;
}

void Apply(Engine& e, const Step& s) {
  if (s.kind == StepKind::kMeetNode) benchmark::DoNotOptimize(e.MeetNode(s.node));
  if (s.kind == StepKind::kSolveArc) benchmark::DoNotOptimize(e.SolveArc(s.arc));
  if (s.kind == StepKind::kDoAction)
    benchmark::DoNotOptimize(
        e.DoAction(s.action, s.agents.empty() ? kNone : s.agents.front().agent));
}

void BM_Load(benchmark::State& state) {
  const ModelSpec spec =
      Generate(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  std::size_t nodes = 0;
  double model_mib = 0, engine_mib = 0, lazy_mib = 0, system_ms = 0, faults = 0, huge_mib = 0;
  // (the heap statistics are read with the timing paused: mallinfo2 walks glibc's free lists,
  // and after the random shape's generation its three calls were about 20 ms of the timed load,
  // until 2026-12-17, session 12; the table's warm load did not change)
  for (auto _ : state) {
    state.PauseTiming();
    const double before = HeapMiB();
    const KernelShare kernel_start = KernelShareNow();
    state.ResumeTiming();
    auto model = std::make_shared<const Model>(BuildModel(spec));
    state.PauseTiming();
    const double built = HeapMiB();
    state.ResumeTiming();
    Engine engine(model);  // initial feasibility and costs from scratch
    nodes = model->nodes().size();
    benchmark::DoNotOptimize(engine.remaining_cost());
    state.PauseTiming();
    const KernelShare end = KernelShareNow();
    model_mib = built - before;
    engine_mib = HeapMiB() - built;
    system_ms += end.system_ms - kernel_start.system_ms;
    faults += end.faults - kernel_start.faults;
    huge_mib = AnonHugeMiB();
    {
      const double start = HeapMiB();
      const Engine lazy(model, EngineOptions{false, true});
      lazy_mib = HeapMiB() - start;
    }
    state.ResumeTiming();
  }
  state.counters["model_MiB"] = model_mib;
  state.counters["engine_MiB"] = engine_mib;
  state.counters["lazy_engine_MiB"] = lazy_mib;
  // per load: the kernel's share (page faults, their clearing) and the huge pages held after it
  state.counters["sys_ms"] = benchmark::Counter(system_ms, benchmark::Counter::kAvgIterations);
  state.counters["faults"] = benchmark::Counter(faults, benchmark::Counter::kAvgIterations);
  state.counters["huge_MiB"] = huge_mib;
  state.counters["cpu"] = sched_getcpu();
  state.SetLabel(std::string(kShapeNames[state.range(0)]) + " nodes=" + std::to_string(nodes));
}

// The lazy engine's own construction (shift forest + costs) on top of a built model.
void BM_LazyEngine(benchmark::State& state) {
  const auto model = std::make_shared<const Model>(
      BuildModel(Generate(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)))));
  std::size_t attached = 0;
  for (auto _ : state) {
    const Engine engine(model, EngineOptions{false, true});
    benchmark::DoNotOptimize(engine.remaining_cost());
  }
  attached = CostForest(*model).attached();
  state.counters["attached"] = static_cast<double>(attached) / model->nodes().size();
  state.SetLabel(std::string(kShapeNames[state.range(0)]) +
                 " nodes=" + std::to_string(model->nodes().size()));
}

// Times `script` applied to a copy of `start` (the copy, and freeing the last one, untimed), as a
// per-event counter. (Until session 11 the copy was freed at the end of each timed iteration: at
// 10^6 nodes that put about 1-2 ms of munmap into every 200 events.)
void TimeScript(benchmark::State& state, const Engine& start, const Script& script) {
  std::optional<Engine> e;
  for (auto _ : state) {
    state.PauseTiming();
    e.reset();
    e.emplace(start);
    state.ResumeTiming();
    for (const Step& s : script.events) Apply(*e, s);
  }  // (the last copy is freed after the timed loop)
  state.counters["per_event"] =
      benchmark::Counter(static_cast<double>(state.iterations() * script.events.size()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

// Third argument: 1 = lazy costs (EngineOptions::lazy_costs), 0 = eager propagation. Each
// iteration applies the whole script to a fresh copy of the start (the copy untimed);
// `per_event` is the time per event.
void BM_Event(benchmark::State& state) {
  const int shape = static_cast<int>(state.range(0));
  const auto model =
      std::make_shared<const Model>(BuildModel(Generate(shape, static_cast<int>(state.range(1)))));
  const bool lazy = state.range(2) != 0;
  const Engine start(model, EngineOptions{true, lazy});
  // the script is made with lazy costs (the same events: the engines agree, property_test.cc)
  const Script script = MakeScript(Engine(model, EngineOptions{true, true}), 200, shape == kTable);
  if (script.events.empty()) {
    state.SkipWithError("no events");
    return;
  }
  TimeScript(state, start, script);
  state.SetLabel(std::string(kShapeNames[shape]) + (lazy ? " lazy" : " eager") +
                 " nodes=" + std::to_string(model->nodes().size()) +
                 " script=" + std::to_string(script.events.size()));
}

// The deep hierarchy with the events at its bottom: the run is first driven (untimed: in every
// layer but the last, c0 met and the arcs a1 .. a<chain/2 - 1> solved, which activates the layer
// below through the refined arc) until the deepest layer is active, so that every event changes
// the remaining cost of the refined arc's parent in every layer above. (DeepHierarchy: each such
// node has an unrefined alternative, so it is a root of the shift forest and is recomputed.)
// Second argument as BM_Event's third (1 = lazy).
void DriveToTheBottom(Engine& e, int layers, int chain) {
  benchmark::DoNotOptimize(e.MeetNode("layer0/c0"));
  for (int layer = 0; layer + 1 < layers; ++layer) {
    for (int i = 1; i < chain / 2; ++i) {
      const EventResult result =
          e.SolveArc("layer" + std::to_string(layer) + "/a" + std::to_string(i));
      if (!result.ok()) return;
    }
  }
}

void BM_DeepEvent(benchmark::State& state) {
  const int nodes = static_cast<int>(state.range(0)), chain = std::min(100, std::max(3, nodes));
  const int layers = std::max(1, nodes / chain);
  const auto model = std::make_shared<const Model>(BuildModel(DeepHierarchy(layers, chain)));
  const bool lazy = state.range(1) != 0;
  Engine start(model, EngineOptions{true, lazy});
  DriveToTheBottom(start, layers, chain);
  const GraphId bottom = model->FindGraph("layer" + std::to_string(layers - 1));
  // (the script is made with lazy costs: the engines agree, property_test.cc)
  Engine lazy_start(model, EngineOptions{true, true});
  DriveToTheBottom(lazy_start, layers, chain);
  const Script script = MakeScript(lazy_start, 200);
  if (bottom == kNone || !start.active(bottom) || script.events.empty()) {
    state.SkipWithError("the bottom layer was not reached");
    return;
  }
  TimeScript(state, start, script);
  state.counters["layers_above"] = static_cast<double>(model->graph(bottom).depth);
  state.SetLabel(std::string("deep, events in the bottom layer") + (lazy ? " lazy" : " eager") +
                 " nodes=" + std::to_string(model->nodes().size()) +
                 " script=" + std::to_string(script.events.size()));
}
// (eager not at 10^6: driving 10,000 layers to the bottom is 490,000 events, each recomputing
// every layer above it, about 2.5e9 recomputations before the first timed event; lazily each is
// one shift, cost_forest.h "Slack")
BENCHMARK(BM_DeepEvent)
    ->Args({1000, 1})
    ->Args({10000, 1})
    ->Args({100000, 1})
    ->Args({1000000, 1})
    ->Args({100000, 0})
    ->Unit(benchmark::kMicrosecond);

void BM_Suggest(benchmark::State& state) {
  const auto model = std::make_shared<const Model>(
      BuildModel(Generate(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)))));
  Engine e(model, EngineOptions{true, true});
  const Script script = MakeScript(e, 100, static_cast<int>(state.range(0)) == kTable);
  for (const Step& s : script.events) Apply(e, s);  // somewhere into the run
  const std::size_t limit = static_cast<std::size_t>(state.range(2));
  std::size_t steps = 0;
  for (auto _ : state) {
    const std::vector<Step> suggested = SuggestUpTo(e, limit == 0 ? kAllSteps : limit);
    steps = suggested.size();
    benchmark::DoNotOptimize(suggested.data());
  }
  state.SetLabel(std::string(kShapeNames[state.range(0)]) + " nodes=" +
                 std::to_string(model->nodes().size()) + " steps=" + std::to_string(steps));
}

constexpr int kSizes[] = {10, 100, 1000, 10000, 100000, 1000000};

void Sizes(benchmark::internal::Benchmark* b) {
  for (int shape = 0; shape < 4; ++shape)
    for (int nodes : kSizes) b->Args({shape, nodes});
}
void EventSizes(benchmark::internal::Benchmark* b) {
  for (int shape = 0; shape < 4; ++shape)
    for (int nodes : kSizes)
      for (int lazy : {0, 1}) b->Args({shape, nodes, lazy});
}

BENCHMARK(BM_Load)->Apply(Sizes)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_LazyEngine)->Apply(Sizes)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Event)->Apply(EventSizes)->Unit(benchmark::kMicrosecond);
// Third argument: at most that many steps (0 = every step of the cheapest path's frontier).
void SuggestSizes(benchmark::internal::Benchmark* b) {
  for (int shape = 0; shape < 4; ++shape)
    for (int nodes : kSizes)
      for (int limit : {8, 0}) b->Args({shape, nodes, limit});
}
BENCHMARK(BM_Suggest)->Apply(SuggestSizes)->Unit(benchmark::kMicrosecond);

// The original library's figures: 9 legs load in 311 s, 10 legs do not load in 400 s.
void BM_TableTextLoad(benchmark::State& state) {
  const int legs = static_cast<int>(state.range(0));
  const std::string text = ToTextFormat(TableAssemblyGraph(legs));
  for (auto _ : state) {
    ModelSpec spec;
    spec.name = "table";
    spec.graphs.push_back(ParseTextGraph(text, "table.txt"));
    Engine engine(std::make_shared<const Model>(BuildModel(spec)));
    benchmark::DoNotOptimize(engine.remaining_cost());
  }
  state.SetLabel(std::to_string(legs) + " legs, 4^" + std::to_string(legs) + " paths");
}
BENCHMARK(BM_TableTextLoad)->Arg(9)->Arg(10)->Unit(benchmark::kMicrosecond);

void BM_TableEvent(benchmark::State& state) {
  const auto model =
      std::make_shared<const Model>(BuildModel(TableAssembly(static_cast<int>(state.range(0)))));
  const Engine start(model, EngineOptions{true});
  const Script script = MakeScript(start, 1000);
  Engine e = start;
  std::size_t next = 0;
  for (auto _ : state) {
    if (next == script.events.size()) {
      state.PauseTiming();
      e = start;
      next = 0;
      state.ResumeTiming();
    }
    Apply(e, script.events[next++]);
  }
  state.SetLabel(std::to_string(state.range(0)) + " legs, whole run of " +
                 std::to_string(script.events.size()) + " events");
}
BENCHMARK(BM_TableEvent)->Arg(9)->Arg(10)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace conchrc::planning
