#include "src/mission/scan_returns.h"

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
  r.min_elevation_rad = lidar.min_elevation_rad();
  r.max_elevation_rad = lidar.max_elevation_rad();
  return r;
}

}  // namespace hoverguard
