#pragma once
// ArduPilot Copter's simple avoidance of proximity obstacles (AC_Avoidance/AC_Avoid.cpp), in the
// source's units and frames: velocities NEU in cm/s (z up), obstacles in the level body frame of
// control/ac_avoid_boundary.h in cm, accelerations in cm/s^2. Slide behaviour (AVOID_BEHAVE = 0,
// Copter's default) only.
//
// AdjustVelocity follows AC_Avoid::adjust_velocity with proximity as the only source (no fence, no
// beacons, no upward rangefinder):
//   adjust_velocity_proximity: the desired velocity rotated into the body frame by the yaw; for each
//     of the 40 obstacles r, one after another (the result depends on the order):
//       back-away: if |r| < margin - AVOID_BACKUP_DZ, calc_backup_velocity_3D with the breach
//         (margin - |r|) along r: horizontal speed get_max_speed(kP, 0.4 A, breach |r_xy|/|r|) along
//         -r_xy, vertical speed get_max_speed(kP_z, 0.4 A_z, |breach r_z/|r||) against r_z, kept as
//         per-quadrant maxima (find_max_quadrant_velocity) and the largest up and down speeds;
//       slide (limit_velocity_3D): d = max(|r_xy| - margin |v_xy|/|v|, 0), n = r_xy/|r_xy|, and the
//         component v.n is cut to get_max_speed(kP, A, d); then, if v_z and r_z have the same sign,
//         |v_z| <= get_max_speed(kP_z, A_z, max(|r_z| - margin |v_z|/|v|, 0));
//     both rotated back to the earth frame;
//   the back-away velocity = the quadrant maxima summed, horizontal norm <= AVOID_BACKUP_SPD,
//     vertical within +-AVOID_BACKZ_SPD; per axis v = max(v, b) if b > 0, min(v, b) if b < 0
//     (the pilot may back away faster);
//   limit_accel: while avoidance changes the velocity its output moves at most AVOID_ACCEL_MAX dt
//     from the previous output per call; the previous output restarts from the input when the last
//     change is more than 200 ms old (AC_AVOID_ACCEL_TIMEOUT_MS).

#include <limits>

#include <Eigen/Core>

#include "control/ac_avoid_boundary.h"

namespace hoverguard::ac_avoid {

struct AvoidSettings {            // all in the source's units
  double kP = 1.0;                // [1/s] horizontal position P gain (PSC_NE_POS_P)
  double accel_cmss = 100.0;      // [cm/s^2] horizontal accel, already min(.., AC_AVOID_ACCEL_CMSS_MAX)
  double kP_z = 1.0;              // [1/s] vertical position P gain (PSC_D_POS_P)
  double accel_z_cmss = 250.0;    // [cm/s^2] vertical accel (not capped, as the source)
  double margin_cm = 200.0;       // AVOID_MARGIN
  double backup_deadzone_cm = 10.0;       // AVOID_BACKUP_DZ
  double backup_speed_xy_cms = 75.0;      // AVOID_BACKUP_SPD (0: no horizontal back-away)
  double backup_speed_z_cms = 75.0;       // AVOID_BACKZ_SPD (0: no vertical back-away)
  double accel_max_cmss = 300.0;          // AVOID_ACCEL_MAX (0: no output rate limit)
  double dt = 2e-3;                       // [s] the call interval
};

constexpr double kAvoidAccelTimeout = 0.2;  // [s] AC_AVOID_ACCEL_TIMEOUT_MS

// The per-quadrant maxima of back-away velocities (find_max_quadrant_velocity): quadrant 1 x > 0,
// y > 0; 2 x < 0, y > 0; 3 x < 0, y < 0; 4 x > 0, y < 0. A velocity with a component within
// FLT_EPSILON of zero falls in no quadrant and is dropped, as in the source.
struct Quadrants {
  Eigen::Vector2d q1 = Eigen::Vector2d::Zero(), q2 = Eigen::Vector2d::Zero(),
                  q3 = Eigen::Vector2d::Zero(), q4 = Eigen::Vector2d::Zero();
  void Add(const Eigen::Vector2d& v);
  Eigen::Vector2d Sum() const { return q1 + q2 + q3 + q4; }
};

// limit_velocity_2D: cuts the component of v along the unit `direction` to
// get_max_speed(kP, A, distance). Returns the cut (max speed - component), 0 when none.
double LimitVelocity2D(double kP, double accel, Eigen::Vector2d& v, const Eigen::Vector2d& direction,
                       double distance, double dt);

// limit_velocity_3D (the NEU version): one obstacle vector's slide and vertical limit. Returns the
// magnitude of the change it made.
double LimitVelocity3D(const AvoidSettings& s, Eigen::Vector3d& v, const Eigen::Vector3d& obstacle);

struct ProximityResult {
  Eigen::Vector3d velocity_cms = Eigen::Vector3d::Zero();  // earth NEU, after the slides
  Eigen::Vector3d backup_cms = Eigen::Vector3d::Zero();    // earth NEU, quadrant sums (uncapped)
  int obstacles = 0;             // valid obstacles of the boundary
  double largest_cut_cms = 0.0;  // the largest change a single obstacle made
  int largest_cut_obstacle = -1; // its index (layer 8 + sector), -1 when none
};

// adjust_velocity_proximity at vehicle yaw `yaw` [rad].
ProximityResult AdjustVelocityProximity(const AvoidSettings& s, const ProximityBoundary& boundary,
                                        double yaw, const Eigen::Vector3d& desired_cms);

// What limit_accel remembers between calls.
struct AccelLimitState {
  Eigen::Vector3d prev_avoid_vel_cms = Eigen::Vector3d::Zero();  // _prev_avoid_vel
  double last_limit_time = -std::numeric_limits<double>::infinity();  // [s] _last_limit_time
};

struct AdjustResult {
  Eigen::Vector3d velocity_cms = Eigen::Vector3d::Zero();  // earth NEU, what avoidance outputs
  bool backing_up = false;
  ProximityResult proximity;
  AccelLimitState next;  // the limit_accel state after this call
};

// adjust_velocity at time `now` [s].
AdjustResult AdjustVelocity(const AvoidSettings& s, const ProximityBoundary& boundary, double yaw,
                            const Eigen::Vector3d& desired_cms, const AccelLimitState& accel_state,
                            double now);

}  // namespace hoverguard::ac_avoid
