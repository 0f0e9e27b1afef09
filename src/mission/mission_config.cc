#include "src/mission/mission_config.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "control/parameter_checks.h"
#include "control/section_v_pilot.h"

namespace hoverguard {

const char* PerceptionModeName(PerceptionMode mode) {
  return mode == PerceptionMode::kOracle ? "oracle" : "lidar";
}

PerceptionMode ParsePerceptionMode(const std::string& path, const std::string& text) {
  if (text == "lidar") return PerceptionMode::kLidar;
  if (text == "oracle") return PerceptionMode::kOracle;
  throw std::invalid_argument(path + " = \"" + text + "\": must be \"lidar\" or \"oracle\"");
}

const char* FlowSourceName(FlowSource source) {
  return source == FlowSource::kOpticalFlow ? "optical_flow" : "geometry";
}

FlowSource ParseFlowSource(const std::string& path, const std::string& text) {
  if (text == "geometry") return FlowSource::kGeometry;
  if (text == "optical_flow") return FlowSource::kOpticalFlow;
  throw std::invalid_argument(path + " = \"" + text + "\": must be \"geometry\" or \"optical_flow\"");
}

LidarConfig PerceptionConfig::MissionLidar() {
  LidarConfig lidar = Spinning16Lidar();
  lidar.max_range = 40.0;
  lidar.noise.range_sigma = 0.02;
  lidar.mount.mode = MountMode::kGyroStabilised;
  return lidar;
}

LocalMapParams PerceptionConfig::MissionMap() {
  LocalMapParams map;
  map.max_range = 9.0;
  map.window_radius = 14.0;
  return map;
}

PlaneExtractionParams PerceptionConfig::MissionPlaneExtraction() {
  PlaneExtractionParams planes;
  planes.d_star = std::numeric_limits<double>::quiet_NaN();
  planes.range_margin = 4.0;
  return planes;
}

PlaneExtractionParams PerceptionConfig::PlanesFor(double d_star) const {
  PlaneExtractionParams params = planes;
  params.d_star = d_star;
  return params;
}

void PerceptionConfig::Validate(const std::string& path, double d_star) const {
  lidar.Validate(path + ".lidar");
  map.Validate(path + ".map");
  PlanesFor(d_star).Validate(path + ".planes");
  tracker.Validate(path + ".tracker");
  oracle.Validate(path + ".oracle");
  RequireNonNegative(path + ".latency", latency);
  if (flow == FlowSource::kOpticalFlow) optical_flow.Validate(path + ".optical_flow");
}

void AvoidanceConfig::Validate(const std::string& path) const {
  if (law.empty()) throw std::invalid_argument(path + ".law: must name a law");
  // Law hua's fields, named as in the mission file: sigma's and chi's directly under `path`.
  sigma.Validate(path);
  chi.Validate(path);
  RequirePositive(path + ".release_sigma", release_sigma);
  RequireInRange(path + ".braking.safety_factor", braking_safety_factor, 1e-6, 1.0);
  RequireNonNegative(path + ".braking.stop_margin", stop_margin);
  RequireNonNegative(path + ".braking.velocity_loop_lag", velocity_loop_lag);
  if (!derive_braking) braking.Validate(path + ".braking");
  merge.Validate(path + ".merge");
  RequireNonNegative(path + ".max_reference_speed_mps", max_reference_speed_mps);
  RequireNonNegative(path + ".max_reference_accel_mps2", max_reference_accel_mps2);
  if (!(reference_bound_knee > 0.0 && reference_bound_knee < 1.0)) {
    throw std::invalid_argument(path + ".reference_bound_knee = " + FormatValue(reference_bound_knee) +
                                ": must be in (0, 1)");
  }
}

void SelectLaw(AvoidanceConfig& avoidance, const std::string& law) {
  if (law == avoidance.law) return;
  avoidance.law = law;
  avoidance.law_parameters.clear();
}

void ValidationConfig::Validate(const std::string& path) const {
  shape.Validate(path + ".shape");
  RequirePositive(path + ".clearance_radius", clearance_radius);
}

void FailureConfig::Validate(const std::string& path) const {
  RequireNonNegative(path + ".max_speed_mps", max_speed_mps);
  RequirePositive(path + ".max_distance_m", max_distance_m);
}

FlightStackConfig MissionConfig::MissionFlightStack() {
  FlightStackConfig stack;
  stack.vehicle.limits.enabled = true;
  stack.controller.mass = stack.vehicle.mass;
  stack.observer.mass = stack.vehicle.mass;
  stack.inner_loop.inertia_diagonal = stack.vehicle.inertia_diagonal;
  stack.control_decimation = 2;
  stack.log_interval = 0.02;
  return stack;
}

void MissionConfig::Validate(const std::string& path) const {
  // Each part under its path in the mission file (worlds/README.md): the file's layout is the
  // mission's, so a message names the field as written ("mission.vehicle.mass"; the loader passes
  // "" for "vehicle.mass"). A few fields are named otherwise by their part's own Validate()
  // (vehicle.inertia as inertia_diagonal, controller.observer_bandwidth as observer.bandwidth,
  // pilot.goal as goal_I, ...): the loader checks each of those as it reads it, so a mission
  // file never meets those names.
  const std::string p = path.empty() ? "" : path + ".";
  if (world_file.empty()) throw std::invalid_argument(p + "world: must name a world file");
  stack.vehicle.Validate(p + "vehicle");
  validation.shape.Validate(p + "vehicle.shape");
  stack.controller.Validate(p + "controller");
  stack.inner_loop.Validate(p + "controller");
  stack.observer.Validate(p + "controller.observer");
  stack.reference_filter.Validate(p + "controller.prefilter");
  for (int i = 0; i < 3; ++i) RequireFinite(p + "wind[" + std::to_string(i) + "]", stack.wind_I[i]);
  stack.Validate(p + "timing");  // dt, the control decimation, log_interval (its parts: above)
  avoidance.Validate(p + "avoidance");
  perception.lidar.pattern.Validate(p + "perception.lidar");
  perception.Validate(p + "perception", avoidance.chi.d_star);
  if (perception.flow == FlowSource::kOpticalFlow) {  // who reads phi_perp
    const std::string field = p + "perception.flow = optical_flow: ";
    if (avoidance.law != "hua") {
      throw std::invalid_argument(field + "law " + avoidance.law + " does not read phi_perp (law "
                                  "hua's modes optical_flow and telemetry_optical_flow do)");
    }
    if (avoidance.sigma.mode != SigmaMode::kOpticalFlow &&
        avoidance.sigma.mode != SigmaMode::kTelemetryOpticalFlow) {
      throw std::invalid_argument(field + "avoidance.mode " + SigmaModeName(avoidance.sigma.mode) +
                                  " does not read phi_perp (give avoidance.mode: optical_flow or "
                                  "telemetry_optical_flow)");
    }
  }
  pilot.Validate(p + "pilot");
  for (int i = 0; i < 3; ++i) {
    RequireFinite(p + "start.position[" + std::to_string(i) + "]", start.p_I[i]);
    RequireFinite(p + "goal.position[" + std::to_string(i) + "]", goal.p_I[i]);
  }
  RequireFinite(p + "start.yaw", start.yaw_deg);
  RequirePositive(p + "goal.radius", goal.radius);
  RequirePositive(p + "duration", duration);
  if (duration / stack.dt > 1e9) {
    throw std::invalid_argument(p + "duration = " + FormatValue(duration) +
                                ": more than 1e9 dynamics steps");
  }
  validation.Validate(p + "validation");
  batch.Validate(p + "batch");
  failure.Validate(p + "failure");
  // ---- faults (issue 14) ----
  ValidateFaults(faults, p + "faults", stack.vehicle.limits, perception.lidar.min_range);
  ValidateFaultVariations(batch.faults, faults, p + "batch.faults", stack.vehicle.limits,
                          perception.lidar.min_range);
  // ---- end faults ----
}

double ThrustMax(const VehicleParams& vehicle) {
  return vehicle.limits.enabled ? vehicle.limits.thrust_max : 2.0 * vehicle.mass * vehicle.gravity;
}

double MaxHorizontalAccel(const VehicleParams& vehicle) {
  const double a_thrust = ThrustMax(vehicle) / vehicle.mass;
  return std::sqrt(std::max(0.0, a_thrust * a_thrust - vehicle.gravity * vehicle.gravity));
}

BrakingEnvelopeParams ResolveBrakingEnvelope(const MissionConfig& mission) {
  const AvoidanceConfig& avoidance = mission.avoidance;
  if (!avoidance.derive_braking) return avoidance.braking;
  const FlightStackConfig& stack = mission.stack;
  BrakingEnvelopeParams braking = avoidance.braking;
  braking.deceleration =
      AvailableDeceleration(ThrustMax(stack.vehicle), stack.vehicle.mass, stack.vehicle.gravity,
                            stack.controller.alpha, avoidance.braking_safety_factor);
  braking.latency = 1.0 / mission.perception.lidar.rate_hz + mission.perception.latency +
                    3.0 / stack.reference_filter.bandwidth + avoidance.velocity_loop_lag;
  braking.stop_distance = mission.validation.shape.BoundingRadius() + avoidance.stop_margin;
  return braking;
}

ReferenceBoundParams ResolveReferenceBound(const MissionConfig& mission) {
  const AvoidanceConfig& avoidance = mission.avoidance;
  ReferenceBoundParams bound;
  if (!avoidance.bound_reference) return bound;
  bound.knee = avoidance.reference_bound_knee;
  bound.max_accel = avoidance.max_reference_accel_mps2 > 0.0
                        ? avoidance.max_reference_accel_mps2
                        : MaxHorizontalAccel(mission.stack.vehicle);
  bound.max_speed = avoidance.max_reference_speed_mps > 0.0
                        ? avoidance.max_reference_speed_mps
                        : std::sqrt(2.0 * bound.max_accel * SensingRange(mission));
  if (!(bound.max_accel > 0.0)) {
    throw std::invalid_argument("mission.vehicle.limits.thrust_max = " +
                                FormatValue(ThrustMax(mission.stack.vehicle)) + ": the vehicle cannot hover, so no reference bound can be derived "
                                "(give avoidance.max_reference_accel_mps2)");
  }
  return bound;
}

double PlaneReportRange(const MissionConfig& mission) {
  return mission.avoidance.chi.d_star + mission.perception.planes.range_margin;
}

double SensingRange(const MissionConfig& mission) {
  const double reported = PlaneReportRange(mission);
  if (mission.perception.mode == PerceptionMode::kOracle) return reported;
  return std::min({mission.perception.lidar.max_range, mission.perception.map.max_range, reported});
}

double MaxSpeedBound(const MissionConfig& mission) {
  if (mission.failure.max_speed_mps > 0.0) return mission.failure.max_speed_mps;
  const PilotParams& pilot = mission.pilot;
  double stick = 0.0;
  switch (pilot.kind) {
    case PilotKind::kCareless: stick = pilot.speed; break;
    case PilotKind::kRandom: stick = pilot.max_speed; break;
    case PilotKind::kProfile:
      for (const Eigen::Vector3d& v : pilot.profile_v) stick = std::max(stick, v.norm());
      break;
    case PilotKind::kSectionV:  // its largest phase, whatever the duration: 20 m/s (the sine
                                // phase peaks at 13 m/s)
      for (const StickPhase& phase : SectionVConstantPhases(std::numeric_limits<double>::max())) {
        stick = std::max(stick, std::abs(phase.stick));
      }
      break;
  }
  // Injected gusts (faults) add to the wind the vehicle may drift with: 0 without any.
  const double gusts = VehicleFaultsOf(mission.faults).MaxGustSpeed();
  return 3.0 * (stick + mission.stack.wind_I.norm() + gusts) + 10.0;
}

}  // namespace hoverguard
