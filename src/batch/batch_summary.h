#pragma once
// DIR/summary.json of a batch, from its runs.jsonl lines: runs, collisions and the collision rate
// with its Wilson 95% interval, clearance percentiles (min, p1, p5, p50), goal, intent and
// intervention statistics, the same by perception mode, and the collided runs. Everything but
// the `timing` block depends only on the runs, so one batch and its merged shards agree.

#include <string>
#include <vector>

namespace hoverguard {

struct BatchTiming {
  double wall_s = 0.0, cpu_s = 0.0;  // of the invocation(s) that ran the runs
  long runs_run = 0;                 // runs flown by them (not resumed)
  double peak_rss_mb = 0.0;
};

// `run_lines` in any order (they are sorted by index). Throws std::runtime_error for a line
// that is not a run summary.
std::string BatchSummaryJson(const std::vector<std::string>& run_lines, const std::string& mission,
                             std::uint64_t seed, long runs_expected, const BatchTiming& timing);

}  // namespace hoverguard
