// Checks of incoming measured joint states before anything acts on them (issue 14, Safety):
// a message with arrays of the wrong length, a joint name nobody declared, a repeated name, a
// NaN or infinite value, or a stamp older than max_age (or further than max_age in the future:
// another clock) is rejected as a whole and counted by reason; an accepted one says, per
// entry, which known joint it is (or that it is a declared but ignored one).
//
// The message is plain data (names, positions, velocities, efforts, stamp), so the same check
// serves sensor_msgs/JointState, the youBot's and Baxter's states, and tests. Pure C++;
// Check does not allocate once the index buffer has grown to the largest message.
#ifndef CONCHRC_CONTROL_STATE_VALIDATOR_H_
#define CONCHRC_CONTROL_STATE_VALIDATOR_H_

#include <array>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace conchrc::control {

enum class StateRejection {
  kNone,
  kWrongLength,   // positions not one per name, velocities or efforts neither empty nor so
  kUnknownJoint,  // a name neither known nor declared ignored
  kDuplicateJoint,
  kNonFinite,  // NaN or infinity in a position, velocity or effort, or in the stamp
  kStale,      // stamp older than max_age, or more than max_age ahead of now
};
inline constexpr int kStateRejectionCount = 6;
std::string_view ToString(StateRejection rejection);

struct JointStateView {
  double stamp = 0.0;  // s, on the cycle's clock
  std::span<const std::string> names;
  std::span<const double> positions;
  std::span<const double> velocities;  // empty, or one per name
  std::span<const double> efforts;     // empty, or one per name
};

class StateValidator {
 public:
  static constexpr int kIgnored = -1;
  // `known`: the joints the mirror uses, indexed 0..n-1 in this order; `ignored`: names a
  // message may carry that are not used (Baxter's torso_t0, say). Throws std::invalid_argument
  // for a repeated name or max_age not positive.
  StateValidator(std::vector<std::string> known, std::vector<std::string> ignored, double max_age);

  // Checks `message` at time `now`. Accepted: kNone, and indices() gives per entry the known
  // joint's index or kIgnored. Rejected: the reason, counted.
  StateRejection Check(const JointStateView& message, double now);
  std::span<const int> indices() const { return {indices_.data(), count_}; }

  long long accepted() const { return accepted_; }
  long long rejected(StateRejection reason) const { return rejected_[static_cast<size_t>(reason)]; }
  long long rejected_total() const;
  const std::vector<std::string>& known() const { return known_; }

 private:
  StateRejection Reject(StateRejection reason);

  std::vector<std::string> known_;
  std::unordered_map<std::string_view, int> index_;  // views into known_ and ignored_
  std::vector<std::string> ignored_;
  double max_age_;
  std::vector<int> indices_;
  std::vector<unsigned char> seen_;  // per known joint, within one message
  size_t count_ = 0;
  long long accepted_ = 0;
  std::array<long long, kStateRejectionCount> rejected_{};
};

}  // namespace conchrc::control

#endif  // CONCHRC_CONTROL_STATE_VALIDATOR_H_
