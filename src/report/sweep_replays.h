#pragma once
// A sweep's report and replays: the first collision on every curve of the envelope
// (SelectSweepRunsToReplay, sweep_page.h) re-flown alone with the replay recorder (deterministic:
// run (cell c, index i, law L) is MissionForBatchRun(plan.cells[c], S, i, L) in
// LoadSweepCellWorld(plan, c, ...), src/batch/sweep_runner.h), each written to
// DIR/replays/cell_<c>_run_<i>_<law>/ (replay.json, replay.html, the PNG figures, summary.json),
// then DIR/report.html (sweep_page.h) linking them. The replays fly on options.jobs threads.

#include <map>
#include <string>
#include <vector>

#include "src/batch/sweep_runner.h"
#include "src/report/sweep_page.h"

namespace hoverguard {

struct SweepReportOutcome {
  std::string report_path;               // DIR/report.html
  std::vector<SweepReplayLink> replays;  // as written, href relative to DIR
  // Replays whose re-flown summary differs from the sweep's line in collided or
  // min_clearance_m (expected none: a run is deterministic); each names the run.
  std::vector<std::string> mismatches;
};

// Throws std::runtime_error naming a file it cannot write.
SweepReportOutcome WriteSweepReport(const SweepOptions& options, const SweepPlan& plan,
                                    const std::string& envelope_json,
                                    const std::map<RunKey, std::string>& lines);

}  // namespace hoverguard
