// The closed loop's results do not change (issue 9): every bundled mission (worlds/missions/),
// lidar and oracle, and Section V's simulations, compared field by field with the fixture in
// tests/loop/regression/ recorded from the tree before the loop was split into seams (commit
// 2bb5f6c; the forest, corridor and room lidar missions re-recorded when the plane extraction
// changed on purpose, issue 8 item 7; forest_flow, the optical-flow variant of the forest, added
// with it, issue 9; the summaries' diagnostics fields goal_status, stuck_at, clearance_apart,
// intervention_by_obstacle and validation.skipped_steps added, every earlier value and digest
// unchanged, issue 10 item 4). Summaries are compared exactly except timing (and the world's directory); the
// telemetry rows and the paper's traces through a digest of every field's bits, so a change in
// the last bit of one sample fails. HOVERGUARD_WRITE_REGRESSION=1 writes the fixture instead.
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "src/mission/mission_loader.h"
#include "src/mission/mission_report.h"
#include "src/mission/mission_runner.h"
#include "src/paper/paper_report.h"
#include "src/paper/paper_simulations.h"
#include "src/world/world_loader.h"
#include "tests/scratch_dir.h"

namespace hoverguard {
namespace {

const std::string kFixtureDir = std::string(HOVERGUARD_SOURCE_DIR) + "/tests/loop/regression";

bool Writing() {
  const char* env = std::getenv("HOVERGUARD_WRITE_REGRESSION");
  return env != nullptr && std::string(env) == "1";
}

// FNV-1a over the bits of the values folded in.
struct Digest {
  std::uint64_t h = 1469598103934665603ull;
  void Add(double v) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    for (int i = 0; i < 8; ++i) {
      h ^= (bits >> (8 * i)) & 0xffu;
      h *= 1099511628211ull;
    }
  }
  void Add(const Eigen::Vector3d& v) {
    for (int i = 0; i < 3; ++i) Add(v[i]);
  }
  std::string Hex() const {
    std::ostringstream out;
    out << std::hex << h;
    return out.str();
  }
};

std::string TelemetryDigest(const MissionResult& r) {
  Digest d;
  for (const TelemetrySample& s : r.telemetry) {
    d.Add(s.t), d.Add(s.p_I), d.Add(s.v_I), d.Add(s.rpy), d.Add(s.thrust), d.Add(s.stick_I);
    d.Add(s.limited_I), d.Add(s.xdot_r_I), d.Add(s.planes), d.Add(s.sigma_sum), d.Add(s.sigma_max);
    d.Add(s.clearance);
  }
  return d.Hex();
}

std::string TraceDigest(const WallSimulationResult& r) {
  Digest d;
  for (const TraceSample& s : r.trace) {
    d.Add(s.t), d.Add(s.d), d.Add(s.sigma), d.Add(s.sigma_dot), d.Add(s.sigma_ddot), d.Add(s.eta);
    d.Add(s.detected), d.Add(s.stick_I), d.Add(s.xdot_xi_I), d.Add(s.xdot_r_I), d.Add(s.p_I);
    d.Add(s.xdot_I), d.Add(s.euler_rpy), d.Add(s.w_B), d.Add(s.F_hat_I), d.Add(s.thrust);
    d.Add(s.gamma_norm);
  }
  d.Add(r.min_d), d.Add(r.min_d_time), d.Add(r.first_detection_d), d.Add(r.first_detection_time);
  d.Add(r.finite), d.Add(r.steps), d.Add(r.gamma_guard_steps), d.Add(r.attitude_guard_steps);
  d.Add(r.thrust_saturated_steps), d.Add(r.rate_saturated_steps);
  return d.Hex();
}

// The summary without what may differ between two trees and two runs.
nlohmann::json Comparable(nlohmann::json summary) {
  summary.erase("timing");
  summary.erase("law");  // added by issue 9 (always "hua" for the bundled missions)
  summary["world"] = std::filesystem::path(summary["world"].get<std::string>()).filename().string();
  return summary;
}

nlohmann::json ReadJson(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path << " is missing (HOVERGUARD_WRITE_REGRESSION=1 writes it)";
  nlohmann::json j;
  if (in.good()) in >> j;
  return j;
}

void WriteJson(const std::string& path, const nlohmann::json& j) {
  std::filesystem::create_directories(kFixtureDir);
  std::ofstream(path) << j.dump(1) << "\n";
}

// Every field of `actual` equals the fixture's (reported one by one).
void ExpectSameFields(const nlohmann::json& expected, const nlohmann::json& actual,
                      const std::string& path) {
  if (expected.is_object() && actual.is_object()) {
    for (auto it = expected.begin(); it != expected.end(); ++it) {
      if (!actual.contains(it.key())) {
        ADD_FAILURE() << path << "." << it.key() << " is missing";
        continue;
      }
      ExpectSameFields(it.value(), actual[it.key()], path + "." + it.key());
    }
    for (auto it = actual.begin(); it != actual.end(); ++it) {
      EXPECT_TRUE(expected.contains(it.key())) << path << "." << it.key() << " is new";
    }
  } else if (expected.is_array() && actual.is_array() && expected.size() == actual.size()) {
    for (std::size_t i = 0; i < expected.size(); ++i) {
      ExpectSameFields(expected[i], actual[i], path + "[" + std::to_string(i) + "]");
    }
  } else {
    EXPECT_EQ(expected, actual) << path;
  }
}

class BundledMissionRegression
    : public ::testing::TestWithParam<std::tuple<std::string, PerceptionMode>> {};

TEST_P(BundledMissionRegression, SummaryAndTelemetryAreUnchanged) {
  const auto& [name, mode] = GetParam();
  MissionConfig mission =
      LoadMission(std::string(HOVERGUARD_SOURCE_DIR) + "/worlds/missions/" + name + ".yaml");
  mission.perception.mode = mode;
  const MissionResult r = RunMission(mission, LoadWorld(mission.world_file));
  nlohmann::json actual;
  actual["summary"] = Comparable(nlohmann::json::parse(MissionSummaryJson(r)));
  actual["telemetry_rows"] = r.telemetry.size();
  actual["telemetry_digest"] = TelemetryDigest(r);
  const std::string path =
      kFixtureDir + "/" + name + "_" + PerceptionModeName(mode) + ".json";
  if (Writing()) {
    WriteJson(path, actual);
    return;
  }
  ExpectSameFields(ReadJson(path), actual, name + "_" + PerceptionModeName(mode));
}

INSTANTIATE_TEST_SUITE_P(
    Missions, BundledMissionRegression,
    ::testing::Combine(::testing::Values("corridor", "forest", "forest_flow", "room", "terrain", "wall"),
                       ::testing::Values(PerceptionMode::kLidar, PerceptionMode::kOracle)),
    [](const auto& info) {
      return std::get<0>(info.param) + "_" + PerceptionModeName(std::get<1>(info.param));
    });

TEST(SectionVRegression, SummaryAndTracesAreUnchanged) {
  const FlightStackConfig stack = PaperFlightStack();
  std::vector<PaperSimulationReport> reports;
  nlohmann::json actual;
  for (const std::string& id : PaperSimulationIds()) {
    reports.push_back(RunPaperSimulation(MakePaperSimulation(id), stack));
    for (const PaperRunReport& run : reports.back().runs) {
      actual["traces"][id + " " + run.scenario.label] = {{"samples", run.result.trace.size()},
                                                         {"digest", TraceDigest(run.result)}};
    }
  }
  const testing::ScratchDir dir("regression");
  WritePaperOutputs(reports, stack, dir.path().string());
  nlohmann::json summary = ReadJson(dir.Path("summary.json"));
  // wall_seconds: the measured time of each run.
  for (auto& sim : summary["simulations"]) {
    for (auto& run : sim["runs"]) run.erase("wall_seconds");
  }
  actual["summary"] = summary;
  const std::string path = kFixtureDir + "/section_v.json";
  if (Writing()) {
    WriteJson(path, actual);
    return;
  }
  ExpectSameFields(ReadJson(path), actual, "section_v");
}

}  // namespace
}  // namespace hoverguard
