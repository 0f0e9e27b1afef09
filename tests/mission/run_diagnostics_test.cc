// The diagnostics a run's reader needs (issue 10 item 4): telemetry.csv's per-row nearest
// object and clearances to the ground and to the other obstacles apart, against brute force over
// every triangle; the goal status (reached, collided, stuck, timeout, no_goal) of flights built to
// end each way, with where a stuck run stopped and before which obstacle; and the intervention
// share split by obstacle.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "src/mission/mission_report.h"
#include "src/mission/mission_runner.h"
#include "src/validation/point_triangle.h"
#include "src/world/primitives.h"
#include "tests/scratch_dir.h"

namespace hoverguard {
namespace {

constexpr double kRadius = 0.35;  // the default sphere

// The ground z = 0 (id 0), a wall whose face toward the start is x = 0 (id 1) and a post beside
// the path (id 2).
WorldModel WallOnGround() {
  WorldModel world;
  world.objects.push_back(MakeGroundPlane("ground", 0.0, 200.0));
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(0.5, 0.0, -10.0);
  world.objects.push_back(MakeBox("wall", pose, Eigen::Vector3d(1.0, 60.0, 20.0)));
  pose.translation() = Eigen::Vector3d(-6.0, 2.5, -5.0);
  world.objects.push_back(MakeBox("post, the \"tall\" one", pose, Eigen::Vector3d(0.4, 0.4, 10.0)));
  for (std::size_t i = 0; i < world.objects.size(); ++i) world.objects[i].id = static_cast<int>(i);
  world.source = "test wall on ground";
  return world;
}

MissionConfig TowardTheWall(double height, double duration) {
  MissionConfig mission;
  mission.world_file = "test wall on ground";
  mission.perception.mode = PerceptionMode::kOracle;
  mission.start.p_I = Eigen::Vector3d(-12.0, 0.0, -height);
  mission.goal.p_I = Eigen::Vector3d(20.0, 0.0, -height);
  mission.pilot.kind = PilotKind::kCareless;
  mission.pilot.speed = 3.0;
  mission.pilot.goal_I = mission.goal.p_I;
  mission.duration = duration;
  return mission;
}

double BruteDistance(const WorldObject& object, const Eigen::Vector3d& p) {
  double best = INFINITY;
  for (const Eigen::Vector3i& t : object.mesh.triangles) {
    const TriangleMesh& m = object.mesh;
    best = std::min(best, std::sqrt(ClosestPointOnTriangle(p, m.vertices_I[t[0]], m.vertices_I[t[1]],
                                                           m.vertices_I[t[2]]).squared_distance));
  }
  return best;
}

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> cells(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
      cells.back() += '"';
      ++i;
    } else if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      cells.emplace_back();
    } else {
      cells.back() += c;
    }
  }
  return cells;
}

TEST(RunDiagnosticsTest, ClearancesApartAndNearestObjectPerRowMatchBruteForce) {
  const WorldModel world = WallOnGround();
  const MissionConfig mission = TowardTheWall(2.0, 8.0);
  const MissionResult r = RunMission(mission, world);
  ASSERT_TRUE(r.completed) << r.failure.message;
  ASSERT_GT(r.telemetry.size(), 300u);
  const double reach = mission.validation.clearance_radius;
  long obstacle_rows = 0, post_rows = 0;
  for (const TelemetrySample& s : r.telemetry) {
    const double ground = BruteDistance(world.objects[0], s.p_I);
    const double wall = BruteDistance(world.objects[1], s.p_I), post = BruteDistance(world.objects[2], s.p_I);
    ASSERT_LT(ground, reach);  // 2 m up: the ground is always within reach
    EXPECT_NEAR(s.ground_clearance, ground - kRadius, 1e-9) << "t = " << s.t;
    const double other = std::min(wall, post);
    if (other < reach - 1e-9) {
      EXPECT_NEAR(s.obstacle_clearance, other - kRadius, 1e-9) << "t = " << s.t;
      EXPECT_EQ(s.obstacle_id, wall < post ? 1 : 2) << "t = " << s.t;
      ++obstacle_rows;
      post_rows += post < wall;
    } else if (other > reach + 1e-9) {
      EXPECT_TRUE(std::isnan(s.obstacle_clearance)) << "t = " << s.t;
      EXPECT_EQ(s.obstacle_id, -1);
    }
    // The judge's clearance is the smaller of the two (a sphere's is exact), measured to nearest_id.
    const double nearest = std::min(ground, other);
    EXPECT_NEAR(s.clearance, nearest - kRadius, 1e-9) << "t = " << s.t;
    if (std::abs(ground - other) > 1e-6) {
      EXPECT_EQ(s.nearest_id, ground < other ? 0 : s.obstacle_id) << "t = " << s.t;
    }
  }
  EXPECT_GT(obstacle_rows, 100);
  EXPECT_GT(post_rows, 10);  // the post was the nearest other object for a while

  // telemetry.csv: the header is kTelemetryColumns, each row's cells those values, names quoted.
  const testing::ScratchDir scratch("run_diagnostics_csv");
  const std::string dir = scratch.path().string();
  WriteMissionOutputs(r, dir);
  std::ifstream in(dir + "/telemetry.csv");
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> header = SplitCsvLine(line);
  ASSERT_EQ(header.size(), kTelemetryColumnCount);
  for (std::size_t i = 0; i < header.size(); ++i) EXPECT_EQ(header[i], kTelemetryColumns[i]);
  std::size_t row = 0;
  bool saw_post = false;
  while (std::getline(in, line)) {
    const std::vector<std::string> cells = SplitCsvLine(line);
    ASSERT_EQ(cells.size(), kTelemetryColumnCount) << line;
    const TelemetrySample& s = r.telemetry.at(row++);
    EXPECT_NEAR(std::stod(cells[TelemetryColumn("north_m")]), s.p_I.x(), 1e-8);
    EXPECT_EQ(std::stoi(cells[TelemetryColumn("nearest_id")]), s.nearest_id);
    const std::string name = cells[TelemetryColumn("obstacle_name")];
    EXPECT_EQ(name, s.obstacle_id >= 0 ? world.objects[s.obstacle_id].name : "");
    saw_post = saw_post || name == "post, the \"tall\" one";
    if (!std::isnan(s.ground_clearance)) {
      EXPECT_NEAR(std::stod(cells[TelemetryColumn("ground_clearance_m")]), s.ground_clearance, 1e-8);
    }
  }
  EXPECT_EQ(row, r.telemetry.size());
  EXPECT_TRUE(saw_post);
  EXPECT_THROW(TelemetryColumn("x"), std::invalid_argument);
}

// The hua law holds a careless pilot in front of the wall: no progress while the stick pushes.
TEST(RunDiagnosticsTest, APilotPushingIntoAWallIsStuckBeforeIt) {
  const WorldModel world = WallOnGround();
  const MissionConfig mission = TowardTheWall(4.0, 16.0);
  const MissionResult r = RunMission(mission, world);
  ASSERT_TRUE(r.completed) << r.failure.message;
  ASSERT_FALSE(r.collided);
  ASSERT_EQ(r.goal_status, GoalStatus::kStuck);
  EXPECT_GE(r.stuck.time_s, 5.0);
  EXPECT_LT(r.stuck.time_s, 16.0);
  EXPECT_LT(r.stuck.p_I.x(), -kRadius);  // before the wall, 4 m up
  EXPECT_NEAR(r.stuck.goal_distance_m, (mission.goal.p_I - r.stuck.p_I).norm(), 1e-12);
  ASSERT_FALSE(r.stuck.obstacles.empty());
  EXPECT_EQ(r.stuck.obstacles.front().name, "wall");
  EXPECT_NEAR(r.stuck.obstacles.front().clearance_m, -r.stuck.p_I.x() - kRadius, 1e-9);
  for (const ObstacleInFront& o : r.stuck.obstacles) EXPECT_NE(o.name, "ground");  // below, not in front
  // The row it names is where the vehicle was then.
  bool found = false;
  for (const TelemetrySample& s : r.telemetry) {
    if (s.t == r.stuck.time_s) found = (s.p_I - r.stuck.p_I).norm() == 0.0;
  }
  EXPECT_TRUE(found);
  const nlohmann::json s = nlohmann::json::parse(MissionSummaryJson(r));
  EXPECT_EQ(s["goal_status"], "stuck");
  EXPECT_EQ(s["stuck_at"]["obstacles_in_front"][0]["obstacle"], "wall");
  EXPECT_NE(MissionSummaryText(r).find("stuck at t = "), std::string::npos);

  // Its intervention, split: mostly the wall; the ground (4 m down, beyond d* = 2.5 m) never.
  double sum = r.intervention_unattributed_fraction + r.intervention_limits_fraction;
  for (const ObstacleIntervention& o : r.intervention_by_obstacle) sum += o.fraction;
  EXPECT_NEAR(sum, r.intervention_fraction, 1e-12);
  EXPECT_NEAR(r.intervention_ground_fraction + r.intervention_obstacles_fraction +
                  r.intervention_limits_fraction + r.intervention_unattributed_fraction,
              r.intervention_fraction, 1e-12);
  ASSERT_FALSE(r.intervention_by_obstacle.empty());
  EXPECT_EQ(r.intervention_by_obstacle.front().name, "wall");
  EXPECT_EQ(r.intervention_ground_fraction, 0.0);
  EXPECT_GT(r.intervention_by_obstacle.front().fraction, 0.5);
}

// 2 m up, inside d* = 2.5 m of the ground: the ground's sigma is felt from the start.
TEST(RunDiagnosticsTest, InterventionIsSplitBetweenTheGroundAndTheWall) {
  const WorldModel world = WallOnGround();
  const MissionResult r = RunMission(TowardTheWall(2.0, 12.0), world);
  ASSERT_TRUE(r.completed);
  EXPECT_GT(r.intervention_ground_fraction, 0.05);
  EXPECT_GT(r.intervention_obstacles_fraction, 0.05);
  EXPECT_NEAR(r.intervention_ground_fraction + r.intervention_obstacles_fraction +
                  r.intervention_limits_fraction + r.intervention_unattributed_fraction,
              r.intervention_fraction, 1e-12);
  for (const ObstacleIntervention& o : r.intervention_by_obstacle) {
    EXPECT_EQ(o.ground, o.name == "ground");
  }
  const nlohmann::json s = nlohmann::json::parse(MissionSummaryJson(r));
  EXPECT_NEAR(s["intervention_by_obstacle"]["ground_fraction"].get<double>(),
              r.intervention_ground_fraction, 1e-15);
  EXPECT_TRUE(std::isfinite(r.clearance_apart.obstacle_min_m));
  EXPECT_EQ(s["clearance_apart"]["obstacle"], world.objects[r.clearance_apart.obstacle_min_id].name);
}

TEST(RunDiagnosticsTest, GoalStatusOfEachWayARunEnds) {
  const WorldModel world = WallOnGround();
  {  // the goal before the wall: reached
    MissionConfig m = TowardTheWall(4.0, 10.0);
    m.goal.p_I = m.pilot.goal_I = Eigen::Vector3d(-4.0, 0.0, -4.0);
    EXPECT_EQ(RunMission(m, world).goal_status, GoalStatus::kReached);
  }
  {  // still on its way when the duration runs out: a timeout
    const MissionResult r = RunMission(TowardTheWall(4.0, 3.0), world);
    EXPECT_FALSE(r.goal_reached);
    EXPECT_EQ(r.goal_status, GoalStatus::kTimeout);
    EXPECT_EQ(nlohmann::json::parse(MissionSummaryJson(r))["stuck_at"], nullptr);
  }
  {  // without avoidance into the wall: collided
    MissionConfig m = TowardTheWall(4.0, 10.0);
    m.avoidance.law = "none";
    const MissionResult r = RunMission(m, world);
    ASSERT_TRUE(r.collided);
    EXPECT_EQ(r.goal_status, GoalStatus::kCollided);
    EXPECT_EQ(r.intervention_fraction, 0.0);
  }
  {
    MissionConfig m = TowardTheWall(4.0, 3.0);
    m.goal.enabled = false;
    EXPECT_EQ(RunMission(m, world).goal_status, GoalStatus::kNoGoal);
  }
}

}  // namespace
}  // namespace hoverguard
