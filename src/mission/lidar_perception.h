#pragma once
// The full sensing chain of a mission, one update per lidar revolution: Embree lidar scan at the
// vehicle's pose -> local map (OctoMap, with the rays that returned nothing as free space) ->
// per-obstacle planes from the map's occupied voxels near the vehicle -> tracker (stable ids).
// Holds the chain's state (map, tracker, scan buffers) and its noise generator.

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
  // `planes.d_star` is replaced by d_star (the avoidance law's threshold). The scene must
  // outlive this object.
  LidarPerception(const EmbreeScene& scene, const PerceptionConfig& config, double d_star,
                  std::uint64_t noise_seed);

  PerceptionUpdate Update(double t, const Eigen::Vector3d& p_IB, const Eigen::Quaterniond& q_IB);

  const LocalMap& map() const { return map_; }
  const LidarScan& last_scan() const { return scan_; }

 private:
  const EmbreeScene& scene_;
  Lidar lidar_;
  LocalMap map_;
  PlaneExtractor extractor_;
  PlaneTracker tracker_;
  PlaneTrackerState tracker_state_;
  std::mt19937_64 rng_;
  LidarScan scan_;
};

}  // namespace hoverguard
