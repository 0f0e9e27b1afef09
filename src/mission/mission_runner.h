#pragma once
// One mission, headless: the multi-rate loop that ties the pilot, perception, the multi-plane
// avoidance law and the flight stack to the rigid-body dynamics, validated against the ground
// truth at every dynamics step.
//
// Rates, all on the dynamics clock (stack.dt, RK4):
//   perception  every 1 / lidar.rate_hz (must be a whole number of steps): a scan (lidar mode) or
//               the true planes (oracle mode) at the current pose; its planes reach the
//               avoidance law `perception.latency` later (rounded up to a control tick);
//   control     every stack.control_decimation steps: pilot stick -> speed clamp and braking
//               envelope (control/braking_envelope.h) -> joystick prefilter -> sum of sigma_i n_i
//               over the tracked planes (eq. (10)) -> controller (8) -> actuator limits;
//   inner loop and dynamics every step; then the state's bounds (RunFailure, below), then the
//   collision monitor (collision_monitor.h), every step.
// Between perception updates each plane's d_i = <x, n_i> - c_i follows the vehicle's true
// position (docs/ARCHITECTURE.md: planes live in the world frame); a scan only refreshes n_i, c_i.
//
// Random streams, each from DeriveSeed(mission.seed, k): k = 1 lidar noise, k = 2 the random
// pilot. Same mission and seed, same run, bit for bit.

#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "control/braking_envelope.h"
#include "src/mission/collision_monitor.h"
#include "src/mission/mission_config.h"
#include "src/mission/plane_scoring.h"
#include "src/world/world_model.h"

namespace hoverguard {

// One telemetry row (every stack.log_interval, on control ticks).
struct TelemetrySample {
  double t = 0.0;
  Eigen::Vector3d p_I = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_I = Eigen::Vector3d::Zero();
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();   // roll, pitch, yaw (ZYX) [rad]
  double thrust = 0.0;                             // [N] applied
  Eigen::Vector3d stick_I = Eigen::Vector3d::Zero();    // the pilot's raw stick x_dot_xi
  Eigen::Vector3d limited_I = Eigen::Vector3d::Zero();  // after the speed clamp and envelope
  Eigen::Vector3d xdot_r_I = Eigen::Vector3d::Zero();   // modified reference, eq. (10)
  int planes = 0;              // planes known to the avoidance law (present or decaying)
  double sigma_sum = 0.0;      // [m/s] |sum_i sigma_i n_i|
  double sigma_max = 0.0;      // [m/s] largest sigma_i
  double clearance = 0.0;      // [m] ground-truth clearance of the shape (measured this tick)
};

struct StageTiming {
  double dynamics_ms = 0, control_ms = 0, lidar_ms = 0, map_ms = 0, planes_ms = 0,
         validation_ms = 0, total_ms = 0, cpu_ms = 0;  // wall per stage; cpu_ms: process CPU
  double real_time_factor = 0;  // simulated time / wall time
};

// Why a run is not a flight (MissionResult::completed = false). Checked after every dynamics
// step, before the collision check, so a diverged state never counts as a collision:
//   diverged        a non-finite position, velocity, attitude or body rate;
//   bound_violated  |x_dot| above MaxSpeedBound(mission), or the vehicle more than
//                   failure.max_distance_m outside the box of the world, start and goal;
//   exception       something threw once the loop had started (perception, avoidance, judge).
// A mission that is invalid before the loop starts throws instead (bad input).
enum class FailureKind { kNone, kDiverged, kBoundViolated, kException };
const char* FailureKindName(FailureKind kind);  // "none", "diverged", "bound_violated", "exception"

struct RunFailure {
  FailureKind kind = FailureKind::kNone;
  double time = 0.0;     // [s] end of the step where it was found (or the step that threw)
  std::string message;   // what was out of bounds, with its values, or the exception's what()
};

// The largest sigma_i and |x_dot_r| over the control ticks, when and on which plane (the plane
// with the largest sigma_i at that tick; -1 when there was none).
struct AvoidanceExtremes {
  double sigma_max = 0.0;            // [m/s]
  double sigma_max_time = NAN;       // [s] NaN when no sigma_i was ever > 0
  int sigma_max_plane = -1;
  double xdot_r_max = 0.0;           // [m/s] |x_dot_r|
  double xdot_r_max_time = NAN;
  int xdot_r_max_plane = -1;
};

struct MissionResult {
  std::string mission, world;
  std::uint64_t seed = 0;
  std::string perception;       // "lidar" or "oracle"
  double duration = 0.0;        // [s] simulated
  bool completed = true;        // false when the run failed (failure.kind != kNone)
  RunFailure failure;
  bool collided = false;
  CollisionEvent collision;     // the first contact, valid when collided
  long collision_count = 0;     // contact episodes (runs of colliding steps), all of them
  long collision_steps = 0;     // dynamics steps in contact
  double contact_time_s = 0.0;  // [s] their total length
  std::string collision_object; // its name
  double min_clearance_m = 0.0; // measured, <= 0 when collided (+inf when nothing came within clearance_radius)
  double min_clearance_time = 0.0;
  // Where it was measured: the vehicle's centre, or for a swept-only contact the point of the
  // step's chord nearest the surface.
  Eigen::Vector3d min_clearance_p_I = Eigen::Vector3d::Zero();
  bool goal_enabled = false, goal_reached = false;
  double time_to_goal_s = -1.0;
  double intent_rms_mps = 0.0;        // RMS of x_dot - raw stick over control ticks
  double intervention_fraction = 0.0; // control ticks with |sum sigma n| > 0.05 m/s or the envelope limiting
  double max_tilt_deg = 0.0;
  double thrust_saturated_fraction = 0.0;
  double max_speed_mps = 0.0;
  BrakingEnvelopeParams braking;      // as used
  double sensing_range_m = 0.0;
  double max_safe_stick_speed_mps = 0.0;
  PerceptionErrors perception_errors;
  AvoidanceExtremes extremes;
  StageTiming timing;
  long steps = 0, control_ticks = 0, perception_updates = 0;
  // Lidar returns the local map could not store (non-finite, or outside its key range: the
  // map frame follows the vehicle, so a finite return is never out of range); summed, never silent.
  long map_rejected_points = 0;
  long checked_steps = 0, clearance_queries = 0;  // collision monitor's work
  double mean_planes = 0.0;
  std::vector<TelemetrySample> telemetry;
};

// Runs the mission on an already loaded world (mission.world_file is only recorded). Throws
// std::invalid_argument for an invalid mission (Validate) or a perception rate that is not a
// whole number of dynamics steps, and whatever the setup (scene, ground truth) throws; once the
// loop runs, nothing is thrown: a failure is a result (RunFailure), with everything measured up
// to it (telemetry, clearance, timing).
MissionResult RunMission(const MissionConfig& mission, const WorldModel& world);

// What RunMission refuses before flying, without a world: Validate() and a perception rate that
// is not a whole number of dynamics steps (std::invalid_argument naming the field). For callers
// that must refuse a bad mission before anything is written (batches).
void CheckMissionRunnable(const MissionConfig& mission);

}  // namespace hoverguard
