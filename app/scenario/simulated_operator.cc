#include "app/scenario/simulated_operator.h"

#include <cmath>
#include <string>
#include <utility>

#include "app/scenario/run_audit.h"
#include "perception/gesture_model.h"

namespace conchrc::app {
namespace {

// A dropped object is at rest below this speed, m/s; the operator waits at most this long, s.
constexpr double kRestSpeed = 0.01;
constexpr double kSettleTimeout = 8.0;
// [m] an object this close to a table spot occupies it (two diameters)
constexpr double kSpotClearance = 0.1;

}  // namespace

SimulatedOperator::SimulatedOperator(ScenarioLoop& loop, const ScenarioConfig& config,
                                     std::mt19937_64& body, std::mt19937_64& judgement,
                                     std::uint64_t watch_seed, EventFn event,
                                     OperatorFinishFn finish)
    : loop_(loop),
      cell_(loop.cell()),
      config_(config),
      places_(loop.cell().places()),
      body_rng_(body),
      judgement_rng_(judgement),
      event_(std::move(event)),
      finish_(std::move(finish)) {
  twin::OperatorModelConfig human;
  human.reaction_median_s = config.reaction_median;
  human.walk_speed_mean = config.walk_speed;
  human.pace_median = config.operator_pace;
  human.sloppy_gesture_probability = config.sloppy_gesture;
  human.deviation_probability = config.deviation;
  // the operator walks around the cell's table
  human.obstacle_center = cell_.config().table_position.head<2>();
  human.obstacle_half_size = cell_.config().table_size.head<2>() / 2;
  body_ = &loop_.controllers().Add(
      std::make_unique<twin::OperatorModel>(human, body_rng_,
                                            twin::MakeOperatorWelds(cell_, loop_.mutable_model())),
      loop_.model(), *loop_.data());
  // the smartwatch and the gesture recogniser
  twin::ImuSamplerConfig watch;
  watch.seed = watch_seed;
  imu_ = std::make_unique<twin::ImuSampler>(loop_.model(), watch, loop_.time());
  classifier_ = std::make_unique<perception::StreamingGestureClassifier>(
      perception::LoadGestureModels(config.har_models));
}

const char* SimulatedOperator::GestureName(Gesture gesture) {
  return gesture == Gesture::kPickUp ? "pick_up" : gesture == Gesture::kPutDown ? "put_down" : "";
}

bool SimulatedOperator::hands_full() const {
  return body_->held(twin::Side::kLeft) >= 0 && body_->held(twin::Side::kRight) >= 0;
}

std::vector<SimulatedOperator::Step> SimulatedOperator::OperatorPlan(const OperatorTask& task) {
  const int object = task.object;
  using B = twin::Behaviour;
  // The hand that holds this object, else a free one (right first: the watch's hand), so the
  // operator can carry one object while taking another.
  twin::Side side = twin::Side::kRight;
  if (body_->held(twin::Side::kLeft) == object && object >= 0) {
    side = twin::Side::kLeft;
  } else if (body_->held(twin::Side::kRight) != object && body_->held(twin::Side::kRight) >= 0) {
    side = twin::Side::kLeft;
  }
  auto step = [&](B behaviour) {
    Step s;
    s.request.behaviour = behaviour;
    s.request.object = object;
    s.request.side = side;
    return s;
  };
  auto walk = [&](const Eigen::Vector3d& base) {
    Step s = step(B::kWalk);
    s.request.base = base;
    return s;
  };
  std::vector<Step> steps;
  // The operator does not always follow the suggestion at once: a look around first. (Drawn
  // before the plan, whose draws come from another stream; logged after it.)
  const bool deviates = body_->DrawDeviation();
  if (deviates) {
    Step idle = step(B::kIdle);
    idle.request.duration = 2.0 + 3.0 * std::uniform_real_distribution<double>(0, 1)(body_rng_);
    steps.push_back(idle);
  }
  switch (task.action) {
    case OperatorAction::kPickUpGesture: {
      Step s = step(B::kPickUpGesture);
      s.request.side = twin::Side::kRight;  // the smartwatch's arm
      s.gesture = Gesture::kPickUp;
      steps.push_back(s);
      break;
    }
    case OperatorAction::kTakeFromYoubot:
      steps.push_back(walk(places_.operator_at_youbot));
      steps.push_back(step(B::kTake));
      break;
    case OperatorAction::kPutDown: {
      // A retry after the gesture went unrecognised finds the object already on the table:
      // only the gesture is repeated.
      const bool holding = object >= 0 && (body_->held(twin::Side::kLeft) == object ||
                                           body_->held(twin::Side::kRight) == object);
      if (holding) {
        steps.push_back(walk(places_.operator_base));
        Step put = step(B::kPutDown);
        put.request.point = FreeTableSpot(object);
        steps.push_back(put);
      }
      Step s = step(B::kPutDownGesture);
      s.request.side = twin::Side::kRight;
      s.gesture = Gesture::kPutDown;
      steps.push_back(s);
      break;
    }
    case OperatorAction::kFetch: {
      Step s = step(B::kFetch);
      s.request.base = places_.operator_base;
      steps.push_back(s);
      break;
    }
    case OperatorAction::kTakeAtStation: {
      // from Baxter's right gripper (na), which holds it out over the table, or from the table
      // where Baxter could not grasp it: from the station; when it is out of reach from there
      // (knocked to the floor by a failed grasp, say) the operator goes to it where it is
      steps.push_back(walk(places_.operator_base));
      Step take = step(B::kTake);
      take.fetch_when_out_of_reach = true;
      steps.push_back(take);
      break;
    }
    case OperatorAction::kInspectByHand:
      steps.push_back(step(B::kInspect));
      break;
    case OperatorAction::kPutIntoBox: {
      Step s = step(B::kPutIntoBox);
      s.request.point = JudgesFaulty(object) ? places_.faulty_box_top : places_.non_faulty_box_top;
      s.request.return_to = places_.operator_base;  // from the box straight back to the station
      steps.push_back(s);
      break;
    }
    case OperatorAction::kFinalCheck: {
      // The final check looks into the boxes and around them. An object in the wrong one (a
      // wrong reading: the operator reads the tag, or judges the surface, by eye) is taken out
      // and put into the right one; an object in neither that nobody holds (it bounced off a
      // box's rim onto the floor, or was left on the table) is picked up and put into its box.
      bool moved = false;
      for (int i = 0; i < static_cast<int>(cell_.objects().size()); ++i) {
        const perception::InspectionLabel truth =
            cell_.objects()[static_cast<std::size_t>(i)].label;
        const std::string in = BoxHolding(cell_, *loop_.data(), i);
        const bool loose = in.empty() && Holder(cell_, loop_.model(), i).empty();
        if (in.empty() && !loose) continue;  // in a hand: not the check's to take
        std::string right = truth == perception::InspectionLabel::kFaulty      ? "faulty_box"
                            : truth == perception::InspectionLabel::kNonFaulty ? "non_faulty_box"
                                                                               : in;
        if (loose && right.empty()) right = JudgesFaulty(i) ? "faulty_box" : "non_faulty_box";
        if (in == right) continue;
        if (loose) {
          event_("fault", {{"kind", "not_in_box"}, {"agent", "operator"}, {"object", i}});
        } else {
          event_("fault",
                 {{"kind", "misplaced"}, {"agent", "operator"}, {"object", i}, {"in", in}});
        }
        Step fetch = step(B::kFetch);
        fetch.request.object = i;
        fetch.request.base = places_.operator_base;
        steps.push_back(fetch);
        Step put = step(B::kPutIntoBox);
        put.request.object = i;
        put.request.point =
            right == "faulty_box" ? places_.faulty_box_top : places_.non_faulty_box_top;
        steps.push_back(put);
        moved = true;
      }
      if (moved) steps.push_back(walk(places_.operator_base));
      steps.push_back(step(B::kFinalCheck));
      break;
    }
  }
  if (deviates) event_("deviation", {{"agent", "operator"}, {"action", task.name}});
  // One reaction to the suggestion: the behaviours of an action follow one another without a
  // new one each (a person who walks to the youBot to take an object does not pause between).
  for (std::size_t i = 1; i < steps.size(); ++i) steps[i].request.react = false;
  return steps;
}

void SimulatedOperator::Start(const OperatorTask& task) {
  Job job;
  job.task = task;
  job.steps = OperatorPlan(task);
  job.started = loop_.time();
  jobs_.push_back(std::move(job));
}

// The operator's own assessment of `object`: a tag's label when there is one (the truth), a
// judgement otherwise (na: a coin drawn from the judgement stream, only for na objects).
bool SimulatedOperator::JudgesFaulty(int object) {
  const perception::InspectionLabel truth = cell_.objects()[static_cast<std::size_t>(object)].label;
  return truth == perception::InspectionLabel::kFaulty ||
         (truth == perception::InspectionLabel::kNa &&
          std::bernoulli_distribution(0.5)(judgement_rng_));
}

// Where the operator puts `object` down for Baxter: its own spot (the two spots alternate by
// object, so the next object does not land on one Baxter has not picked yet), else the first
// spot clear of every other object (a recovery reorders the objects: two met on one spot and
// Baxter's fingers closed on both).
Eigen::Vector3d SimulatedOperator::FreeTableSpot(int object) const {
  const mjData& d = *loop_.data();
  const auto clear = [&](const Eigen::Vector3d& spot) {
    for (std::size_t i = 0; i < cell_.objects().size(); ++i) {
      if (static_cast<int>(i) == object) continue;
      const int body = cell_.objects()[i].body;
      const Eigen::Vector3d p(d.xpos[3 * body], d.xpos[3 * body + 1], d.xpos[3 * body + 2]);
      if ((p - spot).norm() < kSpotClearance) return false;
    }
    return true;
  };
  for (const Eigen::Vector3d& spot :
       {places_.table_spot(object), places_.table_spot(object + 1), places_.spare_table_spot()}) {
    if (clear(spot)) return spot;
  }
  return places_.table_spot(object);
}

// Linear speed of object `index`'s free body, m/s.
double SimulatedOperator::ObjectSpeed(int index) const {
  const mjModel& m = loop_.model();
  const int joint = m.body_jntadr[cell_.objects()[static_cast<std::size_t>(index)].body];
  if (joint < 0) return 0.0;
  const mjtNum* v = loop_.data()->qvel + m.jnt_dofadr[joint];
  return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

void SimulatedOperator::FinishFront(bool done, const std::string& reason) {
  const int id = jobs_.front().task.id;
  const double duration = loop_.time() - jobs_.front().started;
  jobs_.pop_front();
  finish_(id, done, reason, duration);
}

// Starts the next step of the front job when the body is free.
void SimulatedOperator::Advance() {
  while (!jobs_.empty() && !body_->busy()) {
    Job& job = jobs_.front();
    if (job.running_id >= 0 || job.checking) return;
    if (job.next >= job.steps.size()) {
      FinishFront(true, "");
      continue;
    }
    // A dropped object first comes to rest (it falls, bounces and rolls): the operator
    // watches it settle, up to kSettleTimeout, before going for it.
    const twin::OperatorRequest& next = job.steps[job.next].request;
    if (next.behaviour == twin::Behaviour::kFetch && next.object >= 0 &&
        ObjectSpeed(next.object) > kRestSpeed && loop_.time() - job.started < kSettleTimeout) {
      return;
    }
    twin::StartResult started = body_->Start(job.steps[job.next].request, *loop_.data());
    if (!started.accepted && job.steps[job.next].fetch_when_out_of_reach &&
        started.reason.starts_with("out of reach")) {
      // from where it lies or is held, then back to the station
      Step& step = job.steps[job.next];
      step.request.behaviour = twin::Behaviour::kFetch;
      step.request.base = places_.operator_base;
      step.fetch_when_out_of_reach = false;
      started = body_->Start(step.request, *loop_.data());
    }
    if (!started.accepted) {
      FinishFront(false, "operator: " + started.reason);
      continue;
    }
    job.running_id = started.id;
    return;
  }
}

void SimulatedOperator::Sense() {
  if (const std::optional<perception::ImuSample> sample = imu_->Poll(*loop_.data())) {
    if (const std::optional<perception::GestureEvent> event = classifier_->Push(*sample)) {
      recognised_.push_back(*event);
      if (recognised_.size() > 32) recognised_.pop_front();
    }
  }
  // the watch is the cell's only sensor reader: the next step computes sensors only if a sample
  // can use them (bit-identical samples, about a sixth of the steps; issue 19)
  twin::SetSensorsForNextStep(*imu_, *loop_.data(), loop_.mutable_model());
}

void SimulatedOperator::PollActions() {
  while (std::optional<twin::OperatorAck> ack = body_->PopAck()) {
    if (jobs_.empty() || jobs_.front().running_id != ack->id) continue;
    Job& job = jobs_.front();
    job.running_id = -1;
    if (ack->result != twin::AckResult::kDone) {
      FinishFront(false, "operator: " + std::string(ack->reason));
      continue;
    }
    if (job.steps[job.next].gesture != Gesture::kNone) {
      job.checking = true;
      job.gesture_start = ack->gesture_start;
      job.deadline = ack->gesture_end + config_.recognition_window;
    } else {
      ++job.next;
    }
  }
  Advance();
}

void SimulatedOperator::PollGestures() {
  if (jobs_.empty() || !jobs_.front().checking) return;
  Job& job = jobs_.front();
  const Gesture expected = job.steps[job.next].gesture;
  std::string seen = "none";
  for (const perception::GestureEvent& event : recognised_) {
    if (event.window_end_s < job.gesture_start - 0.25) continue;
    seen = event.gesture;
    if (event.gesture == GestureName(expected)) break;
  }
  const bool recognised = seen == GestureName(expected);
  if (!recognised && loop_.time() < job.deadline) return;
  event_("gesture", {{"gesture", GestureName(expected)},
                     {"performed", true},
                     {"recognised", seen},
                     {"attempt", job.attempt}});
  job.checking = false;
  recognised_.clear();
  if (recognised) {
    ++job.next;
    job.attempt = 1;
  } else {
    event_("fault",
           {{"kind", "gesture_missed"}, {"agent", "operator"}, {"object", job.task.object}});
    if (job.attempt >= config_.gesture_attempts) {
      FinishFront(false, "gesture not recognised");
    } else {
      ++job.attempt;  // the operator repeats the gesture
    }
  }
  Advance();
}

}  // namespace conchrc::app
