// The command line as a user meets it: exit codes, messages, files written.
#include <array>
#include <cstdio>
#include <filesystem>
#include <string>
#include <unistd.h>

#include <gtest/gtest.h>

#include "tests/apps/run_cli.h"

namespace {

namespace fs = std::filesystem;

using hoverguard::testing::CommandResult;
using hoverguard::testing::RunCli;

fs::path TempPath(const std::string& name) {
  const fs::path path = fs::temp_directory_path() / ("hoverguard_cli_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(path);
  return path;
}

TEST(HoverguardCli, PaperSimulationWritesItsOutputs) {
  const fs::path out = TempPath("sim1");
  const CommandResult result = RunCli("paper sim1 --out " + out.string());
  ASSERT_EQ(result.exit_code, 0) << result.output;
  EXPECT_TRUE(fs::exists(out / "sim1.csv"));
  EXPECT_TRUE(fs::exists(out / "sim1.png"));
  EXPECT_TRUE(fs::exists(out / "summary.json"));
  EXPECT_NE(result.output.find("chi^-1(kappa eta) = 7.500 m"), std::string::npos) << result.output;
  fs::remove_all(out);
}

TEST(HoverguardCli, UnknownSimulationIsRefused) {
  const CommandResult result = RunCli("paper sim9 --out " + TempPath("bad").string());
  EXPECT_NE(result.exit_code, 0);
  EXPECT_NE(result.output.find("sim9"), std::string::npos) << result.output;
  EXPECT_FALSE(fs::exists(TempPath("bad")));
}

TEST(HoverguardCli, MissingOutIsRefused) {
  const CommandResult result = RunCli("paper sim1");
  EXPECT_NE(result.exit_code, 0);
  EXPECT_NE(result.output.find("--out"), std::string::npos) << result.output;
}

TEST(HoverguardCli, BadStepIsRefusedNamingTheValue) {
  for (const char* value : {"-0.001", "0", "nan"}) {
    const CommandResult result =
        RunCli(std::string("paper sim1 --dt ") + value + " --out " + TempPath("dt").string());
    EXPECT_NE(result.exit_code, 0) << value;
    EXPECT_NE(result.output.find("--dt = "), std::string::npos) << result.output;
    EXPECT_FALSE(fs::exists(TempPath("dt")));
  }
}

TEST(HoverguardCli, UnwritableOutputIsRefusedNamingThePath) {
  const fs::path blocker = TempPath("blocker");
  { FILE* f = fopen(blocker.c_str(), "w"); fputs("x", f); fclose(f); }
  const std::string out = (blocker / "out").string();
  const CommandResult result = RunCli("paper sim2b --out " + out);
  EXPECT_NE(result.exit_code, 0);
  EXPECT_NE(result.output.find(out), std::string::npos) << result.output;
  fs::remove(blocker);
}

TEST(HoverguardCli, NoSubcommandPrintsUsage) {
  const CommandResult result = RunCli("");
  EXPECT_NE(result.exit_code, 0);
  EXPECT_NE(result.output.find("paper"), std::string::npos) << result.output;
}

}  // namespace
