#include "app/bench_command.h"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "app/bench/mujoco_samples.h"
#include "app/bench/planning_bench.h"
#include "app/bench/process.h"
#include "app/cli_checks.h"
#include "app/signals.h"
#include "perception/output_file.h"
#include "twin/cell.h"
#include "twin/egl_context.h"
#include "twin/mujoco_handles.h"
#include "twin/offscreen_renderer.h"
#include "twin/physics_loop.h"

namespace conchrc::app {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

const std::vector<std::string> kBenchmarks = {"physics", "render", "memory", "scenario",
                                              "planning"};

struct BenchOptions {
  bool quick = false;
  std::vector<std::string> only;  // subset of kBenchmarks; empty: all
  std::string json_file;          // also write the JSON lines here
  int repetitions = 0;            // physics and render repetitions; 0: 3 (1 with --quick)
};

double Since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// CPU time of this process, every thread (llvmpipe rasterises on worker threads) [s].
double ProcessCpuSeconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

void Progress(const std::string& message) { std::cerr << "bench: " << message << std::endl; }

// A scratch folder removed when the benchmark ends, whatever happens.
class ScratchDir {
 public:
  ScratchDir() {
    static int counter = 0;
    path_ = fs::temp_directory_path() /
            ("conchrc-bench-" + std::to_string(getpid()) + "-" + std::to_string(counter++));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code error;
    fs::remove_all(path_, error);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void WriteFile(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path.string());
}

// The last lines of a child's standard error, for failure messages.
std::string Tail(const fs::path& path, std::size_t chars = 1500) {
  std::error_code error;
  if (!fs::exists(path, error)) return "";
  const std::string text = ReadFile(path);
  return text.size() > chars ? "..." + text.substr(text.size() - chars) : text;
}

// The cell exported into `folder` with a keyframe `test` copied from `home` (mujoco-testspeed
// starts from a keyframe of that name); returns the model file to give it.
fs::path ExportForTestspeed(const twin::Cell& cell, const fs::path& folder) {
  cell.Export(folder.string());
  const fs::path model_file = folder / "testspeed.xml";
  WriteFile(model_file, bench::WithTestKeyframe(ReadFile(folder / "cell.xml")));
  return model_file;
}

// One `mujoco-testspeed MODEL STEPS 1 0 0` (1 thread, no control noise, no profiler), parsed.
bench::TestspeedResult RunTestspeed(const std::string& testspeed, const fs::path& model_file,
                                    long steps) {
  const bench::ProcessResult run =
      bench::RunProcess({testspeed, model_file.string(), std::to_string(steps), "1", "0", "0"});
  if (run.exit_code != 0) {
    throw std::runtime_error("mujoco-testspeed exited with " + std::to_string(run.exit_code) +
                             ":\n" + run.output);
  }
  return bench::ParseTestspeedOutput(run.output);
}

// The default `conchrc run --out FOLDER` in a child, stopped at `max_time` simulated seconds
// when that is positive (it then ends as stalled: exit 3, app/signals.h, its folder written).
bench::ProcessResult RunDefaultRun(const fs::path& folder, double max_time,
                                   const std::string& what) {
  std::vector<std::string> argv = {bench::SelfExecutable(), "run", "--out", folder.string()};
  std::string set;
  if (max_time > 0) {
    std::ostringstream value;
    value << "max_time=" << max_time;
    set = value.str();
    argv.insert(argv.end(), {"--set", set});
  }
  Progress(what + ": conchrc run" + (set.empty() ? "" : " --set " + set));
  bench::ProcessOptions process;
  process.stderr_file = folder.string() + ".err";
  process.capture_output = false;
  const bench::ProcessResult run = bench::RunProcess(argv, process);
  if (run.exit_code != 0 && !(max_time > 0 && run.exit_code == kExitStalled)) {
    throw std::runtime_error("conchrc run failed (exit " + std::to_string(run.exit_code) +
                             (run.signal ? ", signal " + std::to_string(run.signal) : "") + "):\n" +
                             Tail(process.stderr_file));
  }
  return run;
}

// The default cell with its offscreen buffer at width x height (mujoco-record renders the
// whole buffer, so the size is part of the model both sides render).
twin::Cell BuildCell(int width, int height) {
  twin::CellConfig config = twin::LoadCellConfig(twin::DefaultCellPath());
  config.offscreen_width = width;
  config.offscreen_height = height;
  return twin::Cell::Build(config);
}

// ---------------------------------------------------------------------------------------------
// machine

json Machine() {
  std::string model;
  std::ifstream cpuinfo("/proc/cpuinfo");
  for (std::string line; std::getline(cpuinfo, line);) {
    if (line.rfind("model name", 0) == 0) {
      model = line.substr(line.find(':') + 2);
      break;
    }
  }
  double load[3] = {0, 0, 0};
  if (getloadavg(load, 3) != 3) load[0] = load[1] = load[2] = -1;
  char date[32];
  const std::time_t now = std::time(nullptr);
  std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  return {{"benchmark", "machine"}, {"cpus", static_cast<int>(std::thread::hardware_concurrency())},
          {"cpu_model", model},     {"load_average_1min", load[0]},
          {"date_utc", date},       {"mujoco_version", mj_version()}};
}

// ---------------------------------------------------------------------------------------------
// physics

struct StepFigures {
  double ms_per_step = 0;
  double contacts_per_step = 0;
  double constraints_per_step = 0;
};

// The twin's loop exactly as `conchrc run --physics-only` drives it (PhysicsLoop::Step: gravity
// compensation, the controller manager's ticks, the warning check), plus the contact statistics
// mujoco-testspeed also gathers inside its timed loop.
StepFigures TwinLoop(const twin::Cell& cell, long steps) {
  twin::PhysicsLoop loop(cell);
  const mjData* d = loop.data();
  double contacts = 0, constraints = 0;
  const auto start = Clock::now();
  for (long i = 0; i < steps; ++i) {
    if (!loop.Step())
      throw std::runtime_error("MuJoCo warning in the twin loop: " + loop.warnings());
    contacts += d->ncon;
    constraints += d->nefc;
  }
  const double wall = Since(start);
  return {1e3 * wall / static_cast<double>(steps), contacts / static_cast<double>(steps),
          constraints / static_cast<double>(steps)};
}

// Bare mj_step on a copy of the same model from the same home state, in this process.
StepFigures BareSteps(const twin::Cell& cell, long steps) {
  twin::MjModelPtr model(mj_copyModel(nullptr, &cell.model()));
  twin::MjDataPtr data = twin::MakeData(*model, cell.home_key());
  double contacts = 0, constraints = 0;
  const auto start = Clock::now();
  for (long i = 0; i < steps; ++i) {
    mj_step(model.get(), data.get());
    contacts += data->ncon;
    constraints += data->nefc;
  }
  const double wall = Since(start);
  return {1e3 * wall / static_cast<double>(steps), contacts / static_cast<double>(steps),
          constraints / static_cast<double>(steps)};
}

json Physics(const BenchOptions& options, const twin::Cell& cell) {
  const long steps = options.quick ? 200 : 20000;
  const int repetitions = options.repetitions > 0 ? options.repetitions : (options.quick ? 1 : 3);
  ScratchDir scratch;
  const fs::path model_file = ExportForTestspeed(cell, scratch.path() / "cell");
  const std::string testspeed = bench::FindOnPath("mujoco-testspeed");

  const double dt = cell.model().opt.timestep;
  json out = {{"benchmark", "physics_loop"},
              {"quick", options.quick},
              {"steps", steps},
              {"repetitions", repetitions},
              {"timestep_s", dt},
              {"simulated_s_per_repetition", static_cast<double>(steps) * dt},
              {"dofs", cell.model().nv}};
  StepFigures twin_best, bare_best;
  bench::TestspeedResult reference_best;
  twin_best.ms_per_step = bare_best.ms_per_step = reference_best.ms_per_step = HUGE_VAL;
  for (int r = 0; r < repetitions; ++r) {
    Progress("physics: repetition " + std::to_string(r + 1) + "/" + std::to_string(repetitions));
    const StepFigures twin = TwinLoop(cell, steps);
    if (twin.ms_per_step < twin_best.ms_per_step) twin_best = twin;
    if (!testspeed.empty()) {
      const bench::TestspeedResult reference = RunTestspeed(testspeed, model_file, steps);
      if (reference.ms_per_step < reference_best.ms_per_step) reference_best = reference;
    }
    const StepFigures bare = BareSteps(cell, steps);
    if (bare.ms_per_step < bare_best.ms_per_step) bare_best = bare;
  }
  out["twin_ms_per_step"] = twin_best.ms_per_step;
  out["twin_wall_s_per_simulated_s"] = twin_best.ms_per_step * 1e-3 / dt;
  out["twin_contacts_per_step"] = twin_best.contacts_per_step;
  out["twin_constraints_per_step"] = twin_best.constraints_per_step;
  out["bare_in_process_ms_per_step"] = bare_best.ms_per_step;
  out["ratio_vs_bare_in_process"] = twin_best.ms_per_step / bare_best.ms_per_step;
  if (testspeed.empty()) {
    out["reference"] =
        "missing: mujoco-testspeed not found on PATH (Debian package "
        "libmujoco-samples); twin figures only";
  } else {
    out["reference"] = "mujoco-testspeed";
    out["reference_command"] = "mujoco-testspeed testspeed.xml " + std::to_string(steps) + " 1 0 0";
    out["testspeed_ms_per_step"] = reference_best.ms_per_step;
    out["testspeed_wall_s_per_simulated_s"] = reference_best.ms_per_step * 1e-3 / dt;
    out["testspeed_contacts_per_step"] = reference_best.contacts_per_step;
    out["testspeed_constraints_per_step"] = reference_best.constraints_per_step;
    out["ratio"] = twin_best.ms_per_step / reference_best.ms_per_step;
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// render

constexpr double kFramesPerSecond = 30.0;  // mujoco-record's FPS argument and the twin's loop

// mujoco-record's view: MuJoCo's default free camera aimed at the model's centre from 1.5
// extents away.
twin::FreeCamera RecordView(const mjModel& model) {
  mjvCamera defaults;
  mjv_defaultCamera(&defaults);
  twin::FreeCamera camera;
  camera.lookat = {model.stat.center[0], model.stat.center[1], model.stat.center[2]};
  camera.distance = 1.5 * model.stat.extent;
  camera.azimuth_deg = defaults.azimuth;
  camera.elevation_deg = defaults.elevation;
  return camera;
}

struct RecordRun {
  double wall = 0, cpu = 0;
  long frames = 0;
};

RecordRun RunRecord(const std::vector<std::string>& launcher, const fs::path& model_file,
                    const fs::path& scratch, double duration, int width, int height) {
  const fs::path out = scratch / "record.rgb";
  const fs::path err = scratch / "record.err";
  std::vector<std::string> argv = launcher;
  for (const std::string& a : {model_file.string(), std::to_string(duration),
                               std::to_string(kFramesPerSecond), out.string()}) {
    argv.push_back(a);
  }
  bench::ProcessOptions process;
  process.stderr_file = err.string();
  const bench::ProcessResult run = bench::RunProcess(argv, process);
  std::error_code error;
  const auto bytes = fs::file_size(out, error);
  const long frame_bytes = 3L * width * height;
  // mujoco-record exits with 1 on success
  if ((run.exit_code != 0 && run.exit_code != 1) || error || bytes == 0 || bytes % frame_bytes) {
    throw std::runtime_error("mujoco-record failed (exit " + std::to_string(run.exit_code) + ", " +
                             std::to_string(error ? 0 : bytes) + " bytes written):\n" + run.output +
                             Tail(err));
  }
  fs::remove(out, error);
  return {run.wall_seconds, run.cpu_seconds, static_cast<long>(bytes / frame_bytes)};
}

// `cell`'s offscreen buffer is the rendered size.
json Render(const BenchOptions& options, const twin::Cell& cell) {
  const int width = cell.config().offscreen_width;
  const int height = cell.config().offscreen_height;
  const std::string size = std::to_string(width) + "x" + std::to_string(height);
  const int repetitions = options.repetitions > 0 ? options.repetitions : (options.quick ? 1 : 3);
  ScratchDir scratch;
  cell.Export((scratch.path() / "cell").string());
  const fs::path model_file = scratch.path() / "cell" / "cell.xml";

  // the reference: mujoco-record, on a display of its own when there is none
  std::vector<std::string> launcher;
  std::string missing;
  std::unique_ptr<bench::VirtualDisplay> display;
  const std::string record = bench::FindOnPath("mujoco-record");
  const std::string xvfb = bench::FindOnPath("Xvfb");
  if (record.empty()) {
    missing = "mujoco-record not found on PATH (Debian package libmujoco-samples)";
  } else if (std::getenv("DISPLAY") != nullptr) {
    launcher = {record};
  } else if (!xvfb.empty()) {
    // Debian's mujoco-record is built with GLFW: it needs an X server, here a private Xvfb
    // (rendering with the same Mesa llvmpipe), started once for every run
    display = std::make_unique<bench::VirtualDisplay>(xvfb);
    launcher = {"env", "DISPLAY=" + display->display(), record};
  } else {
    missing = "mujoco-record needs an X display: no DISPLAY and no Xvfb (package xvfb)";
  }

  // the twin: the physics loop advances 1/30 s, then the renderer draws and reads RGB and depth
  const int frames = options.quick ? 3 : 45;
  twin::PhysicsLoop loop(cell);
  twin::EglContext context;
  twin::OffscreenRenderer renderer(context, loop.cell().model());  // textured (physics_loop.h)
  const twin::FreeCamera camera = RecordView(loop.model());
  renderer.Render(loop.data(), camera, width, height, true);  // warm-up: shader compilation

  // start-up (model load, GL context) cancels out of the difference of two mujoco-record runs
  const double short_run = options.quick ? 0.1 : 0.5;
  const double long_run = short_run + frames / kFramesPerSecond;
  const double dt = cell.model().opt.timestep;
  double twin_ms = HUGE_VAL, twin_cpu_ms = HUGE_VAL;
  double record_ms = HUGE_VAL, record_cpu_ms = HUGE_VAL;
  long record_frames = 0, record_expected = 0;
  bool whole_run = false;
  // each repetition's pair, side by side: mujoco-record's ms per frame over the twin's (its
  // frame rate over mujoco-record's)
  std::vector<double> fps_ratios;
  // the images are reused from frame to frame, as mujoco-record reuses its buffers
  cv::Mat bgr(height, width, CV_8UC3), depth;
  for (int r = 0; r < repetitions; ++r) {
    Progress("render " + size + ": repetition " + std::to_string(r + 1) + "/" +
             std::to_string(repetitions) + ", the twin " + std::to_string(frames) + " frames");
    const double cpu_start = ProcessCpuSeconds();
    const auto start = Clock::now();
    for (int i = 0; i < frames; ++i) {
      if (!loop.StepFor(1.0 / kFramesPerSecond)) {
        throw std::runtime_error("MuJoCo warning in the render loop: " + loop.warnings());
      }
      renderer.RenderInto(loop.data(), camera, &bgr, &depth);
    }
    const double repetition_ms = 1e3 * Since(start) / frames;
    twin_ms = std::min(twin_ms, repetition_ms);
    twin_cpu_ms = std::min(twin_cpu_ms, 1e3 * (ProcessCpuSeconds() - cpu_start) / frames);
    if (!missing.empty()) continue;

    Progress("render " + size + ": mujoco-record, " + std::to_string(short_run) + " s and " +
             std::to_string(long_run) + " s simulated");
    RecordRun a = RunRecord(launcher, model_file, scratch.path(), short_run, width, height);
    const RecordRun b = RunRecord(launcher, model_file, scratch.path(), long_run, width, height);
    // on a loaded machine the start-up's noise can swamp a short difference: then the whole
    // longer run counts, start-up included (said so in "record_timing")
    const bool difference = b.wall > a.wall && b.frames > a.frames;
    if (!difference) a = RecordRun{};
    whole_run = whole_run || !difference;
    const long n = b.frames - a.frames;
    const double ms = 1e3 * (b.wall - a.wall) / static_cast<double>(n);
    fps_ratios.push_back(ms / repetition_ms);
    if (ms < record_ms) {
      record_ms = ms;
      record_frames = n;
      record_expected = bench::RecordFrameCount(long_run, kFramesPerSecond, dt) -
                        (difference ? bench::RecordFrameCount(short_run, kFramesPerSecond, dt) : 0);
    }
    const double cpu_ms = 1e3 * (b.cpu - a.cpu) / static_cast<double>(n);
    if (cpu_ms > 0) record_cpu_ms = std::min(record_cpu_ms, cpu_ms);
  }

  json out = {{"benchmark", "render"},
              {"quick", options.quick},
              {"width", width},
              {"height", height},
              {"repetitions", repetitions},
              {"gl_renderer", context.gl_renderer()},
              {"twin_frames", frames},
              {"twin_fps", 1e3 / twin_ms},
              {"twin_ms_per_frame", twin_ms},
              {"twin_cpu_ms_per_frame", twin_cpu_ms}};
  if (!missing.empty()) {
    out["reference"] = "missing: " + missing + "; twin figures only";
    return out;
  }
  out["reference"] = display ? "mujoco-record (private Xvfb)" : "mujoco-record";
  out["record_timing"] = whole_run ? "some runs: whole run, start-up included (the difference "
                                     "of two durations was lost in noise)"
                                   : "difference of two durations (start-up cancelled)";
  out["record_frames"] = record_frames;
  out["record_frames_expected"] = record_expected;
  out["record_fps"] = 1e3 / record_ms;
  out["record_ms_per_frame"] = record_ms;
  out["ratio"] = twin_ms / record_ms;
  // the aim (issue 19): the twin's frame rate at least mujoco-record's, the median of the pairs
  std::sort(fps_ratios.begin(), fps_ratios.end());
  out["fps_ratios"] = fps_ratios;
  out["fps_ratio_median"] = fps_ratios[fps_ratios.size() / 2];
  if (std::isfinite(record_cpu_ms)) {
    out["record_cpu_ms_per_frame"] = record_cpu_ms;
    out["cpu_ratio"] = twin_cpu_ms / record_cpu_ms;
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// memory

json Memory(const BenchOptions& options) {
  ScratchDir scratch;
  // --quick: the same default run, stopped after 1 s of simulated time
  const bench::ProcessResult run =
      RunDefaultRun(scratch.path() / "run", options.quick ? 1.0 : 0.0, "memory");
  return {{"benchmark", "memory"},
          {"quick", options.quick},
          {"command",
           options.quick ? "conchrc run --out DIR --set max_time=1" : "conchrc run --out DIR"},
          {"peak_rss_mib", static_cast<double>(run.max_rss_kib) / 1024.0},
          {"wall_s", run.wall_seconds},
          {"cpu_s", run.cpu_seconds}};
}

// ---------------------------------------------------------------------------------------------
// scenario

// The default run beside the bare stepping of the same cell, side by side in one bench run so
// the ratios are of one machine state: `conchrc run` in a child (its own wall, CPU and peak
// memory), the twin's physics loop (PhysicsLoop::Step, as `run --physics-only`) in this process,
// and mujoco-testspeed on the cell's export. Each side as seconds of wall and CPU per simulated
// second; the scenario's overhead is its figure over the bare loop's.
json Scenario(const BenchOptions& options, const twin::Cell& cell) {
  ScratchDir scratch;
  const fs::path folder = scratch.path() / "run";
  const bench::ProcessResult run = RunDefaultRun(folder, options.quick ? 2.0 : 0.0, "scenario");
  const json summary = json::parse(ReadFile(folder / "summary.json"));
  const json& first = summary.at("runs").at(0);
  // a --quick run stops at its time limit, where its makespan is not written
  const double simulated = options.quick ? 2.0 : first.at("makespan").get<double>();

  const double dt = cell.model().opt.timestep;
  const long steps = options.quick ? 200 : 20000;
  Progress("scenario: the bare physics loop, " + std::to_string(steps) + " steps");
  const double cpu_before = ProcessCpuSeconds();
  const StepFigures loop = TwinLoop(cell, steps);
  const double loop_cpu_per_step = (ProcessCpuSeconds() - cpu_before) / static_cast<double>(steps);
  const double loop_wall_per_sim = loop.ms_per_step * 1e-3 / dt;

  json out = {
      {"benchmark", "scenario"},
      {"quick", options.quick},
      {"command",
       options.quick ? "conchrc run --out DIR --set max_time=2" : "conchrc run --out DIR"},
      {"status", first.value("status", "")},
      {"simulated_s", simulated},
      {"wall_s", run.wall_seconds},
      {"cpu_s", run.cpu_seconds},
      {"real_time_factor", simulated / run.wall_seconds},
      {"real_time_factor_cpu", simulated / run.cpu_seconds},
      {"peak_rss_mib", static_cast<double>(run.max_rss_kib) / 1024.0},
      {"bare_loop_steps", steps},
      {"bare_loop_real_time_factor", 1.0 / loop_wall_per_sim},
      {"bare_loop_real_time_factor_cpu", dt / loop_cpu_per_step},
      {"overhead_vs_bare_loop", (run.wall_seconds / simulated) / loop_wall_per_sim},
      {"overhead_vs_bare_loop_cpu", (run.cpu_seconds / simulated) / (loop_cpu_per_step / dt)}};
  const std::string testspeed = bench::FindOnPath("mujoco-testspeed");
  if (testspeed.empty()) {
    out["reference"] =
        "missing: mujoco-testspeed not found on PATH (Debian package libmujoco-samples)";
    return out;
  }
  Progress("scenario: mujoco-testspeed, " + std::to_string(steps) + " steps");
  const double testspeed_wall_per_sim =
      RunTestspeed(testspeed, ExportForTestspeed(cell, scratch.path() / "cell"), steps)
          .ms_per_step *
      1e-3 / dt;
  out["reference"] = "mujoco-testspeed";
  out["testspeed_real_time_factor"] = 1.0 / testspeed_wall_per_sim;
  out["overhead_vs_testspeed"] = (run.wall_seconds / simulated) / testspeed_wall_per_sim;
  return out;
}

// ---------------------------------------------------------------------------------------------
// output

std::string Number(const json& object, const char* key, const char* format) {
  if (!object.contains(key) || !object[key].is_number()) return "-";
  char text[64];
  std::snprintf(text, sizeof text, format, object[key].get<double>());
  return text;
}

void PrintTable(const std::vector<json>& results) {
  std::printf("\n%-30s %-22s %-22s %-8s\n", "benchmark", "twin", "reference", "ratio");
  std::printf("%s\n", std::string(84, '-').c_str());
  for (const json& r : results) {
    const std::string name = r["benchmark"];
    if (name == "machine") {
      std::printf("machine: %d CPUs, %s, load %.1f, %s, MuJoCo %d\n", r["cpus"].get<int>(),
                  r["cpu_model"].get<std::string>().c_str(), r["load_average_1min"].get<double>(),
                  r["date_utc"].get<std::string>().c_str(), r["mujoco_version"].get<int>());
    } else if (name == "physics_loop") {
      std::printf("%-30s %-22s %-22s %-8s\n", "physics loop [ms/step]",
                  Number(r, "twin_ms_per_step", "%.4f").c_str(),
                  (Number(r, "testspeed_ms_per_step", "%.4f") + " testspeed").c_str(),
                  Number(r, "ratio", "%.3f").c_str());
      std::printf("%-30s %-22s %-22s %-8s\n", "  vs bare mj_step in process",
                  Number(r, "twin_ms_per_step", "%.4f").c_str(),
                  Number(r, "bare_in_process_ms_per_step", "%.4f").c_str(),
                  Number(r, "ratio_vs_bare_in_process", "%.3f").c_str());
    } else if (name == "render") {
      const std::string size =
          std::to_string(r["width"].get<int>()) + "x" + std::to_string(r["height"].get<int>());
      std::printf("%-30s %-22s %-22s %-8s\n", ("render " + size + " [fps]").c_str(),
                  Number(r, "twin_fps", "%.2f").c_str(),
                  (Number(r, "record_fps", "%.2f") + " mujoco-record").c_str(),
                  Number(r, "ratio", "%.3f").c_str());
      std::printf("%-30s %-22s\n", "  fps ratio, median of pairs",
                  Number(r, "fps_ratio_median", "%.3f").c_str());
      std::printf("%-30s %-22s %-22s %-8s\n", "  CPU ms per frame",
                  Number(r, "twin_cpu_ms_per_frame", "%.1f").c_str(),
                  Number(r, "record_cpu_ms_per_frame", "%.1f").c_str(),
                  Number(r, "cpu_ratio", "%.3f").c_str());
    } else if (name == "memory") {
      std::printf("%-30s %-22s\n", "peak RSS, conchrc run [MiB]",
                  Number(r, "peak_rss_mib", "%.1f").c_str());
    } else if (name == "scenario") {
      std::printf("%-30s %-22s %-22s %-8s\n", "default run, real-time factor",
                  Number(r, "real_time_factor", "%.1f").c_str(),
                  (Number(r, "bare_loop_real_time_factor", "%.1f") + " bare loop").c_str(),
                  Number(r, "overhead_vs_bare_loop", "%.2f").c_str());
      std::printf("%-30s %-22s %-22s %-8s\n", "  same, CPU time",
                  Number(r, "real_time_factor_cpu", "%.1f").c_str(),
                  (Number(r, "bare_loop_real_time_factor_cpu", "%.1f") + " bare loop").c_str(),
                  Number(r, "overhead_vs_bare_loop_cpu", "%.2f").c_str());
      std::printf("%-30s %-22s %-22s %-8s\n", "  vs mujoco-testspeed",
                  Number(r, "real_time_factor", "%.1f").c_str(),
                  Number(r, "testspeed_real_time_factor", "%.1f").c_str(),
                  Number(r, "overhead_vs_testspeed", "%.2f").c_str());
      std::printf("%-30s %-22s\n", "  peak RSS [MiB]", Number(r, "peak_rss_mib", "%.1f").c_str());
    } else if (name == "planning_text_load") {
      std::printf(
          "%-30s %-22s\n",
          ("planning " + std::to_string(r["legs"].get<int>()) + "-leg text load [ms]").c_str(),
          Number(r, "load_ms", "%.3f").c_str());
    } else if (name == "planning_scaling") {
      std::printf(
          "%-30s %-22s\n",
          ("planning " + std::to_string(r["nodes"].get<std::size_t>()) + " nodes [ms/us/us]")
              .c_str(),
          (Number(r, "load_ms", "%.2f") + " / " + Number(r, "event_us", "%.2f") + " / " +
           Number(r, "suggest8_us", "%.2f"))
              .c_str());
    }
    if (r.contains("reference") && r["reference"].get<std::string>().rfind("missing", 0) == 0) {
      std::printf("  %s\n", r["reference"].get<std::string>().c_str());
    }
  }
}

void RunBench(const BenchOptions& options) {
  // a bad --json path fails before minutes of benchmarks, not after
  if (!options.json_file.empty()) {
    perception::ResolveOutputPath(options.json_file, /*create_folders=*/true);
  }
  const auto selected = [&](const std::string& name) {
    return options.only.empty() ||
           std::find(options.only.begin(), options.only.end(), name) != options.only.end();
  };
  std::vector<json> results;
  const auto emit = [&](json object) {
    std::printf("%s\n", object.dump().c_str());
    std::fflush(stdout);
    results.push_back(std::move(object));
  };
  emit(Machine());
  // the physics does not depend on the offscreen buffer: one cell serves physics and the first
  // render size (building the cell takes seconds)
  std::unique_ptr<twin::Cell> cell;
  const auto build = [&](int width, int height) {
    Progress("building the default cell, offscreen buffer " + std::to_string(width) + "x" +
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
  if (selected("physics")) emit(Physics(options, *cell));
  if (selected("render")) {
    emit(Render(options, *cell));
    if (!options.quick) {
      build(1280, 720);
      emit(Render(options, *cell));
    }
  }
  if (selected("memory")) emit(Memory(options));
  if (selected("scenario")) emit(Scenario(options, *cell));
  if (selected("planning")) {
    emit(bench::PlanningText(9));
    emit(bench::PlanningText(10));
    // 3 + 3n nodes: 1,002 and 100,002 (quick: 33 and 303)
    for (const int legs :
         options.quick ? std::vector<int>{10, 100} : std::vector<int>{333, 33333}) {
      emit(bench::PlanningScaling(legs, options.quick ? 20 : 200));
    }
  }
  PrintTable(results);
  if (!options.json_file.empty()) {
    // all or nothing, every write checked; a missing or read-only folder names the path
    std::string text;
    for (const json& r : results) text += r.dump() + "\n";
    perception::WriteFileAtomically(options.json_file, text, /*create_folders=*/true);
  }
}

}  // namespace

void RegisterBenchCommand(CLI::App& app) {
  auto options = std::make_shared<BenchOptions>();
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
      ->check(CLI::IsMember(kBenchmarks));
  command->add_option("--json", options->json_file, "also write the JSON lines to FILE");
  command
      ->add_option("--repetitions", options->repetitions,
                   "repetitions of the physics and render comparisons, the fastest of each "
                   "side counts (default 3, 1 with --quick)")
      ->check(FiniteNumberIn(1, 1000));
  command->callback([options] { RunBench(*options); });
}

}  // namespace conchrc::app
