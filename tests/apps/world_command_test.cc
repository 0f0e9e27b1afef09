// `hoverguard world FILE` as a user meets it: the summary of each bundled world, the judge's
// per-object topology (closed, flipped, open parts), and exit code 2 with the loader's message
// on bad input.
#include <array>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "tests/apps/run_cli.h"

namespace {

using hoverguard::testing::CommandResult;
using hoverguard::testing::RunCli;

const std::string kRoot = HOVERGUARD_SOURCE_DIR;

void ExpectContains(const CommandResult& result, const std::string& part) {
  EXPECT_NE(result.output.find(part), std::string::npos) << "no \"" << part << "\" in:\n"
                                                         << result.output;
}

TEST(WorldCommand, WallSummaryGivesKindsTrianglesAndBounds) {
  const CommandResult r = RunCli("world " + kRoot + "/worlds/wall.yaml");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ExpectContains(r, "world \"wall\" from " + kRoot + "/worlds/wall.yaml: seed 0");
  ExpectContains(r, "objects: 1\n");
  ExpectContains(r, "  box            1 objects        12 triangles\n");
  ExpectContains(r, "triangles: 12\n");
  ExpectContains(r, "dropped degenerate triangles: 0\n");
  ExpectContains(r, "bounds [m, NED]: min (0.000, -100.000, -100.000) max (1.000, 100.000, 100.000)");
}

TEST(WorldCommand, EveryBundledWorldLoads) {
  for (const char* name : {"wall", "forest", "corridor", "room", "town"}) {
    const CommandResult r = RunCli("world " + kRoot + "/worlds/" + name + ".yaml");
    EXPECT_EQ(r.exit_code, 0) << name << ":\n" << r.output;
    ExpectContains(r, std::string("world \"") + name + "\"");
  }
  const CommandResult forest = RunCli("world " + kRoot + "/worlds/forest.yaml");
  ExpectContains(forest, "  ground         1 objects         2 triangles\n");
  ExpectContains(forest, "objects[1]   forest       trees");
  ExpectContains(forest, ", seed ");
}

TEST(WorldCommand, ReportsPerObjectWhichPartsTheJudgeMayCallInside) {
  // tests/apps/data/soup.obj: a closed cube, an open quad, a cube wound inside out.
  const CommandResult r = RunCli("world " + kRoot + "/tests/apps/data/soup_world.yaml");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ExpectContains(r, "inside test (vertices welded within 1e-06 m): 2 closed, 0 partial, 1 none, 0 below-sheet\n");
  ExpectContains(r, "      0 soup/cube                mesh               12          1      1       1       0           1 closed\n");
  ExpectContains(r, "      1 soup/sheet               mesh                2          1      0       1       0           0 none\n");
  ExpectContains(r, "      2 soup/inverted            mesh               12          1      1       1       1           1 closed\n");
  // One warning line for the world, naming the open object.
  ExpectContains(r, "1 of 3 objects have open, non-manifold or inconsistently wound parts ('soup/sheet')");
  // The forest's ground is a sheet, its trunks closed cylinders.
  const CommandResult forest = RunCli("world " + kRoot + "/worlds/forest.yaml");
  ExpectContains(forest, "155 closed, 0 partial, 0 none, 1 below-sheet\n");
  ExpectContains(forest, " ground      ");
  EXPECT_EQ(forest.output.find("[warning]"), std::string::npos) << forest.output;
}

TEST(WorldCommand, DroppedDegenerateTrianglesAreCountedAndWarned) {
  const CommandResult r = RunCli("world " + kRoot + "/tests/world/data/degenerate_mesh.yaml");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ExpectContains(r, "dropped degenerate triangles: 2\n");
  ExpectContains(r, "degenerate.obj: dropped 2 degenerate triangles of 4");
}

TEST(WorldCommand, BadInputExitsWithCodeTwoAndTheLoadersMessage) {
  const std::string data = kRoot + "/tests/world/data/";
  struct Case {
    std::string file, part;
  };
  for (const Case& c : {Case{data + "negative_scale.yaml", "negative_scale.yaml:6:12: objects[2].scale = -1"},
                        Case{data + "mesh_garbage_stl.yaml", "objects[0].path = garbage.stl"},
                        // assimp 5.2.5 crashes on both (found by fuzzing): the first is read in a
                        // child process that dies of it, the second refused by its extension.
                        Case{data + "mesh_crashing_glb.yaml",
                             "gltf_binary_null_read.glb: assimp crashed (signal 11, Segmentation fault) reading it"},
                        Case{data + "mesh_refused_format_lws.yaml",
                             "lightwave_scene_null_read.lws: extension '.lws' is not a mesh format hoverguard reads"},
                        Case{data + "tab_indent.yaml", "malformed YAML"},
                        Case{data + "no_such_world.yaml", "no_such_world.yaml: no such file"}}) {
    const CommandResult r = RunCli("world " + c.file);
    EXPECT_EQ(r.exit_code, 2) << r.output;
    ExpectContains(r, "error: " + c.file);
    ExpectContains(r, c.part);
  }
}

TEST(WorldCommand, MissingFileArgumentIsRefused) {
  const CommandResult r = RunCli("world");
  EXPECT_NE(r.exit_code, 0);
  ExpectContains(r, "file");
}

}  // namespace
