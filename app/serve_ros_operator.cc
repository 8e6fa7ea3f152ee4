#include "app/serve_ros_operator.h"

#include <nlohmann/json.hpp>
#include <optional>
#include <utility>

namespace conchrc::app {
namespace {

using nlohmann::json;

std::optional<OperatorAction> ParseBehaviour(const std::string& text) {
  for (const OperatorAction action :
       {OperatorAction::kPickUpGesture, OperatorAction::kTakeFromYoubot, OperatorAction::kPutDown,
        OperatorAction::kFetch, OperatorAction::kTakeAtStation, OperatorAction::kInspectByHand,
        OperatorAction::kPutIntoBox, OperatorAction::kFinalCheck}) {
    if (ToString(action) == text) return action;
  }
  return std::nullopt;
}

}  // namespace

ServeRosOperator::ServeRosOperator(ScenarioConfig scenario, std::uint64_t seed,
                                   std::string instruction_topic, std::string done_topic)
    : scenario_(std::move(scenario)),
      body_rng_(seed * 3 + 1),
      judgement_rng_(seed * 3 + 2),
      watch_seed_(seed * 3 + 3),
      instruction_topic_(std::move(instruction_topic)),
      done_topic_(std::move(done_topic)) {}

ServeRosOperator::~ServeRosOperator() = default;

void ServeRosOperator::Start(twin::PhysicsLoop& loop, bridge::RosNode& node) {
  loop_ = std::make_unique<TwinLoop>(loop, scenario_.control_period);
  done_ = node.Advertise<bridge::StringMsg>(done_topic_, 10);
  operator_ = std::make_unique<SimulatedOperator>(
      *loop_, scenario_, body_rng_, judgement_rng_, watch_seed_,
      [](const std::string& /*type*/, json /*fields*/) {},
      [this](int id, bool done, const std::string& reason, double /*duration*/) {
        done_.Publish(
            {json{{"id", id}, {"result", done ? "done" : "failed"}, {"reason", reason}}.dump()});
        ++reported_;
      });
  instructions_subscription_ =
      node.Subscribe<bridge::StringMsg>(instruction_topic_, 10, [this](const bridge::StringMsg& m) {
        const json instruction = json::parse(m.data, nullptr, /*allow_exceptions=*/false);
        std::optional<OperatorAction> action;
        if (instruction.is_object() && instruction.contains("id") &&
            instruction["id"].is_number_integer() && instruction.contains("behaviour") &&
            instruction["behaviour"].is_string()) {
          action = ParseBehaviour(instruction["behaviour"].get<std::string>());
        }
        if (!action) {
          ++rejected_;
          return;
        }
        OperatorTask task;
        task.id = instruction["id"].get<int>();
        task.action = *action;
        task.object = instruction.value("object", -1);
        task.name = instruction.value("action", std::string(ToString(*action)));
        ++instructions_;
        operator_->Start(task);
        operator_->Advance();
      });
}

void ServeRosOperator::AfterStep() {
  operator_->Sense();
  operator_->PollActions();
  operator_->PollGestures();
}

}  // namespace conchrc::app
