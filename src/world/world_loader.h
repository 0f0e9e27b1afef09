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
    // Meshes: what assimp warned of while still loading the file (faces dropped, indices
    // clamped, ...), as MeshImportResult::warnings; each is also logged with the file's path.
    std::vector<std::string> warnings;
    // Terrains ("heightmap", "fractal_terrain") only:
    std::string grid_file;     // heightmap: the resolved path of the grid file
    std::string grid_format;   // heightmap: "PNG 16-bit", "PGM P5 8-bit", ...
    int grid_rows = 0;         // samples north-south (image rows)
    int grid_columns = 0;      // samples east-west (image columns)
    double cell_size = 0;      // [m]
    double height_min = 0;     // [m] above the datum
    double height_max = 0;     // [m] above the datum
    double max_slope_deg = 0;  // [deg] the steepest triangle
  };
  std::string name;  // the world's `name`
  std::uint64_t seed = 0;
  std::vector<Entry> entries;
  std::size_t dropped_degenerate_triangles = 0;  // over all meshes
  std::size_t warnings = 0;                      // over all entries
  double seconds = 0;                            // wall time of the load
};

// Loads the world file at `path`; mesh paths are relative to its folder. Throws WorldLoadError
// on any bad input (never crashes or hangs on a malformed file), including geometry beyond the
// limits of world_limits.h (named by the field that put it there).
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
