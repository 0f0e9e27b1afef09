// The mission file's `faults:` (src/faults/fault_reader.h, fault_config.h): what it reads, what
// it refuses (naming the file, the field and the value), what a run's summary records, that a
// faulty run is the same for the same seed, and a batch's fault variation (batch.faults): drawn
// per run, recorded in `drawn`, the same with 1 or 2 jobs.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "src/batch/batch_runner.h"
#include "src/mission/mission_loader.h"
#include "src/mission/mission_report.h"
#include "src/mission/mission_runner.h"
#include "src/mission/mission_variation.h"
#include "src/world/world_loader.h"
#include "tests/scratch_dir.h"

namespace hoverguard {
namespace {

namespace fs = std::filesystem;
const std::string kRoot = HOVERGUARD_SOURCE_DIR;

// The wall mission, oracle planes, 6 s, with `extra` appended.
std::string WallMission(const std::string& extra) {
  return "world: wall.yaml\nduration: 6\nseed: 3\nstart: {position: [-12, 0, -2]}\n"
         "goal: {position: [20, 0, -2]}\npilot: {kind: careless, speed: 4}\n"
         "perception: {mode: oracle}\n" +
         extra;
}

MissionConfig Parse(const std::string& yaml) {
  return LoadMissionFromString(yaml, "inline.yaml", kRoot + "/worlds");
}

std::string ParseError(const std::string& yaml) {
  try {
    Parse(yaml);
  } catch (const MissionLoadError& e) {
    return e.what();
  }
  return "(no error)";
}

const char* kAllFaults = R"(faults:
  - {kind: blackout, start_s: 1, duration_s: 0.5}
  - {kind: dropout_burst, start_s: 0, duration_s: 6, rate_hz: 1, burst_s: 0.2, probability: 0.8}
  - {kind: spurious, start_s: 2, duration_s: 1, probability: 0.01, max_range_m: 3}
  - {kind: frozen, start_s: 2.5, duration_s: 0.4}
  - {kind: latency_spike, start_s: 3, duration_s: 1, latency_s: 0.2, probability: 0.5}
  - {kind: gust, start_s: 1, duration_s: 2, wind_mps: [0, 3, 0], shape: one_minus_cosine}
  - {kind: thrust_loss, start_s: 4, duration_s: 1, loss_percent: 25}
)";

TEST(FaultFile, ReadsEveryKind) {
  const MissionConfig m = Parse(WallMission(kAllFaults));
  ASSERT_EQ(m.faults.size(), 7u);
  EXPECT_EQ(m.faults[0].kind, FaultKind::kBlackout);
  EXPECT_DOUBLE_EQ(m.faults[0].duration_s, 0.5);
  EXPECT_DOUBLE_EQ(m.faults[1].rate_hz, 1.0);
  EXPECT_DOUBLE_EQ(m.faults[1].probability, 0.8);
  EXPECT_DOUBLE_EQ(m.faults[2].max_range_m, 3.0);
  EXPECT_EQ(m.faults[3].kind, FaultKind::kFrozen);
  EXPECT_DOUBLE_EQ(m.faults[4].latency_s, 0.2);
  EXPECT_EQ(m.faults[5].wind_mps, Eigen::Vector3d(0, 3, 0));
  EXPECT_EQ(m.faults[5].shape, GustShape::kOneMinusCosine);
  EXPECT_DOUBLE_EQ(m.faults[6].loss_percent, 25.0);
  EXPECT_TRUE(Parse(WallMission("")).faults.empty());
}

// The example missions (worlds/missions/faults/, README "Faults"): the default mission with one
// fault each, its start drawn per batch run.
TEST(FaultFile, TheExampleMissionsLoad) {
  int count = 0;
  for (const auto& entry : fs::directory_iterator(kRoot + "/worlds/missions/faults")) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    const MissionConfig m = LoadMission(entry.path().string());
    ASSERT_EQ(m.faults.size(), 1u);
    EXPECT_EQ(m.name, "forest_" + std::string(FaultKindName(m.faults[0].kind)));
    ASSERT_EQ(m.batch.faults.size(), 1u);
    EXPECT_EQ(m.batch.faults[0].field, "start_s");
    ++count;
  }
  EXPECT_EQ(count, 7);
}

TEST(FaultFile, RefusesBadFaultsNamingTheFieldAndValue) {
  const auto error = [](const std::string& faults) { return ParseError(WallMission(faults)); };
  const std::string f = "faults:\n  - {kind: blackout, start_s: 1, duration_s: 1}\n";
  EXPECT_NE(error(f + "  - {kind: blackout, start_s: 1, duration_s: 0}\n").find("inline.yaml:10:"),
            std::string::npos);
  EXPECT_NE(error(f + "  - {kind: blackout, start_s: 1, duration_s: 0}\n")
                .find("faults[1].duration_s = 0"),
            std::string::npos);
  EXPECT_NE(error("faults:\n  - {kind: blackout, start_s: -1, duration_s: 1}\n")
                .find("faults[0].start_s = -1"),
            std::string::npos);
  EXPECT_NE(error("faults:\n  - {kind: storm, start_s: 1, duration_s: 1}\n")
                .find("faults[0].kind = \"storm\": must be one of blackout"),
            std::string::npos);
  EXPECT_NE(error("faults:\n  - {start_s: 1, duration_s: 1}\n").find("faults[0].kind: missing"),
            std::string::npos);
  EXPECT_NE(error("faults:\n  - {kind: frozen, start_s: 1}\n")
                .find("faults[0].duration_s: missing (required for kind frozen)"),
            std::string::npos);
  EXPECT_NE(error("faults:\n  - {kind: blackout, start_s: 1, duration_s: 1, loss_percent: 5}\n")
                .find("faults[0].loss_percent = 5: not a parameter of kind blackout"),
            std::string::npos);
  EXPECT_NE(error("faults:\n  - {kind: blackout, start_s: 1, duration_s: 1, colour: red}\n")
                .find("colour"),
            std::string::npos);
  EXPECT_NE(error("faults:\n  - {kind: spurious, start_s: 1, duration_s: 1, probability: 1.5}\n")
                .find("faults[0].probability = 1.5"),
            std::string::npos);
  EXPECT_NE(error("faults:\n  - {kind: spurious, start_s: 1, duration_s: 1, probability: 0.1, "
                  "max_range_m: 0.3}\n")
                .find("faults[0].max_range_m = 0.3: must be > the lidar's min_range"),
            std::string::npos);
  EXPECT_NE(error("faults:\n  - {kind: dropout_burst, start_s: 0, duration_s: 1, rate_hz: 1000, "
                  "burst_s: 0.1}\n")
                .find("faults[0].rate_hz = 1000"),
            std::string::npos);
  EXPECT_NE(error("faults:\n  - {kind: latency_spike, start_s: 0, duration_s: 1, latency_s: 0}\n")
                .find("faults[0].latency_s = 0"),
            std::string::npos);
  EXPECT_NE(error("faults:\n  - {kind: gust, start_s: 0, duration_s: 1, wind_mps: [1, 2]}\n")
                .find("faults[0].wind_mps"),
            std::string::npos);
  EXPECT_NE(error("faults:\n  - {kind: gust, start_s: 0, duration_s: 1, wind_mps: [1, 2, 3], "
                  "shape: square}\n")
                .find("faults[0].shape"),
            std::string::npos);
  EXPECT_NE(
      error("faults:\n  - {kind: thrust_loss, start_s: 0, duration_s: 1, loss_percent: 100}\n")
          .find("faults[0].loss_percent = 100: must be < 100"),
      std::string::npos);
  EXPECT_NE(
      error("vehicle: {limits: {enabled: false}}\nfaults:\n  - {kind: thrust_loss, start_s: 0, "
            "duration_s: 1, loss_percent: 10}\n")
          .find("faults[0].loss_percent = 10: a thrust "
                "loss lowers"),
      std::string::npos);
  EXPECT_NE(
      error("vehicle: {limits: {thrust_min: 20}}\nfaults:\n  - {kind: thrust_loss, start_s: 0, "
            "duration_s: 1, loss_percent: 80}\n")
          .find("below vehicle.limits.thrust_min"),
      std::string::npos);
  EXPECT_NE(error("faults: {kind: blackout}\n").find("faults = a mapping: expected a sequence"),
            std::string::npos);
  EXPECT_NE(error("faults:\n  - {kind: blackout, start_s: .inf, duration_s: 1}\n")
                .find("faults[0].start_s"),
            std::string::npos);
}

TEST(FaultFile, RefusesBadBatchVariations) {
  const std::string f =
      "faults:\n  - {kind: thrust_loss, start_s: 1, duration_s: 1, loss_percent: 20}\n";
  const auto error = [&](const std::string& batch) { return ParseError(WallMission(f + batch)); };
  EXPECT_NE(error("batch:\n  faults:\n    - {fault: 1, field: start_s, min: 0, max: 1}\n")
                .find("batch.faults[0].fault = 1: the mission has 1 fault(s)"),
            std::string::npos);
  EXPECT_NE(error("batch:\n  faults:\n    - {fault: 0, field: rate_hz, min: 0, max: 1}\n")
                .find("batch.faults[0].field = \"rate_hz\": not a parameter of kind thrust_loss"),
            std::string::npos);
  EXPECT_NE(error("batch:\n  faults:\n    - {fault: 0, field: loss_percent, min: 30, max: 10}\n")
                .find("batch.faults[0].min = 30: must be <= batch.faults[0].max = 10"),
            std::string::npos);
  EXPECT_NE(error("batch:\n  faults:\n    - {fault: 0, field: loss_percent, min: 10, max: 100}\n")
                .find("batch.faults[0].max = 100: faults[0].loss_percent = 100: must be < 100"),
            std::string::npos);
  EXPECT_NE(error("batch:\n  faults:\n    - {fault: 0, field: loss_percent, min: 10}\n")
                .find("batch.faults[0].max: missing"),
            std::string::npos);
}

TEST(FaultSummary, RecordsWhatEachFaultDidAndIsTheSameForTheSameSeed) {
  const MissionConfig m = Parse(WallMission(kAllFaults));
  const WorldModel world = LoadWorld(m.world_file);
  const MissionResult a = RunMission(m, world), b = RunMission(m, world);
  nlohmann::json sa = nlohmann::json::parse(MissionSummaryJson(a));
  nlohmann::json sb = nlohmann::json::parse(MissionSummaryJson(b));
  sa.erase("timing");
  sb.erase("timing");
  EXPECT_EQ(sa, sb);
  const nlohmann::json& f = sa["faults"];
  ASSERT_EQ(f.size(), 7u);
  EXPECT_EQ(f[0]["kind"], "blackout");
  EXPECT_EQ(f[0]["updates_dropped"], 5);  // [1, 1.5) at 10 Hz
  EXPECT_EQ(f[0]["active"], nlohmann::json::parse("[[1.0, 1.5]]"));
  EXPECT_EQ(f[0]["parameters"]["duration_s"], 0.5);
  EXPECT_EQ(f[1]["applies"], false);  // oracle planes, law hua: no scan to drop returns from
  EXPECT_EQ(f[1]["returns_dropped"], 0);
  EXPECT_EQ(f[1]["bursts"].get<std::size_t>(), f[1]["active"].size());
  EXPECT_EQ(f[2]["applies"], false);
  EXPECT_EQ(f[3]["updates_repeated"], 3);  // 2.5 taken, 2.6 .. 2.8 repeated
  EXPECT_GT(f[4]["updates_delayed"].get<int>(), 0);
  EXPECT_LE(f[4]["updates_delayed"].get<int>(), 10);
  EXPECT_EQ(f[5]["steps_active"], 2000);
  EXPECT_EQ(f[5]["parameters"]["wind_mps"], nlohmann::json::parse("[0.0, 3.0, 0.0]"));
  EXPECT_EQ(f[5]["parameters"]["shape"], "one_minus_cosine");
  EXPECT_TRUE(f[6].contains("ticks_capped"));
  EXPECT_EQ(a.perception_updates, 61 - 5);
  EXPECT_NE(MissionSummaryText(a).find("fault 0 blackout 1.00-1.50 s: updates_dropped 5"),
            std::string::npos);
  // Without faults the summary has no "faults".
  const MissionResult clean = RunMission(Parse(WallMission("")), world);
  EXPECT_FALSE(nlohmann::json::parse(MissionSummaryJson(clean)).contains("faults"));
}

std::map<long, nlohmann::json> Lines(const std::string& dir) {
  std::map<long, nlohmann::json> lines;
  std::ifstream in(dir + "/runs.jsonl");
  for (std::string line; std::getline(in, line);) {
    if (line.empty()) continue;
    nlohmann::json j = nlohmann::json::parse(line);
    j.erase("timing");
    lines[j["index"].get<long>()] = j;
  }
  return lines;
}

TEST(FaultBatch, DrawsEachRunsFaultsAndRecordsThemTheSameWithAnyJobs) {
  const testing::ScratchDir scratch("fault_batch");
  const fs::path& dir = scratch.path();
  const std::string mission = (dir / "m.yaml").string();
  std::ofstream(mission)
      << "world: " << kRoot << "/worlds/wall.yaml\n"
      << "duration: 3\nstart: {position: [-8, 0, -2]}\ngoal: {position: [20, 0, -2]}\n"
      << "pilot: {kind: careless, speed: 4}\nperception: {mode: oracle}\n"
      << "faults:\n  - {kind: blackout, start_s: 1, duration_s: 0.5}\n"
      << "  - {kind: gust, start_s: 0.5, duration_s: 1, wind_mps: [0, 2, 0]}\n"
      << "batch:\n  faults:\n    - {fault: 0, field: duration_s, min: 0.2, max: 1.5}\n"
      << "    - {fault: 1, field: \"wind_mps[1]\", min: -4, max: 4}\n";
  BatchOptions o;
  o.mission_path = mission;
  o.runs = 4;
  o.seed = 9;
  o.jobs = 1;
  o.out_dir = (dir / "one").string();
  RunBatch(o);
  o.jobs = 2;
  o.out_dir = (dir / "two").string();
  RunBatch(o);
  const auto one = Lines((dir / "one").string()), two = Lines((dir / "two").string());
  ASSERT_EQ(one.size(), 4u);
  EXPECT_EQ(one, two);
  const MissionConfig base = LoadMission(mission);
  std::vector<double> durations;
  for (const auto& [index, line] : one) {
    const MissionConfig run = MissionForRun(base, 9, index);
    const nlohmann::json& drawn = line["drawn"]["faults"];
    ASSERT_EQ(drawn.size(), 2u);
    EXPECT_EQ(drawn[0]["duration_s"].get<double>(), run.faults[0].duration_s);
    EXPECT_EQ(drawn[1]["wind_mps"][1].get<double>(), run.faults[1].wind_mps[1]);
    EXPECT_GE(run.faults[0].duration_s, 0.2);
    EXPECT_LE(run.faults[0].duration_s, 1.5);
    EXPECT_GE(run.faults[1].wind_mps[1], -4.0);
    EXPECT_LE(run.faults[1].wind_mps[1], 4.0);
    durations.push_back(run.faults[0].duration_s);
    // The summary's faults are the drawn ones, and the blackout dropped what its length holds.
    EXPECT_EQ(line["faults"][0]["parameters"]["duration_s"], drawn[0]["duration_s"]);
    const double end = 1.0 + run.faults[0].duration_s;
    long expected = 0;
    for (int k = 10; k <= 30; ++k)
      expected += FaultIntervalContains(1.0, run.faults[0].duration_s, k * 0.1);
    EXPECT_EQ(line["faults"][0]["updates_dropped"].get<long>(), expected) << end;
  }
  std::sort(durations.begin(), durations.end());
  EXPECT_LT(durations.front(), durations.back());
  // Variations draw from their own stream: the other draws are those of the mission without them.
  MissionConfig plain = base;
  plain.batch.faults.clear();
  EXPECT_EQ(MissionForRun(plain, 9, 2).seed, MissionForRun(base, 9, 2).seed);
}

}  // namespace
}  // namespace hoverguard
