#pragma once
// One mission, headless: the closed loop (src/loop/closed_loop.h) wired for a mission. The seams
// it is given: the pilot (pilot_stick.h), the perception (lidar_sensing.h: scan -> local map ->
// planes -> tracker, or oracle_sensing.h: the true planes), the avoidance law named by
// mission.avoidance.law (law_registry.h; "hua": speed clamp, braking envelope, prefilter and the
// sum of sigma_i n_i over the tracked planes), the judge (mission_judge.h: goal, failure bounds,
// the ground-truth collision monitor at every dynamics step), and the observers: the telemetry
// (telemetry_recorder.h), in lidar mode the planes' scoring (plane_scoring_observer.h), and the
// caller's.
//
// Rates, all on the dynamics clock (stack.dt, RK4):
//   perception  every 1 / lidar.rate_hz (must be a whole number of steps): a scan (lidar mode) or
//               the true planes (oracle mode) at the current pose; its planes reach the
//               avoidance law `perception.latency` later (rounded up to a control tick);
//   control     every stack.control_decimation steps: pilot stick -> the law's reference ->
//               controller (8) -> actuator limits;
//   inner loop and dynamics every step; then the state's bounds (RunFailure), then the
//   collision monitor (collision_monitor.h), every step.
// Between perception updates each plane's d_i = <x, n_i> - c_i follows the vehicle's true
// position (docs/ARCHITECTURE.md: planes live in the world frame); a scan only refreshes n_i, c_i.
//
// Random streams, each from DeriveSeed(mission.seed, k): k = 1 lidar noise, k = 2 the random
// pilot, k = 4 the optical-flow sensor's noise (perception.flow: optical_flow, flow_sensing.h:
// phi_perp per plane at perception.optical_flow.rate_hz, on control ticks), k = 5 the injected
// faults (mission.faults: the perception wrapped in FaultyPerception,
// src/faults/fault_perception.h, the gusts and thrust losses in LoopConfig::vehicle_faults).
// Same mission and seed, same run, bit for bit.

#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "control/braking_envelope.h"
#include "src/faults/fault_report.h"
#include "src/loop/closed_loop.h"
#include "src/loop/run_observer.h"
#include "src/mission/collision_monitor.h"
#include "src/mission/goal_status.h"
#include "src/mission/mission_config.h"
#include "src/mission/mission_judge.h"
#include "src/mission/plane_scoring.h"
#include "src/mission/telemetry_sample.h"
#include "src/validation/ground_truth.h"
#include "src/world/world_model.h"

namespace hoverguard {

class EmbreeScene;

// TelemetrySample: telemetry_sample.h.

struct StageTiming {
  double dynamics_ms = 0, control_ms = 0, lidar_ms = 0, map_ms = 0, planes_ms = 0,
         validation_ms = 0, total_ms = 0, cpu_ms = 0;  // wall per stage; cpu_ms: process CPU
  double real_time_factor = 0;  // simulated time / wall time
};

// RunFailure (why a run is not a flight): mission_judge.h. AvoidanceExtremes (the largest sigma_i
// and |x_dot_r|): src/loop/closed_loop.h.

struct ClearanceApart {
  double ground_min_m = std::numeric_limits<double>::infinity();
  double ground_min_time_s = 0.0;
  double obstacle_min_m = std::numeric_limits<double>::infinity();
  double obstacle_min_time_s = 0.0;
  int obstacle_min_id = -1;  // the object of obstacle_min_m
};

struct ObstacleIntervention {
  int object_id = -1;
  std::string name;
  bool ground = false;    // a ground or heightfield sheet
  double fraction = 0.0;  // intervening control ticks attributed to it / all control ticks
};

struct MissionResult {
  std::string mission, world;
  std::uint64_t seed = 0;
  std::string perception;       // "lidar" or "oracle"
  std::string law;              // mission.avoidance.law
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
  std::vector<FaultRecord> faults;  // per mission.faults entry, what it did (empty: none)
  // Why the goal was or was not reached (goal_status.h); `stuck` valid when kStuck.
  GoalStatus goal_status = GoalStatus::kNoGoal;
  StuckReport stuck;
  // The bounding sphere's smallest clearance to the ground and to the other objects apart, over
  // the log ticks (TelemetrySample's; +inf when none came within validation.clearance_radius).
  ClearanceApart clearance_apart;
  // intervention_fraction split by obstacle (intervention_attribution.h): per object with
  // intervening ticks, by decreasing share (ties by id); shares of all control ticks.
  std::vector<ObstacleIntervention> intervention_by_obstacle;
  double intervention_ground_fraction = 0.0;     // the ground's objects' shares, summed
  double intervention_obstacles_fraction = 0.0;  // every other object's, summed
  double intervention_limits_fraction = 0.0;  // no positive term: the envelope or stick clamp alone
  double intervention_unattributed_fraction = 0.0;
  std::vector<std::string> object_names;  // WorldObject::name by id (telemetry.csv's names)
  std::vector<TelemetrySample> telemetry;
};

// What a run builds from its world and then only reads: the ground truth (GroundTruth: the
// collision monitor's and the planes' scoring BVHs) and the Embree scene (lidar, the laws' range
// returns, optical flow). Built once and shared, read-only, by every run flying that world (a
// batch or a sweep flies many runs on one world: issue 12). Every const method is thread-safe:
// the ground truth's queries are const traversals of immutable trees, the scene's rays are cast
// on a committed Embree scene, and the scene itself is built on the first call of scene()
// (std::call_once; with one Embree thread, as a run builds its own), so a world flown only by
// oracle runs of laws that read no returns never builds one. A run on a PreparedWorld flies bit
// for bit as on its WorldModel (tests/mission/mission_runner_test.cc).
class PreparedWorld {
 public:
  // Builds the ground truth (throws what GroundTruth throws). The world is kept alive by `world`.
  explicit PreparedWorld(std::shared_ptr<const WorldModel> world);
  // A world the caller keeps alive for this object's lifetime (not owned).
  explicit PreparedWorld(const WorldModel& world);
  ~PreparedWorld();
  PreparedWorld(const PreparedWorld&) = delete;
  PreparedWorld& operator=(const PreparedWorld&) = delete;

  const WorldModel& world() const { return *world_; }
  const GroundTruth& truth() const { return truth_; }
  // Built on the first call (throws what EmbreeScene throws, then again on the next call).
  const EmbreeScene& scene() const;

 private:
  std::shared_ptr<const WorldModel> world_;
  GroundTruth truth_;
  mutable std::once_flag scene_once_;
  mutable std::unique_ptr<const EmbreeScene> scene_;
};

// Runs the mission on an already loaded world (mission.world_file is only recorded). Throws
// std::invalid_argument for an invalid mission (Validate) or a perception rate that is not a
// whole number of dynamics steps, and whatever the setup (scene, ground truth) throws; once the
// loop runs, nothing is thrown: a failure is a result (RunFailure), with everything measured up
// to it (telemetry, clearance, timing).
MissionResult RunMission(const MissionConfig& mission, const WorldModel& world);

struct MissionRunOptions {
  bool telemetry = true;                // record MissionResult::telemetry (batches need none)
  // Time the loop's own stages (StageTiming's dynamics, control and validation; LoopConfig::
  // time_stages): about 3.6 clock reads per dynamics step; an oracle run's loop is 13 % shorter
  // without them (tests/benchmarks/mission_benchmark.cc, *Untimed). Off: those three are NaN
  // (null in the summary: not measured); lidar, map and planes (four reads per perception update),
  // total_ms, cpu_ms and real_time_factor are still measured, and the result is otherwise the same
  // bit for bit. Batches and sweeps turn it off (their summaries aggregate no stage times; each
  // run's line in runs.jsonl has them null).
  bool time_stages = true;
  std::vector<RunObserver*> observers;  // watch the run too (they only read)
  // Snapshots (tests/loop): when set, the loop stops at step pause_at, on_pause is given the loop
  // and its state (to clone, fly or replace it), and the run goes on from that state.
  long pause_at = -1;
  std::function<void(const ClosedLoop&, LoopState&)> on_pause;
};
MissionResult RunMission(const MissionConfig& mission, const WorldModel& world,
                         const MissionRunOptions& options);
// The same on a prepared world (its ground truth and scene reused, not rebuilt): the same result.
MissionResult RunMission(const MissionConfig& mission, const PreparedWorld& prepared,
                         const MissionRunOptions& options = {});

// What RunMission refuses before flying, without a world (std::invalid_argument naming the field
// and value): Validate(), a perception rate that is not a whole number of dynamics steps, and
// the law (law_registry.h: an unknown mission.avoidance.law, a bad value or a parameter of
// another law). Both perception modes deliver what every law needs (planes; returns: the scan's
// in lidar mode, a noise-free scan of the true world in oracle mode). For callers that must
// refuse a bad mission before anything is written (batches).
void CheckMissionRunnable(const MissionConfig& mission);

}  // namespace hoverguard
