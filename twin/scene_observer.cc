#include "twin/scene_observer.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>

namespace conchrc::twin {

SceneObserver::SceneObserver(const mjModel& model, std::vector<std::string> bodies,
                             const perception::ScenePerceptionConfig& config, std::uint64_t seed,
                             double rate_hz)
    : names_(std::move(bodies)),
      truth_(names_.size()),
      perception_(static_cast<int>(names_.size()), config, seed),
      rate_hz_(rate_hz),
      timestep_(model.opt.timestep) {
  // Poll takes at most one sample per physics step: a faster rate would silently be the
  // physics rate.
  const double physics_rate = 1.0 / model.opt.timestep;
  if (!(std::isfinite(rate_hz) && rate_hz > 0.0 && rate_hz <= physics_rate * (1.0 + 1e-9))) {
    throw perception::ScenePerceptionConfigError(
        "scene observer: rate_hz: expected a rate > 0 and at most the physics rate " +
        std::to_string(physics_rate) + " Hz, got " + std::to_string(rate_hz));
  }
  for (const std::string& name : names_) {
    const int id = mj_name2id(&model, mjOBJ_BODY, name.c_str());
    if (id < 0) throw UnknownBodyError("scene observer: no body named '" + name + "' in the model");
    ids_.push_back(id);
  }
}

std::span<const perception::Pose> SceneObserver::TruePoses(const mjData& data) {
  for (std::size_t i = 0; i < ids_.size(); ++i) {
    const int b = ids_[i];
    const mjtNum* p = data.xpos + 3 * b;
    const mjtNum* q = data.xquat + 4 * b;
    truth_[i].position = Eigen::Vector3d(p[0], p[1], p[2]);
    truth_[i].orientation = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
  }
  return truth_;
}

std::span<const perception::PoseObservation> SceneObserver::Observe(const mjData& data,
                                                                    double time_s) {
  return perception_.Observe(TruePoses(data), time_s);
}

bool SceneObserver::Poll(const mjData& data) {
  const double now = data.time - timestep_;  // when xpos and xquat were computed
  constexpr double kEps = 1e-9;              // round-off of k / rate against summed timesteps
  if (next_index_ < 0) {
    next_index_ = std::max(0LL, static_cast<long long>(std::ceil(now * rate_hz_ - kEps)));
  }
  if (static_cast<double>(next_index_) / rate_hz_ > now + kEps) return false;
  Observe(data, now);
  ++next_index_;
  while (static_cast<double>(next_index_) / rate_hz_ <= now + kEps) ++next_index_;
  return true;
}

int SceneObserver::index(const std::string& body) const {
  for (std::size_t i = 0; i < names_.size(); ++i) {
    if (names_[i] == body) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace conchrc::twin
