#include "app/bench/render_bench.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include "app/bench/measurement.h"
#include "app/bench/mujoco_samples.h"
#include "app/bench/process.h"
#include "twin/egl_context.h"
#include "twin/offscreen_renderer.h"
#include "twin/physics_loop.h"

namespace conchrc::app::bench {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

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
  ProcessOptions process;
  process.stderr_file = err.string();
  const ProcessResult run = RunProcess(argv, process);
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

}  // namespace

// `cell`'s offscreen buffer is the rendered size.
json Render(const BenchOptions& options, const twin::Cell& cell) {
  const int width = cell.config().offscreen_width;
  const int height = cell.config().offscreen_height;
  const std::string size = std::to_string(width) + "x" + std::to_string(height);
  const int repetitions = Repetitions(options);
  ScratchDir scratch;
  cell.Export((scratch.path() / "cell").string());
  const fs::path model_file = scratch.path() / "cell" / "cell.xml";

  // the reference: mujoco-record, on a display of its own when there is none
  std::vector<std::string> launcher;
  std::string missing;
  std::unique_ptr<VirtualDisplay> display;
  const std::string record = FindOnPath("mujoco-record");
  const std::string xvfb = FindOnPath("Xvfb");
  if (record.empty()) {
    missing = "mujoco-record not found on PATH (Debian package libmujoco-samples)";
  } else if (std::getenv("DISPLAY") != nullptr) {
    launcher = {record};
  } else if (!xvfb.empty()) {
    // Debian's mujoco-record is built with GLFW: it needs an X server, here a private Xvfb
    // (rendering with the same Mesa llvmpipe), started once for every run
    display = std::make_unique<VirtualDisplay>(xvfb);
    launcher = {"env", "DISPLAY=" + display->display(), record};
  } else {
    missing = "mujoco-record needs an X display: no DISPLAY and no Xvfb (package xvfb)";
  }

  // the twin: the physics loop advances 1/30 s, then the renderer draws and reads RGB and depth
  const int frames = options.quick ? 3 : 45;
  twin::PhysicsLoop loop(cell);
  twin::EglContext context;
  twin::OffscreenRenderer renderer(context, loop.cell().render_model());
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
      record_expected = RecordFrameCount(long_run, kFramesPerSecond, dt) -
                        (difference ? RecordFrameCount(short_run, kFramesPerSecond, dt) : 0);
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

}  // namespace conchrc::app::bench
