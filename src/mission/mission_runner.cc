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
               MissionResult* r) {
  const auto& j = static_cast<const MissionJudgeState&>(*state.judge);
  if (r->failure.kind == FailureKind::kNone) r->failure = j.failure;  // else: an exception
  r->completed = r->failure.kind == FailureKind::kNone;
  const LoopTiming& stages = state.timing;
  r->timing.dynamics_ms = stages.dynamics_ms;
  r->timing.control_ms = stages.control_ms;
  r->timing.lidar_ms = stages.lidar_ms;
  r->timing.map_ms = stages.map_ms;
  r->timing.planes_ms = stages.planes_ms;
  r->timing.validation_ms = stages.validation_ms + (scoring ? scoring->validation_ms() : 0.0);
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
  const LoopConfig config = MissionLoop(mission);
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
    scoring = std::make_unique<PlaneScoringObserver>(
        truth, world, d_star, std::max(SensingRange(mission), d_star + 1.0), mission.perception.oracle);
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
  TelemetryRecorder telemetry(&result.telemetry);
  std::vector<RunObserver*> observers = options.observers;
  if (options.telemetry) {
    result.telemetry.reserve(static_cast<std::size_t>(config.steps / config.log_every + 2));
    observers.push_back(&telemetry);
  }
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
  Summarise(state, world, scoring.get(), &result);
  if (faulty) RecordFaults(*faulty, state, result.duration, &result.faults);
  return result;
}

}  // namespace hoverguard
