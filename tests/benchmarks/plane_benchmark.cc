// Plane extraction + tracking per update with 50 trunks within range (the sensing issue's
// target: <= 2 ms per update on one core). Scene: 50 vertical trunks (r = 0.15-0.4 m) within
// 1.5-10 m of a 5 m path, scanned by a level 16 x 1800 lidar (2 cm range noise) at 20 poses
// along it and voxelised at 0.1 m, as LocalMap::OccupiedVoxels returns them. Counters give the
// per-stage breakdown (crop, clustering, contacts + fits, merge) from PlaneExtractionStats.
#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "sensing/plane_extraction.h"
#include "sensing/plane_tracker.h"
#include "tests/sensing/analytic_scene.h"

namespace hoverguard {
namespace {

using Eigen::Vector3d;
using testing::Trunk;

struct Data {
  std::vector<Vector3d> poses;
  std::vector<std::vector<Vector3d>> voxels;
};

const Data& Forest() {
  static const Data data = [] {
    std::mt19937_64 rng(21);
    std::uniform_real_distribution<double> x(-3.0, 8.0), y(-10.0, 10.0), r(0.15, 0.4);
    std::vector<Trunk> trunks;
    while (trunks.size() < 50) {
      const Trunk t{Vector3d(x(rng), y(rng), 0.0), r(rng)};
      bool ok = std::abs(t.c.y()) > 1.5 + t.r;  // the path along x stays clear
      for (const Trunk& o : trunks) ok = ok && (o.c - t.c).norm() > o.r + t.r + 0.8;
      // Within range of every pose: 1.5-10 m from the segment x in [0, 5].
      const double dx = std::max({0.0, -t.c.x(), t.c.x() - 5.0});
      ok = ok && std::hypot(dx, t.c.y()) < 9.5;
      if (ok) trunks.push_back(t);
    }
    Data d;
    for (int k = 0; k < 20; ++k) {
      d.poses.emplace_back(0.25 * k, 0.0, 0.0);
      d.voxels.push_back(testing::ScanVoxels(d.poses.back(), trunks, {}, rng));
    }
    return d;
  }();
  return data;
}

void Run(benchmark::State& state, ClusteringMethod method, bool track) {
  const Data& data = Forest();
  PlaneExtractionParams params;
  params.clustering = method;
  PlaneExtractor extractor(params);
  PlaneTracker tracker({});
  PlaneTrackerState tracks;
  std::size_t k = 0;
  double crop = 0, cluster = 0, fit = 0, merge = 0, planes = 0, points = 0, n = 0;
  for (auto _ : state) {
    const PlaneExtractionResult r = extractor.Extract(data.voxels[k], data.poses[k]);
    if (track) {
      PlaneTrackerOutput out = tracker.Update(tracks, r.planes, data.poses[k]);
      tracks = std::move(out.state);
      benchmark::DoNotOptimize(out.planes.data());
    }
    crop += r.stats.crop_ms;
    cluster += r.stats.cluster_ms;
    fit += r.stats.fit_ms;
    merge += r.stats.merge_ms;
    planes += r.stats.planes;
    points += r.stats.cropped_points;
    n += 1;
    k = (k + 1) % data.voxels.size();
  }
  state.counters["crop_ms"] = crop / n;
  state.counters["cluster_ms"] = cluster / n;
  state.counters["fit_ms"] = fit / n;
  state.counters["merge_ms"] = merge / n;
  state.counters["planes"] = planes / n;
  state.counters["points"] = points / n;
}

void BM_ExtractAndTrack50Trunks(benchmark::State& state) { Run(state, ClusteringMethod::kVoxelGrid, true); }
BENCHMARK(BM_ExtractAndTrack50Trunks)->Unit(benchmark::kMillisecond);

void BM_Extract50Trunks(benchmark::State& state) { Run(state, ClusteringMethod::kVoxelGrid, false); }
BENCHMARK(BM_Extract50Trunks)->Unit(benchmark::kMillisecond);

void BM_Extract50TrunksPclEuclidean(benchmark::State& state) {
  Run(state, ClusteringMethod::kPclEuclidean, false);
}
BENCHMARK(BM_Extract50TrunksPclEuclidean)->Unit(benchmark::kMillisecond);

// Tracking alone: 50 measured planes against 50 tracks.
void BM_Track50Planes(benchmark::State& state) {
  const Data& data = Forest();
  PlaneExtractor extractor({});
  std::vector<std::vector<ExtractedPlane>> measured;
  for (std::size_t k = 0; k < data.voxels.size(); ++k) {
    measured.push_back(extractor.Extract(data.voxels[k], data.poses[k]).planes);
  }
  PlaneTracker tracker({});
  PlaneTrackerState tracks;
  std::size_t k = 0;
  for (auto _ : state) {
    PlaneTrackerOutput out = tracker.Update(tracks, measured[k], data.poses[k]);
    tracks = std::move(out.state);
    benchmark::DoNotOptimize(out.planes.data());
    k = (k + 1) % measured.size();
  }
  state.counters["planes"] = static_cast<double>(measured[0].size());
}
BENCHMARK(BM_Track50Planes)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace hoverguard

BENCHMARK_MAIN();
