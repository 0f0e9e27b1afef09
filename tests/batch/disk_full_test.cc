// A batch whose disk fills up: it stops with exit code 5 (the README's exit-code table) and an
// error naming the file it could not write, its runs.jsonl holds only whole lines, and once
// there is room again --resume completes it to the uninterrupted batch's runs and summary.
//
// The disk is a real 64 KiB tmpfs mounted for the test (needs root: CAP_SYS_ADMIN), most of it
// taken by a filler file that is deleted before the resume. Where mounting is not allowed (an
// unprivileged CI container), the same test runs with RLIMIT_FSIZE instead (`ulimit -f`, SIGXFSZ
// ignored so that write() fails with EFBIG "File too large"); the test's output says which, and
// HOVERGUARD_DISK_FULL_NO_MOUNT=1 forces it.
#include <sys/mount.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/apps/run_cli.h"
#include "tests/batch/batch_process.h"
#include "tests/scratch_dir.h"

namespace {

namespace fs = std::filesystem;
using namespace hoverguard::testing;

const std::string kMission = std::string(HOVERGUARD_SOURCE_DIR) + "/tests/batch/data/oracle_wall.yaml";
constexpr int kRuns = 12;

std::string BatchCommand(const std::string& out, bool resume) {
  return std::string(HOVERGUARD_BINARY) + " batch " + kMission + " --runs " + std::to_string(kRuns) +
         " --seed 9 --jobs 2 --no-report --out " + out +  // the journal's test: no replays
         (resume ? " --resume" : "");
}

class DiskFull : public ::testing::Test {
 protected:
  void SetUp() override {
    fs::create_directories(root_ + "/disk");
    // HOVERGUARD_DISK_FULL_NO_MOUNT=1 forces the fallback (to test it where mounting works).
    mounted_ = std::getenv("HOVERGUARD_DISK_FULL_NO_MOUNT") == nullptr &&
               ::mount("tmpfs", (root_ + "/disk").c_str(), "tmpfs", MS_NOSUID | MS_NODEV,
                       "size=64k,mode=0755") == 0;
    if (!mounted_) {
      std::printf("disk_full_test: no tmpfs (%s): using RLIMIT_FSIZE\n",
                  std::getenv("HOVERGUARD_DISK_FULL_NO_MOUNT") ? "HOVERGUARD_DISK_FULL_NO_MOUNT" : std::strerror(errno));
    }
  }
  void TearDown() override {
    if (mounted_) ::umount2((root_ + "/disk").c_str(), MNT_DETACH);
  }
  const ScratchDir scratch_{"disk_full"};  // removed after TearDown has unmounted the disk
  const std::string root_ = scratch_.path().string();
  bool mounted_ = false;
};

TEST_F(DiskFull, StopsWithCodeFiveNamingTheFileAndResumesWhenThereIsRoom) {
  const std::string reference = root_ + "/reference";
  const CommandResult whole = RunShell(BatchCommand(reference, false));
  ASSERT_EQ(whole.exit_code, 0) << whole.output;
  const std::vector<std::string> reference_lines = SortedLines(reference + "/runs.jsonl");
  ASSERT_EQ(reference_lines.size(), static_cast<std::size_t>(kRuns));
  const std::size_t line_bytes = ReadFile(reference + "/runs.jsonl").size() / kRuns;

  // Room for the manifest (a 4 KiB tmpfs page) and about four runs' lines: the journal fills up
  // mid-batch.
  const std::string out = root_ + "/disk/batch";
  const std::size_t room = 4096 + 4 * line_bytes;
  std::string limit;  // the shell prefix of the RLIMIT_FSIZE fallback
  if (mounted_) {
    const fs::space_info space = fs::space(root_ + "/disk");
    ASSERT_GT(space.available, room);
    std::ofstream(root_ + "/disk/filler", std::ios::binary) << std::string(space.available - room, 'x');
    ASSERT_LT(fs::space(root_ + "/disk").available, room + 4096);
  } else {
    limit = "trap '' XFSZ; ulimit -f " + std::to_string(room / 512) + "; ";
  }
  const CommandResult full = RunShell(limit + BatchCommand(out, false));
  EXPECT_EQ(full.exit_code, 5) << full.output;
  EXPECT_NE(full.output.find(out + "/runs.jsonl: cannot append to the runs journal: " +
                             (mounted_ ? "No space left on device" : "File too large")),
            std::string::npos)
      << full.output;
  // Only whole lines, each one of the uninterrupted batch's.
  const std::string journal = ReadFile(out + "/runs.jsonl");
  ASSERT_FALSE(journal.empty());
  EXPECT_EQ(journal.back(), '\n');
  const std::vector<std::string> kept = SortedLines(out + "/runs.jsonl");
  EXPECT_GE(kept.size(), 1u);
  EXPECT_LT(kept.size(), static_cast<std::size_t>(kRuns));
  for (const std::string& line : kept) {
    EXPECT_TRUE(std::binary_search(reference_lines.begin(), reference_lines.end(), line)) << line;
  }
  EXPECT_FALSE(fs::exists(out + "/summary.json"));

  // Room again: the resume flies only the missing runs and ends where the whole batch did.
  if (mounted_) fs::remove(root_ + "/disk/filler");
  const CommandResult resumed = RunShell(BatchCommand(out, true));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_NE(resumed.output.find("(" + std::to_string(kept.size()) + " resumed)"), std::string::npos)
      << resumed.output;
  EXPECT_EQ(SortedLines(out + "/runs.jsonl"), reference_lines);
  EXPECT_EQ(SummaryWithoutTiming(out + "/summary.json"), SummaryWithoutTiming(reference + "/summary.json"));
}

// The summary is the last file written: a disk that fills up exactly then still leaves a
// complete journal, and --resume writes the summary without flying anything again.
TEST_F(DiskFull, AFullDiskAtTheSummaryLeavesACompleteJournal) {
  const std::string out = root_ + "/disk/batch";
  if (!mounted_) GTEST_SKIP() << "needs a tmpfs (root); the RLIMIT_FSIZE case is the test above";
  const std::string reference = root_ + "/reference";
  ASSERT_EQ(RunShell(BatchCommand(reference, false)).exit_code, 0);
  const std::size_t journal_bytes = ReadFile(reference + "/runs.jsonl").size();
  const fs::space_info space = fs::space(root_ + "/disk");
  // The journal in whole 4 KiB tmpfs pages, batch.json's page, and half a page: not the summary.
  const std::size_t room = (journal_bytes + 4095) / 4096 * 4096 + 4096 + 2048;
  ASSERT_GT(space.available, room);
  std::ofstream(root_ + "/disk/filler", std::ios::binary) << std::string(space.available - room, 'x');
  const CommandResult full = RunShell(BatchCommand(out, false));
  if (full.exit_code == 0) GTEST_SKIP() << "the summary fitted: " << fs::space(root_ + "/disk").available;
  EXPECT_EQ(full.exit_code, 5) << full.output;
  EXPECT_NE(full.output.find(out + "/summary.json.tmp"), std::string::npos) << full.output;
  EXPECT_EQ(SortedLines(out + "/runs.jsonl"), SortedLines(reference + "/runs.jsonl"));
  fs::remove(root_ + "/disk/filler");
  const CommandResult resumed = RunShell(BatchCommand(out, true));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_NE(resumed.output.find("(" + std::to_string(kRuns) + " resumed)"), std::string::npos) << resumed.output;
  EXPECT_EQ(SummaryWithoutTiming(out + "/summary.json"), SummaryWithoutTiming(reference + "/summary.json"));
}

}  // namespace
