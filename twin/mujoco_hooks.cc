#include "twin/mujoco_hooks.h"

#include <array>
#include <iostream>
#include <mutex>
#include <string>
#include <utility>

namespace conchrc::twin {
namespace {

std::mutex& SinkMutex() {
  static std::mutex mutex;
  return mutex;
}

WarningSink& Sink() {
  static WarningSink sink = [](std::string_view message) {
    std::cerr << "mujoco warning: " << message << '\n';
  };
  return sink;
}

void ThrowOnError(const char* message) { throw MujocoError(std::string("MuJoCo: ") + message); }

void ForwardWarning(const char* message) {
  std::lock_guard lock(SinkMutex());
  if (Sink()) Sink()(message);
}

// Names of mjtWarning in enum order (mjmodel.h, MuJoCo 2.2.2).
constexpr std::array<const char*, mjNWARNING> kWarningNames = {
    "mjWARN_INERTIA", "mjWARN_CONTACTFULL", "mjWARN_CNSTRFULL", "mjWARN_VGEOMFULL",
    "mjWARN_BADQPOS", "mjWARN_BADQVEL",     "mjWARN_BADQACC",   "mjWARN_BADCTRL"};

}  // namespace

void InstallMujocoHooks() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = ThrowOnError;
    mju_user_warning = ForwardWarning;
  });
}

void SetMujocoWarningSink(WarningSink sink) {
  InstallMujocoHooks();
  std::lock_guard lock(SinkMutex());
  Sink() = std::move(sink);
}

std::string DescribeWarnings(const mjData& data) {
  std::string text;
  for (int i = 0; i < mjNWARNING; ++i) {
    if (data.warning[i].number > 0) {
      if (!text.empty()) text += ", ";
      text += kWarningNames[static_cast<std::size_t>(i)];
      text += " x" + std::to_string(data.warning[i].number);
    }
  }
  return text;
}

void ClearWarnings(mjData* data) {
  for (int i = 0; i < mjNWARNING; ++i) {
    data->warning[i].number = 0;
    data->warning[i].lastinfo = 0;
  }
}

}  // namespace conchrc::twin
