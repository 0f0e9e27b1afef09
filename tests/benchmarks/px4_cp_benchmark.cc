// Speed of the PX4 Collision Prevention laws (issue 16: <= 20 us per control tick with a full
// 16 x 1800 scan's bins): one control tick (Evaluate + Step) of px4_cp and px4_cp_velocity with
// all 72 bins filled from a scan, and Deliver() of a full scan (28 800 returns) into the bins.
#include <benchmark/benchmark.h>

#include <memory>

#include "control/px4_cp_law.h"
#include "control/px4_cp_velocity_law.h"
#include "tests/control/law_scenes.h"

namespace hoverguard {
namespace {

// A 20 m x 20 m room (walls x, y = +-10) seen from (3, 4): every one of the 28 800 rays returns.
law_scenes::Scene Room() {
  return {"room",
          {{-Eigen::Vector3d::UnitX(), -10.0},
           {Eigen::Vector3d::UnitX(), -10.0},
           {-Eigen::Vector3d::UnitY(), -10.0},
           {Eigen::Vector3d::UnitY(), -10.0}},
          {}};
}

struct Setup {
  LawVehicleState vehicle;
  PerceivedObstacles obstacles;
  Setup() {
    vehicle.p_I = Eigen::Vector3d(3.0, 4.0, -2.0);
    vehicle.xdot_I = Eigen::Vector3d(2.0, 1.0, 0.0);
    obstacles.returns = Room().Scan(vehicle.p_I, 0.5, 40.0);
  }
};

std::unique_ptr<AvoidanceLaw> MakeLaw(bool velocity) {
  LawPlatform platform;
  return velocity ? MakePx4CpVelocityLaw(platform, LawParameters("avoidance.px4_cp_velocity", {}))
                  : MakePx4CpLaw(platform, LawParameters("avoidance.px4_cp", {}));
}

void Tick(benchmark::State& state, bool velocity) {
  const Setup setup;
  const auto law = MakeLaw(velocity);
  LawVehicleState vehicle = setup.vehicle;
  auto law_state = law->Initial(vehicle);
  law->Deliver(*law_state, setup.obstacles, vehicle);
  const Eigen::Vector3d stick(5.0, 3.0, 0.0);
  for (auto _ : state) {
    const LawOutput out = law->Evaluate(*law_state, stick, vehicle);
    law->Step(*law_state, stick, vehicle, out, 2e-3);
    benchmark::DoNotOptimize(out);
  }
  state.counters["planes"] = law->Evaluate(*law_state, stick, vehicle).planes;
}
void BM_Px4CpTick(benchmark::State& state) { Tick(state, false); }
void BM_Px4CpVelocityTick(benchmark::State& state) { Tick(state, true); }
BENCHMARK(BM_Px4CpTick);
BENCHMARK(BM_Px4CpVelocityTick);

void BM_Px4CpDeliverFullScan(benchmark::State& state) {
  const Setup setup;
  const auto law = MakeLaw(false);
  auto law_state = law->Initial(setup.vehicle);
  for (auto _ : state) {
    law->Deliver(*law_state, setup.obstacles, setup.vehicle);
    benchmark::ClobberMemory();
  }
  state.counters["returns"] = static_cast<double>(setup.obstacles.returns.points_L.size());
}
BENCHMARK(BM_Px4CpDeliverFullScan);

}  // namespace
}  // namespace hoverguard

BENCHMARK_MAIN();
