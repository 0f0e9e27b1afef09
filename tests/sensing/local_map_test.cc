#include "sensing/local_map.h"

#include <algorithm>
#include <string>
#include <array>
#include <cmath>
#include <limits>
#include <set>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include "sensing/embree_scene.h"
#include "sensing/lidar.h"
#include "src/world/primitives.h"
#include "tests/scratch_dir.h"
#include "tests/sensing/far_world.h"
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
  const LocalMapStats stats = map.InsertScan(T, scan.points_L, scan.miss_directions_S, 100.0);
  EXPECT_GT(stats.inserted, 1000u);
  EXPECT_EQ(stats.rejected(), 0u);
  for (std::size_t i = 0; i < scan.points_L.size(); ++i) {
    if (scan.points_L[i].norm() <= map.params().max_range) {
      EXPECT_TRUE(map.IsOccupied(scan.PointI(i)));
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
  std::vector<Eigen::Vector3d> seen;
  for (int k = 0; k < 120; ++k) {  // 0.5 m per scan, yawing back and forth
    const Eigen::Vector3d p(0.5 * k, 0.3 * std::sin(0.1 * k), -1.0);
    const Eigen::Isometry3d T = Pose(p, 0.6 * std::sin(0.05 * k));
    const auto scan = ScanBoxes(T, boxes);
    map.InsertScan(T, scan.points_L, scan.miss_directions_S, 100.0);
    for (std::size_t i = 0; i < scan.points_L.size(); i += 5) {  // a fifth of the returns
      const Eigen::Vector3d q = scan.PointI(i);
      if ((q - p).norm() < map.params().max_range) seen.push_back(q);
    }
    std::size_t checked = 0;
    for (const Eigen::Vector3d& q : seen) {
      if ((q - p).norm() > 10.0) continue;
      ASSERT_TRUE(map.IsOccupied(q)) << "scan " << k << " lost " << q.transpose();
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
  map.InsertScan(looking_east, scan.points_L, scan.miss_directions_S, 100);
  ASSERT_TRUE(map.IsOccupied({0, 2.05, -1}));
  const Eigen::Isometry3d looking_west = Pose({0, 0, -1}, -M_PI / 2);
  for (int k = 0; k < 10; ++k) {
    scan = ScanBoxes(looking_west, wall, 16, 450, 15, 100, 45);
    EXPECT_TRUE(scan.points_L.empty());
    map.InsertScan(looking_west, scan.points_L, scan.miss_directions_S, 100);
  }
  EXPECT_TRUE(map.IsOccupied({0, 2.05, -1}));
}

TEST(LocalMap, SpuriousReturnsInFreeSpaceAreCarved) {
  LocalMap map({});
  const auto boxes = Corridor();
  const Eigen::Isometry3d T = Pose({0, 0, -1});
  auto scan = ScanBoxes(T, boxes);
  const Eigen::Vector3d spurious(4.0, -1.0, -1.0);  // in the middle of the free corridor
  scan.points_L.push_back((spurious - T.translation()).cast<float>());
  map.InsertScan(T, scan.points_L, scan.miss_directions_S, 100.0);
  ASSERT_TRUE(map.IsOccupied(spurious));
  for (int k = 1; k <= 5; ++k) {
    const Eigen::Isometry3d Tk = Pose({0.1 * k, 0, -1});
    const auto clean = ScanBoxes(Tk, boxes);
    map.InsertScan(Tk, clean.points_L, clean.miss_directions_S, 100.0);
  }
  EXPECT_FALSE(map.IsOccupied(spurious));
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
    const LocalMapStats stats = map.InsertScan(T, scan.points_L, scan.miss_directions_S, 100.0);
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
  std::vector<Eigen::Vector3f> points_L, misses_S;
  std::size_t statuses_seen[5] = {};
  for (int k = 0; k < 60; ++k) {
    const Lidar& lidar = k % 5 == 4 ? lidar64 : lidar16;
    const Eigen::Vector3d p_IB(-12.0 + 0.4 * k, 0.2 * std::sin(0.3 * k), -2.0);
    const Eigen::Quaterniond q_IB(Eigen::AngleAxisd(0.5 * std::sin(0.1 * k), Eigen::Vector3d::UnitZ()) *
                                  Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitY()));
    const LidarScan scan = lidar.Scan(scene, p_IB, q_IB, 0.1 * k, rng);
    for (ReturnStatus status : scan.status) ++statuses_seen[static_cast<int>(status)];
    scan.CopyReturnPoints(false, &points_L);
    misses_S.clear();
    for (std::size_t i = 0; i < scan.size(); ++i) {
      if (scan.status[i] == ReturnStatus::kMiss) misses_S.push_back(lidar.directions_S()[i]);
    }
    const LocalMapStats a = by_ray.InsertScan(scan, lidar.directions_S(), config.max_range);
    const LocalMapStats b = by_point.InsertScan(scan.T_IS, points_L, misses_S, config.max_range);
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
  map.InsertScan(T, scan.points_L, scan.miss_directions_S, 100.0);
  const testing::ScratchDir scratch("local_map");
  const std::string path = scratch.Path("map.bt");
  map.WriteBinary(path);
  octomap::OcTree tree(0.1);
  ASSERT_TRUE(tree.readBinary(path));
  // The tree is in the map frame: world = map_origin_I() + its coordinates.
  const Eigen::Vector3d hit = scan.PointI(0) - map.map_origin_I();
  const octomap::OcTreeNode* node = tree.search(hit.x(), hit.y(), hit.z());
  ASSERT_NE(node, nullptr);
  EXPECT_TRUE(tree.isNodeOccupied(node));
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
  params = {};
  params.window_radius = 2000.0;
  params.max_range = 15.0;
  try {
    LocalMap map(params);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "local_map.window_radius = 2000 is 20000 voxels of local_map.resolution = 0.1: "
                           "must be <= 16383 (the octree's key range, 32767 voxels)");
  }
  const Eigen::Isometry3d T = Pose({0, 0, -1});
  Eigen::Isometry3d bad = T;
  bad.translation().x() = std::numeric_limits<double>::quiet_NaN();
  LocalMap map({});
  EXPECT_THROW(map.InsertScan(bad, {}, {}, 100.0), std::invalid_argument);
}

// The corridor with every face in the middle of a voxel (walls at y = +-3.05, pillars at
// x = 5.05 + 20 k), so that a face's returns do not straddle a voxel boundary (where which of two
// voxels a return lands in depends on rounding at 1e-9 m, at any offset).
std::vector<Eigen::AlignedBox3d> MidVoxelCorridor(const Eigen::Vector3d& offset = Eigen::Vector3d::Zero()) {
  std::vector<Eigen::AlignedBox3d> boxes = {
      {Eigen::Vector3d(-10, -3.25, -5.05), Eigen::Vector3d(200, -3.05, 1.05)},
      {Eigen::Vector3d(-10, 3.05, -5.05), Eigen::Vector3d(200, 3.25, 1.05)}};
  for (double x = 5.05; x < 200; x += 20) {
    boxes.emplace_back(Eigen::Vector3d(x, 2.05, -5.05), Eigen::Vector3d(x + 1, 3.05, 1.05));
  }
  for (Eigen::AlignedBox3d& box : boxes) box.translate(offset);
  return boxes;
}

using VoxelIndex = std::array<long long, 3>;
// The map's occupied voxels as world voxel indices (voxel j spans [j, j + 1) x resolution), for
// a map whose world was translated by `offset`.
std::set<VoxelIndex> WorldVoxels(const LocalMap& map, const Eigen::Vector3d& center_I,
                                 const Eigen::Vector3d& offset) {
  std::set<VoxelIndex> out;
  const double res = map.params().resolution;
  for (const Eigen::Vector3d& v : map.OccupiedVoxels(center_I, 1000.0, offset)) {
    out.insert({std::llround(v.x() / res - 0.5), std::llround(v.y() / res - 0.5), std::llround(v.z() / res - 0.5)});
  }
  return out;
}

// How many voxels of `a` are not in `b`; each must touch (26-neighbourhood) a voxel of `b`.
std::size_t Unmatched(const std::set<VoxelIndex>& a, const std::set<VoxelIndex>& b) {
  std::size_t unmatched = 0;
  for (const VoxelIndex& v : a) {
    if (b.count(v) != 0) continue;
    ++unmatched;
    bool touches = false;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) touches = touches || b.count({v[0] + dx, v[1] + dy, v[2] + dz}) != 0;
    EXPECT_TRUE(touches) << v[0] << " " << v[1] << " " << v[2];
  }
  return unmatched;
}

// A flight down the corridor (0.5 m per scan, yawing: several window rebuilds and re-centrings)
// at the origin and translated by 1e4, 1e6 and 1e7 m: the same occupied voxels (OctoMap's keys
// reach +-3276.8 m: at the old world-frame keys every far return was dropped).
TEST(LocalMap, FarFromTheOriginTheMapIsTheSame) {
  std::vector<Eigen::Vector3d> offsets = testing::FarOffsets();
  for (const Eigen::Vector3d& offset : offsets) {
    LocalMap near({}), far({});
    const auto boxes = MidVoxelCorridor(), far_boxes = MidVoxelCorridor(offset);
    for (int k = 0; k < 40; ++k) {
      const Eigen::Vector3d p(0.5 * k, 0.3 * std::sin(0.1 * k), -1.0);
      const Eigen::Isometry3d T = Pose(p, 0.6 * std::sin(0.05 * k));
      const Eigen::Isometry3d T_far = Pose(p + offset, 0.6 * std::sin(0.05 * k));
      const auto scan = ScanBoxes(T, boxes);
      const auto far_scan = ScanBoxes(T_far, far_boxes);
      const LocalMapStats a = near.InsertScan(T, scan.points_L, scan.miss_directions_S, 100.0);
      const LocalMapStats b = far.InsertScan(T_far, far_scan.points_L, far_scan.miss_directions_S, 100.0);
      ASSERT_EQ(b.rejected(), 0u);
      ASSERT_GT(b.inserted, 1000u) << "offset " << offset.x() << " scan " << k;
      EXPECT_NEAR(double(a.inserted), double(b.inserted), 0.001 * a.inserted) << "scan " << k;
      EXPECT_NEAR(double(a.occupied_voxels), double(b.occupied_voxels), 0.001 * a.occupied_voxels);
      // The map frame follows the vehicle, a whole number of voxels from the world's origin.
      ASSERT_LE((far.map_origin_I() - T_far.translation()).norm(), 3.0);
      ASSERT_EQ(far.map_origin_index() - near.map_origin_index(),
                (offset / 0.1).array().round().cast<long long>().matrix());
      if (k % 10 == 9) {
        const std::set<VoxelIndex> va = WorldVoxels(near, p, Eigen::Vector3d::Zero());
        const std::set<VoxelIndex> vb = WorldVoxels(far, p + offset, offset);
        ASSERT_GT(va.size(), 5000u);
        EXPECT_LE(Unmatched(va, vb), va.size() / 1000) << "offset " << offset.x() << " scan " << k;
        EXPECT_LE(Unmatched(vb, va), va.size() / 1000) << "offset " << offset.x() << " scan " << k;
        // Queries in the world frame.
        for (std::size_t i = 0; i < far_scan.points_L.size(); i += 97) {
          if (far_scan.points_L[i].norm() > 14.0) continue;
          EXPECT_TRUE(far.IsOccupied(far_scan.PointI(i))) << "scan " << k << " return " << i;
        }
      }
    }
  }
}

// The case: a vehicle 3.3 km from the origin (beyond OctoMap's +-3276.8 m at 0.1 m),
// in a world at the origin and in one 1e6 m away.
TEST(LocalMap, AVehicle3p3KmFromTheOriginIsMapped) {
  for (const Eigen::Vector3d& world_offset : {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1e6, -4e5, -300)}) {
    const Eigen::Vector3d offset = world_offset + Eigen::Vector3d(3300.0, 0.0, 0.0);
    LocalMap map({});
    const auto boxes = MidVoxelCorridor(offset);
    const Eigen::Isometry3d T = Pose(offset + Eigen::Vector3d(0, 0, -1));
    const auto scan = ScanBoxes(T, boxes);
    const LocalMapStats stats = map.InsertScan(T, scan.points_L, scan.miss_directions_S, 100.0);
    EXPECT_EQ(stats.rejected(), 0u);
    EXPECT_GT(stats.inserted, 1000u);
    std::size_t checked = 0;
    for (std::size_t i = 0; i < scan.points_L.size(); ++i) {
      if (scan.points_L[i].norm() > 14.0) continue;
      ASSERT_TRUE(map.IsOccupied(scan.PointI(i))) << "return " << i;
      ++checked;
    }
    EXPECT_GT(checked, 1000u);
    EXPECT_FALSE(map.IsOccupied(offset + Eigen::Vector3d(3, 0, -1)));  // free corridor
    EXPECT_FALSE(map.OccupiedVoxels(T.translation(), 15.0).empty());
  }
}

// A jump far away (or a first scan far from the origin): the map re-centres before inserting,
// drops what is now out of the window, and inserts the new scan whole.
TEST(LocalMap, AJumpFarAwayRecentresBeforeInserting) {
  LocalMap map({});
  const Eigen::Isometry3d here = Pose({0, 0, -1});
  const auto scan = ScanBoxes(here, MidVoxelCorridor());
  map.InsertScan(here, scan.points_L, scan.miss_directions_S, 100.0);
  ASSERT_TRUE(map.IsOccupied(scan.PointI(0)));
  const Eigen::Vector3d jump(2e6, 3e5, 0.0);
  const Eigen::Isometry3d there = Pose(jump + Eigen::Vector3d(0, 0, -1));
  const auto far_scan = ScanBoxes(there, MidVoxelCorridor(jump));
  const LocalMapStats stats = map.InsertScan(there, far_scan.points_L, far_scan.miss_directions_S, 100.0);
  EXPECT_EQ(stats.rejected(), 0u);
  EXPECT_GT(stats.deleted, 1000u);  // the old corridor, out of the window
  EXPECT_FALSE(map.IsOccupied(scan.PointI(0)));
  EXPECT_TRUE(map.IsOccupied(far_scan.PointI(0)));
  EXPECT_EQ(map.Stats().occupied_voxels, stats.occupied_voxels);
}

// Returns that cannot be inserted are counted, not dropped silently.
TEST(LocalMap, NonFiniteReturnsAreCountedAndNotInserted) {
  LocalMap map({});
  const Eigen::Isometry3d T = Pose({0, 0, -1});
  auto scan = ScanBoxes(T, MidVoxelCorridor());
  const LocalMapStats clean = LocalMap({}).InsertScan(T, scan.points_L, scan.miss_directions_S, 100.0);
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  scan.points_L.push_back(Eigen::Vector3f(nan, 0.0f, 0.0f));
  scan.points_L.push_back(Eigen::Vector3f(1.0f, inf, 0.0f));
  scan.points_L.push_back(Eigen::Vector3f(1.0f, 2.0f, -inf));
  const LocalMapStats stats = map.InsertScan(T, scan.points_L, scan.miss_directions_S, 100.0);
  EXPECT_EQ(stats.rejected_non_finite, 3u);
  EXPECT_EQ(stats.rejected_out_of_keys, 0u);
  EXPECT_EQ(stats.rejected(), 3u);
  EXPECT_EQ(stats.inserted, clean.inserted);
}

}  // namespace
}  // namespace hoverguard
