// Speed of whole missions (src/mission/mission_runner.h), one mission per iteration: the bundled
// default (worlds/missions/forest.yaml: 155 trunks on a ground plane, careless pilot 60 m north at
// 4 m/s) with the full stack (16x1800 lidar at 10 Hz, 0.1 m local map, plane extraction and
// tracking, controller at 500 Hz, dynamics and FCL validation at 1 kHz) and with oracle planes.
// Counters: real_time_factor (simulated / wall time) and ms per simulated second of each stage.
#include <string>

#include <benchmark/benchmark.h>

#include "src/mission/mission_loader.h"
#include "src/mission/mission_runner.h"
#include "src/world/world_loader.h"

namespace hoverguard {
namespace {

void RunForest(benchmark::State& state, PerceptionMode mode) {
  MissionConfig mission =
      LoadMission(std::string(HOVERGUARD_SOURCE_DIR) + "/worlds/missions/forest.yaml");
  mission.perception.mode = mode;
  const WorldModel world = LoadWorld(mission.world_file);
  double simulated = 0, wall_ms = 0, lidar = 0, map = 0, planes = 0, validation = 0, control = 0,
         dynamics = 0;
  for (auto _ : state) {
    const MissionResult r = RunMission(mission, world);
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

void BM_ForestFullStack(benchmark::State& state) { RunForest(state, PerceptionMode::kLidar); }
void BM_ForestOracle(benchmark::State& state) { RunForest(state, PerceptionMode::kOracle); }
BENCHMARK(BM_ForestFullStack)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ForestOracle)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace hoverguard

BENCHMARK_MAIN();
