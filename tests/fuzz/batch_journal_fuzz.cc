// Fuzz harness: a batch's runs.jsonl (src/batch/runs_journal.h) as --resume and `hoverguard
// merge` meet it. The input is the journal's bytes; each is
//   1. opened with RunsJournal(resume = true), which cuts a torn tail away: reading the file
//      again must find the same runs and no torn tail;
//   2. resumed by RunBatch (2 runs of tests/batch/data/oracle_wall.yaml, law hua, a stand-in
//      flight instead of the simulation) in a directory holding the batch's batch.json;
//   3. merged by MergeShards as the one shard of that batch.
// std::runtime_error (and std::invalid_argument) are what these promise for a bad journal: any
// other exception, a crash or a broken property is a finding.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>

#include <spdlog/spdlog.h>

#include "src/batch/batch_merge.h"
#include "src/batch/batch_runner.h"
#include "src/batch/runs_journal.h"
#include "tests/fuzz/fuzz_support.h"

namespace {

namespace fs = std::filesystem;
using hoverguard::fuzz::Broken;

constexpr long kRuns = 2;

hoverguard::BatchOptions Options(const std::string& out_dir) {
  hoverguard::BatchOptions o;
  o.mission_path = hoverguard::fuzz::SourceDir() + "/tests/batch/data/oracle_wall.yaml";
  o.runs = kRuns;
  o.jobs = 1;
  o.seed = 7;
  o.out_dir = out_dir;
  o.fly = [](const hoverguard::MissionConfig& m, const hoverguard::WorldModel&) {
    hoverguard::MissionResult r;  // a completed, collision-free run without telemetry
    r.mission = m.name;
    r.seed = m.seed;
    r.duration = m.duration;
    r.min_clearance_m = 1.0;
    return r;
  };
  return o;
}

// A directory holding batch.json of the fuzzed batch, written once by a real (stand-in) batch.
const std::string& ManifestDir() {
  static const std::string dir = [] {
    const std::string d = hoverguard::fuzz::ScratchDir() + "/template";
    fs::remove_all(d);
    hoverguard::RunBatch(Options(d));
    return d;
  }();
  return dir;
}

void Fresh(const std::string& dir, const std::uint8_t* data, std::size_t size) {
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::copy_file(ManifestDir() + "/batch.json", dir + "/batch.json");
  hoverguard::fuzz::WriteBytes(dir + "/runs.jsonl", data, size);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool quiet = [] { spdlog::set_level(spdlog::level::off); return true; }();
  (void)quiet;
  const std::string scratch = hoverguard::fuzz::ScratchDir();
  const std::string shard = scratch + "/shard";
  const std::string journal = shard + "/runs.jsonl";

  // 1. Resume's reading: the torn tail cut, the runs kept.
  Fresh(shard, data, size);
  try {
    hoverguard::JournalLoad loaded;
    {
      hoverguard::RunsJournal opened(journal, /*resume=*/true);
      loaded = opened.loaded();
    }
    const hoverguard::JournalLoad again = hoverguard::ReadJournal(journal);
    if (again.torn_tail) Broken("a torn tail survived RunsJournal(resume = true)");
    if (again.lines != loaded.lines) Broken("reading the resumed journal again found other runs");
  } catch (const std::runtime_error&) {
  }

  // 2. --resume of the batch over this journal.
  Fresh(shard, data, size);
  try {
    hoverguard::BatchOptions o = Options(shard);
    o.resume = true;
    const hoverguard::BatchResult result = hoverguard::RunBatch(o);
    if (static_cast<long>(result.runs.size()) != kRuns) Broken("a resumed batch without all its runs");
  } catch (const std::runtime_error&) {
  } catch (const std::invalid_argument&) {
  }

  // 3. merge with this journal as the batch's one shard.
  Fresh(shard, data, size);
  const std::string merged = scratch + "/merged";
  fs::remove_all(merged);
  try {
    const hoverguard::MergeResult result = hoverguard::MergeShards({shard}, merged);
    if (result.runs != kRuns) Broken("a merged batch without all its runs");
  } catch (const std::runtime_error&) {
  }
  return 0;
}
