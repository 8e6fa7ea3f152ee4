// Test helper: a synthetic camera view of a textured cylinder, by ray casting every pixel through
// a pinhole camera and sampling the texture with cv::remap, so the curvature, foreshortening and
// shading are real. Used by the perception and twin tests and by the perception benchmark.
//
// Camera frame: OpenCV's (x right, y down, z forward), principal point at the image centre.
// The cylinder's axis points up in the image at tilt = roll = 0; its object frame has +z along
// the axis (up) and, at spin 0, +x towards the camera: the texture column u = 0 (angle 0) faces
// the camera. Spinning by `spin_rad` (counter-clockwise seen from the top) brings the texture
// angle -spin_rad to the front.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace conchrc::testing {

struct CylinderViewParams {
  cv::Size image_size{640, 480};
  double focal_px = 700.0;
  double radius_m = 0.03;
  double height_m = 0.10;
  double distance_m = 0.25;         // camera centre to the cylinder centre, along the optical axis
  double spin_rad = 0.0;            // rotation about the cylinder's own axis
  double tilt_rad = 0.0;            // top of the axis tipped away from the camera (about image x)
  double roll_rad = 0.0;            // axis rotated in the image plane (about the optical axis)
  cv::Point2d offset_px{0.0, 0.0};  // image position of the centre relative to the image centre
  cv::Vec3d light_dir{0.3, -0.6, -1.0};  // towards the light, camera frame (need not be unit)
  double ambient = 0.35;
  double diffuse = 0.75;
  cv::Vec3d colour_gain{1.0, 1.0, 1.0};  // B, G, R multipliers (lighting colour and level)
  cv::Scalar background{70, 80, 90};     // BGR
};

namespace internal {

struct Frame {
  cv::Vec3d centre;
  cv::Matx33d rotation;  // columns: object x, y, z in the camera frame
};

inline Frame MakeFrame(const CylinderViewParams& p) {
  const double ct = std::cos(p.tilt_rad), st = std::sin(p.tilt_rad);
  const double cr = std::cos(p.roll_rad), sr = std::sin(p.roll_rad);
  const double cs = std::cos(p.spin_rad), ss = std::sin(p.spin_rad);
  // camera-frame rotation: tilt about x, then roll about z
  const cv::Matx33d tilt(1, 0, 0, 0, ct, -st, 0, st, ct);
  const cv::Matx33d roll(cr, -sr, 0, sr, cr, 0, 0, 0, 1);
  const cv::Matx33d cam = roll * tilt;
  const cv::Vec3d up = cam * cv::Vec3d(0, -1, 0);
  const cv::Vec3d toward = cam * cv::Vec3d(0, 0, -1);
  const cv::Vec3d side = up.cross(toward);
  const cv::Vec3d ox = cs * toward + ss * side;
  const cv::Vec3d oy = -ss * toward + cs * side;
  Frame f;
  f.rotation = cv::Matx33d(ox[0], oy[0], up[0], ox[1], oy[1], up[1], ox[2], oy[2], up[2]);
  f.centre = cv::Vec3d(p.offset_px.x * p.distance_m / p.focal_px,
                       p.offset_px.y * p.distance_m / p.focal_px, p.distance_m);
  return f;
}

// For every pixel: whether the ray hits the cylinder, the hit in object coordinates and the
// Lambert shading factor. Calls sample(row, col, hit_obj, on_cap) for each hit pixel.
template <typename Sample>
cv::Mat CastRays(const CylinderViewParams& p, Sample&& sample) {
  const Frame f = MakeFrame(p);
  const double r = p.radius_m;
  const double hh = 0.5 * p.height_m;
  const cv::Vec3d light = cv::normalize(p.light_dir);
  cv::Mat shade(p.image_size, CV_32F, cv::Scalar(-1.0f));
  const cv::Vec3d origin = f.rotation.t() * (-f.centre);
  const double cx = 0.5 * p.image_size.width, cy = 0.5 * p.image_size.height;
  for (int row = 0; row < p.image_size.height; ++row) {
    for (int col = 0; col < p.image_size.width; ++col) {
      const cv::Vec3d ray((col + 0.5 - cx) / p.focal_px, (row + 0.5 - cy) / p.focal_px, 1.0);
      const cv::Vec3d d = f.rotation.t() * ray;
      double best = 1e30;
      cv::Vec3d hit, normal;
      bool cap = false;
      // lateral surface: (ox + t dx)^2 + (oy + t dy)^2 = r^2, nearest root
      const double a = d[0] * d[0] + d[1] * d[1];
      const double b = 2.0 * (origin[0] * d[0] + origin[1] * d[1]);
      const double c = origin[0] * origin[0] + origin[1] * origin[1] - r * r;
      const double disc = b * b - 4.0 * a * c;
      if (a > 1e-12 && disc >= 0.0) {
        const double t = (-b - std::sqrt(disc)) / (2.0 * a);
        const cv::Vec3d q = origin + t * d;
        if (t > 0.0 && std::abs(q[2]) <= hh) {
          best = t;
          hit = q;
          normal = cv::Vec3d(q[0] / r, q[1] / r, 0.0);
        }
      }
      // caps
      for (double zc : {hh, -hh}) {
        if (std::abs(d[2]) < 1e-12) continue;
        const double t = (zc - origin[2]) / d[2];
        const cv::Vec3d q = origin + t * d;
        if (t > 0.0 && t < best && q[0] * q[0] + q[1] * q[1] <= r * r) {
          best = t;
          hit = q;
          normal = cv::Vec3d(0, 0, zc > 0 ? 1.0 : -1.0);
          cap = true;
        }
      }
      if (best >= 1e30) continue;
      const cv::Vec3d n_cam = f.rotation * normal;
      const double lambert = std::max(0.0, n_cam.dot(light));
      shade.at<float>(row, col) = static_cast<float>(p.ambient + p.diffuse * lambert);
      sample(row, col, hit, cap);
    }
  }
  return shade;
}

inline cv::Mat Compose(const cv::Mat& texture, const cv::Mat& map_u, const cv::Mat& map_v,
                       const cv::Mat& shade, const CylinderViewParams& p, int border) {
  cv::Mat sampled;
  cv::remap(texture, sampled, map_u, map_v, cv::INTER_LINEAR, border);
  cv::Mat out(p.image_size, CV_8UC3, p.background);
  for (int row = 0; row < out.rows; ++row) {
    for (int col = 0; col < out.cols; ++col) {
      const float s = shade.at<float>(row, col);
      if (s < 0.0f) continue;
      const cv::Vec3b t = sampled.at<cv::Vec3b>(row, col);
      cv::Vec3b& o = out.at<cv::Vec3b>(row, col);
      for (int k = 0; k < 3; ++k) o[k] = cv::saturate_cast<uchar>(t[k] * s * p.colour_gain[k]);
    }
  }
  return out;
}

}  // namespace internal

// A view of a cylinder carrying an unwrapped lateral-surface texture (column u = angle / 2 pi *
// width counter-clockwise from object +x, row 0 at the top), as twin/tag_texture.h describes.
inline cv::Mat RenderCylinderView(const cv::Mat& unwrapped, const CylinderViewParams& p) {
  cv::Mat map_u(p.image_size, CV_32F, cv::Scalar(0.0f));
  cv::Mat map_v(p.image_size, CV_32F, cv::Scalar(0.0f));
  const double w = unwrapped.cols, h = unwrapped.rows, hh = 0.5 * p.height_m;
  const cv::Mat shade = internal::CastRays(p, [&](int row, int col, const cv::Vec3d& q, bool cap) {
    double phi = std::atan2(q[1], q[0]);
    if (phi < 0.0) phi += 2.0 * std::numbers::pi;
    const double z_unit = cap ? (q[2] > 0 ? 1.0 : -1.0) : q[2] / hh;
    map_u.at<float>(row, col) = static_cast<float>(phi / (2.0 * std::numbers::pi) * w - 0.5);
    map_v.at<float>(row, col) =
        static_cast<float>(std::clamp((1.0 - z_unit) / 2.0 * h - 0.5, 0.0, h - 1.0));
  });
  return internal::Compose(unwrapped, map_u, map_v, shade, p, cv::BORDER_WRAP);
}

// A view of a primitive cylinder carrying a cube texture, sampled the way MuJoCo 2.2.2 does it:
// texgen (s, t, r) = unit-cylinder object coordinates (x / r, y / r, z / half height), then
// OpenGL's cube face selection. Faces in MuJoCo's order +X, -X, +Y, -Y, +Z, -Z, equal and square.
inline cv::Mat RenderCylinderViewCube(const std::array<cv::Mat, 6>& faces,
                                      const CylinderViewParams& p) {
  const int n = faces[0].cols;
  cv::Mat stacked;
  cv::vconcat(std::vector<cv::Mat>(faces.begin(), faces.end()), stacked);
  cv::Mat map_u(p.image_size, CV_32F, cv::Scalar(0.0f));
  cv::Mat map_v(p.image_size, CV_32F, cv::Scalar(0.0f));
  const double hh = 0.5 * p.height_m;
  const cv::Mat shade = internal::CastRays(p, [&](int row, int col, const cv::Vec3d& q, bool) {
    const double x = q[0] / p.radius_m, y = q[1] / p.radius_m, z = q[2] / hh;
    const double ax = std::abs(x), ay = std::abs(y), az = std::abs(z);
    int face = 0;
    double sc = 0.0, tc = 0.0, ma = 1.0;
    if (ax >= ay && ax >= az) {
      face = x > 0 ? 0 : 1;
      ma = ax;
      sc = x > 0 ? -z : z;
      tc = -y;
    } else if (ay >= az) {
      face = y > 0 ? 2 : 3;
      ma = ay;
      sc = x;
      tc = y > 0 ? z : -z;
    } else {
      face = z > 0 ? 4 : 5;
      ma = az;
      sc = z > 0 ? x : -x;
      tc = -y;
    }
    const double s = 0.5 * (sc / ma + 1.0), t = 0.5 * (tc / ma + 1.0);
    map_u.at<float>(row, col) = static_cast<float>(std::clamp(s * n - 0.5, 0.0, n - 1.0));
    map_v.at<float>(row, col) =
        static_cast<float>(face * n + std::clamp(t * n - 0.5, 0.0, n - 1.0));
  });
  return internal::Compose(stacked, map_u, map_v, shade, p, cv::BORDER_REPLICATE);
}

}  // namespace conchrc::testing
