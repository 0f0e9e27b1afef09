#pragma once
// `hoverguard batch`: N runs of one mission, varied as its `batch:` section says
// (src/mission/mission_variation.h), in parallel on a TBB arena of J threads, one run per task,
// each run single-threaded. Run i's numbers depend on (mission, batch seed, i) only — never on J
// or on the sharding — so a batch split into shards and merged equals the batch run at once.
//
// The output directory holds
//   batch.json    the manifest: mission file and its content hash, seed, runs, shard K/M;
//   runs.jsonl    one line per finished run (index, seed, then the run's summary fields of
//                 `hoverguard run`), appended, flushed and fsynced as each run finishes, so a killed
//                 batch loses no finished run; --resume redoes only the missing (or torn) runs.
//                 A failed run (diverged, bound_violated, exception; also a run whose mission or
//                 world could not be set up: kind "exception", message "setup: ...") is a line
//                 like any other, with its `failure`: the batch goes on;
//   summary.json  the batch's statistics (batch_summary.h), written when every run is done.
// Without --resume an existing non-empty directory is refused, not overwritten.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace hoverguard {

struct BatchOptions {
  std::string mission_path;
  long runs = 0;              // > 0: runs 0 .. runs-1 (before sharding)
  int jobs = 1;               // >= 1 worker threads
  std::uint64_t seed = 1;     // the batch seed S: run i's seed is DeriveSeed(S, i)
  std::string out_dir;
  bool resume = false;
  int shard_index = 1;        // K in [1, M]: this shard runs the i with i % M == K - 1
  int shard_count = 1;        // M >= 1
  std::string hoverguard_binary = "hoverguard";  // for the printed replay commands
  // Throws std::invalid_argument naming the option ("--runs = 0: must be >= 1").
  void Validate() const;
};

// Parses "K/M" (1 <= K <= M); throws std::invalid_argument naming --shard and the text.
void ParseShard(const std::string& text, int* index, int* count);

struct BatchRun {
  long index = 0;
  std::uint64_t seed = 0;
  bool collided = false;
  bool failed = false;  // the run failed (its line's "failure" is not null; mission_runner.h)
  std::string line;  // its runs.jsonl line
};

struct BatchProgress {
  long done = 0, total = 0, collisions = 0, failures = 0;
  double elapsed_s = 0.0;
};

struct BatchResult {
  std::vector<BatchRun> runs;     // every run of this shard, by index
  std::vector<long> collided;     // indices
  std::vector<long> failed;       // indices of the failed runs
  long resumed = 0;               // runs taken from an existing runs.jsonl
  long torn_lines = 0;            // a torn last line found (and its run redone)
  std::string summary_json;       // what summary.json holds
  double wall_s = 0.0, cpu_s = 0.0;
  double peak_rss_mb = 0.0;
};

// The command that replays run `index` alone, bit for bit.
std::string ReplayCommand(const BatchOptions& options, long index);

// Runs the batch. `progress` (may be empty) is called after every finished run, from one thread
// at a time. Throws std::invalid_argument for bad options or a bad mission (nothing written),
// std::runtime_error for an output directory that cannot be used. A run that fails is recorded,
// never thrown.
BatchResult RunBatch(const BatchOptions& options,
                     const std::function<void(const BatchProgress&)>& progress = {});

}  // namespace hoverguard
