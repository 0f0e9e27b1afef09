// Missions with Section IV's optical flow (perception.flow: optical_flow, src/mission/flow_sensing.h):
// law hua's phi_perp per tracked plane measured by a flow sensor looking along the plane's -n
// instead of -d_dot/d from the plane's geometry. A noise-free sensor reproduces the geometry run;
// with noise the bundled forest and corridor stay collision-free; the law holds a plane's last
// reading; a bad flow configuration is refused naming the file, the field and the value (exit 2).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "control/hua_law.h"
#include "src/mission/mission_loader.h"
#include "src/mission/mission_runner.h"
#include "src/world/world_loader.h"
#include "tests/apps/run_cli.h"
#include "tests/scratch_dir.h"

namespace hoverguard {
namespace {

const std::string kMissions = std::string(HOVERGUARD_SOURCE_DIR) + "/worlds/missions";

MissionConfig Load(const std::string& name, PerceptionMode mode) {
  MissionConfig mission = LoadMission(kMissions + "/" + name + ".yaml");
  mission.perception.mode = mode;
  return mission;
}

// Watches the law's phi_perp: at every control tick, for each present tracked plane that has a
// flow reading, the reading against the geometry's -d_dot/d at that tick.
class FlowWatcher : public RunObserver {
 public:
  void OnControl(const ControlTick& tick) override {
    const auto* s = dynamic_cast<const HuaLawState*>(&tick.law_state);
    if (s == nullptr) return;
    for (const PlaneSigmaState& entry : s->avoidance.planes) {
      const double d = entry.plane.Distance(tick.vehicle.p_I);
      if (!entry.present || !entry.flow_measured || !(d > 0.0)) continue;
      const double geometry = -entry.plane.DistanceRate(tick.vehicle.xdot_I) / d;
      max_error = std::max(max_error, std::abs(entry.flow_phi_perp - geometry));
      sum_error += entry.flow_phi_perp - geometry;
      sum_sq_error += std::pow(entry.flow_phi_perp - geometry, 2);
      max_phi = std::max(max_phi, std::abs(geometry));
      ++samples;
    }
  }
  double max_error = 0.0, sum_error = 0.0, sum_sq_error = 0.0, max_phi = 0.0;
  long samples = 0;
};

struct Flown {
  MissionResult result;
  double max_flow_error = 0.0, rms_flow_error = 0.0, max_phi = 0.0;
  long flow_samples = 0;
};

Flown Fly(const MissionConfig& mission) {
  FlowWatcher watcher;
  MissionRunOptions options;
  options.observers = {&watcher};
  Flown f;
  f.result = RunMission(mission, LoadWorld(mission.world_file), options);
  EXPECT_TRUE(f.result.completed) << f.result.failure.message;
  f.max_flow_error = watcher.max_error;
  f.rms_flow_error = watcher.samples ? std::sqrt(watcher.sum_sq_error / watcher.samples) : 0.0;
  f.max_phi = watcher.max_phi;
  f.flow_samples = watcher.samples;
  return f;
}

MissionConfig WithFlow(MissionConfig mission, double rate_hz, double sigma) {
  mission.perception.flow = FlowSource::kOpticalFlow;
  mission.perception.optical_flow.rate_hz = rate_hz;
  mission.perception.optical_flow.flow_sigma = sigma;
  return mission;
}

// The largest distance between the two runs' positions at the same logged instants up to `until`.
double MaxPathGap(const MissionResult& a, const MissionResult& b, double until) {
  EXPECT_EQ(a.telemetry.size(), b.telemetry.size());
  double gap = 0.0;
  for (std::size_t i = 0; i < std::min(a.telemetry.size(), b.telemetry.size()); ++i) {
    if (a.telemetry[i].t > until) break;
    gap = std::max(gap, (a.telemetry[i].p_I - b.telemetry[i].p_I).norm());
  }
  return gap;
}

struct Reproduction {
  SigmaMode mode;
  PerceptionMode perception;
  double rate_hz;
  double max_flow_error;  // [1/s] |phi_perp - (-d_dot/d)| of the present planes
  double max_path_gap;    // [m] up to gap_until
  double clearance_gap;   // [m] between the minimum clearances
  double gap_until;       // [s]
};

class NoiseFreeFlow : public ::testing::TestWithParam<Reproduction> {};

// The wall mission (a careless pilot pushing at 6 m/s into Section V's wall for 20 s) flown with
// phi_perp from the geometry and from a noise-free flow sensor. The oracle's plane is the wall
// itself, so the flow sensor's depth along -n is the plane's d to float precision (Embree casts
// in float: ~1e-7 relative) and at the control rate (500 Hz) the runs agree to ~1e-6; at 100 Hz
// the reading is up to 8 ms old (-d_dot/d changes by up to ~0.05 1/s per 10 ms while braking).
// The lidar's plane is fitted to noisy returns (2 cm): its d differs from the wall's true depth by
// millimetres, and phi_perp by that share. In telemetry_optical_flow mode phi_perp enters only
// sigma_ddot (d_dot = -phi_perp d in x_r^(3)); in optical_flow mode (Lemma 2) it is integrated
// into rho = ln(d/d(0)), and on this mission Lemma 2 is poorly damped (the paper's remark for a
// large eta: measured, the vehicle swings between 5 and 6.5 m from the wall for 10 s), so the
// held readings' phase difference grows into a different swing (0.9 m apart at 12 s) while the
// minimum clearance differs by 1 cm: its paths are compared over the approach (4 s).
// Tolerances: about 3x (and at least 1e-6 above) what was measured.
TEST_P(NoiseFreeFlow, ReproducesTheGeometryRun) {
  const Reproduction& c = GetParam();
  MissionConfig geometry = Load("wall", c.perception);
  geometry.avoidance.sigma.mode = c.mode;
  const Flown g = Fly(geometry);
  const Flown f = Fly(WithFlow(geometry, c.rate_hz, 0.0));
  EXPECT_EQ(g.flow_samples, 0);                   // geometry: no flow readings
  ASSERT_GT(f.flow_samples, 1000);                // the wall was seen for seconds
  EXPECT_GT(f.max_phi, 0.5);                      // approached fast: -d_dot/d well above 0
  const double gap = MaxPathGap(g.result, f.result, c.gap_until);
  const double clearance = std::abs(g.result.min_clearance_m - f.result.min_clearance_m);
  std::printf("%s %s %g Hz: flow error max %.3g rms %.3g 1/s (|phi| <= %.3g), path gap %.3g m, "
              "clearance %.6f vs %.6f m\n",
              SigmaModeName(c.mode), PerceptionModeName(c.perception), c.rate_hz, f.max_flow_error,
              f.rms_flow_error, f.max_phi, gap, g.result.min_clearance_m, f.result.min_clearance_m);
  EXPECT_LT(f.max_flow_error, c.max_flow_error);
  EXPECT_LT(gap, c.max_path_gap);
  EXPECT_LT(clearance, c.clearance_gap);
  EXPECT_FALSE(f.result.collided);
  EXPECT_EQ(f.result.goal_reached, g.result.goal_reached);
}

INSTANTIATE_TEST_SUITE_P(
    Wall, NoiseFreeFlow,
    ::testing::Values(
        // Measured: 1.6e-7 1/s, 1.7e-8 m, 0 m.
        Reproduction{SigmaMode::kTelemetryOpticalFlow, PerceptionMode::kOracle, 500, 1e-6, 1e-6, 1e-6, 1e9},
        // Measured: 9.1e-8 1/s, 1.9e-8 m, 0 m.
        Reproduction{SigmaMode::kOpticalFlow, PerceptionMode::kOracle, 500, 1e-6, 1e-6, 1e-6, 1e9},
        // Measured: 0.029 1/s (the hold), 0.011 m, 1.5e-3 m.
        Reproduction{SigmaMode::kTelemetryOpticalFlow, PerceptionMode::kOracle, 100, 0.06, 0.03, 5e-3, 1e9},
        // Measured: 0.024 1/s, 0.01 m over the approach, 0.010 m.
        Reproduction{SigmaMode::kOpticalFlow, PerceptionMode::kOracle, 100, 0.06, 0.03, 0.03, 4.0},
        // Measured: 1.2e-4 1/s (the fitted plane's d against the wall's depth), 2.2e-5 m, 6e-6 m.
        Reproduction{SigmaMode::kTelemetryOpticalFlow, PerceptionMode::kLidar, 500, 1e-3, 1e-4, 3e-5, 1e9}),
    [](const auto& info) {
      return std::string(SigmaModeName(info.param.mode)) + "_" +
             PerceptionModeName(info.param.perception) + "_" +
             std::to_string(static_cast<int>(info.param.rate_hz)) + "Hz";
    });

// With noise (the bundled forest_flow: 0.05 1/s per component at 100 Hz; the corridor given the
// same sensor and sigma mode), lidar and oracle: no collision, the goal reached, and the readings
// the law held differ from -d_dot/d by about the noise (the sensor sees the true surface along
// -n: on a trunk, or a lidar plane, that is not the plane's d).
struct NoisyCase {
  const char* mission;
  PerceptionMode perception;
  double min_clearance;  // [m]
};

class NoisyFlow : public ::testing::TestWithParam<NoisyCase> {};

TEST_P(NoisyFlow, TheBundledMissionStaysCollisionFree) {
  const NoisyCase& c = GetParam();
  MissionConfig mission = Load(c.mission, c.perception);
  if (mission.perception.flow == FlowSource::kGeometry) {  // the corridor: give it the sensor
    mission = WithFlow(mission, 100.0, 0.05);
    mission.avoidance.sigma.mode = SigmaMode::kTelemetryOpticalFlow;
  }
  ASSERT_EQ(mission.perception.flow, FlowSource::kOpticalFlow);
  ASSERT_GT(mission.perception.optical_flow.flow_sigma, 0.0);
  const Flown f = Fly(mission);
  std::printf("%s %s: clearance %.3f m, goal %d, flow rms error %.3g 1/s over %ld samples\n",
              c.mission, PerceptionModeName(c.perception), f.result.min_clearance_m,
              f.result.goal_reached, f.rms_flow_error, f.flow_samples);
  EXPECT_FALSE(f.result.collided) << f.result.collision_object;
  EXPECT_TRUE(f.result.goal_reached);
  EXPECT_GT(f.result.min_clearance_m, c.min_clearance);
  EXPECT_GT(f.flow_samples, 1000);
  EXPECT_GT(f.rms_flow_error, 0.02);  // the noise is there (0.05 per component)...
  EXPECT_LT(f.rms_flow_error, 0.5);   // ...and the readings are the planes' flow
}

INSTANTIATE_TEST_SUITE_P(
    Bundled, NoisyFlow,
    ::testing::Values(NoisyCase{"forest_flow", PerceptionMode::kLidar, 0.5},
                      NoisyCase{"forest_flow", PerceptionMode::kOracle, 0.5},
                      NoisyCase{"corridor", PerceptionMode::kLidar, 0.2},
                      NoisyCase{"corridor", PerceptionMode::kOracle, 0.2}),
    [](const auto& info) {
      return std::string(info.param.mission) + "_" + PerceptionModeName(info.param.perception);
    });

// The same mission and seed, the same run: the flow's noise is seeded (DeriveSeed(seed, 4)).
TEST(NoisyFlow, IsDeterministic) {
  MissionConfig mission = Load("wall", PerceptionMode::kOracle);
  mission.avoidance.sigma.mode = SigmaMode::kOpticalFlow;
  mission = WithFlow(mission, 100.0, 0.05);
  mission.duration = 6.0;
  const Flown a = Fly(mission), b = Fly(mission);
  ASSERT_EQ(a.result.telemetry.size(), b.result.telemetry.size());
  for (std::size_t i = 0; i < a.result.telemetry.size(); ++i) {
    ASSERT_EQ(a.result.telemetry[i].p_I, b.result.telemetry[i].p_I) << i;
  }
  mission.seed = 2;  // another seed, other noise
  EXPECT_GT(MaxPathGap(a.result, Fly(mission).result, 1e9), 1e-6);
}

// The law's side (control/hua_law.h): a valid reading replaces a plane's phi_perp, an invalid one
// (nothing seen along -n) keeps the last, a reading for a plane no longer tracked is ignored; the
// sigma filter of telemetry_optical_flow then uses d_dot = -phi_perp d (its sigma_ddot).
TEST(HuaLawFlow, HoldsThePlanesLastReading) {
  HuaLawParams params;
  params.sigma.mode = SigmaMode::kTelemetryOpticalFlow;
  params.measurement.phi_perp_from_flow = true;
  LawPlatform platform;
  const HuaLaw law(params, platform);
  EXPECT_TRUE(law.needs().normal_flow);
  LawVehicleState vehicle;
  vehicle.p_I = Eigen::Vector3d(-2.0, 0.0, -1.0);  // 2 m from the wall x = 0, n = -e1
  vehicle.xdot_I = Eigen::Vector3d(1.0, 0.0, 0.0);  // d_dot = -1 m/s: phi_perp = 0.5 1/s
  std::unique_ptr<AvoidanceLawState> state = law.Initial(vehicle);
  PerceivedObstacles obstacles;
  obstacles.planes = {Plane{7, -Eigen::Vector3d::UnitX(), 0.0}};
  law.Deliver(*state, obstacles, vehicle);
  const std::vector<Plane> asked = law.FlowPlanes(*state);
  ASSERT_EQ(asked.size(), 1u);
  EXPECT_EQ(asked[0].id, 7);
  const auto& s = static_cast<const HuaLawState&>(*state);
  EXPECT_FALSE(s.avoidance.planes[0].flow_measured);
  law.DeliverFlow(*state, NormalFlowUpdate{0.0, {{7, true, 0.5}, {9, true, 3.0}}});
  EXPECT_TRUE(s.avoidance.planes[0].flow_measured);
  EXPECT_EQ(s.avoidance.planes[0].flow_phi_perp, 0.5);
  law.DeliverFlow(*state, NormalFlowUpdate{0.01, {{7, false, 0.0}}});  // nothing seen: held
  EXPECT_EQ(s.avoidance.planes[0].flow_phi_perp, 0.5);
  // The filter is told phi_perp: d_dot = -phi_perp d = -1 m/s, as the geometry gives.
  const MultiPlaneMeasurementOptions& options = law.params().measurement;
  const auto phi = [&](const MultiPlaneMeasurementOptions& o) {
    return law.avoidance().Measure(s.avoidance.planes[0], vehicle.p_I, vehicle.xdot_I, {0, 0, 0}, o);
  };
  EXPECT_EQ(phi(options).phi_perp, 0.5);
  law.DeliverFlow(*state, NormalFlowUpdate{0.02, {{7, true, 0.25}}});
  EXPECT_EQ(phi(options).phi_perp, 0.25);
  EXPECT_EQ(phi(options).d_dot, -1.0);  // the geometry's, for the modes that read it
  // Without the flag, phi_perp is the geometry's -d_dot/d whatever was delivered.
  EXPECT_EQ(phi(MultiPlaneMeasurementOptions{}).phi_perp, 0.5);
  // A mode that does not read phi_perp refuses the flag.
  params.sigma.mode = SigmaMode::kFirstOrder;
  EXPECT_THROW(HuaLaw(params, platform), std::invalid_argument);
}

// Bad flow configuration: refused at load with the file, line, field and value; `hoverguard run`
// exits 2 and says the same.
void ExpectRefused(const std::string& yaml, const std::string& field, const std::string& says) {
  const std::string source = kMissions + "/flow_bad.yaml";
  try {
    LoadMissionFromString("world: ../wall.yaml\n" + yaml, source, kMissions);
    ADD_FAILURE() << "accepted: " << yaml;
  } catch (const MissionLoadError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(source + ":"), std::string::npos) << what;
    EXPECT_NE(what.find(field), std::string::npos) << what;
    EXPECT_NE(what.find(says), std::string::npos) << what;
  }
}

TEST(FlowConfig, BadValuesAreRefusedNamingTheField) {
  ExpectRefused("perception: {flow: camera}\n", "perception.flow", "camera");
  ExpectRefused("avoidance: {mode: optical_flow}\nperception:\n  flow: optical_flow\n"
                "  optical_flow: {rate_hz: -5}\n",
                "perception.optical_flow.rate_hz", "-5");
  ExpectRefused("avoidance: {mode: optical_flow}\nperception:\n  flow: optical_flow\n"
                "  optical_flow: {min_range: 12}\n",
                "perception.optical_flow.min_range", "12");
  ExpectRefused("avoidance: {mode: optical_flow}\nperception:\n  flow: optical_flow\n"
                "  optical_flow: {flow_sigma: -0.1}\n",
                "perception.optical_flow.flow_sigma", "-0.1");
  ExpectRefused("avoidance: {mode: optical_flow}\nperception:\n  flow: optical_flow\n"
                "  optical_flow: {lens: wide}\n",
                "perception.optical_flow.lens", "lens");
  ExpectRefused("perception:\n  optical_flow: {rate_hz: 50}\n", "perception.optical_flow",
                "only for perception.flow: optical_flow");
  ExpectRefused("perception: {flow: optical_flow}\n", "perception.flow",
                "avoidance.mode first_order does not read phi_perp");
  ExpectRefused("avoidance: {law: none}\nperception: {flow: optical_flow}\n", "perception.flow",
                "law none does not read phi_perp");
}

TEST(FlowConfig, ARateThatIsNotOnControlTicksIsRefusedBeforeTheRun) {
  MissionConfig mission = WithFlow(Load("wall", PerceptionMode::kOracle), 300.0, 0.0);
  mission.avoidance.sigma.mode = SigmaMode::kOpticalFlow;
  try {
    CheckMissionRunnable(mission);
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("mission.perception.optical_flow.rate_hz"),
              std::string::npos) << e.what();
  }
  mission.perception.optical_flow.rate_hz = 125.0;  // 8 ms: 8 dynamics steps, 4 control ticks
  EXPECT_NO_THROW(CheckMissionRunnable(mission));
  mission.perception.optical_flow.rate_hz = 400.0;  // 2.5 ms: not a whole number of control ticks
  EXPECT_THROW(CheckMissionRunnable(mission), std::invalid_argument);
}

TEST(FlowConfig, HoverguardRunExitsTwoOnABadFlowField) {
  const testing::ScratchDir scratch("flow_bad_config");
  const std::string dir = scratch.path().string();
  const std::string file = dir + "/bad.yaml";
  std::ofstream(file) << "world: " << std::string(HOVERGUARD_SOURCE_DIR)
                      << "/worlds/wall.yaml\navoidance: {mode: optical_flow}\nperception:\n"
                         "  flow: optical_flow\n  optical_flow: {max_range: 0}\n";
  const testing::CommandResult r = testing::RunCli("run " + file + " --out " + dir + "/out");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(file), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("perception.optical_flow.max_range"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("0"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace hoverguard
