#include "src/mission/pilot_stick.h"

#include "sensing/sensor_mount.h"

namespace hoverguard {

Eigen::Vector3d PilotStick::Stick(const PilotState& state, double t,
                                  const RigidBodyState& body) const {
  return pilot_.Stick(state, t, body.p_I, BodyHeading(body.q_IB));
}

void PilotStick::Step(PilotState& state, std::mt19937_64& rng, double dt) const {
  state = pilot_.Step(state, dt, rng);
}

}  // namespace hoverguard
