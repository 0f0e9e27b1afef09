#include "control/px4_collision_prevention.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "control/px4_traj_math.h"

namespace hoverguard {

double Px4StickScale(const Px4Params& params, double keep, double distance) {
  const double scale_distance = std::max(keep, params.mpc_vel_manual / params.mpc_xy_p);
  double scale = distance - keep;
  if (scale > 0.0) scale = (scale / scale_distance) * (scale / scale_distance);
  return std::min(scale, 1.0);
}

Px4CpResult Px4ModifyAccelerationSetpoint(const Px4Params& params, const Px4ObstacleMap& map,
                                          double t, double yaw,
                                          const Eigen::Vector2d& acceleration_sp,
                                          const Eigen::Vector2d& velocity_sp) {
  Px4CpResult r;
  const Px4MapView view = ViewPx4Map(map, t);
  r.data_present = view.data_present;
  const double length = acceleration_sp.norm();
  r.stick_deflected = length > 0.001;
  if (!r.data_present) return r;  // acceleration 0: no movement
  if (!r.stick_deflected) {
    r.acceleration = acceleration_sp;
    return r;
  }
  const double keep = std::max(map.min_distance, params.cp_dist);

  // 1. Guidance (_transformSetpoint, _adaptSetpointDirection).
  Eigen::Vector2d dir = acceleration_sp / length;
  r.stick_bin = Px4SetpointIndex(dir, yaw);
  r.guided_bin = Px4GuidedIndex(view, r.stick_bin, params.cp_dist, params.cp_guide_ang);
  if (r.guided_bin != r.stick_bin) dir = Px4BinDirection(r.guided_bin, yaw);

  // 2. Braking (_getVelocityCompensationAcceleration).
  const double cos_yaw = std::cos(yaw), sin_yaw = std::sin(yaw);
  double c = std::numeric_limits<double>::infinity();
  for (int i = 0; i < kPx4BinCount; ++i) {
    const double d = view.distance[i];
    if (!(d > map.min_distance) || d == Px4ObstacleMap::kEmpty) continue;
    const Eigen::Vector2d n = Px4BinDirection(i, cos_yaw, sin_yaw);
    const double vp = std::max(0.0, velocity_sp.dot(n));
    double delay_distance = vp * params.cp_delay;
    if (d < map.max_range[i]) delay_distance += vp * (t - map.timestamp[i]);
    const double stop_distance = d - keep - delay_distance;
    const double ci =
        stop_distance >= 0.0
            ? params.mpc_xy_vel_p_acc *
                  std::min(Px4MaxSpeedFromDistance(params.mpc_jerk_max, params.mpc_acc_hor,
                                                   stop_distance) -
                               vp,
                           0.0)
            : -params.mpc_xy_vel_p_acc * vp;
    if (ci < c) {
      c = ci;
      r.constraint_bin = i;
      r.constraint_dir = n;
    }
  }
  r.constraint = r.constraint_bin >= 0 ? c : 0.0;

  // 3. Stick term (_checkSetpointDirectionFeasability, _constrainAccelerationSetpoint).
  const int k = r.guided_bin;
  r.feasible = view.distance[k] != Px4ObstacleMap::kEmpty || (params.cp_go_no_data && !map.fov[k]);
  Eigen::Vector2d stick_term = Eigen::Vector2d::Zero();
  if (r.feasible) {
    const Eigen::Vector2d n_c = Px4BinDirection(view.closest_bin, cos_yaw, sin_yaw);
    if (n_c.dot(dir) > 0.0) {
      const Eigen::Vector2d normal = n_c * dir.dot(n_c);
      const Eigen::Vector2d tangential = dir - normal;
      // _getObstacleDistance: the bin the tangential part points to (0 for a zero part).
      const double d_t = tangential.norm() > 1.1920929e-7  // FLT_EPSILON
                             ? view.distance[Px4BinAtDirection(tangential, yaw)]
                             : 0.0;
      stick_term = (tangential * Px4StickScale(params, keep, d_t) +
                    normal * Px4StickScale(params, keep, view.closest_distance)) *
                   length;
    } else {
      stick_term = dir * length;
    }
  }
  // 4.
  r.acceleration = stick_term + r.constraint * r.constraint_dir;
  return r;
}

}  // namespace hoverguard
