#include "src/mission/mission_loader.h"

#include <cmath>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "control/avoidance_law.h"
#include "sensing/beam_pattern.h"
#include "sensing/plane_extraction.h"
#include "src/world/world_loader.h"

namespace hoverguard {
namespace {

namespace fs = std::filesystem;

const std::string kRoot = HOVERGUARD_SOURCE_DIR;
const std::string kData = kRoot + "/tests/mission/data";
const std::string kMissions = kRoot + "/worlds/missions";

std::string Normal(const std::string& path) { return fs::path(path).lexically_normal().string(); }

MissionConfig Parse(const std::string& yaml) {
  return LoadMissionFromString(yaml, "inline.yaml", kData);
}

std::string ParseError(const std::string& yaml) {
  try {
    Parse(yaml);
  } catch (const MissionLoadError& e) {
    return e.what();
  }
  return "(no error)";
}

void ExpectVectorEq(const Eigen::Vector3d& actual, const Eigen::Vector3d& expected) {
  for (int i = 0; i < 3; ++i) EXPECT_DOUBLE_EQ(actual[i], expected[i]) << "component " << i;
}

TEST(LoadMission, MinimalFileGivesTheDefaults) {
  const MissionConfig m = Parse("world: world.yaml\n");
  const MissionConfig d;  // the in-code defaults
  EXPECT_EQ(m.name, "inline");
  EXPECT_EQ(m.source, "inline.yaml");
  EXPECT_EQ(m.world_file, Normal(kData + "/world.yaml"));
  EXPECT_DOUBLE_EQ(m.duration, d.duration);
  EXPECT_EQ(m.seed, d.seed);
  ExpectVectorEq(m.start.p_I, d.start.p_I);
  EXPECT_DOUBLE_EQ(m.start.yaw_deg, 0.0);
  EXPECT_TRUE(m.goal.enabled);
  ExpectVectorEq(m.goal.p_I, d.goal.p_I);
  EXPECT_DOUBLE_EQ(m.goal.radius, d.goal.radius);
  EXPECT_TRUE(m.goal.stop_at_goal);

  // The flight stack: MissionFlightStack(), i.e. limits on, 500 Hz control, 50 Hz log.
  EXPECT_DOUBLE_EQ(m.stack.dt, 1e-3);
  EXPECT_EQ(m.stack.control_decimation, 2);
  EXPECT_DOUBLE_EQ(m.stack.log_interval, 0.02);
  EXPECT_TRUE(m.stack.vehicle.limits.enabled);
  EXPECT_DOUBLE_EQ(m.stack.vehicle.mass, d.stack.vehicle.mass);
  EXPECT_DOUBLE_EQ(m.stack.vehicle.limits.thrust_max, d.stack.vehicle.limits.thrust_max);
  EXPECT_DOUBLE_EQ(m.stack.controller.mass, m.stack.vehicle.mass);
  EXPECT_DOUBLE_EQ(m.stack.observer.mass, m.stack.vehicle.mass);
  ExpectVectorEq(m.stack.inner_loop.inertia_diagonal, m.stack.vehicle.inertia_diagonal);
  EXPECT_DOUBLE_EQ(m.stack.controller.k1, d.stack.controller.k1);
  EXPECT_DOUBLE_EQ(m.stack.reference_filter.bandwidth, d.stack.reference_filter.bandwidth);
  EXPECT_FALSE(m.stack.use_true_external_force);
  ExpectVectorEq(m.stack.wind_I, Eigen::Vector3d::Zero());

  // Perception: MissionLidar(), MissionPlaneExtraction().
  EXPECT_EQ(m.perception.mode, PerceptionMode::kLidar);
  EXPECT_EQ(m.perception.lidar.pattern.beams(), 16);
  EXPECT_EQ(m.perception.lidar.pattern.columns, 1800);
  EXPECT_DOUBLE_EQ(m.perception.lidar.max_range, 40.0);
  EXPECT_DOUBLE_EQ(m.perception.lidar.noise.range_sigma, 0.02);
  EXPECT_EQ(m.perception.lidar.mount.mode, MountMode::kGyroStabilised);
  EXPECT_DOUBLE_EQ(m.perception.planes.range_margin, 4.0);
  EXPECT_DOUBLE_EQ(m.perception.map.resolution, d.perception.map.resolution);
  EXPECT_DOUBLE_EQ(m.perception.map.max_range, d.perception.map.max_range);
  EXPECT_DOUBLE_EQ(m.perception.map.window_radius, d.perception.map.window_radius);
  EXPECT_DOUBLE_EQ(m.perception.planes.facing_angle_deg, d.perception.planes.facing_angle_deg);
  EXPECT_EQ(m.perception.tracker.max_missed_updates, d.perception.tracker.max_missed_updates);
  EXPECT_DOUBLE_EQ(m.perception.latency, 0.0);

  // Avoidance: first-order sigma, the mission's chi, derived braking envelope.
  EXPECT_EQ(m.avoidance.sigma.mode, SigmaMode::kFirstOrder);
  EXPECT_DOUBLE_EQ(m.avoidance.chi.kappa_star, d.avoidance.chi.kappa_star);
  EXPECT_DOUBLE_EQ(m.avoidance.chi.d_star, d.avoidance.chi.d_star);
  EXPECT_TRUE(m.avoidance.derive_braking);
  EXPECT_TRUE(m.avoidance.braking.enabled);
  EXPECT_TRUE(m.avoidance.clamp_stick_speed);

  // A careless pilot toward the mission's goal.
  EXPECT_EQ(m.pilot.kind, PilotKind::kCareless);
  EXPECT_DOUBLE_EQ(m.pilot.speed, PilotParams().speed);
  ExpectVectorEq(m.pilot.goal_I, m.goal.p_I);
  EXPECT_DOUBLE_EQ(m.pilot.goal_radius, m.goal.radius);

  EXPECT_EQ(m.validation.shape.kind, VehicleShapeKind::kSphere);
  EXPECT_DOUBLE_EQ(m.validation.shape.radius, 0.35);
  EXPECT_TRUE(m.validation.swept);
  EXPECT_TRUE(m.validation.skip_rule);
  EXPECT_DOUBLE_EQ(m.validation.clearance_radius, 5.0);
  EXPECT_TRUE(m.validation.stop_on_collision);
}

TEST(LoadMission, EverySectionIsParsedIntoItsField) {
  const MissionConfig m = Parse(R"(
name: everything
world: world.yaml
duration: 12.5
seed: 18446744073709551615
start: {position: [1, 2, -3], yaw: 45}
goal: {position: [10, -5, -4], radius: 0.5, stop: false}
wind: [1, -0.5, 0.25]
timing: {dt: 0.0005, control_rate_hz: 250, log_interval: 0.05}
vehicle:
  mass: 3
  inertia: [0.05, 0.06, 0.07]
  gravity: 9.8
  drag_area: 0.05
  ram_drag: 0.4
  air_density: 1.1
  limits: {enabled: false, thrust_min: 1, thrust_max: 70, rate_max_roll_pitch: 3, rate_max_yaw: 1.5}
  shape: {kind: capsule, radius: 0.25, length: 0.2, axis: x}
controller:
  k1: 0.3
  k2: 0.08
  k3: 9
  alpha: 5
  beta: 1.5
  omega_d3: 0.1
  gamma_min: 0.4
  attitude_floor: 0.01
  mass: 3.1
  k_omega: [18, 19, 12]
  inertia: [0.051, 0.061, 0.071]
  observer_bandwidth: 15
  observer_mass: 2.9
  prefilter_bandwidth: 8
  true_external_force: true
avoidance:
  mode: second_order
  kappa: 6
  xi: 2.5
  omega0: 2.5
  d_floor: 0.01
  kappa_star: 20
  d_star: 4
  measure_d_dot: false
  measure_d_ddot: false
  release_sigma: 0.001
  braking: {enabled: false, derive: false, deceleration: 3, latency: 0.5, stop_distance: 0.8,
            clamp_stick_speed: false}
pilot:
  kind: careless
  speed: 5
  goal: [7, 8, -9]
  goal_radius: 0.25
perception:
  mode: oracle
  latency: 0.05
  lidar:
    beams: 64
    columns: 2048
    rate_hz: 20
    min_range: 0.4
    max_range: 30
    mount: {mode: body_fixed, rpy: [0, 0, 90], position: [0.1, 0, -0.2]}
    noise: {range_sigma: 0.03, dropout_probability: 0.1, spurious_probability: 0.01, spurious_max_range: 1.5}
  map: {resolution: 0.2, max_range: 12, window_radius: 20, carve_margin: 0.4, azimuth_bin_deg: 0.5,
        elevation_bin_deg: 1.0}
  planes:
    clustering: pcl_euclidean
    range_margin: 2
    cluster_cell: 0.5
    min_cluster_points: 4
    facing_angle_deg: 12
    fit_radius_min: 0.5
    fit_radius_per_m: 0.05
    fit_radius_max: 1.2
    min_fit_points: 7
    planar_rms_max: 0.05
    min_planar_extent: 0.1
    min_planar_points: 12
    grow_lateral_steps: [2, 4, 8]
    min_grown_extent: 0.2
    core_depth: 0.12
    axis_curvature_ratio: 0.8
    min_axis_points: 11
    axis_refine_scale: 1.5
    axis_refine_angle_deg: 4
    core_bias: 0.01
    explain_offset: 0.2
    explain_radius: 2.5
    explain_angle_deg: 2
    merge_angle_deg: 7
    merge_offset: 0.1
    merge_max_gap: 1.5
    curved_on_planar_angle_deg: 25
  tracker: {gate_angle_deg: 20, gate_offset: 0.3, gate_distance: 1.0, normal_smoothing: 0.2,
            max_missed_updates: 3}
validation: {swept: false, skip_rule: false, clearance_radius: 4, stop_on_collision: false}
)");
  EXPECT_EQ(m.name, "everything");
  EXPECT_DOUBLE_EQ(m.duration, 12.5);
  EXPECT_EQ(m.seed, 18446744073709551615ull);
  ExpectVectorEq(m.start.p_I, Eigen::Vector3d(1, 2, -3));
  EXPECT_DOUBLE_EQ(m.start.yaw_deg, 45.0);
  EXPECT_TRUE(m.goal.enabled);
  ExpectVectorEq(m.goal.p_I, Eigen::Vector3d(10, -5, -4));
  EXPECT_DOUBLE_EQ(m.goal.radius, 0.5);
  EXPECT_FALSE(m.goal.stop_at_goal);
  ExpectVectorEq(m.stack.wind_I, Eigen::Vector3d(1, -0.5, 0.25));

  EXPECT_DOUBLE_EQ(m.stack.dt, 0.0005);
  EXPECT_EQ(m.stack.control_decimation, 8);  // 2000 Hz / 250 Hz
  EXPECT_DOUBLE_EQ(m.stack.log_interval, 0.05);

  const VehicleParams& v = m.stack.vehicle;
  EXPECT_DOUBLE_EQ(v.mass, 3.0);
  ExpectVectorEq(v.inertia_diagonal, Eigen::Vector3d(0.05, 0.06, 0.07));
  EXPECT_DOUBLE_EQ(v.gravity, 9.8);
  EXPECT_DOUBLE_EQ(v.aero.drag_area, 0.05);
  EXPECT_DOUBLE_EQ(v.aero.ram_drag, 0.4);
  EXPECT_DOUBLE_EQ(v.aero.air_density, 1.1);
  EXPECT_FALSE(v.limits.enabled);
  EXPECT_DOUBLE_EQ(v.limits.thrust_min, 1.0);
  EXPECT_DOUBLE_EQ(v.limits.thrust_max, 70.0);
  EXPECT_DOUBLE_EQ(v.limits.rate_max_roll_pitch, 3.0);
  EXPECT_DOUBLE_EQ(v.limits.rate_max_yaw, 1.5);
  EXPECT_EQ(m.validation.shape.kind, VehicleShapeKind::kCapsule);
  EXPECT_DOUBLE_EQ(m.validation.shape.radius, 0.25);
  EXPECT_DOUBLE_EQ(m.validation.shape.length, 0.2);
  EXPECT_EQ(m.validation.shape.axis, BodyAxis::kX);

  const VelocityControllerParams& c = m.stack.controller;
  EXPECT_DOUBLE_EQ(c.k1, 0.3);
  EXPECT_DOUBLE_EQ(c.k2, 0.08);
  EXPECT_DOUBLE_EQ(c.k3, 9.0);
  EXPECT_DOUBLE_EQ(c.alpha, 5.0);
  EXPECT_DOUBLE_EQ(c.beta, 1.5);
  EXPECT_DOUBLE_EQ(c.omega_d3, 0.1);
  EXPECT_DOUBLE_EQ(c.gamma_min, 0.4);
  EXPECT_DOUBLE_EQ(c.attitude_floor, 0.01);
  EXPECT_DOUBLE_EQ(c.mass, 3.1);
  ExpectVectorEq(m.stack.inner_loop.k_omega, Eigen::Vector3d(18, 19, 12));
  ExpectVectorEq(m.stack.inner_loop.inertia_diagonal, Eigen::Vector3d(0.051, 0.061, 0.071));
  EXPECT_DOUBLE_EQ(m.stack.observer.bandwidth, 15.0);
  EXPECT_DOUBLE_EQ(m.stack.observer.mass, 2.9);
  EXPECT_DOUBLE_EQ(m.stack.reference_filter.bandwidth, 8.0);
  EXPECT_TRUE(m.stack.use_true_external_force);

  const AvoidanceConfig& a = m.avoidance;
  EXPECT_EQ(a.sigma.mode, SigmaMode::kSecondOrder);
  EXPECT_DOUBLE_EQ(a.sigma.kappa, 6.0);
  EXPECT_DOUBLE_EQ(a.sigma.xi, 2.5);
  EXPECT_DOUBLE_EQ(a.sigma.omega0, 2.5);
  EXPECT_DOUBLE_EQ(a.sigma.d_floor, 0.01);
  EXPECT_DOUBLE_EQ(a.chi.kappa_star, 20.0);
  EXPECT_DOUBLE_EQ(a.chi.d_star, 4.0);
  EXPECT_FALSE(a.measure_d_dot);
  EXPECT_FALSE(a.measure_d_ddot);
  EXPECT_DOUBLE_EQ(a.release_sigma, 0.001);
  EXPECT_FALSE(a.braking.enabled);
  EXPECT_FALSE(a.derive_braking);
  EXPECT_DOUBLE_EQ(a.braking.deceleration, 3.0);
  EXPECT_DOUBLE_EQ(a.braking.latency, 0.5);
  EXPECT_DOUBLE_EQ(a.braking.stop_distance, 0.8);
  EXPECT_FALSE(a.clamp_stick_speed);

  EXPECT_EQ(m.pilot.kind, PilotKind::kCareless);
  EXPECT_DOUBLE_EQ(m.pilot.speed, 5.0);
  ExpectVectorEq(m.pilot.goal_I, Eigen::Vector3d(7, 8, -9));  // its own, not the mission's
  EXPECT_DOUBLE_EQ(m.pilot.goal_radius, 0.25);

  const PerceptionConfig& p = m.perception;
  EXPECT_EQ(p.mode, PerceptionMode::kOracle);
  EXPECT_DOUBLE_EQ(p.latency, 0.05);
  EXPECT_EQ(p.lidar.pattern.elevations_deg, Spinning64Pattern(2048).elevations_deg);
  EXPECT_EQ(p.lidar.pattern.columns, 2048);
  EXPECT_DOUBLE_EQ(p.lidar.rate_hz, 20.0);
  EXPECT_DOUBLE_EQ(p.lidar.min_range, 0.4);
  EXPECT_DOUBLE_EQ(p.lidar.max_range, 30.0);
  EXPECT_EQ(p.lidar.mount.mode, MountMode::kBodyFixed);
  // rpy [0, 0, 90] deg: the sensor's x looks east-ward of the body (R_BS e1 = e2).
  EXPECT_NEAR((p.lidar.mount.R_BS * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 0.0, 1e-12);
  ExpectVectorEq(p.lidar.mount.p_BS, Eigen::Vector3d(0.1, 0, -0.2));
  EXPECT_DOUBLE_EQ(p.lidar.noise.range_sigma, 0.03);
  EXPECT_DOUBLE_EQ(p.lidar.noise.dropout_probability, 0.1);
  EXPECT_DOUBLE_EQ(p.lidar.noise.spurious_probability, 0.01);
  EXPECT_DOUBLE_EQ(p.lidar.noise.spurious_max_range, 1.5);
  EXPECT_DOUBLE_EQ(p.map.resolution, 0.2);
  EXPECT_DOUBLE_EQ(p.map.max_range, 12.0);
  EXPECT_DOUBLE_EQ(p.map.window_radius, 20.0);
  EXPECT_DOUBLE_EQ(p.map.carve_margin, 0.4);
  EXPECT_DOUBLE_EQ(p.map.azimuth_bin_deg, 0.5);
  EXPECT_DOUBLE_EQ(p.map.elevation_bin_deg, 1.0);
  const PlaneExtractionParams& s = p.planes;
  EXPECT_EQ(s.clustering, ClusteringMethod::kPclEuclidean);
  EXPECT_DOUBLE_EQ(s.range_margin, 2.0);
  EXPECT_DOUBLE_EQ(s.cluster_cell, 0.5);
  EXPECT_EQ(s.min_cluster_points, 4);
  EXPECT_DOUBLE_EQ(s.facing_angle_deg, 12.0);
  EXPECT_DOUBLE_EQ(s.fit_radius_min, 0.5);
  EXPECT_DOUBLE_EQ(s.fit_radius_per_m, 0.05);
  EXPECT_DOUBLE_EQ(s.fit_radius_max, 1.2);
  EXPECT_EQ(s.min_fit_points, 7);
  EXPECT_DOUBLE_EQ(s.planar_rms_max, 0.05);
  EXPECT_DOUBLE_EQ(s.min_planar_extent, 0.1);
  EXPECT_EQ(s.min_planar_points, 12);
  EXPECT_EQ(s.grow_lateral_steps, (std::vector<double>{2, 4, 8}));
  EXPECT_DOUBLE_EQ(s.min_grown_extent, 0.2);
  EXPECT_DOUBLE_EQ(s.core_depth, 0.12);
  EXPECT_DOUBLE_EQ(s.axis_curvature_ratio, 0.8);
  EXPECT_EQ(s.min_axis_points, 11);
  EXPECT_DOUBLE_EQ(s.axis_refine_scale, 1.5);
  EXPECT_DOUBLE_EQ(s.axis_refine_angle_deg, 4.0);
  EXPECT_DOUBLE_EQ(s.core_bias, 0.01);
  EXPECT_DOUBLE_EQ(s.explain_offset, 0.2);
  EXPECT_DOUBLE_EQ(s.explain_radius, 2.5);
  EXPECT_DOUBLE_EQ(s.explain_angle_deg, 2.0);
  EXPECT_DOUBLE_EQ(s.merge_angle_deg, 7.0);
  EXPECT_DOUBLE_EQ(s.merge_offset, 0.1);
  EXPECT_DOUBLE_EQ(s.merge_max_gap, 1.5);
  EXPECT_DOUBLE_EQ(s.curved_on_planar_angle_deg, 25.0);
  EXPECT_DOUBLE_EQ(p.tracker.gate_angle_deg, 20.0);
  EXPECT_DOUBLE_EQ(p.tracker.gate_offset, 0.3);
  EXPECT_DOUBLE_EQ(p.tracker.gate_distance, 1.0);
  EXPECT_DOUBLE_EQ(p.tracker.normal_smoothing, 0.2);
  EXPECT_EQ(p.tracker.max_missed_updates, 3);

  EXPECT_FALSE(m.validation.swept);
  EXPECT_FALSE(m.validation.skip_rule);
  EXPECT_DOUBLE_EQ(m.validation.clearance_radius, 4.0);
  EXPECT_FALSE(m.validation.stop_on_collision);
}

TEST(LoadMission, ControlRateSetsTheDecimationOfTheDynamicsStep) {
  EXPECT_EQ(Parse("world: world.yaml\ntiming: {control_rate_hz: 1000}\n").stack.control_decimation, 1);
  EXPECT_EQ(Parse("world: world.yaml\ntiming: {control_rate_hz: 100}\n").stack.control_decimation, 10);
  // dt alone keeps the 500 Hz controller.
  EXPECT_EQ(Parse("world: world.yaml\ntiming: {dt: 0.002}\n").stack.control_decimation, 1);
  EXPECT_EQ(Parse("world: world.yaml\ntiming: {dt: 0.0001}\n").stack.control_decimation, 20);
}

TEST(LoadMission, ModelsFollowTheVehicleAndThrustMaxIsTwiceTheWeight) {
  const MissionConfig m = Parse("world: world.yaml\nvehicle: {mass: 4, inertia: [0.1, 0.2, 0.3]}\n");
  EXPECT_DOUBLE_EQ(m.stack.controller.mass, 4.0);
  EXPECT_DOUBLE_EQ(m.stack.observer.mass, 4.0);
  ExpectVectorEq(m.stack.inner_loop.inertia_diagonal, Eigen::Vector3d(0.1, 0.2, 0.3));
  EXPECT_DOUBLE_EQ(m.stack.vehicle.limits.thrust_max, 2.0 * 4.0 * 9.81);
}

TEST(LoadMission, LidarPatternsFromPresetsOrElevations) {
  const MissionConfig m64 = Parse("world: world.yaml\nperception: {lidar: {beams: 64}}\n");
  EXPECT_EQ(m64.perception.lidar.pattern.beams(), 64);
  EXPECT_EQ(m64.perception.lidar.pattern.columns, 1024);
  const MissionConfig m16 = Parse("world: world.yaml\nperception: {lidar: {beams: 16, columns: 900}}\n");
  EXPECT_EQ(m16.perception.lidar.pattern.elevations_deg, Spinning16Pattern().elevations_deg);
  EXPECT_EQ(m16.perception.lidar.pattern.columns, 900);
  const MissionConfig custom =
      Parse("world: world.yaml\nperception: {lidar: {elevations_deg: [-10, 0, 10], columns: 360}}\n");
  EXPECT_EQ(custom.perception.lidar.pattern.elevations_deg, (std::vector<double>{-10, 0, 10}));
  EXPECT_EQ(custom.perception.lidar.pattern.columns, 360);
}

TEST(LoadMission, RandomPilotWithoutGoal) {
  const MissionConfig m = Parse(R"(
world: world.yaml
goal: none
pilot:
  kind: random
  frame: heading
  random: {mean: [1, 0.5, 0], theta: 0.25, sigma: 0.5, vertical: true, max_speed: 2}
)");
  EXPECT_FALSE(m.goal.enabled);
  EXPECT_EQ(m.pilot.kind, PilotKind::kRandom);
  EXPECT_EQ(m.pilot.frame, StickFrame::kHeading);
  ExpectVectorEq(m.pilot.random_mean, Eigen::Vector3d(1, 0.5, 0));
  EXPECT_DOUBLE_EQ(m.pilot.random_theta, 0.25);
  EXPECT_DOUBLE_EQ(m.pilot.random_sigma, 0.5);
  EXPECT_TRUE(m.pilot.random_vertical);
  EXPECT_DOUBLE_EQ(m.pilot.max_speed, 2.0);
}

TEST(LoadMission, CarelessPilotWithItsOwnGoalNeedsNoMissionGoal) {
  const MissionConfig m = Parse("world: world.yaml\ngoal: none\npilot: {goal: [5, 0, -1]}\n");
  ExpectVectorEq(m.pilot.goal_I, Eigen::Vector3d(5, 0, -1));
  EXPECT_DOUBLE_EQ(m.pilot.goal_radius, PilotParams().goal_radius);
}

TEST(LoadMission, ProfilePilotReadsItsCsvRelativeToTheMissionFile) {
  const MissionConfig m = LoadMission(kData + "/profile_mission.yaml");
  EXPECT_EQ(m.name, "profile_mission");
  EXPECT_EQ(m.source, kData + "/profile_mission.yaml");
  EXPECT_EQ(m.world_file, Normal(kData + "/world.yaml"));
  EXPECT_EQ(m.pilot.kind, PilotKind::kProfile);
  EXPECT_EQ(m.pilot.frame, StickFrame::kHeading);
  ASSERT_EQ(m.pilot.profile_t, (std::vector<double>{0, 2.5, 5}));
  ASSERT_EQ(m.pilot.profile_v.size(), 3u);
  ExpectVectorEq(m.pilot.profile_v[1], Eigen::Vector3d(2, 0.5, -0.25));
  ExpectVectorEq(m.pilot.profile_v[2], Eigen::Vector3d(0, -1, 0));
}

TEST(LoadMission, ErrorsFromAFileNameItsPath) {
  try {
    LoadMission(kData + "/bad_mission.yaml");
    FAIL() << "no error";
  } catch (const MissionLoadError& e) {
    EXPECT_EQ(e.file(), kData + "/bad_mission.yaml");
    EXPECT_EQ(e.line(), 4);
    EXPECT_EQ(e.column(), 9);
    EXPECT_EQ(e.field(), "vehicle.mass");
    EXPECT_EQ(std::string(e.what()), kData + "/bad_mission.yaml:4:9: vehicle.mass = -2.5: must be > 0");
  }
  try {
    LoadMission(kData + "/no_such_mission.yaml");
    FAIL() << "no error";
  } catch (const MissionLoadError& e) {
    EXPECT_EQ(std::string(e.what()), kData + "/no_such_mission.yaml: no such file");
  }
}

struct BadCase {
  const char* name;
  std::string yaml;
  std::vector<std::string> expected;  // substrings of the message
};

// Each bad input gives a MissionLoadError naming the file, the line:column, the field and the value.
TEST(LoadMission, BadInputIsRefusedNamingFileLineFieldAndValue) {
  const std::string w = "world: world.yaml\n";  // line 1
  const std::vector<BadCase> cases = {
      {"unknown top-level key", w + "pilots: {kind: random}\n",
       {"inline.yaml:2:1: pilots: unknown key (known here: name, world, duration"}},
      {"unknown nested key", w + "perception:\n  lidar:\n    beam: 16\n",
       {"inline.yaml:4:5: perception.lidar.beam: unknown key", "beams"}},
      {"duplicate key", w + "duration: 10\nduration: 20\n", {"inline.yaml:3:1: duration: duplicate key"}},
      {"wrong type", w + "vehicle: {mass: heavy}\n",
       {"inline.yaml:2:17: vehicle.mass = heavy: expected a number"}},
      {"quoted number", w + "duration: \"10\"\n",
       {"inline.yaml:2:11: duration = \"10\": expected a number"}},
      {"mapping for a number", w + "duration: {s: 10}\n",
       {"inline.yaml:2:11: duration = a mapping: expected a number"}},
      {"bool as a string", w + "validation: {swept: \"yes\"}\n",
       {"inline.yaml:2:21: validation.swept = \"yes\": expected true or false"}},
      {"NaN", w + "start: {position: [0, .nan, -2]}\n",
       {"inline.yaml:2:23: start.position[1] = .nan: must be a finite number"}},
      {"inf", w + "start: {yaw: .inf}\n", {"inline.yaml:2:14: start.yaw = .inf: must be a finite number"}},
      {"short vector", w + "wind: [1, 2]\n",
       {"inline.yaml:2:7: wind = a sequence: expected a sequence of 3 numbers"}},
      {"negative mass", w + "vehicle:\n  mass: -1\n", {"inline.yaml:3:9: vehicle.mass = -1: must be > 0"}},
      {"negative latency", w + "perception: {latency: -0.1}\n",
       {"inline.yaml:2:23: perception.latency = -0.1: must be >= 0"}},
      {"zero duration", w + "duration: 0\n", {"inline.yaml:2:11: duration = 0: must be > 0"}},
      {"negative seed", w + "seed: -1\n",
       {"inline.yaml:2:7: seed = -1: expected an integer in [0, 2^64 - 1]"}},
      {"octal-looking integer", w + "perception: {tracker: {max_missed_updates: 0x3}}\n",
       {"inline.yaml:2:44: perception.tracker.max_missed_updates = 0x3: expected an integer"}},
      {"missing world key", "duration: 10\n", {"inline.yaml:1:1: world: missing"}},
      {"missing world file", "world: no_such_world.yaml\n",
       {"inline.yaml:1:8: world = no_such_world.yaml: no such file (", "no_such_world.yaml)"}},
      {"world is a directory", "world: .\n", {"inline.yaml:1:8: world = .: not a regular file"}},
      {"empty world path", "world: \"\"\n", {"inline.yaml:1:8: world = \"\": must not be empty"}},
      {"missing profile CSV", w + "pilot: {kind: profile, profile: no_such.csv}\n",
       {"inline.yaml:2:33: pilot.profile = no_such.csv: no such file"}},
      {"profile CSV is a directory", w + "pilot: {kind: profile, profile: .}\n",
       {"inline.yaml:2:33: pilot.profile = .: not a regular file"}},
      {"bad value in the profile CSV", w + "pilot: {kind: profile, profile: profile_bad_value.csv}\n",
       {"inline.yaml:2:33: pilot.profile = profile_bad_value.csv: ",
        "profile_bad_value.csv:3: vx = \"fast\": expected a decimal number"}},
      {"profile pilot without profile", w + "pilot:\n  kind: profile\n",
       {"inline.yaml:3:3: pilot.profile: missing"}},
      {"malformed YAML", w + "start: {position: [0, 0\n", {"inline.yaml:", "malformed YAML"}},
      {"tab indentation", w + "vehicle:\n\tmass: 2\n", {"inline.yaml:3:", "malformed YAML"}},
      {"leading comma", ",\n", {"inline.yaml: malformed YAML: no document could be read"}},
      {"empty file", "# nothing\n", {"inline.yaml: empty mission file"}},
      {"two documents", w + "---\nworld: world.yaml\n",
       {"inline.yaml:2:1: holds more than one YAML document"}},
      {"not a mapping", "[world.yaml]\n", {"inline.yaml:1:1: (top level) = a sequence: expected a mapping"}},
      {"control rate not dividing 1/dt", w + "timing: {dt: 0.001, control_rate_hz: 300}\n",
       {"inline.yaml:2:38: timing.control_rate_hz = 300: must divide the dynamics rate 1/timing.dt = "
        "1000 Hz exactly"}},
      {"control rate above 1/dt", w + "timing: {dt: 0.01, control_rate_hz: 500}\n",
       {"inline.yaml:2:37: timing.control_rate_hz = 500: must divide"}},
      {"default control rate not dividing 1/dt", w + "timing: {dt: 0.003}\n",
       {"inline.yaml:2:14: timing.dt = 0.003: the default control rate 500 Hz"}},
      {"unknown sigma mode", w + "avoidance: {mode: fourth_order}\n",
       {"inline.yaml:2:19: avoidance.mode = \"fourth_order\": must be one of static, first_order"}},
      {"unknown pilot kind", w + "pilot: {kind: lazy}\n",
       {"inline.yaml:2:15: pilot.kind = \"lazy\": must be one of"}},
      {"unknown stick frame", w + "pilot: {kind: random, frame: body}\n",
       {"inline.yaml:2:30: pilot.frame = \"body\": must be one of world, heading"}},
      {"unknown perception mode", w + "perception: {mode: radar}\n",
       {"inline.yaml:2:20: perception.mode = \"radar\": must be \"lidar\" or \"oracle\""}},
      {"unknown mount mode", w + "perception: {lidar: {mount: {mode: gimbal}}}\n",
       {"inline.yaml:2:36: perception.lidar.mount.mode = gimbal: must be one of gyro_stabilised, body_fixed"}},
      {"unknown shape kind", w + "vehicle: {shape: {kind: box}}\n",
       {"inline.yaml:2:25: vehicle.shape.kind = box: must be one of sphere, capsule"}},
      {"unknown clustering", w + "perception: {planes: {clustering: kmeans}}\n",
       {"inline.yaml:2:35: perception.planes.clustering = kmeans: must be one of voxel_grid, pcl_euclidean"}},
      {"unknown lidar preset", w + "perception: {lidar: {beams: 32}}\n",
       {"inline.yaml:2:29: perception.lidar.beams = 32: must be 16 or 64"}},
      {"beams and elevations", w + "perception: {lidar: {beams: 16, elevations_deg: [0]}}\n",
       {"inline.yaml:2:49: perception.lidar.elevations_deg = a sequence: give either beams"}},
      {"goal neither mapping nor none", w + "goal: far\n",
       {"inline.yaml:2:7: goal = far: expected a mapping {position, radius, stop} or none"}},
      {"careless pilot without any goal", w + "goal: none\n",
       {"inline.yaml:2:7: pilot.goal: missing: a careless pilot flies toward a goal"}},
      {"key of another pilot kind", w + "pilot: {kind: careless, random: {sigma: 1}}\n",
       {"inline.yaml:2:33: pilot.random = a mapping: only for kind: random (this pilot is careless)"}},
      {"frame for a careless pilot", w + "pilot: {frame: heading}\n",
       {"inline.yaml:2:16: pilot.frame = heading: not for kind: careless"}},
      {"capsule length on a sphere", w + "vehicle: {shape: {kind: sphere, length: 0.2}}\n",
       {"inline.yaml:2:41: vehicle.shape.length = 0.2: only for kind: capsule"}},
      {"derived braking given", w + "avoidance: {braking: {deceleration: 3}}\n",
       {"inline.yaml:2:37: avoidance.braking.deceleration = 3: derived from the vehicle"}},
      {"derivation parameter without derive", w + "avoidance: {braking: {derive: false, stop_margin: 1}}\n",
       {"inline.yaml:2:51: avoidance.braking.stop_margin = 1: only used when derive is true"}},
      // Errors found by MissionConfig::Validate() name the file's fields, at their position.
      {"thrust_min above thrust_max", w + "vehicle:\n  limits:\n    thrust_min: 60\n",
       {"inline.yaml:4:17: vehicle.limits.thrust_min = 60 must be < vehicle.limits.thrust_max = 49.05"}},
      {"lidar min_range above max_range", w + "perception:\n  lidar: {min_range: 50}\n",
       {"inline.yaml:3:22: perception.lidar.min_range = 50 must be < perception.lidar.max_range = 40"}},
      {"elevation out of range", w + "perception:\n  lidar: {elevations_deg: [0, 95]}\n",
       {"inline.yaml:3:31: perception.lidar.elevations_deg[1] = 95: must be in [-90, 90]"}},
      {"log interval below dt", w + "timing: {log_interval: 0.0005}\n",
       {"inline.yaml:2:24: timing.log_interval = 0.0005: must be >= dt = 0.001"}},
      {"braking safety factor above 1", w + "avoidance:\n  braking: {safety_factor: 1.5}\n",
       {"inline.yaml:3:28: avoidance.braking.safety_factor = 1.5: must be in"}},
      {"noise probability above 1", w + "perception: {lidar: {noise: {dropout_probability: 2}}}\n",
       {"inline.yaml:2:51: perception.lidar.noise.dropout_probability = 2: must be in [0, 1]"}},
      {"attitude floor above 1", w + "controller: {attitude_floor: 2}\n",
       {"inline.yaml:2:30: controller.attitude_floor = 2: must be in"}},
  };
  for (const BadCase& c : cases) {
    const std::string message = ParseError(c.yaml);
    for (const std::string& expected : c.expected) {
      EXPECT_NE(message.find(expected), std::string::npos)
          << c.name << "\n  message:  " << message << "\n  expected: " << expected;
    }
  }
}

TEST(LoadMission, TheLawIsHuaUnlessNamedAndAnotherLawReadsItsOwnSection) {
  const MissionConfig hua = Parse("world: world.yaml\navoidance: {d_star: 3}\n");
  EXPECT_EQ(hua.avoidance.law, "hua");
  EXPECT_TRUE(hua.avoidance.law_parameters.empty());
  EXPECT_DOUBLE_EQ(hua.avoidance.chi.d_star, 3.0);

  const MissionConfig none = Parse("world: world.yaml\navoidance: {law: none}\n");
  EXPECT_EQ(none.avoidance.law, "none");
  EXPECT_TRUE(none.avoidance.law_parameters.empty());
  // hua's fields keep their defaults (d* is also perception's range: SensingRange).
  EXPECT_DOUBLE_EQ(none.avoidance.chi.d_star, AvoidanceConfig().chi.d_star);

  // Each value is kept as its scalar text; the law reads and checks it.
  const MissionConfig other = Parse(R"(
world: world.yaml
avoidance:
  law: px4
  px4: {min_distance: 1.5e0, max_accel: 3, guidance: true, mode: gentle}
)");
  EXPECT_EQ(other.avoidance.law, "px4");
  const std::map<std::string, std::string> expected = {
      {"min_distance", "1.5e0"}, {"max_accel", "3"}, {"guidance", "true"}, {"mode", "gentle"}};
  EXPECT_EQ(other.avoidance.law_parameters, expected);
  const LawParameters parameters("avoidance.px4", other.avoidance.law_parameters);
  EXPECT_DOUBLE_EQ(parameters.Number("min_distance", 0.0), 1.5);
  EXPECT_TRUE(parameters.Flag("guidance", false));
}

// Each of hua's fields (the keys of avoidance: besides law, worlds/README.md) is read for hua and
// refused, as hua's, with its position and value, under another law.
TEST(LoadMission, HuasFieldsAreRefusedForAnotherLaw) {
  const std::vector<std::pair<std::string, std::string>> hua_fields = {
      {"mode", "second_order"}, {"kappa", "6"}, {"xi", "2.5"}, {"omega0", "2.5"},
      {"d_floor", "0.01"}, {"kappa_star", "20"}, {"d_star", "4"}, {"measure_d_dot", "false"},
      {"measure_d_ddot", "false"}, {"release_sigma", "0.001"}, {"merge", "{enabled: false}"},
      {"bound_reference", "false"}, {"max_reference_speed_mps", "5"},
      {"max_reference_accel_mps2", "4"}, {"reference_bound_knee", "0.5"},
      {"braking", "{enabled: false}"}};
  for (const auto& [key, value] : hua_fields) {
    SCOPED_TRACE(key);
    const std::string field = "\n  " + key + ": " + value + "\n";
    EXPECT_NO_THROW(Parse("world: world.yaml\navoidance:" + field));
    const std::string message = ParseError("world: world.yaml\navoidance:\n  law: none" + field);
    EXPECT_NE(message.find("inline.yaml:4:" + std::to_string(5 + key.size()) + ": avoidance." +
                           key + " = "),
              std::string::npos)
        << message;
    EXPECT_NE(message.find(": a parameter of law hua (avoidance.law is none)"), std::string::npos)
        << message;
  }
}

TEST(LoadMission, LawSectionsAreRefusedUnlessTheSelectedLawsOwn) {
  const std::string w = "world: world.yaml\n";  // line 1
  const std::vector<BadCase> cases = {
      {"another law's section", w + "avoidance:\n  law: none\n  px4: {max_accel: 3}\n",
       {"inline.yaml:4:8: avoidance.px4 = a mapping: not a key of avoidance; a law's parameters "
        "are given only for the selected law (avoidance.law is none)"}},
      {"another law's section under hua", w + "avoidance:\n  px4: {max_accel: 3}\n",
       {"inline.yaml:3:8: avoidance.px4 = a mapping: ", "(avoidance.law is hua)"}},
      {"a section for hua", w + "avoidance:\n  hua: {kappa: 3}\n",
       {"inline.yaml:3:8: avoidance.hua = a mapping: law hua takes its parameters from the fields "
        "of avoidance itself"}},
      {"a nested value", w + "avoidance:\n  law: px4\n  px4: {limits: {accel: 3}}\n",
       {"inline.yaml:4:17: avoidance.px4.limits = a mapping: expected a number or true/false"}},
      {"a list value", w + "avoidance:\n  law: px4\n  px4: {gains: [1, 2]}\n",
       {"inline.yaml:4:16: avoidance.px4.gains = a sequence: expected a number or true/false"}},
      {"a quoted value", w + "avoidance:\n  law: px4\n  px4: {max_accel: \"3\"}\n",
       {"inline.yaml:4:20: avoidance.px4.max_accel = \"3\": expected a number or true/false"}},
      {"an empty value", w + "avoidance:\n  law: px4\n  px4: {max_accel: }\n",
       {"avoidance.px4.max_accel = null: expected a number or true/false"}},
      {"a duplicate parameter", w + "avoidance:\n  law: px4\n  px4: {a: 1, a: 2}\n",
       {"inline.yaml:4:15: avoidance.px4.a: duplicate key"}},
      {"the section not a mapping", w + "avoidance:\n  law: px4\n  px4: 3\n",
       {"inline.yaml:4:8: avoidance.px4 = 3: expected a mapping"}},
      {"an empty law name", w + "avoidance: {law: \"\"}\n",
       {"inline.yaml:2:18: avoidance.law = \"\": must name a law"}},
      {"a law name that is a mapping", w + "avoidance: {law: {name: px4}}\n",
       {"inline.yaml:2:18: avoidance.law = a mapping: expected a string"}},
      {"an unknown scalar key", w + "avoidance: {law: none, speed: 3}\n",
       {"inline.yaml:2:24: avoidance.speed: unknown key"}},
  };
  for (const BadCase& c : cases) {
    const std::string message = ParseError(c.yaml);
    for (const std::string& expected : c.expected) {
      EXPECT_NE(message.find(expected), std::string::npos)
          << c.name << "\n  message:  " << message << "\n  expected: " << expected;
    }
  }
}

// MissionConfig::Validate() names the fields as the mission file does, for a mission built in
// code too; the loader passes "" and points at the field.
TEST(MissionConfigValidate, NamesTheFieldsAsTheMissionFileDoes) {
  const auto message = [](const MissionConfig& m) {
    try {
      m.Validate();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  MissionConfig base;
  base.world_file = "w.yaml";
  EXPECT_EQ(message(base), "(no error)");
  MissionConfig m = base;
  m.stack.vehicle.mass = -1;
  EXPECT_EQ(message(m), "mission.vehicle.mass = -1: must be finite and > 0");
  m = base;
  m.stack.log_interval = 1e-4;
  EXPECT_EQ(message(m).rfind("mission.timing.log_interval = 0.0001: must be >= dt", 0), 0u) << message(m);
  m = base;
  m.validation.shape.radius = 0;
  EXPECT_EQ(message(m), "mission.vehicle.shape.radius = 0: must be finite and > 0");
  m = base;
  m.avoidance.chi.d_star = 0;
  EXPECT_EQ(message(m), "mission.avoidance.d_star = 0: must be finite and > 0");
  m = base;
  m.avoidance.sigma.kappa = -2;
  EXPECT_EQ(message(m), "mission.avoidance.kappa = -2: must be finite and > 0");
  m = base;
  m.avoidance.stop_margin = -1;
  EXPECT_EQ(message(m), "mission.avoidance.braking.stop_margin = -1: must be finite and >= 0");
  m = base;
  m.avoidance.law = "";
  EXPECT_EQ(message(m), "mission.avoidance.law: must name a law");
  m = base;
  m.perception.lidar.pattern.elevations_deg = {0, 95};
  EXPECT_EQ(message(m).rfind("mission.perception.lidar.elevations_deg[1] = 95", 0), 0u) << message(m);
  m = base;
  m.stack.wind_I.x() = std::nan("");
  EXPECT_EQ(message(m).rfind("mission.wind[0] = nan", 0), 0u) << message(m);
}

// d* is stored once, as the law's: perception's copy of the extractor parameters has none (NaN,
// refused by the extractor), and perception is given the law's d*.
TEST(MissionConfigValidate, DStarIsTheLawsAndPerceptionIsGivenIt) {
  const MissionConfig m = Parse("world: world.yaml\navoidance: {d_star: 3.5}\n"
                                "perception: {planes: {range_margin: 2}}\n");
  EXPECT_TRUE(std::isnan(m.perception.planes.d_star));
  EXPECT_THROW(PlaneExtractor{m.perception.planes}, std::invalid_argument);
  const PlaneExtractionParams planes = m.perception.PlanesFor(m.avoidance.chi.d_star);
  EXPECT_DOUBLE_EQ(planes.d_star, 3.5);
  EXPECT_DOUBLE_EQ(planes.range_margin, 2.0);
  EXPECT_DOUBLE_EQ(PlaneExtractor(planes).CropRadius(), 3.5 + 2.0 + planes.fit_radius_max);
  EXPECT_DOUBLE_EQ(PlaneReportRange(m), 5.5);
  EXPECT_DOUBLE_EQ(SensingRange(m), 5.5);  // below the lidar's 40 m and the map's 9 m
}

// The fields whose part names them otherwise than the file (MissionConfig::Validate()) are
// refused by the loader as it reads them, under the file's name.
TEST(LoadMission, FieldsNamedOtherwiseInTheConfigAreCheckedAsRead) {
  const std::string w = "world: world.yaml\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"vehicle: {inertia: [0.1, 0, 0.1]}", "vehicle.inertia[1] = 0: must be > 0"},
      {"vehicle: {drag_area: -1}", "vehicle.drag_area = -1: must be >= 0"},
      {"controller: {inertia: [0.1, 0.1, -1]}", "controller.inertia[2] = -1: must be > 0"},
      {"controller: {observer_bandwidth: 0}", "controller.observer_bandwidth = 0: must be > 0"},
      {"controller: {observer_mass: 0}", "controller.observer_mass = 0: must be > 0"},
      {"controller: {prefilter_bandwidth: 0}", "controller.prefilter_bandwidth = 0: must be > 0"},
      {"pilot: {goal: [0, .nan, 0]}", "pilot.goal[1] = .nan: must be a finite number"},
      {"pilot: {kind: random, random: {theta: 0}}", "pilot.random.theta = 0: must be > 0"},
      {"pilot: {kind: random, random: {max_speed: 0}}", "pilot.random.max_speed = 0: must be > 0"},
      {"vehicle: {shape: {radius: 0}}", "vehicle.shape.radius = 0: must be > 0"},
      {"avoidance: {braking: {velocity_loop_lag: -1}}",
       "avoidance.braking.velocity_loop_lag = -1: must be >= 0"},
  };
  for (const auto& [yaml, expected] : cases) {
    const std::string message = ParseError(w + yaml + "\n");
    EXPECT_NE(message.find(expected), std::string::npos) << yaml << "\n  message: " << message;
  }
}

TEST(SelectLaw, AnotherLawDropsTheMissionsLawParametersTheSameLawKeepsThem) {
  MissionConfig m = Parse("world: world.yaml\navoidance: {law: px4, px4: {max_accel: 3}}\n");
  SelectLaw(m.avoidance, "px4");
  EXPECT_EQ(m.avoidance.law_parameters.size(), 1u);
  SelectLaw(m.avoidance, "none");
  EXPECT_EQ(m.avoidance.law, "none");
  EXPECT_TRUE(m.avoidance.law_parameters.empty());
}

// Random bytes and truncations of a valid file: always a MissionLoadError, never a crash or hang.
TEST(LoadMission, MalformedTextNeverCrashes) {
  const std::string valid =
      "world: world.yaml\nstart: {position: [0, 0, -2], yaw: 0}\npilot:\n  kind: careless\n"
      "  speed: 4\nperception:\n  lidar: {beams: 16, noise: {range_sigma: 0.01}}\n";
  for (std::size_t n = 0; n < valid.size(); ++n) {
    try {
      Parse(valid.substr(0, n));
    } catch (const MissionLoadError&) {
    }
  }
  std::uint64_t state = 12345;
  for (int trial = 0; trial < 200; ++trial) {
    std::string text = valid;
    for (int k = 0; k < 4; ++k) {
      state = state * 6364136223846793005ull + 1442695040888963407ull;
      const std::size_t at = static_cast<std::size_t>(state >> 33) % text.size();
      text[at] = static_cast<char>((state >> 20) & 0x7f);
    }
    try {
      Parse(text);
    } catch (const MissionLoadError&) {
    }
  }
  SUCCEED();
}

// Every bundled mission loads, and so does the world it names.
TEST(BundledMissions, EveryMissionFileLoads) {
  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(kMissions)) {
    if (entry.path().extension() == ".yaml") files.push_back(entry.path().string());
  }
  EXPECT_GE(files.size(), 4u);
  for (const std::string& file : files) {
    SCOPED_TRACE(file);
    MissionConfig m;
    ASSERT_NO_THROW(m = LoadMission(file));
    EXPECT_NO_THROW(LoadWorld(m.world_file));
  }
}

TEST(BundledMissions, TheirSettingsAreTheDocumentedOnes) {
  const MissionConfig forest = LoadMission(kMissions + "/forest.yaml");
  EXPECT_EQ(forest.world_file, Normal(kRoot + "/worlds/forest.yaml"));
  EXPECT_EQ(forest.pilot.kind, PilotKind::kCareless);
  EXPECT_DOUBLE_EQ(forest.pilot.speed, 4.0);
  ExpectVectorEq(forest.start.p_I, Eigen::Vector3d(0, 0, -2));
  ExpectVectorEq(forest.goal.p_I, Eigen::Vector3d(60, 0, -2));
  ExpectVectorEq(forest.pilot.goal_I, forest.goal.p_I);
  EXPECT_EQ(forest.perception.mode, PerceptionMode::kLidar);
  EXPECT_DOUBLE_EQ(forest.duration, 40.0);

  // The wall's face is the plane x = 0: the start is 20 m in front of it, the goal behind it.
  const MissionConfig wall = LoadMission(kMissions + "/wall.yaml");
  EXPECT_EQ(wall.world_file, Normal(kRoot + "/worlds/wall.yaml"));
  EXPECT_DOUBLE_EQ(wall.pilot.speed, 6.0);
  EXPECT_DOUBLE_EQ(wall.start.p_I.x(), -20.0);
  EXPECT_GT(wall.goal.p_I.x(), 1.0);  // beyond the 1 m slab

  const MissionConfig corridor = LoadMission(kMissions + "/corridor.yaml");
  EXPECT_EQ(corridor.world_file, Normal(kRoot + "/worlds/corridor.yaml"));
  EXPECT_EQ(corridor.pilot.kind, PilotKind::kCareless);
  EXPECT_GT(corridor.goal.p_I.y(), 1.5);  // round the corner, in the east leg

  const MissionConfig room = LoadMission(kMissions + "/room.yaml");
  EXPECT_EQ(room.world_file, Normal(kRoot + "/worlds/room.yaml"));
  EXPECT_EQ(room.pilot.kind, PilotKind::kRandom);
  EXPECT_FALSE(room.goal.enabled);
  EXPECT_DOUBLE_EQ(room.duration, 30.0);
}

}  // namespace
}  // namespace hoverguard
