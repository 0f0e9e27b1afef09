// The AP_Proximity 3D boundary (control/ac_avoid_boundary.h): faces, filter, timeout, edge points
// and obstacle vectors against hand values and brute force.
#include "control/ac_avoid_boundary.h"

#include <cmath>

#include <gtest/gtest.h>

#include "tests/control/law_scenes.h"

namespace hoverguard::ac_avoid {
namespace {

constexpr double kDeg = M_PI / 180.0;
const double kC = std::cos(22.5 * kDeg), kS = std::sin(22.5 * kDeg);

TEST(AcAvoidBoundary, FacesFollowGetFace) {
  EXPECT_EQ(FaceOf(0.0, 0.0).sector, 0);
  EXPECT_EQ(FaceOf(0.0, 22.4).sector, 0);
  EXPECT_EQ(FaceOf(0.0, 22.5).sector, 1);   // a border belongs to the clockwise sector
  EXPECT_EQ(FaceOf(0.0, -22.5).sector, 0);
  EXPECT_EQ(FaceOf(0.0, -22.6).sector, 7);
  EXPECT_EQ(FaceOf(0.0, 180.0).sector, 4);
  EXPECT_EQ(FaceOf(0.0, 0.0).layer, 2);
  EXPECT_EQ(FaceOf(14.99, 0.0).layer, 2);
  EXPECT_EQ(FaceOf(15.0, 0.0).layer, 3);
  EXPECT_EQ(FaceOf(-15.0, 0.0).layer, 2);
  EXPECT_EQ(FaceOf(-15.01, 0.0).layer, 1);
  EXPECT_EQ(FaceOf(90.0, 0.0).layer, 4);
  EXPECT_EQ(FaceOf(-90.0, 0.0).layer, 0);
}

TEST(AcAvoidBoundary, EdgeVectorsLieOnSectorBordersAtLayerPitch) {
  EXPECT_TRUE(EdgeVectorCm(2, 0).isApprox(Eigen::Vector3d(100 * kC, 100 * kS, 0.0), 1e-12));
  const Eigen::Vector3d e = EdgeVectorCm(3, 7);  // 337.5 deg, 30 deg up
  EXPECT_NEAR(e.norm(), 100.0, 1e-12);
  EXPECT_NEAR(e.z(), 50.0, 1e-12);
  EXPECT_NEAR(std::atan2(e.y(), e.x()) / kDeg, -22.5, 1e-9);
}

TEST(AcAvoidBoundary, InitialBoundaryIsEmptyAndHundredMetresOut) {
  const ProximityBoundary b = InitialBoundary();
  Eigen::Vector3d r;
  for (int i = 0; i < kObstacles; ++i) EXPECT_FALSE(Obstacle(b, i, &r));
  EXPECT_NEAR(b.points_cm[2][3].norm(), 10000.0, 1e-9);
}

TEST(AcAvoidBoundary, OneFaceMakesACupOfThreeObstacles) {
  ProximityBoundary b = InitialBoundary();
  SetFace(b, {2, 0}, 5.0, 0.0, 0.25);
  // Both edges of face 0 at 5 m, and (neighbours empty) the far edges of sectors 1 and 7 too.
  for (int s : {6, 7, 0, 1}) EXPECT_NEAR(b.points_cm[2][s].norm(), 500.0, 1e-9) << s;
  for (int s : {2, 3, 4, 5}) EXPECT_NEAR(b.points_cm[2][s].norm(), 10000.0, 1e-9) << s;
  int valid = 0;
  Eigen::Vector3d r;
  for (int i = 0; i < kObstacles; ++i) valid += Obstacle(b, i, &r);
  EXPECT_EQ(valid, 3);  // obstacles 16 + {6, 7, 0}: faces s..s+2 include face 0
  ASSERT_TRUE(Obstacle(b, 16 + 7, &r));  // the segment across face 0: 5 cos 22.5 ahead
  EXPECT_TRUE(r.isApprox(Eigen::Vector3d(500 * kC, 0.0, 0.0), 1e-9)) << r.transpose();
  ASSERT_TRUE(Obstacle(b, 16 + 0, &r));  // across face 1 (no data of its own): the cup wall
  EXPECT_NEAR(r.norm(), 500 * kC, 1e-9);
  EXPECT_NEAR(std::atan2(r.y(), r.x()) / kDeg, 45.0, 1e-9);
  EXPECT_FALSE(Obstacle(b, 16 + 1, &r));
  EXPECT_FALSE(Obstacle(b, 8 + 7, &r));  // other layers untouched
}

TEST(AcAvoidBoundary, OnlyTheClockwiseEdgeIsFlooredAtSixtyCentimetres) {
  ProximityBoundary b = InitialBoundary();
  SetFace(b, {2, 0}, 0.3, 0.0, 0.25);
  EXPECT_NEAR(b.points_cm[2][0].norm(), 60.0, 1e-9);  // between sectors 0 and 1
  EXPECT_NEAR(b.points_cm[2][7].norm(), 30.0, 1e-9);  // between 7 and 0: not floored (source)
}

TEST(AcAvoidBoundary, EdgeTakesTheNearerOfItsTwoFaces) {
  ProximityBoundary b = InitialBoundary();
  SetFace(b, {2, 0}, 5.0, 0.0, 0.25);
  SetFace(b, {2, 1}, 3.0, 0.0, 0.25);
  EXPECT_NEAR(b.points_cm[2][0].norm(), 300.0, 1e-9);  // min(5, 3)
  EXPECT_NEAR(b.points_cm[2][1].norm(), 300.0, 1e-9);  // cup beyond face 1
  // Face 1's update also rewrites edge 7 (between 7 and 0, two sectors counter-clockwise) because
  // face 7 is empty: update_boundary's "cup" takes face 1's distance although face 0 says 5 m.
  EXPECT_NEAR(b.points_cm[2][7].norm(), 300.0, 1e-9);
}

TEST(AcAvoidBoundary, DistanceIsLowPassedAtPrxFilt) {
  ProximityBoundary b = InitialBoundary();
  SetFace(b, {2, 0}, 10.0, 0.0, 0.25);
  EXPECT_DOUBLE_EQ(b.faces[2][0].filtered, 10.0);  // first sample resets the filter
  SetFace(b, {2, 0}, 5.0, 0.1, 0.25);
  const double alpha = 0.1 / (0.1 + 1.0 / (2.0 * M_PI * 0.25));  // 0.13575
  EXPECT_NEAR(b.faces[2][0].filtered, 10.0 - 5.0 * alpha, 1e-12);
  EXPECT_NEAR(b.faces[2][0].filtered, 9.3212, 1e-4);
  EXPECT_DOUBLE_EQ(b.faces[2][0].distance, 5.0);
  EXPECT_NEAR(b.points_cm[2][0].norm(), 100.0 * (10.0 - 5.0 * alpha), 1e-9);  // edges use the filter
  SetFace(b, {2, 0}, 4.0, 1.1, 0.25);  // 1 s after the last sample: the filter restarts
  EXPECT_DOUBLE_EQ(b.faces[2][0].filtered, 4.0);
  SetFace(b, {2, 1}, 4.0, 0.0, 0.0);   // PRX_FILT = 0: unfiltered
  SetFace(b, {2, 1}, 2.0, 0.1, 0.0);
  EXPECT_DOUBLE_EQ(b.faces[2][1].filtered, 2.0);
}

TEST(AcAvoidBoundary, FacesExpireOneSecondAfterTheirLastUpdateCheckedEvery750ms) {
  ProximityBoundary b = InitialBoundary();
  SetFace(b, {2, 0}, 5.0, 0.0, 0.25);
  CheckFaceTimeout(b, 0.5);  // checks: 0.5 s old, kept
  EXPECT_TRUE(b.faces[2][0].valid);
  CheckFaceTimeout(b, 1.1);  // 0.6 s after the last check: skipped, although 1.1 s old
  EXPECT_TRUE(b.faces[2][0].valid);
  CheckFaceTimeout(b, 1.3);
  EXPECT_FALSE(b.faces[2][0].valid);
  for (int s : {6, 7, 0, 1}) EXPECT_NEAR(b.points_cm[2][s].norm(), 10000.0, 1e-9) << s;
  Eigen::Vector3d r;
  for (int i = 0; i < kObstacles; ++i) EXPECT_FALSE(Obstacle(b, i, &r));
}

TEST(AcAvoidBoundary, ObstacleIsTheNearestPointOfItsSegmentAgainstBruteForce) {
  ProximityBoundary b = InitialBoundary();
  const double d[kSectors] = {4.0, 2.5, 7.0, 3.3, 12.0, 1.1, 6.0, 9.0};
  for (int s = 0; s < kSectors; ++s) SetFace(b, {1, s}, d[s], 0.0, 0.25);
  for (int s = 0; s < kSectors; ++s) {
    Eigen::Vector3d r;
    ASSERT_TRUE(Obstacle(b, 8 + s, &r));
    const Eigen::Vector3d a = b.points_cm[1][(s + 1) % kSectors], c = b.points_cm[1][s];
    double best = 1e300;
    for (int k = 0; k <= 100000; ++k) best = std::min(best, (a + (c - a) * (k / 100000.0)).norm());
    EXPECT_NEAR(r.norm(), best, 1e-3) << s;
    EXPECT_NEAR((r - a).cross(c - a).norm(), 0.0, 1e-6 * (c - a).norm() * 1e4);  // on the segment
  }
}

TEST(AcAvoidBoundary, ScanOfAWallAheadFillsThreeLayers) {
  // 16 beams over -15..+15 deg: the +-1 deg beams are nearest; the +-15 deg beams sit on the layer
  // borders and (float rounding of the points) fall into layers 1 and 3.
  const law_scenes::Scene scene = law_scenes::WallHeadOn();
  const RangeReturns scan = scene.Scan(Eigen::Vector3d(0.0, 0.0, -2.0), 0.5, 40.0);
  ProximityBoundary b = InitialBoundary();
  PushScan(b, scan.points_L, 0.0, 0.0, 0.25);
  EXPECT_NEAR(b.faces[2][0].distance, 10.0 / std::cos(1.0 * kDeg), 1e-4);
  EXPECT_NEAR(b.faces[2][1].distance, 10.0 / std::cos(1.0 * kDeg) / std::cos(22.6 * kDeg), 1e-3);
  EXPECT_NEAR(b.faces[3][0].distance, 10.0 / std::cos(15.0 * kDeg), 1e-4);
  EXPECT_NEAR(b.faces[1][0].distance, 10.0 / std::cos(15.0 * kDeg), 1e-4);
  for (int l : {0, 4}) for (int s = 0; s < kSectors; ++s) EXPECT_FALSE(b.faces[l][s].valid);
  for (int s : {3, 4, 5}) EXPECT_FALSE(b.faces[2][s].valid);  // behind: nothing
  // The obstacle ahead in layer 2 is the chord at 10 cos 22.5 = 9.24 m; in layers 1 and 3 the
  // edges sit at 30 deg pitch: 10.35 cos 30 cos 22.5 = 8.28 m horizontally.
  Eigen::Vector3d r;
  ASSERT_TRUE(Obstacle(b, 16 + 7, &r));
  EXPECT_NEAR(r.x(), 1000.15 * kC, 0.1);
  ASSERT_TRUE(Obstacle(b, 24 + 7, &r));
  EXPECT_NEAR(r.head<2>().norm(), 1035.28 * std::cos(30 * kDeg) * kC, 0.1);
  EXPECT_NEAR(r.z(), 1035.28 * 0.5, 0.1);
}

TEST(AcAvoidBoundary, ScanIsRotatedIntoTheBodyFrameByTheYaw) {
  // Heading east (yaw 90 deg), the wall to the north is on the left: sector 6.
  const law_scenes::Scene scene = law_scenes::WallHeadOn();
  const RangeReturns scan = scene.Scan(Eigen::Vector3d(0.0, 0.0, -2.0), 0.5, 40.0);
  ProximityBoundary b = InitialBoundary();
  PushScan(b, scan.points_L, M_PI / 2, 0.0, 0.25);
  EXPECT_NEAR(b.faces[2][6].distance, 10.0 / std::cos(1.0 * kDeg), 1e-4);
  for (int s : {1, 2, 3}) EXPECT_FALSE(b.faces[2][s].valid) << s;  // south-east to south-west
  EXPECT_TRUE(b.faces[2][0].valid);  // ahead (east): the rays north of east reach the wall
}

TEST(AcAvoidBoundary, FacesWithoutReturnsKeepTheirLastDistanceUntilTheyExpire) {
  const law_scenes::Scene scene = law_scenes::WallHeadOn();
  ProximityBoundary b = InitialBoundary();
  PushScan(b, scene.Scan(Eigen::Vector3d(0.0, 0.0, -2.0), 0.5, 40.0).points_L, 0.0, 0.0, 0.25);
  PushScan(b, {}, 0.0, 0.1, 0.25);  // an empty scan changes nothing
  EXPECT_TRUE(b.faces[2][0].valid);
  EXPECT_DOUBLE_EQ(b.faces[2][0].last_update, 0.0);
  CheckFaceTimeout(b, 1.01);
  EXPECT_FALSE(b.faces[2][0].valid);
}

}  // namespace
}  // namespace hoverguard::ac_avoid
