// Evaluation of Product Defect Detection on the twin's own renders: cells whose objects carry
// rendered surface defects (twin/surface_texture.h) or QR tags (twin/tag_texture.h), each object
// presented before the inspection camera as the right arm presents it during `check object
// status`, rendered off-screen (MuJoCo, EGL) and judged by perception::DefectInspector. Gives
// the confusion matrix, the accuracy and the latency per view (render and classification).
//
// Presentation (control/execution_manager.cc, control/knowledge.cc): the right arm grasps the
// object top-down and takes its centre to the inspection point, control::kPresentingDistance
// along the inspection camera's view axis, the gripper pointing along the camera's -right so
// that the object's axis lies across the image (its top end, where the fingers hold it, on the
// image's right) and its side faces the camera; the views turn the wrist (about the object's
// axis) in equal steps of 2 pi / views. Presentation::kScenario reproduces that pose;
// kUpright is the older evaluation's (the axis along world z, which the scenario never shows).
// Each object gets a random start angle, a small tilt of its axis and a small offset from the
// inspection point (grasp and servo errors), drawn from the seed. The gripper itself is not
// rendered (the robot stays at its home pose, out of the view): in the scenario its fingers
// cover the object's top end, away from the tags (a limit of this evaluation).
//
// Objects are rendered in batches of up to 32 (the cell's object limit): per batch the cell's
// assembled MJCF is compiled again with the objects' cube textures replaced
// (CompileWithObjectSurfaces), and one renderer draws the batch. Threads: runs on the calling
// thread, which must be free to make its own EGL context current.
#ifndef CONCHRC_APP_EVALUATION_INSPECTION_EVALUATION_H_
#define CONCHRC_APP_EVALUATION_INSPECTION_EVALUATION_H_

#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "control/knowledge.h"
#include "perception/defect_inspector.h"
#include "twin/cell.h"
#include "twin/mujoco_handles.h"
#include "twin/surface_texture.h"

namespace conchrc::app {

// Compiles `cell`'s assembled MJCF with the lateral surface of object i replaced by
// `surfaces.at(i)` (an unwrapped surface image, CV_8UC3 BGR, in the frame of
// twin/surface_texture.h, e.g. GenerateSurfaceTexture(...).image or MakeTagTexture(...)),
// resampled into the object's six cube faces (CylinderCubeFaces, `face_size` pixels). The model
// has the same bodies, joints and ids as cell.model(). Throws std::invalid_argument for an
// object index the cell does not have or an image of the wrong type.
twin::MjModelPtr CompileWithObjectSurfaces(const twin::Cell& cell,
                                           const std::map<int, cv::Mat>& surfaces,
                                           int face_size = 512);

// How the evaluation holds each object before the camera (see the file comment).
enum class Presentation { kScenario, kUpright };

struct InspectionEvaluationConfig {
  Presentation presentation = Presentation::kScenario;
  perception::InspectionMode mode = perception::InspectionMode::kVisual;
  std::string camera = "inspection_camera";
  int width = 640;  // view size [px], as the scenario renders (scenario_config view_width)
  int height = 480;
  // Distance of the inspection point along the camera's view axis [m]: where the scenario's
  // right arm presents objects (control/knowledge.h; this evaluation used 0.45 until the
  // presenting distance had one home).
  double distance_m = control::kPresentingDistance;
  int views = 6;  // per object, 2 pi / views apart (the scenario's default), 1 .. 36
  // Tilt of the object's axis from upright [rad], uniform in [0, max_tilt_rad] towards a random
  // horizontal direction; offset from the inspection point [m], uniform per axis in
  // [-max_offset_m, max_offset_m].
  double max_tilt_rad = 0.1;
  double max_offset_m = 0.01;
  // Visual mode: probability that an object carries defects (one or two, random kinds:
  // RandomSurfaceSpec), their contrast drawn in [min_severity, max_severity] (equal: one fixed
  // contrast, for a curve of detection against severity).
  double defect_probability = 0.5;
  double min_severity = 0.6;
  double max_severity = 1.0;
  // Surface texture size: width around the circumference; the height follows the object's
  // aspect (height / (2 pi radius)).
  int texture_width = 640;
  // Object mask from the rendered depth (pixels within depth_band_m of the inspection
  // distance), as an RGB-D inspection camera would segment the presented object; without it the
  // inspector segments by wood colour, and the cell's table is wood-coloured too.
  bool depth_mask = true;
  double depth_band_m = 0.15;
  // Tell the inspector the objects' aspect (height / diameter, from the cell), so it models the
  // oblique view from above (VisualDefectConfig::object_aspect); false: side views assumed.
  bool known_aspect = true;
  // The inspector (mode and max_views are overwritten from the fields above).
  perception::DefectInspectorConfig inspector;
  // When non-empty, every view is written there as PNG (object_<n>_view_<k>.png), with the
  // object mask the inspector got (object_<n>_view_<k>_mask.png) when there is one.
  std::string save_views_dir;
};

// One view of an object, and why it read or did not (tag mode).
struct EvaluatedView {
  int index = 0;
  // The angle between the line to the camera and the nearest tag's centre, about the object's
  // axis [deg]: a tag faces the camera at 0, is on the silhouette's edge at 90.
  double tag_off_deg = 0.0;
  // One module of the tag in image pixels at the presenting distance (facing the camera).
  double module_px = 0.0;
  // Variance of the Laplacian of the grey view over the object's mask (focus / blur).
  double sharpness = 0.0;
  std::string label;   // the label read, empty if none
  std::string reason;  // "read (method)", or what the view lacked
};

// One inspected object.
struct EvaluatedObject {
  int index = 0;
  std::uint64_t seed = 0;
  perception::InspectionLabel truth = perception::InspectionLabel::kNonFaulty;
  std::vector<twin::SurfaceDefect> defects;  // visual mode
  perception::InspectionResult result;
  std::vector<EvaluatedView> views;  // tag mode: every view taken
};

struct InspectionEvaluation {
  // confusion[truth][answer], indices perception::InspectionLabel (faulty, non_faulty, na);
  // in visual mode the truth is never na.
  std::array<std::array<int, 3>, 3> confusion{};
  std::vector<EvaluatedObject> objects;
  int views = 0;                        // rendered and classified
  std::vector<double> render_ms;        // per view, wall clock
  std::vector<double> classify_ms;      // per view, wall clock (DefectInspector::AddView)
  std::vector<double> classify_cpu_ms;  // per view, this thread's CPU time
  // Faulty objects carrying each defect kind (an object with two kinds counts for both), and
  // how many of them were answered `faulty`.
  std::map<twin::SurfaceDefectKind, std::array<int, 2>> by_kind;  // kind -> {objects, detected}

  int correct() const;      // answer == truth
  double accuracy() const;  // correct / objects
  double na_rate() const;   // answered na when the truth is not na
};

// Renders and classifies `objects` (>= 1) objects. Object n's texture, label and pose are drawn
// from (seed, n) only, so a run with more objects extends a shorter one. `cell_config` is the
// cell to build (objects.count is set by the evaluation). `progress`, when set, is called after
// each object. Throws std::invalid_argument for a bad config (naming the field) or a camera the
// cell does not have.
InspectionEvaluation EvaluateInspection(
    const twin::CellConfig& cell_config, const InspectionEvaluationConfig& config, int objects,
    std::uint64_t seed, const std::function<void(const EvaluatedObject&)>& progress = {});

}  // namespace conchrc::app

#endif  // CONCHRC_APP_EVALUATION_INSPECTION_EVALUATION_H_
