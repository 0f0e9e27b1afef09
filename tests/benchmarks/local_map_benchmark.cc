// The local map against OctoMap's plain insertPointCloud on the same 16x1800 scans at 0.1 m.
// Scene: 500 square pillars (0.5 m, 8 m tall) at 0.05 per m^2 over 100 x 100 m and the ground,
// scanned analytically along a 20 m path (tests/sensing/synthetic_scan.h). The target:
// LocalMap::InsertScan at least 20x faster per scan, losing no obstacle within d*. The same scans
// in a lidar's per-ray layout (LidarScan) for the overload that caches each ray's range-image bin.
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>
#include <octomap/OcTree.h>

#include "sensing/local_map.h"
#include "tests/sensing/synthetic_scan.h"

namespace hoverguard {
namespace {

struct Scans {
  std::vector<Eigen::Isometry3d> poses;
  std::vector<testing::SyntheticScan> scans;
  std::vector<Eigen::Vector3f> directions_S;  // ray order of LidarScan: column * beams + beam
  std::vector<LidarScan> lidar_scans;         // the same rays as `scans`
};

// ScanBoxes' rays (same directions, same ranges) as a LidarScan: kHit or kMiss per ray.
LidarScan PerRayScan(const Eigen::Isometry3d& T_IS, const std::vector<Eigen::AlignedBox3d>& boxes, int beams,
                     int columns, double half_fov_deg, double max_range, std::vector<Eigen::Vector3f>* directions_S) {
  LidarScan scan;
  scan.Resize(beams, columns);
  scan.T_IS = T_IS;
  directions_S->resize(scan.size());
  const Eigen::Vector3d o = T_IS.translation();
  for (int c = 0; c < columns; ++c) {
    const double azimuth = (-180.0 + 360.0 * (c + 0.5) / columns) * M_PI / 180.0;
    for (int b = 0; b < beams; ++b) {
      const double elevation = (-half_fov_deg + 2.0 * half_fov_deg * b / (beams - 1)) * M_PI / 180.0;
      const Eigen::Vector3d d_S(std::cos(elevation) * std::cos(azimuth),
                                std::cos(elevation) * std::sin(azimuth), -std::sin(elevation));
      const Eigen::Vector3d d_I = T_IS.linear() * d_S;
      double t = std::numeric_limits<double>::infinity();
      for (const Eigen::AlignedBox3d& box : boxes) t = std::min(t, testing::RayBox(o, d_I, box));
      const std::size_t i = scan.Index(b, c);
      (*directions_S)[i] = d_S.cast<float>();
      scan.true_range[i] = static_cast<float>(t);
      scan.object_id[i] = -1;
      if (t <= max_range) {
        scan.status[i] = ReturnStatus::kHit;
        scan.range[i] = static_cast<float>(t);
        scan.points_S[i] = (t * d_S).cast<float>();
        scan.points_L[i] = (t * d_I).cast<float>();
        ++scan.return_count;
      } else {
        scan.status[i] = ReturnStatus::kMiss;
        scan.range[i] = std::numeric_limits<float>::quiet_NaN();
        scan.points_S[i] = scan.points_L[i] = Eigen::Vector3f::Constant(scan.range[i]);
      }
    }
  }
  return scan;
}

const Scans& ForestScans() {
  static const Scans scans = [] {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-50.0, 50.0);
    std::vector<Eigen::AlignedBox3d> boxes = {
        {Eigen::Vector3d(-60, -60, 0), Eigen::Vector3d(60, 60, 0.5)}};  // ground, z down
    while (boxes.size() < 501) {
      const Eigen::Vector3d c(u(rng), u(rng), 0.0);
      if (c.head<2>().norm() < 4.0) continue;  // keep the path clear
      boxes.emplace_back(c + Eigen::Vector3d(-0.25, -0.25, -8.0), c + Eigen::Vector3d(0.25, 0.25, 0.0));
    }
    Scans out;
    for (int k = 0; k < 20; ++k) {
      Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
      T.translate(Eigen::Vector3d(0.1 * k, 0.0, -1.5));
      out.poses.push_back(T);
      out.scans.push_back(testing::ScanBoxes(T, boxes, 16, 1800, 15.0, 100.0));
      out.lidar_scans.push_back(PerRayScan(T, boxes, 16, 1800, 15.0, 100.0, &out.directions_S));
    }
    return out;
  }();
  return scans;
}

void BM_OctomapInsertPointCloud(benchmark::State& state) {
  const Scans& data = ForestScans();
  octomap::OcTree tree(0.1);
  std::vector<octomap::Pointcloud> clouds(data.scans.size());
  for (std::size_t k = 0; k < data.scans.size(); ++k) {
    for (std::size_t i = 0; i < data.scans[k].points_L.size(); ++i) {
      const Eigen::Vector3d p = data.scans[k].PointI(i);
      clouds[k].push_back(p.x(), p.y(), p.z());
    }
  }
  std::size_t k = 0;
  for (auto _ : state) {
    const Eigen::Vector3d o = data.poses[k].translation();
    tree.insertPointCloud(clouds[k], octomap::point3d(o.x(), o.y(), o.z()));
    k = (k + 1) % clouds.size();
  }
  state.counters["points"] = static_cast<double>(clouds[0].size());
}
BENCHMARK(BM_OctomapInsertPointCloud)->Unit(benchmark::kMillisecond);

void BM_LocalMapInsertScan(benchmark::State& state) {
  const Scans& data = ForestScans();
  LocalMap map({});
  std::size_t k = 0;
  for (auto _ : state) {
    const auto& scan = data.scans[k];
    benchmark::DoNotOptimize(map.InsertScan(data.poses[k], scan.points_L, scan.miss_directions_S, 100.0));
    k = (k + 1) % data.scans.size();
  }
  state.counters["voxels"] = static_cast<double>(map.Stats().occupied_voxels);
}
BENCHMARK(BM_LocalMapInsertScan)->Unit(benchmark::kMillisecond);

void BM_LocalMapInsertLidarScan(benchmark::State& state) {
  const Scans& data = ForestScans();
  LocalMap map({});
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(map.InsertScan(data.lidar_scans[k], data.directions_S, 100.0));
    k = (k + 1) % data.lidar_scans.size();
  }
  state.counters["voxels"] = static_cast<double>(map.Stats().occupied_voxels);
}
BENCHMARK(BM_LocalMapInsertLidarScan)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace hoverguard

BENCHMARK_MAIN();
