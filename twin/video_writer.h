// Records a simulation as video: frames rendered from a model camera at a fixed rate in
// simulated time, so the video plays back at real-time speed whatever the wall-clock speed of
// the simulation was.
//
// Outputs, chosen by the path:
//   *.avi   Motion-JPEG (fourcc MJPG) through OpenCV's VideoWriter,
//   *.mp4   MPEG-4 part 2 (fourcc mp4v) through OpenCV's VideoWriter (FFmpeg backend),
//   no extension: a folder of numbered PNG frames (frame_000000.png, ...), lossless.
// Nothing half-written is left behind: frames go to "<stem>.partial<ext>" and are renamed to the
// requested path by Close() (or by the destructor, unless an exception is unwinding, in which case
// the partial output is deleted). An existing file or folder at the path is replaced on Close().
//
// Threads: uses an OffscreenRenderer, hence the thread that owns its OpenGL context.
#ifndef CONCHRC_TWIN_VIDEO_WRITER_H_
#define CONCHRC_TWIN_VIDEO_WRITER_H_

#include <mujoco/mujoco.h>

#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>

#include "twin/offscreen_renderer.h"

namespace conchrc::twin {

// Bad recording settings or an output that cannot be opened (user input: exit code 2).
class VideoError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct VideoConfig {
  std::string camera;  // model camera name; required
  int width = 640;     // pixels; at most the model's offscreen buffer (offwidth)
  int height = 480;    // pixels; at most offheight
  double fps = 30.0;   // frames per simulated second, in (0, 1000]
};

class VideoWriter {
 public:
  // Validates `config` against the renderer's model (camera name, size) and opens the output.
  // Throws UnknownCameraError, RenderSizeError or VideoError. `renderer` must outlive this.
  VideoWriter(OffscreenRenderer& renderer, const std::filesystem::path& path,
              const VideoConfig& config);
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;

  // Call after each physics step (and once before the first): writes the frames whose times
  // k / fps (k = 0, 1, ...) data->time has reached. If one step crossed several frame times the
  // current state is written for each of them, so frame k always stands for time k / fps.
  // Returns the number of frames written by this call. Throws VideoError if a write fails.
  int Update(mjData* data);

  // Finishes the file and moves it to the requested path. Further Update calls throw
  // std::logic_error. Idempotent.
  void Close();

  int frames_written() const { return frames_written_; }
  // Simulated time of the next frame to be written.
  double next_frame_time() const;
  const std::filesystem::path& path() const { return path_; }

 private:
  struct Sink;
  void Discard() noexcept;

  OffscreenRenderer& renderer_;
  std::filesystem::path path_;
  std::filesystem::path partial_path_;
  VideoConfig config_;
  int camera_id_ = -1;
  int frames_written_ = 0;
  bool closed_ = false;
  int uncaught_at_construction_ = 0;  // std::uncaught_exceptions() when constructed
  std::unique_ptr<Sink> sink_;
};

}  // namespace conchrc::twin

#endif  // CONCHRC_TWIN_VIDEO_WRITER_H_
