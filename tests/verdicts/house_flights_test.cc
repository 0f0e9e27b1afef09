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
#include <unistd.h>

#include <gtest/gtest.h>

#include "src/mission/mission_loader.h"
#include "src/mission/mission_runner.h"
#include "src/world/world_loader.h"
#include "tests/verdicts/brute_force.h"
#include "tests/verdicts/building_model.h"

namespace hoverguard::verdicts {
namespace {

namespace fs = std::filesystem;

// Where the georeferenced copy sits: UTM-like northing and easting.
const Eigen::Vector3d kFarOffset(1.0e6, 0.6e6, 0.0);

struct Approach {
  const char* name;
  Eigen::Vector3d start, goal;  // house frame (NED, south-west corner at the origin)
};

// Each aims the careless pilot through a feature toward a goal it cannot reach in a straight line.
const Approach kApproaches[] = {
    {"window", {-15, 4, -1.6}, {25, 4, -1.6}},         // head-on at the recessed window
    {"door", {5, 23, -1.2}, {5, -15, -1.2}},           // head-on at the recessed door
    {"corner", {22, 20, -2.0}, {-10, -12, -2.0}},      // into the north-east outside corner
    {"eave", {5, -15, -2.4}, {5, 23, -2.4}},           // at the west wall, 0.55 m under the eave
    {"garden_front", {-15, 12, -1.0}, {20, 12, -1.0}}, // the one-sided quad, from its front
    {"garden_back", {10, 12, -1.0}, {-20, 12, -1.0}},  // ... and from behind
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

std::string Vec(const Eigen::Vector3d& p) {
  std::ostringstream s;
  s.precision(17);
  s << "[" << p.x() << ", " << p.y() << ", " << p.z() << "]";
  return s.str();
}

std::string Vec2(const Eigen::Vector3d& p) {
  std::ostringstream s;
  s.precision(17);
  s << "[" << p.x() << ", " << p.y() << "]";
  return s.str();
}

// Writes house.obj, world.yaml and mission.yaml into a fresh folder; returns the mission's path.
std::string WriteMission(const Variant& v, const Approach& a, double speed) {
  const fs::path dir = fs::temp_directory_path() /
                       ("hoverguard_verdicts_" + std::to_string(::getpid()) + "_" + Name(v) + "_" +
                        a.name + "_" + std::to_string(static_cast<int>(speed)));
  fs::remove_all(dir);
  fs::create_directories(dir);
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

struct Flight {
  MissionConfig mission;
  WorldModel world;
  MissionResult result;
};

Flight Fly(const Variant& v, const Approach& a, double speed) {
  Flight f;
  f.mission = LoadMission(WriteMission(v, a, speed));
  f.world = LoadWorld(f.mission.world_file);
  f.result = RunMission(f.mission, f.world);
  return f;
}

// The verdict of one flight against brute force.
void ExpectVerdictAgreesWithBruteForce(const Flight& f) {
  const MissionResult& r = f.result;
  const double radius = f.mission.validation.shape.BoundingRadius();
  const double far_value = f.mission.validation.clearance_radius - radius;  // "nothing near"
  ASSERT_TRUE(r.completed) << "the run failed";
  ASSERT_FALSE(r.telemetry.empty());

  double brute_min = std::numeric_limits<double>::infinity();
  for (const TelemetrySample& row : r.telemetry) {
    const BruteForceNearest nearest = NearestSurface(f.world, row.p_I);
    const double brute = nearest.distance - radius;
    brute_min = std::min(brute_min, brute);
    if (r.collided && row.t >= r.collision.time) break;  // after the contact: not a clearance
    // Before any contact the sphere is clear of every surface, so the judge must agree...
    EXPECT_GT(brute, -1e-9) << "t = " << row.t << ": the sphere overlaps object "
                            << nearest.object_id << " and no collision was reported";
    // ... and report the clearance it measures exactly.
    if (brute < far_value - 1e-3) {
      EXPECT_NEAR(row.clearance, brute, 1e-3) << "t = " << row.t << ", p = " << Vec(row.p_I);
    } else {
      EXPECT_GE(row.clearance, std::min(brute, far_value) - 1e-3) << "t = " << row.t;
    }
  }
  if (r.collided) {
    // No false collision: the sphere at the reported pose (or along its last step, when only the
    // swept volume touched) reaches a surface, and the contact point is on one.
    const BruteForceNearest at = NearestSurface(f.world, r.collision.p_I);
    const double step_reach = r.collision.swept_only ? r.max_speed_mps * f.mission.stack.dt : 0.0;
    EXPECT_LE(at.distance, radius + step_reach + 1e-6)
        << "collision with " << r.collision_object << " at t = " << r.collision.time
        << " but the nearest surface is " << at.distance << " m from the centre";
    EXPECT_LT(NearestSurface(f.world, r.collision.contact_I).distance, 1e-6)
        << "contact point " << Vec(r.collision.contact_I) << " is on no surface";
    EXPECT_LE(r.min_clearance_m, 1e-9) << "a collision with a positive minimum clearance";
  } else {
    EXPECT_GE(r.min_clearance_m, 0.0) << "negative clearance without a collision";
    // The reported minimum is no larger than any sampled clearance.
    EXPECT_LE(r.min_clearance_m, std::min(brute_min, far_value) + 1e-6);
  }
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
  std::printf("verdict %s: collided %d, min clearance %.3f m, planes %.2f, goal %d\n",
              CaseName(GetParam()).c_str(), f.result.collided, f.result.min_clearance_m,
              f.result.mean_planes, f.result.goal_reached);
  ExpectVerdictAgreesWithBruteForce(f);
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

// The same flight at the origin and 10^6 m away is the same flight: oracle runs agree to 1 mm in
// clearance and in the final position; lidar runs (float sensing in a local frame) give the same
// verdict and a minimum clearance within 5 cm.
TEST(HouseFlightFarAway, FliesAsAtTheOrigin) {
  for (PerceptionMode mode : {PerceptionMode::kOracle, PerceptionMode::kLidar}) {
    for (int approach : {0, 2, 3}) {
      const Flight near = Fly({mode, false, false, false}, kApproaches[approach], 6.0);
      const Flight far = Fly({mode, false, true, false}, kApproaches[approach], 6.0);
      SCOPED_TRACE(std::string(PerceptionModeName(mode)) + " " + kApproaches[approach].name);
      EXPECT_EQ(near.result.collided, far.result.collided);
      EXPECT_GT(far.result.mean_planes, 0.5 * near.result.mean_planes) << "blind far away";
      const double tolerance = mode == PerceptionMode::kOracle ? 1e-3 : 0.05;
      EXPECT_NEAR(near.result.min_clearance_m, far.result.min_clearance_m, tolerance);
      const Eigen::Vector3d end_near = near.result.telemetry.back().p_I;
      const Eigen::Vector3d end_far = far.result.telemetry.back().p_I - kFarOffset;
      EXPECT_LT((end_near - end_far).norm(), mode == PerceptionMode::kOracle ? 1e-3 : 0.5);
    }
  }
}

}  // namespace
}  // namespace hoverguard::verdicts
