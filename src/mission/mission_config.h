#pragma once
// A mission: a world, a vehicle with its flight stack and limits, a perception chain, an
// avoidance law, a pilot, a start and a goal. Every field is defaulted (a minimal mission file
// only names its world); the YAML schema is documented in worlds/README.md and read by
// mission_loader.h. Validate() checks everything a run relies on, naming the field.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "control/braking_envelope.h"
#include "control/chi_function.h"
#include "control/pilot.h"
#include "control/plane_merge.h"
#include "control/reference_bound.h"
#include "control/sigma_filter.h"
#include "sensing/lidar.h"
#include "sensing/local_map.h"
#include "sensing/optical_flow_sensor.h"
#include "sensing/plane_extraction.h"
#include "sensing/plane_tracker.h"
#include "src/faults/fault_config.h"
#include "src/mission/oracle_perception.h"
#include "src/validation/vehicle_shape.h"
#include "src/vehicle/flight_stack_config.h"

namespace hoverguard {

enum class PerceptionMode {
  kLidar,   // lidar -> local map -> plane extraction -> tracker (sensing/)
  kOracle,  // planes from the ground truth: every surface's true tangent plane (oracle_perception.h)
};
const char* PerceptionModeName(PerceptionMode mode);  // "lidar", "oracle"
PerceptionMode ParsePerceptionMode(const std::string& path, const std::string& text);

// Where law hua's optical-flow sigma modes (Lemma 2, Section IV) take phi_perp from.
enum class FlowSource {
  kGeometry,     // -d_dot/d from each plane and the vehicle's velocity (at control rate)
  kOpticalFlow,  // an optical-flow sensor per plane (src/mission/flow_sensing.h)
};
const char* FlowSourceName(FlowSource source);  // "geometry", "optical_flow"
FlowSource ParseFlowSource(const std::string& path, const std::string& text);

struct PerceptionConfig {
  PerceptionMode mode = PerceptionMode::kLidar;
  // phi_perp's source; optical_flow needs law hua with mode optical_flow or
  // telemetry_optical_flow (MissionConfig::Validate), and works with either mode above.
  FlowSource flow = FlowSource::kGeometry;
  OpticalFlowConfig optical_flow;  // flow: optical_flow only (its directions are not used)
  LidarConfig lidar = MissionLidar();  // its rate_hz is the perception update rate in both modes
  LocalMapParams map = MissionMap();
  // The plane extractor's parameters but d*: the mission's one d* is the law's
  // (AvoidanceConfig::chi.d_star), which perception is given (PlanesFor); planes.d_star is NaN
  // here, so an extractor built from these alone is refused rather than run with another d*.
  // range_margin sets how far beyond d* planes are still reported (the braking envelope uses
  // them): PlaneReportRange().
  PlaneExtractionParams planes = MissionPlaneExtraction();
  PlaneTrackerParams tracker;
  OracleParams oracle;  // oracle mode: how the true surfaces are grouped into planes
  double latency = 0.0;  // [s] >= 0: a scan's planes reach the controller this much later
  // A 16x1800 lidar with 2 cm range noise, 0.5-40 m, gyro-stabilised (the paper's option i).
  static LidarConfig MissionLidar();
  // 0.1 m voxels within 9 m (beyond the planes' crop radius d* + range_margin + fit_radius_max,
  // 7.5 m at the defaults), remembered within 14 m: the map's cost grows with the ground area in
  // range.
  static LocalMapParams MissionMap();
  // The sensing issue's defaults with range_margin = 4 m (and d_star NaN: not the mission's).
  static PlaneExtractionParams MissionPlaneExtraction();
  // The extractor's parameters for the law's threshold d_star: `planes` with d_star set.
  PlaneExtractionParams PlanesFor(double d_star) const;
  // `d_star` is the law's (checked there), with which the planes are checked.
  void Validate(const std::string& path, double d_star) const;
};

struct AvoidanceConfig {
  // The law (control/avoidance_law.h) by its registered name; "hua" is the paper's multi-plane
  // sigma law with the braking envelope, configured by the fields below. Another law's own
  // parameters come from the mission file's `avoidance.<law>:` section (text values, read and
  // checked by that law: LawParameters).
  std::string law = "hua";
  std::map<std::string, std::string> law_parameters;  // `avoidance.<law>:` (empty for hua)
  SigmaFilterParams sigma;  // mode and kappa (eq. (15)); one filter per plane
  // Eq. (18). Missions fly among obstacles a few metres apart: d* = 2.5 m, kappa* = 24 puts
  // Lemma 1's equilibrium chi^{-1}(kappa eta) at 1.83 m for eta = 2 m/s and 1.17 m for 4 m/s.
  // (Measured in the bundled forest, oracle planes, careless pilot 60 m north at 4 m/s: d* = 3 m
  // with kappa* >= 24 holds the vehicle in front of a pair of trunks; 2.5 m lets it through.)
  PiecewiseChi::Params chi{24.0, 2.5};
  bool measure_d_dot = true;   // H.1 (false: Simulation 2's sigma_ddot = 0 case)
  bool measure_d_ddot = true;  // static mode only
  double release_sigma = 1e-4;  // > 0: a lost plane's filter is dropped below this sigma
  // The braking envelope (control/braking_envelope.h). When derive_braking is true, its
  // deceleration, latency and stop_distance are derived from the vehicle, the perception and the
  // shape by ResolveBrakingEnvelope() (mission_config.cc), whatever the fields hold.
  BrakingEnvelopeParams braking;
  bool derive_braking = true;
  double braking_safety_factor = 0.7;  // in (0, 1]: share of the available deceleration used
  double stop_margin = 0.25;           // [m] >= 0: stop_distance = bounding radius + this
  double velocity_loop_lag = 0.3;      // [s] >= 0: the velocity loop's response time (measured)
  // Clamp the stick's norm to MaxSafeStickSpeed (any direction is then safe); false lets the
  // pilot fly faster in the open and relies on the envelope near obstacles it has seen.
  bool clamp_stick_speed = true;
  // Planes that describe the same surface count once (control/plane_merge.h).
  PlaneMergeParams merge;
  // The bound on the reference (control/reference_bound.h; the paper's x_dot_r is unbounded).
  // 0 derives the bound (ResolveReferenceBound below).
  bool bound_reference = true;
  double max_reference_speed_mps = 0.0;   // [m/s] >= 0: |x_dot_r| bound, 0: derived
  double max_reference_accel_mps2 = 0.0;  // [m/s^2] >= 0: |x_ddot_r| bound, 0: derived
  double reference_bound_knee = 0.7;      // in (0, 1): the bound acts above this share of it
  // Names the fields as the mission file does (sigma's and chi's directly under `path`,
  // path.braking.safety_factor, ...).
  void Validate(const std::string& path) const;
};

struct StartPose {
  Eigen::Vector3d p_I = Eigen::Vector3d(0.0, 0.0, -2.0);  // [m] NED, at rest
  double yaw_deg = 0.0;                                    // [deg] heading, finite
};

struct GoalConfig {
  bool enabled = true;
  Eigen::Vector3d p_I = Eigen::Vector3d(60.0, 0.0, -2.0);  // [m] NED
  double radius = 2.0;                                     // [m] > 0: reached within this
  bool stop_at_goal = true;  // end the run when the goal is reached
};

struct ValidationConfig {
  VehicleShape shape;       // the vehicle's collision shape (sphere 0.35 m by default)
  bool swept = true;        // also check the step's swept volume (thin walls)
  bool skip_rule = true;    // skip checks that the last clearance proves unnecessary (skip_rule.h)
  double clearance_radius = 5.0;  // [m] > 0: clearance queries look this far (beyond: "far")
  bool stop_on_collision = true;  // the first collision ends the run
  void Validate(const std::string& path) const;
};

// What a batch varies between runs (the mission file's `batch:` section); mission_variation.h
// makes run i's mission from it.
struct UniformRange {
  bool enabled = false;
  double min = 0.0, max = 0.0;  // min <= max, finite
};

struct UniformBox {
  bool enabled = false;
  Eigen::Vector3d min = Eigen::Vector3d::Zero(), max = Eigen::Vector3d::Zero();  // per axis
};

struct MissionVariation {
  bool world_seed = false;     // world generators reseeded per run: DeriveSeed(run_seed, 10)
  UniformBox start_position;   // [m] NED
  UniformRange start_yaw_deg;  // [deg]
  UniformBox goal_position;    // [m] NED (a careless pilot's goal follows it)
  UniformRange pilot_speed;    // [m/s] >= 0
  UniformBox wind;             // [m/s] NED
  UniformRange lidar_range_sigma;        // [m] >= 0
  UniformRange lidar_dropout_probability;  // in [0, 1]
  // Empty: the mission's mode for every run; else run i flies perception_modes[i % size].
  std::vector<PerceptionMode> perception_modes;
  // Empty: every run flies the mission's avoidance.law. Else a paired comparison: every run index
  // is flown once with each of these laws (registered names, control/avoidance_law.h), on the
  // same world, start, stick and noise (the draws above do not depend on the law).
  std::vector<std::string> laws;
  // ---- faults (issue 14; src/faults/fault_config.h) ----
  // `batch.faults:` a fault's field drawn per run, after every field above, from its own
  // generator (mission_variation.h); checked against the mission's faults by
  // MissionConfig::Validate.
  std::vector<FaultVariation> faults;
  // ---- end faults ----
  bool Any() const;
  // Throws std::invalid_argument naming "batch.<field>" for min > max or out-of-range values.
  void Validate(const std::string& path = "batch") const;
};

// When a run is a failure rather than a flight (mission_runner.h, RunFailure): the state left
// the bounds of anything physical. Checked after every dynamics step, before its collision check,
// so a diverged state is never reported as a collision far away.
struct FailureConfig {
  // [m/s] >= 0: a speed above it fails the run ("bound_violated"); 0 = derived
  // (MaxSpeedBound: 3 x (the pilot's largest stick speed + |wind|) + 10 m/s).
  double max_speed_mps = 0.0;
  // [m] > 0: the vehicle farther than this outside the box of the world's obstacles, the start
  // and (when enabled) the goal fails the run ("bound_violated").
  double max_distance_m = 1000.0;
  void Validate(const std::string& path) const;
};

struct MissionConfig {
  std::string name = "mission";
  std::string world_file;  // resolved path of the world file (required)
  std::string source;      // the mission file it came from ("" when built in code)
  FlightStackConfig stack = MissionFlightStack();
  PerceptionConfig perception;
  AvoidanceConfig avoidance;
  PilotParams pilot;       // a careless pilot's goal defaults to the mission's goal
  StartPose start;
  GoalConfig goal;
  ValidationConfig validation;
  MissionVariation batch;  // used by batches only
  FailureConfig failure;
  double duration = 60.0;  // [s] > 0
  std::uint64_t seed = 1;  // sensor noise and the random pilot derive their streams from it
  // When set, replaces the world file's seed (its generators' worlds change); batches set it.
  std::optional<std::uint64_t> world_seed;
  // ---- faults (issue 14) ----
  // Injected sensor and vehicle faults (src/faults/fault_config.h; none by default).
  std::vector<FaultConfig> faults;
  // ---- end faults ----

  // Actuator limits on, controller at 500 Hz (decimation 2 of the 1 kHz dynamics), 50 Hz log.
  static FlightStackConfig MissionFlightStack();
  // Throws std::invalid_argument naming the field by its path in the mission file under `path`
  // ("mission.vehicle.mass = -1: ..."; "" gives the file's own path, "vehicle.mass").
  void Validate(const std::string& path = "mission") const;
};

// Flies the mission with `law` instead of its own (hoverguard run --law): when it differs from
// avoidance.law, the mission's `avoidance.<law>:` parameters (law_parameters) are dropped, so
// the new law starts from its defaults; hua's fields stay as the mission gave them (d* among
// them, which perception's range also uses). The name is checked by the run, like the file's.
void SelectLaw(AvoidanceConfig& avoidance, const std::string& law);

// The largest thrust the run counts on: limits.thrust_max, or 2 m g when the limits are off.
double ThrustMax(const VehicleParams& vehicle);
// The largest horizontal acceleration at full thrust holding altitude, sqrt((T_max/m)^2 - g^2)
// (0 when the vehicle cannot hover).
double MaxHorizontalAccel(const VehicleParams& vehicle);

// The braking envelope the run uses: `avoidance.braking` as given, or derived (derive_braking):
//   a     = safety_factor * min(sqrt((T_max/m)^2 - g^2), alpha)       (braking_envelope.h)
//   tau   = 1/lidar rate + perception latency + 3/bandwidth (the joystick prefilter's mean delay)
//           + velocity_loop_lag
//   d_stop = shape bounding radius + stop_margin
BrakingEnvelopeParams ResolveBrakingEnvelope(const MissionConfig& mission);
// The bound on the avoidance's reference (no bound when bound_reference is false):
//   max_accel = sqrt((T_max/m)^2 - g^2), the largest horizontal acceleration at full thrust
//               holding altitude (T_max = limits.thrust_max, or 2 m g when the limits are off),
//   max_speed = sqrt(2 max_accel R), R = SensingRange(): the speed that acceleration still stops
//               within the range the planes are known in,
// each replaced by max_reference_speed_mps, max_reference_accel_mps2 when those are > 0.
ReferenceBoundParams ResolveReferenceBound(const MissionConfig& mission);
// [m] d* + perception.planes.range_margin (d* = avoidance.chi.d_star): perception reports the
// planes within this distance, the lidar's extractor and the oracle alike.
double PlaneReportRange(const MissionConfig& mission);
// The range within which planes are known to the controller: min(lidar max range, map max
// range, PlaneReportRange()) in lidar mode, PlaneReportRange() in oracle mode.
double SensingRange(const MissionConfig& mission);
// The speed bound the run uses: failure.max_speed_mps, or when it is 0,
//   3 (v_stick + |wind| + the injected gusts' sum of |wind_mps|) + 10 m/s,
// v_stick the pilot's largest stick speed (careless: speed; random: max_speed; profile: the
// largest |v_k|; section_v: its largest phase, 20 m/s). A vehicle
// whose commanded speeds are bounded by v_stick cannot go 3x faster plus 10 m/s unless the
// simulation diverged (the velocity loop overshoots a step by ~12%, README).
double MaxSpeedBound(const MissionConfig& mission);

}  // namespace hoverguard
