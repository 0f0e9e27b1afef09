// `hoverguard run` as a user meets it: the bundled default, the files it writes, the exit codes
// (0 completed, 2 bad input, 3 a collision under --assert-no-collision), and nothing written on
// bad input.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/apps/run_cli.h"

namespace {

using hoverguard::testing::CommandResult;
using hoverguard::testing::RunCli;
using hoverguard::testing::FreshDir;
namespace fs = std::filesystem;

const std::string kRoot = HOVERGUARD_SOURCE_DIR;

nlohmann::json ReadJson(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

std::string FirstLine(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  return line;
}

TEST(RunCommand, DefaultMissionFliesTheForestWithoutCollision) {
  const std::string out = FreshDir("run_test_default");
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
  for (const char* key : {"time_to_goal_s", "intent_rms_mps", "intervention_fraction",
                          "max_tilt_deg", "thrust_saturated_fraction", "timing", "seed"}) {
    EXPECT_TRUE(s.contains(key)) << key;
  }
  EXPECT_EQ(FirstLine(out + "/telemetry.csv").rfind("t,x,y,z,vx,vy,vz,", 0), 0u);
}

TEST(RunCommand, ACollisionIsACompletedRunUnlessAsserted) {
  const std::string mission = kRoot + "/tests/apps/data/no_avoidance_wall.yaml";
  const std::string out = FreshDir("run_test_collision");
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
  const std::string a = FreshDir("run_test_seed_a"), b = FreshDir("run_test_seed_b");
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

TEST(RunCommand, BadInputExitsTwoAndWritesNothing) {
  const std::string out = FreshDir("run_test_bad");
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
  const std::string file = FreshDir("run_test_bad_file");
  { std::ofstream(file) << "x"; }
  const CommandResult unwritable =
      RunCli("run " + kRoot + "/worlds/missions/wall.yaml --out " + file + "/sub");
  EXPECT_EQ(unwritable.exit_code, 2);
  EXPECT_NE(unwritable.output.find("--out"), std::string::npos) << unwritable.output;
  fs::remove(file);
}

}  // namespace
