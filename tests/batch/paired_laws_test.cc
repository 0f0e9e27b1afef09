// The paired comparison of avoidance laws in a batch (batch.laws): every run index flown with every
// law on the same draws; the journal, resume, merge, summary (by_law, McNemar) and JUnit names
// carry the law. Most tests inject a fake flight (BatchOptions::fly) whose outcome is a known
// function of (index, law); one flies the real oracle wall with two laws.

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "src/batch/batch_manifest.h"
#include "src/batch/batch_merge.h"
#include "src/batch/batch_report.h"
#include "src/batch/batch_runner.h"
#include "src/batch/batch_statistics.h"
#include "src/batch/batch_summary.h"
#include "src/mission/mission_loader.h"
#include "src/mission/mission_variation.h"
#include "tests/scratch_dir.h"

namespace hoverguard {
namespace {
namespace fs = std::filesystem;

const std::string kRoot = HOVERGUARD_SOURCE_DIR;
const std::vector<std::string> kLaws = {"hua", "px4_cp", "cbf"};

// A mission varying everything a batch can vary, flown with three laws, written into `dir`.
std::string PairedMission(const fs::path& dir, const std::string& laws = "[hua, px4_cp, cbf]") {
  const std::string path = (dir / "paired.yaml").string();
  std::ofstream(path) << "name: paired\nworld: " << kRoot << "/worlds/wall.yaml\nduration: 8\n"
                      << "start: {position: [-12, 0, -2], yaw: 0}\n"
                      << "goal: {position: [10, 0, -2], radius: 1}\n"
                      << "pilot: {kind: careless, speed: 3}\nperception: {mode: oracle}\n"
                      << "batch:\n"
                      << "  start_position: {min: [-12, -3, -2], max: [-12, 3, -2]}\n"
                      << "  start_yaw: {min: -30, max: 30}\n"
                      << "  pilot_speed: {min: 2, max: 8}\n"
                      << "  wind: {min: [-1, -1, 0], max: [1, 1, 0]}\n"
                      << "  lidar_range_sigma: {min: 0.01, max: 0.05}\n"
                      << "  lidar_dropout: {min: 0, max: 0.1}\n"
                      << "  perception: [oracle, lidar]\n"
                      << "  laws: " << laws << "\n";
  return path;
}

// The outcome the fake flight gives run (index, law): a pattern per law, so the paired counts
// are known. hua collides at multiples of 5, px4_cp at multiples of 3, cbf at multiples of 5 and
// at 7; cbf is stuck on odd indices; px4_cp's velocity is (0.5 t^2, 0, 0) (jerk 1 m/s^3).
bool Collides(long index, const std::string& law) {
  if (law == "px4_cp") return index % 3 == 0;
  if (law == "cbf") return index % 5 == 0 || index == 7;
  return index % 5 == 0;
}

// A flight that records what it was given and returns Collides()'s outcome, with 50 Hz telemetry.
class FakeFlights {
 public:
  FlyFunction Fly() {
    return [this](const MissionConfig& m, const WorldModel& world) {
      const long index = IndexOfSeed(m.seed);
      {
        std::lock_guard<std::mutex> lock(mutex_);
        ++calls_[{index, m.avoidance.law}];
        missions_.emplace(RunKey{index, m.avoidance.law}, m);
        worlds_.insert(&world);
      }
      MissionResult r;
      r.mission = m.name;
      r.seed = m.seed;
      r.perception = PerceptionModeName(m.perception.mode);
      r.duration = m.duration;
      r.goal_enabled = true;
      r.collided = Collides(index, m.avoidance.law);
      r.collision.time = 2.0;
      r.min_clearance_m = r.collided ? -0.01 : 0.5 + 0.1 * index;
      r.goal_reached = !r.collided;
      r.time_to_goal_s = r.goal_reached ? 5.0 + index : -1.0;
      r.intent_rms_mps = 0.1 * index;
      const bool stuck = m.avoidance.law == "cbf" && index % 2 == 1;
      for (int k = 0; k <= 400; ++k) {
        TelemetrySample s;
        s.t = 0.02 * k;
        s.p_I = m.start.p_I + (stuck ? 0.0 : 2.0 * s.t) * Eigen::Vector3d::UnitX();
        s.stick_I = (m.goal.p_I - m.start.p_I).normalized() * 3.0;
        if (m.avoidance.law == "px4_cp") s.v_I = Eigen::Vector3d(0.5 * s.t * s.t, 0, 0);
        r.telemetry.push_back(s);
      }
      return r;
    };
  }
  void Learn(std::uint64_t batch_seed, long runs) {
    for (long i = 0; i < runs; ++i) index_of_seed_[BatchRunSeed(batch_seed, i)] = i;
  }
  std::map<RunKey, int> calls() const { return calls_; }
  const std::map<RunKey, MissionConfig>& missions() const { return missions_; }
  std::size_t worlds() const { return worlds_.size(); }
  void Clear() {
    calls_.clear();
    missions_.clear();
  }

 private:
  long IndexOfSeed(std::uint64_t seed) const { return index_of_seed_.at(seed); }
  std::map<std::uint64_t, long> index_of_seed_;
  std::mutex mutex_;
  std::map<RunKey, int> calls_;
  std::map<RunKey, MissionConfig> missions_;
  std::set<const WorldModel*> worlds_;
};

// The mission is written beside `out` (in the test's scratch folder).
BatchOptions Options(const std::string& out, FakeFlights& fake, long runs = 20, int jobs = 2) {
  BatchOptions o;
  o.mission_path = PairedMission(fs::path(out).parent_path());
  o.runs = runs;
  o.jobs = jobs;
  o.seed = 11;
  o.out_dir = out;
  fake.Learn(o.seed, runs);
  o.fly = fake.Fly();
  return o;
}

std::map<RunKey, nlohmann::json> Lines(const std::string& dir) {
  std::map<RunKey, nlohmann::json> lines;
  std::ifstream in(dir + "/runs.jsonl");
  for (std::string line; std::getline(in, line);) {
    nlohmann::json j = nlohmann::json::parse(line);
    j.erase("timing");
    lines[{j["index"].get<long>(), j["law"].get<std::string>()}] = j;
  }
  return lines;
}

nlohmann::json Summary(const std::string& dir) {
  std::ifstream in(dir + "/summary.json");
  nlohmann::json s = nlohmann::json::parse(in);
  s.erase("timing");
  return s;
}

TEST(PairedLaws, TheMissionFileListsTheLawsAndBadListsAreRefusedNamingTheItem) {
  const testing::ScratchDir scratch("paired_test_laws");
  const MissionConfig m = LoadMission(PairedMission(scratch.path()));
  EXPECT_EQ(m.batch.laws, kLaws);
  EXPECT_EQ(BatchLaws(m), kLaws);
  MissionConfig alone = m;
  alone.batch.laws.clear();
  alone.avoidance.law = "none";
  EXPECT_EQ(BatchLaws(alone), std::vector<std::string>{"none"});
  for (const auto& [laws, part] : {std::pair{std::string("[hua, px4_cp, hua]"),
                                             std::string("batch.laws[2] = \"hua\": listed twice")},
                                   std::pair{std::string("[hua, PX4]"), std::string("batch.laws[1] = \"PX4\"")},
                                   std::pair{std::string("[]"), std::string("batch.laws")},
                                   std::pair{std::string("hua"), std::string("batch.laws")}}) {
    try {
      LoadMission(PairedMission(scratch.path(), laws));
      FAIL() << "accepted batch.laws: " << laws;
    } catch (const MissionLoadError& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  }
}

// Pairing: run i of every law is the same mission but for avoidance.law — the same seed (lidar
// noise, random pilot), world, start, yaw, goal, stick, wind, noise and perception mode — and
// the runs of different indices differ.
TEST(PairedLaws, EveryIndexIsFlownOnceWithEveryLawOnIdenticalDraws) {
  const testing::ScratchDir scratch("paired_test_pairing");
  FakeFlights fake;
  const std::string dir = scratch.Path("pairing");
  const BatchResult r = RunBatch(Options(dir, fake));
  EXPECT_EQ(r.laws, kLaws);
  ASSERT_EQ(r.runs.size(), 60u);
  const std::map<RunKey, int> calls = fake.calls();
  ASSERT_EQ(calls.size(), 60u);
  for (const auto& [key, n] : calls) EXPECT_EQ(n, 1) << key.index << " " << key.law;
  EXPECT_EQ(fake.worlds(), 1u);  // one shared world
  const auto& missions = fake.missions();
  const MissionConfig base = LoadMission(PairedMission(scratch.path()));
  for (long i = 0; i < 20; ++i) {
    const MissionConfig& a = missions.at({i, "hua"});
    // Exactly MissionForRun's draws for index i.
    const MissionConfig expected = MissionForRun(base, 11, i);
    EXPECT_EQ(a.seed, expected.seed);
    EXPECT_EQ(a.start.p_I, expected.start.p_I);
    for (const std::string& law : kLaws) {
      const MissionConfig& b = missions.at({i, law});
      SCOPED_TRACE(std::to_string(i) + " " + law);
      EXPECT_EQ(b.avoidance.law, law);
      EXPECT_EQ(b.seed, a.seed);
      EXPECT_EQ(b.world_seed, a.world_seed);
      EXPECT_EQ(b.start.p_I, a.start.p_I);
      EXPECT_EQ(b.start.yaw_deg, a.start.yaw_deg);
      EXPECT_EQ(b.goal.p_I, a.goal.p_I);
      EXPECT_EQ(b.pilot.speed, a.pilot.speed);
      EXPECT_EQ(b.pilot.goal_I, a.pilot.goal_I);
      EXPECT_EQ(b.stack.wind_I, a.stack.wind_I);
      EXPECT_EQ(b.perception.lidar.noise.range_sigma, a.perception.lidar.noise.range_sigma);
      EXPECT_EQ(b.perception.lidar.noise.dropout_probability,
                a.perception.lidar.noise.dropout_probability);
      EXPECT_EQ(b.perception.mode, a.perception.mode);
      EXPECT_EQ(b.duration, a.duration);
    }
    if (i > 0) {
      const MissionConfig& previous = missions.at({i - 1, "hua"});
      EXPECT_NE(a.seed, previous.seed);
      EXPECT_NE(a.pilot.speed, previous.pilot.speed);
      EXPECT_NE(a.start.p_I, previous.start.p_I);
      EXPECT_NE(a.perception.mode, previous.perception.mode);  // oracle, lidar, oracle, ...
    }
  }
  // The journal: one line per (index, law), with the values drawn for it.
  const std::map<RunKey, nlohmann::json> lines = Lines(dir);
  ASSERT_EQ(lines.size(), 60u);
  for (const auto& [key, line] : lines) {
    const MissionConfig& m = missions.at(key);
    const nlohmann::json& d = line["drawn"];
    SCOPED_TRACE(std::to_string(key.index) + " " + key.law);
    EXPECT_EQ(line["law"], key.law);
    EXPECT_EQ(d["law"], key.law);
    EXPECT_EQ(d["seed"].get<std::uint64_t>(), m.seed);
    EXPECT_EQ(d["pilot_speed_mps"].get<double>(), m.pilot.speed);
    EXPECT_EQ(d["start_yaw_deg"].get<double>(), m.start.yaw_deg);
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(d["start_position_m"][k].get<double>(), m.start.p_I[k]);
      EXPECT_EQ(d["goal_position_m"][k].get<double>(), m.goal.p_I[k]);
      EXPECT_EQ(d["wind_mps"][k].get<double>(), m.stack.wind_I[k]);
    }
    EXPECT_EQ(d["lidar_range_sigma_m"].get<double>(), m.perception.lidar.noise.range_sigma);
    EXPECT_EQ(d["lidar_dropout_probability"].get<double>(),
              m.perception.lidar.noise.dropout_probability);
    EXPECT_EQ(d["perception_mode"], PerceptionModeName(m.perception.mode));
    EXPECT_TRUE(d["world_seed"].is_null());
    // The drawn values of index i are the same under every law.
    nlohmann::json same = d, reference = lines.at({key.index, "hua"})["drawn"];
    same.erase("law");
    reference.erase("law");
    EXPECT_EQ(same, reference);
    // The telemetry measures (the fake's pattern): cbf stuck on odd indices, at t = 5 s.
    const bool stuck = key.law == "cbf" && key.index % 2 == 1;
    EXPECT_EQ(line["stuck"].get<bool>(), stuck);
    if (stuck) {
      EXPECT_NEAR(line["stuck_time_s"].get<double>(), 5.0, 1e-9);
    }
    EXPECT_NEAR(line["rms_jerk_mps3"].get<double>(), key.law == "px4_cp" ? 1.0 : 0.0, 1e-6);
  }
  // The runs, index by index, in the listed order of the laws.
  for (std::size_t k = 0; k < r.runs.size(); ++k) {
    EXPECT_EQ(r.runs[k].index, static_cast<long>(k / 3));
    EXPECT_EQ(r.runs[k].law, kLaws[k % 3]);
  }
}

// The by_law table against counts and statistics computed here from the fake's pattern: Wilson
// intervals in closed form, McNemar's p by brute-force binomial sums.
TEST(PairedLaws, TheByLawTableHoldsEachLawsRatesAndThePairedExactTest) {
  const testing::ScratchDir scratch("paired_test_by_law");
  FakeFlights fake;
  const std::string dir = scratch.Path("by_law");
  const BatchResult r = RunBatch(Options(dir, fake));
  const nlohmann::json s = nlohmann::json::parse(r.summary_json);
  EXPECT_EQ(s["laws"], nlohmann::json(kLaws));
  EXPECT_EQ(s["runs_expected"].get<long>(), 60);
  EXPECT_TRUE(s["complete"].get<bool>());
  EXPECT_EQ(s["all"]["runs"].get<long>(), 60);
  const double z = 1.959963984540054;
  for (const std::string& law : kLaws) {
    SCOPED_TRACE(law);
    const nlohmann::json& g = s["by_law"][law];
    long k = 0, stuck = 0, only_reference = 0, only_this = 0, both = 0;
    std::vector<double> clearance, time_to_goal;
    for (long i = 0; i < 20; ++i) {
      const bool a = Collides(i, "hua"), b = Collides(i, law);
      k += b;
      stuck += law == "cbf" && i % 2 == 1;
      only_reference += a && !b;
      only_this += !a && b;
      both += a && b;
      clearance.push_back(b ? -0.01 : 0.5 + 0.1 * i);
      if (!b) time_to_goal.push_back(5.0 + i);
    }
    EXPECT_EQ(g["runs"].get<long>(), 20);
    EXPECT_EQ(g["collisions"].get<long>(), k);
    const double n = 20, centre = (k + z * z / 2) / (n + z * z);
    const double half = z * std::sqrt(k * (n - k) / n + z * z / 4) / (n + z * z);
    EXPECT_DOUBLE_EQ(g["collision_rate"]["estimate"].get<double>(), k / n);
    EXPECT_NEAR(g["collision_rate"]["ci95_lower"].get<double>(), centre - half, 1e-12);
    EXPECT_NEAR(g["collision_rate"]["ci95_upper"].get<double>(), centre + half, 1e-12);
    EXPECT_EQ(g["failures"].get<long>(), 0);
    EXPECT_DOUBLE_EQ(g["goal_rate"]["estimate"].get<double>(), (n - k) / n);
    EXPECT_DOUBLE_EQ(g["min_clearance_m"]["p50"].get<double>(), Percentile(clearance, 50));
    EXPECT_DOUBLE_EQ(g["min_clearance_m"]["p5"].get<double>(), Percentile(clearance, 5));
    EXPECT_DOUBLE_EQ(g["time_to_goal_s"]["p50"].get<double>(), Percentile(time_to_goal, 50));
    EXPECT_EQ(g["stuck"]["runs"].get<long>(), stuck);
    EXPECT_EQ(g["stuck"]["runs_measured"].get<long>(), 20);
    EXPECT_NEAR(g["rms_jerk_mps3"]["mean"].get<double>(), law == "px4_cp" ? 1.0 : 0.0, 1e-6);
    if (law == "hua") {
      EXPECT_TRUE(g["paired"].is_null());
      continue;
    }
    const nlohmann::json& p = g["paired"];
    EXPECT_EQ(p["reference"], "hua");
    EXPECT_EQ(p["pairs"].get<long>(), 20);
    EXPECT_EQ(p["only_reference_collided"].get<long>(), only_reference);
    EXPECT_EQ(p["only_this_collided"].get<long>(), only_this);
    EXPECT_EQ(p["both_collided"].get<long>(), both);
    EXPECT_EQ(p["neither_collided"].get<long>(), 20 - both - only_reference - only_this);
    EXPECT_DOUBLE_EQ(p["collision_rate_difference"].get<double>(), (only_this - only_reference) / n);
    // Brute force: 2 sum_{i <= min(b, c)} C(b + c, i) / 2^(b + c), capped at 1.
    const long m = only_reference + only_this, low = std::min(only_reference, only_this);
    double tail = 0, binomial = 1;
    for (long i = 0; i <= low; ++i) {
      tail += binomial;
      binomial = binomial * (m - i) / (i + 1);
    }
    EXPECT_NEAR(p["mcnemar_exact_p"].get<double>(), std::min(1.0, 2 * tail / std::pow(2.0, m)), 1e-12);
  }
  // px4_cp vs hua: 2 pairs (5, 10) only hua, 5 (3, 6, 9, 12, 18) only px4_cp: p = 58/128.
  EXPECT_EQ(s["by_law"]["px4_cp"]["paired"]["only_reference_collided"].get<long>(), 2);
  EXPECT_EQ(s["by_law"]["px4_cp"]["paired"]["only_this_collided"].get<long>(), 5);
  EXPECT_NEAR(s["by_law"]["px4_cp"]["paired"]["mcnemar_exact_p"].get<double>(), 58.0 / 128, 1e-14);
  // Collided runs name their law and a replay with --law.
  long listed = 0;
  for (const nlohmann::json& c : s["collided_runs"]) {
    const long i = c["index"].get<long>();
    const std::string law = c["law"];
    EXPECT_TRUE(Collides(i, law)) << i << " " << law;
    EXPECT_NE(c["replay"].get<std::string>().find("--law " + law + " --batch-seed 11 --run-index " +
                                                  std::to_string(i)),
              std::string::npos);
    ++listed;
  }
  EXPECT_EQ(listed, static_cast<long>(r.collided.size()));
  // The printed table has a row per law, the discordant pairs and the p-value.
  const std::string table = ByLawTable(r.summary_json);
  EXPECT_NE(table.find("px4_cp"), std::string::npos) << table;
  EXPECT_NE(table.find("2 / 5, p = 0.4531"), std::string::npos) << table;
  EXPECT_NE(table.find("(reference)"), std::string::npos) << table;
}

TEST(PairedLaws, JUnitCasesAndReportLinesNameTheLaw) {
  const testing::ScratchDir scratch("paired_test_junit");
  FakeFlights fake;
  const BatchOptions o = Options(scratch.Path("junit"), fake, 6);
  const BatchResult r = RunBatch(o);
  const std::vector<JUnitCase> cases = BatchJUnitCases(o, r);
  ASSERT_EQ(cases.size(), 18u);
  EXPECT_EQ(cases[0].name, "run 0 [hua]");
  EXPECT_EQ(cases[4].name, "run 1 [px4_cp]");
  EXPECT_EQ(cases[17].name, "run 5 [cbf]");
  EXPECT_FALSE(cases[0].failure.empty());  // index 0 collides with every law
  EXPECT_NE(cases[0].failure_detail.find("--law hua --batch-seed 11 --run-index 0 --out " +
                                         o.out_dir + "/replay_0_hua"),
            std::string::npos) << cases[0].failure_detail;
  EXPECT_TRUE(cases[1 * 3 + 0].failure.empty());  // run 1 [hua] did not collide
  const std::string lines = CollidedAndFailedLines(o, r);
  EXPECT_NE(lines.find("collided: run 3 [px4_cp]; replay: "), std::string::npos) << lines;
  EXPECT_EQ(lines.find("run 3 [hua]"), std::string::npos) << lines;
}

// Resume after a kill that lost some laws' runs of an index but not others (and tore a line):
// exactly the missing (index, law) runs are flown again, and the batch equals the uncut one.
TEST(PairedLaws, ResumeRedoesExactlyTheMissingLawsOfEachIndex) {
  const testing::ScratchDir scratch("paired_test_resume");
  FakeFlights fake;
  const std::string full = scratch.Path("resume_full"), cut = scratch.Path("resume_cut");
  RunBatch(Options(full, fake, 10));
  RunBatch(Options(cut, fake, 10));
  std::vector<std::string> kept, dropped_keys;
  std::set<RunKey> dropped;
  {
    std::ifstream in(cut + "/runs.jsonl");
    for (std::string line; std::getline(in, line);) {
      const nlohmann::json j = nlohmann::json::parse(line);
      const RunKey key{j["index"].get<long>(), j["law"].get<std::string>()};
      // Lose cbf of even indices, px4_cp of index 3 and 7.
      if ((key.law == "cbf" && key.index % 2 == 0) ||
          (key.law == "px4_cp" && (key.index == 3 || key.index == 7))) {
        dropped.insert(key);
      } else {
        kept.push_back(line);
      }
    }
  }
  ASSERT_EQ(dropped.size(), 7u);
  const RunKey torn{kept.empty() ? 0 : nlohmann::json::parse(kept.back())["index"].get<long>(),
                    kept.empty() ? "" : nlohmann::json::parse(kept.back())["law"].get<std::string>()};
  {
    std::ofstream out(cut + "/runs.jsonl", std::ios::trunc);
    for (std::size_t k = 0; k + 1 < kept.size(); ++k) out << kept[k] << "\n";
    out << kept.back().substr(0, kept.back().size() / 2);  // killed while writing
  }
  dropped.insert(torn);
  fs::remove(cut + "/summary.json");
  fake.Clear();
  BatchOptions o = Options(cut, fake, 10);
  o.resume = true;
  const BatchResult r = RunBatch(o);
  EXPECT_EQ(r.torn_lines, 1);
  EXPECT_EQ(r.resumed, 30 - static_cast<long>(dropped.size()));
  std::set<RunKey> flown;
  for (const auto& [key, n] : fake.calls()) {
    EXPECT_EQ(n, 1);
    flown.insert(key);
  }
  EXPECT_EQ(flown, dropped);
  EXPECT_EQ(Lines(cut), Lines(full));
  EXPECT_EQ(Summary(cut), Summary(full));
}

TEST(PairedLaws, ShardsKeepEveryLawOfAnIndexAndMergeIntoTheWholeBatch) {
  const testing::ScratchDir scratch("paired_test_shards");
  FakeFlights fake;
  const std::string whole = scratch.Path("whole");
  RunBatch(Options(whole, fake, 10));
  std::vector<std::string> shards;
  for (int k = 1; k <= 3; ++k) {
    BatchOptions o = Options(scratch.Path("shard" + std::to_string(k)), fake, 10);
    o.shard_index = k;
    o.shard_count = 3;
    const BatchResult r = RunBatch(o);
    EXPECT_EQ(r.runs.size(), (k == 1 ? 4u : 3u) * 3);
    for (const BatchRun& run : r.runs) EXPECT_EQ(run.index % 3, k - 1);
    shards.push_back(o.out_dir);
  }
  const std::string merged = scratch.Path("merged");
  const MergeResult m = MergeShards(shards, merged);
  EXPECT_EQ(m.runs, 30);
  EXPECT_EQ(Lines(merged), Lines(whole));
  EXPECT_EQ(Summary(merged), Summary(whole));
  // A shard missing one law's run of an index is refused, naming the run and the law.
  {
    std::vector<std::string> lines;
    std::ifstream in(shards[1] + "/runs.jsonl");
    for (std::string line; std::getline(in, line);) {
      if (line.find("\"law\":\"px4_cp\"") == std::string::npos ||
          line.find("\"index\":4,") == std::string::npos) {
        lines.push_back(line);
      }
    }
    in.close();
    std::ofstream out(shards[1] + "/runs.jsonl", std::ios::trunc);
    for (const std::string& line : lines) out << line << "\n";
  }
  try {
    MergeShards(shards, scratch.Path("merged_refused"));
    FAIL() << "merged a shard that lacks a law's run";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("lacks run 4 with law px4_cp"), std::string::npos) << e.what();
  }
}

// A directory of another list of laws is another batch (the mission changed, and the manifest
// says which laws differ).
TEST(PairedLaws, AnotherListOfLawsIsAnotherBatch) {
  const testing::ScratchDir scratch("paired_test_other_laws");
  FakeFlights fake;
  const std::string dir = scratch.Path("other_laws");
  RunBatch(Options(dir, fake, 3));
  BatchOptions o = Options(dir, fake, 3);
  o.mission_path = PairedMission(scratch.path(), "[hua, cbf]");
  o.resume = true;
  try {
    RunBatch(o);
    FAIL() << "resumed a batch of other laws";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("another batch"), std::string::npos) << e.what();
  }
  BatchManifest a, b;
  a.laws = {"hua", "px4_cp"};
  b.laws = {"hua", "cbf"};
  EXPECT_EQ(a.Difference(b), "laws [hua, px4_cp] vs [hua, cbf]");
}

// Batches written before laws existed: lines without "law", a batch.json without "laws". They
// are batches of the paper's law; they resume and merge as they are.
TEST(PairedLaws, JournalsWrittenBeforeLawsExistedResumeAndMergeAsBatchesOfHua) {
  const testing::ScratchDir scratch("paired_test_legacy");
  const std::string mission = kRoot + "/tests/batch/data/oracle_wall.yaml";
  BatchOptions o;
  o.mission_path = mission;
  o.runs = 4;
  o.jobs = 2;
  o.seed = 5;
  o.out_dir = scratch.Path("legacy");
  const BatchResult fresh = RunBatch(o);
  const nlohmann::json expected = nlohmann::json::parse(fresh.summary_json);
  // Make it an old directory: no "laws" in batch.json, no "law" (nor the newer fields) in lines.
  {
    std::ifstream in(o.out_dir + "/batch.json");
    nlohmann::json manifest = nlohmann::json::parse(in);
    manifest.erase("laws");
    std::ofstream(o.out_dir + "/batch.json", std::ios::trunc) << manifest.dump(2) << "\n";
  }
  std::vector<std::string> old_lines;
  {
    std::ifstream in(o.out_dir + "/runs.jsonl");
    for (std::string line; std::getline(in, line);) {
      nlohmann::json j = nlohmann::json::parse(line);
      j.erase("law");
      old_lines.push_back(j.dump());
    }
  }
  {
    std::ofstream out(o.out_dir + "/runs.jsonl", std::ios::trunc);
    for (std::size_t k = 0; k + 1 < old_lines.size(); ++k) out << old_lines[k] << "\n";
  }
  EXPECT_EQ(ReadManifest(o.out_dir + "/batch.json").laws, std::vector<std::string>{"hua"});
  o.resume = true;
  const BatchResult resumed = RunBatch(o);
  EXPECT_EQ(resumed.resumed, 3);  // the old lines count as hua's runs: only the last is redone
  ASSERT_EQ(resumed.runs.size(), 4u);
  for (const BatchRun& run : resumed.runs) EXPECT_EQ(run.law, "hua");
  nlohmann::json a = nlohmann::json::parse(resumed.summary_json), b = expected;
  a.erase("timing");
  b.erase("timing");
  EXPECT_EQ(a, b);
  EXPECT_EQ(a["by_law"]["hua"]["runs"].get<long>(), 4);
}

// The real mission loop, two law names: today RunMission does not read avoidance.law, so this
// checks the mechanics on real flights (draws, seeds, journal) — after the loop's law registry
// lands, "none" flies without avoidance and its outcomes will differ from hua's.
TEST(PairedLaws, RealFlightsOfTwoLawsShareTheirDraws) {
  const testing::ScratchDir scratch("paired_test_real");
  const std::string path = scratch.Path("real.yaml");
  {
    std::ifstream in(kRoot + "/tests/batch/data/oracle_wall.yaml");
    std::ofstream out(path);
    for (std::string line; std::getline(in, line);) {
      if (line.rfind("world:", 0) == 0) line = "world: " + kRoot + "/worlds/wall.yaml";
      out << line << "\n";
    }
    out << "  laws: [hua, none]\n";
  }
  BatchOptions o;
  o.mission_path = path;
  o.runs = 3;
  o.jobs = 2;
  o.seed = 42;
  o.out_dir = scratch.Path("real");
  const BatchResult r = RunBatch(o);
  ASSERT_EQ(r.runs.size(), 6u);
  const std::map<RunKey, nlohmann::json> lines = Lines(o.out_dir);
  for (long i = 0; i < 3; ++i) {
    const nlohmann::json &a = lines.at({i, "hua"}), &b = lines.at({i, "none"});
    EXPECT_EQ(a["seed"], b["seed"]);
    nlohmann::json da = a["drawn"], db = b["drawn"];
    EXPECT_EQ(da["law"], "hua");
    EXPECT_EQ(db["law"], "none");
    da.erase("law");
    db.erase("law");
    EXPECT_EQ(da, db);
    EXPECT_FALSE(a["rms_jerk_mps3"].is_null());
    EXPECT_TRUE(a["stuck"].is_boolean());
  }
  const nlohmann::json s = nlohmann::json::parse(r.summary_json);
  EXPECT_EQ(s["by_law"]["none"]["paired"]["pairs"].get<long>(), 3);
}

}  // namespace
}  // namespace hoverguard
