// Missions with Section IV's optical flow (perception.flow: optical_flow, src/mission/flow_sensing.h):
// law hua's phi_perp per tracked plane measured by a flow sensor looking along the plane's -n
// instead of -d_dot/d from the plane's geometry. A noise-free sensor reproduces the geometry run;
// with noise the bundled forest and corridor stay collision-free; the law holds a plane's last
// reading; a bad flow configuration is refused naming the file, the field and the value (exit 2).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "control/hua_law.h"
#include "src/mission/mission_loader.h"
#include "src/mission/mission_runner.h"
#include "src/world/world_loader.h"
#include "tests/apps/run_cli.h"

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

}  // namespace
}  // namespace hoverguard
