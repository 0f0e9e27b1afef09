// The closed loop (src/loop/closed_loop.h): its whole state is LoopState, so a snapshot taken
// mid-run continues exactly as the original, bit for bit, with the mission's own seams (random
// pilot, oracle perception with latency, the lidar chain with its local map, the hua law, the
// mission judge) and with Section V's.
#include "src/loop/closed_loop.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "control/section_v_pilot.h"
#include "control/wall_law.h"
#include "src/mission/collision_monitor.h"
#include "src/mission/law_registry.h"
#include "src/mission/mission_judge.h"
#include "src/mission/mission_loader.h"
#include "src/mission/mission_report.h"
#include "src/mission/mission_runner.h"
#include "src/mission/oracle_sensing.h"
#include "src/mission/pilot_stick.h"
#include "src/mission/telemetry_recorder.h"
#include "src/paper/paper_simulations.h"
#include "src/paper/trace_recorder.h"
#include "src/paper/wall_judge.h"
#include "src/paper/wall_sensing.h"
#include "src/world/generators.h"
#include "src/world/primitives.h"
#include "src/world/world_loader.h"

namespace hoverguard {
namespace {

// Same bits (NaN equals NaN).
bool Same(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }
bool Same(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return Same(a.x(), b.x()) && Same(a.y(), b.y()) && Same(a.z(), b.z());
}

void ExpectSameBody(const RigidBodyState& a, const RigidBodyState& b) {
  EXPECT_TRUE(Same(a.p_I, b.p_I));
  EXPECT_TRUE(Same(a.v_B, b.v_B));
  EXPECT_TRUE(Same(a.w_B, b.w_B));
  EXPECT_TRUE(Same(a.q_IB.coeffs().head<3>(), b.q_IB.coeffs().head<3>()));
  EXPECT_TRUE(Same(a.q_IB.w(), b.q_IB.w()));
}

void ExpectSameStatistics(const LoopStatistics& a, const LoopStatistics& b) {
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.control_ticks, b.control_ticks);
  EXPECT_EQ(a.perception_updates, b.perception_updates);
  EXPECT_TRUE(Same(a.intent_sq, b.intent_sq));
  EXPECT_TRUE(Same(a.law_planes_sum, b.law_planes_sum));
  EXPECT_EQ(a.intervention_ticks, b.intervention_ticks);
  EXPECT_EQ(a.thrust_saturated_ticks, b.thrust_saturated_ticks);
  EXPECT_TRUE(Same(a.min_b3_z, b.min_b3_z));
  EXPECT_TRUE(Same(a.max_speed_sq, b.max_speed_sq));
  EXPECT_TRUE(Same(a.extremes.sigma_max, b.extremes.sigma_max));
  EXPECT_TRUE(Same(a.extremes.xdot_r_max_time, b.extremes.xdot_r_max_time));
  EXPECT_EQ(a.extremes.sigma_max_plane, b.extremes.sigma_max_plane);
}

void ExpectSameRows(const std::vector<TelemetrySample>& a, const std::vector<TelemetrySample>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_TRUE(Same(a[i].t, b[i].t)) << i;
    EXPECT_TRUE(Same(a[i].p_I, b[i].p_I)) << i;
    EXPECT_TRUE(Same(a[i].v_I, b[i].v_I)) << i;
    EXPECT_TRUE(Same(a[i].stick_I, b[i].stick_I)) << i;
    EXPECT_TRUE(Same(a[i].xdot_r_I, b[i].xdot_r_I)) << i;
    EXPECT_TRUE(Same(a[i].sigma_max, b[i].sigma_max)) << i;
    EXPECT_TRUE(Same(a[i].clearance, b[i].clearance)) << i;
  }
}

// Two 1 m thick walls forming a corner ahead of the start (x = 0 and y = 6 faces).
WorldModel Corner() {
  WorldModel world;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(0.5, 0.0, 0.0);
  world.objects.push_back(MakeBox("front", pose, Eigen::Vector3d(1.0, 60.0, 60.0)));
  pose.translation() = Eigen::Vector3d(-10.0, 6.5, 0.0);
  world.objects.push_back(MakeBox("side", pose, Eigen::Vector3d(20.0, 1.0, 60.0)));
  for (std::size_t i = 0; i < world.objects.size(); ++i) world.objects[i].id = static_cast<int>(i);
  world.source = "test corner";
  return world;
}

// A random pilot pushing toward the corner, oracle planes 40 ms late.
MissionConfig RandomPilotMission(PerceptionMode mode) {
  MissionConfig mission;
  mission.world_file = "test corner";
  mission.perception.mode = mode;
  mission.perception.latency = 0.04;
  mission.start.p_I = Eigen::Vector3d(-12.0, 0.0, -2.0);
  mission.goal.enabled = false;
  mission.pilot.kind = PilotKind::kRandom;
  mission.pilot.random_mean = Eigen::Vector3d(2.0, 1.0, 0.0);
  mission.pilot.random_sigma = 1.5;
  mission.duration = 12.0;
  mission.seed = 7;
  return mission;
}

// The mission's seams, as RunMission wires them (oracle mode).
struct MissionLoop {
  explicit MissionLoop(const MissionConfig& m)
      : mission(m),
        world(Corner()),
        truth(world),
        monitor(truth, mission.validation, mission.stack.vehicle, mission.stack.wind_I),
        judge(mission, world, monitor),
        perception(world, mission.avoidance.chi.d_star + mission.perception.planes.range_margin,
                   mission.perception.oracle),
        pilot(mission.pilot),
        law(MakeMissionLaw(mission)) {
    config.steps = std::lround(mission.duration / mission.stack.dt);
    config.perception_every = 100;  // 10 Hz at 1 kHz
    config.log_every = 20;
    config.latency = mission.perception.latency;
    config.time_stages = false;
    loop = std::make_unique<ClosedLoop>(mission.stack, config, pilot, perception, *law, judge);
  }
  LoopState Initial() const {
    RigidBodyState start;
    start.p_I = mission.start.p_I;
    return loop->Initial(start, DeriveSeed(mission.seed, 2));
  }
  MissionConfig mission;
  WorldModel world;
  GroundTruth truth;
  CollisionMonitor monitor;
  MissionJudge judge;
  OracleSensing perception;
  PilotStick pilot;
  std::unique_ptr<AvoidanceLaw> law;
  LoopConfig config;
  std::unique_ptr<ClosedLoop> loop;
};

TEST(ClosedLoop, AMissionSnapshotContinuesBitForBit) {
  const MissionLoop m(RandomPilotMission(PerceptionMode::kOracle));
  // Uninterrupted.
  LoopState whole = m.Initial();
  std::vector<TelemetrySample> whole_rows;
  TelemetryRecorder whole_recorder(&whole_rows);
  m.loop->Run(whole, {&whole_recorder});
  ASSERT_TRUE(whole.done);
  ASSERT_EQ(whole.k, m.config.steps);
  // Planes were delivered and acted on, with the random pilot's generator in use.
  EXPECT_GT(whole.statistics.extremes.sigma_max, 0.1);
  EXPECT_GT(whole.statistics.perception_updates, 100);

  // Interrupted at an odd step (between control ticks, with a delivery pending), snapshotted,
  // continued; then the snapshot restored and continued again.
  LoopState first = m.Initial();
  std::vector<TelemetrySample> rows;
  TelemetryRecorder recorder(&rows);
  m.loop->Run(first, {&recorder}, 5021);
  ASSERT_EQ(first.k, 5021);
  ASSERT_FALSE(first.pending.empty());
  const LoopState snapshot = first.Clone();
  const std::size_t rows_before = rows.size();
  m.loop->Run(first, {&recorder});
  std::vector<TelemetrySample> continued(rows.begin() + static_cast<long>(rows_before), rows.end());

  LoopState restored = snapshot.Clone();
  std::vector<TelemetrySample> again;
  TelemetryRecorder again_recorder(&again);
  m.loop->Run(restored, {&again_recorder});

  ExpectSameRows(continued, again);
  ExpectSameRows(rows, whole_rows);
  for (const LoopState* s : {&first, &restored}) {
    EXPECT_EQ(s->k, whole.k);
    ExpectSameBody(s->body, whole.body);
    ExpectSameStatistics(s->statistics, whole.statistics);
    EXPECT_TRUE(s->pilot_rng == whole.pilot_rng);  // the random pilot drew as often
    const auto& a = static_cast<const MissionJudgeState&>(*s->judge);
    const auto& b = static_cast<const MissionJudgeState&>(*whole.judge);
    EXPECT_TRUE(Same(a.monitor.min_clearance, b.monitor.min_clearance));
    EXPECT_EQ(a.monitor.clearance_queries, b.monitor.clearance_queries);
  }
}

TEST(ClosedLoop, ASnapshotIsIndependentOfTheOriginal) {
  const MissionLoop m(RandomPilotMission(PerceptionMode::kOracle));
  LoopState state = m.Initial();
  m.loop->Run(state, {}, 3000);
  const LoopState snapshot = state.Clone();
  m.loop->Run(state, {});  // the original flies on
  EXPECT_EQ(snapshot.k, 3000);
  EXPECT_FALSE(snapshot.done);
  EXPECT_FALSE(Same(snapshot.body.p_I, state.body.p_I));
}

// The summary without its timing (wall clock) and with the world's file name only.
nlohmann::json Comparable(const MissionResult& r) {
  nlohmann::json j = nlohmann::json::parse(MissionSummaryJson(r));
  j.erase("timing");
  return j;
}

// Stage timing off (MissionRunOptions::time_stages, as batches fly): the same summary and telemetry
// bit for bit, the loop's own stage times not measured (null), the perception's and the run's wall
// time still there.
TEST(ClosedLoop, StageTimingOffChangesNothingButTheStageTimes) {
  MissionConfig mission =
      LoadMission(std::string(HOVERGUARD_SOURCE_DIR) + "/worlds/missions/forest.yaml");
  mission.duration = 6.0;
  const WorldModel world = LoadWorld(mission.world_file);
  const MissionResult timed = RunMission(mission, world);
  MissionRunOptions options;
  options.time_stages = false;
  const MissionResult untimed = RunMission(mission, world, options);
  ASSERT_TRUE(untimed.completed) << untimed.failure.message;
  EXPECT_EQ(Comparable(untimed).dump(), Comparable(timed).dump());
  ExpectSameRows(untimed.telemetry, timed.telemetry);
  EXPECT_GT(timed.timing.dynamics_ms, 0.0);
  EXPECT_GT(timed.timing.control_ms, 0.0);
  EXPECT_GT(timed.timing.validation_ms, 0.0);
  EXPECT_TRUE(std::isnan(untimed.timing.dynamics_ms));  // not measured: null in the summary
  EXPECT_TRUE(std::isnan(untimed.timing.control_ms));
  EXPECT_TRUE(std::isnan(untimed.timing.validation_ms));
  const nlohmann::json stages = nlohmann::json::parse(MissionSummaryJson(untimed))["timing"]["stages_ms"];
  EXPECT_TRUE(stages["dynamics"].is_null());
  EXPECT_TRUE(stages["validation"].is_null());
  EXPECT_TRUE(stages["lidar"].is_number());
  EXPECT_GT(untimed.timing.lidar_ms, 0.0);
  EXPECT_GT(untimed.timing.total_ms, 0.0);
}

// A lidar run (the bundled forest, 12 s; and forest_flow, with the optical-flow sensor's generator
// and the law's held phi_perp): cloned mid-flight at an odd step, the original flown to its end
// first, then the clone: the clone's run gives the uninterrupted run's summary and telemetry bit
// for bit, and so does the original (the copy shares nothing that changes: map, tracker,
// generators, scan). Prints what the clone cost.
class LidarSnapshot : public ::testing::TestWithParam<std::string> {};

TEST_P(LidarSnapshot, ContinuesBitForBit) {
  MissionConfig mission =
      LoadMission(std::string(HOVERGUARD_SOURCE_DIR) + "/worlds/missions/" + GetParam() + ".yaml");
  ASSERT_EQ(mission.perception.mode, PerceptionMode::kLidar);
  mission.duration = 12.0;
  const WorldModel world = LoadWorld(mission.world_file);
  const MissionResult whole = RunMission(mission, world);
  ASSERT_TRUE(whole.completed) << whole.failure.message;
  ASSERT_GT(whole.extremes.sigma_max, 0.1);  // trunks were avoided on the lidar's planes

  MissionRunOptions options;
  options.pause_at = 6011;  // between control ticks, 1.1 scans after a perception update
  std::vector<TelemetrySample> original_rows;
  LoopStatistics original_statistics;
  double clone_ms = 0.0;
  options.on_pause = [&](const ClosedLoop& loop, LoopState& state) {
    LoopState original = std::move(state);
    const auto a = std::chrono::steady_clock::now();
    state = original.Clone();
    clone_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - a).count();
    TelemetryRecorder recorder(&original_rows);
    loop.Run(original, {&recorder});  // the original to its end, before the clone flies on
    original_statistics = original.statistics;
  };
  const MissionResult cloned = RunMission(mission, world, options);
  EXPECT_EQ(Comparable(cloned).dump(), Comparable(whole).dump());
  // The clone's run records every row (before the pause from the original, after it its own).
  ExpectSameRows(cloned.telemetry, whole.telemetry);
  const std::size_t before = whole.telemetry.size() - original_rows.size();
  ExpectSameRows(original_rows, std::vector<TelemetrySample>(
                                    whole.telemetry.begin() + static_cast<long>(before),
                                    whole.telemetry.end()));
  EXPECT_EQ(original_statistics.steps, whole.steps);
  EXPECT_EQ(original_statistics.perception_updates, whole.perception_updates);
  EXPECT_TRUE(Same(original_statistics.extremes.sigma_max, whole.extremes.sigma_max));
  std::printf("%s: lidar LoopState::Clone() at t = %.3f s: %.3f ms\n", GetParam().c_str(),
              options.pause_at * 1e-3, clone_ms);
  RecordProperty("clone_ms", std::to_string(clone_ms));
}

INSTANTIATE_TEST_SUITE_P(Bundled, LidarSnapshot, ::testing::Values("forest", "forest_flow"));

TEST(ClosedLoop, SectionVSnapshotContinuesBitForBit) {
  const WallScenario scenario = MakePaperSimulation("sim1").runs.front();
  const FlightStackConfig stack = PaperFlightStack();
  WallLawParams params;
  params.sigma = scenario.sigma;
  params.chi = scenario.chi;
  params.detection_range = scenario.detection_range;
  LawPlatform platform;
  platform.prefilter = stack.reference_filter;
  const WallLaw law(params, platform);
  const WallSensing sensing(scenario.wall);
  const WallJudge judge(scenario.wall);
  const ProfileStick pilot(SectionVStick);
  LoopConfig config;
  config.steps = 30000;  // 30 s: the first phases
  config.perception_every = config.steps + 1;
  config.log_every = 10;
  config.time_stages = false;
  const ClosedLoop loop(stack, config, pilot, sensing, law, judge);
  RigidBodyState start;
  start.p_I = scenario.p0_I;

  LoopState whole = loop.Initial(start, 0);
  WallSimulationResult whole_trace;
  TraceRecorder whole_recorder(law, &whole_trace);
  loop.Run(whole, {&whole_recorder});

  LoopState state = loop.Initial(start, 0);
  WallSimulationResult trace;
  TraceRecorder recorder(law, &trace);
  loop.Run(state, {&recorder}, 12345);
  LoopState restored = state.Clone();
  loop.Run(restored, {&recorder});
  ExpectSameBody(restored.body, whole.body);
  ASSERT_EQ(trace.trace.size(), whole_trace.trace.size());
  for (std::size_t i = 0; i < trace.trace.size(); ++i) {
    ASSERT_TRUE(Same(trace.trace[i].sigma, whole_trace.trace[i].sigma)) << i;
    ASSERT_TRUE(Same(trace.trace[i].d, whole_trace.trace[i].d)) << i;
  }
  EXPECT_TRUE(Same(static_cast<const WallJudgeState&>(*restored.judge).min_d,
                   static_cast<const WallJudgeState&>(*whole.judge).min_d));
  EXPECT_GT(whole_trace.first_detection_time, 0.0);  // the wall was reached
}

TEST(ClosedLoop, RefusesABadConfig) {
  const WallScenario scenario = MakePaperSimulation("sim1").runs.front();
  const FlightStackConfig stack = PaperFlightStack();
  LawPlatform platform;
  platform.prefilter = stack.reference_filter;
  WallLawParams params;
  const WallLaw law(params, platform);
  const WallSensing sensing(scenario.wall);
  const WallJudge judge(scenario.wall);
  const ProfileStick pilot(SectionVStick);
  LoopConfig config;
  config.steps = 10;
  config.log_every = 0;
  try {
    ClosedLoop(stack, config, pilot, sensing, law, judge);
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("loop.log_every"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hoverguard
