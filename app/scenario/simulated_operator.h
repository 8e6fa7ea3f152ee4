// The simulated operator agent: the twin's operator body (twin::OperatorModel, a controller in
// the physics loop) performs each planner action as a short sequence of behaviours, and the
// simulated smartwatch on the right wrist (twin::ImuSampler) feeds the gesture recogniser
// (perception::StreamingGestureClassifier), which must recognise the gestures the actions end
// with before they count as done.
//
// Where things are: `OperatorPlan` in simulated_operator.cc turns an OperatorAction into
// behaviours (the operator's behaviour for "take object" is kTakeFromYoubot or kTakeAtStation
// there); a gesture not recognised within scenario.recognition_window is repeated up to
// scenario.gesture_attempts times.
#ifndef CONCHRC_APP_SCENARIO_SIMULATED_OPERATOR_H_
#define CONCHRC_APP_SCENARIO_SIMULATED_OPERATOR_H_

#include <cstdint>
#include <deque>
#include <memory>
#include <random>
#include <vector>

#include "app/scenario/execution_adapter.h"
#include "app/scenario/operator_agent.h"
#include "app/scenario/scenario_config.h"
#include "app/scenario/scenario_loop.h"
#include "perception/gesture_classifier.h"
#include "twin/cell_places.h"
#include "twin/imu_sampler.h"
#include "twin/operator_model.h"

namespace conchrc::app {

class SimulatedOperator final : public OperatorAgent {
 public:
  // Registers the operator's body in `loop` (its controller; welds in the loop's model) with
  // the scenario's variability. Random streams: `body` for the body's draws and deviations,
  // `judgement` for the operator's own calls on na objects, `watch_seed` for the watch's noise.
  // Keeps references to `loop`, `config`, `body` and `judgement`. Throws std::invalid_argument
  // for gesture models that cannot be loaded (config.har_models). Allocates.
  SimulatedOperator(ScenarioLoop& loop, const ScenarioConfig& config, std::mt19937_64& body,
                    std::mt19937_64& judgement, std::uint64_t watch_seed, EventFn event,
                    OperatorFinishFn finish);

  void Start(const OperatorTask& task) override;
  void Advance() override;
  void Sense() override;
  void PollActions() override;
  void PollGestures() override;
  bool idle() const override { return jobs_.empty(); }
  bool hands_full() const override;

 private:
  enum class Gesture { kNone, kPickUp, kPutDown };
  // One behaviour of the body, and the gesture the recogniser must see when it is one.
  struct Step {
    twin::OperatorRequest request;
    Gesture gesture = Gesture::kNone;
    // a take that the body finds out of reach from where it stands becomes a fetch: the
    // operator goes to the object (it fell off the table)
    bool fetch_when_out_of_reach = false;
  };
  struct Job {
    OperatorTask task;
    std::vector<Step> steps;
    std::size_t next = 0;
    int running_id = -1;
    int attempt = 1;
    double started = 0.0;
    // a gesture waiting for its recognition
    bool checking = false;
    double gesture_start = 0.0, deadline = 0.0;
  };
  static const char* GestureName(Gesture gesture);

  std::vector<Step> OperatorPlan(const OperatorTask& task);
  bool JudgesFaulty(int object);
  Eigen::Vector3d FreeTableSpot(int object) const;
  double ObjectSpeed(int index) const;
  void FinishFront(bool done, const std::string& reason);

  ScenarioLoop& loop_;
  const twin::Cell& cell_;
  const ScenarioConfig& config_;
  twin::CellPlaces places_;
  std::mt19937_64& body_rng_;
  std::mt19937_64& judgement_rng_;
  EventFn event_;
  OperatorFinishFn finish_;
  twin::OperatorModel* body_ = nullptr;
  std::unique_ptr<twin::ImuSampler> imu_;
  std::unique_ptr<perception::StreamingGestureClassifier> classifier_;
  std::deque<Job> jobs_;
  std::deque<perception::GestureEvent> recognised_;
};

}  // namespace conchrc::app

#endif  // CONCHRC_APP_SCENARIO_SIMULATED_OPERATOR_H_
