#pragma once
// `hoverguard run [MISSION.yaml] [--out DIR] [--seed N] [--perception lidar|oracle] [--law NAME]
//                 [--batch-seed S --run-index I] [--assert-no-collision]`: flies one mission and writes DIR/telemetry.csv and
// DIR/summary.json. With no mission, the bundled forest (worlds/missions/forest.yaml).

#include <CLI/CLI.hpp>

namespace hoverguard {

// Exit codes: 0 a completed run (collided or not), 2 bad input (mission, world, --out), 3 a
// collision under --assert-no-collision, 4 a failed run (MissionResult::failure: diverged,
// bound_violated, exception), with its summary and telemetry up to the failure written.
void AddRunCommand(CLI::App& app, int& exit_code);

}  // namespace hoverguard
