#include "src/mission/scan_returns.h"

#include <algorithm>
#include <cmath>

namespace hoverguard {

RangeReturns ScanReturns(const LidarScan& scan, const Lidar& lidar) {
  RangeReturns r;
  r.valid = true;
  r.origin_I = scan.T_IS.translation();
  r.points_L.reserve(scan.return_count);
  for (std::size_t i = 0; i < scan.size(); ++i) {
    if (HasReturn(scan.status[i])) r.points_L.push_back(scan.points_L[i]);
  }
  r.min_range = lidar.config().min_range;
  r.max_range = lidar.config().max_range;
  r.min_elevation_rad = M_PI / 2.0;
  r.max_elevation_rad = -M_PI / 2.0;
  for (const Eigen::Vector3f& d : lidar.directions_S()) {
    const double elevation = std::asin(std::clamp(-static_cast<double>(d.z()), -1.0, 1.0));
    r.min_elevation_rad = std::min(r.min_elevation_rad, elevation);
    r.max_elevation_rad = std::max(r.max_elevation_rad, elevation);
  }
  return r;
}

}  // namespace hoverguard
