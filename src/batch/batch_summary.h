#pragma once
// DIR/summary.json of a batch, from its runs.jsonl lines: runs, collisions and failures with
// their rates and Wilson 95% intervals, clearance percentiles (min, p1, p5, p50), goal, intent,
// intervention, tilt, avoidance-extreme and perception statistics, the same by perception mode,
// and the collided and the failed runs with their replay commands. The metric statistics are over
// the runs that completed (a failed run's numbers describe a diverged simulation); counts and
// rates are over all runs. A statistic with no samples is null, with "samples": 0. Everything but
// the `timing` block depends only on the runs, so one batch and its merged shards agree.

#include <cstdint>
#include <string>
#include <vector>

namespace hoverguard {

struct BatchTiming {
  double wall_s = 0.0, cpu_s = 0.0;  // of the invocation(s) that ran the runs
  long runs_run = 0;                 // runs flown by them (not resumed)
  double peak_rss_mb = 0.0;
};

// "run MISSION --batch-seed S --run-index I": the arguments of `hoverguard run` that replay run I
// of the batch bit for bit.
std::string ReplayArguments(const std::string& mission, std::uint64_t seed, long index);

// `run_lines` in any order (they are sorted by index). Throws std::runtime_error for a line
// that is not a run summary.
std::string BatchSummaryJson(const std::vector<std::string>& run_lines, const std::string& mission,
                             std::uint64_t seed, long runs_expected, const BatchTiming& timing);

}  // namespace hoverguard
