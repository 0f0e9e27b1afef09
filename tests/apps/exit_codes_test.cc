// The exit-code table (apps/exit_codes.h, the README's "Exit codes"): one test per code, each
// running the real binary as a user would; --version, help, defaults in --help, bare usage.
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "apps/exit_codes.h"
#include "src/output/output_error.h"
#include "src/world/load_error.h"
#include "tests/apps/run_cli.h"
#include "tests/scratch_dir.h"

namespace {

namespace fs = std::filesystem;
namespace codes = hoverguard::exit_codes;
using hoverguard::testing::CommandResult;
using hoverguard::testing::RunCli;
using hoverguard::testing::RunShell;
using hoverguard::testing::ScratchDir;

const std::string kRoot = HOVERGUARD_SOURCE_DIR;

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(ExitCodes, TheTableHoldsItsDocumentedValues) {
  EXPECT_EQ(codes::kOk, 0);
  EXPECT_EQ(codes::kInternalError, 1);
  EXPECT_EQ(codes::kBadInput, 2);
  EXPECT_EQ(codes::kAssertionFailed, 3);
  EXPECT_EQ(codes::kRunFailed, 4);
  EXPECT_EQ(codes::kOutputFailed, 5);
}

// Code 1 cannot be caused from outside without a bug, so the mapping itself is checked.
TEST(ExitCodes, EscapedExceptionsMapToTheTable) {
  EXPECT_EQ(codes::ExitCodeFor(hoverguard::OutputError("x: No space left on device")), 5);
  EXPECT_EQ(codes::ExitCodeFor(std::invalid_argument("--dt = 0")), 2);
  EXPECT_EQ(codes::ExitCodeFor(hoverguard::FileLoadError("w.yaml", 3, 1, "seed", "bad")), 2);
  EXPECT_EQ(codes::ExitCodeFor(std::runtime_error("out: cannot create directory")), 2);
  EXPECT_EQ(codes::ExitCodeFor(std::out_of_range("map::at")), 1);
  EXPECT_EQ(codes::ExitCodeFor(std::bad_alloc()), 1);
}

TEST(ExitCodes, VersionIsTheProjectsAndExitsZero) {
  const CommandResult r = RunCli("--version");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output, std::string("hoverguard ") + HOVERGUARD_VERSION + "\n");
}

TEST(ExitCodes, HelpListsEverySubcommandAndTheTable) {
  const CommandResult r = RunCli("help");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(Contains(r.output, "Usage: hoverguard [OPTIONS] SUBCOMMAND")) << r.output;
  for (const char* sub : {"paper", "world", "run", "batch", "merge", "help"}) {
    EXPECT_TRUE(Contains(r.output, std::string("\n  ") + sub + " ")) << sub << "\n" << r.output;
  }
  EXPECT_TRUE(Contains(r.output, "5 an output file could not be written")) << r.output;
  EXPECT_EQ(RunCli("--help").output, r.output);
}

TEST(ExitCodes, HelpOfOneSubcommandShowsItsDefaults) {
  const CommandResult batch = RunCli("help batch");
  EXPECT_EQ(batch.exit_code, 0) << batch.output;
  EXPECT_TRUE(Contains(batch.output, "Usage: hoverguard batch [OPTIONS] mission")) << batch.output;
  EXPECT_TRUE(Contains(batch.output, "--seed UINT=1 ")) << batch.output;
  EXPECT_TRUE(Contains(batch.output, "--out TEXT=out/batch ")) << batch.output;
  EXPECT_TRUE(Contains(batch.output, "--shard TEXT=1/1 ")) << batch.output;
  EXPECT_EQ(RunCli("batch --help").output, batch.output);
  const CommandResult run = RunCli("run --help");
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_TRUE(Contains(run.output, "--out TEXT=out/run ")) << run.output;
  EXPECT_TRUE(Contains(run.output, "mission TEXT=" + kRoot + "/worlds/missions/forest.yaml"))
      << run.output;
  const CommandResult paper = RunCli("paper --help");
  EXPECT_EQ(paper.exit_code, 0) << paper.output;
  EXPECT_TRUE(Contains(paper.output, "--dt FLOAT=0.001 ")) << paper.output;
  EXPECT_TRUE(Contains(paper.output, "simulation TEXT:{sim1,sim2a,sim2b,sim3,all}=all")) << paper.output;
}

TEST(ExitCodes, ZeroForADoneCommand) {
  const CommandResult r = RunCli("world " + kRoot + "/worlds/wall.yaml");
  EXPECT_EQ(r.exit_code, codes::kOk) << r.output;
  EXPECT_TRUE(Contains(r.output, "objects: ")) << r.output;
}

TEST(ExitCodes, BareCommandPrintsUsageWithTheProgramsNameAndExitsTwo) {
  const CommandResult r = RunCli("");
  EXPECT_EQ(r.exit_code, codes::kBadInput) << r.output;
  EXPECT_EQ(r.output.rfind("hoverguard: reactive collision avoidance", 0), 0u) << r.output;
  EXPECT_TRUE(Contains(r.output, "Usage: hoverguard [OPTIONS] SUBCOMMAND")) << r.output;
}

// CLI11's own codes (106 for a missing required option, 105 for a value outside its set, 109
// for an extra argument, ...) are all the table's 2, with CLI11's message.
TEST(ExitCodes, TwoForEveryBadCommandLine) {
  const ScratchDir scratch("exit_codes_bad");
  const std::string out = scratch.Path("out");
  const std::pair<std::string, std::string> cases[] = {
      {"paper", "--out is required"},
      {"paper sim4 --out " + out, "sim4 not in {sim1,sim2a,sim2b,sim3,all}"},
      {"frobnicate", "frobnicate: no such subcommand"},
      {"run --seed abc --out " + out, "abc"},
      {"batch --runs 2", "mission is required"},
      {"help nope", "help nope: no such subcommand"},
      {"world " + out + "/missing.yaml", out + "/missing.yaml"},
      {"paper sim1 --dt 0 --out " + out, "--dt = 0"},
  };
  for (const auto& [arguments, message] : cases) {
    const CommandResult r = RunCli(arguments);
    EXPECT_EQ(r.exit_code, codes::kBadInput) << arguments << "\n" << r.output;
    EXPECT_TRUE(Contains(r.output, message)) << arguments << "\n" << r.output;
  }
  EXPECT_FALSE(fs::exists(out));
}

TEST(ExitCodes, ThreeForACollisionUnderAssertNoCollision) {
  const ScratchDir scratch("exit_codes_collision");
  const std::string out = scratch.Path("out");
  const CommandResult r = RunCli("run " + kRoot + "/tests/apps/data/no_avoidance_wall.yaml --out " +
                                 out + " --assert-no-collision");
  EXPECT_EQ(r.exit_code, codes::kAssertionFailed) << r.output;
  EXPECT_TRUE(Contains(r.output, "COLLISION")) << r.output;
}

// A gain the bounds of the braking envelope refuse mid-flight (run_command_test has more).
TEST(ExitCodes, FourForAFailedRun) {
  const ScratchDir scratch("exit_codes_failed_run");
  const std::string mission = scratch.Path("failing.yaml");
  std::ofstream(mission) << "name: failing\nworld: " << kRoot << "/worlds/forest.yaml\n"
                         << "duration: 40\ngoal: {position: [60, 0, -2], radius: 2}\n"
                         << "pilot: {kind: careless, speed: 4}\n"
                         << "timing: {dt: 0.01, control_rate_hz: 100}\ncontroller: {k_omega: 300}\n";
  const std::string out = scratch.Path("out");
  const CommandResult r = RunCli("run " + mission + " --out " + out);
  EXPECT_EQ(r.exit_code, codes::kRunFailed) << r.output;
  EXPECT_TRUE(Contains(r.output, "the run failed (bound_violated)")) << r.output;
  EXPECT_TRUE(fs::exists(out + "/summary.json"));
}

// RLIMIT_FSIZE (ulimit -f, SIGXFSZ ignored so that write() fails with EFBIG) stands for a full
// disk without privileges; tests/batch/disk_full_test.cc fills a real tmpfs.
TEST(ExitCodes, FiveWhenAnOutputFileCannotBeWritten) {
  const ScratchDir scratch("exit_codes_output");
  const std::string out = scratch.Path("out");
  const CommandResult r =
      RunShell("trap '' XFSZ; ulimit -f 1; " + std::string(HOVERGUARD_BINARY) + " batch " + kRoot +
               "/tests/apps/data/no_avoidance_wall.yaml --runs 2 --jobs 1 --out " + out);
  EXPECT_EQ(r.exit_code, codes::kOutputFailed) << r.output;
  EXPECT_TRUE(Contains(r.output, out + "/")) << r.output;
  EXPECT_TRUE(Contains(r.output, "File too large")) << r.output;
}

}  // namespace
