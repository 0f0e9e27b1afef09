#pragma once
// PX4 Collision Prevention as in PX4-Autopilot main (src/lib/collision_prevention/
// CollisionPrevention.cpp, modifySetpoint; the acceleration-based version since PR #23507): it
// takes StickAccelerationXY's stick acceleration a and velocity setpoint v and returns the
// constrained acceleration, horizontally:
//   - no data (_updateObstacleData): a = 0;
//   - stick released (|a| <= 0.001 m/s^2): a unchanged (PX4 acts only on a deflected stick);
//   - else, with keep = max(sensor min range, CP_DIST):
//     1. guidance (_transformSetpoint, _adaptSetpointDirection): the stick's bin
//        k = floor(angle/5), turned toward the best bin within CP_GUIDE_ANG (magnitude kept);
//     2. braking (_getVelocityCompensationAcceleration): for every bin with data beyond the min
//        range (free bins at max range included): vp = max(0, v.n_b),
//        s = d - keep - vp (CP_DELAY + age) (age only below max range),
//        c_b = P min(Vmax(s) - vp, 0) for s >= 0, else -P vp (P = MPC_XY_VEL_P_ACC,
//        Vmax = TrajMath with MPC_JERK_MAX, MPC_ACC_HOR); the most negative c with its n;
//     3. stick term (_constrainAccelerationSetpoint, _getScale), only when the guided stick's bin
//        has data or CP_GO_NO_DATA allows a never-seen bin (_checkSetpointDirectionFeasability):
//        toward the closest bin n_c (dir.n_c > 0) the n_c part is scaled by S(closest distance)
//        and the tangential part by S(distance in the bin the tangential part points to);
//        S(d) = min(((d - keep) / D)^2, 1) for d > keep, else d - keep (negative: pushes back),
//        D = max(keep, MPC_VEL_MANUAL / MPC_XY_P);
//     4. a = stick term + c n.
// Where PX4 would form INFINITY * 0 (no bin beyond the min range while data is present) c is 0.

#include <Eigen/Core>

#include "control/px4_obstacle_map.h"
#include "control/px4_params.h"

namespace hoverguard {

struct Px4CpResult {
  Eigen::Vector2d acceleration = Eigen::Vector2d::Zero();  // [m/s^2] the constrained setpoint
  bool data_present = false;
  bool stick_deflected = false;
  bool feasible = false;    // the stick term was kept
  int stick_bin = -1;       // k, the stick's own bin
  int guided_bin = -1;      // after guidance
  double constraint = 0.0;  // [m/s^2] c (<= 0)
  int constraint_bin = -1;  // its bin, -1 when none
  Eigen::Vector2d constraint_dir = Eigen::Vector2d::Zero();
};

// S(d) (_getScale).
double Px4StickScale(const Px4Params& params, double keep, double distance);

Px4CpResult Px4ModifyAccelerationSetpoint(const Px4Params& params, const Px4ObstacleMap& map,
                                          double t, double yaw,
                                          const Eigen::Vector2d& acceleration_sp,
                                          const Eigen::Vector2d& velocity_sp);

}  // namespace hoverguard
