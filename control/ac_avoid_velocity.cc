#include "control/ac_avoid_velocity.h"

#include <algorithm>
#include <cmath>

#include "control/ac_avoid_math.h"

namespace hoverguard::ac_avoid {
namespace {

// AP_Math Vector::is_zero and operator== (per component, FLT_EPSILON).
template <typename V>
bool IsZeroVector(const V& v) {
  return (v.array().abs() < kFltEpsilon).all();
}
template <typename V>
bool Equal(const V& a, const V& b) {
  return IsZeroVector(V(a - b));
}

// AP_AHRS earth_to_body2D / body_to_earth2D: rotation by the yaw alone.
Eigen::Vector2d EarthToBody(const Eigen::Vector2d& v, double yaw) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {c * v.x() + s * v.y(), -s * v.x() + c * v.y()};
}
Eigen::Vector2d BodyToEarth(const Eigen::Vector2d& v, double yaw) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}

// calc_backup_velocity_3D: the back-away velocity for a breach of `xy_back` (horizontal) and
// `z_back` (vertical, up > 0) toward `r`.
void BackupVelocity3D(const AvoidSettings& s, Quadrants& quads, double xy_back,
                      const Eigen::Vector3d& r, double z_back, double& min_z, double& max_z) {
  if (IsPositive(xy_back)) {  // calc_backup_velocity_2D
    const Eigen::Vector2d r_xy = r.head<2>();
    if (!IsZeroVector(r_xy)) {
      const double speed = MaxSpeed(s.kP, 0.4 * s.accel_cmss, std::fabs(xy_back), s.dt);
      quads.Add(-speed * r_xy.normalized());
    }
  }
  if (!IsZero(z_back)) {
    double speed_z = MaxSpeed(s.kP_z, 0.4 * s.accel_z_cmss, std::fabs(z_back), s.dt);
    if (IsPositive(z_back)) speed_z = -speed_z;  // obstacle above: move down
    min_z = std::min(min_z, speed_z);
    max_z = std::max(max_z, speed_z);
  }
}

}  // namespace

void Quadrants::Add(const Eigen::Vector2d& v) {
  if (IsZeroVector(v)) return;
  const bool xp = IsPositive(v.x()), xn = IsNegative(v.x());
  const bool yp = IsPositive(v.y()), yn = IsNegative(v.y());
  if (xp && yp) q1 = {std::max(q1.x(), v.x()), std::max(q1.y(), v.y())};
  if (xn && yp) q2 = {std::min(q2.x(), v.x()), std::max(q2.y(), v.y())};
  if (xn && yn) q3 = {std::min(q3.x(), v.x()), std::min(q3.y(), v.y())};
  if (xp && yn) q4 = {std::max(q4.x(), v.x()), std::min(q4.y(), v.y())};
}

double LimitVelocity2D(double kP, double accel, Eigen::Vector2d& v, const Eigen::Vector2d& direction,
                       double distance, double dt) {
  const double max_speed = MaxSpeed(kP, accel, distance, dt);
  const double speed = v.dot(direction);
  if (speed > max_speed) {
    v += direction * (max_speed - speed);
    return max_speed - speed;
  }
  return 0.0;
}

double LimitVelocity3D(const AvoidSettings& s, Eigen::Vector3d& v, const Eigen::Vector3d& obstacle) {
  if (IsZeroVector(v)) return 0.0;
  const Eigen::Vector3d before = v;
  // The margin is laid along the velocity: its horizontal part is margin |v_xy| / |v|.
  const Eigen::Vector3d margin_vector = v.normalized() * s.margin_cm;
  const Eigen::Vector2d r_xy = obstacle.head<2>();
  if (!IsZeroVector(r_xy)) {
    const double distance_xy = std::max(r_xy.norm() - margin_vector.head<2>().norm(), 0.0);
    Eigen::Vector2d v_xy = v.head<2>();
    LimitVelocity2D(s.kP, s.accel_cmss, v_xy, r_xy.normalized(), distance_xy, s.dt);
    v.head<2>() = v_xy;
  }
  // Vertically only when climbing toward an obstacle above or descending toward one below.
  if (IsZero(v.z()) || IsZero(obstacle.z())) return (v - before).norm();
  if (IsPositive(v.z()) != IsPositive(obstacle.z())) return (v - before).norm();
  const double z_original = v.z();
  const double distance_z = std::max(std::fabs(obstacle.z()) - std::fabs(margin_vector.z()), 0.0);
  if (IsZero(distance_z)) {
    v.z() = 0.0;
  } else {
    v.z() = std::min(MaxSpeed(s.kP_z, s.accel_z_cmss, distance_z, s.dt), std::fabs(v.z()));
  }
  if (IsNegative(z_original)) v.z() = -v.z();
  return (v - before).norm();
}

ProximityResult AdjustVelocityProximity(const AvoidSettings& s, const ProximityBoundary& boundary,
                                        double yaw, const Eigen::Vector3d& desired_cms) {
  ProximityResult out;
  out.velocity_cms = desired_cms;
  Quadrants quads;
  double max_back_z = 0.0, min_back_z = 0.0;
  Eigen::Vector3d safe;
  safe << EarthToBody(desired_cms.head<2>(), yaw), desired_cms.z();
  const Eigen::Vector3d safe_original = safe;
  const double margin = std::max(s.margin_cm, 0.0);
  const bool desired_zero = IsZeroVector(desired_cms);

  for (int i = 0; i < kObstacles; ++i) {
    Eigen::Vector3d r;
    if (!Obstacle(boundary, i, &r)) continue;
    ++out.obstacles;
    const double distance = r.norm();
    if (IsZero(distance)) continue;
    if (IsNegative(distance - margin)) {  // inside the margin: back away beyond the dead zone
      const double breach = margin - distance;
      if (breach > std::max(0.0, s.backup_deadzone_cm)) {
        const Eigen::Vector3d margin_vector = r.normalized() * breach;
        BackupVelocity3D(s, quads, margin_vector.head<2>().norm(), r, margin_vector.z(), min_back_z,
                         max_back_z);
      }
    }
    if (desired_zero) continue;  // nothing to limit; backing up is done
    const double cut = LimitVelocity3D(s, safe, r);
    if (cut > out.largest_cut_cms) {
      out.largest_cut_cms = cut;
      out.largest_cut_obstacle = i;
    }
  }

  const Eigen::Vector2d back_xy = quads.Sum();
  const double back_z = max_back_z + min_back_z;
  if (Equal(safe, safe_original) && IsZeroVector(back_xy) && IsZero(back_z)) return out;
  out.velocity_cms << BodyToEarth(safe.head<2>(), yaw), safe.z();
  out.backup_cms << BodyToEarth(back_xy, yaw), back_z;
  return out;
}

AdjustResult AdjustVelocity(const AvoidSettings& s, const ProximityBoundary& boundary, double yaw,
                            const Eigen::Vector3d& desired_cms, const AccelLimitState& accel_state,
                            double now) {
  AdjustResult out;
  out.next = accel_state;
  const Eigen::Vector3d original = desired_cms;
  out.proximity = AdjustVelocityProximity(s, boundary, yaw, desired_cms);
  Eigen::Vector3d v = out.proximity.velocity_cms;

  // find_max_quadrant_velocity_3D over the sources (proximity only), then the caps.
  Quadrants quads;
  quads.Add(out.proximity.backup_cms.head<2>());
  const double bz = out.proximity.backup_cms.z();
  const double back_up = IsPositive(bz) ? bz : 0.0, back_down = IsNegative(bz) ? bz : 0.0;
  Eigen::Vector3d backup;
  backup << quads.Sum(), back_down + back_up;

  if (!IsZeroVector(Eigen::Vector2d(backup.head<2>())) && IsPositive(s.backup_speed_xy_cms)) {
    out.backing_up = true;
    const double n = backup.head<2>().norm();
    if (n > s.backup_speed_xy_cms) backup.head<2>() *= s.backup_speed_xy_cms / n;
    for (int k = 0; k < 2; ++k) {  // the pilot may back away faster than this
      if (IsZero(backup[k])) continue;
      v[k] = IsPositive(backup[k]) ? std::max(v[k], backup[k]) : std::min(v[k], backup[k]);
    }
  }
  if (!IsZero(backup.z()) && IsPositive(s.backup_speed_z_cms)) {
    out.backing_up = true;
    backup.z() = std::clamp(backup.z(), -s.backup_speed_z_cms, s.backup_speed_z_cms);
    if (!IsZero(backup.z())) {
      v.z() = IsPositive(backup.z()) ? std::max(v.z(), backup.z()) : std::min(v.z(), backup.z());
    }
  }

  // limit_accel.
  if (!Equal(original, v) && !IsZero(s.accel_max_cmss) && IsPositive(s.dt)) {
    if (now - out.next.last_limit_time > kAvoidAccelTimeout) out.next.prev_avoid_vel_cms = original;
    const Eigen::Vector3d accel = (v - out.next.prev_avoid_vel_cms) / s.dt;
    if (accel.norm() > s.accel_max_cmss) {
      v = accel.normalized() * s.accel_max_cmss * s.dt + out.next.prev_avoid_vel_cms;
    }
    out.next.prev_avoid_vel_cms = v;
  }
  if (!Equal(original, v)) out.next.last_limit_time = now;
  out.velocity_cms = v;
  return out;
}

}  // namespace hoverguard::ac_avoid
