// The encoders that need OpenCV's videoio and imgcodecs and FFmpeg's libraries (MP4 video, still
// images), behind a shared module, libconchrc_codecs.so (app/video/codecs.cc), that the process
// opens only when it first encodes.
//
// Why a module: those libraries and their ~210 dependent shared objects (FFmpeg's codecs, GDAL,
// GStreamer) cost about 58 MB of resident memory as soon as they are loaded, which for a linked
// library is at every start of `conchrc`, the default run included, which encodes nothing
// (docs/benchmarks.md, issue 19). Linked into the module instead, they are loaded by
// `conchrc run --video FILE.mp4` and `conchrc render` only. Raw rgb24 video and the twin's PNG
// textures (libpng, twin/tag_texture.h) need no module.
//
// The module is the one built beside the executable (its absolute path is compiled in:
// CodecModulePath()); it is opened once per process (thread-safe) and never closed.
#ifndef CONCHRC_APP_VIDEO_CODEC_MODULE_H_
#define CONCHRC_APP_VIDEO_CODEC_MODULE_H_

#include <filesystem>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace conchrc::app::video {

// An MP4 file being written, frame by frame.
class Mp4Encoder {
 public:
  virtual ~Mp4Encoder() = default;
  // Encodes one CV_8UC3 BGR frame of the opened size. Throws std::runtime_error when the encoder
  // or the disk refuses.
  virtual void Write(const cv::Mat& bgr) = 0;
  // Writes the rest and closes the file; idempotent. Throws std::runtime_error on failure.
  // Destroyed without Finish(), the file is left as far as written (the caller removes it).
  virtual void Finish() = 0;
  // "avc1" (H.264) or "mp4v" (MPEG-4 part 2, OpenCV's fallback when there is no libx264)
  virtual const std::string& codec() const = 0;
};

struct Mp4Settings {
  int width = 0, height = 0;  // even, positive
  double fps = 0.0;           // > 0
  std::string preset;         // x264's speed preset (kH264Presets)
  int crf = 23;               // x264's constant rate factor, 0..51
  std::string label;          // how warnings on stderr name the output, e.g. "--video run.mp4"
};

// What the module provides (the table its entry point conchrc_codecs() returns).
struct Codecs {
  // Creates the MP4 file `path`: H.264 through FFmpeg's libx264 at the preset (H264Encoder) when
  // libavcodec has it, else OpenCV's FFmpeg back end (avc1 at x264's default preset, else mp4v),
  // with a warning on stderr naming the codec used. Throws std::runtime_error saying why when no
  // encoder can be opened (the file is then removed).
  std::unique_ptr<Mp4Encoder> (*open_mp4)(const std::filesystem::path& path,
                                          const Mp4Settings& settings);
  // The bytes of an 8-bit BGR or grey image in the format of `extension` (".png", ".jpg",
  // ".ppm": OpenCV's imencode with its default settings). Throws std::runtime_error when OpenCV
  // cannot encode it.
  std::vector<unsigned char> (*encode_image)(const std::string& extension, const cv::Mat& image);
};

// The module's path (next to the `conchrc` executable in the build tree).
std::filesystem::path CodecModulePath();

// The module's table, loading it on the first call. Throws std::runtime_error naming the module
// and the loader's reason when it cannot be opened.
const Codecs& LoadCodecs();

}  // namespace conchrc::app::video

// The module's one exported symbol (looked up by name in LoadCodecs).
extern "C" const conchrc::app::video::Codecs* conchrc_codecs();

#endif  // CONCHRC_APP_VIDEO_CODEC_MODULE_H_
