#include "control/controller.h"

namespace conchrc::control {

std::string_view ToString(Status status) {
  switch (status) {
    case Status::kRunning:
      return "running";
    case Status::kDone:
      return "done";
    case Status::kFailed:
      return "failed";
  }
  return "unknown";
}

std::string_view ToString(FailureReason reason) {
  switch (reason) {
    case FailureReason::kNone:
      return "none";
    case FailureReason::kInvalidGoal:
      return "invalid goal";
    case FailureReason::kStalled:
      return "stalled";
    case FailureReason::kNumerical:
      return "numerical";
  }
  return "unknown";
}

}  // namespace conchrc::control
