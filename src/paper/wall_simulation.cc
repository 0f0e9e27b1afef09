#include "src/paper/wall_simulation.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "control/parameter_checks.h"
#include "control/wall_law.h"
#include "src/loop/closed_loop.h"
#include "src/paper/trace_recorder.h"
#include "src/paper/wall_judge.h"
#include "src/paper/wall_sensing.h"

namespace hoverguard {

void WallScenario::Validate(const std::string& path) const {
  RequirePositive(path + ".duration", duration);
  RequirePositive(path + ".detection_range", detection_range);
  for (int i = 0; i < 3; ++i) RequireFinite(path + ".p0[" + std::to_string(i) + "]", p0_I[i]);
  if (!(std::abs(wall.n_I.norm() - 1.0) < 1e-9)) {
    throw std::invalid_argument(path + ".wall.normal has norm " + FormatValue(wall.n_I.norm()) +
                                ": must be a unit vector");
  }
  RequireFinite(path + ".wall.offset", wall.c);
  const double d0 = wall.Distance(p0_I);
  if (!(d0 > 0.0)) {
    throw std::invalid_argument(path + ".p0: initial distance to the wall d(0) = " +
                                FormatValue(d0) + ": must be > 0 (H.2)");
  }
  sigma.Validate(path + ".sigma");
  chi.Validate(path + ".chi");
}

WallSimulationResult RunWallSimulation(const WallScenario& scenario,
                                       const FlightStackConfig& stack, const StickProfile& stick) {
  scenario.Validate();
  stack.Validate();
  WallLawParams params;
  params.sigma = scenario.sigma;
  params.chi = scenario.chi;
  params.detection_range = scenario.detection_range;
  params.measure_d_dot = scenario.measure_d_dot;
  params.measure_d_ddot = scenario.measure_d_ddot;
  LawPlatform platform;
  platform.dt_control = stack.dt * stack.control_decimation;
  platform.prefilter = stack.reference_filter;
  platform.sensing_range = scenario.detection_range;
  const WallLaw law(params, platform);
  const WallSensing sensing(scenario.wall);
  const WallJudge judge(scenario.wall);
  const ProfileStick pilot(stick);

  LoopConfig config;
  config.steps = std::lround(scenario.duration / stack.dt);
  config.perception_every = config.steps + 1;  // the wall is given once, at t = 0
  // Samples are taken on control ticks: the log interval is rounded to whole control intervals.
  config.log_every = ClosedLoop::LogEvery(stack);
  config.time_stages = false;
  const ClosedLoop loop(stack, config, pilot, sensing, law, judge);

  WallSimulationResult result;
  result.trace.reserve(config.steps / config.log_every + 2);
  TraceRecorder trace(law, &result);
  RigidBodyState start;  // at rest, R(0) = I
  start.p_I = scenario.p0_I;
  LoopState state = loop.Initial(start, 0);
  loop.Run(state, {&trace});

  const WallJudgeState& j = static_cast<const WallJudgeState&>(*state.judge);
  const LoopStatistics& s = state.statistics;
  result.min_d = j.min_d;
  result.min_d_time = j.min_d_time;
  result.finite = j.finite;
  result.steps = s.steps;
  result.gamma_guard_steps = s.gamma_guard_ticks;
  result.attitude_guard_steps = s.attitude_guard_ticks;
  result.thrust_saturated_steps = s.thrust_saturated_ticks;
  result.rate_saturated_steps = s.rate_saturated_ticks;
  return result;
}

}  // namespace hoverguard
