#include "src/batch/batch_merge.h"

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "src/batch/batch_manifest.h"
#include "src/batch/batch_summary.h"
#include "src/batch/runs_journal.h"
#include "src/output/atomic_file.h"

namespace hoverguard {
namespace fs = std::filesystem;

MergeResult MergeShards(const std::vector<std::string>& shard_dirs, const std::string& out_dir) {
  if (shard_dirs.empty()) throw std::runtime_error("merge: no shard directory given");
  std::vector<BatchManifest> manifests;
  for (const std::string& dir : shard_dirs) {
    manifests.push_back(ReadManifest((fs::path(dir) / "batch.json").string()));
  }
  const BatchManifest& first = manifests.front();
  std::set<int> shards;
  for (std::size_t i = 0; i < manifests.size(); ++i) {
    if (!manifests[i].SameBatchAs(first)) {
      throw std::runtime_error("merge: " + shard_dirs[i] + " holds another batch than " +
                               shard_dirs[0] + " (" + manifests[i].Difference(first) + ")");
    }
    if (!shards.insert(manifests[i].shard_index).second) {
      throw std::runtime_error("merge: shard " + std::to_string(manifests[i].shard_index) + "/" +
                               std::to_string(first.shard_count) + " given twice (" +
                               shard_dirs[i] + ")");
    }
  }
  for (int k = 1; k <= first.shard_count; ++k) {
    if (!shards.count(k)) {
      throw std::runtime_error("merge: shard " + std::to_string(k) + "/" +
                               std::to_string(first.shard_count) + " is missing");
    }
  }
  std::map<RunKey, std::string> runs;
  BatchTiming timing;
  for (std::size_t i = 0; i < shard_dirs.size(); ++i) {
    const std::string journal = (fs::path(shard_dirs[i]) / "runs.jsonl").string();
    const JournalLoad load = ReadJournal(journal);
    const BatchManifest& m = manifests[i];
    long expected = 0;
    for (long r = m.shard_index - 1; r < m.runs; r += m.shard_count) {
      for (const std::string& law : m.laws) {
        ++expected;
        if (!load.lines.count({r, law})) {
          throw std::runtime_error("merge: " + journal + " lacks run " + std::to_string(r) +
                                   " with law " + law +
                                   (load.torn_tail ? " (its last line is torn)" : "") +
                                   ": finish the shard with --resume");
        }
      }
    }
    if (static_cast<long>(load.lines.size()) != expected) {
      throw std::runtime_error("merge: " + journal + " holds runs of other shards or laws");
    }
    for (const auto& [key, line] : load.lines) {
      RequireRunRecord(journal, key.index, key.law, line);
      runs[key] = line;
    }
    // The shards' own timing, summed.
    std::ifstream summary((fs::path(shard_dirs[i]) / "summary.json").string());
    if (summary) {
      const nlohmann::json s = nlohmann::json::parse(summary, nullptr, false);
      if (s.is_object() && s.contains("timing")) {
        const nlohmann::json& t = s["timing"];
        timing.wall_s += t.value("wall_s", 0.0);
        timing.cpu_s += t.value("cpu_s", 0.0);
        timing.runs_run += t.value("runs_run", 0L);
        timing.peak_rss_mb = std::max(timing.peak_rss_mb, t.value("peak_rss_mb", 0.0));
      }
    }
  }

  std::error_code error;
  if (fs::exists(out_dir, error) && !fs::is_empty(out_dir, error)) {
    throw std::runtime_error("merge: --out " + out_dir + ": not empty");
  }
  fs::create_directories(out_dir, error);
  if (error) throw std::runtime_error("merge: --out " + out_dir + ": " + error.message());

  std::vector<std::string> lines;  // by index, then law in the batch's order (as a batch writes
  std::string text;                // its summary; the journal's own order is the finishing order)
  for (long r = 0; r < first.runs; ++r) {
    for (const std::string& law : first.laws) {
      const std::string& line = runs.at({r, law});
      lines.push_back(line);
      text += line + "\n";
    }
  }
  BatchManifest merged = first;
  merged.shard_index = merged.shard_count = 1;
  MergeResult result;
  result.runs = static_cast<long>(lines.size());
  result.summary_json = BatchSummaryJson(lines, first.mission_path, first.seed,
                                         first.runs * static_cast<long>(first.laws.size()),
                                         first.laws, timing);
  for (const std::string& line : lines) {
    const nlohmann::json run = nlohmann::json::parse(line);
    result.collisions += run["collided"].get<bool>();
    const auto failure = run.find("failure");
    result.failures += (failure != run.end() && !failure->is_null()) || !run.value("completed", true);
  }
  WriteFileAtomically((fs::path(out_dir) / "runs.jsonl").string(), text);
  WriteManifest((fs::path(out_dir) / "batch.json").string(), merged);
  WriteFileAtomically((fs::path(out_dir) / "summary.json").string(), result.summary_json + "\n");
  return result;
}

}  // namespace hoverguard
