// `conchrc view` through the executable: without a display, and in a private Xvfb driven by
// xdotool (real X key and mouse events), screenshotted with xwd.
//
// No fixed sleep is the synchronisation: the viewer reports on stderr what each key or drag
// changed once the window shows it (app/video/viewer.h), and the test waits for those lines (or
// for the viewer to exit, which fails the wait). Nothing is timed.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>
#include <thread>
#include <vector>

#include "app/bench/process.h"
#include "temp_folder.h"
#include "twin/cell.h"
#include "twin/cell_config.h"

namespace conchrc::app::video {
namespace {

namespace fs = std::filesystem;
using testing::ReadFile;
using testing::TempFolder;

// The shipped cell's timestep (models/cell/inspection_cell.yaml, which the viewer loads): a
// right arrow advances this much.
double Timestep() { return twin::LoadCellConfig(twin::DefaultCellPath()).timestep; }

int RunShell(const std::string& command) {
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string ShellOutput(const std::string& command) {
  std::string output;
  if (std::FILE* pipe = popen(command.c_str(), "r")) {
    char buffer[256];
    while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) output += buffer;
    pclose(pipe);
  }
  return output;
}

// An X window dump (xwd's format: a big-endian header, then pixels in the header's byte order)
// as a BGR image; empty when it is not a dump of 4 bytes per pixel.
cv::Mat ReadXwd(const fs::path& path) {
  const std::string bytes = ReadFile(path);
  const auto u32 = [&](std::size_t offset) {
    const auto* p = reinterpret_cast<const unsigned char*>(bytes.data() + offset);
    return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) |
           std::uint32_t{p[3]};
  };
  if (bytes.size() < 100) return {};
  const std::uint32_t header = u32(0), width = u32(16), height = u32(20), byte_order = u32(28);
  const std::uint32_t bits_per_pixel = u32(44), bytes_per_line = u32(48);
  const std::uint32_t masks[3] = {u32(56), u32(60), u32(64)}, colours = u32(76);
  const std::size_t data = header + 12u * colours;
  // Xvfb's depth 24 comes as 4 bytes per pixel (bits_per_pixel says 24 or 32)
  if ((bits_per_pixel != 24 && bits_per_pixel != 32) || bytes_per_line < 4 * width ||
      bytes.size() < data + std::size_t{bytes_per_line} * height) {
    return {};
  }
  cv::Mat bgr(static_cast<int>(height), static_cast<int>(width), CV_8UC3);
  for (std::uint32_t y = 0; y < height; ++y) {
    for (std::uint32_t x = 0; x < width; ++x) {
      const auto* p =
          reinterpret_cast<const unsigned char*>(bytes.data() + data + y * bytes_per_line + 4 * x);
      const std::uint32_t v = byte_order == 0
                                  ? (std::uint32_t{p[3]} << 24 | std::uint32_t{p[2]} << 16 |
                                     std::uint32_t{p[1]} << 8 | p[0])
                                  : (std::uint32_t{p[0]} << 24 | std::uint32_t{p[1]} << 16 |
                                     std::uint32_t{p[2]} << 8 | p[3]);
      cv::Vec3b& out = bgr.at<cv::Vec3b>(static_cast<int>(y), static_cast<int>(x));
      for (int c = 0; c < 3; ++c) {  // masks: red, green, blue
        int shift = 0;
        while (shift < 32 && ((masks[c] >> shift) & 1u) == 0) ++shift;
        out[2 - c] = static_cast<unsigned char>((v & masks[c]) >> shift);
      }
    }
  }
  return bgr;
}

// The simulated time of a status line "view: ... at t=1.234000 s".
double TimeOf(const std::string& line) {
  const std::size_t at = line.rfind(" at t=");
  return at == std::string::npos ? -1.0 : std::stod(line.substr(at + 6));
}

// One `conchrc view` in its own Xvfb.
class ViewerSession {
 public:
  ViewerSession(const TempFolder& folder, const std::string& arguments)
      : display_(bench::FindOnPath("Xvfb")), log_(folder / "view.log"), shot_(folder / "s.xwd") {
    env_ = "DISPLAY=" + display_.display() + " ";
    pid_ = fork();
    if (pid_ == 0) {
      const int fd = open(log_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      dup2(fd, STDOUT_FILENO);
      dup2(fd, STDERR_FILENO);
      setenv("DISPLAY", display_.display().c_str(), 1);
      execl("/bin/sh", "sh", "-c",
            (std::string("exec ") + CONCHRC_EXECUTABLE + " view " + arguments).c_str(),
            static_cast<char*>(nullptr));
      _exit(127);
    }
  }
  ~ViewerSession() {
    if (pid_ > 0 && !exited_) {
      kill(pid_, SIGTERM);
      waitpid(pid_, nullptr, 0);
    }
  }
  ViewerSession(const ViewerSession&) = delete;
  ViewerSession& operator=(const ViewerSession&) = delete;

  // The next line of the viewer's output after those already read that starts with `prefix`;
  // "" when the viewer exits first.
  std::string WaitFor(const std::string& prefix) {
    while (true) {
      const std::string output = ReadFile(log_);
      for (std::size_t end; (end = output.find('\n', read_)) != std::string::npos;) {
        const std::string line = output.substr(read_, end - read_);
        read_ = end + 1;
        if (line.rfind(prefix, 0) == 0) return line;
      }
      if (exited_ || waitpid(pid_, &status_, WNOHANG) == pid_) {
        if (exited_) return "";
        exited_ = true;  // read what it wrote last once more
        continue;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }

  // xdotool with `arguments` on this display; the window id is "%1" after a search.
  int Xdo(const std::string& arguments) { return RunShell(env_ + "xdotool " + arguments); }
  int Key(const std::string& key) { return Xdo("key --clearmodifiers " + key); }

  // Finds the window, moves the pointer into it and gives it the keyboard focus.
  void Focus() {
    window_ = ShellOutput(env_ + "xdotool search --sync --name '^conchrc view'");
    while (!window_.empty() && window_.back() == '\n') window_.pop_back();
    ASSERT_FALSE(window_.empty());
    ASSERT_EQ(Xdo("mousemove --window " + window_ + " 320 180"), 0);
    ASSERT_EQ(Xdo("windowfocus --sync " + window_), 0);
  }

  // The window's contents (BGR).
  cv::Mat Screenshot() {
    RunShell(env_ + "xwd -silent -id " + window_ + " > " + shot_.string());
    return ReadXwd(shot_);
  }

  // The viewer's exit code once it has ended (after Esc).
  int Wait() {
    if (!exited_) waitpid(pid_, &status_, 0);
    exited_ = true;
    return WIFEXITED(status_) ? WEXITSTATUS(status_) : -1;
  }

  std::string output() const { return ReadFile(log_); }
  const std::string& window() const { return window_; }

 private:
  bench::VirtualDisplay display_;
  fs::path log_, shot_;
  std::string env_, window_;
  pid_t pid_ = -1;
  int status_ = 0;
  bool exited_ = false;
  std::size_t read_ = 0;
};

bool HaveXTools() {
  return RunShell(
             "command -v Xvfb > /dev/null && command -v xwd > /dev/null && "
             "command -v xdotool > /dev/null") == 0;
}

double MeanDifference(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat difference;
  cv::absdiff(a, b, difference);
  const cv::Scalar mean = cv::mean(difference);
  return (mean[0] + mean[1] + mean[2]) / 3.0;
}

TEST(ViewCommand, WithoutADisplayFailsAtOnceNamingRunVideo) {
  const TempFolder folder;
  const int code = RunShell("env -u DISPLAY -u WAYLAND_DISPLAY " + std::string(CONCHRC_EXECUTABLE) +
                            " view --out " + (folder / "run").string() + " > " +
                            (folder / "log").string() + " 2>&1");
  const std::string output = ReadFile(folder / "log");
  EXPECT_EQ(code, 2) << output;
  EXPECT_NE(output.find("no display"), std::string::npos) << output;
  EXPECT_NE(output.find("run --video"), std::string::npos) << output;
  EXPECT_FALSE(fs::exists(folder / "run"));  // nothing started
}

// The paused first frame (t = 0, overview camera, no overlay) against `conchrc render` of the
// same cell and camera at t = 0: both MuJoCo renders with 4x multisampling, one into the window,
// one off-screen.
TEST(ViewCommand, PausedWindowMatchesTheRenderedStill) {
  if (!HaveXTools()) GTEST_SKIP() << "Xvfb, xwd or xdotool missing (scripts/install-deps.sh)";
  const TempFolder folder;
  const std::string cell = "--set objects.labels=FAULTY,NON_FAULTY --set objects.seed=3";
  const fs::path still = folder / "still.png";
  ASSERT_EQ(RunShell(std::string(CONCHRC_EXECUTABLE) + " render " + cell +
                     " --camera overview --width 640 --height 360 --out " + still.string() +
                     " > /dev/null"),
            0);
  const cv::Mat reference = cv::imread(still.string());

  ViewerSession viewer(folder, "--window 640x360 --camera overview --no-overlay --paused " + cell +
                                   " --out " + (folder / "run").string());
  ASSERT_NE(viewer.WaitFor("view: window open"), "") << viewer.output();
  viewer.Focus();
  const cv::Mat window = viewer.Screenshot();
  ASSERT_EQ(window.size(), reference.size()) << "window " << window.cols << "x" << window.rows;
  cv::Mat difference, gray, far;
  cv::absdiff(window, reference, difference);
  double largest = 0;
  cv::minMaxLoc(difference.reshape(1), nullptr, &largest);
  cv::cvtColor(difference, gray, cv::COLOR_BGR2GRAY);
  far = gray > 8;
  const int far_pixels = cv::countNonZero(far);
  std::printf("  window against the still: mean |diff| %.3f, largest %.0f, pixels > 8: %d\n",
              MeanDifference(window, reference), largest, far_pixels);
  // Measured (Mesa llvmpipe, Xvfb): mean 0.14, 0.49 % of the pixels more than 8 levels off, all
  // on edges (the window's framebuffer and the offscreen buffer antialias edges differently).
  EXPECT_LT(MeanDifference(window, reference), 0.5);
  EXPECT_LE(far_pixels, 640 * 360 / 100);  // at most 1 % of the pixels more than 8 levels off

  ASSERT_EQ(viewer.Key("Escape"), 0);
  EXPECT_NE(viewer.WaitFor("view: quit"), "") << viewer.output();
  EXPECT_EQ(viewer.Wait(), 0) << viewer.output();  // the user quit: not an error
}

TEST(ViewCommand, KeysAndMouseDriveTheRunAndTheView) {
  if (!HaveXTools()) GTEST_SKIP() << "Xvfb, xwd or xdotool missing (scripts/install-deps.sh)";
  const TempFolder folder;
  const fs::path run = folder / "run";
  ViewerSession viewer(folder,
                       "--window 640x360 --no-overlay --real-time-factor 1 "
                       "--set objects.labels=FAULTY,NON_FAULTY --out " +
                           run.string());
  ASSERT_NE(viewer.WaitFor("view: window open"), "") << viewer.output();
  viewer.Focus();

  // space: paused; simulated time stands still however long the window stays paused
  ASSERT_EQ(viewer.Key("space"), 0);
  const std::string paused = viewer.WaitFor("view: paused");
  ASSERT_NE(paused, "") << viewer.output();
  const double t0 = TimeOf(paused);
  const cv::Mat free_view = viewer.Screenshot();

  // ] and [: the real-time factor doubles and halves, the time still t0
  ASSERT_EQ(viewer.Key("bracketright"), 0);
  std::string line = viewer.WaitFor("view: real-time factor");
  EXPECT_EQ(line.rfind("view: real-time factor x2 at", 0), 0u) << line;
  EXPECT_EQ(TimeOf(line), t0) << line;
  ASSERT_EQ(viewer.Key("bracketleft bracketleft"), 0);
  EXPECT_EQ(viewer.WaitFor("view: real-time factor").rfind("view: real-time factor x1 at", 0), 0u);
  line = viewer.WaitFor("view: real-time factor");
  EXPECT_EQ(line.rfind("view: real-time factor x0.5 at", 0), 0u) << line;
  EXPECT_EQ(TimeOf(line), t0) << line;

  // right arrow: one physics step, then still again
  const double timestep = Timestep();
  ASSERT_EQ(viewer.Key("Right"), 0);
  line = viewer.WaitFor("view: stepped");
  EXPECT_NEAR(TimeOf(line), t0 + timestep, 1e-6) << line;
  ASSERT_EQ(viewer.Key("Right"), 0);
  line = viewer.WaitFor("view: stepped");
  const double t1 = TimeOf(line);
  EXPECT_NEAR(t1, t0 + 2 * timestep, 1e-6) << line;

  // the mouse: a left drag turns the free camera, the wheel zooms; the picture changes
  ASSERT_EQ(viewer.Xdo("mousemove --window " + viewer.window() +
                       " 320 180 mousedown 1 mousemove --window " + viewer.window() +
                       " 420 200 mouseup 1"),
            0);
  line = viewer.WaitFor("view: free camera");
  ASSERT_NE(line, "") << viewer.output();
  EXPECT_EQ(TimeOf(line), t1);
  EXPECT_EQ(line.find("azimuth 90.0 "), std::string::npos) << line;  // turned from the default
  const cv::Mat turned = viewer.Screenshot();
  EXPECT_GT(MeanDifference(turned, free_view), 2.0);
  ASSERT_EQ(viewer.Xdo("click 4"), 0);  // the wheel
  const std::string zoomed = viewer.WaitFor("view: free camera");
  const auto distance = [](const std::string& l) {
    return std::stod(l.substr(l.find("distance ") + 9));
  };
  EXPECT_NE(distance(zoomed), distance(line)) << zoomed << "\n" << line;  // MuJoCo's wheel zoom
  EXPECT_GT(MeanDifference(viewer.Screenshot(), turned), 1.0);

  // c: the next camera (the model's first), another picture
  ASSERT_EQ(viewer.Key("c"), 0);
  line = viewer.WaitFor("view: camera");
  EXPECT_EQ(line.rfind("view: camera overview at", 0), 0u) << line;
  const cv::Mat overview = viewer.Screenshot();
  EXPECT_GT(MeanDifference(overview, turned), 2.0);

  // o: the overlay, drawn over the top left of the same view
  ASSERT_EQ(viewer.Key("o"), 0);
  EXPECT_EQ(viewer.WaitFor("view: overlay").rfind("view: overlay on at", 0), 0u);
  const cv::Mat with_overlay = viewer.Screenshot();
  const cv::Rect panel(0, 0, 200, 100), below(0, 260, 640, 60);
  EXPECT_GT(MeanDifference(with_overlay(panel), overview(panel)), 5.0);
  EXPECT_LT(MeanDifference(with_overlay(below), overview(below)), 0.5);

  // space again: the run goes on (the next status is later than t1); Esc ends it
  ASSERT_EQ(viewer.Key("space"), 0);
  EXPECT_EQ(TimeOf(viewer.WaitFor("view: resumed")), t1);
  double later = t1;
  while (later <= t1 + 0.1) {  // waits on the run itself: o toggles, each reports its time
    ASSERT_EQ(viewer.Key("o"), 0);
    const std::string toggled = viewer.WaitFor("view: overlay");
    ASSERT_NE(toggled, "") << viewer.output();
    later = TimeOf(toggled);
  }
  ASSERT_EQ(viewer.Key("Escape"), 0);
  line = viewer.WaitFor("view: quit");
  ASSERT_NE(line, "") << viewer.output();
  const double t_end = TimeOf(line);
  EXPECT_GE(t_end, later);
  EXPECT_EQ(viewer.Wait(), 0) << viewer.output();  // the user quit: not an error

  // the run folder, written as far as it got
  const nlohmann::json summary = nlohmann::json::parse(ReadFile(run / "summary.json"));
  EXPECT_EQ(summary.dump().find("stopped by the observer") != std::string::npos, true)
      << summary.dump();
  const std::string events = ReadFile(run / "events.jsonl");
  ASSERT_FALSE(events.empty());
  const std::size_t last = events.rfind('\n', events.size() - 2);
  const nlohmann::json last_event =
      nlohmann::json::parse(events.substr(last == std::string::npos ? 0 : last + 1));
  EXPECT_LE(last_event.at("t").get<double>(), t_end + 1e-9) << last_event.dump();
}

}  // namespace
}  // namespace conchrc::app::video
