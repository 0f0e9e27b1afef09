#include "sensing/sensor_mount.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace hoverguard {
namespace {

Eigen::Quaterniond YawPitchRoll(double yaw, double pitch, double roll) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()));
}

TEST(SensorMount, BodyFixedComposesTheMountWithTheBodyPose) {
  SensorMount mount;
  mount.R_BS = Eigen::AngleAxisd(-0.2, Eigen::Vector3d::UnitY()).toRotationMatrix();  // pitched up
  mount.p_BS = Eigen::Vector3d(0.2, -0.05, -0.1);
  const Eigen::Vector3d p_IB(3.0, -4.0, -10.0);
  const Eigen::Quaterniond q_IB = YawPitchRoll(0.7, 0.1, -0.3);
  const Eigen::Isometry3d T_IS = mount.SensorPose(p_IB, q_IB);
  const Eigen::Matrix3d R_IB = q_IB.toRotationMatrix();
  EXPECT_TRUE(T_IS.linear().isApprox(R_IB * mount.R_BS, 1e-12));
  EXPECT_TRUE(T_IS.translation().isApprox(p_IB + R_IB * mount.p_BS, 1e-12));
  // A point 1 m ahead of the sensor is where the body frame puts it.
  const Eigen::Vector3d ahead_I = T_IS * Eigen::Vector3d::UnitX();
  EXPECT_TRUE(ahead_I.isApprox(p_IB + R_IB * (mount.p_BS + mount.R_BS * Eigen::Vector3d::UnitX()), 1e-12));
}

TEST(SensorMount, GyroStabilisedKeepsTheHeadingAndDropsRollAndPitch) {
  SensorMount mount;
  mount.mode = MountMode::kGyroStabilised;
  mount.p_BS = Eigen::Vector3d(0.0, 0.0, -0.15);
  const Eigen::Vector3d p_IB(1.0, 2.0, -5.0);
  const double yaw = 0.9;
  const Eigen::Quaterniond q_IB = YawPitchRoll(yaw, 0.25, -0.35);
  const Eigen::Isometry3d T_IS = mount.SensorPose(p_IB, q_IB);
  // Sensor z stays along the world's down axis, sensor x is horizontal at the body's heading.
  EXPECT_TRUE(T_IS.linear().col(2).isApprox(Eigen::Vector3d::UnitZ(), 1e-12));
  EXPECT_NEAR(T_IS.linear().col(0).z(), 0.0, 1e-12);
  EXPECT_NEAR(std::atan2(T_IS.linear()(1, 0), T_IS.linear()(0, 0)), yaw, 1e-12);
  // The platform's pivot still moves with the body.
  EXPECT_TRUE(T_IS.translation().isApprox(p_IB + q_IB * mount.p_BS, 1e-12));
  // Body-fixed, the same attitude tilts the sensor.
  mount.mode = MountMode::kBodyFixed;
  EXPECT_GT(std::abs(mount.SensorPose(p_IB, q_IB).linear().col(0).z()), 0.2);
}

TEST(SensorMount, HeadingIsDefinedAtPitchNinetyDegrees) {
  EXPECT_NEAR(BodyHeading(YawPitchRoll(-2.0, 0.3, 0.4)), -2.0, 1e-12);
  // Nose straight up: body x is vertical; the heading follows body y.
  EXPECT_NEAR(BodyHeading(YawPitchRoll(0.6, M_PI / 2.0, 0.0)), 0.6, 1e-9);
  EXPECT_TRUE(LevelledRotation(YawPitchRoll(0.6, 0.2, 0.1))
                  .isApprox(Eigen::AngleAxisd(0.6, Eigen::Vector3d::UnitZ()).toRotationMatrix(), 1e-12));
}

TEST(SensorMount, ValidateNamesTheField) {
  SensorMount mount;
  EXPECT_NO_THROW(mount.Validate("lidar.mount"));
  mount.p_BS.z() = std::nan("");
  try {
    mount.Validate("lidar.mount");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "lidar.mount.p_BS[2] = nan: must be finite");
  }
  mount.p_BS.setZero();
  mount.R_BS = 1.2 * Eigen::Matrix3d::Identity();
  try {
    mount.Validate("lidar.mount");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()).rfind("lidar.mount.R_BS: must be a rotation", 0), 0u) << e.what();
  }
  mount.R_BS = -Eigen::Matrix3d::Identity();  // orthonormal but a reflection
  EXPECT_THROW(mount.Validate("lidar.mount"), std::invalid_argument);
}

}  // namespace
}  // namespace hoverguard
