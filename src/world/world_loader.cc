#include "src/world/world_loader.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <random>
#include <utility>

#include <yaml-cpp/yaml.h>

#include "control/parameter_checks.h"
#include "src/world/frames.h"
#include "src/world/generators.h"
#include "src/world/grid_image.h"
#include "src/world/mesh_import.h"
#include "src/world/primitives.h"
#include "src/world/terrain.h"
#include "src/world/world_limits.h"
#include "src/world/yaml_reader.h"

namespace hoverguard {
namespace {

namespace fs = std::filesystem;
using namespace strict_yaml;  // Context, MapReader and the scalar readers (yaml_reader.h)

constexpr std::uintmax_t kMaxWorldFileBytes = 16u << 20;

const char* const kTypes[] = {"mesh",     "box",          "cylinder", "sphere",
                              "ground",   "heightmap",    "forest",   "random_boxes",
                              "corridor", "room",         "fractal_terrain"};

Eigen::Isometry3d ReadPose(MapReader& r) {
  const Eigen::Vector3d position = Vector<3>(r, "position", Eigen::Vector3d::Zero());
  const Eigen::Vector3d rpy_deg = Vector<3>(r, "rpy", Eigen::Vector3d::Zero());
  return PoseFromPositionRpyDegrees(position, rpy_deg);
}

Area ReadArea(MapReader& parent, const std::string& key) {
  Area area;
  const auto node = parent.Take(key);
  if (!node) return area;
  MapReader r(parent.ctx(), *node, parent.Field(key));
  area.min = Vector<2>(r, "min", area.min);
  area.max = Vector<2>(r, "max", area.max);
  r.Finish();
  return area;
}

KeepOut ReadKeepOut(MapReader& parent, const std::string& key) {
  KeepOut keep_out;
  const auto node = parent.Take(key);
  if (!node) return keep_out;
  MapReader r(parent.ctx(), *node, parent.Field(key));
  keep_out.center = Vector<2>(r, "center", keep_out.center);
  keep_out.radius = Number(r, "radius", keep_out.radius, Sign::kNonNegative);
  r.Finish();
  return keep_out;
}

void ReadOpening(MapReader& r, WallOpening& opening) {
  opening.at = Number(r, "at", opening.at);
  opening.width = Number(r, "width", opening.width, Sign::kPositive);
  opening.bottom = Number(r, "bottom", opening.bottom, Sign::kNonNegative);
  opening.height = Number(r, "height", opening.height, Sign::kPositive);
}

// The placement keys heightmap and fractal_terrain share; cell_size is read by each.
void ReadPlacement(MapReader& r, HeightfieldPlacement& placement) {
  placement.origin = Vector<3>(r, "origin", placement.origin);
  placement.anchor = Choice(r, "anchor", "center", {"center", "corner"}) == "center"
                         ? GridAnchor::kCenter
                         : GridAnchor::kCorner;
  placement.yaw_deg = Number(r, "yaw", placement.yaw_deg);
}

void DescribeTerrain(const WorldObject& terrain, const HeightGrid& grid, double cell_size,
                     WorldLoadReport::Entry& entry) {
  entry.grid_rows = grid.rows;
  entry.grid_columns = grid.columns;
  entry.cell_size = cell_size;
  const auto [lo, hi] = std::minmax_element(grid.heights.begin(), grid.heights.end());
  entry.height_min = *lo;
  entry.height_max = *hi;
  entry.max_slope_deg = MaxSlopeDegrees(terrain.mesh);
}

// Which keys of an item of `objects` put its geometry where it is: a limit breach
// (world_limits.h) is reported at one of them.
struct EntryKeys {
  YAML::Node node;
  std::string field;          // "objects[3]"
  std::string size_key;       // what sets its extent ("scale", "size", "cell_size", ...)
  std::string position_key;   // what sets its position ("position", "center", "origin", ...)
};

EntryKeys KeysOf(const YAML::Node& node, const std::string& field, const std::string& type) {
  EntryKeys keys{node, field, "size", "position"};
  const YAML::Node& n = node;
  if (type == "mesh") {
    keys.size_key = n["scale"] ? "scale" : "path";
  } else if (type == "cylinder") {
    keys.size_key = n["radius"] && !n["length"] ? "radius" : "length";
  } else if (type == "sphere") {
    keys.size_key = "radius";
  } else if (type == "ground") {
    keys.position_key = n["center"] || !n["z"] ? "center" : "z";
  } else if (type == "heightmap") {
    keys.size_key = n["cell_size"] || !n["height_scale"] ? "cell_size" : "height_scale";
    keys.position_key = "origin";
  } else if (type == "fractal_terrain") {
    keys.size_key = n["size"] || !n["relief"] ? "size" : "relief";
    keys.position_key = "origin";
  } else if (type == "forest" || type == "random_boxes") {
    keys.size_key = keys.position_key = "area";
  } else if (type == "corridor") {
    keys.size_key = "legs";
    keys.position_key = "start";
  } else if (type == "room") {
    keys.position_key = "center";
  }
  return keys;
}

// ---- one item of `objects` ----

struct Loader {
  Context ctx;
  std::string base_dir;
  std::uint64_t world_seed = 0;
  WorldModel* world = nullptr;
  WorldLoadReport* report = nullptr;
  std::vector<EntryKeys> entry_keys;     // per report entry
  std::vector<std::size_t> object_entry;  // per world object: its report entry

  // "<field>.<key> = <value>: <reason>" at that key (or at the item, for a defaulted key).
  [[noreturn]] void FailAt(const EntryKeys& keys, const std::string& key, const std::string& reason) const {
    const std::string path = keys.field + "." + key;
    const YAML::Node& item = keys.node;
    const YAML::Node value = item[key];
    if (!value) ctx.Fail(item.Mark(), path, path + " (default): " + reason);
    std::string text = Describe(value);  // a short list of numbers as written: "[0, 2e8, 0]"
    if (value.IsSequence() && value.size() <= 8) {
      text = "[";
      for (std::size_t k = 0; k < value.size(); ++k) text += (k ? ", " : "") + Describe(value[k]);
      text += "]";
    }
    ctx.Fail(value.Mark(), path, path + " = " + text + ": " + reason);
  }

  void CheckLimits(const EntryKeys& keys, const std::vector<WorldObject>& objects) const {
    for (const WorldObject& object : objects) {
      const LimitCheck check = CheckObjectLimits(object.mesh);
      if (check.ok()) continue;
      const bool extent = check.breach == LimitBreach::kTooLarge || check.breach == LimitBreach::kTooSmall;
      FailAt(keys, extent ? keys.size_key : keys.position_key,
             ObjectKindName(object.kind) + std::string(" '") + object.name + "' " + check.reason);
    }
  }

  std::uint64_t GeneratorSeed(MapReader& r, std::size_t index) {
    const auto node = r.Take("seed");
    return node ? Seed(ctx, *node, r.Field("seed")) : DeriveSeed(world_seed, index);
  }

  void Add(std::vector<WorldObject> objects, WorldLoadReport::Entry& entry) {
    entry.objects = objects.size();
    for (WorldObject& object : objects) {
      entry.triangles += object.mesh.triangles.size();
      object.id = static_cast<int>(world->objects.size());
      world->objects.push_back(std::move(object));
      object_entry.push_back(report->entries.size());
    }
  }

  // Resolves a file named by `key` (required) against the world file's folder.
  std::string RequiredPath(MapReader& r, const YAML::Node& node, const std::string& key,
                           const std::string& what, std::optional<YAML::Node>* key_node,
                           std::string* as_written) {
    const std::string field = r.Field(key);
    *key_node = r.Take(key);
    if (!*key_node) ctx.Fail(node.Mark(), field, field + ": missing (" + what + ")");
    *as_written = String(ctx, **key_node, field);
    if (as_written->empty()) ctx.FailValue(**key_node, field, "must not be empty");
    const fs::path file(*as_written);
    return (file.is_absolute() ? file : fs::path(base_dir) / file).lexically_normal().string();
  }

  // A file's error "<resolved>: <why>" at `key_node` as "<field> = <as written>: <why>".
  [[noreturn]] void FailFile(const YAML::Node& key_node, const std::string& field,
                             const std::string& as_written, const std::string& resolved,
                             std::string reason) const {
    if (reason.rfind(resolved + ": ", 0) == 0) reason = reason.substr(resolved.size() + 2);
    const std::string where = as_written == resolved ? "" : resolved + ": ";
    ctx.Fail(key_node.Mark(), field, field + " = " + as_written + ": " + where + reason);
  }

  void ReadObject(const YAML::Node& node, std::size_t index) {
    const std::string field = "objects[" + std::to_string(index) + "]";
    MapReader r(ctx, node, field);
    const auto type_node = r.Take("type");
    const std::vector<std::string> types(std::begin(kTypes), std::end(kTypes));
    if (!type_node) {
      ctx.Fail(node.Mark(), field + ".type", field + ".type: missing (one of " + JoinKnown(types) + ")");
    }
    const std::string type = String(ctx, *type_node, field + ".type");
    if (std::find(types.begin(), types.end(), type) == types.end()) {
      ctx.FailValue(*type_node, field + ".type", "unknown type (one of " + JoinKnown(types) + ")");
    }
    const std::string name = String(r, "name", type + "_" + std::to_string(index));

    WorldLoadReport::Entry entry;
    entry.field = field;
    entry.type = type;
    entry.name = name;
    const EntryKeys keys = KeysOf(node, field, type);
    std::vector<WorldObject> objects;

    if (type == "mesh") {
      std::optional<YAML::Node> path_node;
      std::string path;
      MeshImportConfig config;
      config.file = RequiredPath(r, node, "path", "the mesh file", &path_node, &path);
      config.scale = NumberOrVector<3>(r, "scale", config.scale, Sign::kPositive);
      config.frame = *ParseMeshFrame(Choice(r, "frame", "ned", {"ned", "enu", "flu", "y_up"}));
      config.pose_IO = ReadPose(r);
      config.split_nodes = Choice(r, "split", "file", {"file", "node"}) == "node";
      config.min_triangle_area =
          Number(r, "min_triangle_area", config.min_triangle_area, Sign::kNonNegative);
      r.Finish();
      ctx.Checked(node, [&] { config.Validate(field); });
      MeshImportResult result;
      try {
        result = ImportMesh(config, name);
      } catch (const MeshPlacementError& e) {
        using Cause = MeshPlacementError::Cause;
        if (e.cause() == Cause::kScale) FailAt(keys, "scale", e.what());
        if (e.cause() == Cause::kPose) FailAt(keys, node["position"] || !node["rpy"] ? "position" : "rpy", e.what());
        FailFile(*path_node, field + ".path", path, config.file, e.what());
      } catch (const MeshImportError& e) {
        FailFile(*path_node, field + ".path", path, config.file, e.what());
      }
      entry.mesh_file = config.file;
      entry.dropped_degenerate = result.dropped_degenerate;
      entry.warnings = result.warnings;
      report->dropped_degenerate_triangles += result.dropped_degenerate;
      objects = std::move(result.objects);
    } else if (type == "box") {
      const Eigen::Vector3d size = Vector<3>(r, "size", Eigen::Vector3d::Ones(), Sign::kPositive);
      const Eigen::Isometry3d pose = ReadPose(r);
      r.Finish();
      objects.push_back(ctx.Checked(node, [&] { return MakeBox(name, pose, size); }));
    } else if (type == "cylinder") {
      const double radius = Number(r, "radius", 0.5, Sign::kPositive);
      const double length = Number(r, "length", 1.0, Sign::kPositive);
      const int segments = static_cast<int>(Integer(r, "segments", 32, 3, 1024));
      const Eigen::Isometry3d pose = ReadPose(r);
      r.Finish();
      objects.push_back(
          ctx.Checked(node, [&] { return MakeCylinder(name, pose, radius, length, segments); }));
    } else if (type == "sphere") {
      const double radius = Number(r, "radius", 0.5, Sign::kPositive);
      const int subdivisions = static_cast<int>(Integer(r, "subdivisions", 3, 0, 7));
      const Eigen::Vector3d center = Vector<3>(r, "position", Eigen::Vector3d::Zero());
      r.Finish();
      objects.push_back(
          ctx.Checked(node, [&] { return MakeSphere(name, center, radius, subdivisions); }));
    } else if (type == "ground") {
      const double z = Number(r, "z", 0.0);
      const double side = Number(r, "size", 200.0, Sign::kPositive);
      const Eigen::Vector2d center = Vector<2>(r, "center", Eigen::Vector2d::Zero());
      r.Finish();
      WorldObject ground = ctx.Checked(node, [&] { return MakeGroundPlane(name, z, side); });
      for (Eigen::Vector3d& v : ground.mesh.vertices_I) v.head<2>() += center;
      ground.pose_IO.translation().head<2>() += center;
      objects.push_back(std::move(ground));
    } else if (type == "heightmap") {
      std::optional<YAML::Node> path_node;
      std::string path;
      const std::string file = RequiredPath(r, node, "path", "the grid file, PNG or PGM", &path_node, &path);
      HeightfieldPlacement placement;
      placement.cell_size = Number(r, "cell_size", placement.cell_size, Sign::kPositive);
      const double height_scale = Number(r, "height_scale", 1.0, Sign::kPositive);
      const double height_offset = Number(r, "height_offset", 0.0);
      ReadPlacement(r, placement);
      placement.first_row_south = Choice(r, "first_row", "north", {"north", "south"}) == "south";
      r.Finish();
      ctx.Checked(node, [&] { placement.Validate(field); });
      GridImage image;
      try {
        image = ReadGridImage(file);
      } catch (const GridImageError& e) {
        FailFile(*path_node, field + ".path", path, file, e.what());
      }
      const HeightGrid grid = HeightsFromImage(image, height_scale, height_offset);
      objects.push_back(ctx.Checked(node, [&] {
        return MakeHeightfield(name, grid, placement, field + ".path = " + path + ": " + file);
      }));
      entry.grid_file = file;
      entry.grid_format = image.format;
      DescribeTerrain(objects.back(), grid, placement.cell_size, entry);
    } else if (type == "fractal_terrain") {
      const std::uint64_t seed = GeneratorSeed(r, index);
      FractalTerrainConfig config;
      config.size = Vector<2>(r, "size", config.size, Sign::kPositive);
      config.cell_size = Number(r, "cell_size", config.cell_size, Sign::kPositive);
      config.relief = Number(r, "relief", config.relief, Sign::kNonNegative);
      config.wavelength = Number(r, "wavelength", config.wavelength, Sign::kPositive);
      config.octaves = static_cast<int>(Integer(r, "octaves", config.octaves, 1, 12));
      config.persistence = Number(r, "persistence", config.persistence, Sign::kPositive);
      HeightfieldPlacement placement;
      ReadPlacement(r, placement);
      placement.cell_size = config.cell_size;
      r.Finish();
      ctx.Checked(node, [&] {
        config.Validate(field);
        placement.Validate(field);
      });
      std::mt19937_64 rng(seed);
      const HeightGrid grid = GenerateFractalTerrain(config, rng);
      objects.push_back(ctx.Checked(node, [&] { return MakeHeightfield(name, grid, placement, field); }));
      entry.seed = seed;
      DescribeTerrain(objects.back(), grid, config.cell_size, entry);
    } else if (type == "forest") {
      const std::uint64_t seed = GeneratorSeed(r, index);
      PoissonForestConfig config;
      config.density = Number(r, "density", config.density, Sign::kNonNegative);
      const Eigen::Vector2d radius = NumberOrVector<2>(
          r, "radius", Eigen::Vector2d(config.radius_min, config.radius_max), Sign::kPositive);
      config.radius_min = radius[0];
      config.radius_max = radius[1];
      config.height = Number(r, "height", config.height, Sign::kPositive);
      config.area = ReadArea(r, "area");
      config.keep_out = ReadKeepOut(r, "keep_out");
      config.ground_z = Number(r, "ground_z", config.ground_z);
      config.segments = static_cast<int>(Integer(r, "segments", config.segments, 3, 256));
      r.Finish();
      ctx.Checked(node, [&] { config.Validate(field); });
      std::mt19937_64 rng(seed);
      objects = GeneratePoissonForest(config, name, rng);
      entry.seed = seed;
    } else if (type == "random_boxes") {
      const std::uint64_t seed = GeneratorSeed(r, index);
      RandomBoxesConfig config;
      config.count = static_cast<int>(Integer(r, "count", config.count, 0, 100000));
      config.size_min = Vector<3>(r, "size_min", config.size_min, Sign::kPositive);
      config.size_max = Vector<3>(r, "size_max", config.size_max, Sign::kPositive);
      config.yaw_deg = NumberOrVector<2>(r, "yaw", config.yaw_deg, Sign::kAny);
      config.area = ReadArea(r, "area");
      config.keep_out = ReadKeepOut(r, "keep_out");
      config.ground_z = Number(r, "ground_z", config.ground_z);
      r.Finish();
      ctx.Checked(node, [&] { config.Validate(field); });
      std::mt19937_64 rng(seed);
      // Only a keep-out that leaves no room throws here; its message names the field.
      objects = ctx.Checked(node, [&] {
        try {
          return GenerateRandomBoxes(config, name, rng);
        } catch (const std::invalid_argument& e) {  // "<name>.keep_out.radius = ...": re-path it
          const std::string message = e.what();
          throw std::invalid_argument(field + message.substr(name.size()));
        }
      });
      entry.seed = seed;
    } else if (type == "corridor") {
      CorridorConfig config;
      config.start = Vector<2>(r, "start", config.start);
      config.heading_deg = Number(r, "heading", config.heading_deg);
      const auto legs = r.Take("legs");
      if (legs) {
        config.legs.clear();
        if (!legs->IsSequence() || legs->size() == 0) {
          ctx.FailValue(*legs, r.Field("legs"), "expected a sequence of leg lengths [m]");
        }
        for (std::size_t k = 0; k < legs->size(); ++k) {
          const std::string element = r.Field("legs") + "[" + std::to_string(k) + "]";
          config.legs.push_back(
              CheckSign(ctx, (*legs)[k], element, ToNumber(ctx, (*legs)[k], element), Sign::kPositive));
        }
      }
      const auto turns = r.Take("turns");
      config.turns.assign(config.legs.size() - 1, Turn::kRight);
      if (turns) {
        config.turns.clear();
        if (!turns->IsSequence()) ctx.FailValue(*turns, r.Field("turns"), "expected a sequence of left/right");
        for (std::size_t k = 0; k < turns->size(); ++k) {
          const std::string element = r.Field("turns") + "[" + std::to_string(k) + "]";
          const std::string turn = String(ctx, (*turns)[k], element);
          if (turn != "left" && turn != "right") ctx.FailValue((*turns)[k], element, "must be left or right");
          config.turns.push_back(turn == "left" ? Turn::kLeft : Turn::kRight);
        }
      }
      config.width = Number(r, "width", config.width, Sign::kPositive);
      config.height = Number(r, "height", config.height, Sign::kPositive);
      config.wall_thickness = Number(r, "wall_thickness", config.wall_thickness, Sign::kPositive);
      config.ground_z = Number(r, "ground_z", config.ground_z);
      config.floor = Bool(r, "floor", config.floor);
      config.ceiling = Bool(r, "ceiling", config.ceiling);
      const std::vector<YAML::Node> openings = Sequence(r, "openings");
      for (std::size_t i = 0; i < openings.size(); ++i) {
        MapReader o(ctx, openings[i], r.Field("openings") + "[" + std::to_string(i) + "]");
        CorridorOpening opening;
        opening.leg = static_cast<int>(Integer(o, "leg", 0, 0, 99));
        opening.side = Choice(o, "side", "left", {"left", "right"}) == "left" ? Side::kLeft : Side::kRight;
        ReadOpening(o, opening);
        o.Finish();
        config.openings.push_back(opening);
      }
      r.Finish();
      ctx.Checked(node, [&] { config.Validate(field); });
      objects = GenerateCorridor(config, name);
    } else if (type == "room") {
      RoomConfig config;
      config.center = Vector<2>(r, "center", config.center);
      config.yaw_deg = Number(r, "yaw", config.yaw_deg);
      config.size = Vector<3>(r, "size", config.size, Sign::kPositive);
      config.wall_thickness = Number(r, "wall_thickness", config.wall_thickness, Sign::kPositive);
      config.ground_z = Number(r, "ground_z", config.ground_z);
      config.floor = Bool(r, "floor", config.floor);
      config.ceiling = Bool(r, "ceiling", config.ceiling);
      const std::vector<YAML::Node> openings = Sequence(r, "openings");
      for (std::size_t i = 0; i < openings.size(); ++i) {
        MapReader o(ctx, openings[i], r.Field("openings") + "[" + std::to_string(i) + "]");
        RoomOpening opening;
        const std::string wall = Choice(o, "wall", "north", {"north", "south", "east", "west"});
        opening.wall = wall == "north"   ? RoomWall::kNorth
                       : wall == "south" ? RoomWall::kSouth
                       : wall == "east"  ? RoomWall::kEast
                                         : RoomWall::kWest;
        ReadOpening(o, opening);
        o.Finish();
        config.openings.push_back(opening);
      }
      r.Finish();
      ctx.Checked(node, [&] { config.Validate(field); });
      objects = GenerateRoom(config, name);
    }
    if (type != "mesh") CheckLimits(keys, objects);  // a mesh file is checked as a whole by ImportMesh
    Add(std::move(objects), entry);
    report->warnings += entry.warnings.size();
    report->entries.push_back(std::move(entry));
    entry_keys.push_back(keys);
  }

  // The world as a whole (world_limits.h), blaming the item whose object breaks it.
  void CheckWorld() const {
    const LimitCheck check = CheckWorldLimits(*world);
    if (check.ok()) return;
    const EntryKeys& keys = entry_keys[object_entry[static_cast<std::size_t>(check.object)]];
    FailAt(keys, check.breach == LimitBreach::kTooSmall ? keys.size_key : keys.position_key, check.reason);
  }
};

}  // namespace


WorldModel LoadWorldFromString(const std::string& yaml, const std::string& source,
                               const std::string& base_dir, WorldLoadReport* report,
                               std::optional<std::uint64_t> seed_override) {
  const auto start = std::chrono::steady_clock::now();
  WorldLoadReport local_report;
  WorldLoadReport& out = report != nullptr ? *report : local_report;
  out = WorldLoadReport();

  try {
    Loader loader;
    loader.ctx.file = source;
    loader.base_dir = base_dir;
    const YAML::Node root = ParseDocument(
        loader.ctx, yaml,
        "empty world file: expected a mapping with `objects` (write {} for an empty world)");

    MapReader top(loader.ctx, root, "");
    WorldModel world;
    world.source = source;
    out.name = String(top, "name", fs::path(source).stem().string());
    const auto seed = top.Take("seed");
    loader.world_seed = seed ? Seed(loader.ctx, *seed, "seed") : 0;
    if (seed_override) loader.world_seed = *seed_override;
    out.seed = loader.world_seed;
    const std::vector<YAML::Node> objects = Sequence(top, "objects");
    top.Finish();

    loader.world = &world;
    loader.report = &out;
    for (std::size_t i = 0; i < objects.size(); ++i) loader.ReadObject(objects[i], i);
    loader.CheckWorld();
    out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return world;
  } catch (const ReadError& e) {
    throw WorldLoadError(e.file(), e.line(), e.column(), e.field(), e.message());
  }
}

WorldModel LoadWorld(const std::string& path, WorldLoadReport& report) {
  return LoadWorld(path, report, std::nullopt);
}

WorldModel LoadWorld(const std::string& path, WorldLoadReport& report,
                     std::optional<std::uint64_t> seed_override) {
  std::string text;
  try {
    text = ReadFileText(path, kMaxWorldFileBytes, "world");
  } catch (const ReadError& e) {
    throw WorldLoadError(e.file(), e.line(), e.column(), e.field(), e.message());
  }
  const fs::path base = fs::path(path).parent_path();
  return LoadWorldFromString(text, path, base.empty() ? "." : base.string(), &report,
                             seed_override);
}

WorldModel LoadWorld(const std::string& path) {
  WorldLoadReport report;
  return LoadWorld(path, report);
}

}  // namespace hoverguard
