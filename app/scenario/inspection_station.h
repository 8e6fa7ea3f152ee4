// The inspection station: Baxter's head camera and the defect inspector. While the right arm
// presents an object (`check object status`), each settled view is taken from the camera source
// (scenario_loop.h: rendered off-screen in the twin, the robots' image over ROS) and added to
// the inspector, until the inspector is confident (its answer ends the views) or the
// action's views run out; when the action ends done, the object's reading is decided here (with
// the scenario's injected misclassification) and logged as a `perception` event.
#ifndef CONCHRC_APP_SCENARIO_INSPECTION_STATION_H_
#define CONCHRC_APP_SCENARIO_INSPECTION_STATION_H_

#include <memory>
#include <optional>
#include <random>
#include <vector>

#include "app/scenario/operator_agent.h"
#include "app/scenario/scenario_config.h"
#include "app/scenario/scenario_loop.h"
#include "perception/defect_inspector.h"

namespace conchrc::app {

class InspectionStation {
 public:
  // Tag or visual inspection as the cell's objects are (objects.surface), config.views views at
  // most, config.min_confidence. Misclassification draws come from `faults` (kept by
  // reference); views come from `camera`. Keeps references to `cell`, `camera` and `config`.
  InspectionStation(const twin::Cell& cell, CameraSource& camera, const ScenarioConfig& config,
                    std::mt19937_64& faults, EventFn event);
  ~InspectionStation();

  // An inspection of object `object` (0-based) begins: the inspector forgets earlier views.
  void Begin(int object);
  // A settled view `view` of the present inspection (called inside the physics step, kinematics
  // current): renders and classifies it. True when no more views are needed (the inspector is
  // confident, or no inspection is under way); std::nullopt when the camera's image of the view
  // is not there yet (CameraSource::Ready: asked again at the next tick).
  std::optional<bool> TakeView(int view);
  // The inspection of `object` ended done: its reading is decided and logged.
  void Finish(int object);
  // The reading of `object`, once its inspection has finished.
  std::optional<perception::InspectionLabel> reading(int object) const {
    return readings_[static_cast<std::size_t>(object)];
  }
  // Views taken so far (every inspection).
  int views_rendered() const { return views_rendered_; }

 private:
  const twin::Cell& cell_;
  CameraSource& camera_;
  const ScenarioConfig& config_;
  std::mt19937_64& faults_;
  EventFn event_;
  bool visual_ = false;
  double presenting_depth_ = 0.0;  // the object's distance from the camera, m
  std::unique_ptr<perception::DefectInspector> inspector_;
  std::vector<std::optional<perception::InspectionLabel>> readings_;
  int inspecting_ = -1;
  int views_rendered_ = 0;
};

}  // namespace conchrc::app

#endif  // CONCHRC_APP_SCENARIO_INSPECTION_STATION_H_
