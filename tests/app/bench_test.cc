// `conchrc bench`: its helpers (child processes, mujoco-testspeed's output, the "test" keyframe,
// mujoco-record's frame count) and the command end to end in --quick mode. No timing is
// asserted: only that every benchmark runs, its output parses and its figures are finite and
// positive, that missing MuJoCo tools are reported (exit 0), and that bad options exit 2.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "app/bench/mujoco_samples.h"
#include "app/bench/process.h"

namespace conchrc::app::bench {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using ::testing::HasSubstr;

// Standard output of Debian's mujoco-testspeed 2.2.2 on the exported cell.
constexpr char kTestspeedOutput[] = R"(
Running 100 steps at dt = 0.002 ...

 Simulation time      : 0.04 s
 Steps per second     : 2409
 Realtime factor      : 4.82 x
 Time per step        : 0.4151 ms

 Contacts per step    : 12.00
 Constraints per step : 73.63
 Degrees of freedom   : 64

)";

TEST(TestspeedOutput, ParsesTheFigures) {
  const TestspeedResult r = ParseTestspeedOutput(kTestspeedOutput);
  EXPECT_DOUBLE_EQ(r.ms_per_step, 0.4151);
  EXPECT_DOUBLE_EQ(r.contacts_per_step, 12.0);
  EXPECT_DOUBLE_EQ(r.constraints_per_step, 73.63);
}

TEST(TestspeedOutput, ReadsMicrosecondsOfNewerReleases) {
  const TestspeedResult r = ParseTestspeedOutput(
      " Time per step        : 168.1 \xC2\xB5s\n Contacts per step    : 3.00\n"
      " Constraints per step : 9.50\n");
  EXPECT_NEAR(r.ms_per_step, 0.1681, 1e-12);
}

TEST(TestspeedOutput, RejectsOutputWithoutFigures) {
  EXPECT_THROW(ParseTestspeedOutput("Usage:  testspeed modelfile [nstep nthread ...]\n"),
               std::runtime_error);
  EXPECT_THROW(ParseTestspeedOutput(" Time per step        : 0.0000 ms\n Contacts per step : 1\n"
                                    " Constraints per step : 1\n"),
               std::runtime_error);
}

TEST(TestKeyframe, CopiesTheHomeKeyframe) {
  const std::string mjcf =
      "<mujoco>\n  <keyframe>\n    <key name=\"home\" qpos=\"1 2\" ctrl=\"3\"/>\n  </keyframe>\n"
      "</mujoco>\n";
  const std::string out = WithTestKeyframe(mjcf);
  EXPECT_THAT(out, HasSubstr("<key name=\"home\" qpos=\"1 2\" ctrl=\"3\"/>"));
  EXPECT_THAT(out, HasSubstr("<key name=\"test\" qpos=\"1 2\" ctrl=\"3\"/>"));
  EXPECT_LT(out.find("name=\"test\""), out.find("</keyframe>"));
  EXPECT_THROW(WithTestKeyframe("<mujoco/>"), std::runtime_error);
}

TEST(RecordFrameCount, ReplaysMujocoRecordsLoop) {
  // frames while the last frame time is still 0 (t = 0 and t = 0.002), then whenever more than
  // 1/30 s has passed: every 17 steps of 2 ms (checked against mujoco-record 2.2.2's file size)
  EXPECT_EQ(RecordFrameCount(0.1, 30, 0.002), 4);  // t = 0, 0.002, 0.036, 0.070
  EXPECT_EQ(RecordFrameCount(1.0, 30, 0.002), 31);
  EXPECT_EQ(RecordFrameCount(0.0, 30, 0.002), 0);
}

TEST(Process, CapturesOutputAndExitCode) {
  const ProcessResult r = RunProcess({"sh", "-c", "echo hello; exit 3"});
  EXPECT_EQ(r.output, "hello\n");
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_GE(r.max_rss_kib, 0);
  EXPECT_EQ(RunProcess({"/nonexistent/conchrc-no-such-program"}).exit_code, 127);
  EXPECT_FALSE(FindOnPath("sh").empty());
  EXPECT_TRUE(FindOnPath("conchrc-no-such-program").empty());
}

struct BenchRun {
  ProcessResult process;
  std::string errors;
  std::vector<json> objects;  // the JSON lines of standard output
};

BenchRun RunBench(const std::vector<std::string>& arguments, const std::string& path_env = "") {
  // ctest may run the test cases of this binary in parallel processes: names of their own
  static int calls = 0;
  const fs::path err =
      fs::temp_directory_path() /
      ("conchrc_bench_test_" + std::to_string(getpid()) + "_" + std::to_string(calls++) + ".err");
  std::vector<std::string> argv;
  if (!path_env.empty()) argv = {"env", "PATH=" + path_env};
  argv.push_back(CONCHRC_EXECUTABLE);
  argv.push_back("bench");
  argv.insert(argv.end(), arguments.begin(), arguments.end());
  ProcessOptions options;
  options.stderr_file = err.string();
  BenchRun run;
  run.process = RunProcess(argv, options);
  std::ifstream in(err);
  std::ostringstream text;
  text << in.rdbuf();
  run.errors = text.str();
  fs::remove(err);
  std::istringstream lines(run.process.output);
  for (std::string line; std::getline(lines, line);) {
    if (!line.empty() && line[0] == '{') run.objects.push_back(json::parse(line));
  }
  return run;
}

void ExpectPositive(const json& object, const std::vector<std::string>& keys) {
  for (const std::string& key : keys) {
    ASSERT_TRUE(object.contains(key)) << key << " missing in " << object.dump();
    ASSERT_TRUE(object[key].is_number()) << key << " in " << object.dump();
    const double value = object[key].get<double>();
    EXPECT_TRUE(std::isfinite(value) && value > 0) << key << " = " << value;
  }
}

bool Missing(const json& object) {
  return object.at("reference").get<std::string>().rfind("missing", 0) == 0;
}

TEST(BenchCommand, QuickRunsEveryBenchmarkWithParseableOutput) {
  const fs::path json_file =
      fs::temp_directory_path() / ("conchrc_bench_test_" + std::to_string(getpid()) + ".jsonl");
  fs::remove(json_file);
  const BenchRun run = RunBench({"--quick", "--json", json_file.string()});
  ASSERT_EQ(run.process.exit_code, 0) << run.errors;

  std::map<std::string, std::vector<json>> by_name;
  for (const json& object : run.objects) by_name[object.at("benchmark")].push_back(object);
  for (const char* name : {"machine", "physics_loop", "render", "memory", "scenario",
                           "planning_text_load", "planning_scaling"}) {
    ASSERT_EQ(by_name.count(name), 1u) << name << " missing in\n" << run.process.output;
  }
  ExpectPositive(by_name["machine"][0], {"cpus"});

  const json& physics = by_name["physics_loop"][0];
  ExpectPositive(physics, {"steps", "timestep_s", "twin_ms_per_step", "twin_wall_s_per_simulated_s",
                           "bare_in_process_ms_per_step", "ratio_vs_bare_in_process"});
  if (!Missing(physics)) {
    ExpectPositive(physics, {"testspeed_ms_per_step", "testspeed_wall_s_per_simulated_s", "ratio"});
  }

  ASSERT_EQ(by_name["render"].size(), 1u);
  const json& render = by_name["render"][0];
  ExpectPositive(render, {"width", "height", "twin_frames", "twin_fps", "twin_ms_per_frame",
                          "twin_cpu_ms_per_frame"});
  if (!Missing(render)) {
    ExpectPositive(render, {"record_frames", "record_fps", "record_ms_per_frame", "ratio"});
    // mujoco-record wrote exactly the frames its loop renders
    EXPECT_EQ(render["record_frames"], render["record_frames_expected"]);
  }

  ExpectPositive(by_name["memory"][0], {"peak_rss_mib", "wall_s"});
  // the default run beside the bare loop of the same cell, in one bench run
  const json& scenario = by_name["scenario"][0];
  ExpectPositive(scenario, {"simulated_s", "wall_s", "cpu_s", "real_time_factor", "peak_rss_mib",
                            "bare_loop_real_time_factor", "overhead_vs_bare_loop",
                            "overhead_vs_bare_loop_cpu"});
  if (!Missing(scenario)) {
    ExpectPositive(scenario, {"testspeed_real_time_factor", "overhead_vs_testspeed"});
  }
  ASSERT_EQ(by_name["planning_text_load"].size(), 2u);
  for (const json& p : by_name["planning_text_load"])
    ExpectPositive(p, {"legs", "nodes", "load_ms"});
  for (const json& p : by_name["planning_scaling"]) {
    ExpectPositive(p, {"nodes", "load_ms", "events", "event_us", "suggest8_us"});
  }

  // the human table follows the JSON lines
  EXPECT_THAT(run.process.output, HasSubstr("physics loop [ms/step]"));
  EXPECT_THAT(run.process.output, HasSubstr("peak RSS"));
  EXPECT_THAT(run.process.output, HasSubstr("default run, real-time factor"));

  // --json holds the same objects
  std::ifstream in(json_file);
  std::vector<json> written;
  for (std::string line; std::getline(in, line);) written.push_back(json::parse(line));
  EXPECT_EQ(written, run.objects);
  fs::remove(json_file);
}

TEST(BenchCommand, ReportsMissingMujocoToolsAndStillSucceeds) {
  // a PATH without mujoco-testspeed, mujoco-record and Xvfb
  const fs::path empty = fs::temp_directory_path() / "conchrc_bench_test_empty_path";
  fs::create_directories(empty);
  const BenchRun run = RunBench({"--quick", "--only", "physics,render"}, empty.string());
  ASSERT_EQ(run.process.exit_code, 0) << run.errors;
  ASSERT_EQ(run.objects.size(), 3u) << run.process.output;  // machine, physics, render
  const json& physics = run.objects[1];
  EXPECT_THAT(physics.at("reference").get<std::string>(), HasSubstr("mujoco-testspeed not found"));
  EXPECT_FALSE(physics.contains("ratio"));
  ExpectPositive(physics, {"twin_ms_per_step", "ratio_vs_bare_in_process"});
  const json& render = run.objects[2];
  EXPECT_THAT(render.at("reference").get<std::string>(), HasSubstr("mujoco-record not found"));
  EXPECT_FALSE(render.contains("ratio"));
  ExpectPositive(render, {"twin_fps"});
  EXPECT_THAT(run.process.output, HasSubstr("missing: mujoco-testspeed"));
}

TEST(BenchCommand, BadOptionsExitWithTwo) {
  const BenchRun unknown = RunBench({"--only", "physics,warp"});
  EXPECT_EQ(unknown.process.exit_code, 2);
  EXPECT_THAT(unknown.errors, HasSubstr("--only"));
  EXPECT_THAT(unknown.errors, HasSubstr("warp"));
  const BenchRun zero = RunBench({"--repetitions", "0"});
  EXPECT_EQ(zero.process.exit_code, 2);
  EXPECT_THAT(zero.errors, HasSubstr("--repetitions"));
  const BenchRun flag = RunBench({"--fast"});
  EXPECT_EQ(flag.process.exit_code, 2);
  EXPECT_THAT(flag.errors, HasSubstr("--fast"));
  EXPECT_TRUE(unknown.objects.empty() && zero.objects.empty() && flag.objects.empty());
}

}  // namespace
}  // namespace conchrc::app::bench
