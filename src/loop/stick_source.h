#pragma once
// Where the pilot's stick x_dot_xi comes from (the loop's fourth input, beside the three seams):
// a mission's pilot model (src/mission/pilot_stick.h: control/pilot.h with the vehicle's
// heading) or a given profile of time (ProfileStick below: Section V's stick). Its state (the
// random pilot's process) and generator are the loop's (LoopState::pilot, pilot_rng).

#include <functional>
#include <random>

#include <Eigen/Core>

#include "control/pilot.h"
#include "src/vehicle/rigid_body_dynamics.h"

namespace hoverguard {

class StickSource {
 public:
  virtual ~StickSource() = default;
  // The stick in the world frame at time t (control ticks).
  virtual Eigen::Vector3d Stick(const PilotState& state, double t,
                                const RigidBodyState& body) const = 0;
  // Advances the pilot over a control interval dt (after the tick's Stick()).
  virtual void Step(PilotState&, std::mt19937_64&, double) const {}
};

using StickFunction = std::function<Eigen::Vector3d(double t)>;

// A stick that is a function of time only.
class ProfileStick : public StickSource {
 public:
  explicit ProfileStick(StickFunction stick) : stick_(std::move(stick)) {}
  Eigen::Vector3d Stick(const PilotState&, double t, const RigidBodyState&) const override {
    return stick_(t);
  }

 private:
  StickFunction stick_;
};

}  // namespace hoverguard
