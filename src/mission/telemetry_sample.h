#pragma once
// One telemetry row of a mission (every stack.log_interval, on control ticks): what
// telemetry.csv holds (mission_report.h), recorded by TelemetryRecorder (telemetry_recorder.h).
// kTelemetryColumns is the one definition of telemetry.csv's header: every reader looks its
// columns up by these names (TelemetryColumn).

#include <cstddef>
#include <iterator>
#include <string>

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
  int nearest_id = -1;         // the object `clearance` is measured to (-1: none within reach)
  // [m] the bounding sphere's clearance to the ground (ground and heightfield sheets) and to the
  // nearest other object, apart (NaN: none within validation.clearance_radius), from the same
  // query as `clearance` (src/loop/run_judge.h, LogClearance)
  double ground_clearance = 0.0;
  double obstacle_clearance = 0.0;
  int obstacle_id = -1;        // the object `obstacle_clearance` is measured to
};

// telemetry.csv's columns, in order. Units in the names (_s, _m, _mps, _rad, _n); axes NED
// (north, east, down); names are the world file's (WorldObject::name), "" for id -1.
inline constexpr const char* kTelemetryColumns[] = {
    "t_s",
    "north_m", "east_m", "down_m",                                  // p_I
    "v_north_mps", "v_east_mps", "v_down_mps",                      // x_dot
    "roll_rad", "pitch_rad", "yaw_rad",                             // ZYX
    "thrust_n",                                                     // applied
    "stick_north_mps", "stick_east_mps", "stick_down_mps",          // the raw stick x_dot_xi
    "limited_north_mps", "limited_east_mps", "limited_down_mps",    // after the law's limits
    "xdot_r_north_mps", "xdot_r_east_mps", "xdot_r_down_mps",       // the law's reference
    "planes_count",
    "sigma_sum_mps", "sigma_max_mps",
    "clearance_m", "nearest_id", "nearest_name",
    "ground_clearance_m",
    "obstacle_clearance_m", "obstacle_id", "obstacle_name"};
inline constexpr std::size_t kTelemetryColumnCount = std::size(kTelemetryColumns);

// The index of column `name` in kTelemetryColumns; throws std::invalid_argument naming it when
// telemetry.csv has no such column.
std::size_t TelemetryColumn(const std::string& name);

}  // namespace hoverguard
