#pragma once
// One telemetry row of a mission (every stack.log_interval, on control ticks): what
// telemetry.csv holds (mission_report.h), recorded by TelemetryRecorder (telemetry_recorder.h).

#include <Eigen/Core>

namespace hoverguard {

struct TelemetrySample {
  double t = 0.0;
  Eigen::Vector3d p_I = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_I = Eigen::Vector3d::Zero();
  Eigen::Vector3d rpy = Eigen::Vector3d::Zero();   // roll, pitch, yaw (ZYX) [rad]
  double thrust = 0.0;                             // [N] applied
  Eigen::Vector3d stick_I = Eigen::Vector3d::Zero();    // the pilot's raw stick x_dot_xi
  Eigen::Vector3d limited_I = Eigen::Vector3d::Zero();  // after the law's limits (hua: the
                                                        // speed clamp and envelope)
  Eigen::Vector3d xdot_r_I = Eigen::Vector3d::Zero();   // the law's reference (hua: eq. (10))
  int planes = 0;              // obstacles the law keeps (hua: planes, present or decaying)
  double sigma_sum = 0.0;      // [m/s] |the law's correction| (hua: |sum_i sigma_i n_i|)
  double sigma_max = 0.0;      // [m/s] its largest term (hua: the largest sigma_i)
  double clearance = 0.0;      // [m] ground-truth clearance of the shape (measured this tick)
};

}  // namespace hoverguard
