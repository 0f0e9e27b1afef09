#pragma once
// `hoverguard sweep MISSION --runs N --out DIR [--vary FIELD=VALUES]...` (README, "Safety
// envelopes"): every cell of the grid (sweep_grid.h) flown as a paired batch of N runs per law,
// with the batch's machinery (batch_runner.h FlyBatchRun, runs_journal.h, batch_summary.h).
// Run (cell c, index i, law L) is FlyBatchRun(CellMission(base, grid, c), S, {i, L}): its draws
// depend on (S, i) only, so run i of every cell flies the same world seed, start, goal and noise.
// Runs are spread over a TBB arena of --jobs threads; their numbers never depend on it.
//
// DIR holds
//   sweep.json    the manifest: mission file and content hash, the --vary texts, seed, runs, laws,
//                 the grid (fields and values), shard K/M; --resume and merging compare it;
//   runs.jsonl    one line per finished run, the batch's line (batch_runner.h) with "cell" (its
//                 grid cell), "swept" (the cell's values, field -> value) and "attribution": null
//                 unless the run collided; then {"oracle_collided": bool, "failed": "control" |
//                 "perception"}: a run flown with lidar perception that collided is flown again
//                 with oracle perception (the same draws): still colliding, the law/control
//                 failed; not, the perception did. A collision with oracle perception is the
//                 control's. Keyed by (cell, index, law); --resume redoes the missing (or torn)
//                 runs;
//   envelope.csv, envelope.json, envelope.png: envelope_table.h, written when every run of the
//                 shard is done (then SweepOptions::report, the hook for a report.html).
// Sharding: shard K/M flies the indices i with i % M == K - 1 of every cell (a pair of cells'
// run i is never split); MergeSweepShards combines the shards.

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "src/batch/batch_runner.h"
#include "src/batch/sweep_grid.h"

namespace hoverguard {

struct SweepPlan;

struct SweepOptions {
  std::string mission_path;
  std::vector<std::string> vary;  // --vary texts, in order
  long runs = 0;                  // >= 1 per cell and law (before sharding)
  int jobs = 1;
  std::uint64_t seed = 1;
  std::string out_dir;
  bool resume = false;
  int shard_index = 1, shard_count = 1;
  bool force = false;             // allow more than kMaxSweepRuns runs
  bool attribute = true;          // re-fly collided lidar runs with oracle perception
  int bootstrap = 1000;           // >= 1 bootstrap refits per critical speed
  FlyFunction fly;                // empty: RunMission (tests inject a fake)
  // Called once the envelope files are written, with these options, the plan, envelope.json's
  // text and every run's line: the hook for DIR/report.html (src/report/sweep_replays.h; empty:
  // none is written).
  std::function<void(const SweepOptions& options, const SweepPlan& plan,
                     const std::string& envelope_json, const std::map<RunKey, std::string>& lines)>
      report;
  void Validate() const;          // throws SweepInputError naming the option
};

inline constexpr long kMaxSweepRuns = 1000000;

// What the sweep of `options` flies: the mission without its sweep section, the grid, each cell's
// mission and v_lim. Throws SweepInputError (or MissionLoadError) before anything is written.
struct SweepPlan {
  MissionConfig base;
  SweepGrid grid;
  std::vector<MissionConfig> cells;        // CellMission of each cell
  std::vector<std::optional<std::string>> world_yaml;  // CellWorldYaml of each cell
  std::vector<double> v_lim_mps;           // MaxSafeStickSpeed of each cell's mission
  long total_runs = 0;                     // cells x runs x laws (before sharding)
};
SweepPlan PlanSweep(const SweepOptions& options);

// The world that `run`, a mission of cell `cell` (MissionForBatchRun(plan.cells[cell], ...)),
// flies in: the cell's world text when the sweep changes it (density, count), else its mission's
// world file, generated with the run's world seed. Throws WorldLoadError.
WorldModel LoadSweepCellWorld(const SweepPlan& plan, long cell, const MissionConfig& run);

struct SweepProgress {
  long done = 0, total = 0, collisions = 0, failures = 0;
  double elapsed_s = 0.0;
};

struct SweepResult {
  SweepPlan plan;
  long runs = 0, resumed = 0, torn_lines = 0, collisions = 0, failures = 0;
  std::string envelope_csv, envelope_json, critical_text;
  double wall_s = 0.0, cpu_s = 0.0;
  long runs_flown = 0;  // not resumed (attribution re-flights not counted)
};

// Throws SweepInputError / MissionLoadError for bad input (nothing written), std::runtime_error
// for an output directory that cannot be used.
SweepResult RunSweep(const SweepOptions& options,
                     const std::function<void(const SweepProgress&)>& progress = {});

// The shards of one sweep (each --shard K/M's DIR) combined into out_dir (new or empty): its
// runs.jsonl by key, sweep.json as shard 1/1, the envelope files. Throws std::runtime_error for
// shards of different sweeps, a missing or repeated shard, or a shard with missing runs.
// `report`: as SweepOptions::report.
SweepResult MergeSweepShards(const std::vector<std::string>& shard_dirs, const std::string& out_dir,
                             int bootstrap = 1000,
                             const decltype(SweepOptions::report)& report = {});

}  // namespace hoverguard
