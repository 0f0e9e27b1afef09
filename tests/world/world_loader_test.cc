#include "src/world/world_loader.h"

#include <chrono>
#include <cmath>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "src/world/generators.h"
#include "tests/world/test_geometry.h"

namespace hoverguard {
namespace {

using testing::RayWorld;

const std::string kRoot = HOVERGUARD_SOURCE_DIR;
const std::string kData = kRoot + "/tests/world/data/";
const std::string kWorlds = kRoot + "/worlds/";

std::string LoadError(const std::string& path) {
  try {
    LoadWorld(path);
  } catch (const WorldLoadError& e) {
    return e.what();
  }
  return "(no error)";
}

std::string ParseError(const std::string& yaml) {
  try {
    LoadWorldFromString(yaml, "inline.yaml", kData);
  } catch (const WorldLoadError& e) {
    return e.what();
  }
  return "(no error)";
}

// Each malformed file gives a WorldLoadError whose message starts with the file and holds the
// position, the field and the value.
TEST(LoadWorld, MalformedFilesAreRefusedNamingFileFieldAndValue) {
  const std::map<std::string, std::vector<std::string>> cases = {
      {"tab_indent.yaml", {":3:1: malformed YAML: illegal tab when looking for indentation"}},
      {"malformed.yaml", {": malformed YAML: ", "end of sequence flow not found"}},
      {"empty.yaml", {": empty world file"}},
      // yaml-cpp's LoadAll never returns on this (found by fuzzing), and Load reads it as null.
      {"leading_comma.yaml", {": malformed YAML: no document could be read"}},
      {"unknown_key.yaml", {":5:43: objects[1].keep_out.margin: unknown key", "center, radius"}},
      {"top_level_key.yaml", {":2:1: object: unknown key (known here: name, seed, objects)"}},
      {"duplicate_key.yaml", {":4:5: objects[0].size: duplicate key"}},
      {"nan.yaml", {":3:19: objects[0].position[1] = .nan: must be a finite number"}},
      {"inf.yaml", {":3:14: objects[0].density = .inf: must be a finite number"}},
      {"negative_scale.yaml", {":6:12: objects[2].scale = -1: must be > 0"}},
      {"wrong_type.yaml", {":3:13: objects[0].radius = wide: expected a number"}},
      {"quoted_number.yaml", {":3:13: objects[0].radius = \"0.5\": expected a number"}},
      {"unknown_type.yaml", {":3:11: objects[1].type = pyramid: unknown type (one of mesh, box"}},
      {"missing_mesh.yaml",
       {":3:11: objects[0].path = no_such_mesh.obj: ", "no_such_mesh.obj: no such file"}},
      {"mesh_points_lines_obj.yaml",
       {"objects[0].path = points_lines.obj: ", "only points and lines (3 points, 2 lines)"}},
      {"mesh_garbage_stl.yaml", {"objects[0].path = garbage.stl: ", "binary STL: the header claims"}},
      {"mesh_not_a_mesh_stl.yaml", {"objects[0].path = not_a_mesh.stl: ", "assimp cannot read it"}},
      {"mesh_truncated_obj.yaml", {"objects[0].path = truncated.obj: ", "assimp cannot read it"}},
      {"mesh_truncated_ply.yaml", {"objects[0].path = truncated.ply: ", "PLY: the header claims 3 'vertex'"}},
      {"mesh_empty_obj.yaml", {"objects[0].path = empty.obj: ", "empty.obj: empty file"}},
      {"mesh_no_faces_obj.yaml", {":3:11: objects[0].path = no_faces.obj: ", "contains no faces"}},
      {"mesh_nan_vertex_obj.yaml", {"objects[0].path = nan_vertex.obj: ", "non-finite vertex"}},
  };
  for (const auto& [file, parts] : cases) {
    const std::string message = LoadError(kData + file);
    EXPECT_EQ(message.rfind(kData + file + ":", 0), 0u) << message;
    for (const std::string& part : parts) {
      EXPECT_NE(message.find(part), std::string::npos) << file << ": " << message;
    }
  }
}

TEST(LoadWorld, ErrorCarriesItsPositionAndFieldApart) {
  try {
    LoadWorld(kData + "negative_scale.yaml");
    FAIL();
  } catch (const WorldLoadError& e) {
    EXPECT_EQ(e.file(), kData + "negative_scale.yaml");
    EXPECT_EQ(e.line(), 6);
    EXPECT_EQ(e.column(), 12);
    EXPECT_EQ(e.field(), "objects[2].scale");
  }
}

TEST(LoadWorld, MissingOrUnreadableWorldFileIsAnError) {
  EXPECT_EQ(LoadError(kData + "nothing.yaml"), kData + "nothing.yaml: no such file");
  EXPECT_EQ(LoadError(kData), kData + ": not a regular file");
  // A mesh file given as the world: not YAML of a mapping.
  EXPECT_NE(LoadError(kData + "garbage.stl").find("garbage.stl"), std::string::npos);
}

TEST(LoadWorld, ValidateErrorsPointAtTheOffendingField) {
  // The opening's far edge passes the end of the wall: the message points at `at`'s line.
  const std::string message = ParseError(
      "objects:\n"
      "  - type: corridor\n"
      "    legs: [10]\n"
      "    openings:\n"
      "      - leg: 0\n"
      "        at: 9.8\n");
  EXPECT_NE(message.find("inline.yaml:6:13: objects[0].openings[0].at = 9.8: the opening [9.3, 10.3] m"),
            std::string::npos) << message;
  EXPECT_NE(ParseError("objects:\n  - type: forest\n    radius: [0.5, 0.2]\n")
                .find("inline.yaml:3:14: objects[0].radius[0] = 0.5 must be < objects[0].radius[1] = 0.2"),
            std::string::npos);
  EXPECT_NE(ParseError("objects:\n  - {type: corridor, legs: [5, 5], turns: [left, up]}\n")
                .find("objects[0].turns[1] = up: must be left or right"),
            std::string::npos);
  EXPECT_NE(ParseError("objects:\n  - {type: cylinder, segments: 0x10}\n")
                .find("objects[0].segments = 0x10: expected an integer"),
            std::string::npos);
  EXPECT_NE(ParseError("objects:\n  - {type: sphere, radius: !!str 2}\n")
                .find("objects[0].radius = 2: expected a number"),
            std::string::npos);
  EXPECT_NE(ParseError("objects:\n  - {type: room, floor: maybe}\n")
                .find("objects[0].floor = maybe: expected true or false"),
            std::string::npos);
  EXPECT_NE(ParseError("objects:\n  - {type: cylinder, segments: 2.5}\n").find("expected an integer"),
            std::string::npos);
  // Decimal, always: yaml-cpp alone would read 010 as octal 8.
  EXPECT_EQ(LoadWorldFromString("objects: [{type: cylinder, segments: 010}]", "s", ".")
                .objects[0].mesh.triangles.size(), 4u * 10u);
  EXPECT_NE(ParseError("objects:\n  - {type: mesh, path: two_parts.obj, frame: z_up}\n")
                .find("objects[0].frame = z_up: must be one of ned, enu, flu, y_up"),
            std::string::npos);
  EXPECT_NE(ParseError("seed: -3\n").find("inline.yaml:1:7: seed = -3: expected an integer"),
            std::string::npos);
  EXPECT_NE(ParseError("objects: {type: box}\n").find("objects = a mapping: expected a sequence"),
            std::string::npos);
  EXPECT_NE(ParseError("objects:\n  - size: [1, 1, 1]\n").find("objects[0].type: missing"),
            std::string::npos);
  EXPECT_NE(ParseError("--- {}\n--- {}\n").find("inline.yaml:2:1: holds more than one YAML document"),
            std::string::npos);
  EXPECT_NE(ParseError("just a scalar\n").find("(top level) = just a scalar: expected a mapping"),
            std::string::npos);
  // A keep-out covering the whole area: refused, not looped on.
  EXPECT_NE(ParseError("objects:\n  - type: random_boxes\n"
                       "    area: {min: [0, 0], max: [2, 2]}\n    keep_out: {radius: 50}\n")
                .find("objects[0].keep_out.radius = 50: box 0 found no place"),
            std::string::npos);
}

TEST(LoadWorld, EveryFieldIsDefaultedSoMinimalFilesWork) {
  EXPECT_TRUE(LoadWorldFromString("{}", "empty", ".").objects.empty());
  const WorldModel world = LoadWorldFromString(
      "objects: [{type: ground}, {type: box}, {type: cylinder}, {type: sphere}, {type: forest},"
      " {type: random_boxes}, {type: corridor}, {type: room}]",
      "defaults", ".");
  std::map<std::string, int> kinds;
  for (const WorldObject& o : world.objects) ++kinds[ObjectKindName(o.kind)];
  EXPECT_EQ(kinds["ground"], 1);
  int trunks = 0;
  for (const WorldObject& o : world.objects) trunks += o.name.rfind("forest_4/", 0) == 0;
  EXPECT_NEAR(trunks, 0.02 * 100 * 100, 3 * std::sqrt(200.0));  // the default forest
  EXPECT_EQ(kinds["cylinder"], 1 + trunks);
  EXPECT_EQ(kinds["sphere"], 1);
  EXPECT_EQ(world.objects[0].size, Eigen::Vector3d(200, 200, 0));
  EXPECT_EQ(world.objects[1].size, Eigen::Vector3d(1, 1, 1));
  EXPECT_EQ(world.objects[2].size, Eigen::Vector3d(0.5, 0.5, 1));
  EXPECT_EQ(world.objects[2].mesh.triangles.size(), 4u * 32u);
  EXPECT_EQ(world.objects[3].mesh.triangles.size(), 20u * 64u);
  EXPECT_EQ(world.objects[0].name, "ground_0");
  EXPECT_EQ(world.objects[4].name, "forest_4/0");
  for (std::size_t k = 0; k < world.objects.size(); ++k) EXPECT_EQ(world.objects[k].id, static_cast<int>(k));
}

TEST(LoadWorld, PrimitivePosesAreNedPositionsAndDegrees) {
  const WorldModel world = LoadWorldFromString(
      "objects:\n"
      "  - {type: box, size: [4, 2, 1], position: [10, 0, -3], rpy: [0, 0, 90]}\n"
      "  - {type: cylinder, radius: 1, length: 6, segments: 4, position: [0, 5, 0], rpy: [90, 0, 0]}\n"
      "  - {type: ground, z: 2.5, size: 10, center: [100, -50]}\n",
      "poses", ".");
  const Eigen::AlignedBox3d box = world.objects[0].mesh.Bounds();  // yaw 90 swaps x and y extents
  EXPECT_TRUE(box.min().isApprox(Eigen::Vector3d(9, -2, -3.5)));
  EXPECT_TRUE(box.max().isApprox(Eigen::Vector3d(11, 2, -2.5)));
  // Roll 90 lays the cylinder's axis (O's z) along -y... east-west, 6 m long.
  const Eigen::AlignedBox3d cyl = world.objects[1].mesh.Bounds();
  EXPECT_NEAR(cyl.max().y() - cyl.min().y(), 6.0, 1e-12);
  EXPECT_NEAR(cyl.max().z() - cyl.min().z(), 2.0, 1e-12);
  const Eigen::AlignedBox3d ground = world.objects[2].mesh.Bounds();
  EXPECT_TRUE(ground.min().isApprox(Eigen::Vector3d(95, -55, 2.5)));
  EXPECT_TRUE(ground.max().isApprox(Eigen::Vector3d(105, -45, 2.5)));
  EXPECT_TRUE(world.objects[2].pose_IO.translation().isApprox(Eigen::Vector3d(100, -50, 2.5)));
}

TEST(LoadWorld, MeshFrameScaleAndPoseFromTheFile) {
  // y_up triangle (0,0,0), (1,0,0), (0,2,0): scaled 2 -> NED (0,2,0), (0,0,-4); yaw 180; moved.
  const WorldModel world = LoadWorldFromString(
      "objects:\n"
      "  - {type: mesh, path: y_up_triangle.obj, frame: y_up, scale: 2, position: [1, 2, 3], rpy: [0, 0, 180]}\n",
      "mesh", kData);
  ASSERT_EQ(world.objects.size(), 1u);
  const TriangleMesh& mesh = world.objects[0].mesh;
  const Eigen::Vector3i& t = mesh.triangles[0];
  EXPECT_TRUE(mesh.vertices_I[t[0]].isApprox(Eigen::Vector3d(1, 2, 3)));
  EXPECT_TRUE(mesh.vertices_I[t[1]].isApprox(Eigen::Vector3d(1, 0, 3)));
  EXPECT_TRUE(mesh.vertices_I[t[2]].isApprox(Eigen::Vector3d(1, 2, -1)));
  EXPECT_EQ(world.objects[0].name, "mesh_0");
}

TEST(LoadWorld, DegenerateTrianglesAreReportedNotFatal) {
  WorldLoadReport report;
  const WorldModel world = LoadWorld(kData + "degenerate_mesh.yaml", report);
  EXPECT_EQ(world.TriangleCount(), 2u);
  EXPECT_EQ(report.dropped_degenerate_triangles, 2u);
  ASSERT_EQ(report.entries.size(), 1u);
  EXPECT_EQ(report.entries[0].dropped_degenerate, 2u);
  EXPECT_EQ(report.entries[0].mesh_file, kData + "degenerate.obj");
}

std::vector<Eigen::Vector3d> AllVertices(const WorldModel& world) {
  std::vector<Eigen::Vector3d> out;
  for (const WorldObject& o : world.objects) {
    out.insert(out.end(), o.mesh.vertices_I.begin(), o.mesh.vertices_I.end());
  }
  return out;
}

TEST(LoadWorld, SeedsDeriveFromTheWorldSeedAndTheIndexUnlessGiven) {
  const std::string body =
      "objects:\n"
      "  - {type: ground}\n"
      "  - {type: forest, area: {min: [0, 0], max: [30, 30]}, density: 0.1}\n";
  WorldLoadReport report;
  const WorldModel a = LoadWorldFromString("seed: 5\n" + body, "a", ".", &report);
  const WorldModel b = LoadWorldFromString("seed: 5\n" + body, "b", ".");
  const WorldModel c = LoadWorldFromString("seed: 6\n" + body, "c", ".");
  ASSERT_EQ(report.entries.size(), 2u);
  EXPECT_FALSE(report.entries[0].seed.has_value());
  EXPECT_EQ(report.entries[1].seed, DeriveSeed(5, 1));
  EXPECT_EQ(AllVertices(a), AllVertices(b));
  EXPECT_NE(AllVertices(a), AllVertices(c));
  // An explicit generator seed does not depend on the world's.
  const std::string fixed =
      "objects:\n  - {type: forest, seed: 99, area: {min: [0, 0], max: [30, 30]}, density: 0.1}\n";
  EXPECT_EQ(AllVertices(LoadWorldFromString("seed: 1\n" + fixed, "d", ".")),
            AllVertices(LoadWorldFromString("seed: 2\n" + fixed, "e", ".")));
  // ... and equals the generator run directly with that seed.
  PoissonForestConfig config;
  config.area.min = {0, 0};
  config.area.max = {30, 30};
  config.density = 0.1;
  std::mt19937_64 rng(99);
  const std::vector<WorldObject> direct = GeneratePoissonForest(config, "x", rng);
  const WorldModel loaded = LoadWorldFromString(fixed, "f", ".");
  ASSERT_EQ(loaded.objects.size(), direct.size());
  EXPECT_EQ(loaded.objects.back().mesh.vertices_I, direct.back().mesh.vertices_I);
}

// ---- the bundled worlds ----

WorldModel LoadBundled(const std::string& name, WorldLoadReport& report) {
  const auto start = std::chrono::steady_clock::now();
  WorldModel world = LoadWorld(kWorlds + name, report);
  const double ms =
      1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("%-14s %5zu objects %7zu triangles %8.1f ms\n", name.c_str(), world.objects.size(),
              world.TriangleCount(), ms);
  return world;
}

TEST(BundledWorlds, WallIsThePapersPlaneAtXZeroFacingTheVehicle) {
  WorldLoadReport report;
  const WorldModel world = LoadBundled("wall.yaml", report);
  ASSERT_EQ(world.objects.size(), 1u);
  EXPECT_EQ(world.objects[0].kind, ObjectKind::kBox);
  // From Section V's start (-11, 0, 0) flying north: the wall at d = 11 m.
  EXPECT_NEAR(RayWorld({-11, 0, 0}, {1, 0, 0}, world), 11.0, 1e-12);
  EXPECT_NEAR(RayWorld({-11, 80, -90}, {1, 0, 0}, world), 11.0, 1e-12);
  // The faces at x = 0 point along n0 = -e1.
  int facing = 0;
  const TriangleMesh& mesh = world.objects[0].mesh;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices_I[t[0]];
    if (std::abs(a.x()) > 1e-12) continue;
    const Eigen::Vector3d n = (mesh.vertices_I[t[1]] - a).cross(mesh.vertices_I[t[2]] - a).normalized();
    if (std::abs(mesh.vertices_I[t[1]].x()) < 1e-12 && std::abs(mesh.vertices_I[t[2]].x()) < 1e-12) {
      EXPECT_TRUE(n.isApprox(Eigen::Vector3d(-1, 0, 0))) << n.transpose();
      ++facing;
    }
  }
  EXPECT_EQ(facing, 2);
}

TEST(BundledWorlds, ForestIsSeededAroundAClearStart) {
  WorldLoadReport report;
  const WorldModel world = LoadBundled("forest.yaml", report);
  EXPECT_EQ(world.objects[0].kind, ObjectKind::kGroundPlane);
  const std::size_t trunks = world.objects.size() - 1;
  EXPECT_NEAR(static_cast<double>(trunks), 0.02 * 100 * 80, 3 * std::sqrt(160.0));
  for (std::size_t k = 1; k < world.objects.size(); ++k) {
    for (const Eigen::Vector3d& v : world.objects[k].mesh.vertices_I) EXPECT_GE(v.head<2>().norm(), 5.0);
  }
  ASSERT_EQ(report.entries.size(), 2u);
  EXPECT_EQ(report.entries[1].seed, DeriveSeed(1, 1));
  EXPECT_EQ(AllVertices(world), AllVertices(LoadWorld(kWorlds + "forest.yaml")));
}

TEST(BundledWorlds, CorridorTurnsAndItsDoorAndWindowAreOpen) {
  WorldLoadReport report;
  const WorldModel world = LoadBundled("corridor.yaml", report);
  // Centreline from (-5, 0) north 30 m, then east.
  EXPECT_NEAR(RayWorld({-4, 0, -1.5}, {1, 0, 0}, world), 29 + 1.5, 1e-9);
  EXPECT_TRUE(std::isinf(RayWorld({25, 0, -1.5}, {0, 1, 0}, world)));
  // The door at x = -5 + 12 = 7 in the west wall; the window at y = 10 in the north wall.
  EXPECT_TRUE(std::isinf(RayWorld({7, 0, -1}, {0, -1, 0}, world)));
  EXPECT_NEAR(RayWorld({8, 0, -1}, {0, -1, 0}, world), 1.5, 1e-9);
  EXPECT_TRUE(std::isinf(RayWorld({25, 10, -1.6}, {1, 0, 0}, world)));
  EXPECT_NEAR(RayWorld({25, 10, -0.5}, {1, 0, 0}, world), 1.5, 1e-9);
}

TEST(BundledWorlds, RoomDoorLeadsInAndTheFurnitureIsWhereTheFileSays) {
  WorldLoadReport report;
  const WorldModel world = LoadBundled("room.yaml", report);
  EXPECT_EQ(world.objects.size(), 7u + 3u);
  EXPECT_NEAR(RayWorld({-10, 0, -1}, {1, 0, 0}, world), 12.5, 1e-5);  // through the door
  EXPECT_NEAR(RayWorld({0, 0, -1}, {0, 0, -1}, world), 0.95, 0.01);  // the lamp, faceted
  EXPECT_NEAR(RayWorld({1.5, 0, -1}, {0, -1, 0}, world), 1.35, 1e-9);  // the cabinet
}

TEST(BundledWorlds, TownUsesEveryMeshAndGenerator) {
  WorldLoadReport report;
  const WorldModel world = LoadBundled("town.yaml", report);
  std::map<std::string, std::size_t> types;
  for (const WorldLoadReport::Entry& e : report.entries) types[e.type] += e.objects;
  EXPECT_EQ(types["mesh"], 7u);
  EXPECT_EQ(types["random_boxes"], 15u);
  EXPECT_EQ(types["ground"], 1u);
  EXPECT_GT(types["room"], 6u);
  EXPECT_EQ(report.dropped_degenerate_triangles, 0u);
  // The tower is the building block scaled 2 in the file's up axis: 22 m high.
  for (const WorldObject& o : world.objects) {
    if (o.name == "tower") {
      EXPECT_NEAR(o.mesh.Bounds().min().z(), -22.0, 1e-5);
    }
    if (o.name == "tree_c") {
      EXPECT_NEAR(o.mesh.Bounds().min().z(), -9.0, 1e-5);
    }
  }
}

}  // namespace
}  // namespace hoverguard
