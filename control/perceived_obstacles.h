#pragma once
// What perception delivers to an avoidance law (control/avoidance_law.h), in the world frame:
// the planes of the obstacles near the vehicle and, for laws that read ranges directly (PX4's
// distance bins, ArduPilot's boundary), the returns of the scan they came from. Eigen and the
// standard library only: this is what a vehicle's own perception would hand its flight code.

#include <vector>

#include <Eigen/Core>

#include "control/plane.h"

namespace hoverguard {

// One scan's returns. Georeferenced worlds (1e4..1e7 m from the origin) keep their precision:
// the points are floats relative to the sensor, the sensor's position is a double.
struct RangeReturns {
  bool valid = false;  // false: this update carries no returns (the law did not ask for them)
  Eigen::Vector3d origin_I = Eigen::Vector3d::Zero();  // [m] the sensor's position (NED)
  std::vector<Eigen::Vector3f> points_L;  // [m] world axes, from origin_I; rays with a return only
  double min_range = 0.0;  // [m] the sensor's limits: a ray with no return saw nothing
  double max_range = 0.0;  //     between min_range and max_range
  double min_elevation_rad = 0.0, max_elevation_rad = 0.0;  // the beams' span (above the horizon > 0)
};

struct PerceivedObstacles {
  double time = 0.0;          // [s] when the sensors took it
  std::vector<Plane> planes;  // unique ids
  RangeReturns returns;       // valid only when the law's needs() asked for returns
};

}  // namespace hoverguard
