#include "app/bridge_operator.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <utility>

#include "app/report/event_log.h"
#include "perception/gesture_model.h"

namespace conchrc::app {
namespace {

using nlohmann::json;

// [m/s^2] one g: sensor_msgs/Imu is in m/s^2, the recogniser's samples in g
constexpr double kStandardGravity = 9.80665;

using report::Round6;

// The gesture an operator action ends with (as the simulated operator's plan has it).
std::string GestureOf(OperatorAction action) {
  switch (action) {
    case OperatorAction::kPickUpGesture:
      return "pick_up";
    case OperatorAction::kPutDown:
      return "put_down";
    default:
      return "";
  }
}

}  // namespace

BridgeOperator::BridgeOperator(ScenarioLoop& loop, bridge::RosNode& node,
                               const bridge::BridgeConfig& bridge, const ScenarioConfig& config,
                               std::function<double()> origin, EventFn event,
                               OperatorFinishFn finish, BridgeOperatorOptions options)
    : loop_(loop),
      node_(node),
      config_(config),
      origin_(std::move(origin)),
      event_(std::move(event)),
      finish_(std::move(finish)),
      options_(std::move(options)) {
  classifier_ = std::make_unique<perception::StreamingGestureClassifier>(
      perception::LoadGestureModels(config.har_models));
  instructions_ = node_.Advertise<bridge::StringMsg>(options_.instruction_topic, 10, true);
  imu_subscription_ = node_.Subscribe<bridge::ImuMsg>(
      bridge.operator_imu.topic, 100, [this](const bridge::ImuMsg& m) {
        perception::ImuSample sample;
        sample.time_s = m.header.stamp - origin_();
        const auto& a = m.linear_acceleration;
        const auto& w = m.angular_velocity;
        if (!std::isfinite(sample.time_s) || !std::isfinite(a[0] + a[1] + a[2]) ||
            !std::isfinite(w[0] + w[1] + w[2])) {
          return;
        }
        sample.accel_g = Eigen::Vector3d(a[0], a[1], a[2]) / kStandardGravity;
        sample.gyro_rad_s = Eigen::Vector3d(w[0], w[1], w[2]);
        ++imu_samples_;
        if (const std::optional<perception::GestureEvent> e = classifier_->Push(sample)) {
          recognised_.push_back(*e);
          if (recognised_.size() > 32) recognised_.pop_front();
        }
      });
  done_subscription_ = node_.Subscribe<bridge::StringMsg>(
      options_.done_topic, 10, [this](const bridge::StringMsg& m) {
        const json report = json::parse(m.data, nullptr, /*allow_exceptions=*/false);
        if (!report.is_object() || !report.contains("id") || !report["id"].is_number_integer() ||
            !report.contains("result") || !report["result"].is_string() ||
            (report["result"] != "done" && report["result"] != "failed")) {
          ++rejected_reports_;
          return;
        }
        Report r;
        r.id = report["id"].get<int>();
        r.done = report["result"] == "done";
        if (report.contains("reason") && report["reason"].is_string()) {
          r.reason = report["reason"].get<std::string>();
        }
        reports_.push_back(std::move(r));
      });
}

void BridgeOperator::Start(const OperatorTask& task) { queue_.push_back(task); }

void BridgeOperator::Advance() {
  if (running_ || queue_.empty()) return;
  current_ = queue_.front();
  queue_.pop_front();
  running_ = true;
  started_ = loop_.time();
  gesture_ = GestureOf(current_.action);
  recognised_.clear();
  const json instruction = {{"id", current_.id},
                            {"action", current_.name},
                            {"behaviour", std::string(ToString(current_.action))},
                            {"object", current_.object},
                            {"gesture", gesture_},
                            {"t", Round6(started_)}};
  instructions_.Publish({instruction.dump()});
  event_("operator_instruction", instruction);
}

// The IMU samples arrive with the node's messages (inside the loop's Step).
void BridgeOperator::Sense() {}

void BridgeOperator::PollActions() {
  while (!reports_.empty()) {
    const Report report = reports_.front();
    reports_.pop_front();
    if (!running_ || report.id != current_.id) continue;  // an old task's, or none running
    Finish(report.done, report.done ? "" : "operator: " + report.reason);
  }
  if (running_ && loop_.time() - started_ > options_.timeout) Finish(false, "operator: no report");
  Advance();
}

void BridgeOperator::PollGestures() {
  if (!running_ || gesture_.empty()) return;
  for (const perception::GestureEvent& e : recognised_) {
    if (e.window_end_s < started_ || e.gesture != gesture_) continue;
    event_("gesture",
           {{"gesture", gesture_}, {"performed", true}, {"recognised", e.gesture}, {"attempt", 1}});
    Finish(true, "");
    Advance();
    return;
  }
}

void BridgeOperator::Finish(bool done, const std::string& reason) {
  running_ = false;
  recognised_.clear();
  const int id = current_.id;
  finish_(id, done, reason, loop_.time() - started_);
}

}  // namespace conchrc::app
