// Verdicts on a building exported the way real tools export them (building_model.h): the house
// flown at 3, 6 and 10 m/s from six sides (head-on at the recessed window and door, into an
// outside corner, under the eave, at the one-sided garden wall from its front and its back),
// with oracle and lidar planes, as one object and split per part, at the origin and 10^6 m
// away, and with some parts' winding flipped. Every verdict is checked against brute force
// (point-to-triangle over every triangle): no false collision, no missed contact, clearance
// within 1 mm of brute force wherever it is reported, never negative without a collision.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <tuple>

#include <gtest/gtest.h>

#include "tests/scratch_dir.h"
#include "tests/verdicts/building_model.h"
#include "tests/verdicts/verdict_check.h"

namespace hoverguard::verdicts {
namespace {

namespace fs = std::filesystem;

// Where the georeferenced copy sits: UTM-like northing and easting.
const Eigen::Vector3d kFarOffset(1.0e6, 0.6e6, 0.0);

struct Approach {
  const char* name;
  Eigen::Vector3d start, goal;  // house frame (NED, south-west corner at the origin)
  // Lidar plane scores reached (p95 and false planes, the worst over every variant, rounded up;
  // the target is 5 deg): not yet at the window, the door, the corner and the eave, where the
  // nearest surface is a rim or an edge whose tangent plane comes from the core of a few rings
  // (sensing/README.md; before the axis test of step 4: window 18.5, door 16.5, corner 55 deg).
  double angle_p95_deg, distance_p95_m;
  long false_planes;
};

// Each aims the careless pilot through a feature toward a goal it cannot reach in a straight line.
// Measured before (lidar, one object, at the origin; p95 over 3, 6, 10 m/s): window 69-73 deg
// (57-60 false planes), door 19-132 (10-12), corner 76-121 (14-16), eave 7-50 (0-1), garden
// wall 136-143 (4-22).
const Approach kApproaches[] = {
    {"window", {-15, 4, -1.6}, {25, 4, -1.6}, 6.8, 0.08, 0},         // head-on at the recessed window
    {"door", {5, 23, -1.2}, {5, -15, -1.2}, 6.8, 0.12, 0},           // head-on at the recessed door
    {"corner", {22, 20, -2.0}, {-10, -12, -2.0}, 13.5, 0.09, 0},      // into the north-east outside corner
    {"eave", {5, -15, -2.4}, {5, 23, -2.4}, 8.0, 0.21, 0},            // at the west wall, 0.55 m under the eave
    {"garden_front", {-15, 12, -1.0}, {20, 12, -1.0}, 1.5, 0.06, 0},  // the one-sided quad, from its front
    {"garden_back", {10, 12, -1.0}, {-20, 12, -1.0}, 1.5, 0.06, 0},   // ... and from behind
};

struct Variant {
  PerceptionMode perception;
  bool split;    // split: node (one object per part) or file (one object)
  bool far;      // at kFarOffset
  bool flipped;  // some parts' winding reversed
};

std::string Name(const Variant& v) {
  return std::string(PerceptionModeName(v.perception)) + (v.split ? "_split" : "_whole") +
         (v.far ? "_far" : "_origin") + (v.flipped ? "_flipped" : "");
}

Eigen::Vector3d Offset(const Variant& v) { return v.far ? kFarOffset : Eigen::Vector3d::Zero(); }

std::string Vec2(const Eigen::Vector3d& p) {
  std::ostringstream s;
  s.precision(17);
  s << "[" << p.x() << ", " << p.y() << "]";
  return s.str();
}

// Writes house.obj, world.yaml and mission.yaml into `dir`; returns the mission's path.
std::string WriteMission(const fs::path& dir, const Variant& v, const Approach& a, double speed) {
  BuildingModelOptions model;
  model.offset_I = Offset(v);
  model.flip_some_parts = v.flipped;
  std::ofstream(dir / "house.obj") << HouseObj(model);
  const Eigen::Vector3d centre = Offset(v) + Eigen::Vector3d(5, 4, 0);
  std::ofstream(dir / "world.yaml")
      << "name: house\nobjects:\n"
      << "  - {type: ground, z: 0, size: 120, center: " << Vec2(centre) << "}\n"
      << "  - {type: mesh, name: house, path: house.obj, frame: y_up, split: "
      << (v.split ? "node" : "file") << "}\n";
  std::ofstream(dir / "mission.yaml")
      << "name: house_" << a.name << "\nworld: world.yaml\nduration: 12\nseed: 3\n"
      << "start: {position: " << Vec(Offset(v) + a.start) << ", yaw: 0}\n"
      << "goal: {position: " << Vec(Offset(v) + a.goal) << ", radius: 1, stop: true}\n"
      << "pilot: {kind: careless, speed: " << speed << "}\n"
      << "perception: {mode: " << PerceptionModeName(v.perception) << "}\n";
  return (dir / "mission.yaml").string();
}

Flight Fly(const Variant& v, const Approach& a, double speed) {
  const testing::ScratchDir dir("verdicts_" + Name(v) + "_" + a.name + "_" +
                                std::to_string(static_cast<int>(speed)));
  return FlyMission(LoadMission(WriteMission(dir.path(), v, a, speed)));
}

using Case = std::tuple<Variant, int, double>;  // variant, approach index, stick speed

std::string CaseName(const Case& c) {
  return Name(std::get<0>(c)) + "_" + kApproaches[std::get<1>(c)].name + "_" +
         std::to_string(static_cast<int>(std::get<2>(c))) + "mps";
}

class HouseFlight : public ::testing::TestWithParam<Case> {};

TEST_P(HouseFlight, VerdictAgreesWithBruteForce) {
  const auto& [variant, approach, speed] = GetParam();
  const Flight f = Fly(variant, kApproaches[approach], speed);
  const PerceptionErrors& e = f.result.perception_errors;
  std::printf("verdict %s: collided %d, min clearance %.3f m, planes %.2f, goal %d, scored %ld "
              "(false %ld), p95 %.2f deg %.3f m\n",
              CaseName(GetParam()).c_str(), f.result.collided, f.result.min_clearance_m,
              f.result.mean_planes, f.result.goal_reached, e.samples, e.false_planes,
              e.angle_p95_deg, e.distance_p95_m);
  ExpectVerdictAgreesWithBruteForce(f);
  if (variant.perception == PerceptionMode::kLidar) {
    EXPECT_GT(e.samples, 0);
    EXPECT_LE(e.false_planes, kApproaches[approach].false_planes);
    EXPECT_LE(e.angle_p95_deg, kApproaches[approach].angle_p95_deg);
    EXPECT_LE(e.distance_p95_m, kApproaches[approach].distance_p95_m);
  }
}

std::vector<Variant> AllVariants() {
  std::vector<Variant> variants;
  for (PerceptionMode mode : {PerceptionMode::kOracle, PerceptionMode::kLidar}) {
    for (bool split : {false, true}) {
      for (bool far : {false, true}) variants.push_back({mode, split, far, false});
    }
    variants.push_back({mode, true, false, true});   // flipped parts, split
    variants.push_back({mode, false, true, true});   // flipped parts, one object, far away
  }
  return variants;
}

INSTANTIATE_TEST_SUITE_P(
    House, HouseFlight,
    ::testing::Combine(::testing::ValuesIn(AllVariants()), ::testing::Range(0, 6),
                       ::testing::Values(3.0, 6.0, 10.0)),
    [](const ::testing::TestParamInfo<Case>& info) { return CaseName(info.param); });

// The same flight at the origin and 10^6 m away is the same flight, up to the rounding of the
// world-to-local shifts (1e-10 m), which the closed loop amplifies: oracle runs agree to 1 mm in
// minimum clearance and 1 cm in the final position (measured 3.8 mm after 12 s of sliding along
// walls). Lidar runs (float sensing in local frames, where 1e-10 m can move a return across a
// voxel boundary, and the flight then goes its own way) see as many planes within 10 % and give
// the same verdict; their minimum clearances differ by up to 0.25 m (measured at the corner) and
// their final positions by up to 0.6 m. That the lidar chain itself is exact far away, pose by
// pose, is tests/sensing's (LidarPerception at 1e4, 1e6 and 1e7 m: normals within 0.001 deg).
TEST(HouseFlightFarAway, FliesAsAtTheOrigin) {
  for (PerceptionMode mode : {PerceptionMode::kOracle, PerceptionMode::kLidar}) {
    for (int approach : {0, 2, 3}) {
      const Flight near = Fly({mode, false, false, false}, kApproaches[approach], 6.0);
      const Flight far = Fly({mode, false, true, false}, kApproaches[approach], 6.0);
      SCOPED_TRACE(std::string(PerceptionModeName(mode)) + " " + kApproaches[approach].name);
      EXPECT_EQ(near.result.collided, far.result.collided);
      EXPECT_EQ(far.result.map_rejected_points, 0) << "returns dropped by the local map far away";
      EXPECT_NEAR(far.result.mean_planes, near.result.mean_planes, 0.1 * near.result.mean_planes)
          << "blind far away";
      const double tolerance = mode == PerceptionMode::kOracle ? 1e-3 : 0.3;
      EXPECT_NEAR(near.result.min_clearance_m, far.result.min_clearance_m, tolerance);
      const Eigen::Vector3d end_near = near.result.telemetry.back().p_I;
      const Eigen::Vector3d end_far = far.result.telemetry.back().p_I - kFarOffset;
      EXPECT_LT((end_near - end_far).norm(), mode == PerceptionMode::kOracle ? 1e-2 : 1.0);
    }
  }
}

}  // namespace
}  // namespace hoverguard::verdicts
