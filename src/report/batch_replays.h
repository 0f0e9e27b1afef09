#pragma once
// A batch's report and replays: every collided run and the five lowest-clearance ones re-flown
// alone with the replay recorder (deterministic: run (i, law) is MissionForBatchRun of the
// batch's mission, seed and index, src/batch/batch_runner.h), each written to
// DIR/replays/run_<index>_<law>/ (replay.json, replay.html, the PNG figures, summary.json),
// then DIR/report.html (batch_page.h) linking them. The replays fly on options.jobs threads.

#include <string>
#include <vector>

#include "src/batch/batch_runner.h"
#include "src/report/batch_page.h"

namespace hoverguard {

struct BatchReportOutcome {
  std::string report_path;              // DIR/report.html
  std::vector<BatchReplayLink> replays;  // as written, href relative to DIR
  // Replays whose re-flown summary differs from the batch's line in collided or
  // min_clearance_m (expected none: a run is deterministic); each names the run.
  std::vector<std::string> mismatches;
};

// Throws std::runtime_error naming a file it cannot write, std::invalid_argument for a mission
// that cannot be loaded again.
BatchReportOutcome WriteBatchReport(const BatchOptions& options,
                                    const std::vector<std::string>& run_lines);

}  // namespace hoverguard
