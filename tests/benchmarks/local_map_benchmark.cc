// The local map against OctoMap's plain insertPointCloud on the same 16x1800 scans at 0.1 m.
// Scene: 500 square pillars (0.5 m, 8 m tall) at 0.05 per m^2 over 100 x 100 m and the ground,
// scanned analytically along a 20 m path (tests/sensing/synthetic_scan.h). The target:
// LocalMap::InsertScan at least 20x faster per scan, losing no obstacle within d*.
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
};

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
    for (const Eigen::Vector3f& p : data.scans[k].points_I) clouds[k].push_back(p.x(), p.y(), p.z());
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
    benchmark::DoNotOptimize(map.InsertScan(data.poses[k], scan.points_I, scan.miss_directions_S, 100.0));
    k = (k + 1) % data.scans.size();
  }
  state.counters["voxels"] = static_cast<double>(map.Stats().occupied_voxels);
}
BENCHMARK(BM_LocalMapInsertScan)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace hoverguard

BENCHMARK_MAIN();
