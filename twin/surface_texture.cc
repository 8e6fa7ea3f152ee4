#include "twin/surface_texture.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <random>
#include <stdexcept>

namespace conchrc::twin {
namespace {

using Rng = std::mt19937_64;

double Uniform(Rng& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

// Smooth zero-mean noise of unit-ish amplitude, periodic in x (columns): a random grid of
// grid_w x grid_h values, tiled three times across, bicubically enlarged, middle third kept.
cv::Mat PeriodicNoise(Rng& rng, int width, int height, int grid_w, int grid_h) {
  cv::Mat grid(grid_h, grid_w, CV_32F);
  std::normal_distribution<float> normal(0.0f, 1.0f);
  for (int r = 0; r < grid_h; ++r) {
    for (int c = 0; c < grid_w; ++c) grid.at<float>(r, c) = normal(rng);
  }
  cv::Mat tiled;
  cv::hconcat(std::vector<cv::Mat>{grid, grid, grid}, tiled);
  cv::Mat big;
  cv::resize(tiled, big, cv::Size(3 * width, height), 0, 0, cv::INTER_CUBIC);
  return big(cv::Rect(width, 0, width, height)).clone();
}

// Fractal sum of periodic noise octaves (coarse to fine, halving the amplitude).
cv::Mat PeriodicFbm(Rng& rng, int width, int height, int grid_w, int grid_h, int octaves) {
  cv::Mat sum = cv::Mat::zeros(height, width, CV_32F);
  float amplitude = 1.0f;
  for (int o = 0; o < octaves; ++o) {
    sum += amplitude * PeriodicNoise(rng, width, height, grid_w << o, std::max(2, grid_h << o));
    amplitude *= 0.5f;
  }
  return sum;
}

// Folds a mask drawn on a canvas three textures wide (texture in the middle third) back onto the
// texture, so defects drawn across the u seam wrap around the cylinder.
cv::Mat FoldSeam(const cv::Mat& wide, int width) {
  cv::Mat out =
      cv::max(wide(cv::Rect(0, 0, width, wide.rows)), wide(cv::Rect(width, 0, width, wide.rows)));
  return cv::max(out, wide(cv::Rect(2 * width, 0, width, wide.rows)));
}

struct DrawnDefect {
  cv::Mat mask;  // CV_32F on the wide canvas, values in [0, 1]
  cv::Rect box;  // on the wide canvas
};

DrawnDefect DrawCrack(Rng& rng, int width, int height, double scale) {
  cv::Mat wide = cv::Mat::zeros(height, 3 * width, CV_32F);
  const double length = Uniform(rng, 0.3, 0.7) * height;
  double u = width + Uniform(rng, 0.0, width);
  double v = Uniform(rng, 0.0, height - length);
  double drift = Uniform(rng, -0.15, 0.15);
  std::vector<cv::Point> path{cv::Point(static_cast<int>(u), static_cast<int>(v))};
  // a random walk roughly along the grain (the axis), with sideways kinks
  for (double travelled = 0.0; travelled < length; travelled += 2.0) {
    drift = std::clamp(drift + Uniform(rng, -0.12, 0.12), -0.5, 0.5);
    u += 2.0 * drift;
    v += 2.0;
    path.emplace_back(static_cast<int>(std::lround(u)), static_cast<int>(std::lround(v)));
  }
  const int thickness = std::max(1, static_cast<int>(std::lround(Uniform(rng, 1.5, 3.0) * scale)));
  cv::polylines(wide, path, false, cv::Scalar(1.0), thickness, cv::LINE_AA);
  cv::Mat halo;
  cv::GaussianBlur(wide, halo, cv::Size(0, 0), 2.5 * scale);
  wide = cv::max(wide, 0.35 * halo / std::max(1e-6, cv::norm(halo, cv::NORM_INF)));
  return {wide, cv::boundingRect(path) + cv::Size(thickness, thickness)};
}

DrawnDefect DrawKnot(Rng& rng, int width, int height, double /*scale*/) {
  cv::Mat wide = cv::Mat::zeros(height, 3 * width, CV_32F);
  const double a = Uniform(rng, 0.025, 0.05) * width;  // half-width around the circumference
  const double b = a * Uniform(rng, 1.3, 2.0);         // half-length along the grain
  const double cu = width + Uniform(rng, 0.0, width);
  const double cv_ = Uniform(rng, b + 2.0, height - b - 2.0);
  const double ring_phase = Uniform(rng, 0.0, 2.0 * std::numbers::pi);
  const cv::Rect box(static_cast<int>(cu - 1.4 * a), static_cast<int>(cv_ - 1.4 * b),
                     static_cast<int>(2.8 * a) + 1, static_cast<int>(2.8 * b) + 1);
  const cv::Rect clipped = box & cv::Rect(0, 0, wide.cols, wide.rows);
  for (int r = clipped.y; r < clipped.y + clipped.height; ++r) {
    for (int c = clipped.x; c < clipped.x + clipped.width; ++c) {
      const double d = std::hypot((c - cu) / a, (r - cv_) / b);
      // dark core with concentric growth rings, fading out over the rim
      double value = 0.0;
      if (d < 1.0) {
        value = 0.75 - 0.25 * d + 0.15 * std::sin(d * 14.0 + ring_phase);
      } else if (d < 1.4) {
        value = 0.5 * (1.4 - d) / 0.4;
      }
      wide.at<float>(r, c) = static_cast<float>(std::clamp(value, 0.0, 1.0));
    }
  }
  return {wide, clipped};
}

DrawnDefect DrawStain(Rng& rng, int width, int height, double /*scale*/) {
  cv::Mat wide = cv::Mat::zeros(height, 3 * width, CV_32F);
  const double radius = Uniform(rng, 0.06, 0.12) * std::min(width, height);
  const double cu = width + Uniform(rng, 0.0, width);
  const double cv_ = Uniform(rng, radius, height - radius);
  // irregular outline: the radius wobbles with a few random harmonics of the polar angle
  double harmonics[4][2];
  for (auto& h : harmonics) {
    h[0] = Uniform(rng, 0.0, 0.12);
    h[1] = Uniform(rng, 0.0, 2.0 * std::numbers::pi);
  }
  const cv::Rect box(static_cast<int>(cu - 1.6 * radius), static_cast<int>(cv_ - 1.6 * radius),
                     static_cast<int>(3.2 * radius) + 1, static_cast<int>(3.2 * radius) + 1);
  const cv::Rect clipped = box & cv::Rect(0, 0, wide.cols, wide.rows);
  for (int r = clipped.y; r < clipped.y + clipped.height; ++r) {
    for (int c = clipped.x; c < clipped.x + clipped.width; ++c) {
      const double theta = std::atan2(r - cv_, c - cu);
      double edge = 1.0;
      for (int k = 0; k < 4; ++k)
        edge += harmonics[k][0] * std::sin((k + 2) * theta + harmonics[k][1]);
      const double d = std::hypot(c - cu, r - cv_) / (radius * edge);
      // soft-edged blotch, slightly darker towards its rim (dried liquid)
      double value = 0.0;
      if (d < 1.0) {
        value = 0.8 + 0.2 * d;
      } else if (d < 1.25) {
        value = (1.25 - d) / 0.25;
      }
      wide.at<float>(r, c) = static_cast<float>(value);
    }
  }
  return {wide, clipped};
}

}  // namespace

std::string ToString(SurfaceDefectKind kind) {
  switch (kind) {
    case SurfaceDefectKind::kCrack:
      return "crack";
    case SurfaceDefectKind::kKnot:
      return "knot";
    case SurfaceDefectKind::kStain:
      return "stain";
  }
  return "unknown";
}

SurfaceTexture GenerateSurfaceTexture(const SurfaceTextureSpec& spec, std::uint64_t seed) {
  if (spec.width < 64 || spec.height < 64) {
    throw std::invalid_argument("GenerateSurfaceTexture: width and height must be >= 64, got " +
                                std::to_string(spec.width) + "x" + std::to_string(spec.height));
  }
  if (!(spec.min_severity > 0.0 && spec.min_severity <= spec.max_severity &&
        spec.max_severity <= 1.0)) {
    throw std::invalid_argument(
        "GenerateSurfaceTexture: expected 0 < min_severity <= max_severity <= 1, got " +
        std::to_string(spec.min_severity) + " and " + std::to_string(spec.max_severity));
  }
  Rng rng(seed);
  const int w = spec.width;
  const int h = spec.height;
  const double scale = w / 512.0;

  // wood tone: light beech to darker pine, one per seed
  const double red = Uniform(rng, 185.0, 225.0);
  const cv::Vec3f base(static_cast<float>(red * Uniform(rng, 0.42, 0.55)),
                       static_cast<float>(red * Uniform(rng, 0.68, 0.78)), static_cast<float>(red));

  // growth rings cut lengthwise: dark latewood bands along the axis, warped by smooth noise;
  // an integer band count keeps the texture periodic around the circumference
  const cv::Mat warp = PeriodicFbm(rng, w, h, 6, 3, 3);
  const int bands = static_cast<int>(Uniform(rng, 12.0, 28.0));
  const double warp_amplitude = Uniform(rng, 0.02, 0.05) * w;
  const double band_contrast = Uniform(rng, 0.08, 0.14);
  // fibres: fine noise stretched along the grain
  const cv::Mat fibre = PeriodicNoise(rng, w, h, w / 2, std::max(4, h / 24));
  const cv::Mat tone = PeriodicFbm(rng, w, h, 3, 2, 2);

  cv::Mat shade(h, w, CV_32F);
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) {
      const double x = (c + warp_amplitude * warp.at<float>(r, c)) / w;
      const double s = 0.5 + 0.5 * std::sin(2.0 * std::numbers::pi * bands * x);
      const double band = s * s * s * s;
      shade.at<float>(r, c) = static_cast<float>(
          1.0 - band_contrast * band - 0.025 * fibre.at<float>(r, c) + 0.03 * tone.at<float>(r, c));
    }
  }
  cv::Mat image(h, w, CV_32FC3);
  for (int r = 0; r < h; ++r) {
    for (int c = 0; c < w; ++c) image.at<cv::Vec3f>(r, c) = base * shade.at<float>(r, c);
  }

  SurfaceTexture out;
  for (SurfaceDefectKind kind : spec.defects) {
    // one draw either way, so the default range gives the pixels it always gave
    const double severity = Uniform(rng, spec.min_severity, spec.max_severity);
    DrawnDefect drawn;
    switch (kind) {
      case SurfaceDefectKind::kCrack:
        drawn = DrawCrack(rng, w, h, scale);
        break;
      case SurfaceDefectKind::kKnot:
        drawn = DrawKnot(rng, w, h, scale);
        break;
      case SurfaceDefectKind::kStain:
        drawn = DrawStain(rng, w, h, scale);
        break;
    }
    const cv::Mat mask = FoldSeam(drawn.mask, w);
    for (int r = 0; r < h; ++r) {
      for (int c = 0; c < w; ++c) {
        const float m = static_cast<float>(severity) * mask.at<float>(r, c);
        if (m <= 0.0f) continue;
        cv::Vec3f& px = image.at<cv::Vec3f>(r, c);
        if (kind == SurfaceDefectKind::kStain) {
          // a greyish dark blotch: darker and less saturated than the wood
          const float grey = (px[0] + px[1] + px[2]) / 3.0f;
          const cv::Vec3f stain = 0.55f * (0.5f * px + 0.5f * cv::Vec3f(grey, grey, grey));
          px = (1.0f - m) * px + m * stain;
        } else if (kind == SurfaceDefectKind::kKnot) {
          // knots are dark reddish brown
          px = cv::Vec3f(px[0] * (1.0f - 0.75f * m), px[1] * (1.0f - 0.70f * m),
                         px[2] * (1.0f - 0.55f * m));
        } else {
          px *= 1.0f - 0.8f * m;  // a crack is an almost black gap
        }
      }
    }
    SurfaceDefect defect;
    defect.kind = kind;
    defect.severity = severity;
    defect.box = drawn.box;
    defect.box.x = ((defect.box.x - w) % w + w) % w;
    defect.angle_rad =
        2.0 * std::numbers::pi * std::fmod((defect.box.x + 0.5 * defect.box.width) / w, 1.0);
    out.defects.push_back(defect);
  }
  image.convertTo(out.image, CV_8UC3);
  return out;
}

SurfaceTextureSpec RandomSurfaceSpec(std::uint64_t seed, double defect_probability, int width,
                                     int height) {
  Rng rng(seed ^ 0x5eedf00dULL);
  SurfaceTextureSpec spec;
  spec.width = width;
  spec.height = height;
  if (Uniform(rng, 0.0, 1.0) < defect_probability) {
    const int count = Uniform(rng, 0.0, 1.0) < 0.7 ? 1 : 2;
    for (int i = 0; i < count; ++i) {
      spec.defects.push_back(
          static_cast<SurfaceDefectKind>(std::min(2, static_cast<int>(Uniform(rng, 0.0, 3.0)))));
    }
  }
  return spec;
}

}  // namespace conchrc::twin
