#include "control/pilot.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "control/parameter_checks.h"
#include "control/section_v_pilot.h"

namespace hoverguard {

const char* PilotKindName(PilotKind kind) {
  switch (kind) {
    case PilotKind::kSectionV: return "section_v";
    case PilotKind::kCareless: return "careless";
    case PilotKind::kRandom: return "random";
    case PilotKind::kProfile: return "profile";
  }
  return "unknown";
}

PilotKind ParsePilotKind(const std::string& path, const std::string& text) {
  for (PilotKind kind :
       {PilotKind::kSectionV, PilotKind::kCareless, PilotKind::kRandom, PilotKind::kProfile}) {
    if (text == PilotKindName(kind)) return kind;
  }
  throw std::invalid_argument(path + " = \"" + text +
                              "\": must be one of section_v, careless, random, profile");
}

const char* StickFrameName(StickFrame frame) {
  switch (frame) {
    case StickFrame::kWorld: return "world";
    case StickFrame::kHeading: return "heading";
  }
  return "unknown";
}

StickFrame ParseStickFrame(const std::string& path, const std::string& text) {
  for (StickFrame frame : {StickFrame::kWorld, StickFrame::kHeading}) {
    if (text == StickFrameName(frame)) return frame;
  }
  throw std::invalid_argument(path + " = \"" + text + "\": must be one of world, heading");
}

namespace {

void RequireFiniteVector(const std::string& path, const Eigen::Vector3d& v) {
  for (int j = 0; j < 3; ++j) RequireFinite(path + "[" + std::to_string(j) + "]", v[j]);
}

}  // namespace

void PilotParams::Validate(const std::string& path) const {
  RequirePositive(path + ".speed", speed);
  RequireFiniteVector(path + ".goal_I", goal_I);
  RequireNonNegative(path + ".goal_radius", goal_radius);
  RequireFiniteVector(path + ".random_mean", random_mean);
  RequirePositive(path + ".random_theta", random_theta);
  RequireNonNegative(path + ".random_sigma", random_sigma);
  RequirePositive(path + ".max_speed", max_speed);
  if (profile_t.size() != profile_v.size()) {
    throw std::invalid_argument(path + ".profile_v has " + std::to_string(profile_v.size()) +
                                " samples: must have one per " + path + ".profile_t (" +
                                std::to_string(profile_t.size()) + ")");
  }
  if (kind == PilotKind::kProfile && profile_t.empty()) {
    throw std::invalid_argument(path + ".profile_t is empty: the profile pilot needs samples");
  }
  for (size_t k = 0; k < profile_t.size(); ++k) {
    const std::string index = "[" + std::to_string(k) + "]";
    RequireFinite(path + ".profile_t" + index, profile_t[k]);
    RequireFiniteVector(path + ".profile_v" + index, profile_v[k]);
    if (k > 0) {
      RequireLess(path + ".profile_t[" + std::to_string(k - 1) + "]", profile_t[k - 1],
                  path + ".profile_t" + index, profile_t[k]);
    }
  }
}

Pilot::Pilot(const PilotParams& params) : params_(params) { params_.Validate("pilot"); }

Eigen::Vector3d Pilot::Profile(double t) const {
  const std::vector<double>& ts = params_.profile_t;
  if (t <= ts.front()) return params_.profile_v.front();
  if (t >= ts.back()) return params_.profile_v.back();
  const size_t k = std::upper_bound(ts.begin(), ts.end(), t) - ts.begin();  // ts[k-1] <= t < ts[k]
  const double w = (t - ts[k - 1]) / (ts[k] - ts[k - 1]);
  return (1.0 - w) * params_.profile_v[k - 1] + w * params_.profile_v[k];
}

Eigen::Vector3d Pilot::Stick(const PilotState& state, double t, const Eigen::Vector3d& p_I,
                             double yaw) const {
  Eigen::Vector3d v = Eigen::Vector3d::Zero();  // in params_.frame
  switch (params_.kind) {
    case PilotKind::kCareless: {  // world frame by construction
      const Eigen::Vector3d to_goal = params_.goal_I - p_I;
      const double distance = to_goal.norm();
      if (distance <= params_.goal_radius) return Eigen::Vector3d::Zero();  // also distance = 0
      return params_.speed / distance * to_goal;
    }
    case PilotKind::kSectionV: v = SectionVStick(t); break;
    case PilotKind::kProfile: v = Profile(t); break;
    case PilotKind::kRandom: {
      v = state.random_started ? state.random_v : params_.random_mean;
      if (!params_.random_vertical) v.z() = params_.random_mean.z();
      const double norm = v.norm();
      if (norm > params_.max_speed) v *= params_.max_speed / norm;
      break;
    }
  }
  if (params_.frame == StickFrame::kWorld) return v;
  const double c = std::cos(yaw), s = std::sin(yaw);  // (forward, right, down) -> NED
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y(), v.z()};
}

PilotState Pilot::Step(const PilotState& state, double dt, std::mt19937_64& rng) const {
  if (params_.kind != PilotKind::kRandom) return state;
  RequireNonNegative("pilot.Step.dt", dt);
  PilotState next = state;
  if (!next.random_started) {
    next.random_v = params_.random_mean;
    next.random_started = true;
  }
  // Exact OU transition over dt: mean reversion e^{-theta dt}, innovation std sigma sqrt(1 - e^{-2 theta dt}).
  const double decay = std::exp(-params_.random_theta * dt);
  const double spread = params_.random_sigma * std::sqrt(-std::expm1(-2.0 * params_.random_theta * dt));
  std::normal_distribution<double> normal(0.0, 1.0);
  const int axes = params_.random_vertical ? 3 : 2;
  for (int j = 0; j < axes; ++j) {
    next.random_v[j] = params_.random_mean[j] + decay * (next.random_v[j] - params_.random_mean[j]) +
                       spread * normal(rng);
  }
  if (!params_.random_vertical) next.random_v.z() = params_.random_mean.z();
  return next;
}

}  // namespace hoverguard
