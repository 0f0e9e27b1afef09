// The pages in a real browser: headless Chromium (Debian's chromium, HOVERGUARD_CHROMIUM) opens
// replay.html and report.html from file://, offline, and each page's self-test (#hg-selftest,
// src/report/replay_page.h) must report no JS error, the recorded data's counts, a canvas that
// is not blank, plots that are drawn, and, seeking with "#t=", the telemetry's position at t.
// Also `hoverguard replay`'s rebuild and its refusals (exit 2).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "src/mission/telemetry_sample.h"
#include "src/report/replay_document.h"
#include "tests/apps/run_cli.h"
#include "tests/scratch_dir.h"

namespace hoverguard {
namespace {

using testing::ReadText;
using testing::RunCli;
using testing::ScratchDir;

const std::string kSource = HOVERGUARD_SOURCE_DIR;

struct PageRun {
  nlohmann::json selftest;  // null when the page wrote none
  std::string log;          // Chromium's stderr (console messages with --enable-logging)
};

// Loads `url` in headless Chromium and returns the page's self-test JSON.
PageRun LoadPage(const std::string& url, const std::string& scratch) {
  std::filesystem::create_directories(scratch);
  const std::string dom = scratch + "/dom.html", log = scratch + "/chromium.log";
  const std::string command =
      std::string("timeout 120 ") + HOVERGUARD_CHROMIUM +
      " --headless=new --no-sandbox --disable-gpu --enable-unsafe-swiftshader "
      "--no-first-run --disable-extensions --window-size=1280,900 --enable-logging=stderr "
      "--user-data-dir=" + scratch + "/profile --dump-dom '" + url + "' > " + dom + " 2> " + log;
  PageRun run;
  EXPECT_EQ(std::system(command.c_str()), 0) << command;
  run.log = ReadText(log);
  const std::string html = ReadText(dom);
  const std::string open = "<pre id=\"hg-selftest\">";
  const std::size_t at = html.find(open);
  if (at == std::string::npos) return run;
  const std::size_t end = html.find("</pre>", at);
  std::string text = html.substr(at + open.size(), end - at - open.size());
  // --dump-dom escapes text: &amp; &lt; &gt; &quot; (JSON from the page has no other entity).
  for (const auto& [entity, c] : std::vector<std::pair<std::string, std::string>>{
           {"&lt;", "<"}, {"&gt;", ">"}, {"&quot;", "\""}, {"&amp;", "&"}}) {
    for (std::size_t k = text.find(entity); k != std::string::npos; k = text.find(entity, k + 1)) {
      text.replace(k, entity.size(), c);
    }
  }
  if (!text.empty()) run.selftest = nlohmann::json::parse(text);
  return run;
}

// telemetry.csv's row nearest t: (north_m, east_m, down_m), its columns found by name.
Eigen::Vector3d TelemetryPosition(const std::string& csv_path, double t) {
  std::ifstream in(csv_path);
  std::string line;
  std::getline(in, line);  // the header, kTelemetryColumns
  const std::size_t columns[4] = {TelemetryColumn("t_s"), TelemetryColumn("north_m"),
                                  TelemetryColumn("east_m"), TelemetryColumn("down_m")};
  const std::size_t last = *std::max_element(std::begin(columns), std::end(columns));
  Eigen::Vector3d best = Eigen::Vector3d::Constant(NAN);
  double best_dt = INFINITY;
  while (std::getline(in, line)) {
    std::stringstream s(line);
    std::string cell;
    std::vector<std::string> cells;
    while (cells.size() <= last && std::getline(s, cell, ',')) cells.push_back(cell);
    double v[4];
    for (int k = 0; k < 4; ++k) v[k] = std::stod(cells.at(columns[k]));
    if (std::abs(v[0] - t) < best_dt) {
      best_dt = std::abs(v[0] - t);
      best = Eigen::Vector3d(v[1], v[2], v[3]);
    }
  }
  return best;
}

void ExpectCleanPage(const PageRun& page) {
  ASSERT_FALSE(page.selftest.is_null()) << "the page wrote no self-test (a JS error?)\n" << page.log;
  EXPECT_TRUE(page.selftest["errors"].empty()) << page.selftest["errors"].dump();
  EXPECT_EQ(page.log.find("Uncaught"), std::string::npos) << page.log;
}

class ReplayBrowserTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (std::string(HOVERGUARD_CHROMIUM).empty()) {
      GTEST_SKIP() << "chromium not found at configure time (setup.sh installs Debian's chromium)";
    }
  }
};

TEST_F(ReplayBrowserTest, ForestReplayShowsTheRecordedRunAndSeeksToTheTelemetry) {
  const ScratchDir scratch("replay_browser_forest");
  const std::string dir = scratch.Path("out");
  const testing::CommandResult r = RunCli("run " + kSource + "/worlds/missions/forest.yaml --replay --out " + dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const ReplayCounts counts = CheckReplayDocument(ReadText(dir + "/replay.json"), "replay.json");
  ASSERT_GT(counts.scans, 0);
  ASSERT_GT(counts.planes, 0);
  ASSERT_GT(counts.obstacles, 10);
  EXPECT_LE(std::filesystem::file_size(dir + "/replay.html"), 10u << 20);  // <= 10 MB
  EXPECT_GT(std::filesystem::file_size(dir + "/run_timeseries.png"), 1000u);
  EXPECT_GT(std::filesystem::file_size(dir + "/run_map.png"), 1000u);
  for (const double t : {10.0, 0.0, 17.5}) {
    char hash[32];
    std::snprintf(hash, sizeof hash, "#t=%g", t);
    const PageRun page = LoadPage("file://" + dir + "/replay.html" + hash, dir + "/browser");
    ExpectCleanPage(page);
    if (page.selftest.is_null()) return;
    const nlohmann::json& s = page.selftest;
    EXPECT_EQ(s["obstacles"], counts.obstacles);
    EXPECT_EQ(s["triangles"], counts.triangles);
    EXPECT_EQ(s["frames"], counts.frames);
    EXPECT_EQ(s["scans"], counts.scans);
    EXPECT_EQ(s["planes"], counts.planes);
    EXPECT_EQ(s["points"], counts.points);
    // Scrubbed to t: the vehicle where the telemetry has it (float32 relative to the origin).
    EXPECT_NEAR(s["t"].get<double>(), t, 1e-9);
    const Eigen::Vector3d expected = TelemetryPosition(dir + "/telemetry.csv", t);
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(s["position_m"][a].get<double>(), expected[a], 1e-4) << t;
    // Not blank: a good part of the canvas differs from the background.
    EXPECT_GT(s["canvas_non_background"].get<double>(), 0.05 * s["canvas_pixels"].get<double>());
    ASSERT_EQ(s["plots"].size(), 6u);
    for (const nlohmann::json& plot : s["plots"]) EXPECT_GT(plot["drawn_pixels"].get<long>(), 50) << plot.dump();
    std::printf("replay page built in %.0f ms (Chromium, swiftshader)\n", s["build_ms"].get<double>());
    EXPECT_LT(s["build_ms"].get<double>(), 10000.0);
  }
}

TEST_F(ReplayBrowserTest, ReplayCommandRebuildsThePageAndRefusesBadRunDirectories) {
  const ScratchDir scratch("replay_browser_wall");
  const std::string dir = scratch.Path("out");
  const std::string mission = kSource + "/tests/apps/data/no_avoidance_wall.yaml";
  ASSERT_EQ(RunCli("run " + mission + " --replay --out " + dir).exit_code, 0);
  const std::string page = ReadText(dir + "/replay.html");
  std::filesystem::remove(dir + "/replay.html");
  const testing::CommandResult rebuilt = RunCli("replay " + dir);
  ASSERT_EQ(rebuilt.exit_code, 0) << rebuilt.output;
  EXPECT_EQ(ReadText(dir + "/replay.html"), page);  // the same page from the recorded data
  const PageRun loaded = LoadPage("file://" + dir + "/replay.html#t=100", dir + "/browser");
  ExpectCleanPage(loaded);
  if (!loaded.selftest.is_null()) {  // a seek past the end: the last frame, the collision's time
    const nlohmann::json summary = nlohmann::json::parse(ReadText(dir + "/summary.json"));
    ASSERT_TRUE(summary["collided"].get<bool>());
    EXPECT_NEAR(loaded.selftest["t"].get<double>(), summary["duration_s"].get<double>(), 0.021);
  }

  // A truncated replay.json, a directory without one, no directory: exit 2 naming the file.
  const std::string json = ReadText(dir + "/replay.json");
  std::ofstream(dir + "/replay.json") << json.substr(0, json.size() / 3);
  testing::CommandResult bad = RunCli("replay " + dir);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.output.find(dir + "/replay.json: not a replay document"), std::string::npos) << bad.output;
  std::filesystem::remove(dir + "/replay.json");
  bad = RunCli("replay " + dir);
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.output.find("replay.json: missing"), std::string::npos) << bad.output;
  bad = RunCli("replay " + dir + "/nothing_here");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.output.find("not a directory"), std::string::npos) << bad.output;
}

TEST_F(ReplayBrowserTest, BatchReportCountsItsRunsAndLinksReplaysOfTheCollidedRuns) {
  const ScratchDir scratch("replay_browser_batch");
  const std::string dir = scratch.Path("out");
  const std::string mission = kSource + "/tests/apps/data/no_avoidance_wall.yaml";
  const testing::CommandResult r = RunCli("batch " + mission + " --runs 2 --jobs 1 --out " + dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output.find("warning: replay"), std::string::npos) << r.output;  // re-flown alike
  const PageRun report = LoadPage("file://" + dir + "/report.html", dir + "/browser");
  ExpectCleanPage(report);
  if (report.selftest.is_null()) return;
  EXPECT_EQ(report.selftest["runs"], 2);
  EXPECT_EQ(report.selftest["table_rows"], 2);
  EXPECT_EQ(report.selftest["groups"], 1);
  EXPECT_EQ(report.selftest["replays"], 2);  // both collided
  EXPECT_EQ(report.selftest["scatter_dots"], 2);
  EXPECT_GE(report.selftest["histogram_bars"].get<long>(), 1);
  for (const char* run : {"run_0_hua", "run_1_hua"}) {
    const std::string replay = dir + "/replays/" + run;
    const nlohmann::json summary = nlohmann::json::parse(ReadText(replay + "/summary.json"));
    EXPECT_TRUE(summary["collided"].get<bool>());
    const PageRun page = LoadPage("file://" + replay + "/replay.html", dir + "/browser");
    ExpectCleanPage(page);
    if (!page.selftest.is_null()) {
      EXPECT_EQ(page.selftest["frames"], CheckReplayDocument(ReadText(replay + "/replay.json"), run).frames);
    }
  }
}

TEST_F(ReplayBrowserTest, SweepReportDrawsTheEnvelopeAndLinksTheFirstCollisionOfEachCurve) {
  const ScratchDir scratch("replay_browser_sweep");
  const std::string dir = scratch.Path("out");
  const std::string mission = kSource + "/tests/batch/data/oracle_wall.yaml";
  const testing::CommandResult r = RunCli("sweep " + mission + " --runs 2 --jobs 1 --vary speed=1,3 "
                                          "--vary law=hua,none --bootstrap 20 --out " + dir);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output.find("warning: replay"), std::string::npos) << r.output;  // re-flown alike
  const nlohmann::json envelope = nlohmann::json::parse(ReadText(dir + "/envelope.json"));
  long collided_curves = 0;
  for (const std::string law : {"hua", "none"}) {
    for (const nlohmann::json& cell : envelope["cells"]) {
      if (cell["law"] == law && cell["collisions"].get<long>() > 0) {
        ++collided_curves;
        break;
      }
    }
  }
  ASSERT_GE(collided_curves, 1);  // the wall at 3 m/s without avoidance
  const PageRun report = LoadPage("file://" + dir + "/report.html", dir + "/browser");
  ExpectCleanPage(report);
  if (report.selftest.is_null()) return;
  EXPECT_EQ(report.selftest["page"], "sweep");
  EXPECT_EQ(report.selftest["cells"], 4);  // 2 speeds x 2 laws
  EXPECT_EQ(report.selftest["table_rows"], 4);
  EXPECT_EQ(report.selftest["critical"], envelope["critical_speeds"].size());
  EXPECT_EQ(report.selftest["charts"], 1);  // no other axis: one setting
  EXPECT_EQ(report.selftest["curves"], 2);
  EXPECT_EQ(report.selftest["points"], 4);
  EXPECT_EQ(report.selftest["replays"], collided_curves);
  for (const auto& entry : std::filesystem::directory_iterator(dir + "/replays")) {
    const nlohmann::json summary = nlohmann::json::parse(ReadText(entry.path().string() + "/summary.json"));
    EXPECT_TRUE(summary["collided"].get<bool>()) << entry.path();
    const PageRun page = LoadPage("file://" + entry.path().string() + "/replay.html", dir + "/browser");
    ExpectCleanPage(page);
  }
}

}  // namespace
}  // namespace hoverguard
