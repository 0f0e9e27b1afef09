#include "sensing/local_map.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include "sensing/embree_scene.h"
#include "sensing/lidar.h"
#include "src/world/primitives.h"
#include "tests/sensing/synthetic_scan.h"

namespace hoverguard {
namespace {

using testing::ScanBoxes;

Eigen::Isometry3d Pose(const Eigen::Vector3d& p, double yaw = 0.0) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translate(p);
  T.rotate(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  return T;
}

// A corridor along north: walls at y = -3 and y = +3, 0.2 m thick, 6 m tall, 200 m long,
// and a box pillar every 20 m against the east wall.
std::vector<Eigen::AlignedBox3d> Corridor() {
  std::vector<Eigen::AlignedBox3d> boxes = {
      {Eigen::Vector3d(-10, -3.2, -5), Eigen::Vector3d(200, -3.0, 1)},
      {Eigen::Vector3d(-10, 3.0, -5), Eigen::Vector3d(200, 3.2, 1)}};
  for (double x = 5; x < 200; x += 20) {
    boxes.emplace_back(Eigen::Vector3d(x, 2.0, -5), Eigen::Vector3d(x + 1, 3.0, 1));
  }
  return boxes;
}

TEST(LocalMap, VisibleSurfacesAreOccupiedAndFreeSpaceIsNot) {
  LocalMap map({});
  const auto boxes = Corridor();
  const Eigen::Isometry3d T = Pose({0, 0, -1});
  const auto scan = ScanBoxes(T, boxes);
  const LocalMapStats stats = map.InsertScan(T, scan.points_I, scan.miss_directions_S, 100.0);
  EXPECT_GT(stats.inserted, 1000u);
  for (const Eigen::Vector3f& p : scan.points_I) {
    if ((p.cast<double>() - T.translation()).norm() <= map.params().max_range) {
      EXPECT_TRUE(map.IsOccupied(p.cast<double>()));
    }
  }
  EXPECT_FALSE(map.IsOccupied({3, 0, -1}));
  EXPECT_FALSE(map.IsOccupied({0, 1.5, -1}));
  // Nothing beyond max_range is inserted.
  EXPECT_TRUE(map.OccupiedVoxels({60, 0, -1}, 20).empty());
}

// The property the avoidance relies on: flying down the corridor, every surface point seen so
// far that is within d* = 10 m of the vehicle is still in the map.
TEST(LocalMap, NoObstacleWithinDStarIsLostWhileFlying) {
  LocalMap map({});
  const auto boxes = Corridor();
  std::vector<Eigen::Vector3f> seen;
  for (int k = 0; k < 120; ++k) {  // 0.5 m per scan, yawing back and forth
    const Eigen::Vector3d p(0.5 * k, 0.3 * std::sin(0.1 * k), -1.0);
    const Eigen::Isometry3d T = Pose(p, 0.6 * std::sin(0.05 * k));
    const auto scan = ScanBoxes(T, boxes);
    map.InsertScan(T, scan.points_I, scan.miss_directions_S, 100.0);
    for (std::size_t i = 0; i < scan.points_I.size(); i += 5) {  // a fifth of the returns
      const Eigen::Vector3f& q = scan.points_I[i];
      if ((q.cast<double>() - p).norm() < map.params().max_range) seen.push_back(q);
    }
    std::size_t checked = 0;
    for (const Eigen::Vector3f& q : seen) {
      if ((q.cast<double>() - p).norm() > 10.0) continue;
      ASSERT_TRUE(map.IsOccupied(q.cast<double>())) << "scan " << k << " lost " << q.transpose();
      ++checked;
    }
    if (k > 10) {
      EXPECT_GT(checked, 200u);
    }
  }
}

TEST(LocalMap, RemembersAWallThatLeftTheFieldOfView) {
  // A forward-looking 90 deg sensor sees the east wall ahead, then the vehicle turns west.
  LocalMap map({});
  const std::vector<Eigen::AlignedBox3d> wall = {{Eigen::Vector3d(-20, 2.0, -5), Eigen::Vector3d(20, 2.2, 1)}};
  const Eigen::Isometry3d looking_east = Pose({0, 0, -1}, M_PI / 2);
  auto scan = ScanBoxes(looking_east, wall, 16, 450, 15, 100, 45);
  map.InsertScan(looking_east, scan.points_I, scan.miss_directions_S, 100);
  ASSERT_TRUE(map.IsOccupied({0, 2.05, -1}));
  const Eigen::Isometry3d looking_west = Pose({0, 0, -1}, -M_PI / 2);
  for (int k = 0; k < 10; ++k) {
    scan = ScanBoxes(looking_west, wall, 16, 450, 15, 100, 45);
    EXPECT_TRUE(scan.points_I.empty());
    map.InsertScan(looking_west, scan.points_I, scan.miss_directions_S, 100);
  }
  EXPECT_TRUE(map.IsOccupied({0, 2.05, -1}));
}

TEST(LocalMap, SpuriousReturnsInFreeSpaceAreCarved) {
  LocalMap map({});
  const auto boxes = Corridor();
  const Eigen::Isometry3d T = Pose({0, 0, -1});
  auto scan = ScanBoxes(T, boxes);
  const Eigen::Vector3f spurious(4.0f, -1.0f, -1.0f);  // in the middle of the free corridor
  scan.points_I.push_back(spurious);
  map.InsertScan(T, scan.points_I, scan.miss_directions_S, 100.0);
  ASSERT_TRUE(map.IsOccupied(spurious.cast<double>()));
  for (int k = 1; k <= 5; ++k) {
    const Eigen::Isometry3d Tk = Pose({0.1 * k, 0, -1});
    const auto clean = ScanBoxes(Tk, boxes);
    map.InsertScan(Tk, clean.points_I, clean.miss_directions_S, 100.0);
  }
  EXPECT_FALSE(map.IsOccupied(spurious.cast<double>()));
  EXPECT_FALSE(map.OccupiedVoxels({4.0, -3.0, -1.0}, 0.2).empty());  // the wall beside it stays
}

TEST(LocalMap, WindowBoundsMemoryOnALongFlight) {
  LocalMapParams params;
  params.window_radius = 20.0;
  LocalMap map(params);
  const auto boxes = Corridor();
  std::size_t peak = 0;
  for (int k = 0; k < 180; ++k) {
    const Eigen::Isometry3d T = Pose({1.0 * k, 0, -1});
    const auto scan = ScanBoxes(T, boxes);
    const LocalMapStats stats = map.InsertScan(T, scan.points_I, scan.miss_directions_S, 100.0);
    if (k > 40) peak = std::max(peak, stats.occupied_voxels);
  }
  const Eigen::Vector3d here(179, 0, -1);
  EXPECT_TRUE(map.OccupiedVoxels({100, 0, -1}, 10.0).empty());   // left behind: dropped
  EXPECT_FALSE(map.OccupiedVoxels(here, 10.0).empty());
  for (const Eigen::Vector3d& v : map.OccupiedVoxels(here, 100.0)) {
    EXPECT_LE((v - here).norm(), params.window_radius + 0.25 * (params.window_radius - params.max_range) + 1.0);
  }
  // The map holds a window's worth of corridor, not 180 m of it.
  const std::size_t window_worth = map.Stats().occupied_voxels;
  EXPECT_LT(peak, 2 * window_worth + 1000);
}

std::vector<Eigen::Vector3d> SortedVoxels(const LocalMap& map, const Eigen::Vector3d& center) {
  std::vector<Eigen::Vector3d> voxels = map.OccupiedVoxels(center, 1000.0);
  std::sort(voxels.begin(), voxels.end(), [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
  });
  return voxels;
}

// The per-ray overload (cached bins) against the point-cloud overload on real Embree scans of
// trunks and ground with every return status (noise, dropouts, spurious returns, too-close
// rays), along a path with many window rebuilds; every fifth scan comes from a 64-beam lidar,
// so the cached bins must follow the directions. Also: InsertScan's incremental
// occupied_voxels and memory_bytes equal Stats()' recount.
TEST(LocalMap, PerRayOverloadBuildsTheSameMapAsThePointOverload) {
  WorldModel world;
  world.objects.push_back(MakeGroundPlane("ground", 0.0, 200.0));
  std::mt19937_64 layout(3);
  std::uniform_real_distribution<double> u(-20.0, 20.0);
  while (world.objects.size() < 60) {
    const Eigen::Vector3d c(u(layout), u(layout), -4.0);
    if (std::abs(c.y()) < 1.5) continue;  // keep the path clear
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = c;
    world.objects.push_back(MakeCylinder("trunk", pose, 0.3, 8.0, 12));
  }
  for (std::size_t k = 0; k < world.objects.size(); ++k) world.objects[k].id = static_cast<int>(k);
  const EmbreeScene scene(world);
  LidarConfig config = Spinning16Lidar();
  config.max_range = 40.0;
  config.min_range = 2.2;  // the ground below the sensor is too close for the steepest beams
  config.noise.range_sigma = 0.02;
  config.noise.dropout_probability = 0.05;
  config.noise.spurious_probability = 0.01;
  config.noise.spurious_max_range = 3.0;
  const Lidar lidar16(config);
  config.pattern = Spinning64Pattern(1024);
  const Lidar lidar64(config);
  LocalMapParams params;
  params.max_range = 9.0;
  params.window_radius = 14.0;  // a rebuild every 1.3 m
  LocalMap by_ray(params), by_point(params);
  std::mt19937_64 rng(11);
  std::vector<Eigen::Vector3f> points_I, misses_S;
  std::size_t statuses_seen[5] = {};
  for (int k = 0; k < 60; ++k) {
    const Lidar& lidar = k % 5 == 4 ? lidar64 : lidar16;
    const Eigen::Vector3d p_IB(-12.0 + 0.4 * k, 0.2 * std::sin(0.3 * k), -2.0);
    const Eigen::Quaterniond q_IB(Eigen::AngleAxisd(0.5 * std::sin(0.1 * k), Eigen::Vector3d::UnitZ()) *
                                  Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitY()));
    const LidarScan scan = lidar.Scan(scene, p_IB, q_IB, 0.1 * k, rng);
    for (ReturnStatus status : scan.status) ++statuses_seen[static_cast<int>(status)];
    scan.CopyReturnPoints(true, &points_I);
    misses_S.clear();
    for (std::size_t i = 0; i < scan.size(); ++i) {
      if (scan.status[i] == ReturnStatus::kMiss) misses_S.push_back(lidar.directions_S()[i]);
    }
    const LocalMapStats a = by_ray.InsertScan(scan, lidar.directions_S(), config.max_range);
    const LocalMapStats b = by_point.InsertScan(scan.T_IS, points_I, misses_S, config.max_range);
    ASSERT_EQ(a.inserted, b.inserted) << "scan " << k;
    ASSERT_EQ(a.carved, b.carved) << "scan " << k;
    ASSERT_EQ(a.deleted, b.deleted) << "scan " << k;
    ASSERT_EQ(a.occupied_voxels, b.occupied_voxels) << "scan " << k;
    ASSERT_EQ(a.memory_bytes, b.memory_bytes) << "scan " << k;
    const LocalMapStats recount = by_ray.Stats();
    ASSERT_EQ(a.occupied_voxels, recount.occupied_voxels) << "scan " << k;
    ASSERT_EQ(a.memory_bytes, recount.memory_bytes) << "scan " << k;
    ASSERT_GT(a.inserted, 100u);
    ASSERT_EQ(SortedVoxels(by_ray, p_IB), SortedVoxels(by_point, p_IB)) << "scan " << k;
  }
  for (std::size_t count : statuses_seen) EXPECT_GT(count, 0u);  // every status was exercised
  const std::vector<Eigen::Vector3f> too_few(10, Eigen::Vector3f::UnitX());
  EXPECT_THROW(by_ray.InsertScan(lidar16.Scan(scene, Eigen::Vector3d(0, 0, -2), Eigen::Quaterniond::Identity(), 0.0, rng),
                                 too_few, 40.0),
               std::invalid_argument);
}

TEST(LocalMap, WritesABinaryTreeOctovisCanRead) {
  LocalMap map({});
  const auto boxes = Corridor();
  const Eigen::Isometry3d T = Pose({0, 0, -1});
  const auto scan = ScanBoxes(T, boxes);
  map.InsertScan(T, scan.points_I, scan.miss_directions_S, 100.0);
  const std::string path = (std::filesystem::temp_directory_path() / "hoverguard_local_map.bt").string();
  map.WriteBinary(path);
  octomap::OcTree tree(0.1);
  ASSERT_TRUE(tree.readBinary(path));
  const Eigen::Vector3f hit = scan.points_I.front();
  const octomap::OcTreeNode* node = tree.search(hit.x(), hit.y(), hit.z());
  ASSERT_NE(node, nullptr);
  EXPECT_TRUE(tree.isNodeOccupied(node));
  std::remove(path.c_str());
  EXPECT_THROW(map.WriteBinary("/nonexistent_dir/map.bt"), std::runtime_error);
}

TEST(LocalMap, RefusesBadParametersNamingThem) {
  LocalMapParams params;
  params.resolution = 0.0;
  try {
    LocalMap map(params);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "local_map.resolution = 0: must be finite and > 0");
  }
  params = {};
  params.window_radius = 5.0;
  EXPECT_THROW(LocalMap{params}, std::invalid_argument);
}

}  // namespace
}  // namespace hoverguard
