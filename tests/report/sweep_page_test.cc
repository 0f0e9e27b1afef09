// The sweep report's choice of replays (src/report/sweep_page.h) and its page's data, on a grid
// built by hand: density x speed (speeds listed out of order), two laws.
#include "src/report/sweep_page.h"

#include <cstdio>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace hoverguard {
namespace {

SweepAxis Axis(const std::string& field, std::vector<double> numbers) {
  SweepAxis a;
  a.field = field;
  a.numbers = numbers;
  for (double v : numbers) {  // as the grid writes them: "%.12g"
    char text[32];
    std::snprintf(text, sizeof text, "%.12g", v);
    a.values.push_back(text);
  }
  return a;
}

// density {0.01, 0.02} x speed {6, 2, 4}: cell = 3 * density_index + speed_index.
SweepGrid Grid() {
  SweepGrid g;
  g.axes = {Axis("density", {0.01, 0.02}), Axis("speed", {6, 2, 4})};
  g.laws = {"hua", "none"};
  return g;
}

std::string Line(bool collided) { return nlohmann::json{{"collided", collided}}.dump(); }

TEST(SweepReplays, TheFirstCollisionOfEveryCurveIsTheSlowestCellsSmallestIndex) {
  const SweepGrid grid = Grid();
  std::map<RunKey, std::string> lines;
  for (long c = 0; c < grid.CellCount(); ++c) {
    for (long i = 0; i < 3; ++i) {
      for (const std::string& law : grid.laws) lines[{i, law, c}] = Line(false);
    }
  }
  // none, density 0.01: collides at 6 m/s (cell 0, run 0) and at 4 m/s (cell 2, runs 2 and 1):
  // the slowest is 4 m/s although cell 0 comes first; there, run 1 before run 2.
  lines[{0, "none", 0}] = Line(true);
  lines[{2, "none", 2}] = Line(true);
  lines[{1, "none", 2}] = Line(true);
  // none, density 0.02: only at 2 m/s (cell 4), run 2.
  lines[{2, "none", 4}] = Line(true);
  // hua, density 0.02: at 6 m/s (cell 3), run 0.
  lines[{0, "hua", 3}] = Line(true);
  const std::vector<SweepReplayLink> links = SelectSweepRunsToReplay(grid, lines);
  ASSERT_EQ(links.size(), 3u);
  EXPECT_EQ(links[0].law, "hua");  // the grid's law order, then the settings' order
  EXPECT_EQ(links[0].cell, 3);
  EXPECT_EQ(links[0].index, 0);
  EXPECT_EQ(links[0].reason, "first collision at 6 m/s, density=0.02");
  EXPECT_EQ(links[1].law, "none");
  EXPECT_EQ(links[1].cell, 2);
  EXPECT_EQ(links[1].index, 1);
  EXPECT_EQ(links[1].reason, "first collision at 4 m/s, density=0.01");
  EXPECT_EQ(links[2].cell, 4);
  EXPECT_EQ(links[2].index, 2);
  EXPECT_EQ(SelectSweepRunsToReplay(grid, lines, 2).size(), 2u);  // the limit
}

TEST(SweepReplays, WithoutASpeedAxisEveryCellIsACurve) {
  SweepGrid grid;
  grid.axes = {Axis("density", {0.01, 0.02})};
  grid.laws = {"none"};
  std::map<RunKey, std::string> lines = {{{0, "none", 0}, Line(true)}, {{1, "none", 0}, Line(true)},
                                         {{0, "none", 1}, Line(false)}, {{1, "none", 1}, Line(true)}};
  const std::vector<SweepReplayLink> links = SelectSweepRunsToReplay(grid, lines);
  ASSERT_EQ(links.size(), 2u);
  EXPECT_EQ(links[0].cell, 0);
  EXPECT_EQ(links[0].index, 0);
  EXPECT_EQ(links[1].cell, 1);
  EXPECT_EQ(links[1].index, 1);
  EXPECT_EQ(links[1].reason, "first collision");
}

TEST(SweepReplays, ALineThatIsNotJsonIsRefusedNamingTheRun) {
  const std::map<RunKey, std::string> lines = {{{4, "hua", 1}, "{not json"}};
  try {
    SelectSweepRunsToReplay(Grid(), lines);
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("cell 1, index 4, law hua"), std::string::npos) << e.what();
  }
}

TEST(SweepPage, EmbedsTheEnvelopeAndTheLinksAndRefusesAnEnvelopeThatIsNotJson) {
  const std::string html = SweepPageHtml("a </script> b", R"({"cells": [], "laws": ["hua"]})",
                                         {{2, 7, "hua", "first collision", "replays/a/replay.html"}});
  EXPECT_NE(html.find("replays/a/replay.html"), std::string::npos);
  EXPECT_EQ(html.find("/*HG:DATA*/"), std::string::npos);
  EXPECT_EQ(html.find("a </script> b"), std::string::npos);  // script-safe: "<\/script>"
  EXPECT_NE(html.find("a <\\/script> b"), std::string::npos);
  EXPECT_THROW(SweepPageHtml("t", "{", {}), std::invalid_argument);
}

}  // namespace
}  // namespace hoverguard
