// The command line as a user meets it: exit codes, messages, files written.
#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "tests/apps/run_cli.h"
#include "tests/scratch_dir.h"

namespace {

namespace fs = std::filesystem;

using hoverguard::testing::CommandResult;
using hoverguard::testing::RunCli;
using hoverguard::testing::ScratchDir;

TEST(HoverguardCli, PaperSimulationWritesItsOutputs) {
  const ScratchDir scratch("cli_sim1");
  const fs::path out = scratch.path() / "out";
  const CommandResult result = RunCli("paper sim1 --out " + out.string());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_TRUE(fs::exists(out / "sim1.csv"));
  EXPECT_TRUE(fs::exists(out / "sim1.png"));
  EXPECT_TRUE(fs::exists(out / "summary.json"));
  EXPECT_NE(result.output.find("chi^-1(kappa eta) = 7.500 m"), std::string::npos) << result.output;
}

TEST(HoverguardCli, UnknownSimulationIsRefused) {
  const ScratchDir scratch("cli_bad");
  const CommandResult result = RunCli("paper sim9 --out " + scratch.Path("bad"));
  EXPECT_NE(result.exit_code, 0);
  EXPECT_NE(result.output.find("sim9"), std::string::npos) << result.output;
  EXPECT_FALSE(fs::exists(scratch.Path("bad")));
}

TEST(HoverguardCli, MissingOutIsRefused) {
  const CommandResult result = RunCli("paper sim1");
  EXPECT_NE(result.exit_code, 0);
  EXPECT_NE(result.output.find("--out"), std::string::npos) << result.output;
}

TEST(HoverguardCli, BadStepIsRefusedNamingTheValue) {
  const ScratchDir scratch("cli_dt");
  for (const char* value : {"-0.001", "0", "nan"}) {
    const CommandResult result =
        RunCli(std::string("paper sim1 --dt ") + value + " --out " + scratch.Path("dt"));
    EXPECT_NE(result.exit_code, 0) << value;
    EXPECT_NE(result.output.find("--dt = "), std::string::npos) << result.output;
    EXPECT_FALSE(fs::exists(scratch.Path("dt")));
  }
}

TEST(HoverguardCli, UnwritableOutputIsRefusedNamingThePath) {
  const ScratchDir scratch("cli_blocker");
  const fs::path blocker = scratch.path() / "blocker";
  { FILE* f = fopen(blocker.c_str(), "w"); fputs("x", f); fclose(f); }
  const std::string out = (blocker / "out").string();
  const CommandResult result = RunCli("paper sim2b --out " + out);
  EXPECT_NE(result.exit_code, 0);
  EXPECT_NE(result.output.find(out), std::string::npos) << result.output;
}

TEST(HoverguardCli, NoSubcommandPrintsUsage) {
  const CommandResult result = RunCli("");
  EXPECT_NE(result.exit_code, 0);
  EXPECT_NE(result.output.find("paper"), std::string::npos) << result.output;
}

}  // namespace
