// Predictor benchmark: speed of the fast kinematic tier (Predict) and of the exact closed loop
// (Simulate), and their error against the durations then measured in the twin.
//
// First a table: the Baxter inspection / hand-over / placing sequence and youBot base moves,
// run in the twin; before each action, Predict (timed over repeats) and Simulate (once), then
// the twin runs it. Errors are (predicted - measured) / measured. Then Google Benchmark cases
// for the 18-second check-object-status behaviour and a base move.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "control/predictor.h"
#include "tests/control/cell_fixture.h"

namespace conchrc::control {
namespace {

using testing::SharedCell;
using testing::TableSpot;
using testing::Twin;
using Clock = std::chrono::steady_clock;

PredictorConfig ConfigFor(const twin::Cell& cell) {
  PredictorConfig config;
  config.gravity_compensated_dofs = cell.gravity_compensated_dofs();
  config.execution.names = cell.controller_names();
  return config;
}

struct Action {
  Agent agent;
  ActionRequest request;
};

std::string Name(const Action& a) {
  return std::string(ToString(a.agent)) + " " + std::string(ToString(a.request.kind)) + " " +
         std::string(ToString(a.request.target));
}

struct Errors {
  std::vector<double> fast, exact;
  double predict_ms = 0.0, predicted_s = 0.0;  // sums, for predictions per second
  int predictions = 0;
};

void Table(Twin* twin, Errors* errors, const std::vector<Action>& actions) {
  Predictor predictor(*twin->model, *twin->loop.data(), ConfigFor(twin->cell));
  for (const Action& a : actions) {
    constexpr int kRepeats = 20;
    Prediction fast;
    const auto t0 = Clock::now();
    for (int r = 0; r < kRepeats; ++r) {
      fast =
          predictor.Predict(*twin->model, *twin->loop.data(), *twin->manager, a.agent, a.request);
    }
    const double fast_ms =
        std::chrono::duration<double, std::milli>(Clock::now() - t0).count() / kRepeats;
    const auto t1 = Clock::now();
    const Prediction exact =
        predictor.Simulate(*twin->model, *twin->loop.data(), *twin->manager, a.agent, a.request);
    const double exact_ms = std::chrono::duration<double, std::milli>(Clock::now() - t1).count();
    const auto ack = twin->Run(a.agent, a.request);
    if (!ack || ack->result != ActionResult::kDone) {
      std::printf("  %-40s twin: %s %s after %.2f s; fast: %s %s after %.2f s (not counted)\n",
                  Name(a).c_str(), ack ? std::string(ToString(ack->result)).c_str() : "no ack",
                  ack ? std::string(ToString(ack->reason)).c_str() : "", ack ? ack->duration : 0.0,
                  std::string(ToString(fast.result)).c_str(),
                  std::string(ToString(fast.reason)).c_str(), fast.duration);
      continue;
    }
    const double ef = 100.0 * (fast.duration - ack->duration) / ack->duration;
    const double ee = 100.0 * (exact.duration - ack->duration) / ack->duration;
    errors->fast.push_back(ef);
    errors->exact.push_back(ee);
    errors->predict_ms += fast_ms;
    errors->predicted_s += fast.duration;
    ++errors->predictions;
    std::printf(
        "  %-40s twin %6.2f s | fast %6.2f s %+6.1f %% %7.3f ms | exact %6.2f s %+6.1f %% %7.1f "
        "ms\n",
        Name(a).c_str(), ack->duration, fast.duration, ef, fast_ms, exact.duration, ee, exact_ms);
  }
}

void Summary(const char* tier, const std::vector<double>& e) {
  double mean = 0.0, max = 0.0;
  for (double x : e) {
    mean += std::abs(x);
    max = std::max(max, std::abs(x));
  }
  std::printf("  %s: mean |error| %.1f %%, max |error| %.1f %% over %zu actions\n", tier,
              e.empty() ? 0.0 : mean / static_cast<double>(e.size()), max, e.size());
}

void PrintTable() {
  Errors errors;
  std::printf(
      "Predictor vs the twin (durations in simulated s; fast: mean wall time of Predict)\n");
  {
    Twin twin(SharedCell(0.02));
    twin.PlaceObject(0, TableSpot(twin.cell));
    Table(&twin, &errors,
          {
              {Agent::kBaxterRight, {ActionKind::kApproach, Target::kObject, 0}},
              {Agent::kBaxterRight, {ActionKind::kGrasp, Target::kObject, 0}},
              {Agent::kBaxterRight, {ActionKind::kCheckStatus, Target::kInspection, 0}},
              {Agent::kBaxterRight, {ActionKind::kApproach, Target::kHandover, 0}},
              {Agent::kBaxterLeft, {ActionKind::kApproach, Target::kHandover, 0}},
              {Agent::kBaxterLeft, {ActionKind::kGrasp, Target::kObject, 0}},
              {Agent::kBaxterRight, {ActionKind::kUngrasp, Target::kNone, 0}},
              {Agent::kBaxterRight, {ActionKind::kApproach, Target::kFaultyBox, 0}},
              {Agent::kBaxterLeft, {ActionKind::kPlaceInBox, Target::kNonFaultyBox, 0}},
          });
  }
  {
    Twin twin(SharedCell(0.02));
    Table(&twin, &errors,
          {
              {Agent::kYoubotBase, {ActionKind::kMoveTo, Target::kObject, 2}},
              {Agent::kYoubotBase, {ActionKind::kMoveTo, Target::kOperator, 2}},
              {Agent::kYoubotBase, {ActionKind::kMoveTo, Target::kObject, 1}},
              {Agent::kYoubotBase, {ActionKind::kMoveTo, Target::kObject, 0}},
              {Agent::kYoubotArm, {ActionKind::kApproach, Target::kObject, 0}},
          });
  }
  Summary("fast (Predict)", errors.fast);
  Summary("exact (Simulate)", errors.exact);
  std::printf("  fast: %.0f predictions/s over these actions (mean %.3f ms for %.2f simulated s)\n",
              1000.0 * errors.predictions / errors.predict_ms,
              errors.predict_ms / errors.predictions, errors.predicted_s / errors.predictions);
}

// A twin whose right arm holds object 0 over the table (check object status comes next).
Twin& HoldingTwin() {
  static Twin* twin = [] {
    auto* t = new Twin(SharedCell(0.02));
    t->PlaceObject(0, TableSpot(t->cell));
    t->Run(Agent::kBaxterRight, {ActionKind::kApproach, Target::kObject, 0});
    t->Run(Agent::kBaxterRight, {ActionKind::kGrasp, Target::kObject, 0});
    return t;
  }();
  return *twin;
}

void Bench(benchmark::State& state, Agent agent, ActionRequest request, bool exact) {
  Twin& twin = HoldingTwin();
  Predictor predictor(*twin.model, *twin.loop.data(), ConfigFor(twin.cell));
  Prediction p;
  for (auto _ : state) {
    p = exact ? predictor.Simulate(*twin.model, *twin.loop.data(), *twin.manager, agent, request)
              : predictor.Predict(*twin.model, *twin.loop.data(), *twin.manager, agent, request);
    benchmark::DoNotOptimize(p);
  }
  state.counters["simulated_s"] = p.duration;
  state.counters["done"] = p.result == ActionResult::kDone ? 1 : 0;
  state.counters["predictions_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_PredictCheckStatus(benchmark::State& state) {
  Bench(state, Agent::kBaxterRight, {ActionKind::kCheckStatus, Target::kInspection, 0}, false);
}
void BM_SimulateCheckStatus(benchmark::State& state) {
  Bench(state, Agent::kBaxterRight, {ActionKind::kCheckStatus, Target::kInspection, 0}, true);
}
void BM_PredictBaseMoveToOperator(benchmark::State& state) {
  Bench(state, Agent::kYoubotBase, {ActionKind::kMoveTo, Target::kOperator, 0}, false);
}
void BM_PredictLeftApproachHandover(benchmark::State& state) {
  Bench(state, Agent::kBaxterLeft, {ActionKind::kApproach, Target::kHandover, 0}, false);
}
// The floor of a kinematic tick: MuJoCo's kinematics and com positions of the whole cell.
void BM_CellKinematics(benchmark::State& state) {
  Twin& twin = HoldingTwin();
  mjData* d = mj_makeData(twin.model);
  mju_copy(d->qpos, twin.loop.data()->qpos, twin.model->nq);
  for (auto _ : state) {
    mj_kinematics(twin.model, d);
    mj_comPos(twin.model, d);
  }
  state.counters["nbody"] = twin.model->nbody;
  mj_deleteData(d);
}

BENCHMARK(BM_PredictCheckStatus)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SimulateCheckStatus)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(BM_PredictBaseMoveToOperator)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PredictLeftApproachHandover)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CellKinematics);

}  // namespace
}  // namespace conchrc::control

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  conchrc::control::PrintTable();
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
