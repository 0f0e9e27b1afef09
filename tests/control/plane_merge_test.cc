#include "control/plane_merge.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace hoverguard {
namespace {

Plane Make(int id, const Eigen::Vector3d& n, double c) {
  Plane plane;
  plane.id = id;
  plane.n_I = n.normalized();
  plane.c = c;
  return plane;
}

Eigen::Vector3d Tilted(double deg) {
  const double a = deg * M_PI / 180.0;
  return Eigen::Vector3d(std::cos(a), std::sin(a), 0);
}

TEST(PlaneMerge, SameSurfaceWithinTheAngleAndTheOffsetOnly) {
  const PlaneMergeParams params;  // 5 deg, 0.1 m
  const Eigen::Vector3d p(3, 0, 0);
  const Plane wall = Make(1, Eigen::Vector3d::UnitX(), 0);  // d = 3
  EXPECT_TRUE(SameSurface(params, wall, Make(2, Tilted(4.9), 0), p));
  EXPECT_FALSE(SameSurface(params, wall, Make(2, Tilted(5.1), 0), p));
  EXPECT_TRUE(SameSurface(params, wall, Make(2, Eigen::Vector3d::UnitX(), 0.099), p));
  EXPECT_FALSE(SameSurface(params, wall, Make(2, Eigen::Vector3d::UnitX(), 0.101), p));
  EXPECT_FALSE(SameSurface(params, wall, Make(2, -Eigen::Vector3d::UnitX(), -6), p));  // the far side
  PlaneMergeParams off = params;
  off.enabled = false;
  EXPECT_FALSE(SameSurface(off, wall, wall, p));
}

TEST(PlaneMerge, OffsetsAreComparedAsDistancesFromTheVehicleNotAsC) {
  // Two tangent planes of one wall 0.01 deg apart, 4e6 m from the origin: their c differ by
  // 4e6 sin(0.01 deg) = 700 m, their distances from the vehicle by 5e-7 m.
  const Eigen::Vector3d q(1e3, 4e6, -2), p = q + Eigen::Vector3d(3, 0, 0);
  const Eigen::Vector3d n1 = Eigen::Vector3d::UnitX(), n2 = Tilted(0.01);
  const Plane a = Make(1, n1, q.dot(n1)), b = Make(2, n2, q.dot(n2));
  ASSERT_GT(std::abs(a.c - b.c), 600.0);
  EXPECT_TRUE(SameSurface(PlaneMergeParams{}, a, b, p));
}

TEST(PlaneMerge, GroupsAreIndependentOfTheOrderAndLedByTheirNearestMember) {
  const Eigen::Vector3d p(3, 0, 0);
  std::vector<Plane> planes;
  for (int k = 0; k < 40; ++k) planes.push_back(Make(100 + k, Tilted(0.05 * (k % 7)), 0.001 * (k % 5)));
  planes.push_back(Make(7, Eigen::Vector3d::UnitY(), -2));  // another wall
  const auto groups = GroupSurfaces(PlaneMergeParams{}, planes, p);
  ASSERT_EQ(groups.size(), 2u);
  // The side wall (d = 2) is nearer than the 40 pieces (d ~ 3) and leads.
  EXPECT_EQ(planes[groups[0].front()].id, 7);
  ASSERT_EQ(groups[1].size(), 40u);
  const Plane& lead = planes[groups[1].front()];
  for (int i : groups[1]) EXPECT_LE(lead.Distance(p), planes[i].Distance(p));
  std::vector<Plane> reversed(planes.rbegin(), planes.rend());
  const auto again = GroupSurfaces(PlaneMergeParams{}, reversed, p);
  ASSERT_EQ(again.size(), 2u);
  EXPECT_EQ(reversed[again[1].front()].id, lead.id);
  PlaneMergeParams off;
  off.enabled = false;
  EXPECT_EQ(GroupSurfaces(off, planes, p).size(), planes.size());
}

TEST(PlaneMerge, RefusesBadParametersNamingThem) {
  PlaneMergeParams bad;
  bad.angle_deg = 91;
  try {
    bad.Validate("avoidance.merge");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "avoidance.merge.angle_deg = 91: must be in [0, 90]");
  }
  bad = PlaneMergeParams{};
  bad.offset = -1;
  EXPECT_THROW(bad.Validate("avoidance.merge"), std::invalid_argument);
}

}  // namespace
}  // namespace hoverguard
