// The sweep (src/batch/sweep_runner.h) with an injected flight whose outcome is a known function
// of the run's mission: the cells' pairing (run i of every cell flies the same draws), the
// journal keyed by (cell, index, law), resume after a torn journal and --jobs giving byte-identical
// envelopes, shards merging into the single sweep, and the attribution of collisions to
// perception or control by the oracle re-flight.
#include <atomic>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "src/batch/runs_journal.h"
#include "src/batch/sweep_runner.h"
#include "tests/scratch_dir.h"

namespace hoverguard {
namespace {
namespace fs = std::filesystem;

const std::string kRoot = HOVERGUARD_SOURCE_DIR;

std::string Read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Lidar perception, two laws, starts across a 4 m line; the grid: 2 densities x 3 speeds.
// Written into `dir`.
std::string SweepMission(const fs::path& dir) {
  const std::string path = (dir / "sweep.yaml").string();
  std::ofstream(path) << "name: sweep_test\nworld: " << kRoot << "/worlds/forest.yaml\nduration: 8\n"
                      << "goal: {position: [60, 0, -2], radius: 2}\n"
                      << "pilot: {kind: careless, speed: 3}\nperception: {mode: lidar}\n"
                      << "batch:\n"
                      << "  start_position: {min: [0, -2, -2], max: [0, 2, -2]}\n"
                      << "  lidar_range_sigma: {min: 0.01, max: 0.03}\n"
                      << "  laws: [hua, none]\n"
                      << "sweep:\n"
                      << "  density: [0.01, 0.02]\n"
                      << "  speed: \"2:6:2\"\n";
  return path;
}

// The fake flight's outcome: at 6 m/s every run collides whatever the perception (the control
// failed); below, a run collides only with lidar perception and a start east of the line's middle
// (the perception failed: the oracle re-flight does not collide). Law none also collides at 4 m/s.
bool FakeCollides(const MissionConfig& m) {
  if (m.pilot.speed >= 6.0) return true;
  if (m.avoidance.law == "none" && m.pilot.speed >= 4.0) return true;
  return m.perception.mode == PerceptionMode::kLidar && m.start.p_I.y() > 0.0;
}

FlyFunction Fake(std::atomic<long>* calls) {
  return [calls](const MissionConfig& m, const WorldModel&) {
    ++*calls;
    MissionResult r;
    r.mission = m.name;
    r.seed = m.seed;
    r.perception = PerceptionModeName(m.perception.mode);
    r.law = m.avoidance.law;
    r.duration = m.duration;
    r.goal_enabled = true;
    r.collided = FakeCollides(m);
    r.min_clearance_m = r.collided ? -0.01 : 0.3 + 0.1 * m.pilot.speed + 0.01 * m.start.p_I.y();
    r.goal_reached = !r.collided;
    r.time_to_goal_s = r.goal_reached ? 60.0 / m.pilot.speed : -1.0;
    r.intervention_fraction = 0.05 * m.pilot.speed;
    return r;
  };
}

// The mission is written beside `out` (in the test's scratch folder).
SweepOptions Options(const std::string& out, std::atomic<long>* calls, int jobs = 2) {
  SweepOptions o;
  o.mission_path = SweepMission(fs::path(out).parent_path());
  o.runs = 8;
  o.jobs = jobs;
  o.seed = 5;
  o.out_dir = out;
  o.bootstrap = 50;
  o.fly = Fake(calls);
  return o;
}

std::map<RunKey, nlohmann::json> Lines(const std::string& dir) {
  std::map<RunKey, nlohmann::json> out;
  for (const auto& [key, line] : ReadJournal(dir + "/runs.jsonl").lines) out[key] = nlohmann::json::parse(line);
  return out;
}

TEST(SweepRunner, RunIOfEveryCellFliesTheSameDrawsButTheSweptValues) {
  const testing::ScratchDir scratch("sweep_test_pairing");
  std::atomic<long> calls{0};
  const std::string dir = scratch.Path("pairing");
  const SweepResult r = RunSweep(Options(dir, &calls));
  EXPECT_EQ(r.runs, 6 * 8 * 2);
  const auto lines = Lines(dir);
  ASSERT_EQ(lines.size(), 96u);
  for (long i = 0; i < 8; ++i) {
    const nlohmann::json& a = lines.at({i, "hua", 0});  // density 0.01, speed 2
    const nlohmann::json& b = lines.at({i, "hua", 4});  // density 0.02, speed 4
    const nlohmann::json& c = lines.at({i, "none", 4});
    EXPECT_EQ(a["swept"], (nlohmann::json{{"density", 0.01}, {"speed", 2.0}}));
    EXPECT_EQ(b["swept"], (nlohmann::json{{"density", 0.02}, {"speed", 4.0}}));
    EXPECT_EQ(a["cell"], 0);
    EXPECT_EQ(b["cell"], 4);
    EXPECT_EQ(a["drawn"]["pilot_speed_mps"], 2.0);
    EXPECT_EQ(b["drawn"]["pilot_speed_mps"], 4.0);
    nlohmann::json da = a["drawn"], db = b["drawn"], dc = c["drawn"];
    for (nlohmann::json* d : {&da, &db, &dc}) d->erase("pilot_speed_mps");
    dc.erase("law");
    db.erase("law");
    da.erase("law");
    EXPECT_EQ(da, db) << "run " << i;  // seed, start, goal, noise, world seed: the same
    EXPECT_EQ(db, dc) << "run " << i;  // and the same for both laws
    EXPECT_EQ(a["seed"], b["seed"]);
  }
  // A run of a swept field's batch range: lidar noise still drawn per index, the same in each cell.
  EXPECT_NE(lines.at({0, "hua", 0})["drawn"]["lidar_range_sigma_m"],
            lines.at({1, "hua", 0})["drawn"]["lidar_range_sigma_m"]);
}

TEST(SweepRunner, CollisionsAreAttributedToPerceptionOrControlByTheOracleReflight) {
  const testing::ScratchDir scratch("sweep_test_attribution");
  std::atomic<long> calls{0};
  const std::string dir = scratch.Path("attribution");
  RunSweep(Options(dir, &calls));
  long collided = 0, perception = 0, control = 0;
  for (const auto& [key, j] : Lines(dir)) {
    const double speed = j["swept"]["speed"].get<double>();
    const bool law_none_fast = key.law == "none" && speed >= 4.0;
    if (!j["collided"].get<bool>()) {
      EXPECT_TRUE(j["attribution"].is_null());
      continue;
    }
    ++collided;
    const std::string failed = j["attribution"]["failed"].get<std::string>();
    EXPECT_EQ(failed, speed >= 6.0 || law_none_fast ? "control" : "perception")
        << "cell " << key.cell << " run " << key.index << " " << key.law;
    EXPECT_EQ(j["attribution"]["oracle_collided"].get<bool>(), failed == "control");
    perception += failed == "perception";
    control += failed == "control";
  }
  EXPECT_GT(perception, 0);
  EXPECT_GT(control, 0);
  EXPECT_EQ(calls.load(), 96 + collided);  // one re-flight per collided lidar run
  // The envelope counts them per cell.
  const nlohmann::json env = nlohmann::json::parse(Read(dir + "/envelope.json"));
  long counted_p = 0, counted_c = 0;
  for (const nlohmann::json& row : env["cells"]) {
    counted_p += row["collisions_attributed"]["perception_failed"].get<long>();
    counted_c += row["collisions_attributed"]["control_failed"].get<long>();
    EXPECT_EQ(row["runs"], 8);
  }
  EXPECT_EQ(counted_p, perception);
  EXPECT_EQ(counted_c, control);
  EXPECT_TRUE(fs::exists(dir + "/envelope.png"));
}

TEST(SweepRunner, EnvelopeIsTheSameWhateverTheJobs) {
  const testing::ScratchDir scratch("sweep_test_jobs");
  std::atomic<long> calls{0};
  const std::string one = scratch.Path("jobs1"), two = scratch.Path("jobs2");
  RunSweep(Options(one, &calls, 1));
  RunSweep(Options(two, &calls, 2));
  EXPECT_EQ(Read(one + "/envelope.csv"), Read(two + "/envelope.csv"));
  EXPECT_EQ(Read(one + "/envelope.json"), Read(two + "/envelope.json"));
  const auto a = Lines(one), b = Lines(two);
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [key, line] : a) EXPECT_EQ(line.dump(), b.at(key).dump());
}

TEST(SweepRunner, ResumeAfterATornJournalGivesTheSameEnvelope) {
  const testing::ScratchDir scratch("sweep_test_resume");
  std::atomic<long> calls{0};
  const std::string full = scratch.Path("full"), cut = scratch.Path("cut");
  RunSweep(Options(full, &calls));
  // The interrupted sweep: its manifest, its first 30 lines and half of the 31st.
  fs::create_directories(cut);
  fs::copy_file(full + "/sweep.json", cut + "/sweep.json");
  std::istringstream in(Read(full + "/runs.jsonl"));
  std::string line, kept;
  for (int k = 0; k < 30 && std::getline(in, line); ++k) kept += line + "\n";
  std::getline(in, line);
  kept += line.substr(0, line.size() / 2);
  std::ofstream(cut + "/runs.jsonl") << kept;
  SweepOptions o = Options(cut, &calls, 2);
  o.resume = true;
  calls = 0;
  const SweepResult r = RunSweep(o);
  EXPECT_EQ(r.resumed, 30);
  EXPECT_EQ(r.torn_lines, 1);
  EXPECT_EQ(r.runs_flown, 96 - 30);
  EXPECT_EQ(Read(full + "/envelope.csv"), Read(cut + "/envelope.csv"));
  EXPECT_EQ(Read(full + "/envelope.json"), Read(cut + "/envelope.json"));
  // Resuming a finished sweep flies nothing; another sweep's directory is refused.
  calls = 0;
  EXPECT_EQ(RunSweep(o).runs_flown, 0);
  EXPECT_EQ(calls.load(), 0);
  o.seed = 6;
  EXPECT_THROW(RunSweep(o), std::runtime_error);
  o.resume = false;
  o.seed = 5;
  EXPECT_THROW(RunSweep(o), std::runtime_error);  // not empty without --resume
}

TEST(SweepRunner, ShardsMergeIntoTheSingleSweep) {
  const testing::ScratchDir scratch("sweep_test_shards");
  std::atomic<long> calls{0};
  const std::string whole = scratch.Path("whole"), s1 = scratch.Path("s1"), s2 = scratch.Path("s2"),
                    merged = scratch.Path("merged");
  RunSweep(Options(whole, &calls));
  SweepOptions a = Options(s1, &calls), b = Options(s2, &calls);
  a.shard_index = 1;
  b.shard_index = 2;
  a.shard_count = b.shard_count = 2;
  EXPECT_EQ(RunSweep(a).runs, 48);
  EXPECT_THROW(MergeSweepShards({s1}, merged, 50), std::runtime_error);  // shard 2 missing
  RunSweep(b);
  MergeSweepShards({s2, s1}, merged, 50);
  EXPECT_EQ(Read(whole + "/envelope.csv"), Read(merged + "/envelope.csv"));
  EXPECT_EQ(Read(whole + "/envelope.json"), Read(merged + "/envelope.json"));
}

// A sweep of one cell is the batch: the same lines but for the sweep's own fields.
TEST(SweepRunner, AOneCellSweepFliesTheBatchsRuns) {
  const testing::ScratchDir scratch("sweep_test_one_cell");
  std::atomic<long> calls{0};
  const std::string mission = scratch.Path("plain.yaml");
  std::string text = Read(SweepMission(scratch.path()));
  std::ofstream(mission) << text.substr(0, text.find("sweep:"));
  const std::string sweep_dir = scratch.Path("one_cell"), batch_dir = scratch.Path("one_cell_batch");
  SweepOptions s = Options(sweep_dir, &calls);
  s.mission_path = mission;
  s.vary = {"law=hua,none"};
  s.attribute = false;
  RunSweep(s);
  BatchOptions b;
  b.mission_path = mission;
  b.runs = s.runs;
  b.seed = s.seed;
  b.jobs = 2;
  b.out_dir = batch_dir;
  b.fly = Fake(&calls);
  RunBatch(b);
  const auto swept = Lines(sweep_dir), batch = Lines(batch_dir);
  ASSERT_EQ(swept.size(), batch.size());
  for (auto [key, line] : swept) {
    EXPECT_EQ(line["cell"], 0);
    for (const char* k : {"cell", "swept", "attribution", "timing"}) line.erase(k);
    nlohmann::json expected = batch.at({key.index, key.law});
    expected.erase("timing");
    EXPECT_EQ(line, expected);
  }
}

TEST(SweepRunner, TheJournalKeysLinesByCell) {
  const testing::ScratchDir scratch("sweep_test_journal");
  const std::string dir = scratch.Path("journal");
  fs::create_directories(dir);
  {
    RunsJournal journal(dir + "/runs.jsonl", false);
    journal.Append(R"({"index": 3, "law": "hua", "cell": 0})");
    journal.Append(R"({"index": 3, "law": "hua", "cell": 1})");
    journal.Append(R"({"index": 3, "law": "hua"})");
    EXPECT_THROW(journal.Append(R"({"index": 3, "law": "hua", "cell": -1})"), std::invalid_argument);
    EXPECT_THROW(journal.Append(R"({"index": 3, "law": "hua", "cell": "a"})"), std::invalid_argument);
  }
  const JournalLoad load = ReadJournal(dir + "/runs.jsonl");
  EXPECT_EQ(load.lines.size(), 3u);
  EXPECT_EQ(load.duplicates, 0);
  EXPECT_TRUE(load.lines.count({3, "hua", 1}));
  EXPECT_TRUE(load.lines.count({3, "hua", -1}));  // a batch's line
}

}  // namespace
}  // namespace hoverguard
