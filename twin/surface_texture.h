// Procedural wood surface textures for the cell's cylinders, with or without surface defects
// (cracks, knots, stains): the world side of the visual defect mode. Seeded and deterministic.
//
// Texture frame: the image is the unwrapped lateral surface of a cylinder. Column u (0..width-1)
// runs around the circumference (u / width = angle / 2 pi, angle counter-clockwise about the
// cylinder's +z axis seen from above, from the geom's +x axis); row v (0..height-1) runs down the
// axis, row 0 at the top (z = +half height). The grain runs along the axis (a turned dowel) and
// the texture wraps seamlessly in u (column width-1 continues into column 0).
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace conchrc::twin {

enum class SurfaceDefectKind { kCrack, kKnot, kStain };

// "crack", "knot", "stain".
std::string ToString(SurfaceDefectKind kind);

struct SurfaceDefect {
  SurfaceDefectKind kind = SurfaceDefectKind::kCrack;
  // Bounding box in texture pixels (may cross the u seam: then x + width > texture width).
  cv::Rect box;
  // Centre angle on the circumference, radians in [0, 2 pi).
  double angle_rad = 0.0;
  // Contrast scale in [0, 1]: 1 is a plainly visible defect, small values are faint.
  double severity = 1.0;
};

struct SurfaceTextureSpec {
  int width = 512;   // pixels around the circumference, >= 64
  int height = 256;  // pixels along the axis, >= 64
  // Defects to draw, of these kinds, at random places; empty means a sound (non-faulty) surface.
  std::vector<SurfaceDefectKind> defects;
  // Contrast of the defects, sampled uniformly in [min_severity, max_severity]; both in (0, 1],
  // min_severity <= max_severity (equal: every defect of that one contrast).
  double min_severity = 0.6;
  double max_severity = 1.0;
};

struct SurfaceTexture {
  cv::Mat image;  // CV_8UC3, BGR, height x width
  std::vector<SurfaceDefect> defects;
  bool faulty() const { return !defects.empty(); }
};

// A sound wood surface (grain, growth rings, fibre noise, a per-seed wood tone) plus the requested
// defects. Same spec and seed give the same pixels. Throws std::invalid_argument for sizes below
// 64 or severities outside (0, 1] or min_severity > max_severity.
SurfaceTexture GenerateSurfaceTexture(const SurfaceTextureSpec& spec, std::uint64_t seed);

// A random spec for data sets: with probability `defect_probability` one or two defects of
// random kinds, else none. Deterministic in `seed`.
SurfaceTextureSpec RandomSurfaceSpec(std::uint64_t seed, double defect_probability = 0.5,
                                     int width = 512, int height = 256);

}  // namespace conchrc::twin
