// The simulated human operator: a behaviour model that drives the operator's body
// (twin/operator_body.h) through its position servos, inside the physics loop.
//
// The planner (through app/scenario) asks for a behaviour with Start; the model plans it at once
// (walking path, inverse kinematics of the reaches, every duration drawn from the seed) into a
// short list of motion segments, which Update plays with smooth profiles: minimum-jerk joint
// motions for the arms, the trunk and the yaw (Flash & Hogan 1985), trapezoidal speed profiles
// for the base, the body turning while it walks. When a behaviour ends, an acknowledgement (done
// or failed, a reason, the simulated duration) is queued for the caller to poll. The human
// rates and their sources: docs/operator.md.
//
// Frames and units: world frame of the cell (x from Baxter towards the operator, z up), metres,
// radians, seconds of simulated time. A "base pose" is the operator's floor position (x, y) and
// facing direction yaw (0: facing +x). The servo references of the base joints are relative to
// the operator body's position in the model (operator_x = world x - body x).
//
// Natural variability (all from the caller's std::mt19937_64, so one seed gives one run). Common
// random numbers: the caller's generator gives the pace and one stream seed when the model is
// made, and DrawDeviation's draws; nothing else. Each accepted behaviour draws from small engines
// of its own, seeded from (stream seed, behaviour kind, how many of that kind came before, the
// quantity's stream), one per quantity below (reaction, arm factors, walk speed, gesture,
// inspection, final check). So the third take's reaction, the first final check's duration or a
// gesture's stroke are the same whatever the plan drew before them: a table spot moved 3 cm (more
// or fewer motions in a put-down) no longer reshuffles every later draw of the run.
// - the run's pace: every motion duration times one log-normal factor (median pace_median,
//   default 1, log-sigma pace_log_sigma 0.12, clamped to 0.7 .. 1.4 times the median), drawn
//   when the model is made;
// - reaction time before a behaviour that reacts (the first of an action): log-normal, median
//   0.5 s, log-sigma 0.35, clamped to 0.15 .. 2.0 s (choice reactions to a suggestion on a
//   screen, right-skewed);
// - walking speed: normal, mean 1.3 m/s, sd 0.1, clamped 0.9 .. 1.6 m/s (comfortable adult
//   gait, 1.27-1.46 m/s), acceleration 1.5 m/s^2; walks up to 1 m are side steps (<= 0.8 m/s);
//   a turn of dyaw lasts 0.25 s + dyaw / (3 rad/s), during the walk where there is one;
// - arm reaches: Fitts' law MT = a + b log2(D / W + 1) on the hand's travel D to a target W
//   wide (a 0.1 s, b 0.15 s/bit), times a log-normal factor (median 1, log-sigma 0.1); the
//   trunk leans or squats together with the arm's reach;
// - gestures: amplitude factor normal(1, 0.08), stroke duration normal(0.55, 0.07) s, hold at
//   the end of the stroke normal(0.3, 0.08) s (what the HAR models were trained on); with
//   probability sloppy_gesture_probability the amplitude factor is 0.15 .. 0.3 instead (a
//   gesture too small to be recognised);
// - inspection by hand: log-normal, median 6 s, log-sigma 0.3; final check: log-normal, median
//   4.5 s, log-sigma 0.25;
// - deviation from a suggestion: DrawDeviation() is true with deviation_probability; what the
//   operator does instead is the application's choice.
//
// Update never allocates, throws or reads the wall clock; Start and Halt are called between
// physics steps from the thread that owns mjData (they may allocate: Start plans).
#ifndef CONCHRC_TWIN_OPERATOR_MODEL_H_
#define CONCHRC_TWIN_OPERATOR_MODEL_H_

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <random>
#include <span>
#include <string>
#include <string_view>

#include "control/ack_ring.h"
#include "control/controller.h"
#include "twin/cell.h"
#include "twin/mujoco_handles.h"
#include "twin/operator_joints.h"
#include "twin/operator_reach.h"
#include "twin/operator_welds.h"

namespace conchrc::twin {

enum class Behaviour {
  kIdle,            // hold still for `duration` (unrelated motion for HAR, waiting)
  kWalk,            // walk to `base` (x, y, yaw)
  kReach,           // move the `side` hand to `point`, and stay there
  kRetract,         // bring the arms back to the carrying pose (in front of the belly)
  kTake,            // reach the object `object`, attach it to the hand, retract
  kPutDown,         // reach `point` (where the object's centre goes), release, retract
  kPickUpGesture,   // the `pick_up` gesture: the right forearm moves upward, then back
  kPutDownGesture,  // the `put_down` gesture: the right arm moves downward, then back
  kInspect,         // hold the object in front of the chest and turn it (duration drawn)
  kPutIntoBox,      // walk next to the box at `point` (its top centre), drop the object into it
  kFetch,  // walk to the object `object` (on the floor, or out of reach where it is held), reach
           // it in any posture, take it, walk back to `base`
  kFinalCheck,  // look over the table and both boxes (duration drawn)
  // the trunk to `posture` and the `side` arm to `arm` in one minimum-jerk move lasting
  // `duration`, then stay there: the building block of scripted motions (sitting down, standing
  // up, pouring) whose variability the caller draws, e.g. the HAR look-alike trials
  kPose,
};
std::string_view ToString(Behaviour behaviour);

struct OperatorRequest {
  Behaviour behaviour = Behaviour::kIdle;
  Side side = Side::kRight;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  // world [m]
  Eigen::Vector3d base = Eigen::Vector3d::Zero();   // (x, y, yaw) world [m, m, rad]
  int object = -1;                                  // index into Cell::objects()
  double duration = 1.0;                            // kIdle, kPose (> 0) [s]
  Posture posture = {0.0, 0.0};                     // kPose: (crouch [m], bend [rad])
  ArmPose arm = {0.15, 0.08, 0.35, 0.0};            // kPose: the `side` arm [rad] (default: rest)
  bool react = true;                                // wait a drawn reaction time first
  // kPutIntoBox: where to walk afterwards (world x, y, yaw); none: back to where it started
  std::optional<Eigen::Vector3d> return_to;
};

enum class AckResult { kDone, kFailed };
std::string_view ToString(AckResult result);

struct OperatorAck {
  int id = 0;  // the id Start returned
  Behaviour behaviour = Behaviour::kIdle;
  AckResult result = AckResult::kDone;
  // "" when done. Otherwise a static string, or (a grasp's "object ... m from the hand") a view
  // of the model's failure buffer, which the model's next formatted failure overwrites: copy it
  // before stepping on.
  std::string_view reason;
  double start_time = 0.0;    // when Start was called [s]
  double motion_start = 0.0;  // end of the reaction time (start of the motion) [s]
  double end_time = 0.0;      // [s]
  double duration = 0.0;      // end_time - start_time [s]
  bool sloppy = false;        // gestures: performed too small to be recognised
  double gesture_start = 0.0, gesture_end = 0.0;  // gestures: the stroke and return [s]
};

struct StartResult {
  bool accepted = false;
  int id = 0;          // the behaviour's id when accepted
  std::string reason;  // why it was rejected
};

// Variability and limits of the operator; defaults as documented in the file comment.
// Valid values: probabilities 0 .. 1, durations and speeds > 0, sigmas >= 0.
struct OperatorModelConfig {
  double reaction_median_s = 0.5;
  double reaction_log_sigma = 0.35;
  double reaction_min_s = 0.15, reaction_max_s = 2.0;
  double walk_speed_mean = 1.3, walk_speed_sd = 0.1;  // m/s
  double walk_speed_min = 0.9, walk_speed_max = 1.6;
  double walk_acceleration = 1.5;  // m/s^2
  // Walks up to this far are side steps (no route, the body turns while stepping) at most at
  // side_step_speed [m, m/s].
  double side_step_max = 1.0, side_step_speed = 0.8;
  // A turn of |dyaw| lasts turn_base_s + |dyaw| / turn_speed (a half turn about 1.3 s).
  double turn_speed = 3.0;  // rad/s
  double turn_base_s = 0.25;
  // Arm reaches: Fitts' law (Shannon form) MT = a + b log2(D / W + 1) with D the hand's travel
  // and W the target's width [s, s/bit]; at least arm_min_s.
  double fitts_a_s = 0.1, fitts_b_s = 0.15, arm_min_s = 0.25;
  double arm_duration_log_sigma = 0.1;
  // The operator's pace in this run: every motion duration times a log-normal factor (median
  // 1) drawn once per model.
  double pace_log_sigma = 0.12;
  // The median of that factor, > 0: the operator's typical pace (calibrated against a real
  // cell's timings: `conchrc calibrate`, operator.pace in the scenario file; 1 is the
  // literature's average person). The per-run factor is pace_median times the clamped draw.
  double pace_median = 1.0;
  double gesture_amplitude_sd = 0.08;
  double gesture_stroke_mean_s = 0.55, gesture_stroke_sd_s = 0.07;
  double gesture_hold_mean_s = 0.3, gesture_hold_sd_s = 0.08;
  double sloppy_gesture_probability = 0.05;
  double deviation_probability = 0.1;
  double inspect_median_s = 6.0, inspect_log_sigma = 0.3;
  double final_check_median_s = 4.5, final_check_log_sigma = 0.25;
  // A reach is accepted when the inverse kinematics brings the hand this close [m].
  double reach_tolerance = 0.03;
  // A walk ends when the base is this close to its goal (and nearly still) [m].
  double walk_tolerance = 0.02;
  // The operator walks around this floor rectangle (the table), inflated by body_radius:
  // centre (x, y) and half sizes [m]. Zero half sizes: no obstacle.
  Eigen::Vector2d obstacle_center{0.85, 0.0};
  Eigen::Vector2d obstacle_half_size{0.3, 0.6};
  double body_radius = 0.2;
  // A reach, take or put-down out of the arm's reach from where the operator stands makes them
  // step up to this far towards the point first (and back afterwards for take/put-down) [m].
  double max_step = 0.4;
};

class OperatorModel : public control::Controller {
 public:
  static constexpr int kMaxSegments = 32;
  static constexpr int kAckCapacity = 16;
  // x, y, yaw, right flex/abd/elbow/wrist, left ditto, crouch, bend
  static constexpr int kJoints = kOperatorJoints;

  // `rng` is the caller's generator (kept by reference; it must outlive the model).
  OperatorModel(OperatorModelConfig config, std::mt19937_64& rng, OperatorWelds welds = {});
  ~OperatorModel() override;

  std::string_view name() const override { return "operator"; }
  std::span<const std::string> claimed_actuators() const override;
  void Start(const mjModel& model, const mjData& data) override;
  control::UpdateResult Update(double t, double dt, const mjModel& model, mjData* data) override;

  // Plans `request` from the present state in `data` (kinematics current, e.g. after mj_forward
  // or a step) at simulated time data.time. Rejected (with a reason) when a behaviour is running,
  // the request is invalid (NaN, unknown object, no welds), or a reach is out of the arm's reach.
  StartResult Start(const OperatorRequest& request, const mjData& data);
  // Cancels the running behaviour (its ack: failed, "halted"), holding the present pose. Safe to
  // call twice or when idle.
  void Halt(const mjData& data);

  bool busy() const { return active_; }
  std::optional<OperatorAck> PopAck();

  // A draw of the deviation probability (true: the operator does not follow the suggestion).
  bool DrawDeviation();

  // Present hand site position (world) and base pose (x, y, yaw world).
  Eigen::Vector3d HandPosition(const mjData& data, Side side) const;
  Eigen::Vector3d BasePose(const mjData& data) const;
  // The object held by `side`, or -1.
  int held(Side side) const { return held_[static_cast<std::size_t>(side)]; }
  const OperatorModelConfig& config() const { return config_; }

 private:
  enum class SegmentKind {
    kWait,
    kJoints,
    kBase,
    kSettleBase,
    kAttach,
    kRelease,
    kReadyToPlace,
    kMark
  };
  struct Segment {
    SegmentKind kind = SegmentKind::kWait;
    double duration = 0.0;  // planned [s] (kSettleBase: timeout)
    // kJoints: the joints of `mask` (bit i: joint i of kJoints) move to `target` on a min-jerk
    // profile from the present ref; kBase with bit 2: the yaw turns during the walk
    unsigned mask = 0;
    std::array<double, kJoints> target{};
    // kBase: straight line to target[0..1] with a trapezoidal profile at speed / acceleration
    double speed = 1.0, acceleration = 0.8;
    // kAttach / kRelease / kReadyToPlace; kAttach with `upright` or kReadyToPlace: the hand
    // rights the object it holds and keeps it upright from then on (kReadyToPlace: and the
    // object collides again)
    int side = 0, object = -1;
    bool upright = false;
    // kMark: 0 motion starts, 1 gesture starts, 2 gesture ends
    int mark = 0;
  };

  // plan builders (Start only: operator_plan.cc)
  // The trunk goes to `posture` with the next arm motion (a person leans as they reach), or on
  // its own before anything else.
  void AddPosture(const std::array<double, 2>& posture);
  void FlushPosture();
  void AddWait(double seconds);
  // An arm motion to `q` lasting `seconds`, or (AddReach) as long as Fitts' law says for the
  // hand's travel to a target `width` wide [m].
  void AddArm(Side side, const std::array<double, 4>& q, double seconds);
  void AddReach(Side side, const std::array<double, 4>& q, double width);
  void AddYaw(double yaw, double seconds);
  double TurnSeconds(double amount) const;
  void AddWalk(const Eigen::Vector3d& from, const Eigen::Vector3d& to);
  void AddBaseLine(double x, double y, double speed, double yaw, double turn_seconds);
  void AddMark(int mark);
  Segment& Push(SegmentKind kind);
  // The quantities drawn while planning a behaviour, each from its own engine (see the file
  // comment): how many numbers one of them takes never moves the others' draws.
  enum class Stream { kReaction, kArm, kWalk, kGesture, kInspect, kFinalCheck, kCount };
  // SplitMix64 (Steele, Lea & Flood 2014): a 64-bit generator with one word of state, cheap to
  // seed per behaviour and quantity, whose outputs are well mixed even from adjacent seeds.
  struct StreamEngine {
    using result_type = std::uint64_t;
    static constexpr result_type min() { return 0; }
    static constexpr result_type max() { return ~result_type{0}; }
    result_type operator()();
    std::uint64_t state = 0;
  };
  // Seeds the streams of the behaviour about to be planned (Start, once it is valid).
  void SeedStreams(Behaviour behaviour);
  StreamEngine& Draws(Stream stream) { return streams_[static_cast<std::size_t>(stream)]; }
  double LogNormal(Stream stream, double median, double log_sigma);
  double Normal(Stream stream, double mean, double sd, double lo, double hi);
  double Uniform(Stream stream, double lo, double hi);
  double DrawReactionTime();
  Eigen::Vector3d JointBase(const Eigen::Vector3d& world) const;  // world pose -> base refs
  void Finish(double t, AckResult result, std::string_view reason);
  void BeginSegment(double t);
  // Whether the `side` (0 right, 1 left) arm or the trunk still moves.
  bool ArmMoving(std::size_t side, const mjData& data) const;
  void HoldUpright(int side, const mjData& data);
  void KeepUpright(const mjData& data);

  OperatorModelConfig config_;
  std::mt19937_64& rng_;
  OperatorWelds welds_;
  std::array<std::string, kJoints> actuator_names_;

  // resolved at Start(model, data)
  std::array<int, kJoints> actuator_{};
  std::array<int, kJoints> qpos_{};
  std::array<int, kJoints> dof_{};
  std::array<double, kJoints> kp_{}, kv_{};
  std::array<double, kJoints> lower_{}, upper_{};
  std::array<int, 2> hand_site_{};
  Eigen::Vector3d body_origin_ = Eigen::Vector3d::Zero();
  const mjModel* model_ = nullptr;
  ReachPlanner reach_;  // plans the reaches on a scratch state, never the twin

  // the servo references and their velocities (feed-forward)
  std::array<double, kJoints> ref_{}, ref_velocity_{};

  // the plan
  std::array<Segment, kMaxSegments> plan_{};
  // the body at the end of the plan so far: posture, arms, base (joint coordinates)
  std::array<double, 2> planned_posture_{};
  std::array<std::array<double, 4>, 2> planned_arm_{};
  Eigen::Vector3d planned_base_ = Eigen::Vector3d::Zero();
  bool posture_pending_ = false;
  std::array<double, 2> posture_from_{};  // where a pending posture change starts
  double posture_seconds_ = 0.0;          // and how long it takes
  double pace_ = 1.0;                     // this run's pace factor (pace_log_sigma)
  std::uint64_t stream_seed_ = 0;         // drawn once from the caller's generator
  std::array<int, static_cast<std::size_t>(Behaviour::kPose) + 1> started_{};  // accepted, by kind
  std::array<StreamEngine, static_cast<std::size_t>(Stream::kCount)> streams_{};
  int plan_size_ = 0, segment_ = 0;
  bool active_ = false, segment_started_ = false;
  double segment_start_ = 0.0;
  std::array<double, kJoints> segment_from_{};
  Eigen::Vector2d line_from_ = Eigen::Vector2d::Zero();
  OperatorAck current_{};
  int next_id_ = 1;
  std::array<int, 2> held_{-1, -1};
  // per hand: the held object is kept upright (see KeepUpright)
  std::array<bool, 2> keep_upright_{false, false};
  std::array<std::array<mjtNum, 4>, 2> upright_quat_{};  // the orientation kept, world frame
  std::string_view failure_;                             // set by a segment that fails
  std::array<char, 96> failure_text_{};  // a failure's formatted text (no allocation when stepping)

  control::AckRing<OperatorAck, kAckCapacity> acks_;
};

}  // namespace conchrc::twin

#endif  // CONCHRC_TWIN_OPERATOR_MODEL_H_
