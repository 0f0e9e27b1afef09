#include "sensing/sensor_mount.h"

#include <cmath>
#include <stdexcept>

#include "control/parameter_checks.h"

namespace hoverguard {

const char* MountModeName(MountMode mode) {
  switch (mode) {
    case MountMode::kBodyFixed: return "body_fixed";
    case MountMode::kGyroStabilised: return "gyro_stabilised";
  }
  return "unknown";
}

void SensorMount::Validate(const std::string& path) const {
  static const char* kAxis[3] = {"[0]", "[1]", "[2]"};
  for (int i = 0; i < 3; ++i) RequireFinite(path + ".p_BS" + kAxis[i], p_BS[i]);
  const double orthogonality = (R_BS.transpose() * R_BS - Eigen::Matrix3d::Identity()).norm();
  const double det = R_BS.determinant();
  if (!R_BS.allFinite() || !(orthogonality < 1e-6) || !(std::abs(det - 1.0) < 1e-6)) {
    throw std::invalid_argument(path + ".R_BS: must be a rotation (|R^T R - I| = " +
                                FormatValue(orthogonality) + ", det = " + FormatValue(det) + ")");
  }
  if (mode != MountMode::kBodyFixed && mode != MountMode::kGyroStabilised) {
    throw std::invalid_argument(path + ".mode = " + std::to_string(static_cast<int>(mode)) +
                                ": must be body_fixed or gyro_stabilised");
  }
}

double BodyHeading(const Eigen::Quaterniond& q_IB) {
  const Eigen::Matrix3d R_IB = q_IB.normalized().toRotationMatrix();
  const Eigen::Vector3d x_I = R_IB.col(0);
  if (std::hypot(x_I.x(), x_I.y()) > 1e-9) return std::atan2(x_I.y(), x_I.x());
  const Eigen::Vector3d y_I = R_IB.col(1);  // x vertical: y is horizontal, at psi + 90 deg
  return std::atan2(y_I.y(), y_I.x()) - M_PI / 2.0;
}

Eigen::Matrix3d LevelledRotation(const Eigen::Quaterniond& q_IB) {
  return Eigen::AngleAxisd(BodyHeading(q_IB), Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

Eigen::Isometry3d SensorMount::SensorPose(const Eigen::Vector3d& p_IB,
                                          const Eigen::Quaterniond& q_IB) const {
  const Eigen::Matrix3d R_IB = q_IB.normalized().toRotationMatrix();
  Eigen::Isometry3d T_IS = Eigen::Isometry3d::Identity();
  T_IS.linear() = (mode == MountMode::kGyroStabilised ? LevelledRotation(q_IB) : R_IB) * R_BS;
  T_IS.translation() = p_IB + R_IB * p_BS;
  return T_IS;
}

}  // namespace hoverguard
