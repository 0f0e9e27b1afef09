#pragma once
// What one perception update hands to the controller: the planes of the obstacles near the
// vehicle (control/plane.h, world frame, stable ids) and, per plane, the estimated closest
// surface point (for scoring the planes against the ground truth).

#include <vector>

#include <Eigen/Core>

#include "control/plane.h"

namespace hoverguard {

struct PerceptionUpdate {
  double time = 0.0;                        // [s] when the sensors took it
  std::vector<Plane> planes;                // unique ids
  std::vector<Eigen::Vector3d> contacts_I;  // one per plane
  double lidar_ms = 0.0, map_ms = 0.0, planes_ms = 0.0;  // wall time per stage (lidar mode)
  std::size_t returns = 0;                  // lidar returns inserted (lidar mode)
  std::size_t map_rejected = 0;             // returns the local map could not insert (lidar
                                            // mode; non-finite or out of its key range)
};

}  // namespace hoverguard
