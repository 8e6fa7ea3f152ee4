// Look-alike twin trials for HAR (issue 17): the simulated operator performs pairs of activities
// that look alike from the right wrist, as the public wrist-accelerometer dataset's hardest pairs
// do (standup_chair / getup_bed, walk / climb_stairs, pour_water / drink_glass), each with
// natural variability, in the dataset's layout: seven activities are modelled (<activity>_MODEL
// trials and test trials), six are only unrelated test activities (negatives for every model),
// like the dataset's 14 activities of which 7 are modelled.
//
// What the operator does (twin/operator_model.h; trunk crouch [m] and bend [rad], right arm
// joints; every duration, depth, lean and arm pose drawn per performance):
//   modelled
//   - sit_down: from standing, lean forward while lowering, settle on a chair (crouch about
//     -0.4 m), trunk nearly upright, hands on the thighs;
//   - stand_up: from that seat, lean forward, rise, straighten up;
//   - get_up: from a low bed-like seat with the trunk bent far forward (0.8 .. 1.05 rad: the
//     body has no joint to lie down), push off with the right hand, rise, straighten up;
//   - walk: walking 1.2 .. 2.0 m straight ahead (the twin has no gait: what the wrist feels
//     is the body's acceleration, cruise and braking);
//   - step: one step of 0.25 .. 0.45 m ahead, the twin's nearest to a stair's step (no height);
//   - pour: reach forward over the table, tilt the hand down with the elbow raised sideways
//     (pouring from a jug; the body has no forearm roll) and hold, back;
//   - drink: bring the hand to the mouth, tilt the wrist up and hold, back.
//   unmodelled (test trials only)
//   - lie_down: from standing down onto the low seat, the trunk bending far forward (the reverse
//     of get_up);
//   - reach: the pour's forward reach held, without the wrist's tilt;
//   - idle: standing, arms hanging;
//   - look_around: turning the body to look left and right (the final check);
//   - pick_up, put_down: the scenario's gestures (no model in this set).
// Each performance starts from the end of the one before (standing upright with the arm
// hanging, or seated for stand_up and get_up) after a drawn pause; a trial runs from a drawn
// lead (0 .. lead_s) before the motion to tail_s after it. The operator first turns away from
// the table so that leaning forward meets nothing.
#ifndef CONCHRC_APP_EVALUATION_LOOKALIKE_TRIALS_H_
#define CONCHRC_APP_EVALUATION_LOOKALIKE_TRIALS_H_

#include <array>
#include <cstdint>
#include <string_view>
#include <vector>

#include "perception/accel_dataset.h"
#include "twin/cell.h"
#include "twin/imu_sampler.h"
#include "twin/operator_model.h"

namespace conchrc::app {

// The modelled activities (model and test trials) and the unmodelled ones (test trials only),
// each in name order.
inline constexpr std::array<std::string_view, 7> kLookalikeModelled = {
    "drink", "get_up", "pour", "sit_down", "stand_up", "step", "walk"};
inline constexpr std::array<std::string_view, 6> kLookalikeUnmodelled = {
    "idle", "lie_down", "look_around", "pick_up", "put_down", "reach"};

// Defaults and valid values: model_trials 0 or >= 3 (per modelled activity and session),
// test_trials >= 0 (per activity and session), one of them > 0; sessions >= 1; lead_s, tail_s
// >= 0. Session i is a fresh twin seeded seed + i (the operator's draws, the watch's bias and
// noise), as in OperatorTrialsConfig: hold test sessions out by seed.
struct LookalikeTrialsConfig {
  int model_trials = 8;
  int test_trials = 4;
  int sessions = 1;
  double lead_s = 0.3;
  double tail_s = 0.4;
  std::uint64_t seed = 1;
  twin::OperatorModelConfig operator_config;  // sloppy_gesture_probability forced to 0
  twin::ImuSamplerConfig imu;
};

// All 13 activities sorted by name, each holding the sessions' trials session after session;
// unmodelled activities have test trials only. Throws std::invalid_argument for invalid counts;
// aborts if the twin raises a MuJoCo warning or rejects a planned behaviour.
std::vector<perception::ActivityTrials> RecordLookalikeTrials(const twin::Cell& cell,
                                                              const LookalikeTrialsConfig& config);

}  // namespace conchrc::app

#endif  // CONCHRC_APP_EVALUATION_LOOKALIKE_TRIALS_H_
