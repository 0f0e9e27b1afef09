#include "control/hua_law.h"

#include <stdexcept>
#include <string>

#include "control/parameter_checks.h"

namespace hoverguard {

HuaLaw::HuaLaw(const HuaLawParams& params, const LawPlatform& platform)
    : params_((params.braking.Validate("avoidance.braking"), params)),
      avoidance_(params.sigma, std::make_shared<PiecewiseChi>(params.chi), params.release_sigma,
                 params.merge, params.bound),
      prefilter_(platform.prefilter) {
  // The clamp needs a speed to clamp to (+inf: the envelope disabled); without it any value goes.
  if (params.measurement.phi_perp_from_flow && params.sigma.mode != SigmaMode::kOpticalFlow &&
      params.sigma.mode != SigmaMode::kTelemetryOpticalFlow) {
    throw std::invalid_argument(std::string("avoidance.mode = ") + SigmaModeName(params.sigma.mode) +
                                ": does not read the optical flow phi_perp (optical_flow and "
                                "telemetry_optical_flow do)");
  }
  if (params.clamp_stick_speed && !(params.max_safe_stick_speed > 0.0)) {
    throw std::invalid_argument(
        "avoidance.clamp_stick_speed: the safe stick speed is " +
        FormatValue(params.max_safe_stick_speed) +
        " m/s (the sensing range does not exceed avoidance.braking.stop_distance): nothing to "
        "clamp to");
  }
}

std::unique_ptr<AvoidanceLawState> HuaLaw::Initial(const LawVehicleState&) const {
  return std::make_unique<HuaLawState>();
}

void HuaLaw::Deliver(AvoidanceLawState& state, const PerceivedObstacles& obstacles,
                     const LawVehicleState& vehicle) const {
  HuaLawState& s = static_cast<HuaLawState&>(state);
  s.known_planes = obstacles.planes;
  s.avoidance = avoidance_.UpdatePlanes(s.avoidance, s.known_planes, vehicle.p_I);
}

LawOutput HuaLaw::Evaluate(const AvoidanceLawState& state, const Eigen::Vector3d& stick_I,
                           const LawVehicleState& vehicle) const {
  const HuaLawState& s = static_cast<const HuaLawState&>(state);
  Eigen::Vector3d limited = stick_I;
  if (params_.clamp_stick_speed && limited.norm() > params_.max_safe_stick_speed) {
    limited *= params_.max_safe_stick_speed / limited.norm();
  }
  const StickLimit envelope = LimitStick(params_.braking, limited, s.known_planes, vehicle.p_I);
  const MultiPlaneAvoidanceOutput avoid =
      avoidance_.Evaluate(s.avoidance, ReferenceFilter::Output(s.prefilter), vehicle.p_I,
                          vehicle.xdot_I, vehicle.xddot_I, params_.measurement);  // eq. (10)
  LawOutput out;
  out.reference = avoid.reference;
  out.limited_I = envelope.stick_I;
  out.correction_I = avoid.sigma_sum_I;
  out.sigma_max = avoid.sigma_max;
  out.sigma_max_plane = avoid.sigma_max_plane_id;
  out.planes = static_cast<int>(s.avoidance.planes.size());
  out.intervening = avoid.sigma_sum_I.norm() > 0.05 || envelope.limited;
  return out;
}

void HuaLaw::Step(AvoidanceLawState& state, const Eigen::Vector3d&, const LawVehicleState& vehicle,
                  const LawOutput& output, double dt) const {
  HuaLawState& s = static_cast<HuaLawState&>(state);
  avoidance_.StepInPlace(&s.avoidance, vehicle.p_I, vehicle.xdot_I, vehicle.xddot_I, dt,
                         params_.measurement);
  s.prefilter = prefilter_.Step(s.prefilter, output.limited_I, dt);
}

std::vector<Plane> HuaLaw::FlowPlanes(const AvoidanceLawState& state) const {
  const HuaLawState& s = static_cast<const HuaLawState&>(state);
  std::vector<Plane> planes;
  planes.reserve(s.avoidance.planes.size());
  for (const PlaneSigmaState& entry : s.avoidance.planes) {
    if (entry.present) planes.push_back(entry.plane);
  }
  return planes;
}

void HuaLaw::DeliverFlow(AvoidanceLawState& state, const NormalFlowUpdate& flow) const {
  HuaLawState& s = static_cast<HuaLawState&>(state);
  s.avoidance = avoidance_.DeliverFlow(s.avoidance, flow);
}

}  // namespace hoverguard
