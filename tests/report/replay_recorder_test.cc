// The replay recorder against the mission's own telemetry and counters, flying a lidar mission
// toward a wall (tracked planes, sigma_i > 0) and an oracle one.
#include "src/report/replay_recorder.h"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "src/report/run_replay.h"
#include "src/vehicle/rigid_body_dynamics.h"
#include "src/world/primitives.h"

namespace hoverguard {
namespace {

WorldModel WallWorld() {  // the face toward the start is x = 0
  WorldModel world;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(0.5, 0.0, 0.0);
  world.objects.push_back(MakeBox("wall", pose, Eigen::Vector3d(1.0, 60.0, 60.0)));
  world.objects.back().id = 0;
  world.source = "test wall";
  return world;
}

MissionConfig TowardTheWall(PerceptionMode mode) {
  MissionConfig mission;
  mission.world_file = "test wall";
  mission.perception.mode = mode;
  mission.start.p_I = Eigen::Vector3d(-12.0, 0.0, -2.0);
  mission.goal.p_I = Eigen::Vector3d(20.0, 0.0, -2.0);
  mission.pilot.kind = PilotKind::kCareless;
  mission.pilot.speed = 3.0;
  mission.pilot.goal_I = mission.goal.p_I;
  mission.duration = 8.0;
  return mission;
}

void ExpectRecordingMatchesTheRun(const RecordedRun& run, std::size_t max_points) {
  const MissionResult& r = run.result;
  const ReplayRecording& rec = run.recording;
  ASSERT_EQ(rec.frames.size(), r.telemetry.size());  // one frame per log tick
  ASSERT_EQ(static_cast<long>(rec.scans.size()), r.perception_updates);
  long with_sigma = 0;
  for (std::size_t i = 0; i < rec.frames.size(); ++i) {
    const ReplayFrame& f = rec.frames[i];
    const TelemetrySample& s = r.telemetry[i];
    EXPECT_EQ(f.t, s.t);
    EXPECT_EQ(f.p_I, s.p_I);
    EXPECT_EQ(f.v_I, s.v_I);
    EXPECT_EQ(f.stick_I, s.stick_I);
    EXPECT_EQ(f.xdot_r_I, s.xdot_r_I);
    EXPECT_EQ(f.thrust, s.thrust);
    EXPECT_EQ(f.sigma_sum, s.sigma_sum);
    EXPECT_TRUE(f.clearance == s.clearance || (std::isnan(f.clearance) && std::isnan(s.clearance)));
    // The attitude: the quaternion gives the telemetry's roll, pitch, yaw; tilt = acos(cos r cos p).
    const Eigen::Quaterniond q(f.q_IB[0], f.q_IB[1], f.q_IB[2], f.q_IB[3]);
    EXPECT_NEAR(q.norm(), 1.0, 1e-12);
    EXPECT_LT((RollPitchYaw(q.toRotationMatrix()) - s.rpy).norm(), 1e-9);
    const double tilt = std::acos(std::cos(s.rpy.x()) * std::cos(s.rpy.y())) * 180.0 / M_PI;
    EXPECT_NEAR(f.tilt_deg, tilt, 1e-6);
    // hua: the largest recorded sigma_i is the law's sigma_max.
    double largest = 0.0;
    for (const auto& entry : f.sigma) largest = std::max(largest, entry.second);
    EXPECT_NEAR(largest, s.sigma_max, 1e-12) << "t = " << f.t;
    if (!f.sigma.empty()) ++with_sigma;
  }
  EXPECT_GT(with_sigma, 10);  // the wall came within d*
  long planes = 0;
  for (const ReplayScan& scan : rec.scans) {
    EXPECT_LE(scan.points_L.size(), max_points);
    EXPECT_LE(scan.points_L.size(), scan.returns_total);
    if (scan.returns_total > 0) {
      EXPECT_GE(scan.points_L.size(), std::min<std::size_t>(scan.returns_total, max_points / 2));
    }
    for (const ReplayPlane& plane : scan.planes) {
      ++planes;
      EXPECT_NEAR(plane.n_I.norm(), 1.0, 1e-9);
      // The wall's face: normal -x, contact on x = 0 (the lidar's fit within centimetres).
      EXPECT_GT(-plane.n_I.x(), 0.95);
      EXPECT_NEAR(plane.contact_I.x(), 0.0, 0.1);
    }
  }
  EXPECT_GT(planes, 0);
}

TEST(ReplayRecorderTest, LidarRunRecordsWhatTheTelemetryAndScansHold) {
  const RecordedRun run = FlyRecorded(TowardTheWall(PerceptionMode::kLidar), WallWorld());
  ASSERT_TRUE(run.result.completed);
  ExpectRecordingMatchesTheRun(run, 600);
  // Every return of a lidar scan is on the wall (the only object): x within noise of 0.
  long points = 0;
  for (const ReplayScan& scan : run.recording.scans) {
    for (const Eigen::Vector3f& p : scan.points_L) {
      EXPECT_NEAR(scan.origin_I.x() + p.x(), 0.0, 0.2);
      ++points;
    }
  }
  EXPECT_GT(points, 1000);
}

TEST(ReplayRecorderTest, OracleRunRecordsPlanesWithoutReturns) {
  const RecordedRun run = FlyRecorded(TowardTheWall(PerceptionMode::kOracle), WallWorld());
  ASSERT_TRUE(run.result.completed);
  ExpectRecordingMatchesTheRun(run, 600);
  for (const ReplayScan& scan : run.recording.scans) EXPECT_EQ(scan.returns_total, 0u);  // hua needs none
}

TEST(ReplayRecorderTest, RecordingDoesNotChangeTheRun) {
  const MissionConfig mission = TowardTheWall(PerceptionMode::kLidar);
  const WorldModel world = WallWorld();
  const MissionResult plain = RunMission(mission, world);
  const RecordedRun recorded = FlyRecorded(mission, world);
  ASSERT_EQ(plain.telemetry.size(), recorded.result.telemetry.size());
  for (std::size_t i = 0; i < plain.telemetry.size(); ++i) {
    ASSERT_EQ(plain.telemetry[i].p_I, recorded.result.telemetry[i].p_I) << i;
  }
  EXPECT_EQ(plain.min_clearance_m, recorded.result.min_clearance_m);
}

}  // namespace
}  // namespace hoverguard
