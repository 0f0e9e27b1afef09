// `hoverguard run` as a user meets it: the bundled default, the files it writes, the exit codes
// (0 completed, 2 bad input, 3 a collision under --assert-no-collision, 4 a failed run), and
// nothing written on bad input.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "src/mission/telemetry_sample.h"
#include "tests/apps/run_cli.h"
#include "tests/scratch_dir.h"

namespace {

using hoverguard::testing::CommandResult;
using hoverguard::testing::RunCli;
using hoverguard::testing::ScratchDir;
namespace fs = std::filesystem;

const std::string kRoot = HOVERGUARD_SOURCE_DIR;

nlohmann::json ReadJson(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

// telemetry.csv's header, the one kTelemetryColumns defines.
std::string TelemetryHeaderStart() {
  std::string header;
  for (const char* column : hoverguard::kTelemetryColumns) header += (header.empty() ? "" : ",") + std::string(column);
  return header;
}

std::string FirstLine(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  return line;
}

TEST(RunCommand, DefaultMissionFliesTheForestWithoutCollision) {
  const ScratchDir scratch("run_test_default");
  const std::string out = scratch.Path("out");
  const CommandResult r = RunCli("run --out " + out + " --assert-no-collision");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("mission \"forest\""), std::string::npos) << r.output;
  const nlohmann::json s = ReadJson(out + "/summary.json");
  EXPECT_FALSE(s["collided"].get<bool>());
  EXPECT_TRUE(s["collision"].is_null());
  EXPECT_EQ(s["perception_mode"], "lidar");
  EXPECT_GT(s["min_clearance_m"].get<double>(), 0.3);
  EXPECT_TRUE(s["goal_reached"].get<bool>());
  EXPECT_GT(s["perception"]["samples"].get<int>(), 100);
  EXPECT_TRUE(s["completed"].get<bool>());
  EXPECT_TRUE(s["failure"].is_null());
  EXPECT_LE(s["perception"]["scored_by_ray"].get<long>(), s["perception"]["samples"].get<long>());
  EXPECT_TRUE(s["perception"]["distance_p95_m"].is_number());
  EXPECT_GE(s["avoidance"]["sigma_max_mps"]["plane_id"].get<int>(), 0);
  for (const char* key : {"time_to_goal_s", "intent_rms_mps", "intervention_fraction",
                          "max_tilt_deg", "thrust_saturated_fraction", "timing", "seed"}) {
    EXPECT_TRUE(s.contains(key)) << key;
  }
  EXPECT_EQ(FirstLine(out + "/telemetry.csv").rfind(TelemetryHeaderStart(), 0), 0u);
}

TEST(RunCommand, ACollisionIsACompletedRunUnlessAsserted) {
  const std::string mission = kRoot + "/tests/apps/data/no_avoidance_wall.yaml";
  const ScratchDir scratch("run_test_collision");
  const std::string out = scratch.Path("out");
  const CommandResult plain = RunCli("run " + mission + " --out " + out);
  EXPECT_EQ(plain.exit_code, 0) << plain.output;
  const nlohmann::json s = ReadJson(out + "/summary.json");
  ASSERT_TRUE(s["collided"].get<bool>());
  EXPECT_EQ(s["collision"]["obstacle"], "wall");
  // Careless pilot at 3 m/s from 8 m: contact when the 0.35 m sphere reaches x = -0.35.
  EXPECT_NEAR(s["collision"]["position"][0].get<double>(), -0.35, 0.01);
  const CommandResult asserted = RunCli("run " + mission + " --out " + out + " --assert-no-collision");
  EXPECT_EQ(asserted.exit_code, 3) << asserted.output;
  EXPECT_NE(asserted.output.find("COLLISION"), std::string::npos);
}

TEST(RunCommand, SameSeedGivesTheSameTelemetry) {
  const std::string mission = kRoot + "/worlds/missions/wall.yaml";
  const ScratchDir scratch("run_test_seed");
  const std::string a = scratch.Path("a"), b = scratch.Path("b");
  ASSERT_EQ(RunCli("run " + mission + " --seed 5 --out " + a).exit_code, 0);
  ASSERT_EQ(RunCli("run " + mission + " --seed 5 --out " + b).exit_code, 0);
  std::ifstream fa(a + "/telemetry.csv"), fb(b + "/telemetry.csv");
  std::stringstream ta, tb;
  ta << fa.rdbuf();
  tb << fb.rdbuf();
  EXPECT_GT(ta.str().size(), 1000u);
  EXPECT_EQ(ta.str(), tb.str());
  EXPECT_EQ(ReadJson(a + "/summary.json")["seed"].get<std::uint64_t>(), 5u);
}

// --law flies a mission with another law than its own; the file is still checked against its own.
TEST(RunCommand, LawOverridesTheMissionsAvoidanceLaw) {
  const ScratchDir scratch("run_test_law");
  const std::string dir = scratch.path().string();
  const std::string mission = dir + "/law_none.yaml";
  std::ofstream(mission) << "world: " << kRoot << "/worlds/wall.yaml\nduration: 2\n"
                         << "perception: {mode: oracle}\navoidance: {law: none}\n";
  const CommandResult hua = RunCli("run " + mission + " --law hua --out " + dir + "/out");
  EXPECT_EQ(hua.exit_code, 0) << hua.output;
  EXPECT_NE(hua.output.find("mission \"law_none\" in " + kRoot + "/worlds/wall.yaml, law hua"),
            std::string::npos)
      << hua.output;
  EXPECT_NE(hua.output.find("note: flying law hua instead of the mission's none"), std::string::npos)
      << hua.output;

  const CommandResult same = RunCli("run " + kRoot + "/worlds/missions/wall.yaml --perception oracle "
                                    "--law hua --out " + dir + "/same");
  EXPECT_EQ(same.exit_code, 0) << same.output;
  EXPECT_NE(same.output.find(", law hua\n"), std::string::npos) << same.output;
  EXPECT_EQ(same.output.find("note: flying law"), std::string::npos) << same.output;

  const CommandResult empty = RunCli("run " + mission + " --law '' --out " + dir + "/empty");
  EXPECT_EQ(empty.exit_code, 2) << empty.output;
  EXPECT_NE(empty.output.find("error: --law = \"\": must name a law"), std::string::npos)
      << empty.output;
  EXPECT_FALSE(fs::exists(dir + "/empty"));
}

// A parameter of another law is refused before the run: file, line:column, field and value.
TEST(RunCommand, AParameterOfAnotherLawExitsTwo) {
  const ScratchDir scratch("run_test_law_bad");
  const std::string dir = scratch.path().string();
  const std::string hua_field = dir + "/hua_field.yaml";
  std::ofstream(hua_field) << "world: " << kRoot << "/worlds/wall.yaml\n"
                           << "avoidance:\n  law: none\n  d_star: 3\n";
  const CommandResult r = RunCli("run " + hua_field + " --out " + dir + "/out");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("error: " + hua_field + ":4:11: avoidance.d_star = 3: a parameter of law "
                          "hua (avoidance.law is none)"),
            std::string::npos)
      << r.output;
  // --law does not excuse the file: its sections are checked against its own law.
  const std::string other_section = dir + "/other_section.yaml";
  std::ofstream(other_section) << "world: " << kRoot << "/worlds/wall.yaml\n"
                               << "avoidance:\n  law: none\n  px4: {max_accel: 3}\n";
  const CommandResult o = RunCli("run " + other_section + " --law px4 --out " + dir + "/out");
  EXPECT_EQ(o.exit_code, 2) << o.output;
  EXPECT_NE(o.output.find(other_section + ":4:8: avoidance.px4 = a mapping: not a key of avoidance"),
            std::string::npos)
      << o.output;
  EXPECT_FALSE(fs::exists(dir + "/out"));
}

TEST(RunCommand, BadInputExitsTwoAndWritesNothing) {
  const ScratchDir scratch("run_test_bad");
  const std::string out = scratch.Path("out");
  const CommandResult missing = RunCli("run " + kRoot + "/worlds/missions/nope.yaml --out " + out);
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.output.find("nope.yaml"), std::string::npos) << missing.output;
  EXPECT_FALSE(fs::exists(out));

  const CommandResult bad_mode =
      RunCli("run " + kRoot + "/worlds/missions/wall.yaml --perception sonar --out " + out);
  EXPECT_EQ(bad_mode.exit_code, 2);
  EXPECT_NE(bad_mode.output.find("--perception = \"sonar\""), std::string::npos) << bad_mode.output;
  EXPECT_FALSE(fs::exists(out));

  // --out under a regular file cannot be created.
  const std::string file = scratch.Path("file");
  { std::ofstream(file) << "x"; }
  const CommandResult unwritable =
      RunCli("run " + kRoot + "/worlds/missions/wall.yaml --out " + file + "/sub");
  EXPECT_EQ(unwritable.exit_code, 2);
  EXPECT_NE(unwritable.output.find("--out"), std::string::npos) << unwritable.output;
}

// The divergence issue, as reported: the bundled forest with dynamics and control at 100 Hz and
// k_omega = 300 printed "error: div.yaml: p_I = (nan, nan, nan): must be finite", exited 2 and
// wrote nothing. It is a failed run: exit 4, its summary and telemetry up to the failure written.
// open_air: in a world without obstacles (over the forest, without the bounds, the exploding
// state is found inside the ground's solid first: a collision, rightly). Written into `dir`.
std::string DivergingMission(const ScratchDir& dir, const std::string& extra, bool open_air = false) {
  const std::string path = dir.Path("div.yaml");
  std::string world = std::string(kRoot) + "/worlds/forest.yaml";
  if (open_air) {
    world = dir.Path("open_air.yaml");
    std::ofstream(world) << "name: open_air\nobjects: []\n";
  }
  std::ofstream(path) << "name: div\nworld: " << world << "\nduration: 40\n"
                      << "goal: {position: [60, 0, -2], radius: 2}\npilot: {kind: careless, speed: 4}\n"
                      << "timing: {dt: 0.01, control_rate_hz: 100}\ncontroller: {k_omega: 300}\n"
                      << extra;
  return path;
}

TEST(RunCommand, ADivergingRunExitsFourWithItsFailureWritten) {
  for (const auto& [extra, kind] :
       {std::pair<std::string, std::string>{"", "bound_violated"},
        std::pair<std::string, std::string>{"failure: {max_speed_mps: 1.0e300, max_distance_m: 1.0e300}\n",
                                            "diverged"}}) {
    const ScratchDir scratch("run_test_div_" + kind);
    const std::string mission = DivergingMission(scratch, extra, kind == "diverged");
    const std::string out = scratch.Path("out");
    const CommandResult r = RunCli("run " + mission + " --out " + out + " --assert-no-collision");
    EXPECT_EQ(r.exit_code, 4) << r.output;
    EXPECT_NE(r.output.find("FAILED (" + kind + ")"), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("must be finite"), std::string::npos) << r.output;
    const nlohmann::json s = ReadJson(out + "/summary.json");
    EXPECT_FALSE(s["completed"].get<bool>());
    EXPECT_FALSE(s["collided"].get<bool>());
    EXPECT_EQ(s["failure"]["kind"], kind);
    EXPECT_LT(s["failure"]["time_s"].get<double>(), 0.5);
    EXPECT_FALSE(s["failure"]["message"].get<std::string>().empty());
    EXPECT_EQ(FirstLine(out + "/telemetry.csv").rfind(TelemetryHeaderStart(), 0), 0u);
  }
}

TEST(RunCommand, ABadFailureBoundIsBadInput) {
  const ScratchDir scratch("run_test_bad_bound");
  const std::string mission = DivergingMission(scratch, "failure: {max_speed_mps: -1}\n");
  const std::string out = scratch.Path("out");
  const CommandResult r = RunCli("run " + mission + " --out " + out);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("failure.max_speed_mps"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST(RunCommand, HelpDocumentsTheExitCodes) {
  const CommandResult r = RunCli("run --help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.output.find("4 a failed run"), std::string::npos) << r.output;
}

}  // namespace
