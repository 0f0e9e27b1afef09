#pragma once
// The vehicle's local occupancy map: an OctoMap octree that keeps only occupied voxels near
// the vehicle, so that obstacles which left the field of view are remembered (a tilted or
// single-direction sensor still knows the wall beside it).
//
// Why not OctoMap's insertPointCloud: clearing every ray through the free voxels costs
// 35-160 ms per 16x1800 scan at 0.1 m on this machine. This map instead
//   1. builds a range image of the scan (azimuth x elevation bins of the sensor frame, the
//      minimum range per bin, misses and far returns included as evidence of free space);
//   2. carves: each occupied voxel within max_range that projects into the image is given a
//      miss when every non-empty bin of its 3x3 neighbourhood, and its own bin, measured a range
//      beyond the voxel by carve_margin: a ray passed through it. A voxel on a visible surface
//      is bracketed by nearer returns and is never carved; one behind an occluder or outside
//      the field of view is untouched. Voxels whose occupancy drops below OctoMap's threshold
//      are dropped at the next window rebuild, so the tree holds almost no free space;
//   3. inserts the returns within max_range as hits, one update per distinct voxel;
//   4. rebuilds the tree from the occupied voxels within window_radius of the vehicle whenever
//      it has moved a quarter of (window_radius - max_range) (memory bound).
//
// Frames and precision (georeferenced worlds sit 1e4..1e7 m from the origin; OctoMap's keys
// cover only +-32768 voxels, +-3276.8 m at 0.1 m, and its coordinates are floats). The octree
// lives in a map frame M with the world's axes whose origin map_origin_I() follows the vehicle:
// a whole number of voxels, map_origin_index() x resolution per axis (world voxel j spans
// [j, j + 1) x resolution), re-centred on the voxel nearest the sensor at every window rebuild
// (and before the scan when the sensor is more than window_radius from it), the kept voxels'
// keys shifted by whole voxels, so re-centring moves no voxel boundary. Returns arrive relative
// to the sensor (LidarScan::points_L) and are moved into M in double; voxel centres are computed
// from their keys in double. So the map is the same at any offset (tests: 1e4, 1e6, 1e7 m, and
// 3.3 km from a world's centre), M-frame coordinates stay within 2 window_radius of M's origin
// (Validate: inside the key range), and nothing is ever a world-frame float. Returns that cannot
// be inserted (a non-finite coordinate; outside the key range, which Validate makes impossible
// for finite returns within max_range) are counted in LocalMapStats, never dropped silently.

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sensing/lidar.h"

namespace hoverguard {

struct LocalMapParams {
  double resolution = 0.1;        // [m] > 0, voxel edge
  double max_range = 15.0;        // [m] > 0: returns beyond are not inserted (d* plus a margin)
  double window_radius = 25.0;    // [m] >= max_range: voxels farther from the vehicle are dropped
  double carve_margin = 0.3;      // [m] >= 0: how far beyond a voxel a ray must end to clear it
  double azimuth_bin_deg = 0.4;   // [deg] > 0, range-image bin (the default suits 1800 columns)
  double elevation_bin_deg = 2.0; // [deg] > 0 (the default suits a 16-beam +-15 deg lidar)
  // Also: 2 window_radius <= 32767 resolution (the octree's key range around the map origin).
  void Validate(const std::string& path = "local_map") const;
};

struct LocalMapStats {
  std::size_t occupied_voxels = 0;  // leaves in the tree (voxels freed by carving included until
                                    // the next window rebuild drops them)
  std::size_t inserted = 0;         // distinct voxels hit by the last scan
  std::size_t carved = 0;           // voxels given a miss by the last scan
  std::size_t deleted = 0;          // voxels freed by carving or dropped from the window
  std::size_t memory_bytes = 0;     // octree's own estimate
  std::size_t rejected_non_finite = 0;   // returns of the last scan with a NaN or infinite
                                         // coordinate: not inserted
  std::size_t rejected_out_of_keys = 0;  // returns of the last scan outside the octree's key
                                         // range: not inserted (none for finite returns)
  std::size_t rejected() const { return rejected_non_finite + rejected_out_of_keys; }
};

class LocalMap {
 public:
  explicit LocalMap(const LocalMapParams& params);  // validates
  ~LocalMap();
  LocalMap(LocalMap&&) noexcept;
  LocalMap& operator=(LocalMap&&) noexcept;
  // A deep copy (OctoMap's OcTree copy constructor, and the range image, caches and window
  // state): it continues exactly as the original would (a snapshot of a lidar run).
  LocalMap(const LocalMap& other);
  LocalMap& operator=(const LocalMap&) = delete;

  // One scan: the sensor pose T_IS (sensor to world), its returns relative to the sensor position
  // with the world's axes (p_I = T_IS.translation() + points_L[k], as LidarScan::points_L), and
  // optionally the unit directions (sensor frame) of rays that returned nothing within
  // `miss_range` (free space up to there). Returns statistics of the update. Throws
  // std::invalid_argument when T_IS is not finite.
  LocalMapStats InsertScan(const Eigen::Isometry3d& T_IS, const std::vector<Eigen::Vector3f>& points_L,
                           const std::vector<Eigen::Vector3f>& miss_directions_S = {},
                           double miss_range = 0.0);
  // The same update from a lidar scan in its own per-ray layout, `directions_S` being the lidar's
  // (Lidar::directions_S(), scan.size() of them): rays with a return (HasReturn) are hits at
  // scan.points_L[i] (from scan.T_IS); kMiss rays are free space up to `miss_range`; the other
  // statuses are no evidence. The same map as the overload above given the returns' points_L and
  // the kMiss directions, but cheaper: a ray's range-image bin depends on its sensor-frame
  // direction only, so the bins are computed once and cached until the directions change
  // (compared byte for byte every scan); a return within float rounding of its bin's edge is binned
  // from its point, as the overload above does. Throws std::invalid_argument when
  // directions_S.size() != scan.size().
  LocalMapStats InsertScan(const LidarScan& scan, const std::vector<Eigen::Vector3f>& directions_S,
                           double miss_range);

  // Centres of occupied voxels within `radius` of `center_I`, minus `relative_to_I` (in double:
  // pass a local origin to get local coordinates, e.g. for the plane extractor).
  std::vector<Eigen::Vector3d> OccupiedVoxels(
      const Eigen::Vector3d& center_I, double radius,
      const Eigen::Vector3d& relative_to_I = Eigen::Vector3d::Zero()) const;
  bool IsOccupied(const Eigen::Vector3d& p_I) const;
  // The map frame M (see the top): its origin in the world, a whole number of voxels per axis.
  Eigen::Vector3d map_origin_I() const;
  Eigen::Matrix<long long, 3, 1> map_origin_index() const;

  // occupied_voxels and memory_bytes, recounted over the whole tree (InsertScan's returned
  // figures, kept up to date incrementally, are the same).
  LocalMapStats Stats() const;
  // Writes the map as an OctoMap binary tree (.bt) for octovis, in the map frame M (a .bt has no
  // origin: world = map_origin_I() + its coordinates). Throws std::runtime_error naming the path
  // when it cannot be written.
  void WriteBinary(const std::string& path) const;

  const LocalMapParams& params() const { return params_; }

 private:
  struct Impl;
  LocalMapParams params_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hoverguard
