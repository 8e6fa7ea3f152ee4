// `conchrc serve-ros --operator`: the twin's simulated operator (app/scenario/
// simulated_operator.h: its body, its watch, its gesture recogniser) acting on the instructions
// `conchrc bridge` publishes for the person in the cell (app/bridge_operator.h), inside
// serve-ros's twin: each instruction (std_msgs/String JSON {"id", "action", "behaviour",
// "object"}) is started as the operator's task, and its end is reported on the done topic
// ({"id", "result": "done" | "failed", "reason"}). The body's wrist moves the watch serve-ros
// publishes, so the bridge's own recogniser sees the gestures. Unknown behaviours and malformed
// instructions are counted and ignored.
#ifndef CONCHRC_APP_SERVE_ROS_OPERATOR_H_
#define CONCHRC_APP_SERVE_ROS_OPERATOR_H_

#include <cstdint>
#include <memory>
#include <random>
#include <string>

#include "app/scenario/scenario_config.h"
#include "app/scenario/simulated_operator.h"
#include "app/scenario/twin_backend.h"
#include "bridge/ros_node.h"
#include "bridge/serve_ros.h"

namespace conchrc::app {

class ServeRosOperator final : public bridge::ServeRosExtension {
 public:
  // The operator's parameters from `scenario` (reaction time, walking speed, gestures, har
  // models; deviation and sloppy gestures as the file says), its random streams from `seed`.
  ServeRosOperator(ScenarioConfig scenario, std::uint64_t seed,
                   std::string instruction_topic = "/conchrc/operator/instruction",
                   std::string done_topic = "/conchrc/operator/done");
  ~ServeRosOperator() override;
  void Start(twin::PhysicsLoop& loop, bridge::RosNode& node) override;
  void AfterStep() override;

  long long instructions() const { return instructions_; }
  long long rejected() const { return rejected_; }
  long long reported() const { return reported_; }

 private:
  ScenarioConfig scenario_;
  std::mt19937_64 body_rng_, judgement_rng_;
  std::uint64_t watch_seed_;
  std::string instruction_topic_, done_topic_;
  std::unique_ptr<TwinLoop> loop_;
  std::unique_ptr<SimulatedOperator> operator_;
  bridge::Publisher<bridge::StringMsg> done_;
  bridge::Subscription instructions_subscription_;
  long long instructions_ = 0, rejected_ = 0, reported_ = 0;
};

}  // namespace conchrc::app

#endif  // CONCHRC_APP_SERVE_ROS_OPERATOR_H_
