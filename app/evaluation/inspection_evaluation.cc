#include "app/evaluation/inspection_evaluation.h"

#include <time.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <random>
#include <set>
#include <span>
#include <stdexcept>
#include <string_view>

#include "app/scenario/object_mask.h"
#include "perception/output_file.h"
#include "twin/egl_context.h"
#include "twin/offscreen_renderer.h"
#include "twin/tag_texture.h"

namespace conchrc::app {

using twin::AssembledCell;
using twin::Cell;
using twin::CellConfig;
using twin::CylinderCubeFaces;
using twin::EglContext;
using twin::EncodePng;
using twin::Frame;
using twin::GenerateSurfaceTexture;
using twin::LoadModel;
using twin::MakeData;
using twin::MakeTagTexture;
using twin::MjDataPtr;
using twin::MjModelPtr;
using twin::OffscreenRenderer;
using twin::RandomSurfaceSpec;
using twin::SurfaceDefect;
using twin::SurfaceDefectKind;
using twin::SurfaceTexture;
using twin::SurfaceTextureSpec;
using twin::TagTextureSpec;
using twin::Vfs;

namespace {

// A saved view (libpng, twin/tag_texture.h), written all or nothing.
void WritePng(const std::string& path, const cv::Mat& image) {
  const std::vector<unsigned char> png = EncodePng(image);
  perception::WriteFileAtomically(
      path, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()),
      /*create_folders=*/false);
}

constexpr int kBatch = 32;  // the cell's object limit (cell_config.cc)
constexpr const char* kFaceNames[] = {"px", "nx", "py", "ny", "pz", "nz"};  // as cell.cc names

double ThreadCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
}

double Since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

// Seed of object n: splitmix64 of (seed, n), so objects do not depend on each other.
std::uint64_t ObjectSeed(std::uint64_t seed, int n) {
  std::uint64_t z = seed * 0x9E3779B97F4A7C15ULL + static_cast<std::uint64_t>(n) + 1;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

void Check(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("inspection evaluation: " + what);
}

// Why a tag view read or not, from the geometry the evaluation knows (see EvaluatedView).
std::string ViewReason(const perception::InspectionView& view, const EvaluatedView& record,
                       bool object_seen) {
  char buffer[160];
  if (!view.labels.empty()) return "read (" + view.method + ")";
  if (!object_seen) return "object not in the view";
  if (record.tag_off_deg > 40.0) {
    std::snprintf(buffer, sizeof(buffer), "no tag faces the camera (nearest %.0f deg off)",
                  record.tag_off_deg);
  } else if (record.module_px < 2.0) {
    std::snprintf(buffer, sizeof(buffer), "modules too small (%.1f px)", record.module_px);
  } else {
    std::snprintf(buffer, sizeof(buffer),
                  "tag %.0f deg off not decoded (module %.1f px, sharpness %.0f, %d scans)",
                  record.tag_off_deg, record.module_px, record.sharpness, view.attempts);
  }
  return buffer;
}

double Sharpness(const cv::Mat& bgr, const cv::Mat& mask) {
  cv::Mat grey, laplacian;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  cv::Laplacian(grey, laplacian, CV_64F);
  cv::Scalar mean, sd;
  cv::meanStdDev(laplacian, mean, sd, mask.empty() ? cv::noArray() : cv::InputArray(mask));
  return sd[0] * sd[0];
}

struct PlannedObject {
  EvaluatedObject record;
  std::vector<double> tag_phi;  // tag mode: the tags' centre angles (twin::TagLayout)
  double module_m = 0.0;
  cv::Mat surface;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  Eigen::Vector3d tilt_axis = Eigen::Vector3d::UnitX();
  double tilt = 0.0;
  double start_spin = 0.0;
};

PlannedObject PlanObject(const CellConfig& cell, const InspectionEvaluationConfig& config, int n,
                         std::uint64_t seed) {
  PlannedObject plan;
  plan.record.index = n;
  plan.record.seed = ObjectSeed(seed, n);
  std::mt19937_64 rng(plan.record.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double radius = cell.objects.radius;
  const double height = cell.objects.height;
  if (config.mode == perception::InspectionMode::kVisual) {
    const int h = std::max(64, static_cast<int>(std::lround(config.texture_width * height /
                                                            (2 * std::numbers::pi * radius))));
    SurfaceTextureSpec spec =
        RandomSurfaceSpec(plan.record.seed, config.defect_probability, config.texture_width, h);
    spec.min_severity = config.min_severity;
    spec.max_severity = config.max_severity;
    SurfaceTexture texture = GenerateSurfaceTexture(spec, plan.record.seed);
    plan.record.truth = texture.faulty() ? perception::InspectionLabel::kFaulty
                                         : perception::InspectionLabel::kNonFaulty;
    plan.record.defects = texture.defects;
    plan.surface = texture.image;
  } else {
    static const char* const kPayloads[] = {"FAULTY", "NON_FAULTY", "NA"};
    const int label = std::min(2, static_cast<int>(3.0 * unit(rng)));
    plan.record.truth = static_cast<perception::InspectionLabel>(label);
    TagTextureSpec spec;
    spec.payload = kPayloads[label];
    spec.radius_m = radius;
    spec.height_m = height;
    spec.wood_seed = plan.record.seed;
    plan.surface = MakeTagTexture(spec);
    const twin::TagLayout layout = twin::DescribeTagLayout(spec);
    plan.tag_phi = layout.centre_phi_rad;
    plan.module_m = layout.module_m;
  }
  plan.start_spin = 2.0 * std::numbers::pi * unit(rng);
  const double direction = 2.0 * std::numbers::pi * unit(rng);
  plan.tilt_axis = Eigen::Vector3d(std::cos(direction), std::sin(direction), 0.0);
  plan.tilt = config.max_tilt_rad * unit(rng);
  for (int i = 0; i < 3; ++i) plan.offset[i] = config.max_offset_m * (2.0 * unit(rng) - 1.0);
  return plan;
}

void SetFreePose(const mjModel& m, mjData* d, int joint, const Eigen::Vector3d& p,
                 const Eigen::Quaterniond& q) {
  const int adr = m.jnt_qposadr[joint];
  d->qpos[adr + 0] = p.x();
  d->qpos[adr + 1] = p.y();
  d->qpos[adr + 2] = p.z();
  d->qpos[adr + 3] = q.w();
  d->qpos[adr + 4] = q.x();
  d->qpos[adr + 5] = q.y();
  d->qpos[adr + 6] = q.z();
}

}  // namespace

MjModelPtr CompileWithObjectSurfaces(const Cell& cell, const std::map<int, cv::Mat>& surfaces,
                                     int face_size) {
  std::set<int> replaced_objects;
  std::map<std::string, std::vector<unsigned char>> files;
  for (const auto& [object, image] : surfaces) {
    Check(object >= 0 && object < static_cast<int>(cell.objects().size()),
          "no object " + std::to_string(object) + " in the cell (" +
              std::to_string(cell.objects().size()) + " objects)");
    Check(!image.empty() && image.type() == CV_8UC3,
          "the surface of object " + std::to_string(object) + " must be an 8-bit BGR image");
    const std::array<cv::Mat, 6> faces = CylinderCubeFaces(image, face_size);
    for (int f = 0; f < 6; ++f) {
      const std::string file =
          cell.objects()[static_cast<std::size_t>(object)].name + "_" + kFaceNames[f] + ".png";
      files[file] = EncodePng(faces[static_cast<std::size_t>(f)]);
    }
    replaced_objects.insert(object);
  }
  // the others' faces as the cell makes them (the replaced ones are not encoded for nothing)
  const AssembledCell assembled = cell.Assemble(replaced_objects);
  files.insert(assembled.assets.begin(), assembled.assets.end());
  Vfs vfs;
  for (const auto& [name, bytes] : files) {
    vfs.AddFile(name, std::as_bytes(std::span<const unsigned char>(bytes.data(), bytes.size())));
  }
  vfs.AddFile("cell.xml", assembled.mjcf);
  return LoadModel(vfs, "cell.xml", cell.config().source + " (object surfaces replaced)");
}

int InspectionEvaluation::correct() const {
  return confusion[0][0] + confusion[1][1] + confusion[2][2];
}

double InspectionEvaluation::accuracy() const {
  return objects.empty() ? 0.0 : static_cast<double>(correct()) / objects.size();
}

double InspectionEvaluation::na_rate() const {
  const int not_na =
      static_cast<int>(objects.size()) - confusion[2][0] - confusion[2][1] - confusion[2][2];
  return not_na <= 0 ? 0.0 : static_cast<double>(confusion[0][2] + confusion[1][2]) / not_na;
}

InspectionEvaluation EvaluateInspection(
    const CellConfig& cell_config, const InspectionEvaluationConfig& config, int objects,
    std::uint64_t seed, const std::function<void(const EvaluatedObject&)>& progress) {
  Check(objects >= 1, "objects must be >= 1, got " + std::to_string(objects));
  Check(config.views >= 1 && config.views <= 36,
        "views must be in 1..36, got " + std::to_string(config.views));
  Check(config.distance_m > 0.0, "distance_m must be > 0");
  Check(config.max_tilt_rad >= 0.0 && config.max_tilt_rad < 0.8,
        "max_tilt_rad must be in [0, 0.8)");
  Check(config.max_offset_m >= 0.0 && config.max_offset_m < 0.2,
        "max_offset_m must be in [0, 0.2)");
  Check(config.defect_probability >= 0.0 && config.defect_probability <= 1.0,
        "defect_probability must be in [0, 1]");
  Check(config.texture_width >= 64, "texture_width must be >= 64");
  Check(config.min_severity > 0.0 && config.min_severity <= config.max_severity &&
            config.max_severity <= 1.0,
        "min_severity and max_severity must satisfy 0 < min_severity <= max_severity <= 1");
  perception::DefectInspectorConfig inspector_config = config.inspector;
  inspector_config.mode = config.mode;
  inspector_config.max_views = config.views;
  if (config.known_aspect) {
    inspector_config.visual.object_aspect =
        cell_config.objects.height / (2.0 * cell_config.objects.radius);
  }
  Check(config.depth_band_m > 0.0, "depth_band_m must be > 0");
  perception::DefectInspector inspector(inspector_config);
  if (!config.save_views_dir.empty()) std::filesystem::create_directories(config.save_views_dir);

  CellConfig batch_config = cell_config;
  batch_config.objects.count = std::min(kBatch, objects);
  batch_config.objects.labels.assign(static_cast<std::size_t>(batch_config.objects.count),
                                     perception::InspectionLabel::kNonFaulty);  // replaced below
  // 32 objects do not fit the warehouse at the scenario's separation; they never stand there
  batch_config.objects.min_separation = std::min(batch_config.objects.min_separation, 0.08);
  const Cell cell = Cell::Build(batch_config);
  const int camera = cell.CameraId(config.camera);
  if (camera < 0) {
    std::string names;
    for (const std::string& n : cell.CameraNames()) names += (names.empty() ? "" : ", ") + n;
    throw std::invalid_argument("inspection evaluation: camera '" + config.camera +
                                "' not in the cell (cameras: " + names + ")");
  }

  InspectionEvaluation out;
  EglContext context;
  for (int first = 0; first < objects; first += kBatch) {
    const int count = std::min(kBatch, objects - first);
    std::vector<PlannedObject> plans;
    std::map<int, cv::Mat> surfaces;
    for (int i = 0; i < count; ++i) {
      plans.push_back(PlanObject(cell_config, config, first + i, seed));
      surfaces[i] = plans.back().surface;
    }
    const MjModelPtr model = CompileWithObjectSurfaces(cell, surfaces);
    const MjDataPtr data = MakeData(*model, cell.home_key());
    mj_forward(model.get(), data.get());
    const Eigen::Vector3d camera_position(data->cam_xpos + 3 * camera);
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> camera_rotation(
        data->cam_xmat + 9 * camera);
    // MuJoCo cameras look along their -z axis
    const Eigen::Vector3d inspection_point =
        camera_position - config.distance_m * camera_rotation.col(2);
    // the object's frame as the right arm presents it: +z (its top) along the camera's right,
    // +x towards the camera (control/execution_manager.cc, the kInspection pose)
    Eigen::Matrix3d presented = Eigen::Matrix3d::Identity();
    if (config.presentation == Presentation::kScenario) {
      presented.col(0) = camera_rotation.col(2);
      presented.col(1) = -camera_rotation.col(1);
      presented.col(2) = camera_rotation.col(0);
    }
    const Eigen::Quaterniond presented_q(presented);
    OffscreenRenderer renderer(context, *model);
    renderer.CheckSize(config.width, config.height);
    // park every object of the batch out of sight (below the floor, far from the camera)
    for (int i = 0; i < static_cast<int>(cell.objects().size()); ++i) {
      SetFreePose(*model, data.get(), cell.objects()[static_cast<std::size_t>(i)].joint,
                  Eigen::Vector3d(10.0 + i, -10.0, -5.0), Eigen::Quaterniond::Identity());
    }
    for (int i = 0; i < count; ++i) {
      PlannedObject& plan = plans[static_cast<std::size_t>(i)];
      const int joint = cell.objects()[static_cast<std::size_t>(i)].joint;
      inspector.Reset();
      for (int k = 0; k < config.views && !inspector.Done(); ++k) {
        const double spin = plan.start_spin + 2.0 * std::numbers::pi * k / config.views;
        // the tilt axis lies in the object's xy plane, so it tilts the object's axis
        const Eigen::Quaterniond q =
            presented_q * Eigen::Quaterniond(Eigen::AngleAxisd(plan.tilt, plan.tilt_axis)) *
            Eigen::Quaterniond(Eigen::AngleAxisd(spin, Eigen::Vector3d::UnitZ()));
        SetFreePose(*model, data.get(), joint, inspection_point + plan.offset, q);
        mj_forward(model.get(), data.get());
        const auto render_start = std::chrono::steady_clock::now();
        const Frame frame = renderer.RenderCameraId(data.get(), camera, config.width, config.height,
                                                    config.depth_mask);
        out.render_ms.push_back(Since(render_start));
        // the scenario's presentation gets the scenario's mask (app/scenario/object_mask.h)
        const cv::Mat mask =
            !config.depth_mask ? cv::Mat()
            : config.presentation == Presentation::kScenario
                ? PresentedObjectMask(frame, config.distance_m,
                                      config.mode == perception::InspectionMode::kTag)
                : DepthBandMask(frame.depth, config.distance_m, config.depth_band_m);
        const double cpu_start = ThreadCpuMs();
        const auto classify_start = std::chrono::steady_clock::now();
        const perception::InspectionView& view = inspector.AddView(frame.bgr, k, mask);
        out.classify_ms.push_back(Since(classify_start));
        out.classify_cpu_ms.push_back(ThreadCpuMs() - cpu_start);
        ++out.views;
        if (config.mode == perception::InspectionMode::kTag) {
          EvaluatedView record;
          record.index = k;
          // the camera's direction in the object's frame: the tag nearest it about the axis
          const Eigen::Vector3d to_camera =
              q.inverse() * (camera_position - (inspection_point + plan.offset));
          const double camera_phi = std::atan2(to_camera.y(), to_camera.x());
          record.tag_off_deg = 180.0;
          for (const double phi : plan.tag_phi) {
            const double off = std::remainder(phi - camera_phi, 2.0 * std::numbers::pi);
            record.tag_off_deg =
                std::min(record.tag_off_deg, std::abs(off) * 180.0 / std::numbers::pi);
          }
          const double focal_px =
              0.5 * config.height /
              std::tan(0.5 * model->cam_fovy[camera] * std::numbers::pi / 180.0);
          record.module_px = plan.module_m * focal_px / config.distance_m;
          const bool seen = mask.empty() || cv::countNonZero(mask) > 0;
          record.sharpness = Sharpness(frame.bgr, mask);
          if (!view.labels.empty()) record.label = perception::ToString(view.labels.front());
          record.reason = ViewReason(view, record, seen);
          plan.record.views.push_back(std::move(record));
        }
        if (!config.save_views_dir.empty()) {
          const std::string name = config.save_views_dir + "/object_" +
                                   std::to_string(plan.record.index) + "_view_" + std::to_string(k);
          WritePng(name + ".png", frame.bgr);
          // the mask the inspector was given, so a saved view can be judged again as it was
          if (!mask.empty()) WritePng(name + "_mask.png", mask);
        }
      }
      // back out of sight for the next object
      SetFreePose(*model, data.get(), joint, Eigen::Vector3d(10.0 + i, -10.0, -5.0),
                  Eigen::Quaterniond::Identity());
      plan.record.result = inspector.Result();
      const int truth = static_cast<int>(plan.record.truth);
      const int answer = static_cast<int>(plan.record.result.label);
      ++out.confusion[static_cast<std::size_t>(truth)][static_cast<std::size_t>(answer)];
      if (plan.record.truth == perception::InspectionLabel::kFaulty &&
          !plan.record.defects.empty()) {
        std::vector<SurfaceDefectKind> kinds;
        for (const SurfaceDefect& d : plan.record.defects) {
          if (std::find(kinds.begin(), kinds.end(), d.kind) == kinds.end()) kinds.push_back(d.kind);
        }
        for (SurfaceDefectKind kind : kinds) {
          auto& counts = out.by_kind[kind];
          ++counts[0];
          if (answer == truth) ++counts[1];
        }
      }
      out.objects.push_back(plan.record);
      if (progress) progress(out.objects.back());
    }
  }
  return out;
}

}  // namespace conchrc::app
