// Speed of whole missions (src/mission/mission_runner.h), one mission per iteration: the bundled
// default (worlds/missions/forest.yaml: 155 trunks on a ground plane, careless pilot 60 m north at
// 4 m/s) with the full stack (16x1800 lidar at 10 Hz, 0.1 m local map, plane extraction and
// tracking, controller at 500 Hz, dynamics and FCL validation at 1 kHz) and with oracle planes.
// Counters: real_time_factor (simulated / wall time) and ms per simulated second of each stage.
// BM_ForestLidarAlongMission: the lidar stage alone, the same scans back to back (see there).
// The *Untimed variants fly as batches and sweeps do, without the loop's stage timing
// (MissionRunOptions::time_stages: ~3.6 clock reads per dynamics step); their dynamics, control
// and validation counters are nan (not measured).
#include <chrono>
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "sensing/lidar.h"

#include "src/mission/mission_loader.h"
#include "src/mission/mission_runner.h"
#include "src/world/generators.h"
#include "src/world/world_loader.h"

namespace hoverguard {
namespace {

void RunForest(benchmark::State& state, PerceptionMode mode, bool time_stages) {
  MissionConfig mission =
      LoadMission(std::string(HOVERGUARD_SOURCE_DIR) + "/worlds/missions/forest.yaml");
  mission.perception.mode = mode;
  const WorldModel world = LoadWorld(mission.world_file);
  MissionRunOptions options;
  options.time_stages = time_stages;
  double simulated = 0, wall_ms = 0, lidar = 0, map = 0, planes = 0, validation = 0, control = 0,
         dynamics = 0;
  for (auto _ : state) {
    const MissionResult r = RunMission(mission, world, options);
    simulated += r.duration;
    wall_ms += r.timing.total_ms;
    lidar += r.timing.lidar_ms;
    map += r.timing.map_ms;
    planes += r.timing.planes_ms;
    validation += r.timing.validation_ms;
    control += r.timing.control_ms;
    dynamics += r.timing.dynamics_ms;
    benchmark::DoNotOptimize(r.min_clearance_m);
  }
  state.counters["real_time_factor"] = 1000.0 * simulated / wall_ms;
  state.counters["lidar_ms_per_s"] = lidar / simulated;
  state.counters["map_ms_per_s"] = map / simulated;
  state.counters["planes_ms_per_s"] = planes / simulated;
  state.counters["validation_ms_per_s"] = validation / simulated;
  state.counters["control_ms_per_s"] = control / simulated;
  state.counters["dynamics_ms_per_s"] = dynamics / simulated;
}

// The poses of a mission's perception updates.
class PoseRecorder : public RunObserver {
 public:
  struct Pose {
    double t;
    Eigen::Vector3d p_I;
    Eigen::Quaterniond q_IB;
  };
  void OnPerception(const PerceptionEvent& e) override { poses.push_back({e.t, e.body.p_I, e.body.q_IB}); }
  std::vector<Pose> poses;
};

// The default mission's lidar stage without the rest of the loop: its lidar (config and noise
// stream) casting the scans of its flight, recorded once, back to back. ms_per_scan against
// BM_ForestFullStack's lidar_ms_per_s / 10 (10 Hz) is what the mission adds to its scans (the
// map and the planes between two scans evict the scene from the caches).
void BM_ForestLidarAlongMission(benchmark::State& state) {
  const MissionConfig mission =
      LoadMission(std::string(HOVERGUARD_SOURCE_DIR) + "/worlds/missions/forest.yaml");
  const WorldModel world = LoadWorld(mission.world_file);
  const PreparedWorld prepared(world);
  PoseRecorder recorder;
  MissionRunOptions options;
  options.observers = {&recorder};
  RunMission(mission, prepared, options);
  const EmbreeScene& scene = prepared.scene();  // the one the mission cast its scans in
  const Lidar lidar(mission.perception.lidar);
  std::mt19937_64 rng(DeriveSeed(mission.seed, 1));
  LidarScan scan;
  double returns = 0, wall_ms = 0;
  long scans = 0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    for (const PoseRecorder::Pose& pose : recorder.poses) {
      lidar.Scan(scene, pose.p_I, pose.q_IB, pose.t, rng, &scan);
      returns += static_cast<double>(scan.return_count);
      benchmark::DoNotOptimize(scan.points_L.data());
    }
    wall_ms += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    scans += static_cast<long>(recorder.poses.size());
  }
  state.counters["ms_per_scan"] = wall_ms / static_cast<double>(scans);
  state.counters["returns_per_scan"] = returns / static_cast<double>(scans);
}

void BM_ForestFullStack(benchmark::State& state) { RunForest(state, PerceptionMode::kLidar, true); }
void BM_ForestOracle(benchmark::State& state) { RunForest(state, PerceptionMode::kOracle, true); }
void BM_ForestFullStackUntimed(benchmark::State& state) { RunForest(state, PerceptionMode::kLidar, false); }
void BM_ForestOracleUntimed(benchmark::State& state) { RunForest(state, PerceptionMode::kOracle, false); }
BENCHMARK(BM_ForestFullStack)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ForestOracle)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ForestFullStackUntimed)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ForestOracleUntimed)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ForestLidarAlongMission)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace hoverguard

BENCHMARK_MAIN();
