#include "control/px4_collision_prevention_velocity.h"

#include <algorithm>
#include <cmath>

#include "control/px4_traj_math.h"

namespace hoverguard {

Px4CpVelocityResult Px4ConstrainVelocitySetpoint(const Px4Params& params, const Px4ObstacleMap& map,
                                                 double t, double yaw,
                                                 const Eigen::Vector2d& velocity_sp,
                                                 const Eigen::Vector2d& velocity) {
  Px4CpVelocityResult r;
  r.data_present = t - map.newest < kPx4RangeStreamTimeout;
  if (!r.data_present) return r;  // "allow no movement"
  const double length = velocity_sp.norm();
  if (!(length > 0.001)) {
    r.velocity = velocity_sp;
    r.speed_limit = length;
    return r;
  }
  const Px4MapView view = ViewPx4Map(map, t);  // the legacy loop empties stale bins the same way
  const double keep = std::max(map.min_distance, params.cp_dist);
  Eigen::Vector2d dir = velocity_sp / length;
  r.stick_bin = Px4SetpointIndex(dir, yaw);
  r.guided_bin = Px4GuidedIndex(view, r.stick_bin, params.cp_dist, params.cp_guide_ang);
  if (r.guided_bin != r.stick_bin) dir = Px4BinDirection(r.guided_bin, yaw);

  const double cos_yaw = std::cos(yaw), sin_yaw = std::sin(yaw);
  double vel_max = length;
  int fov_bins = 0;
  for (int i = 0; i < kPx4BinCount; ++i) {
    const double d = view.distance[i];
    if (d != Px4ObstacleMap::kEmpty) ++fov_bins;
    const Eigen::Vector2d n = Px4BinDirection(i, cos_yaw, sin_yaw);
    if (d > map.min_distance && d != Px4ObstacleMap::kEmpty) {
      const double projection = n.dot(dir);
      if (!(projection > 0.0)) continue;
      const double vp = std::max(0.0, velocity.dot(n));
      double delay_distance = vp * params.cp_delay;
      if (d < map.max_range[i]) delay_distance += vp * (t - map.timestamp[i]);
      const double s = std::max(0.0, d - keep - delay_distance);
      double vel_max_bin = vel_max;
      if (projection > 0.01) {
        vel_max_bin =
            std::min(params.mpc_xy_p * s,
                     Px4MaxSpeedFromDistance(params.mpc_jerk_max, params.mpc_acc_hor, s)) /
            projection;
      }
      if (vel_max_bin >= 0.0 && vel_max_bin < vel_max) {
        vel_max = vel_max_bin;
        r.limiting_bin = i;
      }
    } else if (d == Px4ObstacleMap::kEmpty && i == r.guided_bin) {
      if (!params.cp_go_no_data || map.fov[i]) {
        vel_max = 0.0;
        r.limiting_bin = i;
      }
    }
  }
  if (fov_bins == 0) vel_max = 0.0;  // "never allow to move (even if move_no_data=1)"
  r.speed_limit = vel_max;
  r.velocity = dir * vel_max;
  return r;
}

}  // namespace hoverguard
