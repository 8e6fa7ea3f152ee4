// libconchrc_codecs.so: the encoders behind app/video/codec_module.h, the only code linked to
// OpenCV's videoio and imgcodecs and to FFmpeg's libraries (see that header for why).
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <stdexcept>
#include <system_error>

#include "app/video/codec_module.h"
#include "app/video/h264_encoder.h"

namespace conchrc::app::video {
namespace {

class H264Mp4 final : public Mp4Encoder {
 public:
  H264Mp4(const std::filesystem::path& path, const Mp4Settings& s)
      : encoder_(path, s.width, s.height, s.fps, s.preset, s.crf) {}
  void Write(const cv::Mat& bgr) override { encoder_.Write(bgr); }
  void Finish() override { encoder_.Finish(); }
  const std::string& codec() const override { return codec_; }

 private:
  H264Encoder encoder_;
  const std::string codec_ = "avc1";
};

class OpenCvMp4 final : public Mp4Encoder {
 public:
  OpenCvMp4(const std::filesystem::path& path, const Mp4Settings& s) {
    const cv::Size size(s.width, s.height);
    writer_.open(path.string(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc('a', 'v', 'c', '1'), s.fps,
                 size);
    if (!writer_.isOpened()) {
      codec_ = "mp4v";
      writer_.open(path.string(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc('m', 'p', '4', 'v'),
                   s.fps, size);
      if (writer_.isOpened()) {
        std::cerr << "conchrc: warning: " << s.label
                  << ": OpenCV's FFmpeg has no H.264 encoder (avc1); writing MPEG-4 part 2 (mp4v)"
                  << std::endl;
      }
    }
    if (!writer_.isOpened()) {
      std::error_code error;
      std::filesystem::remove(path, error);
      throw std::runtime_error("OpenCV's FFmpeg back end cannot open " + path.string() +
                               " with H.264 (avc1) or MPEG-4 (mp4v)");
    }
  }
  void Write(const cv::Mat& bgr) override { writer_.write(bgr); }
  void Finish() override { writer_.release(); }
  const std::string& codec() const override { return codec_; }

 private:
  cv::VideoWriter writer_;
  std::string codec_ = "avc1";
};

std::unique_ptr<Mp4Encoder> OpenMp4(const std::filesystem::path& path,
                                    const Mp4Settings& settings) {
  if (H264Encoder::Available()) return std::make_unique<H264Mp4>(path, settings);
  std::cerr << "conchrc: warning: " << settings.label
            << ": FFmpeg's libavcodec has no libx264; trying OpenCV's FFmpeg back end (x264's "
               "default preset, --video-preset ignored)"
            << std::endl;
  return std::make_unique<OpenCvMp4>(path, settings);
}

std::vector<unsigned char> EncodeImage(const std::string& extension, const cv::Mat& image) {
  std::vector<unsigned char> bytes;
  if (!cv::imencode(extension, image, bytes)) {
    throw std::runtime_error("cannot encode the image as " + extension);
  }
  return bytes;
}

constexpr Codecs kCodecs{&OpenMp4, &EncodeImage};

}  // namespace
}  // namespace conchrc::app::video

extern "C" __attribute__((visibility("default"))) const conchrc::app::video::Codecs*
conchrc_codecs() {
  return &conchrc::app::video::kCodecs;
}
