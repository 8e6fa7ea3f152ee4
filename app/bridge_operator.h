// The operator in the real cell (`conchrc bridge`), behind the scenario's OperatorAgent: a
// person (or serve-ros, or a test) reads the planners' instructions from a display and acts.
//
// Out: each task, when the operator is free, as one std_msgs/String JSON instruction on
// `instruction_topic`: {"id", "action" (the graph's name), "behaviour" (OperatorAction,
// e.g. "put_down"), "object" (0-based, -1 none), "gesture" ("pick_up", "put_down" or "": the
// gesture the task ends with), "t" (run clock, s)}.
// In: the watch (sensor_msgs/Imu on the bridge file's operator_imu.topic: m/s^2 -> g, rad/s)
// into the same streaming gesture recogniser as the twin's; and the operator's own report on
// `done_topic`, std_msgs/String JSON {"id": N, "result": "done" | "failed", "reason": "..."}.
// A task that ends with a gesture is done when the recogniser sees that gesture after the
// instruction (or the operator reports it done); any other task is done (or failed) when the
// operator reports it. A task not ended within `timeout` seconds fails ("operator: no report").
// Malformed reports (not JSON, no id, an unknown result) are counted and ignored.
#ifndef CONCHRC_APP_BRIDGE_OPERATOR_H_
#define CONCHRC_APP_BRIDGE_OPERATOR_H_

#include <deque>
#include <functional>
#include <memory>
#include <string>

#include "app/scenario/operator_agent.h"
#include "app/scenario/scenario_loop.h"
#include "bridge/bridge_config.h"
#include "bridge/ros_node.h"
#include "perception/gesture_classifier.h"

namespace conchrc::app {

struct BridgeOperatorOptions {
  std::string instruction_topic = "/conchrc/operator/instruction";
  std::string done_topic = "/conchrc/operator/done";
  double timeout = 300.0;  // s on the run clock
};

class BridgeOperator final : public OperatorAgent {
 public:
  // `origin`: the run clock's zero on the ROS clock (IMU stamps -> run time), read at each
  // sample. Keeps references to `loop` and `node`. Throws std::invalid_argument for gesture
  // models that cannot be loaded (config.har_models).
  BridgeOperator(ScenarioLoop& loop, bridge::RosNode& node, const bridge::BridgeConfig& bridge,
                 const ScenarioConfig& config, std::function<double()> origin, EventFn event,
                 OperatorFinishFn finish, BridgeOperatorOptions options = {});

  void Start(const OperatorTask& task) override;
  void Advance() override;
  void Sense() override;
  void PollActions() override;
  void PollGestures() override;
  bool idle() const override { return queue_.empty() && !running_; }
  // Not observed in the real cell (a person with both hands full says so by failing the task).
  bool hands_full() const override { return false; }

  long long imu_samples() const { return imu_samples_; }
  long long rejected_reports() const { return rejected_reports_; }

 private:
  struct Report {
    int id = 0;
    bool done = false;
    std::string reason;
  };
  void Finish(bool done, const std::string& reason);

  ScenarioLoop& loop_;
  bridge::RosNode& node_;
  const ScenarioConfig& config_;
  std::function<double()> origin_;
  EventFn event_;
  OperatorFinishFn finish_;
  BridgeOperatorOptions options_;
  bridge::Publisher<bridge::StringMsg> instructions_;
  bridge::Subscription imu_subscription_, done_subscription_;
  std::unique_ptr<perception::StreamingGestureClassifier> classifier_;
  std::deque<OperatorTask> queue_;
  OperatorTask current_;
  bool running_ = false;
  std::string gesture_;  // the gesture the current task ends with ("" none)
  double started_ = 0.0;
  std::deque<perception::GestureEvent> recognised_;
  std::deque<Report> reports_;
  long long imu_samples_ = 0;
  long long rejected_reports_ = 0;
};

}  // namespace conchrc::app

#endif  // CONCHRC_APP_BRIDGE_OPERATOR_H_
