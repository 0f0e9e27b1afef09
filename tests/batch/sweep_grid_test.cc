// The sweep's grid (src/batch/sweep_grid.h): --vary and `sweep:` parsing against hand cases, the
// Cartesian expansion and its cell order, each cell's mission and world, and the bad inputs
// (unknown field, bad range, empty list, a field the law does not read).
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "src/batch/sweep_grid.h"
#include "src/mission/mission_loader.h"

namespace hoverguard {
namespace {
namespace fs = std::filesystem;

const std::string kRoot = HOVERGUARD_SOURCE_DIR;

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const SweepInputError& e) {
    return e.what();
  }
  return "(no SweepInputError)";
}

MissionConfig ForestMission(const std::string& extra = "") {
  return LoadMissionFromString("world: " + kRoot + "/worlds/forest.yaml\npilot: {kind: careless, speed: 3}\n" + extra,
                               "test.yaml", ".");
}

TEST(SweepGrid, RangesAndListsParseToTheirValues) {
  const SweepAxis a = ParseVary("speed=1:3:0.5");
  EXPECT_EQ(a.field, "speed");
  EXPECT_EQ(a.numbers, (std::vector<double>{1, 1.5, 2, 2.5, 3}));
  EXPECT_EQ(a.values, (std::vector<std::string>{"1", "1.5", "2", "2.5", "3"}));
  // STOP off the grid: the last value below it; 0.1 steps print without rounding noise.
  EXPECT_EQ(ParseVary("speed=1:2:0.3").numbers, (std::vector<double>{1, 1.3, 1.6, 1.9}));
  EXPECT_EQ(ParseVary("d_star=0.1:0.3:0.1").values, (std::vector<std::string>{"0.1", "0.2", "0.3"}));
  EXPECT_EQ(ParseVary("density=0.01, 0.02,0.04").numbers, (std::vector<double>{0.01, 0.02, 0.04}));
  EXPECT_EQ(ParseVary("speed=4:4:1").numbers, (std::vector<double>{4}));
  EXPECT_EQ(ParseVary("law=hua,none").values, (std::vector<std::string>{"hua", "none"}));
  EXPECT_EQ(ParseVary("perception=lidar,oracle").values.size(), 2u);
  EXPECT_EQ(ParseVary("wind_north=-2:2:2").numbers, (std::vector<double>{-2, 0, 2}));
}

TEST(SweepGrid, BadValuesNameTheFlagFieldAndValue) {
  EXPECT_NE(ErrorOf([] { ParseVary("sped=1,2"); }).find("--vary sped=1,2: unknown sweep field \"sped\""),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { ParseVary("speed=3:1:0.5"); }).find("reversed range"), std::string::npos);
  EXPECT_NE(ErrorOf([] { ParseVary("speed=1:3:0"); }).find("STEP = 0: must be > 0"), std::string::npos);
  EXPECT_NE(ErrorOf([] { ParseVary("speed=1:3"); }).find("START:STOP:STEP"), std::string::npos);
  EXPECT_NE(ErrorOf([] { ParseVary("speed="); }).find("speed: empty list"), std::string::npos);
  EXPECT_NE(ErrorOf([] { ParseVary("speed=1,,2"); }).find("empty value"), std::string::npos);
  EXPECT_NE(ErrorOf([] { ParseVary("speed=fast"); }).find("speed = \"fast\": not a finite number"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { ParseVary("speed=0,1"); }).find("speed = 0: must be > 0"), std::string::npos);
  EXPECT_NE(ErrorOf([] { ParseVary("count=1.5"); }).find("must be an integer"), std::string::npos);
  EXPECT_NE(ErrorOf([] { ParseVary("speed=1,1"); }).find("listed twice"), std::string::npos);
  EXPECT_NE(ErrorOf([] { ParseVary("perception=radar"); }).find("must be lidar or oracle"), std::string::npos);
  EXPECT_NE(ErrorOf([] { ParseVary("speed"); }).find("expected FIELD=LIST"), std::string::npos);
}

TEST(SweepGrid, CellsAreTheCartesianProductLastAxisFastest) {
  const MissionConfig base = ForestMission();
  const SweepGrid grid = MakeSweepGrid(
      base, {}, {ParseVary("density=0.01,0.02"), ParseVary("speed=2:6:2"), ParseVary("law=hua,none")});
  EXPECT_EQ(grid.CellCount(), 6);
  EXPECT_EQ(grid.laws, (std::vector<std::string>{"hua", "none"}));
  ASSERT_EQ(grid.axes.size(), 2u);  // law is not a cell axis
  using Values = std::vector<std::pair<std::string, std::string>>;
  EXPECT_EQ(grid.CellValues(0), (Values{{"density", "0.01"}, {"speed", "2"}}));
  EXPECT_EQ(grid.CellValues(1), (Values{{"density", "0.01"}, {"speed", "4"}}));
  EXPECT_EQ(grid.CellValues(3), (Values{{"density", "0.02"}, {"speed", "2"}}));
  EXPECT_EQ(grid.CellValues(5), (Values{{"density", "0.02"}, {"speed", "6"}}));
  const MissionConfig cell5 = CellMission(base, grid, 5);
  EXPECT_EQ(cell5.pilot.speed, 6.0);
  EXPECT_EQ(cell5.batch.laws, grid.laws);
  EXPECT_FALSE(cell5.batch.pilot_speed.enabled);
  const std::optional<std::string> world = CellWorldYaml(base, grid, 5);
  ASSERT_TRUE(world.has_value());
  EXPECT_NE(world->find("density: 0.02"), std::string::npos);
  EXPECT_EQ(world->find("density: 0.01"), std::string::npos);
  EXPECT_FALSE(CellWorldYaml(base, MakeSweepGrid(base, {}, {ParseVary("speed=1,2")}), 0).has_value());
}

TEST(SweepGrid, VaryReplacesTheFilesAxis) {
  const MissionConfig base = ForestMission();
  const SweepGrid grid = MakeSweepGrid(base, {ParseAxisValues("speed", {"1", "2"}, "f.yaml:3")},
                                       {ParseVary("speed=5,6,7")});
  ASSERT_EQ(grid.axes.size(), 1u);
  EXPECT_EQ(grid.axes[0].numbers, (std::vector<double>{5, 6, 7}));
  EXPECT_EQ(grid.laws, (std::vector<std::string>{"hua"}));  // the mission's own law
}

TEST(SweepGrid, FieldsTheMissionOrLawCannotVaryAreRefused) {
  const MissionConfig base = ForestMission();
  EXPECT_NE(ErrorOf([&] { MakeSweepGrid(base, {}, {ParseVary("d_star=1,2"), ParseVary("law=hua,none")}); })
                .find("--vary d_star=1,2: d_star = 1: law none does not read d_star"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { MakeSweepGrid(base, {}, {ParseVary("kappa_star=8,16"), ParseVary("law=cbf")}); })
                .find("law cbf does not read kappa_star"),
            std::string::npos);
  EXPECT_NO_THROW(MakeSweepGrid(base, {}, {ParseVary("d_star=1,2")}));  // hua reads it
  EXPECT_NE(ErrorOf([&] { MakeSweepGrid(base, {}, {ParseVary("count=3,4")}); }).find("no `random_boxes` object"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { MakeSweepGrid(base, {}, {ParseVary("lidar_range_sigma=0.01,0.02"),
                                                   ParseVary("perception=oracle")}); })
                .find("no cell flies lidar perception"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { MakeSweepGrid(base, {}, {}); }).find("nothing to sweep"), std::string::npos);
  const MissionConfig random = LoadMissionFromString(
      "world: " + kRoot + "/worlds/forest.yaml\ngoal: none\npilot: {kind: random}\n", "r.yaml", ".");
  EXPECT_NE(ErrorOf([&] { MakeSweepGrid(random, {}, {ParseVary("speed=1,2")}); }).find("pilot is random"),
            std::string::npos);
  const MissionConfig windy = ForestMission("batch: {wind: {min: [0, 0, 0], max: [1, 1, 0]}}\n");
  EXPECT_NE(ErrorOf([&] { MakeSweepGrid(windy, {}, {ParseVary("wind_north=1,2")}); }).find("batch.wind"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { MakeSweepGrid(base, {}, {ParseVary("speed=1"), ParseVary("speed=2")}); })
                .find("given twice"),
            std::string::npos);
}

TEST(SweepGrid, TheSweepSectionIsBlankedKeepingTheLines) {
  const std::string text =
      "name: x\nsweep:\n  speed: [1, 2]\n  # a comment\n  density: \"0.01:0.03:0.01\"\n\nduration: 5\n";
  const SweepMissionText split = SplitSweepSection(text, "m.yaml");
  EXPECT_EQ(split.mission_yaml, "name: x\n\n\n\n\n\nduration: 5\n");  // duration stays on line 7
  ASSERT_EQ(split.axes.size(), 2u);
  EXPECT_EQ(split.axes[0].field, "speed");
  EXPECT_EQ(split.axes[0].origin, "m.yaml:3: sweep.speed");
  EXPECT_EQ(split.axes[1].numbers, (std::vector<double>{0.01, 0.02, 0.03}));
  EXPECT_EQ(SplitSweepSection("name: x\n", "m.yaml").axes.size(), 0u);
  EXPECT_NE(ErrorOf([] { SplitSweepSection("sweep:\n  sped: [1]\n", "m.yaml"); })
                .find("m.yaml:2: sweep.sped: unknown sweep field"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { SplitSweepSection("sweep:\n  speed: []\n", "m.yaml"); }).find("empty list"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] { SplitSweepSection("sweep: 3\n", "m.yaml"); }).find("m.yaml:1"),
            std::string::npos);
}

}  // namespace
}  // namespace hoverguard
