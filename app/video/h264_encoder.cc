#include "app/video/h264_encoder.h"

#include <algorithm>
#include <opencv2/imgproc.hpp>
#include <system_error>

extern "C" {
#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/imgutils.h>
#include <libavutil/log.h>
#include <libavutil/opt.h>
}

namespace conchrc::app::video {
namespace {

std::string AvError(int code) {
  char text[AV_ERROR_MAX_STRING_SIZE] = {0};
  av_strerror(code, text, sizeof text);
  return text;
}

}  // namespace

struct H264Encoder::Av {
  AVFormatContext* format = nullptr;
  AVCodecContext* codec = nullptr;
  AVStream* stream = nullptr;
  AVFrame* frame = nullptr;
  AVPacket* packet = nullptr;
  bool header_written = false;

  ~Av() {
    av_packet_free(&packet);
    av_frame_free(&frame);
    avcodec_free_context(&codec);
    if (format != nullptr) {
      if (format->pb != nullptr) avio_closep(&format->pb);
      avformat_free_context(format);
    }
  }
};

bool H264Encoder::Available() { return avcodec_find_encoder_by_name("libx264") != nullptr; }

H264Encoder::H264Encoder(const std::filesystem::path& path, int width, int height, double fps,
                         const std::string& preset, int crf)
    : path_(path), width_(width), height_(height), av_(std::make_unique<Av>()) {
  const auto fail = [&](const std::string& what, int code) {
    av_.reset();
    std::error_code error;
    std::filesystem::remove(path_, error);
    throw std::runtime_error("H.264 encoder for " + path_.string() + ": " + what +
                             (code != 0 ? " (" + AvError(code) + ")" : std::string()));
  };
  if (width <= 0 || height <= 0 || width % 2 != 0 || height % 2 != 0 || !(fps > 0.0)) {
    fail("expected an even positive size and a positive frame rate", 0);
  }
  if (std::find(kH264Presets.begin(), kH264Presets.end(), preset) == kH264Presets.end()) {
    fail("unknown x264 preset '" + preset + "'", 0);
  }
  // x264 reports its settings at AV_LOG_INFO: keep stderr for the progress line and warnings
  if (av_log_get_level() > AV_LOG_WARNING) av_log_set_level(AV_LOG_WARNING);
  const AVCodec* x264 = avcodec_find_encoder_by_name("libx264");
  if (x264 == nullptr) fail("FFmpeg's libavcodec has no libx264 encoder", 0);
  int code = avformat_alloc_output_context2(&av_->format, nullptr, "mp4", path_.c_str());
  if (code < 0) fail("cannot make an MP4 muxer", code);
  av_->stream = avformat_new_stream(av_->format, nullptr);
  av_->codec = avcodec_alloc_context3(x264);
  if (av_->stream == nullptr || av_->codec == nullptr) fail("out of memory", 0);

  const AVRational rate = av_d2q(fps, 1000000);
  AVCodecContext* c = av_->codec;
  c->width = width;
  c->height = height;
  c->pix_fmt = AV_PIX_FMT_YUV420P;
  c->time_base = av_inv_q(rate);
  c->framerate = rate;
  c->color_range = AVCOL_RANGE_MPEG;
  c->colorspace = AVCOL_SPC_SMPTE170M;  // BT.601, OpenCV's conversion in Write
  c->thread_count = 1;                  // see the header
  if (av_->format->oformat->flags & AVFMT_GLOBALHEADER) c->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
  av_opt_set(c->priv_data, "preset", preset.c_str(), 0);
  av_opt_set_double(c->priv_data, "crf", std::clamp(crf, 0, 51), 0);
  code = avcodec_open2(c, x264, nullptr);
  if (code < 0) fail("cannot open libx264", code);
  code = avcodec_parameters_from_context(av_->stream->codecpar, c);
  if (code < 0) fail("cannot describe the stream", code);
  av_->stream->time_base = c->time_base;
  av_->stream->avg_frame_rate = rate;
  av_->stream->r_frame_rate = rate;

  av_->frame = av_frame_alloc();
  av_->packet = av_packet_alloc();
  if (av_->frame == nullptr || av_->packet == nullptr) fail("out of memory", 0);
  av_->frame->format = c->pix_fmt;
  av_->frame->width = width;
  av_->frame->height = height;
  code = av_frame_get_buffer(av_->frame, 0);
  if (code < 0) fail("cannot allocate a frame", code);
  code = avio_open(&av_->format->pb, path_.c_str(), AVIO_FLAG_WRITE);
  if (code < 0) fail("cannot create the file", code);
  code = avformat_write_header(av_->format, nullptr);
  if (code < 0) fail("cannot write the MP4 header", code);
  av_->header_written = true;
}

H264Encoder::~H264Encoder() = default;

void H264Encoder::Write(const cv::Mat& bgr) {
  if (finished_ || !av_) throw std::logic_error("H264Encoder::Write after Finish");
  if (bgr.cols != width_ || bgr.rows != height_ || bgr.type() != CV_8UC3) {
    throw std::logic_error("H264Encoder::Write: a frame of the wrong size or type");
  }
  int code = av_frame_make_writable(av_->frame);
  if (code < 0) throw std::runtime_error("H.264 encoder: frame not writable: " + AvError(code));
  // BGR -> YUV 4:2:0 (I420: Y, then U, then V planes; BT.601 limited range, each chroma sample
  // the mean of a 2x2 block) by OpenCV, then into the encoder's planes, which may have padded rows
  cv::cvtColor(bgr, yuv_, cv::COLOR_BGR2YUV_I420);
  const unsigned char* plane = yuv_.data;
  for (int p = 0; p < 3; ++p) {
    const int width = p == 0 ? width_ : width_ / 2, height = p == 0 ? height_ : height_ / 2;
    for (int y = 0; y < height; ++y, plane += width) {
      std::copy_n(plane, width, av_->frame->data[p] + y * av_->frame->linesize[p]);
    }
  }
  av_->frame->pts = next_pts_++;
  code = avcodec_send_frame(av_->codec, av_->frame);
  if (code < 0) {
    throw std::runtime_error("H.264 encoder for " + path_.string() + ": " + AvError(code));
  }
  Drain(false);
}

void H264Encoder::Drain(bool flushing) {
  while (true) {
    int code = avcodec_receive_packet(av_->codec, av_->packet);
    if (code == AVERROR(EAGAIN) || (flushing && code == AVERROR_EOF)) return;
    if (code < 0) {
      throw std::runtime_error("H.264 encoder for " + path_.string() + ": " + AvError(code));
    }
    av_packet_rescale_ts(av_->packet, av_->codec->time_base, av_->stream->time_base);
    av_->packet->stream_index = av_->stream->index;
    code = av_interleaved_write_frame(av_->format, av_->packet);  // takes the packet's data
    if (code < 0) {
      throw std::runtime_error("cannot write " + path_.string() + ": " + AvError(code) +
                               " (disk full?)");
    }
  }
}

void H264Encoder::Finish() {
  if (finished_) return;
  finished_ = true;
  int code = avcodec_send_frame(av_->codec, nullptr);  // flush: the frames x264 holds back
  if (code < 0) {
    throw std::runtime_error("H.264 encoder for " + path_.string() + ": " + AvError(code));
  }
  Drain(true);
  code = av_write_trailer(av_->format);
  if (code < 0) throw std::runtime_error("cannot finish " + path_.string() + ": " + AvError(code));
  code = avio_closep(&av_->format->pb);
  if (code < 0) throw std::runtime_error("cannot close " + path_.string() + ": " + AvError(code));
}

}  // namespace conchrc::app::video
