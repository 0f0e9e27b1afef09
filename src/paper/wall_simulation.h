#pragma once
// The closed loop of Section V against one plane: pilot stick -> reference filter -> sigma
// filter (eq. (10)) -> force observer -> controller (8) -> actuator limits -> inner loop ->
// rigid-body dynamics (1)-(4), RK4 at a fixed step. Telemetry is exact (the paper's
// measurements); the sensors see the plane only while d < detection_range.
// Wired over the closed loop (src/loop/closed_loop.h): the single-wall law (control/wall_law.h),
// the fixed wall (wall_sensing.h, given once at t = 0), the wall's judge (wall_judge.h: min d,
// finiteness) and the trace (trace_recorder.h).

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "control/chi_function.h"
#include "control/plane.h"
#include "control/sigma_filter.h"
#include "src/loop/stick_source.h"
#include "src/vehicle/flight_stack_config.h"

namespace hoverguard {

struct WallScenario {
  std::string label;
  Plane wall{0, -Eigen::Vector3d::UnitX(), 0.0};  // n0 = -e1 through the origin
  Eigen::Vector3d p0_I = Eigen::Vector3d(-11.0, 0.0, 0.0);  // x(0), at rest, R(0) = I
  double duration = 100.0;         // [s] > 0
  double detection_range = 10.0;   // [m] > 0: the plane is sensed while d < this
  SigmaFilterParams sigma;
  PiecewiseChi::Params chi;
  bool measure_d_dot = true;   // H.1: d_dot known (false: Simulation 2)
  bool measure_d_ddot = true;  // d_ddot known (static mode only)
  void Validate(const std::string& path = "scenario") const;
};

// One recorded instant.
struct TraceSample {
  double t = 0;
  double d = 0, sigma = 0, sigma_dot = 0, sigma_ddot = 0;
  double eta = 0;          // eq. (9) from the raw stick
  bool detected = false;
  Eigen::Vector3d stick_I = Eigen::Vector3d::Zero();    // raw stick x_dot_xi before the filter
  Eigen::Vector3d xdot_xi_I = Eigen::Vector3d::Zero();  // filtered stick
  Eigen::Vector3d xdot_r_I = Eigen::Vector3d::Zero();   // modified reference, eq. (10)
  Eigen::Vector3d p_I = Eigen::Vector3d::Zero();
  Eigen::Vector3d xdot_I = Eigen::Vector3d::Zero();
  Eigen::Vector3d euler_rpy = Eigen::Vector3d::Zero();  // roll, pitch, yaw (ZYX) [rad]
  Eigen::Vector3d w_B = Eigen::Vector3d::Zero();
  Eigen::Vector3d F_hat_I = Eigen::Vector3d::Zero();    // F_e given to the controller
  double thrust = 0, gamma_norm = 0;
};

struct WallSimulationResult {
  std::vector<TraceSample> trace;
  double min_d = 0, min_d_time = 0;  // over the whole run
  double first_detection_d = 0;      // d when the plane was first sensed (Lemma 2's d(0))
  double first_detection_time = -1;  // [s], -1 if never
  bool finite = true;                // every state stayed finite
  long steps = 0;
  long gamma_guard_steps = 0, attitude_guard_steps = 0;  // control ticks with a guard active
  long thrust_saturated_steps = 0, rate_saturated_steps = 0;
};

using StickProfile = StickFunction;  // src/loop/stick_source.h

WallSimulationResult RunWallSimulation(const WallScenario& scenario,
                                       const FlightStackConfig& stack, const StickProfile& stick);

}  // namespace hoverguard
