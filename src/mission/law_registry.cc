#include "src/mission/law_registry.h"

#include <cmath>
#include <stdexcept>

#include "control/ac_avoid_law.h"
#include "control/cbf_composite_law.h"
#include "control/cbf_law.h"
#include "control/hua_law.h"
#include "control/no_avoidance_law.h"
#include "control/px4_cp_law.h"
#include "control/px4_cp_velocity_law.h"

namespace hoverguard {
namespace {

// "hua": the mission's avoidance fields (mission_config.h), resolved.
std::unique_ptr<AvoidanceLaw> MakeHuaLaw(const MissionConfig& mission, const LawPlatform& platform,
                                         const LawParameters&) {
  const AvoidanceConfig& a = mission.avoidance;
  HuaLawParams p;
  p.sigma = a.sigma;
  p.chi = a.chi;
  p.measurement = {a.measure_d_dot, a.measure_d_ddot};
  p.measurement.phi_perp_from_flow = mission.perception.flow == FlowSource::kOpticalFlow;
  p.release_sigma = a.release_sigma;
  p.merge = a.merge;
  p.bound = ResolveReferenceBound(mission);
  p.braking = ResolveBrakingEnvelope(mission);
  p.clamp_stick_speed = a.clamp_stick_speed;
  p.max_safe_stick_speed = MaxSafeStickSpeed(p.braking, platform.sensing_range);
  return std::make_unique<HuaLaw>(p, platform);
}

}  // namespace

LawFactory PlatformLaw(PlatformLawFactory make) {
  return [make](const MissionConfig&, const LawPlatform& platform,
                const LawParameters& parameters) { return make(platform, parameters); };
}

const std::vector<RegisteredLaw>& LawRegistry() {
  static const std::vector<RegisteredLaw> laws = {
      {"hua", MakeHuaLaw},
      {"none", PlatformLaw(MakeNoAvoidanceLaw)},
      {"px4_cp", PlatformLaw(MakePx4CpLaw)},
      {"px4_cp_velocity", PlatformLaw(MakePx4CpVelocityLaw)},
      {"ac_avoid", PlatformLaw(MakeAcAvoidLaw)},
      {"cbf", PlatformLaw(MakeCbfLaw)},
      {"cbf_composite", PlatformLaw(MakeCbfCompositeLaw)},
  };
  return laws;
}

LawPlatform MissionLawPlatform(const MissionConfig& mission) {
  const FlightStackConfig& stack = mission.stack;
  LawPlatform p;
  p.dt_control = stack.dt * stack.control_decimation;
  p.prefilter = stack.reference_filter;
  p.max_horizontal_accel = MaxHorizontalAccel(stack.vehicle);
  p.vehicle_radius = mission.validation.shape.BoundingRadius();
  p.sensing_range = SensingRange(mission);
  p.perception_period = 1.0 / mission.perception.lidar.rate_hz;
  p.latency = mission.perception.latency;
  return p;
}

std::unique_ptr<AvoidanceLaw> MakeMissionLaw(const MissionConfig& mission) {
  const std::string& name = mission.avoidance.law;
  std::string known;
  for (const RegisteredLaw& law : LawRegistry()) {
    if (law.name == name) {
      const LawParameters parameters("mission.avoidance." + name, mission.avoidance.law_parameters);
      std::unique_ptr<AvoidanceLaw> made = law.make(mission, MissionLawPlatform(mission), parameters);
      parameters.RequireAllUsed();
      return made;
    }
    known += (known.empty() ? "" : ", ") + law.name;
  }
  throw std::invalid_argument("mission.avoidance.law = '" + name + "': unknown law (known: " +
                              known + ")");
}

}  // namespace hoverguard
