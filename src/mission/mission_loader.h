#pragma once
// Mission files (YAML, schema in worlds/README.md, section "Missions") into a MissionConfig.
// yaml-cpp stays inside the .cc file. The world a mission names is only resolved and checked to
// be a readable file here; the runner loads it (src/world/world_loader.h).

#include <string>

#include "src/mission/mission_config.h"
#include "src/world/load_error.h"

namespace hoverguard {

// Bad input: the message names the mission file, the line:column and the field path as written
// in the file (e.g. "worlds/missions/x.yaml:7:12: vehicle.mass = -1: must be > 0"), and the
// offending value. Errors found by MissionConfig::Validate() name the file's field too
// ("vehicle.limits.thrust_min = 60 must be < vehicle.limits.thrust_max = 49.05").
class MissionLoadError : public FileLoadError {
 public:
  using FileLoadError::FileLoadError;
};

// Loads the mission file at `path`: `world` and `pilot.profile` are relative to its folder.
// Sets MissionConfig::source to `path` and world_file to the resolved world path, and returns a
// config that passed MissionConfig::Validate(). Throws MissionLoadError on any bad input (never
// crashes or hangs on a malformed file).
MissionConfig LoadMission(const std::string& path);

// The same from YAML text; `source` names it in messages (and is MissionConfig::source),
// `base_dir` resolves the world and profile paths.
MissionConfig LoadMissionFromString(const std::string& yaml, const std::string& source,
                                    const std::string& base_dir);

}  // namespace hoverguard
