#pragma once
// The full sensing chain of a mission, one update per lidar revolution: Embree lidar scan at the
// vehicle's pose -> local map (OctoMap, with the rays that returned nothing as free space) ->
// per-obstacle planes from the map's occupied voxels near the vehicle -> tracker (stable ids).
// Holds the chain's state (map, tracker, scan buffers) and its noise generator; copyable.
//
// Georeferenced worlds (1e4..1e7 m from the origin): no stage holds world coordinates as floats.
// The scene casts in its own centred frame (embree_scene.h), the scan's points are relative to
// the sensor (LidarScan::points_L), the map follows the vehicle (local_map.h). The plane
// extractor is handed the voxel centres and the vehicle position relative to a local origin o_I
// (the vehicle position rounded to a kLocalLattice grid, subtracted in double), and its planes
// come back to the world in double: c_I = c_L + <n, o_I>, contacts and support boxes + o_I. The
// tracker works in the world frame (Eigen double), so its ids survive the moves of o_I.

#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sensing/embree_scene.h"
#include "sensing/lidar.h"
#include "sensing/local_map.h"
#include "sensing/plane_extraction.h"
#include "sensing/plane_tracker.h"
#include "src/mission/mission_config.h"
#include "src/mission/perception_update.h"

namespace hoverguard {

class LidarPerception {
 public:
  // d_star is the avoidance law's threshold (the mission's one d*: avoidance.chi.d_star); the
  // planes are extracted with config.PlanesFor(d_star). The scene must outlive this object.
  LidarPerception(const EmbreeScene& scene, const PerceptionConfig& config, double d_star,
                  std::uint64_t noise_seed);
  // A copy that continues exactly as the original (a snapshot): the map (LocalMap's deep copy),
  // the tracker's state, the generator and the last scan are copied; the plane extractor is a new
  // one with the same parameters (it keeps only scratch buffers between updates); the scene is
  // shared (immutable world data).
  LidarPerception(const LidarPerception& other);
  LidarPerception& operator=(const LidarPerception&) = delete;

  // PerceptionUpdate::map_rejected counts the returns the map could not insert (none normally).
  // `edit`, when given, changes the raw scan before the map takes it (injected faults,
  // src/loop/perception.h ScanEdit).
  PerceptionUpdate Update(double t, const Eigen::Vector3d& p_IB, const Eigen::Quaterniond& q_IB,
                          const ScanEdit& edit = {});

  const LocalMap& map() const { return map_; }
  const LidarScan& last_scan() const { return scan_; }
  const LocalMapStats& last_map_stats() const { return map_stats_; }
  std::size_t map_rejected_total() const { return map_rejected_total_; }  // over every update
  // The plane extractor's frame at the last update: world axes, origin LocalOrigin(p_IB).
  const Eigen::Vector3d& local_origin_I() const { return local_origin_I_; }

  // [m] the local origin's grid: a multiple of every voxel and cell size, so re-centring keeps
  // the extractor's grids where they were in the world; local coordinates stay within
  // sqrt(3)/2 x 100 m + the crop radius (float rounding < 1e-5 m).
  static constexpr double kLocalLattice = 100.0;
  static Eigen::Vector3d LocalOrigin(const Eigen::Vector3d& p_I);

 private:
  const EmbreeScene& scene_;
  Lidar lidar_;
  LocalMap map_;
  PlaneExtractor extractor_;
  PlaneTracker tracker_;
  PlaneTrackerState tracker_state_;
  std::mt19937_64 rng_;
  LidarScan scan_;
  LocalMapStats map_stats_;
  std::size_t map_rejected_total_ = 0;
  Eigen::Vector3d local_origin_I_ = Eigen::Vector3d::Zero();
};

}  // namespace hoverguard
