#include "src/paper/wall_simulation.h"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

namespace hoverguard {
namespace {

// A wall 1000 m away: the closed loop is the bare velocity controller of Proposition 1.
WallScenario FreeFlight(double duration) {
  WallScenario scenario;
  scenario.label = "free flight";
  scenario.p0_I = Eigen::Vector3d(-1000.0, 0.0, 0.0);
  scenario.duration = duration;
  return scenario;
}

TEST(WallSimulation, HoverIsAnEquilibrium) {
  const WallSimulationResult result =
      RunWallSimulation(FreeFlight(20.0), PaperFlightStack(), [](double) {
        return Eigen::Vector3d::Zero();
      });
  ASSERT_TRUE(result.finite);
  const TraceSample& last = result.trace.back();
  EXPECT_NEAR(last.t, 20.0, 1e-9);
  EXPECT_LT((last.p_I - Eigen::Vector3d(-1000, 0, 0)).norm(), 1e-9);
  EXPECT_LT(last.xdot_I.norm(), 1e-9);
  EXPECT_LT(last.euler_rpy.norm(), 1e-9);
  EXPECT_NEAR(last.thrust, 2.5 * 9.81, 1e-9);
}

// Proposition 1: a velocity step is tracked with zero steady error.
void ExpectStepTracked(const FlightStackConfig& stack, const Eigen::Vector3d& target) {
  const WallSimulationResult result =
      RunWallSimulation(FreeFlight(40.0), stack, [&](double) { return target; });
  ASSERT_TRUE(result.finite);
  const TraceSample& last = result.trace.back();
  EXPECT_LT((last.xdot_I - target).norm(), 1e-4) << last.xdot_I.transpose();
}

TEST(WallSimulation, VelocityStepIsTrackedWithZeroSteadyError) {
  ExpectStepTracked(PaperFlightStack(), Eigen::Vector3d(3.0, -1.0, -0.5));
}

TEST(WallSimulation, ObserverAbsorbsConstantWind) {
  FlightStackConfig stack = PaperFlightStack();
  stack.wind_I = Eigen::Vector3d(4.0, -3.0, 0.0);  // 5 m/s: drag of 1.2 N against a 2 m/s stick
  ExpectStepTracked(stack, Eigen::Vector3d(2.0, 0.0, 0.0));
  // At hover in the same wind the vehicle holds position to the millimetre after the transient.
  const WallSimulationResult hover =
      RunWallSimulation(FreeFlight(40.0), stack, [](double) { return Eigen::Vector3d::Zero(); });
  EXPECT_LT(hover.trace.back().xdot_I.norm(), 1e-4);
  EXPECT_GT(std::abs(hover.trace.back().euler_rpy.x()) + std::abs(hover.trace.back().euler_rpy.y()),
            0.01);  // leaning into the wind
}

TEST(WallSimulation, TrueForceModeTracksToo) {
  FlightStackConfig stack = PaperFlightStack();
  stack.use_true_external_force = true;
  stack.wind_I = Eigen::Vector3d(0.0, 3.0, 0.0);
  ExpectStepTracked(stack, Eigen::Vector3d(-2.0, 1.0, 0.0));
}

TEST(WallSimulation, SlowerControllerRateStillTracks) {
  FlightStackConfig stack = PaperFlightStack();
  stack.control_decimation = 4;  // 250 Hz outer loop, 1 kHz dynamics and inner loop
  ExpectStepTracked(stack, Eigen::Vector3d(1.0, 1.0, 0.0));
}

TEST(WallSimulation, ActuatorLimitsBoundThrustAndRates) {
  FlightStackConfig stack = PaperFlightStack();
  stack.vehicle.limits.enabled = true;
  const WallSimulationResult result = RunWallSimulation(
      FreeFlight(10.0), stack, [](double) { return Eigen::Vector3d(0.0, 0.0, -15.0); });  // climb hard
  ASSERT_TRUE(result.finite);
  EXPECT_GT(result.thrust_saturated_steps, 0);
  for (const TraceSample& s : result.trace) {
    EXPECT_LE(s.thrust, stack.vehicle.limits.thrust_max + 1e-12);
    EXPECT_GE(s.thrust, stack.vehicle.limits.thrust_min - 1e-12);
  }
}

TEST(WallSimulation, RecordsFirstDetectionAndClosestApproach) {
  WallScenario scenario;  // Section V start, wall detected below 10 m
  scenario.duration = 5.0;
  const WallSimulationResult result = RunWallSimulation(
      scenario, PaperFlightStack(), [](double) { return Eigen::Vector3d(5.0, 0.0, 0.0); });
  EXPECT_GT(result.first_detection_time, 0.0);
  EXPECT_NEAR(result.first_detection_d, 10.0, 0.01);
  EXPECT_LT(result.min_d, 9.0);
  // The sigma-d loop is critically damped (s^2 + 8 s + 16); the vehicle lag adds < 1% overshoot.
  EXPECT_GT(result.min_d, 7.5 * 0.99);
}

TEST(WallSimulation, RefusesBadScenarioAndStackNamingTheField) {
  WallScenario scenario = FreeFlight(1.0);
  scenario.p0_I = Eigen::Vector3d(1.0, 0.0, 0.0);  // behind the wall: d(0) = -1
  try {
    RunWallSimulation(scenario, PaperFlightStack(), [](double) { return Eigen::Vector3d::Zero(); });
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("scenario.p0"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("-1"), std::string::npos) << e.what();
  }
  FlightStackConfig stack = PaperFlightStack();
  stack.dt = 0.0;
  try {
    RunWallSimulation(FreeFlight(1.0), stack, [](double) { return Eigen::Vector3d::Zero(); });
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "stack.dt = 0: must be finite and > 0");
  }
  stack = PaperFlightStack();
  stack.controller.k1 = -0.306;
  EXPECT_THROW(
      RunWallSimulation(FreeFlight(1.0), stack, [](double) { return Eigen::Vector3d::Zero(); }),
      std::invalid_argument);
  scenario = FreeFlight(1.0);
  scenario.chi.d_star = std::nan("");
  try {
    RunWallSimulation(scenario, PaperFlightStack(), [](double) { return Eigen::Vector3d::Zero(); });
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "scenario.chi.d_star = nan: must be finite and > 0");
  }
}

}  // namespace
}  // namespace hoverguard
