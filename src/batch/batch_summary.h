#pragma once
// DIR/summary.json of a batch, from its runs.jsonl lines: runs, collisions and failures with
// their rates and Wilson 95% intervals, clearance percentiles (min, p1, p5, p50), goal, intent,
// intervention, tilt, goal_status (runs per reached, collided, stuck, timeout, failed, no_goal:
// src/mission/goal_status.h; lines without one are not counted), stuck (rate with its Wilson
// interval, over the completed runs with a goal:
// run_metrics.h), RMS jerk, avoidance-extreme and perception statistics — for `all` runs, the
// same `by_perception_mode` and `by_law` — and the collided and the failed runs with their replay
// commands. The metric statistics are over the runs that completed (a failed run's numbers
// describe a diverged simulation); counts and rates are over all runs. A statistic with no
// samples is null, with "samples": 0. Everything but the `timing` block depends only on the runs,
// so one batch and its merged shards agree.
//
// `laws` lists the batch's laws in order; by_law[L] for every law after the first also holds
// "paired": the comparison with the first law (the reference R) over the indices flown with both:
//   pairs, both_collided, neither_collided, only_reference_collided (b: R collided, L did not),
//   only_this_collided (c), collision_rate_difference (c - b) / pairs (L's rate minus R's), and
//   mcnemar_exact_p, the exact two-sided McNemar p-value of (b, c) (batch_statistics.h).
// A failed run counts by its "collided" (a run that diverged before touching anything did not
// collide). The first law's "paired" is null.

#include <cstdint>
#include <string>
#include <vector>

namespace hoverguard {

struct BatchTiming {
  double wall_s = 0.0, cpu_s = 0.0;  // of the invocation(s) that ran the runs
  long runs_run = 0;                 // runs flown by them (not resumed)
  double peak_rss_mb = 0.0;
};

// "run MISSION --law L --batch-seed S --run-index I": the arguments of `hoverguard run` that
// replay run I of the batch, flown with law L, bit for bit.
std::string ReplayArguments(const std::string& mission, std::uint64_t seed, long index,
                            const std::string& law);

// `run_lines` in any order (they are sorted by index, then law in `laws` order); a line without
// "law" is law kLawOfLinesWithoutLaw's (runs_journal.h). Throws std::runtime_error for a line
// that is not a run summary, or that flew a law not in `laws`, and std::invalid_argument for an
// empty `laws`.
std::string BatchSummaryJson(const std::vector<std::string>& run_lines, const std::string& mission,
                             std::uint64_t seed, long runs_expected,
                             const std::vector<std::string>& laws, const BatchTiming& timing);

// Throws std::runtime_error "JOURNAL: run I (law L): its line is not a complete run record: ..."
// when `line` (a runs.jsonl line of that key) lacks a field BatchSummaryJson reads or holds one
// of the wrong type: --resume and merge check every line they take from a journal, so that a
// hand-edited or damaged journal is refused as bad input (found by tests/fuzz/).
void RequireRunRecord(const std::string& journal, long index, const std::string& law,
                      const std::string& line);

// The by_law table of a summary (BatchSummaryJson's text) for the terminal: one row per law with
// runs, collisions and the rate's Wilson interval, failures, clearance p5/p50, goal rate, median
// time to goal, mean intent RMS, intervention share and RMS jerk, the largest max tilt, stuck rate,
// and for the laws after the first the discordant pairs and McNemar's p against it.
std::string ByLawTable(const std::string& summary_json);

}  // namespace hoverguard
