#include "src/report/run_replay.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "src/output/atomic_file.h"
#include "src/report/replay_page.h"
#include "src/report/run_figures.h"

namespace hoverguard {

RecordedRun FlyRecorded(const MissionConfig& mission, const WorldModel& world) {
  RecordedRun run;
  ReplayRecorder recorder(&run.recording);
  MissionRunOptions options;
  options.observers.push_back(&recorder);
  run.result = RunMission(mission, world, options);
  return run;
}

void WriteRunReplay(const std::string& dir, const MissionConfig& mission,
                    const MissionResult& result, const WorldModel& world,
                    const ReplayRecording& recording, const ReplayDocumentOptions& options) {
  WriteReplay(dir, ReplayDocumentJson(mission, result, world, recording, options));
  WriteRunFigures(dir, mission, result, world, recording);
}

ReplayCounts RebuildReplayPage(const std::string& dir) {
  const std::string path = (std::filesystem::path(dir) / "replay.json").string();
  std::error_code error;
  if (!std::filesystem::is_directory(dir, error)) {
    throw std::invalid_argument(dir + ": not a directory (expected a run directory written by "
                                "`hoverguard run --replay`)");
  }
  if (!std::filesystem::is_regular_file(path, error)) {
    throw std::invalid_argument(path + ": missing (the run was not flown with --replay)");
  }
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  if (!in && !in.eof()) throw std::invalid_argument(path + ": cannot be read");
  const ReplayCounts counts = CheckReplayDocument(text.str(), path);
  WriteFileAtomically((std::filesystem::path(dir) / "replay.html").string(),
                      ReplayPageHtml(text.str()));
  return counts;
}

}  // namespace hoverguard
