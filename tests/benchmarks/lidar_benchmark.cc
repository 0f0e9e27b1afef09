// Speed of the lidar: a 16 x 1800 scan of a forest by Lidar::Scan, side by side with bare Embree
// loops casting the same rays from the same scene (one ray at a time, 8- and 16-wide packets,
// rtcIntersect1M streams), and the BVH build. The target: the scan within 1.5x of the
// bare loop. "rays" is the rate in rays per second (Mrays/s: read the M).
//
// The forest: 0.1 trees/m^2 over 100 x 100 m (1000 MakeCylinder trunks, radius 0.15-0.4 m, 10 m
// tall, 32 facets) on a 200 m ground plane, 128 k triangles; the sensor 1.5 m above the ground
// at the centre, body level. BM_LidarScan16WorldsForest scans worlds/forest.yaml instead.
#include <embree3/rtcore.h>

#include <cmath>
#include <exception>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "sensing/embree_scene.h"
#include "sensing/lidar.h"
#include "src/world/primitives.h"
#include "src/world/world_loader.h"

namespace hoverguard {
namespace {

WorldModel Forest() {
  WorldModel world;
  world.source = "lidar_benchmark forest";
  world.objects.push_back(MakeGroundPlane("ground", 0.0, 200.0));
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> xy(-50.0, 50.0), radius(0.15, 0.4);
  while (world.objects.size() < 1001) {
    const double x = xy(rng), y = xy(rng), r = radius(rng);
    if (std::hypot(x, y) < 1.0 + r) continue;  // keep the sensor out of the trunks
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = Eigen::Vector3d(x, y, -5.0);  // 10 m trunk standing on z = 0
    world.objects.push_back(MakeCylinder("tree/" + std::to_string(world.objects.size()), pose, r, 10.0));
  }
  for (std::size_t k = 0; k < world.objects.size(); ++k) world.objects[k].id = static_cast<int>(k);
  return world;
}

const WorldModel& ForestWorld() {
  static const WorldModel world = Forest();
  return world;
}

const EmbreeScene& ForestScene(bool robust = false) {
  static std::unique_ptr<EmbreeScene> scenes[2];
  if (!scenes[robust]) {
    EmbreeSceneConfig config;
    config.robust = robust;
    scenes[robust] = std::make_unique<EmbreeScene>(ForestWorld(), config);
  }
  return *scenes[robust];
}

const Eigen::Vector3d kSensor(0.0, 0.0, -1.5);

// The 16 x 1800 directions in ray order (column after column), in the world (body level).
const std::vector<Eigen::Vector3f>& Directions16() {
  static const std::vector<Eigen::Vector3f> d = Spinning16Pattern().Directions();
  return d;
}

void SetRate(benchmark::State& state, std::size_t rays_per_iteration) {
  state.counters["rays"] = benchmark::Counter(
      static_cast<double>(rays_per_iteration) * state.iterations(), benchmark::Counter::kIsRate);
}

void BM_SceneBuild(benchmark::State& state) {
  EmbreeSceneConfig config;
  config.build_quality = static_cast<BvhQuality>(state.range(0));
  config.threads = static_cast<int>(state.range(1));
  const WorldModel& world = ForestWorld();
  for (auto _ : state) {
    EmbreeScene scene(world, config);
    benchmark::DoNotOptimize(scene.native_scene());
  }
  state.SetLabel(std::string(BvhQualityName(config.build_quality)) + ", " +
                 (config.threads == 0 ? "all threads" : std::to_string(config.threads) + " thread"));
}
BENCHMARK(BM_SceneBuild)
    ->ArgsProduct({{0, 1, 2}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Bare Embree, one ray at a time: the reference of the 1.5x target.
void BM_BareEmbree1(benchmark::State& state) {
  RTCScene scene = ForestScene().native_scene();
  const std::vector<Eigen::Vector3f>& dirs = Directions16();
  std::vector<float> range(dirs.size());
  std::vector<unsigned int> geom(dirs.size());
  const Eigen::Vector3f o = ForestScene().ToScene(kSensor);  // Embree's frame
  for (auto _ : state) {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    for (std::size_t i = 0; i < dirs.size(); ++i) {
      RTCRayHit rh;
      rh.ray.org_x = o.x(); rh.ray.org_y = o.y(); rh.ray.org_z = o.z();
      rh.ray.dir_x = dirs[i].x(); rh.ray.dir_y = dirs[i].y(); rh.ray.dir_z = dirs[i].z();
      rh.ray.tnear = 0.0f; rh.ray.tfar = 100.0f; rh.ray.time = 0.0f;
      rh.ray.mask = 0xFFFFFFFFu; rh.ray.id = 0; rh.ray.flags = 0;
      rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
      rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
      rtcIntersect1(scene, &context, &rh);
      range[i] = rh.ray.tfar;
      geom[i] = rh.hit.geomID;
    }
    benchmark::DoNotOptimize(range.data());
    benchmark::DoNotOptimize(geom.data());
  }
  SetRate(state, dirs.size());
}
BENCHMARK(BM_BareEmbree1)->Unit(benchmark::kMillisecond);

// Bare packets: N consecutive rays (a column's beams, for 16 beams) per rtcIntersectN; with
// ring=true, N consecutive azimuths of one beam instead.
template <int N, typename RayHitN, void (*Intersect)(const int*, RTCScene, RTCIntersectContext*, RayHitN*)>
void BarePackets(benchmark::State& state, bool ring) {
  RTCScene scene = ForestScene().native_scene();
  const std::vector<Eigen::Vector3f>& dirs = Directions16();
  const std::size_t beams = 16, columns = dirs.size() / beams;
  std::vector<float> range(dirs.size());
  std::vector<unsigned int> geom(dirs.size());
  const Eigen::Vector3f o = ForestScene().ToScene(kSensor);  // Embree's frame
  alignas(64) int valid[N];
  for (int k = 0; k < N; ++k) valid[k] = -1;
  auto index = [&](std::size_t packet, int k) {
    if (!ring) return packet * N + k;
    const std::size_t flat = packet * N + k;  // ring-major: beam = flat / columns
    return (flat % columns) * beams + flat / columns;
  };
  for (auto _ : state) {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    RayHitN rh;
    for (std::size_t p = 0; p < dirs.size() / N; ++p) {
      for (int k = 0; k < N; ++k) {
        const Eigen::Vector3f& d = dirs[index(p, k)];
        rh.ray.org_x[k] = o.x(); rh.ray.org_y[k] = o.y(); rh.ray.org_z[k] = o.z();
        rh.ray.dir_x[k] = d.x(); rh.ray.dir_y[k] = d.y(); rh.ray.dir_z[k] = d.z();
        rh.ray.tnear[k] = 0.0f; rh.ray.tfar[k] = 100.0f; rh.ray.time[k] = 0.0f;
        rh.ray.mask[k] = 0xFFFFFFFFu; rh.ray.id[k] = k; rh.ray.flags[k] = 0;
        rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
        rh.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
      }
      Intersect(valid, scene, &context, &rh);
      for (int k = 0; k < N; ++k) {
        range[index(p, k)] = rh.ray.tfar[k];
        geom[index(p, k)] = rh.hit.geomID[k];
      }
    }
    benchmark::DoNotOptimize(range.data());
    benchmark::DoNotOptimize(geom.data());
  }
  SetRate(state, dirs.size());
}
void BM_BarePacket16(benchmark::State& state) {
  BarePackets<16, RTCRayHit16, rtcIntersect16>(state, false);
}
void BM_BarePacket16Ring(benchmark::State& state) {
  BarePackets<16, RTCRayHit16, rtcIntersect16>(state, true);
}
void BM_BarePacket8(benchmark::State& state) {
  BarePackets<8, RTCRayHit8, rtcIntersect8>(state, false);
}
BENCHMARK(BM_BarePacket16)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BarePacket16Ring)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BarePacket8)->Unit(benchmark::kMillisecond);

// Bare stream: all 28 800 rays in one rtcIntersect1M call (coherent flag), column order.
void BM_BareStream1M(benchmark::State& state) {
  RTCScene scene = ForestScene().native_scene();
  const std::vector<Eigen::Vector3f>& dirs = Directions16();
  std::vector<RTCRayHit> rays(dirs.size());
  std::vector<float> range(dirs.size());
  const Eigen::Vector3f o = ForestScene().ToScene(kSensor);  // Embree's frame
  for (auto _ : state) {
    for (std::size_t i = 0; i < dirs.size(); ++i) {
      RTCRayHit& rh = rays[i];
      rh.ray.org_x = o.x(); rh.ray.org_y = o.y(); rh.ray.org_z = o.z();
      rh.ray.dir_x = dirs[i].x(); rh.ray.dir_y = dirs[i].y(); rh.ray.dir_z = dirs[i].z();
      rh.ray.tnear = 0.0f; rh.ray.tfar = 100.0f; rh.ray.time = 0.0f;
      rh.ray.mask = 0xFFFFFFFFu; rh.ray.id = static_cast<unsigned int>(i); rh.ray.flags = 0;
      rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
      rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    }
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    rtcIntersect1M(scene, &context, rays.data(), static_cast<unsigned int>(rays.size()),
                   sizeof(RTCRayHit));
    for (std::size_t i = 0; i < dirs.size(); ++i) range[i] = rays[i].ray.tfar;
    benchmark::DoNotOptimize(range.data());
  }
  SetRate(state, dirs.size());
}
BENCHMARK(BM_BareStream1M)->Unit(benchmark::kMillisecond);

// The scan function: rays, ids, statuses, points in both frames, into a reused LidarScan.
// Args: batching (0 single, 1 packet8, 2 packet16), noise on/off, robust scene on/off.
void BM_LidarScan16(benchmark::State& state) {
  LidarConfig config = Spinning16Lidar();
  config.batching = static_cast<RayBatching>(state.range(0));
  if (state.range(1) != 0) {
    config.noise.range_sigma = 0.03;
    config.noise.dropout_probability = 0.05;
    config.noise.spurious_probability = 0.001;
  }
  const EmbreeScene& scene = ForestScene(state.range(2) != 0);
  const Lidar lidar(config);
  std::mt19937_64 rng(1);
  LidarScan scan;
  double t = 0.0;
  for (auto _ : state) {
    lidar.Scan(scene, kSensor, Eigen::Quaterniond::Identity(), t, rng, &scan);
    t += lidar.period();
    benchmark::DoNotOptimize(scan.points_L.data());
  }
  state.counters["returns"] = static_cast<double>(scan.return_count);
  state.SetLabel(std::string(RayBatchingName(config.batching)) +
                 (state.range(1) ? ", noise" : "") + (state.range(2) ? ", robust" : ""));
  SetRate(state, scan.size());
}
BENCHMARK(BM_LidarScan16)
    ->Args({0, 0, 0})
    ->Args({1, 0, 0})
    ->Args({2, 0, 0})
    ->Args({2, 1, 0})
    ->Args({1, 0, 1})
    ->Args({2, 0, 1})
    ->Unit(benchmark::kMillisecond);

// The project's worlds/forest.yaml (loaded by src/world/world_loader.h): sparser, 0.02 trees/m^2
// of 16 facets north of the start, 12 m trunks on a 240 m ground; the sensor at the start.
void BM_LidarScan16WorldsForest(benchmark::State& state) {
  static std::unique_ptr<EmbreeScene> scene;
  if (!scene) {
    try {
      scene = std::make_unique<EmbreeScene>(LoadWorld(std::string(HOVERGUARD_SOURCE_DIR) + "/worlds/forest.yaml"));
    } catch (const std::exception& e) {
      state.SkipWithError(e.what());
      return;
    }
  }
  const Lidar lidar(Spinning16Lidar());
  std::mt19937_64 rng(1);
  LidarScan scan;
  for (auto _ : state) {
    lidar.Scan(*scene, kSensor, Eigen::Quaterniond::Identity(), 0.0, rng, &scan);
    benchmark::DoNotOptimize(scan.points_L.data());
  }
  state.counters["returns"] = static_cast<double>(scan.return_count);
  state.counters["triangles"] = static_cast<double>(scene->triangle_count());
  SetRate(state, scan.size());
}
BENCHMARK(BM_LidarScan16WorldsForest)->Unit(benchmark::kMillisecond);

// The same scan with the bundled missions' 2 cm Gaussian range noise (one draw per return: what
// a mission's lidar stage costs beyond the bare scan, issue 11).
void BM_LidarScan16WorldsForestNoisy(benchmark::State& state) {
  static std::unique_ptr<EmbreeScene> scene;
  if (!scene) {
    try {
      scene = std::make_unique<EmbreeScene>(LoadWorld(std::string(HOVERGUARD_SOURCE_DIR) + "/worlds/forest.yaml"));
    } catch (const std::exception& e) {
      state.SkipWithError(e.what());
      return;
    }
  }
  LidarConfig config = Spinning16Lidar();
  config.noise.range_sigma = 0.02;
  const Lidar lidar(config);
  std::mt19937_64 rng(1);
  LidarScan scan;
  for (auto _ : state) {
    lidar.Scan(*scene, kSensor, Eigen::Quaterniond::Identity(), 0.0, rng, &scan);
    benchmark::DoNotOptimize(scan.points_L.data());
  }
  state.counters["returns"] = static_cast<double>(scan.return_count);
  SetRate(state, scan.size());
}
BENCHMARK(BM_LidarScan16WorldsForestNoisy)->Unit(benchmark::kMillisecond);

void BM_LidarScan64(benchmark::State& state) {
  LidarConfig config = Spinning64Lidar(static_cast<int>(state.range(0)));
  config.max_range = 100.0;
  const Lidar lidar(config);
  std::mt19937_64 rng(1);
  LidarScan scan;
  for (auto _ : state) {
    lidar.Scan(ForestScene(), kSensor, Eigen::Quaterniond::Identity(), 0.0, rng, &scan);
    benchmark::DoNotOptimize(scan.points_L.data());
  }
  SetRate(state, scan.size());
}
BENCHMARK(BM_LidarScan64)->Arg(1024)->Arg(2048)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace hoverguard

BENCHMARK_MAIN();
