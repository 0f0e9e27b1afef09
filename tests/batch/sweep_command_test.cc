// `hoverguard sweep` bad input through the command line: exit 2 naming the file or flag, the field
// and the value, with nothing written; and `sweep-merge` of a directory that is no sweep.
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "tests/apps/run_cli.h"
#include "tests/scratch_dir.h"

namespace hoverguard {
namespace {
namespace fs = std::filesystem;
using testing::RunCli;
using testing::ScratchDir;

const std::string kRoot = HOVERGUARD_SOURCE_DIR;
const std::string kMission = kRoot + "/worlds/missions/sweep/forest_envelope.yaml";

// Runs `arguments`, expects exit 2 with `message` in the output and no output directory.
void ExpectRefused(const std::string& arguments, const std::string& message) {
  const ScratchDir scratch("sweep_cli_refused");
  const std::string out = scratch.Path("out");
  const testing::CommandResult r = RunCli(arguments + " --out " + out);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(message), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out)) << arguments;
}

TEST(SweepCommand, BadInputExitsTwoNamingTheFieldAndValue) {
  const std::string sweep = "sweep " + kMission + " --runs 2 ";
  ExpectRefused(sweep + "--vary sped=1,2", "--vary sped=1,2: unknown sweep field \"sped\"");
  ExpectRefused(sweep + "--vary speed=6:2:1", "--vary speed=6:2:1: speed = \"6:2:1\": reversed range");
  ExpectRefused(sweep + "--vary speed=1:x:1", "speed = \"x\": not a finite number");
  ExpectRefused(sweep + "--vary speed=", "--vary speed=: speed: empty list");
  ExpectRefused(sweep + "--vary d_star=1,2", "law none does not read d_star");
  ExpectRefused(sweep + "--vary lidar_range_sigma=0.01,0.02", "no cell flies lidar perception");
  ExpectRefused(sweep + "--vary law=hua,teleport", "law teleport");
  ExpectRefused("sweep " + kMission + " --runs 20000 --vary density=0.01:0.05:0.01",
                "give --force to fly it");
  ExpectRefused("sweep " + kMission + " --runs 0", "--runs = 0: must be >= 1");
  // A bad `sweep:` section: the file, its line and the field.
  const ScratchDir scratch("sweep_cli_mission");
  const std::string bad = scratch.Path("mission.yaml");
  std::ofstream(bad) << "world: " << kRoot << "/worlds/forest.yaml\nsweep:\n  speed: [1, 2]\n  fog: [1]\n";
  ExpectRefused("sweep " + bad + " --runs 2", bad + ":4: sweep.fog: unknown sweep field \"fog\"");
  std::ofstream(bad) << "world: " << kRoot << "/worlds/forest.yaml\nsweep:\n  speed: []\n";
  ExpectRefused("sweep " + bad + " --runs 2", "sweep.speed: speed: empty list");
  // The mission's own errors keep their line numbers (the sweep section is blanked, not removed).
  std::ofstream(bad) << "world: " << kRoot << "/worlds/forest.yaml\nsweep:\n  speed: [1, 2]\n"
                     << "duration: -1\n";
  ExpectRefused("sweep " + bad + " --runs 2", bad + ":4:");
}

TEST(SweepCommand, MergeOfANonSweepDirectoryExitsTwo) {
  const ScratchDir scratch("sweep_cli_not_a_sweep");
  const std::string dir = scratch.Path("dir");
  fs::create_directories(dir);
  const testing::CommandResult r = RunCli("sweep-merge " + dir + " --out " + dir + "_merged");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("not a sweep's directory"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace hoverguard
