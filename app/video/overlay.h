// The overlay on every video frame and in the viewer: what the run is doing, from its events.
//
// OverlayState follows the event stream (docs/scenario.md): each agent's current action (from
// action_started to its action_finished), the nodes of G1 (the youBot's graphs) and G2 (Baxter's
// and the operator's) reached so far (the parent nodes of the solved arcs: the scenario logs
// arc_solved; SetGraphs gives the arcs' parents), the last inspection result and confidence, the
// last gesture and whether it was recognised, and the last injected fault. DrawOverlay draws it
// with OpenCV on a BGR frame, scaled to the frame's height so that it reads at 640x360 and larger.
#ifndef CONCHRC_APP_VIDEO_OVERLAY_H_
#define CONCHRC_APP_VIDEO_OVERLAY_H_

#include <map>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "planning/model.h"

namespace conchrc::app::video {

class OverlayState {
 public:
  // agent -> its action now ("" when idle); the five agents of report::kAgents always present
  std::map<std::string, std::string> actions;
  std::vector<std::string> g1_nodes, g2_nodes;  // node_met names in order, "graph: node"
  std::string inspection;                       // e.g. "object 1: faulty (0.93)"
  std::string gesture;                          // e.g. "pick_up: recognised"
  std::string fault;                            // e.g. "dropped (youbot_arm, object 0) at 41.2 s"
  int objects = 0;                              // from run_started
  int objects_done = 0;                         // roots of G2's object graphs reached

  OverlayState();
  // The run's graphs (the model the scenario loads from its graph file): which node each solved
  // arc reaches. Without it the overlay shows the solved arcs' names instead.
  void SetGraphs(const planning::Model& model);
  // Updates the state with one recorded event (any type; unknown types are ignored).
  void Apply(const nlohmann::json& event);

 private:
  struct Reached {
    std::string node;
    bool object_root = false;  // the root of a G2 graph of one object
  };
  std::map<std::string, Reached> arc_parent_;  // "graph\narc" -> its parent node
};

// The BGR colour an action has in timeline.svg (report::ActionColour).
cv::Scalar ActionBgr(const std::string& action);

// Draws `state` at simulated time `time` [s] on `frame` (CV_8UC3 BGR, modified in place).
void DrawOverlay(cv::Mat& frame, const OverlayState& state, double time);

}  // namespace conchrc::app::video

#endif  // CONCHRC_APP_VIDEO_OVERLAY_H_
