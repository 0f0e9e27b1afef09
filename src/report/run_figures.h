#pragma once
// The PNG figures of one run, for readers who do not open HTML (src/output/figure_writer.h):
//   DIR/run_timeseries.png  clearance (with the ground's and the other obstacles' apart), speed,
//                           |sum_i sigma_i n_i| with the largest sigma_i,
//                           against time;
//   DIR/run_map.png         top down (east right, north up): the trajectory among the
//                           footprints (convex hulls) of the obstacles near it, the start, the
//                           goal and the collision or minimum-clearance point.

#include <string>

#include "src/mission/mission_config.h"
#include "src/mission/mission_runner.h"
#include "src/report/replay_recorder.h"
#include "src/world/world_model.h"

namespace hoverguard {

// Throws std::runtime_error naming the file when it cannot be written.
void WriteRunFigures(const std::string& dir, const MissionConfig& mission,
                     const MissionResult& result, const WorldModel& world,
                     const ReplayRecording& recording);

}  // namespace hoverguard
