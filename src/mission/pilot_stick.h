#pragma once
// A mission's pilot model (control/pilot.h) as the loop's stick source (src/loop/stick_source.h):
// the stick at time t from the vehicle's position and heading (sensing/sensor_mount.h,
// BodyHeading), the random pilot stepped with the loop's generator.

#include "control/pilot.h"
#include "src/loop/stick_source.h"

namespace hoverguard {

class PilotStick : public StickSource {
 public:
  explicit PilotStick(const PilotParams& params) : pilot_(params) {}  // validates, path "pilot"
  Eigen::Vector3d Stick(const PilotState& state, double t,
                        const RigidBodyState& body) const override;
  void Step(PilotState& state, std::mt19937_64& rng, double dt) const override;

 private:
  Pilot pilot_;
};

}  // namespace hoverguard
