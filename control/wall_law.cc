#include "control/wall_law.h"

#include <vector>

#include "control/parameter_checks.h"
#include "control/reference_modification.h"

namespace hoverguard {

void WallLawParams::Validate(const std::string& path) const {
  RequirePositive(path + ".detection_range", detection_range);
  sigma.Validate(path + ".sigma");
  chi.Validate(path + ".chi");
}

WallLaw::WallLaw(const WallLawParams& params, const LawPlatform& platform)
    : params_((params.Validate("wall"), params)),
      filter_(params.sigma, std::make_shared<PiecewiseChi>(params.chi)),
      prefilter_(platform.prefilter) {}

std::unique_ptr<AvoidanceLawState> WallLaw::Initial(const LawVehicleState&) const {
  return std::make_unique<WallLawState>();
}

void WallLaw::Deliver(AvoidanceLawState& state, const PerceivedObstacles& obstacles,
                      const LawVehicleState& vehicle) const {
  WallLawState& s = static_cast<WallLawState&>(state);
  if (obstacles.planes.empty()) return;  // the wall is kept: Section V's wall never moves
  const Plane* nearest = &obstacles.planes.front();
  for (const Plane& plane : obstacles.planes) {
    if (plane.Distance(vehicle.p_I) < nearest->Distance(vehicle.p_I)) nearest = &plane;
  }
  s.wall = *nearest;
  s.has_wall = true;
}

SigmaMeasurement WallLaw::Measure(const WallLawState& s, const LawVehicleState& vehicle) const {
  SigmaMeasurement m;  // telemetric (and optical-flow) measurement of the wall
  m.d = s.wall.Distance(vehicle.p_I);
  m.detected = m.d < params_.detection_range;
  m.has_d_dot = params_.measure_d_dot;
  m.d_dot = s.wall.DistanceRate(vehicle.xdot_I);
  m.has_d_ddot = params_.measure_d_ddot;
  m.d_ddot = vehicle.xddot_I.dot(s.wall.n_I);
  m.phi_perp = -m.d_dot / m.d;
  return m;
}

SigmaOutput WallLaw::Sigma(const WallLawState& s, const LawVehicleState& vehicle) const {
  return filter_.Evaluate(s.sigma, Measure(s, vehicle));
}

LawOutput WallLaw::Evaluate(const AvoidanceLawState& state, const Eigen::Vector3d& stick_I,
                            const LawVehicleState& vehicle) const {
  const WallLawState& s = static_cast<const WallLawState&>(state);
  LawOutput out;
  out.limited_I = stick_I;
  if (!s.has_wall) {
    out.reference = ReferenceFilter::Output(s.prefilter);
    return out;
  }
  const SigmaOutput sigma = Sigma(s, vehicle);
  out.reference = ModifyReference(ReferenceFilter::Output(s.prefilter),
                                  {AvoidanceTerm{s.wall.n_I, sigma}});  // (10)
  out.correction_I = sigma.sigma * s.wall.n_I;
  out.sigma_max = sigma.sigma;
  out.sigma_max_plane = s.wall.id;
  out.planes = 1;
  out.intervening = out.correction_I.norm() > 0.05;
  return out;
}

void WallLaw::Step(AvoidanceLawState& state, const Eigen::Vector3d& stick_I,
                   const LawVehicleState& vehicle, const LawOutput&, double dt) const {
  WallLawState& s = static_cast<WallLawState&>(state);
  if (s.has_wall) s.sigma = filter_.Step(s.sigma, Measure(s, vehicle), dt);
  s.prefilter = prefilter_.Step(s.prefilter, stick_I, dt);
}

}  // namespace hoverguard
