#include "src/paper/paper_report.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/scratch_dir.h"

namespace hoverguard {
namespace {

namespace fs = std::filesystem;

std::string FirstLine(const fs::path& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  return line;
}

TEST(PaperReport, WritesCsvFigureAndSummaryWithEquilibria) {
  const testing::ScratchDir scratch("paper_report");
  const fs::path& dir = scratch.path();
  const FlightStackConfig stack = PaperFlightStack();
  const PaperSimulationReport report = RunPaperSimulation(MakePaperSimulation("sim2b"), stack);
  WritePaperOutputs({report}, stack, dir.string());

  const std::string header = FirstLine(dir / "sim2b.csv");
  EXPECT_EQ(header.rfind("run,d0,t,d,sigma,", 0), 0u) << header;
  std::ifstream csv(dir / "sim2b.csv");
  std::size_t rows = 0;
  for (std::string line; std::getline(csv, line);) ++rows;
  EXPECT_EQ(rows, 1 + report.runs.front().result.trace.size());
  EXPECT_GT(fs::file_size(dir / "sim2b.png"), 1000u);

  std::ifstream in(dir / "summary.json");
  const nlohmann::json summary = nlohmann::json::parse(in);
  const auto& phases = summary["simulations"]["sim2b"]["runs"][0]["phases"];
  ASSERT_EQ(phases.size(), report.runs.front().phases.size());
  EXPECT_DOUBLE_EQ(phases[0]["eta"].get<double>(), 5.0);
  EXPECT_DOUBLE_EQ(phases[0]["d_analytic"].get<double>(), 7.5);
  EXPECT_DOUBLE_EQ(phases[0]["d_end"].get<double>(), report.runs.front().phases[0].d_end);
  EXPECT_TRUE(phases.back()["d_analytic"].is_null());  // eta = -1: no equilibrium
  EXPECT_EQ(summary["simulations"]["sim2b"]["runs"][0]["sigma_mode"], "static");
}

TEST(PaperReport, Simulation3AloneStillChecksTheClaimAgainstSimulation1) {
  const testing::ScratchDir scratch("paper_claim");
  const fs::path& dir = scratch.path();
  const FlightStackConfig stack = PaperFlightStack();
  WritePaperOutputs({RunPaperSimulation(MakePaperSimulation("sim3"), stack)}, stack, dir.string());
  std::ifstream in(dir / "summary.json");
  const nlohmann::json summary = nlohmann::json::parse(in);
  const auto& comparisons = summary["sim3_claim"]["comparisons"];
  ASSERT_EQ(comparisons.size(), 2u);  // d0 = 11 m as printed, and with kappa* = 160
  EXPECT_GT(comparisons[0]["max_abs_d_difference_vs_sim1"].get<double>(), 2.0);
  EXPECT_LT(comparisons[1]["max_abs_d_difference_vs_sim1"].get<double>(), 0.05);
  EXPECT_FALSE(fs::exists(dir / "sim1.csv"));  // the reference run is not written
}

TEST(PaperReport, UnwritableDirectoryIsReportedByPath) {
  const testing::ScratchDir scratch("paper_blocker");
  const fs::path file = scratch.path() / "blocker";
  std::ofstream(file.string()) << "not a directory";
  const std::string out = (file / "sub").string();
  const FlightStackConfig stack = PaperFlightStack();
  try {
    WritePaperOutputs({}, stack, out);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(out), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hoverguard
