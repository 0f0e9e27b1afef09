#include "src/world/world_loader.h"

#include <chrono>
#include <filesystem>
#include <cmath>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "src/world/generators.h"
#include "src/world/terrain.h"
#include "tests/scratch_dir.h"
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

// ---- terrains ----

TEST(LoadWorld, HeightmapFromAPgmWithCellSizeScaleOffsetAndOrigin) {
  WorldLoadReport report;
  // grid_3x4.pgm: 3 columns x 4 rows, values 0 .. 100 (row 0: 0 10 20).
  const WorldModel world = LoadWorldFromString(
      "objects:\n"
      "  - {type: heightmap, name: hills, path: grid_3x4.pgm, cell_size: 2, height_scale: 0.1,\n"
      "     height_offset: 1, origin: [10, 20, 3], anchor: corner}\n",
      "terrain.yaml", kData, &report);
  ASSERT_EQ(world.objects.size(), 1u);
  const WorldObject& t = world.objects[0];
  EXPECT_EQ(t.kind, ObjectKind::kHeightfield);
  EXPECT_EQ(t.name, "hills");
  EXPECT_EQ(t.mesh.triangles.size(), 2u * 3u * 2u);
  // Row 0, column 2 (value 20): 2 columns east of the north-west corner, h = 1 + 0.1 * 20.
  EXPECT_TRUE(t.mesh.vertices_I[2].isApprox(Eigen::Vector3d(10, 24, 3 - 3)));
  // Row 3, column 0 (value 90): 3 rows south.
  EXPECT_TRUE(t.mesh.vertices_I[9].isApprox(Eigen::Vector3d(4, 20, 3 - 10)));
  EXPECT_TRUE(t.size.isApprox(Eigen::Vector3d(6, 4, 10)));
  ASSERT_EQ(report.entries.size(), 1u);
  const WorldLoadReport::Entry& e = report.entries[0];
  EXPECT_EQ(e.type, "heightmap");
  EXPECT_EQ(e.grid_file, kData + "grid_3x4.pgm");
  EXPECT_EQ(e.grid_format, "PGM P2 8-bit");
  EXPECT_EQ(e.grid_rows, 4);
  EXPECT_EQ(e.grid_columns, 3);
  EXPECT_EQ(e.cell_size, 2.0);
  EXPECT_DOUBLE_EQ(e.height_min, 1.0);
  EXPECT_DOUBLE_EQ(e.height_max, 11.0);
  EXPECT_GT(e.max_slope_deg, 0.0);
}

TEST(LoadWorld, FractalTerrainIsSeededLikeTheOtherGenerators) {
  const std::string body =
      "objects:\n"
      "  - {type: ground}\n"
      "  - {type: fractal_terrain, size: [60, 40], cell_size: 2, relief: 15, wavelength: 30,\n"
      "     octaves: 3, persistence: 0.4, origin: [30, 0, 0], yaw: 10}\n";
  WorldLoadReport report;
  const WorldModel a = LoadWorldFromString("seed: 3\n" + body, "a", ".", &report);
  ASSERT_EQ(report.entries.size(), 2u);
  EXPECT_EQ(report.entries[1].seed, DeriveSeed(3, 1));
  EXPECT_EQ(report.entries[1].grid_rows, 31);
  EXPECT_EQ(report.entries[1].grid_columns, 21);
  EXPECT_DOUBLE_EQ(report.entries[1].height_max - report.entries[1].height_min, 15.0);
  EXPECT_EQ(a.objects[1].kind, ObjectKind::kHeightfield);
  EXPECT_EQ(AllVertices(a), AllVertices(LoadWorldFromString("seed: 3\n" + body, "b", ".")));
  EXPECT_NE(AllVertices(a), AllVertices(LoadWorldFromString("seed: 4\n" + body, "c", ".")));
  // The generator run directly with the derived seed gives the same heights.
  FractalTerrainConfig config;
  config.size = {60, 40};
  config.cell_size = 2;
  config.relief = 15;
  config.wavelength = 30;
  config.octaves = 3;
  config.persistence = 0.4;
  std::mt19937_64 rng(DeriveSeed(3, 1));
  const HeightGrid grid = GenerateFractalTerrain(config, rng);
  for (std::size_t k = 0; k < grid.heights.size(); ++k) {
    ASSERT_NEAR(-a.objects[1].mesh.vertices_I[k].z(), grid.heights[k], 1e-12);
  }
}

TEST(LoadWorld, BadTerrainsAreRefusedNamingFileFieldAndValue) {
  const std::map<std::string, std::string> cases = {
      {"objects:\n  - {type: heightmap}\n", "inline.yaml:2:5: objects[0].path: missing (the grid file, PNG or PGM)"},
      {"objects:\n  - {type: heightmap, path: grid_3x4.pgm, cell_size: 0}\n",
       "inline.yaml:2:54: objects[0].cell_size = 0: must be > 0"},
      {"objects:\n  - {type: heightmap, path: grid_3x4.pgm, height_scale: .nan}\n",
       "objects[0].height_scale = .nan: must be a finite number"},
      {"objects:\n  - {type: heightmap, path: grid_3x4.pgm, anchor: middle}\n",
       "objects[0].anchor = middle: must be one of center, corner"},
      {"objects:\n  - {type: heightmap, path: grid_3x4.pgm, first_row: east}\n",
       "objects[0].first_row = east: must be one of north, south"},
      {"objects:\n  - {type: heightmap, path: grid_3x4.pgm, flip: true}\n", "objects[0].flip: unknown key"},
      {"objects:\n  - {type: heightmap, path: grid_5x1.pgm}\n",
       "inline.yaml:2:29: objects[0].path = grid_5x1.pgm: " + kData + "grid_5x1.pgm: a grid of 1 rows x 5 columns: a heightfield needs at least 2 x 2 samples"},
      {"objects:\n  - {type: heightmap, path: two_parts.obj}\n",
       "objects[0].path = two_parts.obj: " + kData + "two_parts.obj: neither a PNG nor a PGM (P5/P2) file"},
      {"objects:\n  - {type: heightmap, path: nothing.png}\n",
       "objects[0].path = nothing.png: " + kData + "nothing.png: no such file"},
      {"objects:\n  - {type: fractal_terrain, octaves: 13}\n", "inline.yaml:2:38: objects[0].octaves = 13: must be in [1, 12]"},
      {"objects:\n  - {type: fractal_terrain, persistence: 1.5}\n", "objects[0].persistence = 1.5"},
      {"objects:\n  - {type: fractal_terrain, size: [200, 200], cell_size: 0.05}\n",
       "objects[0].cell_size = 0.05: 16008001 samples, more than the limit of 4194304"},
  };
  for (const auto& [yaml, part] : cases) {
    const std::string message = ParseError(yaml);
    EXPECT_NE(message.find(part), std::string::npos) << yaml << message;
  }
}

// ---- limits (world_limits.h): the field that put the geometry there, and its value ----

TEST(LoadWorld, GeometryBeyondTheLimitsIsRefusedAtTheFieldThatPutItThere) {
  const std::map<std::string, std::string> cases = {
      // A scale of 1e18 made an obstacle vanish for the lidar; now it is refused.
      {"objects:\n  - {type: mesh, path: two_parts.obj, scale: 1e18}\n",
       "inline.yaml:2:46: objects[0].scale = 1e18: " + kData + "two_parts.obj: the mesh has a vertex at (1e+18, 0, 0) m, beyond |coordinate| <= 1e+08 m; file coordinates up to 6, scale [1e+18, 1e+18, 1e+18]"},
      {"objects:\n  - {type: mesh, path: two_parts.obj, scale: 1e-18}\n",
       "objects[0].scale = 1e-18: " + kData + "two_parts.obj: the mesh spans 6.0000000000000004e-18 m, less than the least object size 0.001 m (it would vanish)"},
      {"objects:\n  - {type: mesh, path: two_parts.obj, position: [0, 3e8, 0]}\n",
       "objects[0].position = [0, 3e8, 0]: " + kData + "two_parts.obj: the mesh has a vertex at (0, 3e+08, 0) m, beyond"},
      {"objects:\n  - {type: box, size: [1, 1, 1], position: [2e8, 0, 0]}\n",
       "objects[0].position = [2e8, 0, 0]: box 'box_0' has a vertex at (199999999.5, -0.5, -0.5) m, beyond |coordinate| <= 1e+08 m"},
      {"objects:\n  - {type: sphere, radius: 1e6}\n",
       "inline.yaml:2:28: objects[0].radius = 1e6: sphere 'sphere_0' spans 2e+06 m, more than a world's limit of 1e+05 m"},
      {"objects:\n  - {type: ground, size: 1e6}\n", "objects[0].size = 1e6: ground 'ground_0' spans 1e+06 m"},
      {"objects:\n  - {type: heightmap, path: grid_3x4.pgm, cell_size: 1e5}\n",
       "objects[0].cell_size = 1e5: heightfield 'heightmap_0' spans 3e+05 m"},
      {"objects:\n  - {type: box}\n  - {type: box, position: [0, 2e5, 0]}\n",
       "inline.yaml:3:27: objects[1].position = [0, 2e5, 0]: the world spans 200001 m, more than the limit of 1e+05 m: object 'box_1' lies 2e+05 m along y beyond all the others"},
      {"objects:\n  - {type: box, size: [9e4, 1, 1]}\n  - {type: sphere, radius: 0.005, subdivisions: 0}\n",
       "inline.yaml:3:28: objects[1].radius = 0.005: object 'sphere_1' spans 0.0085065080835204 m, less than 8 float steps of 0.00390625 m in a world 9e+04 m across"},
  };
  for (const auto& [yaml, part] : cases) {
    const std::string message = ParseError(yaml);
    EXPECT_NE(message.find(part), std::string::npos) << yaml << message;
  }
  // Georeferenced: 1e4 .. 1e7 m from the origin, a few hundred metres across, loads.
  const WorldModel geo = LoadWorldFromString(
      "objects:\n"
      "  - {type: ground, z: 0, size: 400, center: [5e6, 6e5]}\n"
      "  - {type: mesh, path: two_parts.obj, position: [5000010, 600020, -1]}\n"
      "  - {type: heightmap, path: grid_3x4.pgm, origin: [5000100, 600000, 0]}\n",
      "geo", kData);
  EXPECT_EQ(geo.objects.size(), 3u);
}

TEST(LoadWorld, PartialMeshLoadsAreReportedPerEntry) {
  WorldLoadReport report;
  LoadWorldFromString("objects:\n  - {type: mesh, path: off_empty_face.off}\n  - {type: box}\n", "w",
                      kData, &report);
  EXPECT_EQ(report.warnings, 2u);
  ASSERT_EQ(report.entries.size(), 2u);
  EXPECT_EQ(report.entries[0].warnings,
            (std::vector<std::string>{"OFF: Faces with zero indices aren't allowed",
                                      "OFF: The number of faces in the header is incorrect"}));
  EXPECT_TRUE(report.entries[1].warnings.empty());
  // The 309-byte OFF claiming 4e9 faces: refused at its path, from the header.
  EXPECT_NE(ParseError("objects:\n  - {type: mesh, path: off_huge_face_count.off}\n")
                .find("objects[0].path = off_huge_face_count.off: " + kData +
                      "off_huge_face_count.off: OFF: the header claims 4000000000 faces"),
            std::string::npos);
}

TEST(LoadWorld, AWorldFileThatIsASymbolicLinkLoopSaysSo) {
  namespace fs = std::filesystem;
  const testing::ScratchDir scratch("world_links");
  const fs::path& dir = scratch.path();
  fs::create_symlink(dir / "b.yaml", dir / "a.yaml");
  fs::create_symlink(dir / "a.yaml", dir / "b.yaml");
  EXPECT_EQ(LoadError((dir / "a.yaml").string()),
            (dir / "a.yaml").string() + ": too many levels of symbolic links (a symbolic link loop)");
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

TEST(BundledWorlds, HillsAreASeededFractalTerrainOfModerateSlopes) {
  WorldLoadReport report;
  const WorldModel world = LoadBundled("hills.yaml", report);
  ASSERT_EQ(world.objects.size(), 1u);
  EXPECT_EQ(world.objects[0].kind, ObjectKind::kHeightfield);
  ASSERT_EQ(report.entries.size(), 1u);
  const WorldLoadReport::Entry& e = report.entries[0];
  EXPECT_EQ(e.type, "fractal_terrain");
  EXPECT_EQ(e.seed, DeriveSeed(7, 0));
  EXPECT_EQ(e.grid_rows, 201);
  EXPECT_EQ(e.grid_columns, 201);
  EXPECT_DOUBLE_EQ(e.height_max - e.height_min, 30.0);
  EXPECT_GT(e.max_slope_deg, 20.0);
  EXPECT_LT(e.max_slope_deg, 35.0);
  const Eigen::AlignedBox3d b = world.Bounds();
  EXPECT_NEAR(b.min().x(), -20.0, 1e-9);
  EXPECT_NEAR(b.max().y(), 150.0, 1e-9);
  EXPECT_NEAR(b.min().z(), -30.0, 1e-9);
  EXPECT_NEAR(b.max().z(), 0.0, 1e-9);
  // A vertical ray finds the surface everywhere over the grid.
  EXPECT_FALSE(std::isinf(RayWorld({0, 0, -100}, {0, 0, 1}, world)));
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
