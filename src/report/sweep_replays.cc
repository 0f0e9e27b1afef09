#include "src/report/sweep_replays.h"

#include <algorithm>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "src/output/atomic_file.h"
#include "src/report/journal_replays.h"

namespace hoverguard {

SweepReportOutcome WriteSweepReport(const SweepOptions& options, const SweepPlan& plan,
                                    const std::string& envelope_json,
                                    const std::map<RunKey, std::string>& lines) {
  namespace fs = std::filesystem;
  SweepReportOutcome outcome;
  std::vector<SweepReplayLink> links = SelectSweepRunsToReplay(plan.grid, lines);
  outcome.mismatches = RunReplayTasks(links.size(), options.jobs, [&](std::size_t k) {
    SweepReplayLink& link = links[k];
    const std::string name = "cell_" + std::to_string(link.cell) + "_run_" +
                             std::to_string(link.index) + "_" + link.law;
    const MissionConfig mission = MissionForBatchRun(
        plan.cells.at(static_cast<std::size_t>(link.cell)), options.seed, link.index, link.law);
    const WorldModel world = LoadSweepCellWorld(plan, link.cell, mission);
    const MissionResult result =
        FlyAndWriteReplay((fs::path(options.out_dir) / "replays" / name).string(), mission, world);
    link.href = "replays/" + name + "/replay.html";
    return ReplayMismatch(name, nlohmann::json::parse(lines.at({link.index, link.law, link.cell})),
                          result);
  });
  outcome.replays = links;
  outcome.report_path = (fs::path(options.out_dir) / "report.html").string();
  WriteFileAtomically(outcome.report_path,
                      SweepPageHtml("sweep of " + options.mission_path + ", seed " +
                                        std::to_string(options.seed) + ", " +
                                        std::to_string(options.runs) + " runs per cell and law",
                                    envelope_json, outcome.replays));
  return outcome;
}

}  // namespace hoverguard
