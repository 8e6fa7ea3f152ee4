#include "app/video/frame_sink.h"

#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <system_error>

#include "app/report/event_log.h"
#include "app/video/video_options.h"

namespace conchrc::app::video {

namespace fs = std::filesystem;

FrameSink::FrameSink(fs::path path, bool raw, int width, int height, double fps, bool threaded,
                     const std::string& preset, int crf)
    : path_(std::move(path)),
      raw_(raw),
      width_(width),
      height_(height),
      fps_(fps),
      preset_(preset),
      crf_(crf) {
  Open();
  if (threaded) worker_ = std::thread([this] { Work(); });
}

void FrameSink::Open() {
  partial_ =
      path_.parent_path() / (path_.stem().string() + ".partial" + path_.extension().string());
  std::error_code error;
  fs::remove(partial_, error);  // left by a killed earlier run
  if (raw_) {
    codec_ = "rgb24";
    file_ = std::fopen(partial_.c_str(), "wb");
    if (file_ == nullptr) {
      throw VideoOptionError("--video " + path_.string() + ": cannot create " + partial_.string());
    }
    return;
  }
  const std::string label = "--video " + path_.string();
  try {
    mp4_ = LoadCodecs().open_mp4(partial_, {width_, height_, fps_, preset_, crf_, label});
  } catch (const std::runtime_error& e) {
    throw VideoOptionError(label + ": " + e.what());
  }
  codec_ = mp4_->codec();
}

FrameSink::~FrameSink() {
  if (!closed_) Discard();
}

void FrameSink::Write(const cv::Mat& bgr) {
  if (closed_) throw std::logic_error("FrameSink::Write after Close for " + path_.string());
  if (bgr.cols != width_ || bgr.rows != height_ || bgr.type() != CV_8UC3) {
    throw std::logic_error("FrameSink::Write: frame of the wrong size or type for " +
                           path_.string());
  }
  ++frames_;
  if (!worker_.joinable()) {
    Encode(bgr);
    return;
  }
  cv::Mat copy;
  {
    std::unique_lock lock(mutex_);
    changed_.wait(lock, [this] { return queue_.size() < kQueueDepth || error_; });
    if (error_) std::rethrow_exception(error_);
    if (!spare_.empty()) {
      copy = std::move(spare_.back());
      spare_.pop_back();
    }
  }
  bgr.copyTo(copy);  // reuses the spare buffer (same size and type)
  {
    std::lock_guard lock(mutex_);
    queue_.push_back(std::move(copy));
  }
  changed_.notify_all();
}

void FrameSink::Work() {
  while (true) {
    cv::Mat frame;
    {
      std::unique_lock lock(mutex_);
      changed_.wait(lock, [this] { return !queue_.empty() || stopping_; });
      if (queue_.empty()) return;  // stopping, and every frame encoded
      frame = std::move(queue_.front());
      queue_.pop_front();
    }
    bool failed = false;
    {
      std::lock_guard lock(mutex_);
      failed = static_cast<bool>(error_);
    }
    if (!failed) {  // after an error the frames are dropped: Write and Close throw it
      try {
        Encode(frame);
      } catch (...) {
        std::lock_guard lock(mutex_);
        error_ = std::current_exception();
      }
    }
    {
      std::lock_guard lock(mutex_);
      spare_.push_back(std::move(frame));
    }
    changed_.notify_all();
  }
}

void FrameSink::StopWorker() noexcept {
  if (!worker_.joinable()) return;
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  changed_.notify_all();
  worker_.join();
}

void FrameSink::Encode(const cv::Mat& bgr) {
  if (raw_) {
    cv::cvtColor(bgr, rgb_, cv::COLOR_BGR2RGB);
    const std::size_t bytes = rgb_.total() * rgb_.elemSize();
    if (std::fwrite(rgb_.data, 1, bytes, file_) != bytes) {
      throw std::runtime_error("--video " + path_.string() + ": cannot write " + partial_.string() +
                               " (disk full?)");
    }
  } else {
    mp4_->Write(bgr);
  }
}

void FrameSink::Close() {
  if (closed_) return;
  StopWorker();  // every frame written so far encoded
  if (error_) {
    Discard();
    std::rethrow_exception(error_);
  }
  closed_ = true;
  bool ok = true;
  if (raw_) {
    ok = std::fclose(file_) == 0;
    file_ = nullptr;
  } else {
    try {
      mp4_->Finish();
    } catch (const std::runtime_error&) {
      ok = false;
    }
    mp4_.reset();
  }
  std::error_code error;
  if (ok) fs::rename(partial_, path_, error);
  if (!ok || error) {
    fs::remove(partial_, error);
    throw std::runtime_error("--video " + path_.string() + ": cannot finish " + partial_.string());
  }
  if (raw_) {
    const nlohmann::json header = {
        {"format", "rgb24"},
        {"width", width_},
        {"height", height_},
        {"fps", fps_},
        {"frames", frames_},
        {"frame_bytes", 3LL * width_ * height_},
        {"ffmpeg", "ffmpeg -f rawvideo -pix_fmt rgb24 -s " + std::to_string(width_) + "x" +
                       std::to_string(height_) + " -r " + report::FormatJson(fps_, -1, 3) + " -i " +
                       path_.filename().string() + " -pix_fmt yuv420p out.mp4"}};
    const fs::path header_path = path_.string() + ".json";
    const fs::path header_partial = path_.string() + ".partial.json";
    {
      std::ofstream out(header_partial, std::ios::binary);
      out << report::FormatJson(header, 2, 3) << "\n";
      ok = static_cast<bool>(out);
    }
    if (ok) fs::rename(header_partial, header_path, error);
    if (!ok || error) {
      fs::remove(header_partial, error);
      throw std::runtime_error("--video " + path_.string() + ": cannot write " +
                               header_path.string());
    }
  }
}

void FrameSink::Discard() noexcept {
  StopWorker();
  closed_ = true;
  if (file_ != nullptr) std::fclose(file_);
  file_ = nullptr;
  mp4_.reset();
  std::error_code error;
  fs::remove(partial_, error);
}

}  // namespace conchrc::app::video
