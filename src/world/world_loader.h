#pragma once
// World files (YAML, schema in worlds/README.md) into a WorldModel. yaml-cpp and assimp stay
// inside the .cc files.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "src/world/load_error.h"
#include "src/world/world_model.h"

namespace hoverguard {

// Bad input: the message names the world file, the line:column and field path (e.g.
// "worlds/x.yaml:7:12: objects[2].scale = -1: must be finite and > 0"), and the offending value.
class WorldLoadError : public FileLoadError {
 public:
  using FileLoadError::FileLoadError;
};

// What loading did, one entry per item of the file's `objects`.
struct WorldLoadReport {
  struct Entry {
    std::string field;  // "objects[3]"
    std::string type;   // "mesh", "box", ..., "forest", "random_boxes", "corridor", "room"
    std::string name;
    std::size_t objects = 0;    // WorldObjects it made
    std::size_t triangles = 0;  // after dropping
    std::size_t dropped_degenerate = 0;   // meshes only
    std::string mesh_file;                // meshes only: the resolved path
    std::optional<std::uint64_t> seed;    // random generators only: the seed used
  };
  std::string name;  // the world's `name`
  std::uint64_t seed = 0;
  std::vector<Entry> entries;
  std::size_t dropped_degenerate_triangles = 0;  // over all meshes
  double seconds = 0;                            // wall time of the load
};

// Loads the world file at `path`; mesh paths are relative to its folder. Throws WorldLoadError
// on any bad input (never crashes or hangs on a malformed file).
WorldModel LoadWorld(const std::string& path);
WorldModel LoadWorld(const std::string& path, WorldLoadReport& report);
// With seed_override set, it replaces the file's top-level `seed` (generators without their own
// `seed` then derive theirs from it): how a batch varies a generated world.
WorldModel LoadWorld(const std::string& path, WorldLoadReport& report,
                     std::optional<std::uint64_t> seed_override);

// The same from YAML text; `source` names it in messages, `base_dir` resolves mesh paths.
WorldModel LoadWorldFromString(const std::string& yaml, const std::string& source,
                               const std::string& base_dir, WorldLoadReport* report = nullptr,
                               std::optional<std::uint64_t> seed_override = std::nullopt);

}  // namespace hoverguard
