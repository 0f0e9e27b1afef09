#pragma once
// Runs of a batch's or a sweep's journal re-flown alone with the replay recorder, for their
// reports (batch_replays.h, sweep_replays.h). A replay is a single-threaded run whose numbers do
// not depend on the thread, so the files are the same whatever `jobs`.

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "src/mission/mission_config.h"
#include "src/mission/mission_runner.h"
#include "src/world/world_model.h"

namespace hoverguard {

// replay(k) for k in [0, tasks) on min(tasks, jobs) threads, each once; the first exception (by k)
// is rethrown after every thread has joined. Returns the replays' non-empty ReplayMismatch texts,
// in the order of k.
std::vector<std::string> RunReplayTasks(std::size_t tasks, int jobs,
                                        const std::function<std::string(std::size_t)>& replay);

// Flies `mission` in `world` with the recorder (run_replay.h FlyRecorded) and writes DIR
// (created): WriteRunReplay's files and summary.json. Throws as those.
MissionResult FlyAndWriteReplay(const std::string& dir, const MissionConfig& mission,
                                const WorldModel& world);

// Empty when the re-flown `result` agrees with the run's journal `line` in collided and
// min_clearance_m (bit for bit: a run is deterministic), else a message naming `name`.
std::string ReplayMismatch(const std::string& name, const nlohmann::json& line,
                           const MissionResult& result);

}  // namespace hoverguard
