// The replay document: base64 against RFC 4648's vectors, the display decimation against brute
// force, the document's counts against the recording, and CheckReplayDocument's refusals.
#include "src/report/replay_document.h"

#include <cmath>
#include <cstring>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "src/report/base64.h"
#include "src/report/display_mesh.h"
#include "src/report/run_replay.h"
#include "src/validation/point_triangle.h"
#include "src/world/primitives.h"

namespace hoverguard {
namespace {

TEST(Base64Test, Rfc4648VectorsBothWays) {
  const std::pair<const char*, const char*> vectors[] = {
      {"", ""}, {"f", "Zg=="}, {"fo", "Zm8="}, {"foo", "Zm9v"}, {"foob", "Zm9vYg=="},
      {"fooba", "Zm9vYmE="}, {"foobar", "Zm9vYmFy"}};
  for (const auto& [plain, coded] : vectors) {
    EXPECT_EQ(Base64Encode(plain, std::strlen(plain)), coded);
    const std::vector<std::uint8_t> back = Base64Decode(coded, "v");
    EXPECT_EQ(std::string(back.begin(), back.end()), plain);
  }
  EXPECT_THROW(Base64Decode("Zm9", "field.x"), std::invalid_argument);
  EXPECT_THROW(Base64Decode("Zm!v", "field.x"), std::invalid_argument);
  EXPECT_THROW(Base64Decode("Z=9v", "field.x"), std::invalid_argument);
}

WorldModel SphereWorld(int subdivisions) {
  WorldModel world;
  world.objects.push_back(MakeSphere("ball", Eigen::Vector3d(10.0, -3.0, -2.0), 1.5, subdivisions));
  world.objects.back().id = 0;
  Eigen::Isometry3d box_pose = Eigen::Isometry3d::Identity();
  world.objects.push_back(MakeBox("box", box_pose, Eigen::Vector3d(1, 2, 3)));
  world.objects.back().id = 1;
  return world;
}

double DistanceToMesh(const TriangleMesh& mesh, const Eigen::Vector3d& p) {
  double best = INFINITY;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    best = std::min(best, std::sqrt(ClosestPointOnTriangle(p, mesh.vertices_I[t[0]], mesh.vertices_I[t[1]],
                                                           mesh.vertices_I[t[2]]).squared_distance));
  }
  return best;
}

TEST(DisplayMeshTest, UnderTheBudgetTheJudgesTrianglesExactly) {
  const WorldModel world = SphereWorld(3);
  const Eigen::Vector3d origin(4, 5, -6);
  const std::vector<DisplayMesh> meshes = MakeDisplayMeshes(world, origin, 1000000);
  ASSERT_EQ(meshes.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    const TriangleMesh& m = world.objects[k].mesh;
    ASSERT_EQ(meshes[k].indices.size(), 3 * m.triangles.size());
    ASSERT_EQ(meshes[k].vertices.size(), 3 * m.vertices_I.size());
    for (std::size_t i = 0; i < m.vertices_I.size(); ++i) {
      for (int a = 0; a < 3; ++a) {
        EXPECT_NEAR(meshes[k].vertices[3 * i + a], m.vertices_I[i][a] - origin[a], 1e-5);
      }
    }
    EXPECT_EQ(meshes[k].source_triangles, m.triangles.size());
  }
  EXPECT_EQ(meshes[0].name, "ball");
  EXPECT_EQ(meshes[1].kind, "box");
}

TEST(DisplayMeshTest, OverTheBudgetDecimatedNearTheSurface) {
  const WorldModel world = SphereWorld(5);  // thousands of triangles
  const std::size_t total = world.TriangleCount();
  ASSERT_GT(total, 2000u);
  const std::size_t budget = 400;
  const Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  const std::vector<DisplayMesh> meshes = MakeDisplayMeshes(world, origin, budget);
  const std::size_t sphere_triangles = meshes[0].indices.size() / 3;
  const double share = double(budget) * world.objects[0].mesh.triangles.size() / total;
  EXPECT_LE(sphere_triangles, share);
  EXPECT_GT(sphere_triangles, share / 20);  // not collapsed to nothing
  EXPECT_EQ(meshes[1].indices.size() / 3, world.objects[1].mesh.triangles.size());  // small: exact
  // Every display vertex is a cluster mean of surface vertices: within 0.5 m of the sphere
  // (radius 1.5 m) and never outside it.
  for (std::size_t i = 0; i < meshes[0].vertices.size(); i += 3) {
    const Eigen::Vector3d p(meshes[0].vertices[i], meshes[0].vertices[i + 1], meshes[0].vertices[i + 2]);
    EXPECT_LT(DistanceToMesh(world.objects[0].mesh, p), 0.5);
    EXPECT_LE((p - Eigen::Vector3d(10, -3, -2)).norm(), 1.5 + 1e-5);
  }
}

WorldModel WallWorld() {
  WorldModel world;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(0.5, 0.0, 0.0);
  world.objects.push_back(MakeBox("wall", pose, Eigen::Vector3d(1.0, 60.0, 60.0)));
  world.objects.back().id = 0;
  world.source = "test wall";
  return world;
}

MissionConfig IntoTheWall(bool avoid) {
  MissionConfig mission;
  mission.world_file = "test wall";
  mission.perception.mode = PerceptionMode::kLidar;
  mission.start.p_I = Eigen::Vector3d(-10.0, 0.0, -2.0);
  mission.goal.p_I = Eigen::Vector3d(20.0, 0.0, -2.0);
  mission.pilot.kind = PilotKind::kCareless;
  mission.pilot.speed = 3.0;
  mission.pilot.goal_I = mission.goal.p_I;
  mission.duration = 6.0;
  if (!avoid) {
    mission.avoidance.chi.kappa_star = 1e-9;
    mission.avoidance.braking.enabled = false;
    mission.avoidance.derive_braking = false;
    mission.avoidance.clamp_stick_speed = false;
  }
  return mission;
}

TEST(ReplayDocumentTest, CountsAndEventOfACollidedRun) {
  const MissionConfig mission = IntoTheWall(false);
  const WorldModel world = WallWorld();
  const RecordedRun run = FlyRecorded(mission, world);
  ASSERT_TRUE(run.result.collided);
  const std::string text = ReplayDocumentJson(mission, run.result, world, run.recording);
  const ReplayCounts c = CheckReplayDocument(text, "doc");
  EXPECT_EQ(c.frames, static_cast<long>(run.recording.frames.size()));
  EXPECT_EQ(c.scans, run.result.perception_updates);
  long planes = 0, points = 0;
  for (const ReplayScan& s : run.recording.scans) {
    planes += static_cast<long>(s.planes.size());
    points += static_cast<long>(s.points_L.size());
  }
  EXPECT_EQ(c.planes, planes);
  EXPECT_EQ(c.points, points);
  EXPECT_EQ(c.obstacles, 1);
  EXPECT_EQ(c.triangles, 12);
  const nlohmann::json doc = nlohmann::json::parse(text);
  const Eigen::Vector3d origin(doc["origin_m"][0], doc["origin_m"][1], doc["origin_m"][2]);
  EXPECT_EQ(doc["event"]["kind"], "collision");
  EXPECT_EQ(doc["event"]["object_name"], "wall");
  EXPECT_NEAR(doc["event"]["p"][0].get<double>() + origin.x(), run.result.collision.contact_I.x(), 1e-9);
  // Frame positions decode to the run's, relative to the origin, in float.
  const std::vector<std::uint8_t> bytes = Base64Decode(doc["frames"]["p"], "p");
  std::vector<float> p(bytes.size() / 4);
  std::memcpy(p.data(), bytes.data(), bytes.size());
  for (std::size_t i = 0; i < run.recording.frames.size(); ++i) {
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(p[3 * i + a] + origin[a], run.recording.frames[i].p_I[a], 1e-5);
    }
  }
}

TEST(ReplayDocumentTest, MinimumClearanceEventNamesTheNearestObstacle) {
  const MissionConfig mission = IntoTheWall(true);
  const WorldModel world = WallWorld();
  const RecordedRun run = FlyRecorded(mission, world);
  ASSERT_FALSE(run.result.collided);
  const nlohmann::json doc = nlohmann::json::parse(
      ReplayDocumentJson(mission, run.result, world, run.recording));
  ASSERT_EQ(doc["event"]["kind"], "min_clearance");
  EXPECT_EQ(doc["event"]["object_id"], 0);
  // The wall's face is x = 0: the nearest point is there, at the vehicle's y and z.
  const double origin_x = doc["origin_m"][0];
  EXPECT_NEAR(doc["event"]["p"][0].get<double>() + origin_x, 0.0, 1e-9);
}

std::vector<float> Floats(const nlohmann::json& field) {
  const std::vector<std::uint8_t> bytes = Base64Decode(field.get<std::string>(), "f");
  std::vector<float> v(bytes.size() / 4);
  std::memcpy(v.data(), bytes.data(), bytes.size());
  return v;
}

TEST(ReplayDocumentTest, GroundAndObstacleClearanceApartAddUpToTheJudges) {
  const MissionConfig mission = IntoTheWall(true);
  WorldModel world = WallWorld();
  world.objects.push_back(MakeGroundPlane("ground", 0.0, 200.0));
  world.objects.back().id = 1;
  const RecordedRun run = FlyRecorded(mission, world);
  const nlohmann::json doc = nlohmann::json::parse(
      ReplayDocumentJson(mission, run.result, world, run.recording));
  const std::vector<float> ground = Floats(doc["frames"]["ground_clearance"]);
  const std::vector<float> other = Floats(doc["frames"]["obstacle_clearance"]);
  const std::vector<std::uint8_t> id_bytes = Base64Decode(doc["frames"]["nearest_id"], "id");
  std::vector<std::int32_t> nearest(id_bytes.size() / 4);
  std::memcpy(nearest.data(), id_bytes.data(), id_bytes.size());
  ASSERT_EQ(ground.size(), run.recording.frames.size());
  long compared = 0;
  for (std::size_t i = 0; i < ground.size(); ++i) {
    const ReplayFrame& f = run.recording.frames[i];
    // Analytic: the ground is z = 0, the wall's face x = 0; the sphere's radius 0.35 m.
    EXPECT_NEAR(ground[i], -f.p_I.z() - 0.35, 1e-5);
    if (-f.p_I.x() <= mission.validation.clearance_radius - 1e-6) {  // the judge's query radius
      EXPECT_NEAR(other[i], -f.p_I.x() - 0.35, 1e-5);
      EXPECT_EQ(nearest[i], -f.p_I.x() < -f.p_I.z() ? 0 : 1);
    } else if (-f.p_I.x() > mission.validation.clearance_radius + 1e-6) {
      EXPECT_TRUE(std::isnan(other[i]));
    }
    if (std::isfinite(f.clearance)) {  // the judge's is the smaller of the two
      EXPECT_NEAR(std::min(ground[i], std::isnan(other[i]) ? INFINITY : other[i]), f.clearance, 1e-5);
      ++compared;
    }
  }
  EXPECT_GT(compared, 100);
  // Not reached within 6 s, still moving: a timeout, with the distance left.
  EXPECT_EQ(doc["outcome"]["kind"], "timeout");
  EXPECT_NEAR(doc["outcome"]["goal_distance_m"].get<double>(),
              (run.recording.frames.back().p_I - mission.goal.p_I).norm(), 1e-9);
}

TEST(ReplayDocumentTest, RefusesTruncatedAndMalformedDocumentsNamingTheField) {
  const MissionConfig mission = IntoTheWall(true);
  mission.Validate();
  const WorldModel world = WallWorld();
  const RecordedRun run = FlyRecorded(mission, world);
  const std::string text = ReplayDocumentJson(mission, run.result, world, run.recording);
  auto message = [](const std::string& t) {
    try {
      CheckReplayDocument(t, "dir/replay.json");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message(text.substr(0, text.size() / 2)).find("dir/replay.json: not a replay document"),
            std::string::npos);
  nlohmann::json doc = nlohmann::json::parse(text);
  doc["version"] = 7;
  EXPECT_NE(message(doc.dump()).find("version = 7"), std::string::npos);
  doc = nlohmann::json::parse(text);
  doc["frames"]["count"] = doc["frames"]["count"].get<long>() + 1;
  EXPECT_NE(message(doc.dump()).find("frames.t:"), std::string::npos) << message(doc.dump());
  doc = nlohmann::json::parse(text);
  doc["scans"].erase("plane_n");
  EXPECT_NE(message(doc.dump()).find("scans.plane_n: missing"), std::string::npos);
  doc = nlohmann::json::parse(text);
  doc["obstacles"][0]["indices"] = Base64Array(std::vector<std::uint32_t>{0, 1, 99});
  EXPECT_NE(message(doc.dump()).find("obstacles[0].indices: 99 beyond"), std::string::npos);
  doc = nlohmann::json::parse(text);
  doc["format"] = "other";
  EXPECT_NE(message(doc.dump()).find("format"), std::string::npos);
}

}  // namespace
}  // namespace hoverguard
