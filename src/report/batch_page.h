#pragma once
// DIR/report.html of a batch: one self-contained page (no server, no network) with the collision
// rate per group (perception mode, law) and its 95 % Wilson interval
// (src/batch/batch_statistics.h), a histogram of the runs' minimum clearance, a scatter of the
// largest speed against the minimum clearance, the runs' table (sortable by any column) and
// links to the replays written beside it. Its script (src/report/assets/report.js) writes a
// self-test JSON into <pre id="hg-selftest"> like the replay page's.

#include <string>
#include <vector>

namespace hoverguard {

struct BatchReplayLink {
  long index = 0;
  std::string law;
  std::string reason;  // "collided" or "lowest clearance"
  std::string href;    // relative to report.html
};

// The runs worth a replay, from the batch's runs.jsonl lines: every collided run (in the lines'
// order), then the `lowest` runs of smallest min_clearance_m among the others that completed
// (ties by index, then law). Throws std::invalid_argument for a line that is not a run's JSON.
std::vector<BatchReplayLink> SelectRunsToReplay(const std::vector<std::string>& lines,
                                                std::size_t lowest = 5);

// One row per run group (perception mode, law).
struct BatchGroup {
  std::string perception, law;
  long runs = 0, collisions = 0, failures = 0;
  double rate = 0, lower = 0, upper = 0;  // collision rate and its 95 % Wilson interval
};
std::vector<BatchGroup> GroupRuns(const std::vector<std::string>& lines);

// The page. `title`: what the batch flew (mission, seed).
std::string BatchPageHtml(const std::string& title, const std::vector<std::string>& lines,
                          const std::vector<BatchReplayLink>& replays);

}  // namespace hoverguard
