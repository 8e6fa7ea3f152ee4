#include "app/bench_command.h"

#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/bench/bench_options.h"
#include "app/bench/bench_report.h"
#include "app/bench/machine_bench.h"
#include "app/bench/measurement.h"
#include "app/bench/memory_bench.h"
#include "app/bench/physics_bench.h"
#include "app/bench/planning_bench.h"
#include "app/bench/render_bench.h"
#include "app/bench/scenario_bench.h"
#include "app/cli_checks.h"
#include "perception/output_file.h"
#include "twin/cell.h"

namespace conchrc::app {
namespace {

using nlohmann::json;

// The default cell with its offscreen buffer at width x height (mujoco-record renders the
// whole buffer, so the size is part of the model both sides render).
twin::Cell BuildCell(int width, int height) {
  twin::CellConfig config = twin::LoadCellConfig(twin::DefaultCellPath());
  config.offscreen_width = width;
  config.offscreen_height = height;
  return twin::Cell::Build(config);
}

void RunBench(const bench::BenchOptions& options) {
  // a bad --json path fails before minutes of benchmarks, not after
  if (!options.json_file.empty()) {
    perception::ResolveOutputPath(options.json_file, /*create_folders=*/true);
  }
  const auto selected = [&](const std::string& name) { return bench::Selected(options, name); };
  std::vector<json> results;
  const auto emit = [&](json object) {
    std::printf("%s\n", object.dump().c_str());
    std::fflush(stdout);
    results.push_back(std::move(object));
  };
  emit(bench::Machine());
  // the physics does not depend on the offscreen buffer: one cell serves physics and the first
  // render size (building the cell takes seconds)
  std::unique_ptr<twin::Cell> cell;
  const auto build = [&](int width, int height) {
    bench::Progress("building the default cell, offscreen buffer " + std::to_string(width) + "x" +
                    std::to_string(height));
    cell = std::make_unique<twin::Cell>(BuildCell(width, height));
  };
  if (selected("physics") || selected("render") || selected("scenario")) {
    if (options.quick) {
      build(160, 120);
    } else {
      build(640, 480);
    }
  }
  if (selected("physics")) emit(bench::Physics(options, *cell));
  if (selected("render")) {
    emit(bench::Render(options, *cell));
    if (!options.quick) {
      build(1280, 720);
      emit(bench::Render(options, *cell));
    }
  }
  if (selected("memory")) emit(bench::Memory(options));
  if (selected("scenario")) emit(bench::Scenario(options, *cell));
  if (selected("planning")) {
    emit(bench::PlanningText(9));
    emit(bench::PlanningText(10));
    // 3 + 3n nodes: 1,002 and 100,002 (quick: 33 and 303)
    for (const int legs :
         options.quick ? std::vector<int>{10, 100} : std::vector<int>{333, 33333}) {
      emit(bench::PlanningScaling(legs, options.quick ? 20 : 200));
    }
  }
  std::fputs(bench::FormatTable(results).c_str(), stdout);
  if (!options.json_file.empty()) {
    // all or nothing, every write checked; a missing or read-only folder names the path
    std::string text;
    for (const json& r : results) text += r.dump() + "\n";
    perception::WriteFileAtomically(options.json_file, text, /*create_folders=*/true);
  }
}

}  // namespace

void RegisterBenchCommand(CLI::App& app) {
  auto options = std::make_shared<bench::BenchOptions>();
  CLI::App* command = app.add_subcommand(
      "bench",
      "measure the physics loop, rendering, memory, the default run and planning against MuJoCo's "
      "own tools");
  command->add_flag("--quick", options->quick,
                    "few steps and small frames (a smoke test: the figures mean nothing)");
  command
      ->add_option("--only", options->only,
                   "run only these benchmarks: physics, render, memory, scenario, planning")
      ->delimiter(',')
      ->check(CLI::IsMember(bench::BenchmarkNames()));
  command->add_option("--json", options->json_file, "also write the JSON lines to FILE");
  command
      ->add_option("--repetitions", options->repetitions,
                   "repetitions of the physics and render comparisons, the fastest of each "
                   "side counts (default 3, 1 with --quick)")
      ->check(FiniteNumberIn(1, 1000));
  command->callback([options] { RunBench(*options); });
}

}  // namespace conchrc::app
