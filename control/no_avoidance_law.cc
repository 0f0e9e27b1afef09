#include "control/no_avoidance_law.h"

namespace hoverguard {

NoAvoidanceLaw::NoAvoidanceLaw(const LawPlatform& platform) : prefilter_(platform.prefilter) {}

std::unique_ptr<AvoidanceLawState> NoAvoidanceLaw::Initial(const LawVehicleState&) const {
  return std::make_unique<NoAvoidanceLawState>();
}

void NoAvoidanceLaw::Deliver(AvoidanceLawState&, const PerceivedObstacles&,
                             const LawVehicleState&) const {}

LawOutput NoAvoidanceLaw::Evaluate(const AvoidanceLawState& state, const Eigen::Vector3d& stick_I,
                                   const LawVehicleState&) const {
  LawOutput out;
  out.reference = ReferenceFilter::Output(static_cast<const NoAvoidanceLawState&>(state).prefilter);
  out.limited_I = stick_I;
  return out;
}

void NoAvoidanceLaw::Step(AvoidanceLawState& state, const Eigen::Vector3d& stick_I,
                          const LawVehicleState&, const LawOutput&, double dt) const {
  NoAvoidanceLawState& s = static_cast<NoAvoidanceLawState&>(state);
  s.prefilter = prefilter_.Step(s.prefilter, stick_I, dt);
}

std::unique_ptr<AvoidanceLaw> MakeNoAvoidanceLaw(const LawPlatform& platform,
                                                 const LawParameters&) {
  return std::make_unique<NoAvoidanceLaw>(platform);
}

}  // namespace hoverguard
