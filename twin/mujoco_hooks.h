// MuJoCo's process-wide error and warning hooks.
//
// The 2.2.2 defaults append to MUJOCO_LOG.TXT in the working directory and, on errors, print and
// wait for Enter before exiting. The twin replaces both: errors become MujocoError exceptions
// (MuJoCo's C code is built with unwind tables on x86-64 Linux, so an exception thrown from the
// hook unwinds through it), warnings go to the log sink.
#ifndef CONCHRC_TWIN_MUJOCO_HOOKS_H_
#define CONCHRC_TWIN_MUJOCO_HOOKS_H_

#include <mujoco/mujoco.h>

#include <functional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace conchrc::twin {

// An error raised by MuJoCo itself through mju_error (a broken model or API misuse).
class MujocoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Installs the hooks once per process; later calls do nothing. Thread-safe.
void InstallMujocoHooks();

// Where MuJoCo warnings go (default: standard error with a "mujoco warning:" prefix). The sink
// is process-wide, like the hooks; tests replace it to turn warnings into failures.
using WarningSink = std::function<void(std::string_view message)>;
void SetMujocoWarningSink(WarningSink sink);

// Names the warnings MuJoCo counted in data.warning[] since the last ClearWarnings (for example
// "mjWARN_BADQACC x3"), empty if none. The physics loop calls this after stepping instead of
// throwing inside the step.
std::string DescribeWarnings(const mjData& data);
void ClearWarnings(mjData* data);

}  // namespace conchrc::twin

#endif  // CONCHRC_TWIN_MUJOCO_HOOKS_H_
