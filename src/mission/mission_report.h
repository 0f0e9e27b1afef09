#pragma once
// What `hoverguard run` writes: DIR/telemetry.csv (one row per TelemetrySample, the columns of
// kTelemetryColumns, telemetry_sample.h) and DIR/summary.json (the fields of MissionResult, each
// listed with its unit in README.md's Missions section), plus a short human summary for the
// terminal. nlohmann-json stays in the .cc.

#include <string>

#include "src/mission/mission_runner.h"

namespace hoverguard {

// The summary as JSON text (`indent` < 0: one line, for runs.jsonl). Non-finite numbers are null.
std::string MissionSummaryJson(const MissionResult& result, int indent = 2);

// A few lines for a person: outcome, clearance, goal, perception, speed.
std::string MissionSummaryText(const MissionResult& result);

// Writes telemetry.csv and summary.json into out_dir (which must exist and be writable). Each
// file is written to "<name>.tmp" and renamed into place, so a failed or interrupted write
// leaves no partial file under the final name. Throws std::runtime_error naming the path.
void WriteMissionOutputs(const MissionResult& result, const std::string& out_dir);

}  // namespace hoverguard
