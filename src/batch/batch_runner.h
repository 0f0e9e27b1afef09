#pragma once
// `hoverguard batch`: N runs of one mission, varied as its `batch:` section says
// (src/mission/mission_variation.h), in parallel on a TBB arena of J threads, one run per task,
// each run single-threaded. Run i's numbers depend on (mission, batch seed, i, law) only — never
// on J or on the sharding — so a batch split into shards and merged equals the batch run at once.
//
// Paired comparison of laws: with `batch.laws: [A, B, ...]` every run index i is flown once per
// law, each from MissionForBatchRun(mission, S, i, law): MissionForRun's draws (seed, world seed,
// start, goal, stick, wind, noise, perception mode) depend on (S, i) only, so the runs of index i
// differ only in avoidance.law. Without batch.laws the one law is the mission's avoidance.law.
// A shard holds every law of its indices (pairs are never split across shards).
//
// The output directory holds
//   batch.json    the manifest: mission file and its content hash, seed, runs, laws, shard K/M;
//   runs.jsonl    one line per finished run: "index", "law", then the run's summary fields of
//                 `hoverguard run`, then "world_seed", "drawn" (the values run i flew with:
//                 seed, world_seed, start_position_m, start_yaw_deg, goal_position_m,
//                 pilot_speed_mps, wind_mps, lidar_range_sigma_m, lidar_dropout_probability,
//                 perception_mode, law; null when the run's varied mission was refused), and
//                 the telemetry measures of run_metrics.h ("stuck",
//                 "stuck_time_s", null without a goal; "rms_jerk_mps3"); appended, flushed and
//                 fsynced as each run finishes, so a killed batch loses no finished run; --resume
//                 redoes only the missing (or torn) runs, keyed by (index, law).
//                 A failed run (diverged, bound_violated, exception; also a run whose mission or
//                 world could not be set up: kind "exception", message "setup: ...") is a line
//                 like any other, with its `failure`: the batch goes on;
//   summary.json  the batch's statistics (batch_summary.h), written when every run is done.
// Without --resume an existing non-empty directory is refused, not overwritten.

#include <cstdint>
#include <functional>
#include <list>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "src/batch/runs_journal.h"
#include "src/mission/mission_config.h"
#include "src/mission/mission_runner.h"
#include "src/world/world_model.h"

namespace hoverguard {

// How a batch flies one run; RunMission unless BatchOptions::fly replaces it.
using FlyFunction = std::function<MissionResult(const MissionConfig&, const WorldModel&)>;

// How a run whose world the batch varies (batch.world_seed) gets it; empty: LoadWorld of
// mission.world_file with mission.world_seed. The sweep replaces it (its cells vary the world
// file's content: src/batch/sweep_grid.h).
using WorldLoadFunction = std::function<WorldModel(const MissionConfig&)>;

// The prepared worlds (mission_runner.h PreparedWorld: ground truth, Embree scene) of a batch or
// a sweep, shared read-only by the runs that fly the same world: keyed by a text naming the world
// (its file or content, and its world seed), the `capacity` most recently asked for kept (a world
// still being flown stays alive with its runs). Thread-safe: runs asking for a world another run
// is preparing wait for it; a world whose preparation throws is not kept (the next run retries).
class PreparedWorldCache {
 public:
  explicit PreparedWorldCache(std::size_t capacity);  // >= 1
  std::shared_ptr<const PreparedWorld> Get(
      const std::string& key, const std::function<std::shared_ptr<const WorldModel>()>& load);
  long built() const;  // preparations that succeeded (tests)

 private:
  struct Entry {
    std::once_flag once;
    std::shared_ptr<const PreparedWorld> prepared;
  };
  std::size_t capacity_;
  mutable std::mutex mutex_;
  std::list<std::string> recent_;  // keys, most recently asked for first
  std::map<std::string, std::shared_ptr<Entry>> entries_;
  long built_ = 0;
};

// Where a batch's runs get their worlds. With the default flight (RunMission) each world is
// prepared once and shared through `cache` (null: prepared per run); a test's FlyFunction gets the
// WorldModel.
struct BatchWorlds {
  const WorldModel* shared = nullptr;  // every run's world (no batch.world_seed), or null
  WorldLoadFunction load;              // else a run's world; empty: LoadWorld of mission.world_file
  // Names the world the runs' loader reads (its file, or a sweep cell's world text): with the
  // run's world seed, the cache key of a loaded world.
  std::string key;
  PreparedWorldCache* cache = nullptr;
};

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
  std::optional<std::string> law;  // --law: every run flies this law (replaces avoidance.law and
                                   // batch.laws); "" is refused
  FlyFunction fly;  // empty: RunMission. Tests inject a fake (laws not registered yet, chosen outcomes)
  // Throws std::invalid_argument naming the option ("--runs = 0: must be >= 1").
  void Validate() const;
};

// Parses "K/M" (1 <= K <= M); throws std::invalid_argument naming --shard and the text.
void ParseShard(const std::string& text, int* index, int* count);

// The mission as `--law LAW` flies it: that law alone (avoidance.law, batch.laws = {LAW}, the
// mission's parameters for another law dropped, as `hoverguard run --law`); unchanged for "".
MissionConfig WithLawOverride(MissionConfig mission, const std::string& law);

// The laws a batch flies every index with, in order: base.batch.laws, or {base.avoidance.law}.
std::vector<std::string> BatchLaws(const MissionConfig& base);

// Run `index` of the batch flown with `law`: MissionForRun(base, batch_seed, index) with
// avoidance.law = law, nothing else changed. Throws as MissionForRun.
MissionConfig MissionForBatchRun(const MissionConfig& base, std::uint64_t batch_seed, long index,
                                 const std::string& law);

struct BatchRun {
  long index = 0;
  std::string law;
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
  std::vector<std::string> laws;  // BatchLaws(mission)
  std::vector<BatchRun> runs;     // every run of this shard, by index, then law in `laws` order
  std::vector<RunKey> collided;   // (index, law) of the collided runs, in the order of `runs`
  std::vector<RunKey> failed;     // of the failed runs
  long resumed = 0;               // runs taken from an existing runs.jsonl
  long torn_lines = 0;            // a torn last line found (and its run redone)
  std::string summary_json;       // what summary.json holds
  double wall_s = 0.0, cpu_s = 0.0;
  double peak_rss_mb = 0.0;
};

// The command that replays run (index, law) alone, bit for bit, into DIR/replay_<index>, or
// DIR/replay_<index>_<law> when the batch flies several laws.
std::string ReplayCommand(const BatchOptions& options, const RunKey& run, bool several_laws = false);

// Flies run `run` (its index and law; run.cell is not read) of the batch made from `base` with
// seed `batch_seed`, as RunBatch does, and returns its runs.jsonl line: on worlds.shared when
// not null, else on worlds.load(mission) (or the mission's own world when it is empty).
// `fly` empty: RunMission. A run that fails, or whose mission or world is refused, is a line with
// its "failure", never thrown. For callers that schedule runs themselves (the sweep,
// src/batch/sweep_runner.h).
std::string FlyBatchRun(const MissionConfig& base, std::uint64_t batch_seed, const RunKey& run,
                        const BatchWorlds& worlds, const FlyFunction& fly, bool* collided,
                        bool* failed);

// Whether a runs.jsonl line is a failed run ("failure" not null, or "completed" false).
bool RunLineFailed(const std::string& line);

// Runs the batch. `progress` (may be empty) is called after every finished run, from one thread
// at a time. Throws std::invalid_argument for bad options or a bad mission — CheckMissionRunnable
// of every law in every perception mode the batch cycles through (nothing written) —
// std::runtime_error for an output directory that cannot be used. A run that fails is recorded,
// never thrown.
BatchResult RunBatch(const BatchOptions& options,
                     const std::function<void(const BatchProgress&)>& progress = {});

}  // namespace hoverguard
