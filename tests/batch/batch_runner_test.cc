// hoverguard batch end to end at the library level, on a quick oracle mission: run i is run i
// whatever the jobs, shards or interruptions; bad options and directories are refused.
#include "src/batch/batch_runner.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "src/batch/batch_merge.h"
#include "src/mission/mission_loader.h"
#include "src/mission/mission_report.h"
#include "src/mission/mission_runner.h"
#include "src/mission/mission_variation.h"
#include "src/world/world_loader.h"
#include "tests/scratch_dir.h"

namespace hoverguard {
namespace {
namespace fs = std::filesystem;

const std::string kMission = std::string(HOVERGUARD_SOURCE_DIR) + "/tests/batch/data/oracle_wall.yaml";

BatchOptions Options(const std::string& out, long runs = 12, int jobs = 1) {
  BatchOptions o;
  o.mission_path = kMission;
  o.runs = runs;
  o.jobs = jobs;
  o.seed = 42;
  o.out_dir = out;
  return o;
}

// A run's line without what depends on the machine (wall and CPU time).
nlohmann::json Comparable(const std::string& line) {
  nlohmann::json j = nlohmann::json::parse(line);
  j.erase("timing");
  return j;
}

std::map<long, nlohmann::json> Lines(const std::string& dir) {
  std::map<long, nlohmann::json> lines;
  std::ifstream in(dir + "/runs.jsonl");
  for (std::string line; std::getline(in, line);) {
    const nlohmann::json j = Comparable(line);
    lines[j["index"].get<long>()] = j;
  }
  return lines;
}

nlohmann::json SummaryWithoutTiming(const std::string& dir) {
  std::ifstream in(dir + "/summary.json");
  nlohmann::json s = nlohmann::json::parse(in);
  s.erase("timing");
  return s;
}

// The prepared-world cache: one preparation per key while it is kept, the least recently asked
// for dropped beyond the capacity, a failed preparation not kept.
TEST(BatchRunner, PreparedWorldCacheBuildsEachWorldOnceWhileKept) {
  const auto world = std::make_shared<const WorldModel>();  // empty: nothing to build but valid
  long loads = 0;
  const auto load = [&]() -> std::shared_ptr<const WorldModel> { ++loads; return world; };
  PreparedWorldCache cache(2);
  const auto a = cache.Get("a", load);
  EXPECT_EQ(cache.Get("a", load), a);  // the same object, not rebuilt
  EXPECT_EQ(&a->world(), world.get());
  cache.Get("b", load);
  EXPECT_EQ(loads, 2);
  cache.Get("a", load);               // kept: "a", "b"
  cache.Get("c", load);               // drops "b", the least recently asked for
  EXPECT_EQ(loads, 3);
  EXPECT_EQ(cache.Get("a", load), a);
  cache.Get("b", load);               // built again
  EXPECT_EQ(loads, 4);
  EXPECT_EQ(cache.built(), 4);
  const auto refused = [&]() -> std::shared_ptr<const WorldModel> {
    ++loads;
    throw std::invalid_argument("bad world");
  };
  EXPECT_THROW(cache.Get("d", refused), std::invalid_argument);
  EXPECT_THROW(cache.Get("d", refused), std::invalid_argument);  // retried, not kept as a value
  EXPECT_EQ(loads, 6);
  EXPECT_NE(cache.Get("d", load), nullptr);
  EXPECT_EQ(cache.built(), 5);
}

TEST(BatchRunner, ResultsDoNotDependOnTheNumberOfJobs) {
  const testing::ScratchDir scratch("batch_test_jobs");
  const std::string one = scratch.Path("jobs1"), two = scratch.Path("jobs2");
  const BatchResult a = RunBatch(Options(one, 12, 1));
  const BatchResult b = RunBatch(Options(two, 12, 2));
  ASSERT_EQ(a.runs.size(), 12u);
  ASSERT_EQ(b.runs.size(), 12u);
  EXPECT_EQ(Lines(one), Lines(two));
  EXPECT_EQ(SummaryWithoutTiming(one), SummaryWithoutTiming(two));
  // The runs really differ from each other (the variation is applied).
  EXPECT_NE(Lines(one)[0]["max_speed_mps"], Lines(one)[1]["max_speed_mps"]);
}

TEST(BatchRunner, ARunReplaysAloneBitForBit) {
  const testing::ScratchDir scratch("batch_test_replay");
  const std::string dir = scratch.Path("replay");
  RunBatch(Options(dir, 4, 2));
  const MissionConfig base = LoadMission(kMission);
  const MissionConfig run3 = MissionForRun(base, 42, 3);
  const MissionResult replay = RunMission(run3, LoadWorld(run3.world_file));
  nlohmann::json alone = nlohmann::json::parse(MissionSummaryJson(replay, -1));
  alone.erase("timing");
  nlohmann::json from_batch = Lines(dir)[3];
  // What a batch adds to `hoverguard run`'s summary (which names the law itself): the index,
  // the drawn values, the telemetry measures.
  EXPECT_EQ(from_batch["law"], "hua");
  for (const char* key : {"index", "world_seed", "drawn", "stuck", "stuck_time_s",
                          "rms_jerk_mps3"}) {
    EXPECT_TRUE(from_batch.contains(key)) << key;
    from_batch.erase(key);
  }
  EXPECT_EQ(alone, from_batch);
  EXPECT_EQ(ReplayCommand(Options(dir), {3, "hua"}),
            "hoverguard run " + kMission + " --law hua --batch-seed 42 --run-index 3 --out " + dir +
                "/replay_3");
  EXPECT_EQ(ReplayCommand(Options(dir), {3, "cbf"}, /*several_laws=*/true),
            "hoverguard run " + kMission + " --law cbf --batch-seed 42 --run-index 3 --out " + dir +
                "/replay_3_cbf");
}

TEST(BatchRunner, MergedShardsEqualOneBatch) {
  const testing::ScratchDir scratch("batch_test_shards");
  const std::string whole = scratch.Path("whole");
  RunBatch(Options(whole, 10, 2));
  std::vector<std::string> shards;
  for (int k = 1; k <= 3; ++k) {
    BatchOptions o = Options(scratch.Path("shard" + std::to_string(k)), 10, 1);
    o.shard_index = k;
    o.shard_count = 3;
    const BatchResult r = RunBatch(o);
    EXPECT_EQ(r.runs.size(), k == 1 ? 4u : 3u);  // 0 3 6 9 | 1 4 7 | 2 5 8
    shards.push_back(o.out_dir);
  }
  const std::string merged = scratch.Path("merged");
  const MergeResult m = MergeShards(shards, merged);
  EXPECT_EQ(m.runs, 10);
  EXPECT_EQ(Lines(merged), Lines(whole));
  EXPECT_EQ(SummaryWithoutTiming(merged), SummaryWithoutTiming(whole));

  // A shard missing, given twice, or from another batch: refused, nothing written.
  const std::string refused = scratch.Path("refused");
  EXPECT_THROW(MergeShards({shards[0], shards[1]}, refused), std::runtime_error);
  EXPECT_THROW(MergeShards({shards[0], shards[0], shards[1], shards[2]}, refused), std::runtime_error);
  BatchOptions other = Options(scratch.Path("other_seed"), 10, 1);
  other.seed = 7;
  other.shard_index = 3;
  other.shard_count = 3;
  RunBatch(other);
  try {
    MergeShards({shards[0], shards[1], other.out_dir}, refused);
    FAIL() << "merged shards of different batches";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("seed 7 vs 42"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(refused));
}

TEST(BatchRunner, ResumeRedoesOnlyMissingAndTornRuns) {
  const testing::ScratchDir scratch("batch_test_resume");
  const std::string full = scratch.Path("resume_full"), cut = scratch.Path("resume_cut");
  RunBatch(Options(full, 8, 2));
  RunBatch(Options(cut, 8, 2));
  // Keep the first 5 lines and half of the 6th: a batch killed while writing.
  std::vector<std::string> lines;
  {
    std::ifstream in(cut + "/runs.jsonl");
    for (std::string line; std::getline(in, line);) lines.push_back(line);
  }
  {
    std::ofstream out(cut + "/runs.jsonl", std::ios::trunc);
    for (int i = 0; i < 5; ++i) out << lines[i] << "\n";
    out << lines[5].substr(0, lines[5].size() / 2);
  }
  fs::remove(cut + "/summary.json");
  BatchOptions o = Options(cut, 8, 2);
  o.resume = true;
  const BatchResult r = RunBatch(o);
  EXPECT_EQ(r.resumed, 5);
  EXPECT_EQ(r.torn_lines, 1);
  EXPECT_EQ(r.runs.size(), 8u);
  EXPECT_EQ(Lines(cut), Lines(full));
  EXPECT_EQ(SummaryWithoutTiming(cut), SummaryWithoutTiming(full));
  // A second resume has nothing left to do.
  EXPECT_EQ(RunBatch(o).resumed, 8);
}

TEST(BatchRunner, RefusesAnExistingBatchWithoutResumeAndAnotherBatchWithIt) {
  const testing::ScratchDir scratch("batch_test_existing");
  const std::string dir = scratch.Path("existing");
  RunBatch(Options(dir, 2, 1));
  const std::string before = fs::file_size(dir + "/runs.jsonl") > 0 ? "ok" : "";
  EXPECT_THROW(RunBatch(Options(dir, 2, 1)), std::runtime_error);
  BatchOptions other = Options(dir, 2, 1);
  other.resume = true;
  other.seed = 43;
  try {
    RunBatch(other);
    FAIL() << "resumed another batch";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("another batch"), std::string::npos) << e.what();
  }
  EXPECT_EQ(Lines(dir).size(), 2u);
  EXPECT_EQ(before, "ok");
}

TEST(BatchRunner, RefusesBadOptionsBeforeWritingAnything) {
  const testing::ScratchDir scratch("batch_test_bad_options");
  const std::string dir = scratch.Path("bad_options");
  auto expect_refused = [&](BatchOptions o, const std::string& part) {
    try {
      RunBatch(o);
      FAIL() << "accepted: " << part;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(dir));
  };
  expect_refused(Options(dir, 0), "--runs = 0");
  expect_refused(Options(dir, 3, 0), "--jobs = 0");
  BatchOptions shard = Options(dir);
  shard.shard_index = 4;
  shard.shard_count = 3;
  expect_refused(shard, "--shard = 4/3");
  int k = 0, m = 0;
  for (const char* text : {"0/2", "3/2", "a/b", "1/", "/2", "1-2", "1/2/3", "-1/2", ""}) {
    EXPECT_THROW(ParseShard(text, &k, &m), std::invalid_argument) << text;
  }
  ParseShard("2/5", &k, &m);
  EXPECT_EQ(k, 2);
  EXPECT_EQ(m, 5);
}

// A mission every run of which RunMission would refuse (a perception period of 1/7 s is not a
// whole number of 1 ms steps) is bad input of the batch, refused before anything is written, not
// N failed runs.
TEST(BatchRunner, AMissionNoRunCanFlyIsRefusedBeforeWritingAnything) {
  const testing::ScratchDir scratch("batch_test_unrunnable");
  const std::string dir = scratch.Path("unrunnable");
  const std::string mission = dir + ".yaml";
  std::ofstream(mission) << "world: " << HOVERGUARD_SOURCE_DIR
                         << "/worlds/wall.yaml\nperception: {mode: oracle, lidar: {rate_hz: 7}}\n";
  BatchOptions o = Options(dir, 3, 1);
  o.mission_path = mission;
  try {
    RunBatch(o);
    FAIL() << "accepted a mission no run can fly";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(mission + ": mission.perception.lidar.rate_hz"),
              std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir));
}

TEST(BatchRunner, AMissionThatVariesAnUnknownFieldIsRefused) {
  const std::string text = "world: " + std::string(HOVERGUARD_SOURCE_DIR) +
                           "/worlds/wall.yaml\nbatch:\n  mass: {min: 1, max: 2}\n";
  try {
    LoadMissionFromString(text, "m.yaml", ".");
    FAIL() << "accepted an unknown varied field";
  } catch (const MissionLoadError& e) {
    EXPECT_NE(std::string(e.what()).find("m.yaml:3:3: batch.mass"), std::string::npos) << e.what();
  }
  const std::string bad_range = "world: " + std::string(HOVERGUARD_SOURCE_DIR) +
                                "/worlds/wall.yaml\nbatch:\n  pilot_speed: {min: 5, max: 2}\n";
  EXPECT_THROW(LoadMissionFromString(bad_range, "m.yaml", "."), MissionLoadError);
}

TEST(BatchRunner, CollisionsAreCountedWithAWilsonInterval) {
  const testing::ScratchDir scratch("batch_test_collisions");
  const std::string dir = scratch.Path("collisions");
  BatchOptions o = Options(dir, 10, 2);
  o.mission_path = std::string(HOVERGUARD_SOURCE_DIR) + "/tests/batch/data/oracle_wall_no_avoidance.yaml";
  const BatchResult r = RunBatch(o);
  // 12 m at 0.5-4 m/s within 6 s: the runs faster than ~2.1 m/s reach the wall.
  const nlohmann::json s = nlohmann::json::parse(r.summary_json);
  const long collisions = s["all"]["collisions"].get<long>();
  EXPECT_EQ(collisions, static_cast<long>(r.collided.size()));
  EXPECT_GT(collisions, 0);
  EXPECT_LT(collisions, 10);
  for (const RunKey& run : r.collided) {
    EXPECT_EQ(run.law, "hua");
    const nlohmann::json line = Lines(dir)[run.index];
    EXPECT_TRUE(line["collided"].get<bool>());
    EXPECT_GT(line["max_speed_mps"].get<double>(), 2.0);
  }
  const double n = 10, k = static_cast<double>(collisions), z = 1.959963984540054;
  const double centre = (k + z * z / 2) / (n + z * z);
  const double half = z * std::sqrt(k * (n - k) / n + z * z / 4) / (n + z * z);
  EXPECT_NEAR(s["all"]["collision_rate"]["ci95_lower"].get<double>(), centre - half, 1e-12);
  EXPECT_NEAR(s["all"]["collision_rate"]["ci95_upper"].get<double>(), centre + half, 1e-12);
  EXPECT_EQ(s["collided_runs"].size(), r.collided.size());
  // Why each run missed its goal, in counts: every collided run's goal_status is "collided".
  long counted = 0;
  for (const auto& [kind, runs] : s["all"]["goal_status"].items()) counted += runs.get<long>();
  EXPECT_EQ(counted, 10);
  EXPECT_EQ(s["all"]["goal_status"]["collided"].get<long>(), collisions);
  for (const RunKey& run : r.collided) EXPECT_EQ(Lines(dir)[run.index]["goal_status"], "collided");
}

// The oracle wall with a speed bound of 4 m/s and sticks of 2-8 m/s: the runs with a fast stick
// fail (bound_violated) within a second, the others fly their 6 s. Written into `dir`.
std::string FailingMission(const testing::ScratchDir& dir) {
  const std::string path = dir.Path("failing.yaml");
  std::ofstream(path) << "name: failing\nworld: " << HOVERGUARD_SOURCE_DIR
                      << "/worlds/wall.yaml\nduration: 6\nstart: {position: [-12, 0, -2], yaw: 0}\n"
                         "goal: {position: [10, 0, -2], radius: 1}\npilot: {kind: careless, speed: 4}\n"
                         "perception: {mode: oracle}\nfailure: {max_speed_mps: 4.0}\n"
                         "batch:\n  pilot_speed: {min: 2, max: 8}\n";
  return path;
}

TEST(BatchRunner, FailedRunsAreRecordedCountedAndTheBatchGoesOn) {
  const testing::ScratchDir scratch("batch_test_failures");
  const std::string dir = scratch.Path("failures");
  BatchOptions o = Options(dir, 10, 2);
  o.mission_path = FailingMission(scratch);
  const BatchResult r = RunBatch(o);
  ASSERT_EQ(r.runs.size(), 10u);  // every run was flown and recorded
  const std::map<long, nlohmann::json> lines = Lines(dir);
  ASSERT_EQ(lines.size(), 10u);
  long failed = 0;
  for (const auto& [index, line] : lines) {
    if (line["failure"].is_null()) {
      EXPECT_TRUE(line["completed"].get<bool>()) << index;
      EXPECT_LE(line["max_speed_mps"].get<double>(), 4.0) << index;
      continue;
    }
    ++failed;
    EXPECT_FALSE(line["completed"].get<bool>()) << index;
    EXPECT_EQ(line["failure"]["kind"], "bound_violated") << index;
    EXPECT_GT(line["max_speed_mps"].get<double>(), 4.0) << index;
    EXPECT_LT(line["failure"]["time_s"].get<double>(), line["duration_s"].get<double>() + 1e-9);
  }
  EXPECT_GT(failed, 0);
  EXPECT_LT(failed, 10);
  EXPECT_EQ(static_cast<long>(r.failed.size()), failed);

  const nlohmann::json s = nlohmann::json::parse(r.summary_json);
  const nlohmann::json& all = s["all"];
  EXPECT_EQ(all["failures"].get<long>(), failed);
  EXPECT_EQ(all["runs_completed"].get<long>(), 10 - failed);
  EXPECT_EQ(all["collisions"].get<long>(), 0);
  EXPECT_EQ(all["goal_status"]["failed"].get<long>(), failed);
  EXPECT_EQ(all["goal_status"]["reached"].get<long>() + all["goal_status"]["timeout"].get<long>() +
                all["goal_status"]["stuck"].get<long>(), 10 - failed);
  for (const auto& [index, line] : lines) {
    EXPECT_EQ(line["goal_status"] == "failed", !line["failure"].is_null()) << index;
  }
  const double n = 10, k = static_cast<double>(failed), z = 1.959963984540054;
  const double centre = (k + z * z / 2) / (n + z * z);
  const double half = z * std::sqrt(k * (n - k) / n + z * z / 4) / (n + z * z);
  EXPECT_DOUBLE_EQ(all["failure_rate"]["estimate"].get<double>(), k / n);
  EXPECT_NEAR(all["failure_rate"]["ci95_lower"].get<double>(), centre - half, 1e-12);
  EXPECT_NEAR(all["failure_rate"]["ci95_upper"].get<double>(), centre + half, 1e-12);
  // The metrics describe the completed runs only.
  EXPECT_EQ(all["intent_rms_mps"]["samples"].get<long>(), 10 - failed);
  EXPECT_EQ(s["by_perception_mode"]["oracle"]["failures"].get<long>(), failed);
  // Oracle planes are not scored: no sample, null statistics (not 0).
  EXPECT_EQ(all["perception"]["samples"].get<long>(), 0);
  EXPECT_TRUE(all["perception"]["angle_p95_deg"]["p95"].is_null());
  EXPECT_EQ(all["perception"]["angle_p95_deg"]["samples"].get<long>(), 0);
  ASSERT_EQ(s["failed_runs"].size(), static_cast<std::size_t>(failed));
  for (const nlohmann::json& f : s["failed_runs"]) {
    const long index = f["index"].get<long>();
    EXPECT_EQ(f["failure"], lines.at(index)["failure"]);
    EXPECT_EQ(f["replay"], "hoverguard run " + o.mission_path +
                               " --law hua --batch-seed 42 --run-index " + std::to_string(index));
  }

  // Resumed after a kill, and merged from shards: the same failures.
  {
    std::vector<std::string> kept;
    std::ifstream in(dir + "/runs.jsonl");
    for (std::string line; std::getline(in, line);) kept.push_back(line);
    std::ofstream out(dir + "/runs.jsonl", std::ios::trunc);
    for (int i = 0; i < 4; ++i) out << kept[i] << "\n";
  }
  BatchOptions resume = o;
  resume.resume = true;
  const BatchResult resumed = RunBatch(resume);
  EXPECT_EQ(resumed.resumed, 4);
  EXPECT_EQ(resumed.failed, r.failed);
  nlohmann::json again = nlohmann::json::parse(resumed.summary_json), first = s;
  again.erase("timing");
  first.erase("timing");
  EXPECT_EQ(again, first);
  std::vector<std::string> shards;
  for (int k = 1; k <= 2; ++k) {
    BatchOptions shard = o;
    shard.out_dir = scratch.Path("failures_shard" + std::to_string(k));
    shard.shard_index = k;
    shard.shard_count = 2;
    RunBatch(shard);
    shards.push_back(shard.out_dir);
  }
  const MergeResult merged = MergeShards(shards, scratch.Path("failures_merged"));
  EXPECT_EQ(merged.failures, failed);
  nlohmann::json m = nlohmann::json::parse(merged.summary_json);
  m.erase("timing");
  EXPECT_EQ(m, first);
}

TEST(BatchRunner, AThrowingRunIsAnExceptionFailureAndTheBatchGoesOn) {
  const testing::ScratchDir scratch("batch_test_exception");
  // Runs 3 and 6 throw (as a world that cannot be set up or a flight that throws would); the
  // others fly for real. Each thrown run is a line with failure kind "exception", its message,
  // no clearance and its drawn values; the summary counts them as failures, not collisions.
  const std::string dir = scratch.Path("exception");
  BatchOptions o = Options(dir, 8, 2);
  o.fly = [](const MissionConfig& mission, const WorldModel& world) {
    if (mission.seed == BatchRunSeed(42, 3) || mission.seed == BatchRunSeed(42, 6)) {
      throw std::runtime_error("injected for the test");
    }
    return RunMission(mission, world);
  };
  const BatchResult r = RunBatch(o);
  ASSERT_EQ(r.runs.size(), 8u);
  const std::map<long, nlohmann::json> lines = Lines(dir);
  ASSERT_EQ(lines.size(), 8u);
  for (const auto& [index, line] : lines) {
    if (index != 3 && index != 6) {
      EXPECT_TRUE(line["failure"].is_null()) << index;
      EXPECT_TRUE(line["completed"].get<bool>()) << index;
      continue;
    }
    EXPECT_FALSE(line["completed"].get<bool>()) << index;
    EXPECT_FALSE(line["collided"].get<bool>()) << index;
    EXPECT_EQ(line["failure"]["kind"], "exception") << index;
    EXPECT_EQ(line["failure"]["message"], "setup: injected for the test") << index;
    EXPECT_TRUE(line["min_clearance_m"].is_null()) << index;
    EXPECT_FALSE(line["drawn"].is_null()) << index;  // the draws succeeded; the flight threw
  }
  ASSERT_EQ(r.failed.size(), 2u);
  EXPECT_EQ(r.failed[0].index, 3);
  EXPECT_EQ(r.failed[1].index, 6);
  const nlohmann::json s = nlohmann::json::parse(r.summary_json);
  EXPECT_EQ(s["all"]["failures"].get<long>(), 2);
  EXPECT_EQ(s["all"]["runs_completed"].get<long>(), 6);
  EXPECT_EQ(s["all"]["collisions"].get<long>(), 0);
  EXPECT_DOUBLE_EQ(s["all"]["failure_rate"]["estimate"].get<double>(), 0.25);
}

}  // namespace
}  // namespace hoverguard
