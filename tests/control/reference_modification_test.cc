#include "control/reference_modification.h"

#include <gtest/gtest.h>

namespace hoverguard {
namespace {

TEST(ReferenceModification, AddsSigmaAlongEachNormalWithDerivatives) {
  VelocityReference stick;
  stick.xdot = Eigen::Vector3d(5, 1, 0);
  stick.xddot = Eigen::Vector3d(0.5, 0, 0);
  stick.x3 = Eigen::Vector3d(0, 0, 0.1);
  const AvoidanceTerm wall{-Eigen::Vector3d::UnitX(), {4.0, 2.0, -1.0}};
  const AvoidanceTerm side{Eigen::Vector3d(0, -0.6, 0.8), {1.0, -0.5, 3.0}};
  const VelocityReference r = ModifyReference(stick, {wall, side});  // eq. (10), summed
  EXPECT_LT((r.xdot - Eigen::Vector3d(5 - 4, 1 - 0.6, 0.8)).norm(), 1e-15);
  EXPECT_LT((r.xddot - Eigen::Vector3d(0.5 - 2, 0.3, -0.4)).norm(), 1e-15);
  EXPECT_LT((r.x3 - Eigen::Vector3d(1, -1.8, 0.1 + 2.4)).norm(), 1e-15);
}

TEST(ReferenceModification, NoPlanesLeavesTheStickUntouched) {
  VelocityReference stick;
  stick.xdot = Eigen::Vector3d(1, 2, 3);
  EXPECT_EQ(ModifyReference(stick, {}).xdot, stick.xdot);
}

TEST(ReferenceModification, EtaIsPositiveTowardTheObstacle) {
  // Eq. (9) with the wall of Section V (n0 = -e1): pushing north is toward it.
  EXPECT_DOUBLE_EQ(Eta(Eigen::Vector3d(5, 0, 0), -Eigen::Vector3d::UnitX()), 5.0);
  EXPECT_DOUBLE_EQ(Eta(Eigen::Vector3d(-1, 3, 0), -Eigen::Vector3d::UnitX()), -1.0);
}

// With sigma = eta the modified reference has no component toward the wall (Section III).
TEST(ReferenceModification, SigmaEqualToEtaStopsMotionTowardTheWall) {
  const Eigen::Vector3d n(-0.6, -0.8, 0.0);
  VelocityReference stick;
  stick.xdot = Eigen::Vector3d(3, 4, 1);
  const double eta = Eta(stick.xdot, n);
  const VelocityReference r = ModifyReference(stick, {AvoidanceTerm{n, {eta, 0, 0}}});
  EXPECT_NEAR(r.xdot.dot(n), 0.0, 1e-14);
  EXPECT_NEAR(r.xdot.z(), 1.0, 1e-14);  // the component along the wall passes through
}

}  // namespace
}  // namespace hoverguard
