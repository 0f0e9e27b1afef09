#include "src/mission/mission_runner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <memory>
#include <stdexcept>
#include <utility>

#include "control/parameter_checks.h"
#include "sensing/embree_scene.h"
#include "src/mission/flow_sensing.h"
#include "src/mission/intervention_attribution.h"
#include "src/mission/law_registry.h"
#include "src/mission/lidar_sensing.h"
#include "src/mission/oracle_sensing.h"
#include "src/mission/pilot_stick.h"
#include "src/mission/plane_scoring_observer.h"
#include "src/mission/telemetry_recorder.h"
#include "src/world/generators.h"

namespace hoverguard {
namespace {

using Clock = std::chrono::steady_clock;

// Whole number of dynamics steps in `period`, or an error naming the field.
long StepsPer(const std::string& field, double period, double dt) {
  const double ratio = period / dt;
  const long steps = std::lround(ratio);
  if (steps < 1 || std::abs(ratio - static_cast<double>(steps)) > 1e-6 * ratio) {
    throw std::invalid_argument(field + ": the period " + FormatValue(period) +
                                " s must be a whole number of dynamics steps (dt = " +
                                FormatValue(dt) + " s)");
  }
  return steps;
}

// The mission's loop rates (closed_loop.h), after CheckMissionRunnable's checks.
LoopConfig MissionLoop(const MissionConfig& mission) {
  const FlightStackConfig& stack = mission.stack;
  LoopConfig c;
  c.steps = std::lround(mission.duration / stack.dt);
  c.perception_every =
      StepsPer("mission.perception.lidar.rate_hz", 1.0 / mission.perception.lidar.rate_hz, stack.dt);
  c.log_every = ClosedLoop::LogEvery(stack);
  c.latency = mission.perception.latency;
  if (mission.perception.flow == FlowSource::kOpticalFlow) {  // on control ticks
    const std::string field = "mission.perception.optical_flow.rate_hz";
    c.flow_every = StepsPer(field, 1.0 / mission.perception.optical_flow.rate_hz, stack.dt);
    if (c.flow_every % stack.control_decimation != 0) {
      throw std::invalid_argument(field + " = " + FormatValue(mission.perception.optical_flow.rate_hz) +
                                  ": must divide the control rate (the flow is measured on control "
                                  "ticks, every " + std::to_string(stack.control_decimation) +
                                  " dynamics steps)");
    }
  }
  c.vehicle_faults = VehicleFaultsOf(mission.faults);
  return c;
}

// What the loop's state holds at the end of the run, into the result (after its duration).
void Summarise(const LoopState& state, const WorldModel& world, const PlaneScoringObserver* scoring,
               bool time_stages, MissionResult* r) {
  const auto& j = static_cast<const MissionJudgeState&>(*state.judge);
  if (r->failure.kind == FailureKind::kNone) r->failure = j.failure;  // else: an exception
  r->completed = r->failure.kind == FailureKind::kNone;
  const LoopTiming& stages = state.timing;
  const double not_timed = std::numeric_limits<double>::quiet_NaN();  // null in the summary
  r->timing.dynamics_ms = time_stages ? stages.dynamics_ms : not_timed;
  r->timing.control_ms = time_stages ? stages.control_ms : not_timed;
  r->timing.lidar_ms = stages.lidar_ms;
  r->timing.map_ms = stages.map_ms;
  r->timing.planes_ms = stages.planes_ms;
  r->timing.validation_ms =
      time_stages ? stages.validation_ms + (scoring ? scoring->validation_ms() : 0.0) : not_timed;
  const LoopStatistics& s = state.statistics;
  const double ticks = std::max(1L, s.control_ticks);
  r->goal_reached = j.goal_reached;
  r->time_to_goal_s = j.time_to_goal_s;
  r->collided = j.collided;
  if (j.collided) {
    r->collision = j.collision;
    r->collision_object = world.objects.at(static_cast<std::size_t>(j.collision.object_id)).name;
  }
  r->intent_rms_mps = std::sqrt(s.intent_sq / ticks);
  r->intervention_fraction = s.intervention_ticks / ticks;
  r->max_tilt_deg = s.max_tilt_deg();
  r->thrust_saturated_fraction = s.thrust_saturated_ticks / ticks;
  r->max_speed_mps = s.max_speed();
  r->perception_errors = scoring ? scoring->Errors() : PlaneScores().Errors();
  r->extremes = s.extremes;
  r->steps = s.steps;
  r->control_ticks = s.control_ticks;
  r->perception_updates = s.perception_updates;
  r->map_rejected_points = s.map_rejected;
  r->mean_planes = s.law_planes_sum / ticks;
  const CollisionMonitorState& m = j.monitor;
  r->checked_steps = m.checked_steps;
  r->clearance_queries = m.clearance_queries;
  r->min_clearance_m = m.min_clearance;
  r->min_clearance_time = m.min_clearance_time;
  r->min_clearance_p_I = m.min_clearance_p_I;
  r->collision_steps = m.colliding_steps;
  r->collision_count = m.contact_episodes;
  r->contact_time_s = m.contact_time;
}

bool IsGround(const WorldObject& object) {
  return object.kind == ObjectKind::kGroundPlane || object.kind == ObjectKind::kHeightfield;
}

// The laws whose LawOutput::sigma_max_plane is a plane id (intervention_attribution.h).
bool SigmaMaxIsPlaneId(const std::string& law) {
  return law == "hua" || law == "cbf" || law == "cbf_composite";
}

// The smallest ground and obstacle clearances over the telemetry rows (ClearanceApart).
ClearanceApart ClearancesApart(const std::vector<TelemetrySample>& telemetry) {
  ClearanceApart a;
  for (const TelemetrySample& s : telemetry) {
    if (s.ground_clearance < a.ground_min_m) {  // false for NaN
      a.ground_min_m = s.ground_clearance;
      a.ground_min_time_s = s.t;
    }
    if (s.obstacle_clearance < a.obstacle_min_m) {
      a.obstacle_min_m = s.obstacle_clearance;
      a.obstacle_min_time_s = s.t;
      a.obstacle_min_id = s.obstacle_id;
    }
  }
  return a;
}

// goal_status.h's decision, and for a stuck run where and before which obstacles: one
// ground-truth query at that row, d* + the bounding radius around it.
void DecideGoalStatus(const MissionConfig& mission, const WorldModel& world,
                      const GroundTruth& truth, const std::vector<TelemetrySample>& telemetry,
                      MissionResult* r) {
  if (!mission.goal.enabled) {
    r->goal_status = GoalStatus::kNoGoal;
  } else if (!r->completed) {
    r->goal_status = GoalStatus::kFailed;
  } else if (r->goal_reached) {
    r->goal_status = GoalStatus::kReached;
  } else if (r->collided) {
    r->goal_status = GoalStatus::kCollided;
  } else {
    const StuckResult stuck = DetectStuck(telemetry, mission.goal.p_I, mission.goal.radius);
    r->goal_status = stuck.stuck ? GoalStatus::kStuck : GoalStatus::kTimeout;
    if (stuck.stuck) {
      const Eigen::Vector3d p = telemetry[stuck.sample].p_I, to_goal = mission.goal.p_I - p;
      r->stuck.time_s = stuck.time_s;
      r->stuck.p_I = p;
      r->stuck.goal_distance_m = to_goal.norm();
      const double radius = mission.validation.shape.BoundingRadius();
      for (const ObstacleClearance& o :
           truth.Clearance(p, mission.avoidance.chi.d_star + radius).obstacles) {
        if ((o.closest_point_I - p).dot(to_goal) <= 0.0) continue;  // beside or behind
        r->stuck.obstacles.push_back(
            {o.object_id, world.objects.at(static_cast<std::size_t>(o.object_id)).name,
             o.signed_distance - radius});
        if (r->stuck.obstacles.size() == 5) break;
      }
    }
  }
}

// intervention_fraction split by obstacle, from the attribution observer.
void SplitIntervention(const InterventionAttribution& attribution, const WorldModel& world,
                       long control_ticks, MissionResult* r) {
  const double ticks = static_cast<double>(std::max(1L, control_ticks));
  for (const auto& [id, count] : attribution.ticks_by_object()) {
    const WorldObject& object = world.objects.at(static_cast<std::size_t>(id));
    r->intervention_by_obstacle.push_back({id, object.name, IsGround(object), count / ticks});
    (IsGround(object) ? r->intervention_ground_fraction : r->intervention_obstacles_fraction) +=
        count / ticks;
  }
  std::stable_sort(r->intervention_by_obstacle.begin(), r->intervention_by_obstacle.end(),
                   [](const ObstacleIntervention& a, const ObstacleIntervention& b) {
                     return a.fraction > b.fraction;
                   });
  r->intervention_unattributed_fraction = attribution.unattributed_ticks() / ticks;
  r->intervention_limits_fraction = attribution.limits_only_ticks() / ticks;
}

// What each injected fault did, from the loop's state (its perception's and statistics).
void RecordFaults(const FaultyPerception& faulty, const LoopState& state, double flown_s,
                  std::vector<FaultRecord>* records) {
  const std::vector<FaultActivity>& activity = FaultyPerception::Activity(*state.perception);
  std::size_t gust = 0, loss = 0;  // their indices in LoopConfig::vehicle_faults
  for (std::size_t i = 0; i < faulty.faults().size(); ++i) {
    FaultRecord r;
    r.config = faulty.faults()[i];
    r.applies = !EditsScans(r.config.kind) || faulty.TakesScans();
    r.windows = faulty.Windows(i, flown_s);
    r.activity = activity[i];
    if (r.config.kind == FaultKind::kGust) r.steps_active = state.statistics.gust_steps.at(gust++);
    if (r.config.kind == FaultKind::kThrustLoss) {
      r.ticks_capped = state.statistics.thrust_loss_capped_ticks.at(loss++);
    }
    records->push_back(r);
  }
}

}  // namespace

PreparedWorld::PreparedWorld(std::shared_ptr<const WorldModel> world)
    : world_(std::move(world)), truth_(*world_) {}

PreparedWorld::PreparedWorld(const WorldModel& world)
    : PreparedWorld(std::shared_ptr<const WorldModel>(std::shared_ptr<const WorldModel>(), &world)) {}

PreparedWorld::~PreparedWorld() = default;

const EmbreeScene& PreparedWorld::scene() const {
  std::call_once(scene_once_, [this] {
    EmbreeSceneConfig config;
    config.threads = 1;  // a run is single-threaded (batches run several side by side)
    scene_ = std::make_unique<const EmbreeScene>(*world_, config);
  });
  return *scene_;
}

void CheckMissionRunnable(const MissionConfig& mission) {
  mission.Validate();
  MissionLoop(mission);
  MakeMissionLaw(mission);
}

MissionResult RunMission(const MissionConfig& mission, const WorldModel& world) {
  return RunMission(mission, world, MissionRunOptions{});
}

MissionResult RunMission(const MissionConfig& mission, const WorldModel& world,
                         const MissionRunOptions& options) {
  CheckMissionRunnable(mission);  // refused as before: before the world's structures are built
  return RunMission(mission, PreparedWorld(world), options);
}

MissionResult RunMission(const MissionConfig& mission, const PreparedWorld& prepared,
                         const MissionRunOptions& options) {
  const WorldModel& world = prepared.world();
  mission.Validate();
  LoopConfig config = MissionLoop(mission);
  config.time_stages = options.time_stages;
  const std::unique_ptr<AvoidanceLaw> law = MakeMissionLaw(mission);
  const bool lidar = mission.perception.mode == PerceptionMode::kLidar;
  const bool returns = law->needs().returns;
  const double d_star = mission.avoidance.chi.d_star, dt = mission.stack.dt;

  // World consumers, built once per world from the same triangles (PreparedWorld).
  const GroundTruth& truth = prepared.truth();
  // The step's acceleration bound comes from the thrust applied in it (collision_monitor.h).
  const CollisionMonitor monitor(truth, mission.validation, mission.stack.vehicle, mission.stack.wind_I);
  const MissionJudge judge(mission, world, monitor);
  const EmbreeScene* scene = nullptr;
  const bool flow = mission.perception.flow == FlowSource::kOpticalFlow;
  if (lidar || returns || flow) scene = &prepared.scene();
  std::unique_ptr<Perception> perception;
  std::unique_ptr<PlaneScoringObserver> scoring;  // lidar mode: its planes against the oracle's
  if (lidar) {
    perception = std::make_unique<LidarSensing>(*scene, mission.perception, d_star,
                                                DeriveSeed(mission.seed, 1), returns);
    scoring = std::make_unique<PlaneScoringObserver>(truth, world, mission);
  } else {
    perception = std::make_unique<OracleSensing>(
        world, d_star + mission.perception.planes.range_margin, mission.perception.oracle,
        returns ? scene : nullptr, mission.perception.lidar);
  }
  // Injected faults (issue 14): the perception seen through them.
  std::unique_ptr<FaultyPerception> faulty;
  if (!mission.faults.empty()) {
    faulty = std::make_unique<FaultyPerception>(*perception, mission.faults, mission.duration,
                                                DeriveSeed(mission.seed, 5));
  }
  Perception& sensed = faulty ? static_cast<Perception&>(*faulty) : *perception;
  // The optical-flow sensor beside it (flow_sensing.h): a sensor of its own, not faulted.
  std::unique_ptr<Perception> with_flow;
  if (flow) {
    with_flow = std::make_unique<FlowSensing>(sensed, *scene, mission.perception.optical_flow,
                                              DeriveSeed(mission.seed, 4));
  }
  const PilotStick pilot(mission.pilot);
  const ClosedLoop loop(mission.stack, config, pilot, flow ? *with_flow : sensed, *law, judge);

  MissionResult result;
  result.mission = mission.name;
  result.world = mission.world_file;
  result.seed = mission.seed;
  result.perception = PerceptionModeName(mission.perception.mode);
  result.law = law->name();
  result.goal_enabled = mission.goal.enabled;
  result.braking = ResolveBrakingEnvelope(mission);
  result.sensing_range_m = SensingRange(mission);
  result.max_safe_stick_speed_mps = MaxSafeStickSpeed(result.braking, result.sensing_range_m);
  for (const WorldObject& object : world.objects) result.object_names.push_back(object.name);
  // The telemetry is always recorded: the goal status and the clearances apart are measured on
  // it; without options.telemetry it is dropped at the end.
  result.telemetry.reserve(static_cast<std::size_t>(config.steps / config.log_every + 2));
  TelemetryRecorder telemetry(&result.telemetry);
  InterventionAttribution attribution(truth, SigmaMaxIsPlaneId(law->name()));
  std::vector<RunObserver*> observers = options.observers;
  observers.push_back(&telemetry);
  observers.push_back(&attribution);
  if (scoring) observers.push_back(scoring.get());

  RigidBodyState start;
  start.p_I = mission.start.p_I;
  start.q_IB = Eigen::Quaterniond(
      Eigen::AngleAxisd(mission.start.yaw_deg * M_PI / 180.0, Eigen::Vector3d::UnitZ()));
  const Clock::time_point run_start = Clock::now();  // the start's clearance counted in total_ms
  const std::clock_t cpu_start = std::clock();
  LoopState state = loop.Initial(start, DeriveSeed(mission.seed, 2));  // measures the start
  // Anything thrown from here on is a failure of the run, not bad input (RunFailure).
  try {
    if (options.on_pause) {
      loop.Run(state, observers, options.pause_at);
      options.on_pause(loop, state);
    }
    loop.Run(state, observers);
  } catch (const std::exception& e) {
    result.failure = {FailureKind::kException, std::min(state.k, config.steps) * dt, e.what()};
  }
  result.duration = std::min(state.k, config.steps) * dt;
  StageTiming& timing = result.timing;
  timing.total_ms = std::chrono::duration<double, std::milli>(Clock::now() - run_start).count();
  timing.cpu_ms = 1000.0 * static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  timing.real_time_factor = timing.total_ms > 0 ? 1000.0 * result.duration / timing.total_ms : 0;
  Summarise(state, world, scoring.get(), config.time_stages, &result);
  if (faulty) RecordFaults(*faulty, state, result.duration, &result.faults);
  DecideGoalStatus(mission, world, truth, result.telemetry, &result);
  result.clearance_apart = ClearancesApart(result.telemetry);
  SplitIntervention(attribution, world, result.control_ticks, &result);
  if (!options.telemetry) result.telemetry = {};
  return result;
}

}  // namespace hoverguard
