#pragma once
// `hoverguard merge DIR... --out OUT`: the shards of one batch (`hoverguard batch --shard K/M`,
// one directory each) combined into OUT as if the batch had run at once: OUT/runs.jsonl (every
// run, by index, then law in the batch's order), OUT/batch.json (shard 1/1) and OUT/summary.json,
// equal to a single-machine run's except for its `timing` block (the shards' wall and CPU times
// are summed). Shards written before laws existed (no "laws" in batch.json, no "law" in their
// lines) merge as batches of the one law "hua" (runs_journal.h).

#include <string>
#include <vector>

namespace hoverguard {

struct MergeResult {
  long runs = 0, collisions = 0, failures = 0;  // failures: runs with a non-null "failure"
  std::string summary_json;
};

// Throws std::runtime_error, before writing anything, for: no directory, a directory that is not
// a batch, shards of different batches (mission content, seed, runs, laws or shard count), a shard
// given twice or missing, a shard with missing or torn runs (a missing law of an index counts;
// finish it with --resume), or an OUT that exists and is not empty.
MergeResult MergeShards(const std::vector<std::string>& shard_dirs, const std::string& out_dir);

}  // namespace hoverguard
