// Twin benchmarks. Results and the commands that produced them: docs/benchmarks.md.
//
// Rendering: frames per second of the twin's headless renderer (EGL, llvmpipe on machines
// without a GPU) at 640x480 and 1280x720, side by side with MuJoCo's own `mujoco-record`
// (Debian's libmujoco-samples) on the same model, size and view in the same run.
//
//   BM_TwinRenderOnly    mjv_updateScene + mjr_render + mjr_readPixels (RGB) + flip/convert.
//   BM_TwinRenderOnlyLight  the same with a 1024 shadow map and no multisampling.
//   BM_TwinRecordLoop    what mujoco-record does per frame: advance the physics by 1/30 s, then
//                        render and read RGB and depth (the twin also flips, converts and turns
//                        depth into metres; mujoco-record draws a text overlay and writes the
//                        raw frame to a file).
//   BM_MujocoRecord      mujoco-record itself, timed from outside. Its start-up (X server, model
//                        load, GL context) is cancelled by running it for two durations and
//                        dividing the frame difference by the time difference. Debian builds it
//                        with GLFW, so it needs an X display: without DISPLAY it runs under
//                        xvfb-run (package xvfb), which renders with the same Mesa llvmpipe.
//                        Counters: fps (wall clock) and cpu_ms_per_frame (CPU time of the
//                        child processes, all threads), comparable to the twin's CPU column.
#include <benchmark/benchmark.h>
#include <mujoco/mujoco.h>
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

#include "twin/egl_context.h"
#include "twin/mujoco_handles.h"
#include "twin/offscreen_renderer.h"

namespace conchrc::twin {
namespace {

constexpr double kFramesPerSecond = 30.0;

// The reference scene: a cell-like layout (checkered reflective floor, a table, a two-arm
// capsule robot, objects on the table) with a shadow-casting light, at the default 2 ms step.
// The offscreen buffer is set to the benchmarked size because mujoco-record renders the whole
// buffer.
// `light` lowers the two most expensive defaults on a software rasteriser: the 4096x4096
// shadow map (to 1024) and 4x multisampling of the offscreen buffer (to none).
std::string ReferenceScene(int width, int height, bool light = false) {
  std::string objects;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 3; ++j) {
      const double x = 0.35 + 0.12 * j;
      const double y = -0.25 + 0.16 * i;
      objects += "<body pos=\"" + std::to_string(x) + " " + std::to_string(y) +
                 " 0.83\"><freejoint/><geom type=\"cylinder\" size=\"0.04 0.05\" rgba=\"0.7 " +
                 std::to_string(0.3 + 0.1 * i) + " 0.2 1\"/></body>\n";
    }
  }
  std::string arms;
  for (const char* side : {"-", ""}) {
    arms += std::string("<body pos=\"0 ") + side +
            "0.25 1.2\"><joint type=\"hinge\" axis=\"0 0 1\" damping=\"5\"/>"
            "<geom type=\"capsule\" fromto=\"0 0 0 0.3 0 0\" size=\"0.05\" rgba=\"0.7 0.1 0.1 1\"/>"
            "<body pos=\"0.3 0 0\"><joint type=\"hinge\" axis=\"0 1 0\" damping=\"5\"/>"
            "<geom type=\"capsule\" fromto=\"0 0 0 0.25 0 -0.2\" size=\"0.04\" "
            "rgba=\"0.2 0.2 0.2 1\"/></body></body>\n";
  }
  return R"(<mujoco model="render_reference">
  <visual><global offwidth=")" +
         std::to_string(width) + "\" offheight=\"" + std::to_string(height) + "\"/>" +
         (light ? "<quality shadowsize=\"1024\" offsamples=\"0\"/>" : "") + R"(</visual>
  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1=".2 .3 .4" rgb2=".1 .2 .3"
             width="512" height="512"/>
    <material name="grid" texture="grid" texrepeat="8 8" reflectance="0.2"/>
  </asset>
  <worldbody>
    <light pos="0 0 4" dir="0 0 -1" directional="true" castshadow="true"/>
    <light pos="1 1 3" dir="-0.3 -0.3 -1"/>
    <geom name="floor" type="plane" size="4 4 0.1" material="grid"/>
    <geom name="table" type="box" pos="0.5 0 0.4" size="0.3 0.5 0.38" rgba="0.6 0.45 0.3 1"/>
    <geom name="pedestal" type="cylinder" pos="0 0 0.5" size="0.15 0.5" rgba="0.3 0.3 0.3 1"/>
    <geom name="torso" type="box" pos="0 0 1.15" size="0.12 0.18 0.15" rgba="0.7 0.1 0.1 1"/>
    <geom name="area" type="box" pos="-2 1.5 0.005" size="0.5 0.5 0.005" rgba="0.9 0.8 0.1 1"/>
)" + arms +
         objects +
         R"(  </worldbody>
</mujoco>)";
}

// The view mujoco-record uses: MuJoCo's default free camera aimed at the model's centre from
// 1.5 extents away.
FreeCamera RecordView(const mjModel& model) {
  FreeCamera camera;
  camera.lookat = {model.stat.center[0], model.stat.center[1], model.stat.center[2]};
  camera.distance = 1.5 * model.stat.extent;
  mjvCamera defaults;
  mjv_defaultCamera(&defaults);
  camera.azimuth_deg = defaults.azimuth;
  camera.elevation_deg = defaults.elevation;
  return camera;
}

void RenderOnly(benchmark::State& state, bool light) {
  const int width = static_cast<int>(state.range(0));
  const int height = static_cast<int>(state.range(1));
  EglContext context;
  MjModelPtr model = LoadModelFromString(ReferenceScene(width, height, light), "render reference");
  MjDataPtr data = MakeData(*model);
  mj_forward(model.get(), data.get());
  OffscreenRenderer renderer(context, *model);
  const FreeCamera camera = RecordView(*model);
  for (auto _ : state) {
    Frame frame = renderer.Render(data.get(), camera, width, height);
    benchmark::DoNotOptimize(frame.bgr.data);
  }
  // items_per_second = frames per wall-clock second; the CPU column is the process CPU time per
  // frame over all threads (llvmpipe's workers included), which depends far less on machine load.
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(context.gl_renderer());
}

void BM_TwinRenderOnly(benchmark::State& state) { RenderOnly(state, false); }
// The same with a 1024 shadow map and no multisampling: what a cheaper visual setting buys.
void BM_TwinRenderOnlyLight(benchmark::State& state) { RenderOnly(state, true); }

void BM_TwinRecordLoop(benchmark::State& state) {
  const int width = static_cast<int>(state.range(0));
  const int height = static_cast<int>(state.range(1));
  EglContext context;
  MjModelPtr model = LoadModelFromString(ReferenceScene(width, height), "render reference");
  MjDataPtr data = MakeData(*model);
  mj_forward(model.get(), data.get());
  OffscreenRenderer renderer(context, *model);
  const FreeCamera camera = RecordView(*model);
  for (auto _ : state) {
    const double next = data->time + 1.0 / kFramesPerSecond;
    while (data->time < next) mj_step(model.get(), data.get());
    Frame frame = renderer.Render(data.get(), camera, width, height, /*with_depth=*/true);
    benchmark::DoNotOptimize(frame.depth.data);
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(context.gl_renderer());
}

// CPU time of all waited-for child processes and their threads (llvmpipe rasterises on worker
// threads), in seconds.
double ChildrenCpuSeconds() {
  rusage usage{};
  getrusage(RUSAGE_CHILDREN, &usage);
  return static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

// Runs mujoco-record for `duration` simulated seconds; returns wall seconds and frames written.
struct RecordRun {
  double seconds = 0.0;
  double cpu_seconds = 0.0;  // user + system time of the child processes, all threads
  long frames = 0;
  bool ok = false;
};

RecordRun RunRecord(const std::string& launcher, const std::filesystem::path& model_file,
                    const std::filesystem::path& out, double duration, int width, int height) {
  const std::string command = launcher + "mujoco-record '" + model_file.string() + "' " +
                              std::to_string(duration) + " " + std::to_string(kFramesPerSecond) +
                              " '" + out.string() + "' > /dev/null 2>&1";
  const double cpu_before = ChildrenCpuSeconds();
  const auto start = std::chrono::steady_clock::now();
  const int status = std::system(command.c_str());  // mujoco-record exits with 1 on success
  const auto stop = std::chrono::steady_clock::now();
  RecordRun run;
  run.seconds = std::chrono::duration<double>(stop - start).count();
  run.cpu_seconds = ChildrenCpuSeconds() - cpu_before;
  std::error_code error;
  const auto bytes = std::filesystem::file_size(out, error);
  run.ok = status != -1 && !error && bytes > 0;
  if (run.ok) run.frames = static_cast<long>(bytes / (3ull * width * height));
  std::filesystem::remove(out, error);
  return run;
}

void BM_MujocoRecord(benchmark::State& state) {
  const int width = static_cast<int>(state.range(0));
  const int height = static_cast<int>(state.range(1));
  if (std::system("command -v mujoco-record > /dev/null 2>&1") != 0) {
    state.SkipWithError("mujoco-record not found (Debian package libmujoco-samples)");
    return;
  }
  std::string launcher;
  if (std::getenv("DISPLAY") == nullptr) {
    if (std::system("command -v xvfb-run > /dev/null 2>&1") != 0) {
      state.SkipWithError("mujoco-record needs an X display: install xvfb (xvfb-run)");
      return;
    }
    launcher = "xvfb-run -a -s '-screen 0 1280x1024x24' ";
  }
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() /
      ("conchrc_render_bench_" + std::to_string(width) + "x" + std::to_string(height));
  std::filesystem::create_directories(dir);
  const std::filesystem::path model_file = dir / "reference.xml";
  std::ofstream(model_file) << ReferenceScene(width, height);

  constexpr double kShort = 1.0;  // simulated seconds
  constexpr double kLong = 6.0;
  double fps = 0.0;
  for (auto _ : state) {
    const RecordRun short_run =
        RunRecord(launcher, model_file, dir / "out.rgb", kShort, width, height);
    const RecordRun long_run =
        RunRecord(launcher, model_file, dir / "out.rgb", kLong, width, height);
    if (!short_run.ok || !long_run.ok || long_run.seconds <= short_run.seconds) {
      state.SkipWithError("mujoco-record failed or wrote no frames");
      break;
    }
    fps = static_cast<double>(long_run.frames - short_run.frames) /
          (long_run.seconds - short_run.seconds);
    state.counters["frames"] = static_cast<double>(long_run.frames - short_run.frames);
    state.counters["cpu_ms_per_frame"] = 1e3 * (long_run.cpu_seconds - short_run.cpu_seconds) /
                                         static_cast<double>(long_run.frames - short_run.frames);
  }
  state.counters["fps"] = fps;
  std::error_code error;
  std::filesystem::remove_all(dir, error);
}

// Registered size by size so each mujoco-record figure is measured right after the twin's at the
// same size (the machines are shared and their load drifts).
BENCHMARK(BM_TwinRenderOnly)
    ->Args({640, 480})
    ->UseRealTime()
    ->MeasureProcessCPUTime()
    ->MinTime(3.0)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TwinRecordLoop)
    ->Args({640, 480})
    ->UseRealTime()
    ->MeasureProcessCPUTime()
    ->MinTime(3.0)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TwinRenderOnlyLight)
    ->Args({640, 480})
    ->UseRealTime()
    ->MeasureProcessCPUTime()
    ->MinTime(3.0)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MujocoRecord)->Args({640, 480})->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK(BM_TwinRenderOnly)
    ->Args({1280, 720})
    ->UseRealTime()
    ->MeasureProcessCPUTime()
    ->MinTime(3.0)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TwinRecordLoop)
    ->Args({1280, 720})
    ->UseRealTime()
    ->MeasureProcessCPUTime()
    ->MinTime(3.0)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TwinRenderOnlyLight)
    ->Args({1280, 720})
    ->UseRealTime()
    ->MeasureProcessCPUTime()
    ->MinTime(3.0)
    ->Unit(benchmark::kMillisecond);
BENCHMARK(BM_MujocoRecord)->Args({1280, 720})->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace
}  // namespace conchrc::twin
