#include "apps/world_command.h"

#include <cstdio>
#include <map>
#include <memory>
#include <string>

#include "apps/data_paths.h"
#include "apps/exit_codes.h"
#include "src/validation/ground_truth.h"
#include "src/world/world_loader.h"

namespace hoverguard {
namespace {

// The judge's topology per object (ground_truth.h): which objects it may call a point inside.
void PrintTopology(const WorldModel& world) {
  const GroundTruth truth(world);
  std::map<InsideTest, int> by_test;
  for (const ObjectTopology& t : truth.Topology()) ++by_test[t.inside_test];
  std::printf("inside test (vertices welded within %g m): %d closed, %d partial, %d none, %d below-sheet\n",
              GroundTruth::kWeldTolerance, by_test[InsideTest::kEveryComponent],
              by_test[InsideTest::kSomeComponents], by_test[InsideTest::kNone], by_test[InsideTest::kBelowSheet]);
  std::printf("  %5s %-24s %-11s %9s %10s %6s %7s %7s %11s %s\n", "id", "name", "kind", "triangles",
              "components", "closed", "wound", "flipped", "trusted", "inside");
  for (const ObjectTopology& t : truth.Topology()) {
    int wound = 0;
    for (const ComponentTopology& c : t.components) wound += c.consistently_wound;
    const std::string& name = world.objects[static_cast<std::size_t>(t.object_id)].name;
    std::printf("  %5d %-24s %-11s %9d %10zu %6d %7d %7d %11d %s\n", t.object_id,
                name.size() > 24 ? (name.substr(0, 21) + "...").c_str() : name.c_str(), ObjectKindName(t.kind),
                t.triangles, t.components.size(), t.ClosedComponents(), wound, t.FlippedComponents(),
                t.TrustedComponents(), InsideTestName(t.inside_test));
  }
}

std::string Triple(const Eigen::Vector3d& v) {
  char text[96];
  std::snprintf(text, sizeof(text), "(%.3f, %.3f, %.3f)", v.x(), v.y(), v.z());
  return text;
}

int RunWorld(const std::string& file) {
  WorldLoadReport report;
  WorldModel world;
  try {
    world = LoadWorld(file, report);
  } catch (const WorldLoadError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return exit_codes::kBadInput;
  }
  std::printf("world \"%s\" from %s: seed %llu, loaded in %.1f ms\n", report.name.c_str(),
              file.c_str(), static_cast<unsigned long long>(report.seed), 1e3 * report.seconds);
  struct Tally {
    std::size_t objects = 0, triangles = 0;
  };
  std::map<std::string, Tally> by_kind;
  for (const WorldObject& o : world.objects) {
    Tally& t = by_kind[ObjectKindName(o.kind)];
    ++t.objects;
    t.triangles += o.mesh.triangles.size();
  }
  std::printf("objects: %zu\n", world.objects.size());
  for (const auto& [kind, t] : by_kind) {
    std::printf("  %-9s %6zu objects %9zu triangles\n", kind.c_str(), t.objects, t.triangles);
  }
  std::printf("triangles: %zu\n", world.TriangleCount());
  std::printf("dropped degenerate triangles: %zu\n", report.dropped_degenerate_triangles);
  if (world.objects.empty() || world.TriangleCount() == 0) {
    std::printf("bounds: empty\n");
  } else {
    const Eigen::AlignedBox3d bounds = world.Bounds();
    std::printf("bounds [m, NED]: min %s max %s\n", Triple(bounds.min()).c_str(),
                Triple(bounds.max()).c_str());
  }
  std::printf("entries:\n");
  for (const WorldLoadReport::Entry& e : report.entries) {
    std::printf("  %-12s %-12s %-16s %6zu objects %9zu triangles", e.field.c_str(), e.type.c_str(),
                e.name.c_str(), e.objects, e.triangles);
    if (e.seed) std::printf(", seed %llu", static_cast<unsigned long long>(*e.seed));
    if (!e.mesh_file.empty()) {
      std::printf(", %s, %zu degenerate dropped", e.mesh_file.c_str(), e.dropped_degenerate);
    }
    if (e.grid_rows > 0) {  // a terrain: its grid (file and format for a heightmap)
      const std::string source = e.grid_file.empty() ? "" : e.grid_file + " (" + e.grid_format + "), ";
      std::printf(", grid %s%d x %d samples %.6g m apart, heights %.6g to %.6g m, steepest %.1f deg",
                  source.c_str(), e.grid_rows, e.grid_columns, e.cell_size, e.height_min,
                  e.height_max, e.max_slope_deg);
    }
    std::printf("\n");
    for (const std::string& warning : e.warnings) std::printf("    warning: %s\n", warning.c_str());
  }
  try {
    PrintTopology(world);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "error: %s: %s\n", file.c_str(), e.what());
    return exit_codes::kBadInput;
  }
  return exit_codes::kOk;
}

}  // namespace

void AddWorldCommand(CLI::App& app, int& exit_code) {
  auto file = std::make_shared<std::string>();
  CLI::App* world = app.add_subcommand("world", "Load a world file and print a summary of it");
  world->add_option("file", *file, "the world file (YAML, schema: " + SchemaPath() + ")")->required();
  world->callback([file, &exit_code] { exit_code = RunWorld(*file); });
}

}  // namespace hoverguard
