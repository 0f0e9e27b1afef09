// A batch killed with SIGKILL at random (seeded) moments, then completed with --resume, ends
// with the same runs as an uninterrupted batch: the same runs.jsonl lines, byte for byte but for
// each run's `timing` (its wall and CPU ms) and in another order (a batch appends runs as they
// finish), and the same summary.json, byte for byte but for its `timing` block. runs_journal.h's
// promise (fsync per line, a torn tail cut) end to end, on the real binary with oracle
// perception (tests/batch/data/oracle_wall.yaml: 6 s runs), in about 40 s.
#include <signal.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "tests/batch/batch_process.h"
#include "tests/scratch_dir.h"

namespace {

namespace fs = std::filesystem;
using namespace hoverguard::testing;

const std::string kMission = std::string(HOVERGUARD_SOURCE_DIR) + "/tests/batch/data/oracle_wall.yaml";
constexpr int kRuns = 20;

std::vector<std::string> BatchArguments(const std::string& out, bool resume) {
  std::vector<std::string> a = {"batch", kMission, "--runs", std::to_string(kRuns), "--seed", "5",
                                "--jobs", "2", "--no-report", "--out", out};  // the journal's test
  if (resume) a.push_back("--resume");
  return a;
}

// The journal's whole lines so far (a torn tail has no newline); 0 when it does not exist yet.
std::size_t WholeLines(const std::string& path) {
  const std::string text = ReadFile(path);
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

TEST(KillResume, RandomKillsResumeToTheUninterruptedBatch) {
  const ScratchDir scratch("kill_resume");
  const std::string reference = scratch.Path("reference");
  const auto start = std::chrono::steady_clock::now();
  ASSERT_EQ(WaitHoverguard(StartHoverguard(BatchArguments(reference, false), reference + ".log")), 0)
      << ReadFile(reference + ".log");
  const double full_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::vector<std::string> reference_lines = SortedLines(reference + "/runs.jsonl");
  ASSERT_EQ(reference_lines.size(), static_cast<std::size_t>(kRuns));
  const std::string reference_summary = SummaryWithoutTiming(reference + "/summary.json");

  // Kill moments uniform over the whole process's life (start-up, manifest, runs, summary) and a
  // little after it; one or two kills per trial, each followed by a resume that may be killed.
  // Every other trial's first kill instead waits for the journal's first whole line, so that the
  // mid-run kills do not depend on how the machine's load spreads the process's life.
  std::mt19937_64 random(14);
  std::uniform_real_distribution<double> moment(0.0, 1.2 * full_s);
  std::uniform_int_distribution<int> kills_per_trial(1, 2);
  int killed_mid_run = 0;  // trials where a kill left a journal with some, not all, runs
  constexpr int kTrials = 20;
  for (int trial = 0; trial < kTrials; ++trial) {
    const std::string out = scratch.Path("trial_" + std::to_string(trial));
    const int kills = kills_per_trial(random);
    for (int k = 0; k < kills; ++k) {
      const pid_t pid = StartHoverguard(BatchArguments(out, k > 0), out + ".log");
      const double wait_s = moment(random);
      if (trial % 2 == 0 && k == 0) {
        const auto give_up = std::chrono::steady_clock::now() + std::chrono::duration<double>(1.2 * full_s);
        while (WholeLines(out + "/runs.jsonl") == 0 && std::chrono::steady_clock::now() < give_up) {
          std::this_thread::sleep_for(std::chrono::milliseconds(1));
        }
      } else {
        std::this_thread::sleep_for(std::chrono::duration<double>(wait_s));
      }
      ::kill(pid, SIGKILL);
      const int code = WaitHoverguard(pid);
      ASSERT_TRUE(code == 128 + SIGKILL || code == 0)
          << "trial " << trial << " kill " << k << ": exit " << code << "\n" << ReadFile(out + ".log");
      const std::size_t lines = WholeLines(out + "/runs.jsonl");
      killed_mid_run += code != 0 && lines > 0 && lines < static_cast<std::size_t>(kRuns);
    }
    const int code = WaitHoverguard(StartHoverguard(BatchArguments(out, true), out + ".log"));
    ASSERT_EQ(code, 0) << "trial " << trial << ": the resume failed\n" << ReadFile(out + ".log");
    EXPECT_EQ(SortedLines(out + "/runs.jsonl"), reference_lines) << "trial " << trial;
    EXPECT_EQ(SummaryWithoutTiming(out + "/summary.json"), reference_summary) << "trial " << trial;
    fs::remove_all(out);
    fs::remove(out + ".log");
  }
  // The seeded moments must have hit the runs themselves, not only start-up and the end.
  EXPECT_GE(killed_mid_run, 5);
}

// The narrowest window: killed between batch.json.tmp and its rename, the directory holds only
// the temporary manifest. --resume must start the batch, not refuse the directory.
TEST(KillResume, KilledWhileWritingTheManifestResumes) {
  const ScratchDir scratch("kill_resume_manifest");
  const std::string out = scratch.Path("manifest_only_tmp");
  fs::create_directories(out);
  std::ofstream(out + "/batch.json.tmp") << "{\"mission\": ";
  const int code = WaitHoverguard(StartHoverguard(BatchArguments(out, true), out + ".log"));
  ASSERT_EQ(code, 0) << ReadFile(out + ".log");
  EXPECT_EQ(SortedLines(out + "/runs.jsonl").size(), static_cast<std::size_t>(kRuns));
}

}  // namespace
