// `conchrc run --video`: the options' checks, the overlay, and short recordings end to end
// through the conchrc executable (read back with OpenCV, compared with `conchrc render`).
// The viewer's tests are in viewer_test.cc.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <string>
#include <vector>

#include "app/report/timeline_svg.h"
#include "app/video/frame_sink.h"
#include "app/video/overlay.h"
#include "app/video/video_options.h"
#include "temp_folder.h"
#include "tests/child_process.h"
#include "twin/cell.h"
#include "twin/cell_config.h"

namespace conchrc::app::video {
namespace {

namespace fs = std::filesystem;
using testing::ChildOutcome;
using testing::ReadFile;
using testing::RunConchrc;
using testing::TempFolder;

using Arguments = std::vector<std::string>;

// `conchrc arguments...`, its output logged in `folder`.
ChildOutcome Conchrc(const Arguments& arguments, const fs::path& folder) {
  return RunConchrc(arguments, folder / "command.log");
}

Arguments Join(Arguments first, const Arguments& second) {
  first.insert(first.end(), second.begin(), second.end());
  return first;
}

// Two objects, a few simulated seconds, the run's own fault draws off: a quick, fixed run.
// clang-format off
const Arguments kShortRun = {
    "run", "--seed", "3", "--set", "objects.labels=FAULTY,NON_FAULTY", "--set", "max_time=1.5",
    "--set", "faults.youbot_grasp_failure=0", "--set", "faults.youbot_drop=0"};
// clang-format on

const twin::Cell& DefaultCell() {
  static const twin::Cell cell = twin::Cell::Build(twin::LoadCellConfig(twin::DefaultCellPath()));
  return cell;
}

template <typename Fn>
std::string ErrorOf(Fn fn) {
  try {
    fn();
  } catch (const VideoOptionError& error) {
    return error.what();
  }
  return "";
}

TEST(VideoOptions, ChecksEveryOptionAgainstTheModel) {
  const mjModel& model = DefaultCell().model();
  VideoOptions options;
  const ResolvedVideo one = ResolveVideoOptions(options, model);
  EXPECT_EQ(one.width, 640);
  EXPECT_EQ(one.height, 360);
  EXPECT_EQ(one.tile_width, 640);

  options.cameras = "overview,inspection_camera,head_camera";
  options.size = "1280x720";
  const ResolvedVideo three = ResolveVideoOptions(options, model);
  EXPECT_EQ(three.columns, 2);
  EXPECT_EQ(three.rows, 2);
  EXPECT_EQ(three.tile_width, 640);
  EXPECT_EQ(three.tile_height, 360);

  options = VideoOptions();
  options.cameras = "overview,nowhere";
  std::string error = ErrorOf([&] { ResolveVideoOptions(options, model); });
  EXPECT_NE(error.find("--video-camera"), std::string::npos) << error;
  EXPECT_NE(error.find("'nowhere'"), std::string::npos) << error;
  EXPECT_NE(error.find("inspection_camera"), std::string::npos) << error;  // lists the cameras

  options = VideoOptions();
  options.size = "4000x2000";
  error = ErrorOf([&] { ResolveVideoOptions(options, model); });
  EXPECT_NE(error.find("--video-size"), std::string::npos) << error;
  EXPECT_NE(error.find("offscreen buffer of 1280x960"), std::string::npos) << error;
  for (const char* bad : {"640", "0x360", "640x-2", "axb", "641x360"}) {
    options.size = bad;
    EXPECT_NE(ErrorOf([&] { ResolveVideoOptions(options, model); }).find("--video-size"),
              std::string::npos)
        << bad;
  }

  for (double fps : {0.0, -30.0, 1e9}) {
    options = VideoOptions();
    options.fps = fps;
    EXPECT_NE(ErrorOf([&] { ResolveVideoOptions(options, model); }).find("--video-fps"),
              std::string::npos)
        << fps;
  }
  options = VideoOptions();
  options.speed = 0;
  EXPECT_NE(ErrorOf([&] { ResolveVideoOptions(options, model); }).find("--video-speed"),
            std::string::npos);
  options = VideoOptions();
  options.start = 5;
  options.end = 2;
  EXPECT_NE(ErrorOf([&] { ResolveVideoOptions(options, model); }).find("--video-end"),
            std::string::npos);

  // x264's presets: the default, any of x264's names, nothing else
  options = VideoOptions();
  EXPECT_EQ(ResolveVideoOptions(options, model).preset, FrameSink::kDefaultH264Preset);
  options.preset = "ultrafast";
  EXPECT_EQ(ResolveVideoOptions(options, model).preset, "ultrafast");
  options.preset = "warp";
  error = ErrorOf([&] { ResolveVideoOptions(options, model); });
  EXPECT_NE(error.find("--video-preset warp"), std::string::npos) << error;
  EXPECT_NE(error.find("veryslow"), std::string::npos) << error;  // lists the presets

  // "free": MuJoCo's default free camera (the model has no camera of that name), beside others
  options = VideoOptions();
  options.cameras = "free,overview";
  const ResolvedVideo free = ResolveVideoOptions(options, model);
  EXPECT_EQ(free.camera_ids,
            (std::vector<int>{kFreeCameraId, mj_name2id(&model, mjOBJ_CAMERA, "overview")}));
  const twin::FreeCamera view = twin::DefaultFreeCamera(model);
  EXPECT_DOUBLE_EQ(view.distance, 1.5 * model.stat.extent);
  EXPECT_DOUBLE_EQ(view.lookat[0], model.stat.center[0]);
  EXPECT_DOUBLE_EQ(view.azimuth_deg, model.vis.global.azimuth);
  EXPECT_DOUBLE_EQ(view.elevation_deg, model.vis.global.elevation);
}

TEST(VideoOptions, BatchVideosAreNamedBySeed) {
  VideoOptions options;
  options.path = "videos";
  EXPECT_EQ(VideoPathFor(options, true, 7, "concurrent", false), fs::path("videos/video-7.mp4"));
  EXPECT_EQ(VideoPathFor(options, true, 7, "sequential", true),
            fs::path("videos/video-7-sequential.mp4"));
  options.path = "one.mp4";
  EXPECT_EQ(VideoPathFor(options, false, 7, "concurrent", false), fs::path("one.mp4"));
}

TEST(Overlay, ShowsActionsInTheTimelineColoursAndTheLastResults) {
  OverlayState state;
  using nlohmann::json;
  state.Apply({{"t", 0.0}, {"type", "run_started"}, {"objects", json::array({{}, {}})}});
  state.Apply({{"t", 1.0},
               {"type", "action_started"},
               {"agent", "youbot_base"},
               {"action", "move to object"}});
  state.Apply({{"t", 2.0},
               {"type", "perception"},
               {"object", 1},
               {"result", "faulty"},
               {"confidence", 0.875}});
  state.Apply({{"t", 3.0}, {"type", "gesture"}, {"gesture", "pick_up"}, {"recognised", "none"}});
  state.Apply(
      {{"t", 4.0}, {"type", "fault"}, {"kind", "dropped"}, {"agent", "youbot_arm"}, {"object", 0}});
  EXPECT_EQ(state.objects, 2);
  EXPECT_EQ(state.actions.at("youbot_base"), "move to object");
  EXPECT_EQ(state.actions.at("operator"), "");
  EXPECT_EQ(state.inspection, "object 1: faulty (0.88)");
  EXPECT_EQ(state.gesture, "pick_up: missed (read none)");
  EXPECT_EQ(state.fault, "dropped (youbot_arm, object 0) at 4.0 s");
  state.Apply({{"t", 5.0},
               {"type", "action_finished"},
               {"agent", "youbot_base"},
               {"action", "move to object"}});
  EXPECT_EQ(state.actions.at("youbot_base"), "");

  // the swatch of an action is its timeline colour: "move to object" is #...
  const std::string hex = report::ActionColour("move to object");
  const cv::Scalar bgr = ActionBgr("move to object");
  char text[8];
  std::snprintf(text, sizeof text, "#%02x%02x%02x", static_cast<int>(bgr[2]),
                static_cast<int>(bgr[1]), static_cast<int>(bgr[0]));
  EXPECT_EQ(hex, text);
  EXPECT_NE(report::ActionColour("grasp"), report::ActionColour("approach"));

  // drawn: the panel at the top left, the rest of the frame untouched
  cv::Mat frame(360, 640, CV_8UC3, cv::Scalar(200, 200, 200));
  state.Apply(
      {{"t", 6.0}, {"type", "action_started"}, {"agent", "operator"}, {"action", "take object"}});
  DrawOverlay(frame, state, 6.0);
  const cv::Scalar swatch_colour = ActionBgr("take object");
  cv::Mat matches;
  cv::inRange(frame(cv::Rect(0, 0, 320, 200)), swatch_colour, swatch_colour, matches);
  EXPECT_GT(cv::countNonZero(matches), 20);  // the operator's swatch
  EXPECT_EQ(frame.at<cv::Vec3b>(359, 639), cv::Vec3b(200, 200, 200));
}

TEST(VideoCommand, BadOptionsNameTheOptionExitTwoAndLeaveNoFile) {
  const TempFolder folder;
  const Arguments out = {"--out", (folder / "run").string()};
  const std::string video = (folder / "v.mp4").string();
  const std::vector<std::pair<Arguments, std::string>> cases = {
      {{"--video", video, "--video-camera", "overview,nowhere"}, "--video-camera"},
      {{"--video", video, "--video-size", "4000x3000"}, "--video-size"},
      {{"--video", video, "--video-fps", "0"}, "--video-fps"},
      {{"--video", video, "--video-fps", "-5"}, "--video-fps"},
      {{"--video", video, "--video-preset", "warp"}, "--video-preset"},
      {{"--video", (folder / "missing" / "v.mp4").string()}, "--video"},
      {{"--video", (folder / "not-a-folder.txt" / "v.mp4").string()}, "--video"},
  };
  std::ofstream(folder / "not-a-folder.txt") << "a file\n";
  for (const auto& [arguments, option] : cases) {
    const ChildOutcome result = Conchrc(Join(Join(kShortRun, out), arguments), folder.path());
    EXPECT_EQ(result.code, 2) << arguments.back() << "\n" << result.output;
    EXPECT_NE(result.output.find(option), std::string::npos) << result.output;
    EXPECT_FALSE(fs::exists(video)) << arguments.back();
    EXPECT_FALSE(fs::exists(folder / "v.partial.mp4")) << arguments.back();
    EXPECT_FALSE(fs::exists(folder / "missing")) << arguments.back();
  }
}

// Reads the first frame of a raw rgb24 video as BGR.
cv::Mat FirstRawFrame(const fs::path& path, int width, int height) {
  std::ifstream in(path, std::ios::binary);
  cv::Mat rgb(height, width, CV_8UC3);
  in.read(reinterpret_cast<char*>(rgb.data), static_cast<std::streamsize>(rgb.total() * 3));
  cv::Mat bgr;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  return bgr;
}

TEST(VideoCommand, AShortRecordingReadsBackAndStartsLikeARenderedStill) {
  const TempFolder folder;
  const fs::path video = folder / "short.mp4";
  const fs::path raw = folder / "short.rgb";
  const fs::path still = folder / "still.png";
  const Arguments frames = {"--video-size", "320x180", "--video-fps", "10", "--video-end", "1.0"};
  // 11 frames: t = 0, 0.1, ..., 1.0 simulated s
  ChildOutcome result = Conchrc(Join(Join(kShortRun, {"--out", (folder / "run").string(), "--video",
                                                      video.string(), "--video-no-overlay"}),
                                     frames),
                                folder.path());
  ASSERT_TRUE(result.code == 0 || result.code == 3) << result.output;  // 3: stopped at max_time
  ASSERT_TRUE(fs::exists(video)) << result.output;
  EXPECT_FALSE(fs::exists(folder / "short.partial.mp4"));

  cv::VideoCapture capture(video.string(), cv::CAP_FFMPEG);
  ASSERT_TRUE(capture.isOpened());
  EXPECT_EQ(capture.get(cv::CAP_PROP_FRAME_WIDTH), 320);
  EXPECT_EQ(capture.get(cv::CAP_PROP_FRAME_HEIGHT), 180);
  EXPECT_NEAR(capture.get(cv::CAP_PROP_FPS), 10.0, 1e-6);
  cv::Mat first, frame;
  ASSERT_TRUE(capture.read(first));
  int count = 1;
  while (capture.read(frame)) ++count;
  EXPECT_EQ(count, 11);

  const nlohmann::json manifest = nlohmann::json::parse(ReadFile(folder / "run/manifest.json"));
  ASSERT_EQ(manifest.at("videos").size(), 1u);
  const nlohmann::json& entry = manifest["videos"][0];
  EXPECT_EQ(entry.at("file"), video.string());
  EXPECT_EQ(entry.at("frames"), 11);
  EXPECT_EQ(entry.at("width"), 320);
  EXPECT_EQ(entry.at("height"), 180);
  EXPECT_EQ(entry.at("fps"), 10.0);
  EXPECT_EQ(entry.at("seed"), 3);

  // the same cell at t = 0 through `conchrc render`
  result = Conchrc(
      {"render", "--set", "objects.labels=FAULTY,NON_FAULTY", "--set", "objects.seed=3", "--camera",
       "overview", "--width", "320", "--height", "180", "--out", still.string()},
      folder.path());
  ASSERT_EQ(result.code, 0) << result.output;
  const cv::Mat reference = cv::imread(still.string());
  ASSERT_EQ(reference.size(), first.size());
  cv::Mat difference;
  cv::absdiff(reference, first, difference);
  const double mean = cv::mean(difference)[0];
  cv::Mat gray, large;
  cv::cvtColor(difference, gray, cv::COLOR_BGR2GRAY);
  cv::threshold(gray, large, 40, 255, cv::THRESH_BINARY);
  std::printf("  first frame against the still: mean |diff| %.2f, pixels > 40: %d of %d\n", mean,
              cv::countNonZero(large), 320 * 180);
  EXPECT_LT(mean, 5.0);                                 // lossy H.264 (4:2:0 colour)
  EXPECT_LT(cv::countNonZero(large), 320 * 180 / 100);  // fewer than 1 % far off

  // the raw output: the same frames, unencoded, so the first one equals the still
  result = Conchrc(Join(Join(kShortRun, {"--out", (folder / "run-raw").string(), "--video",
                                         raw.string(), "--video-no-overlay", "--video-raw"}),
                        frames),
                   folder.path());
  ASSERT_TRUE(result.code == 0 || result.code == 3) << result.output;
  const nlohmann::json header = nlohmann::json::parse(ReadFile(raw.string() + ".json"));
  EXPECT_EQ(header.at("format"), "rgb24");
  EXPECT_EQ(header.at("frames"), 11);
  EXPECT_EQ(fs::file_size(raw), 11u * 320 * 180 * 3);
  cv::absdiff(reference, FirstRawFrame(raw, 320, 180), difference);
  double max_difference = 0;
  cv::minMaxLoc(difference.reshape(1), nullptr, &max_difference);
  EXPECT_LE(max_difference, 2.0);
}

TEST(VideoCommand, RecordingDoesNotChangeTheRun) {
  const TempFolder folder;
  // long enough for the first inspection views (the scenario's own renderer beside ours)
  const Arguments run = {"run",   "--seed",    "2", "--set", "objects.labels=FAULTY,NON_FAULTY",
                         "--set", "max_time=4"};
  ChildOutcome plain = Conchrc(Join(run, {"--out", (folder / "plain").string()}), folder.path());
  ASSERT_TRUE(plain.code == 0 || plain.code == 3) << plain.output;
  ChildOutcome recorded = Conchrc(
      Join(run, {"--out", (folder / "recorded").string(), "--video", (folder / "v.mp4").string(),
                 "--video-size", "320x180", "--video-camera", "overview,inspection_camera"}),
      folder.path());
  ASSERT_TRUE(recorded.code == plain.code) << recorded.output;
  ASSERT_TRUE(fs::exists(folder / "v.mp4"));
  const std::string a = ReadFile(folder / "plain/events.jsonl");
  const std::string b = ReadFile(folder / "recorded/events.jsonl");
  EXPECT_GT(a.size(), 100u);
  EXPECT_TRUE(a == b) << "events.jsonl differ with --video";
}

}  // namespace
}  // namespace conchrc::app::video
