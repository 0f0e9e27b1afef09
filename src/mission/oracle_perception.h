#pragma once
// Planes from the ground truth instead of the sensors, so a failure can be blamed on perception
// or on control: for every obstacle whose surface is within `range` of the vehicle's centre, the
// tangent plane at its true closest point q, n = the outward normal there (p - q)/|p - q|,
// c = <q, n>, so d = <p, n> - c is the true distance. Ids are the obstacle's index + 1, stable by
// construction. One plane per obstacle: a single mesh holding several walls (a room) gives only
// its nearest wall's plane.

#include "src/mission/perception_update.h"
#include "src/validation/ground_truth.h"

namespace hoverguard {

class OraclePerception {
 public:
  OraclePerception(const GroundTruth& truth, double range);  // range [m] > 0
  PerceptionUpdate Update(double t, const Eigen::Vector3d& p_I) const;

 private:
  const GroundTruth& truth_;
  double range_;
};

}  // namespace hoverguard
