// Low flight over terrain, the use where one spurious plane once commanded 3850 m/s: the bundled
// valley (worlds/terrain.yaml, a 16-bit PNG heightmap) flown along its floor 2 m up, and seeded fractal
// hills (20 m relief, slopes to 35-41 degrees) crossed 1.5 m above their highest point, each at
// 3, 6 and 10 m/s with lidar and oracle planes. Every verdict is checked against brute force;
// the reference the avoidance commands stays within its stated bound (control/reference_bound.h);
// with the lidar, every plane within d* is scored, the scores are not empty, no plane is false,
// and along the valley the p95 plane angle is <= 5 degrees and the p95 distance error
// <= max(0.1 m, 2 % of d*) (over the hills' crest, 7-9.4 deg: see the test).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <tuple>

#include <gtest/gtest.h>

#include "tests/scratch_dir.h"
#include "tests/verdicts/verdict_check.h"

namespace hoverguard::verdicts {
namespace {

namespace fs = std::filesystem;

enum class Terrain { kValley, kHills };

MissionConfig ValleyMission(double speed) {
  MissionConfig mission =
      LoadMission(std::string(HOVERGUARD_SOURCE_DIR) + "/worlds/missions/terrain.yaml");
  mission.pilot.speed = speed;
  mission.duration = 40.0;  // 120-200 m of the valley
  // 2 m above the floor (the file flies 4.5 m up, where the 16-beam lidar's lowest beam meets
  // the ground beyond the map's range): the floor is within d* = 2.5 m and in view.
  mission.start.p_I.z() = -(0.75 + 2.0);
  mission.goal.p_I.z() = -(6.75 + 2.0);
  mission.pilot.goal_I = mission.goal.p_I;
  return mission;
}

// Fractal hills 200 m square; the pilot crosses them south to north, 1.5 m above the highest
// ground under its straight line. The world and mission files are written into `dir`.
MissionConfig HillsMission(double speed, const fs::path& dir) {
  std::ofstream(dir / "hills.yaml")
      << "name: hills\nobjects:\n  - {type: fractal_terrain, name: hills, seed: 4, size: [200, 200]}\n";
  const WorldModel world = LoadWorld((dir / "hills.yaml").string());
  double top = std::numeric_limits<double>::infinity();  // NED: the smallest depth
  for (double x = -80; x <= 80; x += 0.5) top = std::min(top, SurfaceDepthAt(world, x, 0.0));
  const double z = top - 1.5;
  std::ofstream(dir / "mission.yaml")
      << "name: hills\nworld: hills.yaml\nduration: 40\nseed: 2\n"
      << "start: {position: [-80, 0, " << z << "], yaw: 0}\n"
      << "goal: {position: [80, 0, " << z << "], radius: 2, stop: true}\n"
      << "pilot: {kind: careless, speed: " << speed << "}\n";
  return LoadMission((dir / "mission.yaml").string());
}

using Case = std::tuple<Terrain, PerceptionMode, double>;

std::string CaseName(const Case& c) {
  return std::string(std::get<0>(c) == Terrain::kValley ? "valley_" : "hills_") +
         PerceptionModeName(std::get<1>(c)) + "_" +
         std::to_string(static_cast<int>(std::get<2>(c))) + "mps";
}

class TerrainFlight : public ::testing::TestWithParam<Case> {};

TEST_P(TerrainFlight, IsJudgedRightAndCommandsWithinTheBound) {
  const auto& [terrain, mode, speed] = GetParam();
  const testing::ScratchDir dir("terrain_" + std::to_string(static_cast<int>(speed)));
  MissionConfig mission =
      terrain == Terrain::kValley ? ValleyMission(speed) : HillsMission(speed, dir.path());
  mission.perception.mode = mode;
  const Flight f = FlyMission(mission);
  const MissionResult& r = f.result;
  const PerceptionErrors& e = r.perception_errors;
  std::printf("verdict %s: collided %d, min clearance %.3f m, max sigma %.2f m/s, max |xdot_r| "
              "%.2f m/s, planes %.2f, scored %ld (false %ld), p95 %.2f deg %.3f m\n",
              CaseName(GetParam()).c_str(), r.collided, r.min_clearance_m, r.extremes.sigma_max,
              r.extremes.xdot_r_max, r.mean_planes, e.samples, e.false_planes, e.angle_p95_deg,
              e.distance_p95_m);
  ExpectVerdictAgreesWithBruteForce(f, 5);
  EXPECT_FALSE(r.collided) << r.collision_object << " at t = " << r.collision.time;

  const ReferenceBoundParams bound = ResolveReferenceBound(f.mission);
  EXPECT_LE(r.extremes.xdot_r_max, bound.max_speed + 1e-9)
      << "at t = " << r.extremes.xdot_r_max_time << ", plane " << r.extremes.xdot_r_max_plane;
  if (mode == PerceptionMode::kLidar) {
    const double d_star = f.mission.avoidance.chi.d_star;
    EXPECT_GT(e.samples, 0) << "no plane within d* was scored";
    EXPECT_EQ(e.false_planes, 0);
    if (terrain == Terrain::kValley) {
      EXPECT_LE(e.angle_p95_deg, 5.0);  // measured 0.18-0.71 deg
      EXPECT_LE(e.distance_p95_m, std::max(0.1, 0.02 * d_star));  // measured 0.023-0.034 m
    } else {
      // Not at the 5 deg target: crossing a crest, the surface's closest point lies under or
      // behind the vehicle where the +-15 deg lidar never looked, and the plane is the tangent
      // plane at the nearest point seen. Measured: p95 7.1 deg, 0.099 m at 3 m/s; 9.4 deg,
      // 0.094 m at 6 and 10 m/s (before connected growth and contacts kept near their points:
      // 8.8 deg, 0.10 m; 33 deg, 0.28 m).
      EXPECT_LE(e.angle_p95_deg, 9.5);  // measured 7.13 / 9.35 deg (the rim axis test: same)
      EXPECT_LE(e.distance_p95_m, 0.1);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    Terrain, TerrainFlight,
    ::testing::Combine(::testing::Values(Terrain::kValley, Terrain::kHills),
                       ::testing::Values(PerceptionMode::kOracle, PerceptionMode::kLidar),
                       ::testing::Values(3.0, 6.0, 10.0)),
    [](const ::testing::TestParamInfo<Case>& info) { return CaseName(info.param); });

}  // namespace
}  // namespace hoverguard::verdicts
