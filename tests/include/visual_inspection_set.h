// Test helper: a seeded set of wooden cylinders with or without surface defects
// (twin::GenerateSurfaceTexture), each seen in several views of the inspection rotation under a
// random pose and lighting (cylinder_view.h), for the visual defect mode's tests and evaluation.
#pragma once

#include <cstdint>
#include <numbers>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <vector>

#include "tests/include/cylinder_view.h"
#include "twin/surface_texture.h"

namespace conchrc::testing {

struct VisualObjectViews {
  std::uint64_t seed = 0;
  twin::SurfaceTexture surface;
  std::vector<cv::Mat> views;  // BGR
};

struct VisualSetOptions {
  int views = 6;  // evenly spaced over one turn, random start
  cv::Size image_size{640, 480};
  double focal_px = 700.0;  // at 640 px wide; scaled with the width
  double defect_probability = 0.5;
  double noise_sigma = 2.0;   // grey levels
  double min_severity = 0.6;  // defect contrast drawn in [min_severity, 1]
};

// One object of the set: texture from `seed`, views with a pose and lighting drawn from `seed`.
inline VisualObjectViews MakeVisualObject(std::uint64_t seed, const VisualSetOptions& o = {}) {
  std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ULL + 17);
  auto uniform = [&rng](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  VisualObjectViews out;
  out.seed = seed;
  twin::SurfaceTextureSpec spec = twin::RandomSurfaceSpec(seed, o.defect_probability, 512, 272);
  spec.min_severity = o.min_severity;
  out.surface = twin::GenerateSurfaceTexture(spec, seed);
  CylinderViewParams p;
  p.image_size = o.image_size;
  p.focal_px = o.focal_px * o.image_size.width / 640.0;
  p.distance_m = uniform(0.2, 0.3);
  p.tilt_rad = uniform(-0.15, 0.15);
  p.roll_rad = uniform(-0.15, 0.15);
  p.offset_px = {uniform(-0.06, 0.06) * o.image_size.width,
                 uniform(-0.05, 0.05) * o.image_size.height};
  p.light_dir = {uniform(-0.6, 0.6), uniform(-0.8, -0.2), -1.0};
  p.ambient = uniform(0.25, 0.45);
  p.diffuse = uniform(0.55, 0.8);
  const double level = uniform(0.75, 1.15);
  p.colour_gain = {level * uniform(0.92, 1.08), level * uniform(0.92, 1.08),
                   level * uniform(0.92, 1.08)};
  // a grey or bluish table / backdrop (blue >= red keeps it off the wood hues)
  const double red = uniform(40.0, 120.0);
  p.background = cv::Scalar(red + uniform(0.0, 40.0), red + uniform(0.0, 30.0), red);
  const double start = uniform(0.0, 2.0 * std::numbers::pi);
  const double blur = uniform(0.0, 0.7);
  for (int k = 0; k < o.views; ++k) {
    p.spin_rad = start + 2.0 * std::numbers::pi * k / o.views;
    cv::Mat view = RenderCylinderView(out.surface.image, p);
    if (blur > 0.05) cv::GaussianBlur(view, view, cv::Size(0, 0), blur);
    cv::Mat noise(view.size(), CV_16SC3);
    cv::RNG noise_rng(seed * 31 + k);  // not cv::theRNG(): views must not depend on history
    noise_rng.fill(noise, cv::RNG::NORMAL, 0.0, o.noise_sigma);
    cv::Mat noisy;
    view.convertTo(noisy, CV_16SC3);
    noisy += noise;
    noisy.convertTo(view, CV_8UC3);
    out.views.push_back(view);
  }
  return out;
}

}  // namespace conchrc::testing
