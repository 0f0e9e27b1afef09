// `hoverguard batch` and `hoverguard merge` as a user meets them: exit codes, the replay command
// printed for a collided run (and that it replays the run exactly), the JUnit report, and the
// project's own CI check: a small full-stack batch on every bundled mission, asserting no collision.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/apps/run_cli.h"
#include "tests/scratch_dir.h"

namespace {

using hoverguard::testing::CommandResult;
using hoverguard::testing::RunCli;
using hoverguard::testing::ReadText;
using hoverguard::testing::ScratchDir;
namespace fs = std::filesystem;

const std::string kRoot = HOVERGUARD_SOURCE_DIR;

TEST(BatchCommand, CollidedRunsFailTheAssertionWithACommandThatReplaysThem) {
  const ScratchDir scratch("batch_cli_collide");
  const std::string out = scratch.Path("out"), junit = out + "_junit.xml";
  const std::string mission = kRoot + "/tests/batch/data/oracle_wall_no_avoidance.yaml";
  const CommandResult r = RunCli("batch " + mission + " --runs 6 --jobs 2 --seed 3 --out " + out +
                                 " --assert-no-collision --junit " + junit);
  ASSERT_EQ(r.exit_code, 3) << r.output;
  const std::size_t at = r.output.find("replay: ");
  ASSERT_NE(at, std::string::npos) << r.output;
  const std::string replay = r.output.substr(at + 8, r.output.find('\n', at) - at - 8);
  const std::string index = replay.substr(replay.find("--run-index ") + 12,
                                          replay.find(" --out") - replay.find("--run-index ") - 12);
  // The replay command, run as printed, gives the batch's numbers for that run.
  const CommandResult again = RunCli(replay.substr(replay.find(" run ") + 1));
  ASSERT_EQ(again.exit_code, 0) << again.output;
  nlohmann::json alone =
      nlohmann::json::parse(ReadText(out + "/replay_" + index + "/summary.json"));
  nlohmann::json from_batch;
  std::ifstream runs(out + "/runs.jsonl");
  for (std::string line; std::getline(runs, line);) {
    nlohmann::json j = nlohmann::json::parse(line);
    if (std::to_string(j["index"].get<long>()) == index) from_batch = j;
  }
  ASSERT_FALSE(from_batch.is_null());
  EXPECT_TRUE(alone["collided"].get<bool>());
  for (const char* key : {"collision", "min_clearance_m", "seed", "max_speed_mps", "duration_s"}) {
    EXPECT_EQ(alone[key], from_batch[key]) << key;
  }
  // The JUnit report: one case per run, the collided ones failed with their replay command.
  const std::string xml = ReadText(junit);
  EXPECT_NE(xml.find("tests=\"6\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("<failure"), std::string::npos);
  EXPECT_NE(xml.find("--run-index " + index), std::string::npos);
}

// Failed runs (here a speed bound of 4 m/s under sticks of 2-8 m/s) are recorded and listed; they
// fail --assert-no-collision and the JUnit report, and their replay exits 4 with the same failure.
TEST(BatchCommand, FailedRunsFailTheAssertionAndReplayWithExitFour) {
  const ScratchDir scratch("batch_cli_fail");
  const std::string out = scratch.Path("out"), junit = out + "_junit.xml";
  const std::string mission = out + "_mission.yaml";
  std::ofstream(mission) << "name: failing\nworld: " << kRoot << "/worlds/wall.yaml\nduration: 6\n"
                         << "start: {position: [-12, 0, -2], yaw: 0}\n"
                         << "goal: {position: [10, 0, -2], radius: 1}\npilot: {kind: careless}\n"
                         << "perception: {mode: oracle}\nfailure: {max_speed_mps: 4.0}\n"
                         << "batch:\n  pilot_speed: {min: 2, max: 8}\n";
  const CommandResult r = RunCli("batch " + mission + " --runs 6 --jobs 2 --seed 3 --out " + out +
                                 " --assert-no-collision --junit " + junit);
  ASSERT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("0 of 6 runs collided and"), std::string::npos) << r.output;
  const nlohmann::json s = nlohmann::json::parse(ReadText(out + "/summary.json"));
  const long failures = s["all"]["failures"].get<long>();
  ASSERT_GT(failures, 0);
  EXPECT_NE(r.output.find(std::to_string(failures) + " failed (--assert-no-collision)"),
            std::string::npos) << r.output;
  const std::size_t at = r.output.find("failed: run ");
  ASSERT_NE(at, std::string::npos) << r.output;
  const std::string line = r.output.substr(at, r.output.find('\n', at) - at);
  const std::string replay = line.substr(line.find("replay: ") + 8);
  const long index = std::stol(line.substr(12));
  const std::string xml = ReadText(junit);
  EXPECT_NE(xml.find("failures=\"" + std::to_string(failures) + "\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("bound_violated"), std::string::npos) << xml;
  const CommandResult again = RunCli(replay.substr(replay.find(" run ") + 1));
  ASSERT_EQ(again.exit_code, 4) << again.output;
  const nlohmann::json alone = nlohmann::json::parse(
      ReadText(out + "/replay_" + std::to_string(index) + "/summary.json"));
  EXPECT_EQ(alone["failure"], s["failed_runs"][0]["failure"]);
  EXPECT_EQ(s["failed_runs"][0]["index"].get<long>(), index);
}

TEST(BatchCommand, BadInputExitsTwoAndWritesNothing) {
  const ScratchDir scratch("batch_cli_bad");
  const std::string out = scratch.Path("out");
  const std::string mission = kRoot + "/tests/batch/data/oracle_wall.yaml";
  for (const std::string& args : {std::string("--runs 0"), std::string("--runs 3 --jobs 0"),
                                  std::string("--runs 3 --shard 0/2"),
                                  std::string("--runs 3 --shard x")}) {
    const CommandResult r = RunCli("batch " + mission + " " + args + " --out " + out);
    EXPECT_NE(r.exit_code, 0) << args << "\n" << r.output;
    EXPECT_FALSE(fs::exists(out)) << args;
  }
  // A law that is empty or unknown: exit 2, naming the option or the law, nothing written.
  const CommandResult empty_law = RunCli("batch " + mission + " --runs 2 --law '' --out " + out);
  EXPECT_EQ(empty_law.exit_code, 2) << empty_law.output;
  EXPECT_NE(empty_law.output.find("--law = \"\": must name a law"), std::string::npos)
      << empty_law.output;
  const CommandResult unknown = RunCli("batch " + mission + " --runs 2 --law px5 --out " + out);
  EXPECT_EQ(unknown.exit_code, 2) << unknown.output;
  EXPECT_NE(unknown.output.find("px5"), std::string::npos) << unknown.output;
  EXPECT_FALSE(fs::exists(out));
  const CommandResult merge = RunCli("merge " + out + "_nothing --out " + out);
  EXPECT_EQ(merge.exit_code, 2) << merge.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST(BatchCommand, ShardsMergeIntoOneBatch) {
  const std::string mission = kRoot + "/tests/batch/data/oracle_wall.yaml";
  const ScratchDir scratch("batch_cli_shards");
  const std::string whole = scratch.Path("whole"), a = scratch.Path("shard_a"),
                    b = scratch.Path("shard_b"), merged = scratch.Path("merged");
  ASSERT_EQ(RunCli("batch " + mission + " --runs 6 --out " + whole).exit_code, 0);
  ASSERT_EQ(RunCli("batch " + mission + " --runs 6 --shard 1/2 --out " + a).exit_code, 0);
  ASSERT_EQ(RunCli("batch " + mission + " --runs 6 --shard 2/2 --out " + b).exit_code, 0);
  const CommandResult m = RunCli("merge " + a + " " + b + " --out " + merged);
  ASSERT_EQ(m.exit_code, 0) << m.output;
  nlohmann::json s1 = nlohmann::json::parse(ReadText(whole + "/summary.json"));
  nlohmann::json s2 = nlohmann::json::parse(ReadText(merged + "/summary.json"));
  s1.erase("timing");
  s2.erase("timing");
  EXPECT_EQ(s1, s2);
}

// The project's CI check: every bundled mission, full stack (lidar, map, planes), varied as its
// `batch:` section says, must not collide.
class BundledBatch : public ::testing::TestWithParam<const char*> {};

TEST_P(BundledBatch, TensOfFullStackRunsDoNotCollide) {
  const std::string name = GetParam();
  const ScratchDir scratch(std::string("batch_cli_ci_") + name);
  const std::string out = scratch.Path("out");
  const int runs = name == std::string("corridor") ? 10 : 12;  // the corridor costs 4x per run
  const CommandResult r =
      RunCli("batch " + kRoot + "/worlds/missions/" + name + ".yaml --runs " +
             std::to_string(runs) + " --jobs 2 --seed 1 --assert-no-collision --no-report --out " + out);  // the report: tests/report
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json s = nlohmann::json::parse(ReadText(out + "/summary.json"));
  EXPECT_EQ(s["all"]["runs"].get<long>(), runs);
  EXPECT_EQ(s["all"]["collisions"].get<long>(), 0);
  EXPECT_EQ(s["all"]["failures"].get<long>(), 0);
  EXPECT_EQ(s["by_perception_mode"].begin().key(), "lidar");
}

INSTANTIATE_TEST_SUITE_P(Missions, BundledBatch,
                         ::testing::Values("forest", "wall", "corridor", "room"));

}  // namespace
