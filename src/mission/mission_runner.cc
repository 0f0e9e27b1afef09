#include "src/mission/mission_runner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <deque>
#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <stdexcept>

#include "control/multi_plane_avoidance.h"
#include "control/parameter_checks.h"
#include "control/pilot.h"
#include "sensing/embree_scene.h"
#include "sensing/sensor_mount.h"
#include "src/mission/lidar_perception.h"
#include "src/mission/oracle_perception.h"
#include "src/mission/plane_scoring.h"
#include "src/vehicle/actuator_limits.h"
#include "src/vehicle/controller_input.h"
#include "src/vehicle/rigid_body_dynamics.h"
#include "src/world/generators.h"

namespace hoverguard {
namespace {

using Clock = std::chrono::steady_clock;
double Ms(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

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

// The sigma_i filter with the largest sigma at this tick (its plane id), -1 when there is none.
int PlaneOfLargestSigma(const MultiPlaneAvoidance& avoidance, const MultiPlaneAvoidanceState& state,
                        const Eigen::Vector3d& p, const Eigen::Vector3d& xdot,
                        const Eigen::Vector3d& xddot, const MultiPlaneMeasurementOptions& options) {
  int id = -1;
  double best = -std::numeric_limits<double>::infinity();
  for (const PlaneSigmaState& entry : state.planes) {
    const double sigma =
        avoidance.filter().Evaluate(entry.sigma, avoidance.Measure(entry, p, xdot, xddot, options)).sigma;
    if (sigma > best) {
      best = sigma;
      id = entry.plane.id;
    }
  }
  return id;
}

// Records a new largest sigma_i or |x_dot_r| (AvoidanceExtremes).
void TrackExtremes(const MultiPlaneAvoidance& avoidance, const MultiPlaneAvoidanceState& state,
                   const MultiPlaneAvoidanceOutput& avoid, double t, const Eigen::Vector3d& p,
                   const Eigen::Vector3d& xdot, const Eigen::Vector3d& xddot,
                   const MultiPlaneMeasurementOptions& options, AvoidanceExtremes* e) {
  const double xdot_r = avoid.reference.xdot.norm();
  const bool sigma_record = avoid.sigma_max > e->sigma_max;
  const bool xdot_record = xdot_r > e->xdot_r_max || std::isnan(e->xdot_r_max_time);
  if (!sigma_record && !xdot_record) return;
  const int plane = PlaneOfLargestSigma(avoidance, state, p, xdot, xddot, options);
  if (sigma_record) {
    e->sigma_max = avoid.sigma_max;
    e->sigma_max_time = t;
    e->sigma_max_plane = plane;
  }
  if (xdot_record) {
    e->xdot_r_max = xdot_r;
    e->xdot_r_max_time = t;
    e->xdot_r_max_plane = plane;
  }
}

std::string FormatVector(const Eigen::Vector3d& v) {
  return "(" + FormatValue(v.x()) + ", " + FormatValue(v.y()) + ", " + FormatValue(v.z()) + ")";
}

// The state's physical bounds (RunFailure): kNone when it is within them.
RunFailure CheckState(const RigidBodyState& body, double t, double max_speed,
                      const Eigen::AlignedBox3d& box, double max_distance) {
  RunFailure failure;
  failure.time = t;
  const Eigen::Vector3d v = body.VelocityInertial();
  if (!body.p_I.allFinite() || !body.v_B.allFinite() || !body.q_IB.coeffs().allFinite() ||
      !body.w_B.allFinite() || !std::isfinite(v.norm())) {  // |v| = inf: overflowed
    failure.kind = FailureKind::kDiverged;
    failure.message = "the state is not finite: p_I = " + FormatVector(body.p_I) + ", v_B = " +
                      FormatVector(body.v_B) + ", w_B = " + FormatVector(body.w_B) +
                      ", |x_dot| = " + FormatValue(v.norm());
  } else if (v.norm() > max_speed) {
    failure.kind = FailureKind::kBoundViolated;
    failure.message = "speed " + FormatValue(v.norm()) + " m/s > the bound " +
                      FormatValue(max_speed) + " m/s (failure.max_speed_mps) at p_I = " +
                      FormatVector(body.p_I);
  } else if (box.exteriorDistance(body.p_I) > max_distance) {
    failure.kind = FailureKind::kBoundViolated;
    failure.message = "p_I = " + FormatVector(body.p_I) + " is " +
                      FormatValue(box.exteriorDistance(body.p_I)) +
                      " m outside the world's bounds (failure.max_distance_m = " +
                      FormatValue(max_distance) + ")";
  }
  return failure;
}

}  // namespace

const char* FailureKindName(FailureKind kind) {
  switch (kind) {
    case FailureKind::kNone: return "none";
    case FailureKind::kDiverged: return "diverged";
    case FailureKind::kBoundViolated: return "bound_violated";
    case FailureKind::kException: return "exception";
  }
  return "none";
}

void CheckMissionRunnable(const MissionConfig& mission) {
  mission.Validate();
  StepsPer("mission.perception.lidar.rate_hz", 1.0 / mission.perception.lidar.rate_hz,
           mission.stack.dt);
}

MissionResult RunMission(const MissionConfig& mission, const WorldModel& world) {
  mission.Validate();
  const FlightStackConfig& stack = mission.stack;
  const double dt = stack.dt;
  const long perception_every =
      StepsPer("mission.perception.lidar.rate_hz", 1.0 / mission.perception.lidar.rate_hz, dt);
  const long control_every = stack.control_decimation;
  const double dt_control = dt * control_every;
  const long log_every = std::max(1L, std::lround(stack.log_interval / dt_control)) * control_every;
  const long steps = std::lround(mission.duration / dt);
  const double d_star = mission.avoidance.chi.d_star;

  // Flight stack.
  const RigidBodyDynamics dynamics(stack.vehicle);
  const VelocityController controller(stack.controller);
  const InnerRateLoop inner_loop(stack.inner_loop);
  const ExternalForceObserver observer(stack.observer);
  const ReferenceFilter reference_filter(stack.reference_filter);
  const Pilot pilot(mission.pilot);
  const MultiPlaneAvoidance avoidance(mission.avoidance.sigma,
                                      std::make_shared<PiecewiseChi>(mission.avoidance.chi),
                                      mission.avoidance.release_sigma, mission.avoidance.merge,
                                      ResolveReferenceBound(mission));
  const MultiPlaneMeasurementOptions measurement{mission.avoidance.measure_d_dot,
                                                 mission.avoidance.measure_d_ddot};
  const BrakingEnvelopeParams braking = ResolveBrakingEnvelope(mission);
  const double sensing_range = SensingRange(mission);
  const double safe_speed = MaxSafeStickSpeed(braking, sensing_range);
  const double speed_bound = MaxSpeedBound(mission);
  Eigen::AlignedBox3d world_box = world.Bounds();
  world_box.extend(mission.start.p_I);
  if (mission.goal.enabled) world_box.extend(mission.goal.p_I);

  // World consumers, built once from the same triangles.
  const GroundTruth truth(world);
  // The step's acceleration bound comes from the thrust applied in it (collision_monitor.h).
  const CollisionMonitor monitor(truth, mission.validation, stack.vehicle, stack.wind_I);
  std::unique_ptr<EmbreeScene> scene;
  std::unique_ptr<LidarPerception> lidar;
  std::unique_ptr<OraclePerception> oracle;
  std::unique_ptr<OraclePerception> true_planes;  // lidar mode: what its planes are scored against
  if (mission.perception.mode == PerceptionMode::kLidar) {
    EmbreeSceneConfig scene_config;
    scene_config.threads = 1;  // a run is single-threaded (batches run several side by side)
    scene = std::make_unique<EmbreeScene>(world, scene_config);
    lidar = std::make_unique<LidarPerception>(*scene, mission.perception, d_star,
                                              DeriveSeed(mission.seed, 1));
    true_planes = std::make_unique<OraclePerception>(world, d_star + 1.0, mission.perception.oracle);
  } else {
    oracle = std::make_unique<OraclePerception>(world, d_star + mission.perception.planes.range_margin,
                                                mission.perception.oracle);
  }
  std::mt19937_64 pilot_rng(DeriveSeed(mission.seed, 2));

  MissionResult result;
  result.mission = mission.name;
  result.world = mission.world_file;
  result.seed = mission.seed;
  result.perception = PerceptionModeName(mission.perception.mode);
  result.goal_enabled = mission.goal.enabled;
  result.braking = braking;
  result.sensing_range_m = sensing_range;
  result.max_safe_stick_speed_mps = safe_speed;
  result.telemetry.reserve(static_cast<std::size_t>(steps / log_every + 2));

  // State.
  RigidBodyState body;
  body.p_I = mission.start.p_I;
  body.q_IB = Eigen::Quaterniond(
      Eigen::AngleAxisd(mission.start.yaw_deg * M_PI / 180.0, Eigen::Vector3d::UnitZ()));
  ReferenceFilterState reference_state;
  VelocityControllerState controller_state;
  ExternalForceObserverState observer_state;
  observer_state.xdot_hat = body.VelocityInertial();
  observer_state.F_hat = stack.observer.mass * stack.vehicle.gravity * Eigen::Vector3d::UnitZ();
  MultiPlaneAvoidanceState avoidance_state;
  PilotState pilot_state;
  CollisionMonitorState monitor_state;
  std::deque<PerceptionUpdate> pending;  // taken, not yet delivered (latency)
  std::vector<Plane> known_planes;       // the latest delivered planes (for the envelope)
  ActuatorInput input{stack.vehicle.mass * stack.vehicle.gravity, Eigen::Vector3d::Zero()};
  Eigen::Vector3d omega_d = Eigen::Vector3d::Zero();
  const Eigen::Vector3d& wind = stack.wind_I;

  PlaneScores plane_scores;
  double intent_sq = 0.0, plane_count_sum = 0.0;
  long intervention_ticks = 0, saturated_ticks = 0;
  StageTiming& timing = result.timing;
  const Clock::time_point run_start = Clock::now();
  const std::clock_t cpu_start = std::clock();

  {
    const Clock::time_point a = Clock::now();
    monitor.Measure(&monitor_state, 0.0, body.p_I, body.q_IB);
    timing.validation_ms += Ms(a, Clock::now());
  }
  TelemetrySample sample;
  long k = 0;
  // Anything thrown from here on is a failure of the run, not bad input (RunFailure). The loop's
  // body keeps its indentation inside this try: RunMission is to be split into one loop with
  // seams (docs/ARCHITECTURE.md), and re-indenting it now would only conflict with that.
  try {
  for (; k <= steps; ++k) {
    const double t = k * dt;
    const Eigen::Vector3d xdot = body.VelocityInertial();
    result.max_speed_mps = std::max(result.max_speed_mps, xdot.norm());

    // Goal.
    if (mission.goal.enabled && !result.goal_reached &&
        (body.p_I - mission.goal.p_I).norm() <= mission.goal.radius) {
      result.goal_reached = true;
      result.time_to_goal_s = t;
      if (mission.goal.stop_at_goal) break;
    }

    // Perception: take a measurement now, deliver those whose latency has passed.
    if (k % perception_every == 0) {
      PerceptionUpdate update;
      if (lidar) {
        update = lidar->Update(t, body.p_I, body.q_IB);
        timing.lidar_ms += update.lidar_ms;
        timing.map_ms += update.map_ms;
        timing.planes_ms += update.planes_ms;
        const Clock::time_point a = Clock::now();
        plane_scores.Add(truth, true_planes->Update(t, body.p_I), update, body.p_I, d_star,
                         std::max(sensing_range, d_star + 1.0));
        timing.validation_ms += Ms(a, Clock::now());
      } else {
        const Clock::time_point a = Clock::now();
        update = oracle->Update(t, body.p_I);
        timing.planes_ms += Ms(a, Clock::now());
      }
      result.map_rejected_points += static_cast<long>(update.map_rejected);
      ++result.perception_updates;
      pending.push_back(std::move(update));
    }

    if (k % control_every == 0) {
      const Clock::time_point a = Clock::now();
      while (!pending.empty() && pending.front().time + mission.perception.latency <= t + 1e-12) {
        known_planes = pending.front().planes;
        avoidance_state = avoidance.UpdatePlanes(avoidance_state, known_planes, body.p_I);
        pending.pop_front();
      }
      const Eigen::Vector3d xddot = dynamics.AccelerationInertial(body, input, wind);
      const Eigen::Vector3d stick = pilot.Stick(pilot_state, t, body.p_I, BodyHeading(body.q_IB));
      Eigen::Vector3d limited = stick;
      if (mission.avoidance.clamp_stick_speed && limited.norm() > safe_speed) {
        limited *= safe_speed / limited.norm();
      }
      const StickLimit envelope = LimitStick(braking, limited, known_planes, body.p_I);
      limited = envelope.stick_I;

      const MultiPlaneAvoidanceOutput avoid = avoidance.Evaluate(
          avoidance_state, ReferenceFilter::Output(reference_state), body.p_I, xdot, xddot,
          measurement);  // eq. (10) summed over planes
      TrackExtremes(avoidance, avoidance_state, avoid, t, body.p_I, xdot, xddot, measurement,
                    &result.extremes);
      const VelocityControllerInput in =
          ControllerInput(stack, body, xddot, observer_state, avoid.reference);
      const VelocityControllerOutput command = controller.Compute(controller_state, in);
      const SaturatedCommand applied =
          ApplyActuatorLimits(stack.vehicle.limits, command.thrust, command.omega_d_B);

      ++result.control_ticks;
      intent_sq += (xdot - stick).squaredNorm();
      plane_count_sum += static_cast<double>(avoidance_state.planes.size());
      intervention_ticks += (avoid.sigma_sum_I.norm() > 0.05 || envelope.limited);
      saturated_ticks += applied.thrust_saturated;
      const Eigen::Vector3d b3 = body.q_IB * Eigen::Vector3d::UnitZ();
      result.max_tilt_deg = std::max(
          result.max_tilt_deg, std::acos(std::clamp(b3.z(), -1.0, 1.0)) * 180.0 / M_PI);
      timing.control_ms += Ms(a, Clock::now());

      if (k % log_every == 0) {
        const Clock::time_point b = Clock::now();
        sample.clearance = monitor.Measure(&monitor_state, t, body.p_I, body.q_IB);
        timing.validation_ms += Ms(b, Clock::now());
        sample.t = t;
        sample.p_I = body.p_I;
        sample.v_I = xdot;
        sample.rpy = RollPitchYaw(body.q_IB.toRotationMatrix());
        sample.thrust = applied.thrust;
        sample.stick_I = stick;
        sample.limited_I = limited;
        sample.xdot_r_I = avoid.reference.xdot;
        sample.planes = static_cast<int>(avoidance_state.planes.size());
        sample.sigma_sum = avoid.sigma_sum_I.norm();
        sample.sigma_max = avoid.sigma_max;
        result.telemetry.push_back(sample);
      }
      if (k == steps) break;

      const Clock::time_point c = Clock::now();
      observer_state = observer.Step(observer_state, xdot, body.q_IB, applied.thrust, dt_control);
      avoidance_state = avoidance.Step(avoidance_state, body.p_I, xdot, xddot, dt_control, measurement);
      controller_state = VelocityController::Step(controller_state, command, dt_control);
      reference_state = reference_filter.Step(reference_state, limited, dt_control);
      pilot_state = pilot.Step(pilot_state, dt_control, pilot_rng);
      input.thrust = applied.thrust;
      omega_d = applied.omega_d_B;
      timing.control_ms += Ms(c, Clock::now());
    }
    if (k == steps) break;

    const Clock::time_point a = Clock::now();
    StepMotion motion;
    motion.p0_I = body.p_I;
    motion.v0_I = xdot;
    motion.thrust = input.thrust;
    input.torque_B = inner_loop.Compute(body.w_B, omega_d);
    body = dynamics.Step(body, input, wind, dt);
    result.failure = CheckState(body, (k + 1) * dt, speed_bound, world_box,
                                mission.failure.max_distance_m);  // before the collision check
    if (result.failure.kind != FailureKind::kNone) {
      const double speed = body.VelocityInertial().norm();
      if (std::isfinite(speed)) result.max_speed_mps = std::max(result.max_speed_mps, speed);
      ++result.steps;
      ++k;
      break;
    }
    ++result.steps;
    const Clock::time_point b = Clock::now();
    timing.dynamics_ms += Ms(a, b);
    CollisionEvent event;
    motion.t = (k + 1) * dt;
    motion.dt = dt;
    motion.p1_I = body.p_I;
    motion.q1_IB = body.q_IB;
    const bool hit = monitor.CheckStep(&monitor_state, motion, &event);
    timing.validation_ms += Ms(b, Clock::now());
    if (hit && !result.collided) {
      result.collided = true;
      result.collision = event;
      result.collision_object = world.objects.at(static_cast<std::size_t>(event.object_id)).name;
      if (mission.validation.stop_on_collision) {
        ++k;
        break;
      }
    }
  }
  } catch (const std::exception& e) {
    result.failure = {FailureKind::kException, std::min(k, steps) * dt, e.what()};
  }
  result.completed = result.failure.kind == FailureKind::kNone;

  result.duration = std::min(k, steps) * dt;
  timing.total_ms = Ms(run_start, Clock::now());
  timing.cpu_ms = 1000.0 * static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  timing.real_time_factor = timing.total_ms > 0 ? 1000.0 * result.duration / timing.total_ms : 0;
  const double ticks = std::max(1L, result.control_ticks);
  result.intent_rms_mps = std::sqrt(intent_sq / ticks);
  result.intervention_fraction = intervention_ticks / ticks;
  result.thrust_saturated_fraction = saturated_ticks / ticks;
  result.mean_planes = plane_count_sum / ticks;
  result.min_clearance_m = monitor_state.min_clearance;
  result.min_clearance_time = monitor_state.min_clearance_time;
  result.min_clearance_p_I = monitor_state.min_clearance_p_I;
  result.checked_steps = monitor_state.checked_steps;
  result.clearance_queries = monitor_state.clearance_queries;
  result.collision_steps = monitor_state.colliding_steps;
  result.collision_count = monitor_state.contact_episodes;
  result.contact_time_s = monitor_state.contact_time;
  result.perception_errors = plane_scores.Errors();
  return result;
}

}  // namespace hoverguard
