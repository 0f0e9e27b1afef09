// LidarPerception (Embree lidar -> local map -> planes -> tracker) far from the origin: the same
// scene translated by 1e4, 1e6 and 1e7 m gives the same planes, ids and contacts as at the
// origin, and a vehicle 3.3 km from the centre of a world 1e6 m away still sees its obstacles
// (the issue: 0 planes, the vehicle flew into the wall).
#include "src/mission/lidar_perception.h"

#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "src/world/primitives.h"
#include "tests/sensing/far_world.h"

namespace hoverguard {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kDStar = 2.5;  // the mission default (AvoidanceConfig::chi)

struct FlightLog {
  std::vector<PerceptionUpdate> updates;
  std::vector<Eigen::Vector3d> local_origins;
  std::size_t rejected = 0;
};

// 25 updates along a short path from `start` (south-west, then north), yawing; the path is
// relative to `start`, so the same path in a translated world is the same flight.
FlightLog Fly(const WorldModel& world, const Eigen::Vector3d& start) {
  const EmbreeScene scene(world);
  PerceptionConfig config;
  LidarPerception perception(scene, config, kDStar, /*noise_seed=*/7);
  FlightLog run;
  for (int k = 0; k < 25; ++k) {
    const Eigen::Vector3d p = start + Eigen::Vector3d(0.04 * k, -0.03 * k, -0.01 * k);
    const Eigen::Quaterniond q(Eigen::AngleAxisd(0.4 * std::sin(0.2 * k), Eigen::Vector3d::UnitZ()));
    run.updates.push_back(perception.Update(0.1 * k, p, q));
    run.local_origins.push_back(perception.local_origin_I());
    run.rejected += run.updates.back().map_rejected;
  }
  EXPECT_EQ(run.rejected, perception.map_rejected_total());
  return run;
}

struct Agreement {
  double normal_deg = 0.0, distance = 0.0, contact = 0.0;  // worst over every plane
  std::size_t planes = 0;
};

// The far run against the near one, update by update: the same ids, and the planes' normals,
// distances at the vehicle and contacts (moved back by `offset`).
Agreement Compare(const FlightLog& near, const FlightLog& far, const Eigen::Vector3d& start,
                  const Eigen::Vector3d& offset) {
  Agreement worst;
  for (std::size_t k = 0; k < near.updates.size(); ++k) {
    const PerceptionUpdate& a = near.updates[k];
    const PerceptionUpdate& b = far.updates[k];
    EXPECT_EQ(a.return_count, b.return_count) << "update " << k;
    if (a.planes.size() != b.planes.size()) {
      ADD_FAILURE() << "update " << k << ": " << a.planes.size() << " planes near, " << b.planes.size() << " far";
      continue;
    }
    const Eigen::Vector3d p = start + Eigen::Vector3d(0.04 * k, -0.03 * k, -0.01 * k);
    for (std::size_t j = 0; j < a.planes.size(); ++j) {
      EXPECT_EQ(a.planes[j].id, b.planes[j].id) << "update " << k << " plane " << j;
      const double angle = std::acos(std::clamp(a.planes[j].n_I.dot(b.planes[j].n_I), -1.0, 1.0)) / kDeg;
      worst.normal_deg = std::max(worst.normal_deg, angle);
      worst.distance = std::max(worst.distance,
                                std::abs(a.planes[j].Distance(p) - b.planes[j].Distance(p + offset)));
      worst.contact = std::max(worst.contact, ((b.contacts_I[j] - offset) - a.contacts_I[j]).norm());
      ++worst.planes;
    }
  }
  return worst;
}

// The far scenes sit 50 m further north, on a lattice line of the local origin (LidarPerception::kLocalLattice
// = 100 m), so the far flight's local origin moves mid-flight: the tracker's ids must not notice.
TEST(LidarPerceptionFar, FarFromTheOriginThePlanesAreTheSame) {
  const WorldModel near_world = testing::FarTestScene();
  const Eigen::Vector3d start(-0.5, 0.4, -1.5);
  const FlightLog near = Fly(near_world, start);
  std::size_t near_planes = 0;
  for (const PerceptionUpdate& u : near.updates) near_planes += u.planes.size();
  ASSERT_GT(near_planes, 25u);  // the block's edge, trunks, the wall, the ground
  for (const Eigen::Vector3d& far_offset : testing::FarOffsets()) {
    const Eigen::Vector3d offset = far_offset + Eigen::Vector3d(50.0, 0.0, 0.0);
    const FlightLog far = Fly(testing::Translated(near_world, offset), start + offset);
    EXPECT_EQ(far.rejected, 0u);
    EXPECT_NE(far.local_origins.front(), far.local_origins.back());  // the local origin moved
    const Agreement agreement = Compare(near, far, start, offset);
    EXPECT_EQ(agreement.planes, near_planes);
    EXPECT_LE(agreement.normal_deg, 0.1) << "offset " << offset.x();
    EXPECT_LE(agreement.distance, 0.01) << "offset " << offset.x();
    EXPECT_LE(agreement.contact, 0.01) << "offset " << offset.x();
    std::printf("offset %.0f m: %zu planes, worst normal %.2g deg, distance %.2g m, contact %.2g m\n",
                offset.x(), agreement.planes, agreement.normal_deg, agreement.distance, agreement.contact);
  }
}

// The case: the scene 3.3 km from the centre of a world 1e6 m from the origin (an 8 km
// ground), against the same scene at the origin. There a float rounds by 0.1 mm
// (embree_scene.h), so a few returns land in the neighbouring voxel and the extractor's
// candidates may differ at the margin (a plane more or less at the edge of the crop); what the
// avoidance law and the braking envelope use must agree: every plane within 6 m of the vehicle
// (the ground, the trunks, the block's edge, the wall) but 1 % has a counterpart (normal within
// 0.5 deg, distance within 1 cm), and the nearest obstacle's distance agrees within 1 cm.
TEST(LidarPerceptionFar, AVehicle3p3KmFromTheCentreOfAFarWorldSeesTheSamePlanes) {
  const WorldModel near_world = testing::FarTestScene();
  WorldModel big;
  big.source = "3.3 km from the centre";
  big.objects.push_back(MakeGroundPlane("ground", 0.0, 8000.0));
  const Eigen::Vector3d shift(3300.0, 0.0, 0.0);
  for (std::size_t k = 1; k < near_world.objects.size(); ++k) {
    WorldModel one;
    one.objects.push_back(near_world.objects[k]);
    big.objects.push_back(testing::Translated(one, shift).objects.front());
  }
  for (std::size_t k = 0; k < big.objects.size(); ++k) big.objects[k].id = static_cast<int>(k);
  const Eigen::Vector3d offset = Eigen::Vector3d(1e6, -4e5, -300.0) + shift;
  const Eigen::Vector3d start(-0.5, 0.4, -1.5);
  const FlightLog near = Fly(near_world, start);
  const FlightLog far = Fly(testing::Translated(big, offset - shift), start + offset);
  EXPECT_EQ(far.rejected, 0u);
  double worst_angle = 0.0, worst_distance = 0.0, worst_nearest = 0.0;
  std::size_t compared = 0, unmatched = 0;
  for (std::size_t k = 0; k < near.updates.size(); ++k) {
    const Eigen::Vector3d p = start + Eigen::Vector3d(0.04 * k, -0.03 * k, -0.01 * k);
    const PerceptionUpdate& a = near.updates[k];
    const PerceptionUpdate& b = far.updates[k];
    ASSERT_FALSE(b.planes.empty()) << "update " << k;
    double nearest_a = 1e9, nearest_b = 1e9;
    for (const Plane& plane : a.planes) nearest_a = std::min(nearest_a, plane.Distance(p));
    for (const Plane& plane : b.planes) nearest_b = std::min(nearest_b, plane.Distance(p + offset));
    worst_nearest = std::max(worst_nearest, std::abs(nearest_a - nearest_b));
    for (const Plane& plane : a.planes) {
      const double d = plane.Distance(p);
      if (d > 6.0) continue;
      ++compared;
      double best_angle = 180.0, best_distance = 1e9;
      for (const Plane& other : b.planes) {
        const double angle = std::acos(std::clamp(plane.n_I.dot(other.n_I), -1.0, 1.0)) / kDeg;
        const double distance = std::abs(d - other.Distance(p + offset));
        if (angle + 100.0 * distance < best_angle + 100.0 * best_distance) {
          best_angle = angle;
          best_distance = distance;
        }
      }
      if (best_angle > 0.5 || best_distance > 0.01) {
        ++unmatched;  // (one, when examined: a trunk at 4.7 m seen by the first scan only)
        continue;
      }
      worst_angle = std::max(worst_angle, best_angle);
      worst_distance = std::max(worst_distance, best_distance);
    }
  }
  EXPECT_GT(compared, 100u);
  EXPECT_LE(unmatched, compared / 100);
  EXPECT_LE(worst_angle, 0.5);
  EXPECT_LE(worst_distance, 0.01);
  EXPECT_LE(worst_nearest, 0.01);
  std::printf("3.3 km: %zu planes within 6 m, %zu unmatched, worst normal %.2g deg, distance %.2g m, "
              "nearest %.2g m\n", compared, unmatched, worst_angle, worst_distance, worst_nearest);
}

}  // namespace
}  // namespace hoverguard
