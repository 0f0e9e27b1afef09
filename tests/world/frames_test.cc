#include "src/world/frames.h"

#include <cmath>

#include <gtest/gtest.h>

namespace hoverguard {
namespace {

const Eigen::Vector3d kNorth = Eigen::Vector3d::UnitX(), kEast = Eigen::Vector3d::UnitY(),
                      kDown = Eigen::Vector3d::UnitZ();

TEST(MeshFrame, EachConventionMapsItsAxesToTheDocumentedNedAxes) {
  const Eigen::Vector3d x(1, 0, 0), y(0, 1, 0), z(0, 0, 1);
  EXPECT_EQ(R_IF(MeshFrame::kNed), Eigen::Matrix3d::Identity());
  // enu: east, north, up
  EXPECT_EQ(R_IF(MeshFrame::kEnu) * x, kEast);
  EXPECT_EQ(R_IF(MeshFrame::kEnu) * y, kNorth);
  EXPECT_EQ(R_IF(MeshFrame::kEnu) * z, -kDown);
  // flu: forward = north, left = west, up
  EXPECT_EQ(R_IF(MeshFrame::kFlu) * x, kNorth);
  EXPECT_EQ(R_IF(MeshFrame::kFlu) * y, -kEast);
  EXPECT_EQ(R_IF(MeshFrame::kFlu) * z, -kDown);
  // y_up: right = east, up, toward the viewer = south
  EXPECT_EQ(R_IF(MeshFrame::kYUp) * x, kEast);
  EXPECT_EQ(R_IF(MeshFrame::kYUp) * y, -kDown);
  EXPECT_EQ(R_IF(MeshFrame::kYUp) * z, -kNorth);
}

TEST(MeshFrame, ConversionsAreProperRotationsSoWindingIsKept) {
  for (MeshFrame frame : {MeshFrame::kNed, MeshFrame::kEnu, MeshFrame::kFlu, MeshFrame::kYUp}) {
    const Eigen::Matrix3d R = R_IF(frame);
    EXPECT_TRUE((R.transpose() * R).isIdentity(0)) << MeshFrameName(frame);
    EXPECT_EQ(R.determinant(), 1.0) << MeshFrameName(frame);
  }
}

TEST(MeshFrame, NamesRoundTripAndUnknownNamesAreRefused) {
  for (MeshFrame frame : {MeshFrame::kNed, MeshFrame::kEnu, MeshFrame::kFlu, MeshFrame::kYUp}) {
    EXPECT_EQ(ParseMeshFrame(MeshFrameName(frame)), frame);
  }
  EXPECT_EQ(ParseMeshFrame("z_up"), std::nullopt);
  EXPECT_EQ(ParseMeshFrame("NED"), std::nullopt);
  EXPECT_STREQ(MeshFrameName(MeshFrame::kYUp), "y_up");
}

TEST(RollPitchYaw, AnglesTurnTheAxesTheAerospaceWay) {
  const double q = M_PI / 2;
  // yaw +90: nose from north to east
  EXPECT_TRUE((RotationFromRollPitchYaw({0, 0, q}) * kNorth).isApprox(kEast));
  // pitch +90: nose up, i.e. toward -z in NED
  EXPECT_TRUE((RotationFromRollPitchYaw({0, q, 0}) * kNorth).isApprox(-kDown));
  // roll +90: right wing (east) down
  EXPECT_TRUE((RotationFromRollPitchYaw({q, 0, 0}) * kEast).isApprox(kDown));
  // ZYX order: R = Rz(yaw) Ry(pitch) Rx(roll)
  const Eigen::Vector3d rpy(0.3, -0.2, 1.1);
  const Eigen::Matrix3d expected =
      (Eigen::AngleAxisd(1.1, kDown) * Eigen::AngleAxisd(-0.2, kEast) * Eigen::AngleAxisd(0.3, kNorth))
          .toRotationMatrix();
  EXPECT_TRUE(RotationFromRollPitchYaw(rpy).isApprox(expected, 1e-15));
}

TEST(RollPitchYaw, PoseFromDegreesPlacesThenRotatesAboutTheOrigin) {
  const Eigen::Isometry3d pose = PoseFromPositionRpyDegrees({1, 2, 3}, {0, 0, 90});
  EXPECT_TRUE((pose * Eigen::Vector3d(1, 0, 0)).isApprox(Eigen::Vector3d(1, 3, 3)));
  EXPECT_TRUE(pose.translation().isApprox(Eigen::Vector3d(1, 2, 3)));
}

}  // namespace
}  // namespace hoverguard
