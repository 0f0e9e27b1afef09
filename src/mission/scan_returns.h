#pragma once
// A scan's returns as an avoidance law reads them (control/perceived_obstacles.h, RangeReturns):
// the points of the rays with a return (HasReturn), relative to the sensor, in world axes
// (LidarScan::points_L), the sensor's position in double, its range limits and the span of its
// beams' elevations in the sensor frame (Lidar::min_elevation_rad, max_elevation_rad).

#include "control/perceived_obstacles.h"
#include "sensing/lidar.h"

namespace hoverguard {

RangeReturns ScanReturns(const LidarScan& scan, const Lidar& lidar);

}  // namespace hoverguard
