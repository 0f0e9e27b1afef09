#pragma once
// One run flown with the replay recorder (replay_recorder.h), and its replay written: the
// outputs of `hoverguard run --replay`, `hoverguard replay` and a batch's replays.

#include <string>

#include "src/mission/mission_config.h"
#include "src/mission/mission_runner.h"
#include "src/report/replay_document.h"
#include "src/report/replay_recorder.h"
#include "src/world/world_model.h"

namespace hoverguard {

struct RecordedRun {
  MissionResult result;
  ReplayRecording recording;
};

// RunMission with the telemetry and a ReplayRecorder among the observers (throws as RunMission).
RecordedRun FlyRecorded(const MissionConfig& mission, const WorldModel& world);

// Writes DIR/replay.json, DIR/replay.html (replay_page.h), DIR/run_timeseries.png and
// DIR/run_map.png (run_figures.h). Throws std::runtime_error naming a file it cannot write.
void WriteRunReplay(const std::string& dir, const MissionConfig& mission,
                    const MissionResult& result, const WorldModel& world,
                    const ReplayRecording& recording, const ReplayDocumentOptions& options = {});

// `hoverguard replay DIR`: reads DIR/replay.json, checks it (CheckReplayDocument) and rewrites
// DIR/replay.html. Throws std::invalid_argument naming the file and what is wrong (missing,
// unreadable, truncated, malformed); returns what the document holds.
ReplayCounts RebuildReplayPage(const std::string& dir);

}  // namespace hoverguard
