#pragma once
// Mission files (YAML, schema in worlds/README.md, section "Missions") into a MissionConfig.
// yaml-cpp stays inside the .cc file. The world a mission names is only resolved and checked to
// be a readable file here; the runner loads it (src/world/world_loader.h).

#include <stdexcept>
#include <string>

#include "src/mission/mission_config.h"

namespace hoverguard {

// Bad input: the message names the mission file, the line:column and the field path as written
// in the file (e.g. "worlds/missions/x.yaml:7:12: vehicle.mass = -1: must be > 0"), and the
// offending value. Errors found by MissionConfig::Validate() name the file's field too
// ("vehicle.limits.thrust_min = 60 must be < vehicle.limits.thrust_max = 49.05").
class MissionLoadError : public std::runtime_error {
 public:
  MissionLoadError(const std::string& file, int line, int column, const std::string& field,
                   const std::string& message);
  const std::string& file() const { return file_; }
  int line() const { return line_; }      // 1-based; 0 when the error has no position
  int column() const { return column_; }  // 1-based; 0 when the error has no position
  const std::string& field() const { return field_; }  // e.g. "perception.lidar.max_range"; may be empty

 private:
  std::string file_, field_;
  int line_ = 0, column_ = 0;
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
