// Speed of the ground truth (src/validation/ground_truth.h): one query per iteration.
//   Forest: 150 trunks from MakeCylinder (r 0.15-0.4 m, 12 m tall, 16 facets) on a 100 m x 100 m
//           ground, the vehicle anywhere 1-10 m above the ground between them.
//   Sphere mesh: a geodesic sphere of radius 5 m, subdivisions 6 (81,920 triangles) and
//           7 (327,680), the vehicle 0.05-3 m from its surface.
//   Building: what an IFC export loaded with `split: file` gives: ONE object of 3,000 wall and
//           slab boxes (36,000 triangles) overlapping at their ends, every face with its own
//           vertices jittered by 1e-7 m; 3,000 components for the judge. The vehicle anywhere
//           inside the 10-storey block (rooms, walls, slabs).
// Clearance with radius 3 m (d* plus a margin) and 10 m; sphere (r 0.35 m) and capsule
// (Capsule(0.25, 0.2, kZ), random attitudes) collide; the swept capsule of a 20 m/s, 10 ms step.
// The query poses are 1024 independent random ones (every query starts from cold caches: the
// worst case) except in *AlongPath, which follows a flight at 20 m/s queried every 1 ms (2 cm
// apart: what a simulation asks).
#include <cmath>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "src/validation/ground_truth.h"
#include "src/world/generators.h"
#include "src/world/primitives.h"

namespace hoverguard {
namespace {

constexpr int kQueries = 1024;  // distinct query poses, cycled

struct Scene {
  WorldModel world;
  std::unique_ptr<GroundTruth> truth;
  std::vector<Eigen::Vector3d> points;
  std::vector<Eigen::Quaterniond> attitudes;
  std::vector<Eigen::Vector3d> steps;  // 20 m/s over 10 ms, random directions
  std::vector<Eigen::Vector3d> path;   // 2 cm apart
};

Eigen::Vector3d RandomUnit(std::mt19937_64& rng) {
  Eigen::Vector3d u;
  do {
    u = Eigen::Vector3d(Uniform(rng, -1, 1), Uniform(rng, -1, 1), Uniform(rng, -1, 1));
  } while (u.norm() > 1.0 || u.norm() < 1e-3);
  return u.normalized();
}

void AddPoses(Scene& scene, std::mt19937_64& rng) {
  for (int i = 0; i < kQueries; ++i) {
    scene.attitudes.emplace_back(Eigen::AngleAxisd(Uniform(rng, 0, M_PI), RandomUnit(rng)));
    scene.steps.push_back(0.2 * RandomUnit(rng));
  }
}

const Scene& Forest() {
  static const Scene scene = [] {
    Scene s;
    std::mt19937_64 rng(2024);
    s.world.objects.push_back(MakeGroundPlane("ground", 0.0, 100.0));
    for (int k = 0; k < 150; ++k) {
      Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
      pose.translation() = Eigen::Vector3d(Uniform(rng, -48, 48), Uniform(rng, -48, 48), -6.0);
      s.world.objects.push_back(
          MakeCylinder("trunk/" + std::to_string(k), pose, Uniform(rng, 0.15, 0.4), 12.0, 16));
    }
    for (std::size_t i = 0; i < s.world.objects.size(); ++i) s.world.objects[i].id = static_cast<int>(i);
    s.truth = std::make_unique<GroundTruth>(s.world);
    for (int i = 0; i < kQueries; ++i) {
      s.points.emplace_back(Uniform(rng, -45, 45), Uniform(rng, -45, 45), Uniform(rng, -10, -1));
    }
    AddPoses(s, rng);
    // Back and forth across the forest 4 m above the ground, drifting sideways.
    for (int k = 0; k < 40000; ++k) {
      const double along = 0.02 * k;
      const double x = std::fmod(along, 180.0) < 90.0 ? -45 + std::fmod(along, 90.0) : 45 - std::fmod(along, 90.0);
      s.path.emplace_back(x, -40 + 0.001 * along, -4.0 + std::sin(0.05 * along));
    }
    return s;
  }();
  return scene;
}

const Scene& SphereMesh(int subdivisions) {
  auto make = [](int sub) {
    Scene s;
    std::mt19937_64 rng(99 + sub);
    s.world.objects.push_back(MakeSphere("ball", Eigen::Vector3d(0, 0, -10), 5.0, sub));
    s.truth = std::make_unique<GroundTruth>(s.world);
    for (int i = 0; i < kQueries; ++i) {
      s.points.push_back(Eigen::Vector3d(0, 0, -10) + (5.0 + Uniform(rng, 0.05, 3.0)) * RandomUnit(rng));
    }
    AddPoses(s, rng);
    // Around the sphere 1 m above its surface, the orbit tilting slowly.
    for (int k = 0; k < 40000; ++k) {
      const double a = 0.02 * k / 6.0, b = 0.6 * std::sin(0.0003 * k);
      s.path.push_back(Eigen::Vector3d(0, 0, -10) +
                       6.0 * Eigen::Vector3d(std::cos(a) * std::cos(b), std::sin(a) * std::cos(b), std::sin(b)));
    }
    return s;
  };
  static const Scene six = make(6);
  static const Scene seven = make(7);
  return subdivisions == 6 ? six : seven;
}

// Flat-shaded, jittered box faces, appended to one mesh.
void AddSoupBox(TriangleMesh& mesh, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, std::mt19937_64& rng) {
  for (int k = 0; k < 3; ++k) {
    const int u = (k + 1) % 3, v = (k + 2) % 3;
    for (int side = 0; side < 2; ++side) {
      int ids[4];
      const double cu[4] = {lo[u], hi[u], hi[u], lo[u]}, cv[4] = {lo[v], lo[v], hi[v], hi[v]};
      for (int c = 0; c < 4; ++c) {
        Eigen::Vector3d x;
        x[k] = side ? hi[k] : lo[k];
        x[u] = cu[c];
        x[v] = cv[c];
        for (int a = 0; a < 3; ++a) x[a] += Uniform(rng, -1e-7, 1e-7);
        ids[c] = static_cast<int>(mesh.vertices_I.size());
        mesh.vertices_I.push_back(x);
      }
      if (side) {
        mesh.triangles.emplace_back(ids[0], ids[1], ids[2]);
        mesh.triangles.emplace_back(ids[0], ids[2], ids[3]);
      } else {
        mesh.triangles.emplace_back(ids[0], ids[2], ids[1]);
        mesh.triangles.emplace_back(ids[0], ids[3], ids[2]);
      }
    }
  }
}

const Scene& Building() {
  static const Scene scene = [] {
    Scene s;
    std::mt19937_64 rng(7);
    WorldObject building;
    building.name = "building";
    // 10 storeys of 3 m; per storey a 10 x 10 grid of 6 m rooms: 1 slab and 2 walls per room
    // (300 boxes per storey), walls reaching 0.15 m into the slabs.
    for (int f = 0; f < 10; ++f) {
      const double z = -3.0 * f;
      for (int i = 0; i < 10; ++i) {
        for (int j = 0; j < 10; ++j) {
          const double x = 6.0 * i, y = 6.0 * j;
          AddSoupBox(building.mesh, {x - 0.1, y - 0.1, z - 0.3}, {x + 6.1, y + 6.1, z}, rng);
          AddSoupBox(building.mesh, {x - 0.1, y - 0.1, z - 3.15}, {x + 0.1, y + 6.1, z - 0.15}, rng);
          AddSoupBox(building.mesh, {x - 0.1, y - 0.1, z - 3.15}, {x + 6.1, y + 0.1, z - 0.15}, rng);
        }
      }
    }
    s.world.objects.push_back(building);
    s.truth = std::make_unique<GroundTruth>(s.world);
    for (int i = 0; i < kQueries; ++i) {
      s.points.emplace_back(Uniform(rng, 0, 60), Uniform(rng, 0, 60), Uniform(rng, -30, 0));
    }
    AddPoses(s, rng);
    // Along a corridor of rooms 1.5 m above a slab, weaving across the walls' line.
    for (int k = 0; k < 40000; ++k) {
      const double along = 0.02 * k;
      s.path.emplace_back(std::fmod(along, 60.0), 3.0 + 1.5 * std::sin(0.3 * along), -1.8 - 3.0 * ((k / 3000) % 10));
    }
    return s;
  }();
  return scene;
}

// Arg: 0 = forest, 1 = building, 6 or 7 = sphere mesh of that many subdivisions.
const Scene& SceneFor(const benchmark::State& state) {
  if (state.range(0) == 1) return Building();
  return state.range(0) == 0 ? Forest() : SphereMesh(static_cast<int>(state.range(0)));
}

void SetLabel(benchmark::State& state, const Scene& scene) {
  state.SetLabel(std::to_string(scene.truth->ObjectCount()) + " objects, " +
                 std::to_string(scene.truth->TriangleCount()) + " triangles");
}

void BM_Clearance(benchmark::State& state, double radius) {
  const Scene& scene = SceneFor(state);
  std::size_t i = 0;
  double candidates = 0, reported = 0;
  for (auto _ : state) {
    const ClearanceResult r = scene.truth->Clearance(scene.points[i++ % kQueries], radius);
    candidates += r.candidates_tested;
    reported += r.obstacles.size();
    benchmark::DoNotOptimize(r.min_clearance);
  }
  state.counters["candidates"] = benchmark::Counter(candidates, benchmark::Counter::kAvgIterations);
  state.counters["reported"] = benchmark::Counter(reported, benchmark::Counter::kAvgIterations);
  SetLabel(state, scene);
}
BENCHMARK_CAPTURE(BM_Clearance, radius_3m, 3.0)->Arg(0)->Arg(1)->Arg(6)->Arg(7)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Clearance, radius_10m, 10.0)->Arg(0)->Arg(1)->Arg(6)->Arg(7)->Unit(benchmark::kMicrosecond);

void BM_ClearanceAlongPath(benchmark::State& state) {
  const Scene& scene = SceneFor(state);
  std::size_t i = 0;
  for (auto _ : state) {
    const ClearanceResult r = scene.truth->Clearance(scene.path[i++ % scene.path.size()], 3.0);
    benchmark::DoNotOptimize(r.min_clearance);
  }
  SetLabel(state, scene);
}
BENCHMARK(BM_ClearanceAlongPath)->Arg(0)->Arg(1)->Arg(6)->Arg(7)->Unit(benchmark::kMicrosecond);

void BM_CollideAlongPath(benchmark::State& state, VehicleShape shape) {
  const Scene& scene = SceneFor(state);
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++;
    const CollisionCheck c = scene.truth->Collide(shape, scene.path[k % scene.path.size()],
                                                  scene.attitudes[k % kQueries]);
    benchmark::DoNotOptimize(c.collides);
  }
  SetLabel(state, scene);
}
BENCHMARK_CAPTURE(BM_CollideAlongPath, sphere, VehicleShape::Sphere(0.35))
    ->Arg(0)->Arg(1)->Arg(6)->Arg(7)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_CollideAlongPath, capsule, VehicleShape::Capsule(0.25, 0.2, BodyAxis::kZ))
    ->Arg(0)->Arg(1)->Arg(6)->Arg(7)->Unit(benchmark::kMicrosecond);

void BM_SweptCollideAlongPath(benchmark::State& state) {
  const Scene& scene = SceneFor(state);
  const VehicleShape shape = VehicleShape::Capsule(0.25, 0.2, BodyAxis::kZ);
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % (scene.path.size() - 1);
    const CollisionCheck c = scene.truth->SweptCollide(shape, scene.path[k], scene.path[k + 1]);
    benchmark::DoNotOptimize(c.collides);
  }
  SetLabel(state, scene);
}
BENCHMARK(BM_SweptCollideAlongPath)->Arg(0)->Arg(1)->Arg(6)->Arg(7)->Unit(benchmark::kMicrosecond);

void BM_Collide(benchmark::State& state, VehicleShape shape) {
  const Scene& scene = SceneFor(state);
  std::size_t i = 0;
  double hits = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % kQueries;
    const CollisionCheck c = scene.truth->Collide(shape, scene.points[k], scene.attitudes[k]);
    hits += c.collides;
    benchmark::DoNotOptimize(c.collides);
  }
  state.counters["hit_rate"] = benchmark::Counter(hits, benchmark::Counter::kAvgIterations);
  SetLabel(state, scene);
}
BENCHMARK_CAPTURE(BM_Collide, sphere, VehicleShape::Sphere(0.35))
    ->Arg(0)->Arg(1)->Arg(6)->Arg(7)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Collide, capsule, VehicleShape::Capsule(0.25, 0.2, BodyAxis::kZ))
    ->Arg(0)->Arg(1)->Arg(6)->Arg(7)->Unit(benchmark::kMicrosecond);

void BM_SweptCollide(benchmark::State& state) {
  const Scene& scene = SceneFor(state);
  const VehicleShape shape = VehicleShape::Capsule(0.25, 0.2, BodyAxis::kZ);
  std::size_t i = 0;
  double hits = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % kQueries;
    const CollisionCheck c = scene.truth->SweptCollide(shape, scene.points[k], scene.points[k] + scene.steps[k]);
    hits += c.collides;
    benchmark::DoNotOptimize(c.collides);
  }
  state.counters["hit_rate"] = benchmark::Counter(hits, benchmark::Counter::kAvgIterations);
  SetLabel(state, scene);
}
BENCHMARK(BM_SweptCollide)->Arg(0)->Arg(1)->Arg(6)->Arg(7)->Unit(benchmark::kMicrosecond);

// Building the ground truth (topology, BVHs, pseudonormals, broadphase) once per world.
void BM_Build(benchmark::State& state) {
  const Scene& scene = SceneFor(state);
  for (auto _ : state) {
    GroundTruth truth(scene.world);
    benchmark::DoNotOptimize(truth.TriangleCount());
  }
  SetLabel(state, scene);
}
BENCHMARK(BM_Build)->Arg(0)->Arg(1)->Arg(6)->Arg(7)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace hoverguard

BENCHMARK_MAIN();
