// Whole oracle missions in the worlds of the oracle issue: a one-piece building whose terrain ring
// is nearer than its walls, and a wall split into 50 coplanar pieces (split: node).
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "src/mission/mission_runner.h"

namespace hoverguard {
namespace {

using Eigen::Vector3d;

void AddQuad(TriangleMesh* mesh, const Vector3d& a, const Vector3d& b, const Vector3d& c,
             const Vector3d& d) {
  const int base = static_cast<int>(mesh->vertices_I.size());
  for (const Vector3d& v : {a, b, c, d}) mesh->vertices_I.push_back(v);
  mesh->triangles.emplace_back(base, base + 1, base + 2);
  mesh->triangles.emplace_back(base, base + 2, base + 3);
}

// The building x in [10, 20], y in [-10, 10], 8 m tall (walls and roof wound outward), and the
// terrain round it out to 40 m.
void AddBuilding(TriangleMesh* mesh) {
  const double x0 = 10, x1 = 20, y0 = -10, y1 = 10, top = -8;
  AddQuad(mesh, {x0, y0, 0}, {x0, y1, 0}, {x0, y1, top}, {x0, y0, top});
  AddQuad(mesh, {x1, y0, 0}, {x1, y0, top}, {x1, y1, top}, {x1, y1, 0});
  AddQuad(mesh, {x0, y0, 0}, {x0, y0, top}, {x1, y0, top}, {x1, y0, 0});
  AddQuad(mesh, {x0, y1, 0}, {x1, y1, 0}, {x1, y1, top}, {x0, y1, top});
  AddQuad(mesh, {x0, y0, top}, {x0, y1, top}, {x1, y1, top}, {x1, y0, top});
}

// Wound with the normals up (-z, NED): the solid is below.
void AddRing(TriangleMesh* mesh) {
  AddQuad(mesh, {-40, -40, 0}, {-40, 40, 0}, {10, 40, 0}, {10, -40, 0});
  AddQuad(mesh, {20, -40, 0}, {20, 40, 0}, {40, 40, 0}, {40, -40, 0});
  AddQuad(mesh, {10, -40, 0}, {10, -10, 0}, {20, -10, 0}, {20, -40, 0});
  AddQuad(mesh, {10, 10, 0}, {10, 40, 0}, {20, 40, 0}, {20, 10, 0});
}

MissionConfig TowardTheBuilding(double speed, double height) {
  MissionConfig mission;
  mission.world_file = "test building";
  mission.perception.mode = PerceptionMode::kOracle;
  mission.start.p_I = Vector3d(-5.0, 1.0, -height);
  mission.goal.p_I = Vector3d(30.0, 1.0, -height);
  mission.pilot.kind = PilotKind::kCareless;
  mission.pilot.speed = speed;
  mission.pilot.goal_I = mission.goal.p_I;
  mission.duration = 12.0;
  return mission;
}

TEST(OracleMissions, TerrainRingOfAOnePieceBuildingDoesNotHideItsWall) {
  // 1 m above the terrain the ground is nearer than the wall until the last metre: an oracle
  // giving one plane per object gave the ground's only until then, and the vehicle (stick clamped
  // to the safe 4.6 m/s) came within 0.28 m of the wall, tilting 78 deg. With both planes its
  // nearest approach is the ground's 0.65 m (1 m less the 0.35 m radius), tilting 50 deg.
  WorldModel world;
  world.source = "test building";
  WorldObject building;
  building.name = "building";
  AddBuilding(&building.mesh);
  AddRing(&building.mesh);
  world.objects.push_back(building);
  const MissionResult r = RunMission(TowardTheBuilding(5.0, 1.0), world);
  EXPECT_FALSE(r.collided);
  EXPECT_FALSE(r.goal_reached);
  EXPECT_NEAR(r.min_clearance_m, 0.65, 0.01);
  EXPECT_GE(r.mean_planes, 1.5);  // the ground and the wall
  EXPECT_LT(r.max_tilt_deg, 60.0);
}

TEST(OracleMissions, WallSplitIntoFiftyPiecesFliesLikeTheWallInOnePiece) {
  const auto wall_world = [](int pieces) {
    WorldModel world;
    world.source = "test building";
    for (int k = 0; k < pieces; ++k) {
      WorldObject piece;
      piece.id = k;
      piece.name = "wall/" + std::to_string(k);
      const double y0 = -25.0 + 50.0 * k / pieces, y1 = -25.0 + 50.0 * (k + 1) / pieces;
      AddQuad(&piece.mesh, {10, y0, 0}, {10, y1, 0}, {10, y1, -8}, {10, y0, -8});
      world.objects.push_back(piece);
    }
    return world;
  };
  const MissionConfig mission = TowardTheBuilding(6.0, 2.0);
  const MissionResult one = RunMission(mission, wall_world(1));
  const MissionResult split = RunMission(mission, wall_world(50));
  for (const MissionResult* r : {&one, &split}) {
    EXPECT_FALSE(r->collided);
    EXPECT_GT(r->min_clearance_m, 0.6);
    EXPECT_LT(r->max_tilt_deg, 60.0);
  }
  // One plane either way, so the same flight up to rounding.
  EXPECT_NEAR(split.min_clearance_m, one.min_clearance_m, 1e-6);
  EXPECT_NEAR(split.max_tilt_deg, one.max_tilt_deg, 1e-6);
  EXPECT_NEAR(split.mean_planes, one.mean_planes, 1e-9);
}

}  // namespace
}  // namespace hoverguard
