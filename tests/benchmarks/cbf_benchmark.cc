// The CBF laws' control tick (Evaluate + Step) with 1..50 planes, the exact QP alone, the
// infeasible fallback, and Deliver() of an update carrying a full 16 x 1800 scan (28 800 points).
// Issue 16's budget: <= 20 us per tick with 50 planes.
//   ./build/tests/benchmarks/cbf_benchmark --benchmark_min_time=0.2
#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "control/cbf_composite_law.h"
#include "control/cbf_law.h"
#include "control/small_qp.h"
#include "tests/control/law_scenes.h"

namespace hoverguard {
namespace {

LawPlatform Platform() {
  LawPlatform platform;
  platform.vehicle_radius = 0.5;
  platform.sensing_range = 6.5;
  return platform;
}

// `count` trunks (radius 0.2 m) 1.5..6.5 m around the vehicle at (0, 0, -2): their tangent planes.
std::vector<Plane> ForestPlanes(int count) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI), range(1.7, 6.7);
  law_scenes::Scene forest;
  for (int i = 0; i < count; ++i) {
    const double a = angle(rng), r = range(rng);
    forest.trunks.push_back({{r * std::cos(a), r * std::sin(a)}, 0.2});
  }
  return forest.PlanesNear(Eigen::Vector3d(0.0, 0.0, -2.0), 1e3);
}

void Tick(benchmark::State& bm, const AvoidanceLaw& law, const std::vector<Plane>& planes,
          const Eigen::Vector3d& stick) {
  LawVehicleState vehicle;
  vehicle.p_I = Eigen::Vector3d(0.0, 0.0, -2.0);
  vehicle.xdot_I = stick;
  const std::unique_ptr<AvoidanceLawState> state = law.Initial(vehicle);
  PerceivedObstacles obstacles;
  obstacles.planes = planes;
  law.Deliver(*state, obstacles, vehicle);
  int intervening = 0;  // the vehicle stays put: the same planes and distances every tick
  for (auto _ : bm) {
    const LawOutput out = law.Evaluate(*state, stick, vehicle);
    law.Step(*state, stick, vehicle, out, 2e-3);
    intervening += out.intervening;
    benchmark::DoNotOptimize(out.reference.xdot.data());
  }
  bm.counters["planes"] = static_cast<double>(planes.size());
  bm.counters["intervening"] = benchmark::Counter(intervening, benchmark::Counter::kAvgIterations);
}

void BM_CbfTick(benchmark::State& bm) {
  const auto law = MakeCbfLaw(Platform(), LawParameters("avoidance.cbf", {}));
  Tick(bm, *law, ForestPlanes(static_cast<int>(bm.range(0))), Eigen::Vector3d(3.0, 0.5, 0.0));
}
BENCHMARK(BM_CbfTick)->Arg(1)->Arg(10)->Arg(50);

void BM_CbfCompositeTick(benchmark::State& bm) {
  const auto law = MakeCbfCompositeLaw(Platform(), LawParameters("avoidance.cbf_composite", {}));
  Tick(bm, *law, ForestPlanes(static_cast<int>(bm.range(0))), Eigen::Vector3d(3.0, 0.5, 0.0));
}
BENCHMARK(BM_CbfCompositeTick)->Arg(1)->Arg(10)->Arg(50);

// The QP alone, and the infeasible case (a 1.6 m d_s in a 3 m corridor among 48 trunk planes):
// the failed solve plus the 4-unknown fallback.
void BM_CbfSolve(benchmark::State& bm) {
  const bool infeasible = bm.range(0) != 0;
  CbfLawParams params;
  params.d_s = infeasible ? 1.6 : 1.0;
  const CbfLaw law(Platform(), params);
  std::vector<Plane> planes = ForestPlanes(48);
  planes.push_back({1000, -Eigen::Vector3d::UnitY(), -1.5});
  planes.push_back({1001, Eigen::Vector3d::UnitY(), -1.5});
  const Eigen::Vector3d p(0.0, 0.0, -2.0), stick(3.0, 0.5, 0.0);
  SmallQpStatus status = SmallQpStatus::kOptimal;
  int active = 0;
  for (auto _ : bm) {
    const CbfSolution s = law.Solve(planes, p, stick);
    status = s.status;
    active = s.active_planes;
    benchmark::DoNotOptimize(s.u.data());
  }
  bm.counters["infeasible"] = status == SmallQpStatus::kInfeasible;
  bm.counters["active_planes"] = active;
}
BENCHMARK(BM_CbfSolve)->Arg(0)->Arg(1);

// Deliver() of an update with 50 planes and a full scan's returns (the CBF laws read planes only).
void BM_CbfDeliverFullScan(benchmark::State& bm) {
  const auto law = MakeCbfLaw(Platform(), LawParameters("avoidance.cbf", {}));
  LawVehicleState vehicle;
  vehicle.p_I = Eigen::Vector3d(5.0, 6.0, -2.0);
  const std::unique_ptr<AvoidanceLawState> state = law->Initial(vehicle);
  PerceivedObstacles obstacles;
  obstacles.planes = ForestPlanes(50);
  law_scenes::Scene room = law_scenes::InsideCorner();
  room.walls.push_back({Eigen::Vector3d::UnitX(), -10.0});
  room.walls.push_back({Eigen::Vector3d::UnitY(), -10.0});
  obstacles.returns = room.Scan(vehicle.p_I, 0.5, 40.0);
  for (auto _ : bm) {
    law->Deliver(*state, obstacles, vehicle);
    benchmark::ClobberMemory();
  }
  bm.counters["points"] = static_cast<double>(obstacles.returns.points_L.size());
}
BENCHMARK(BM_CbfDeliverFullScan);

}  // namespace
}  // namespace hoverguard

BENCHMARK_MAIN();
