#include "src/report/batch_replays.h"

#include <algorithm>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "src/mission/mission_loader.h"
#include "src/output/atomic_file.h"
#include "src/report/journal_replays.h"
#include "src/world/world_loader.h"

namespace hoverguard {

BatchReportOutcome WriteBatchReport(const BatchOptions& options,
                                    const std::vector<std::string>& run_lines) {
  namespace fs = std::filesystem;
  BatchReportOutcome outcome;
  const MissionConfig base =
      WithLawOverride(LoadMission(options.mission_path), options.law.value_or(""));
  std::map<std::pair<long, std::string>, nlohmann::json> line_of;
  for (const std::string& line : run_lines) {
    nlohmann::json run = nlohmann::json::parse(line);
    std::pair<long, std::string> key{run["index"].get<long>(), run["law"].get<std::string>()};
    line_of[std::move(key)] = std::move(run);
  }
  std::vector<BatchReplayLink> links = SelectRunsToReplay(run_lines);
  outcome.mismatches = RunReplayTasks(links.size(), options.jobs, [&](std::size_t k) {
    BatchReplayLink& link = links[k];
    const std::string name = "run_" + std::to_string(link.index) + "_" + link.law;
    const MissionConfig mission = MissionForBatchRun(base, options.seed, link.index, link.law);
    WorldLoadReport report;
    const WorldModel world = LoadWorld(mission.world_file, report, mission.world_seed);
    const MissionResult result =
        FlyAndWriteReplay((fs::path(options.out_dir) / "replays" / name).string(), mission, world);
    link.href = "replays/" + name + "/replay.html";
    return ReplayMismatch(name, line_of.at({link.index, link.law}), result);
  });
  outcome.replays = links;
  outcome.report_path = (fs::path(options.out_dir) / "report.html").string();
  WriteFileAtomically(outcome.report_path,
                      BatchPageHtml("batch of " + options.mission_path + ", seed " +
                                        std::to_string(options.seed) + ", " +
                                        std::to_string(run_lines.size()) + " runs",
                                    run_lines, outcome.replays));
  return outcome;
}

}  // namespace hoverguard
