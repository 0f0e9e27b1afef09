#pragma once
// Where a sensor sits on the vehicle, in the NED conventions of the project: body B with x
// forward, y right, z down; sensor S with the same axes for a forward-looking sensor.
//
// Body-fixed:       R_IS = R_IB R_BS,            p_IS = p_IB + R_IB p_BS.
// Gyro-stabilised:  R_IS = R_z(psi) R_BS,        p_IS = p_IB + R_IB p_BS,
//   the paper's option i) (Section III: "a rotating radar or lidar fixed on a gyro-stabilized
//   platform"): the platform keeps the body's heading psi but has zero roll and pitch in the
//   world, and R_BS is then the mounting rotation relative to that levelled frame. The platform's
//   pivot moves with the body (p_BS is rotated by R_IB).

#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace hoverguard {

enum class MountMode { kBodyFixed, kGyroStabilised };
const char* MountModeName(MountMode mode);  // "body_fixed", "gyro_stabilised"

struct SensorMount {
  Eigen::Matrix3d R_BS = Eigen::Matrix3d::Identity();  // sensor to body (or to the levelled body)
  Eigen::Vector3d p_BS = Eigen::Vector3d::Zero();      // [m] sensor origin in the body frame
  MountMode mode = MountMode::kBodyFixed;
  // Throws std::invalid_argument, e.g. "lidar.mount.R_BS: must be a rotation (|R^T R - I| = 0.2,
  // det = 1.2)" or "lidar.mount.p_BS[2] = nan: must be finite".
  void Validate(const std::string& path) const;

  // T_IS: the sensor frame in the world for the body at p_IB with attitude q_IB.
  Eigen::Isometry3d SensorPose(const Eigen::Vector3d& p_IB, const Eigen::Quaterniond& q_IB) const;
};

// The heading psi of the body: the angle from north (x) to the horizontal projection of the
// body's x axis, positive toward east (y). Where the body's x axis is vertical (pitch = +-90 deg),
// the projection of the body's y axis, minus 90 deg, is used instead.
double BodyHeading(const Eigen::Quaterniond& q_IB);
// R_z(psi): the levelled frame of a gyro-stabilised platform.
Eigen::Matrix3d LevelledRotation(const Eigen::Quaterniond& q_IB);

}  // namespace hoverguard
