// "ac_avoid" per control tick (Evaluate + Step) and per perception update (Deliver of a full
// 16 x 1800 scan, 28 800 returns) (the baselines issue's target: <= 20 us per tick). Scene: a
// 10 m x 10 m room (four walls) with 50 vertical trunks, the vehicle off-centre, so every ray has
// a return and the faces of layers 1-3 all hold data; the stick pushes into a wall at 2 m/s so the
// slides, back-away and accel limit all run.
#include <cmath>
#include <memory>
#include <random>

#include <benchmark/benchmark.h>

#include "control/ac_avoid_law.h"
#include "tests/control/law_scenes.h"

namespace hoverguard {
namespace {

using law_scenes::Scene;

const Scene& Room() {
  static const Scene scene = [] {
    Scene s;
    s.name = "room with trunks";
    s.walls = {{Eigen::Vector3d::UnitX(), -5.0}, {-Eigen::Vector3d::UnitX(), -5.0},
               {Eigen::Vector3d::UnitY(), -5.0}, {-Eigen::Vector3d::UnitY(), -5.0}};
    std::mt19937_64 rng(16);
    std::uniform_real_distribution<double> xy(-4.5, 4.5), r(0.1, 0.3);
    while (s.trunks.size() < 50) {
      const Eigen::Vector2d c(xy(rng), xy(rng));
      if (c.norm() > 1.5) s.trunks.push_back({c, r(rng)});
    }
    return s;
  }();
  return scene;
}

const Eigen::Vector3d kPosition(1.0, 0.5, -2.0);

PerceivedObstacles Scan() {
  PerceivedObstacles o;
  o.returns = Room().Scan(kPosition, 0.3, 40.0);
  return o;
}

LawPlatform Platform() {
  LawPlatform p;
  p.sensing_range = 40.0;
  return p;
}

void BM_AcAvoidDeliverFullScan(benchmark::State& bench) {
  const std::unique_ptr<AvoidanceLaw> law = MakeAcAvoidLaw(Platform(), LawParameters("ac_avoid", {}));
  const PerceivedObstacles scan = Scan();
  LawVehicleState vehicle;
  vehicle.p_I = kPosition;
  std::unique_ptr<AvoidanceLawState> state = law->Initial(vehicle);
  for (auto _ : bench) {
    vehicle.t += 0.1;
    law->Deliver(*state, scan, vehicle);
    benchmark::ClobberMemory();
  }
  bench.counters["returns"] = static_cast<double>(scan.returns.points_L.size());
}
BENCHMARK(BM_AcAvoidDeliverFullScan)->Unit(benchmark::kMicrosecond);

void BM_AcAvoidControlTick(benchmark::State& bench) {
  const LawPlatform platform = Platform();
  const std::unique_ptr<AvoidanceLaw> law = MakeAcAvoidLaw(platform, LawParameters("ac_avoid", {}));
  LawVehicleState vehicle;
  vehicle.p_I = kPosition;
  std::unique_ptr<AvoidanceLawState> state = law->Initial(vehicle);
  law->Deliver(*state, Scan(), vehicle);
  const std::unique_ptr<AvoidanceLawState> start = state->Clone();
  const Eigen::Vector3d stick(2.0, 0.0, 0.0);
  int planes = 0, ticks = 0;
  for (auto _ : bench) {
    if (++ticks == 400) {  // stay within the faces' 1 s lifetime
      state = start->Clone();
      vehicle.t = 0.0;
      ticks = 0;
    }
    const LawOutput out = law->Evaluate(*state, stick, vehicle);
    law->Step(*state, stick, vehicle, out, platform.dt_control);
    vehicle.t += platform.dt_control;
    planes = out.planes;
    benchmark::DoNotOptimize(out);
  }
  bench.counters["obstacles"] = planes;
}
BENCHMARK(BM_AcAvoidControlTick)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace hoverguard

BENCHMARK_MAIN();
