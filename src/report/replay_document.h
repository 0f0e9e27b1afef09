#pragma once
// The replay document (DIR/replay.json): everything the replay page (replay_page.h) draws, so
// that `hoverguard replay DIR` rebuilds the page from the run directory alone. JSON, with the
// bulk arrays as base64 little-endian typed arrays (base64.h). Format "hoverguard-replay",
// version 1:
//   run        the run's summary (MissionSummaryJson, src/mission/mission_report.h)
//   origin_m   [x, y, z] NED: every position below is relative to it (float32 keeps mm precision
//              for georeferenced worlds)
//   vehicle    {radius_m}; goal {p, radius_m} or null
//   event      {kind: "collision" | "min_clearance" | "none", t, p, object_id, object_name,
//              clearance_m}: the first contact, else where the clearance was smallest
//   obstacles  [{id, name, kind, source_triangles, vertices: f32 xyz, indices: u32}]
//   frames     {count, t: f64, p, v, stick, ref: f32 xyz, q: f32 wxyz, clearance, thrust,
//              tilt_deg, sigma_sum: f32 (NaN: none), intervening: u8,
//              sigma_start: u32 count+1 offsets into sigma_id: i32, sigma: f32,
//              nearest_id: i32 (-1: nothing within reach), ground_clearance,
//              obstacle_clearance: f32 [m] the shape's bounding sphere to the ground (ground
//              and terrain sheets) and to the nearest other obstacle, apart (NaN: none within
//              validation.clearance_radius); the judge's, measured in flight (telemetry.csv's
//              nearest_id, ground_clearance_m, obstacle_clearance_m)}
//   outcome    why the run ended, the summary's goal_status (src/mission/goal_status.h):
//              {kind: "reached" | "collided" | "failed" | "stuck" | "timeout" | "no_goal", t,
//              ...; stuck: position_m (absolute NED), goal_distance_m, nearest_object_id and
//              nearest_object (the names of the obstacles in front, nearest first);
//              timeout: goal_distance_m}
//   scans      {count, t: f64, origin: f32 xyz, point_start: u32 count+1 into
//              points_cm: i16 xyz [cm] from the scan's origin, returns_total: u32,
//              plane_start: u32 count+1 into plane_id: i32, plane_n, plane_contact: f32 xyz}

#include <cstddef>
#include <string>

#include "src/mission/mission_config.h"
#include "src/mission/mission_runner.h"
#include "src/report/replay_recorder.h"
#include "src/world/world_model.h"

namespace hoverguard {

struct ReplayDocumentOptions {
  std::size_t max_display_triangles = 300000;  // > 0: obstacles decimated beyond (display only)
};

std::string ReplayDocumentJson(const MissionConfig& mission, const MissionResult& result,
                               const WorldModel& world, const ReplayRecording& recording,
                               const ReplayDocumentOptions& options = {});

// What a document holds, as its page's self-test must count it.
struct ReplayCounts {
  long obstacles = 0, triangles = 0, frames = 0, scans = 0, planes = 0, points = 0;
};

// Parses and checks a document: format and version, every field present with its type, every
// array the length its counts imply, offsets increasing and within bounds. Throws
// std::invalid_argument naming `source`, the field and what is wrong.
ReplayCounts CheckReplayDocument(const std::string& json_text, const std::string& source);

}  // namespace hoverguard
