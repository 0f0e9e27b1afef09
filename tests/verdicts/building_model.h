#pragma once
// A house written the way CAD and IFC exporters write buildings, for the verdict tests: an OBJ
// file in y-up axes, one `o` group per part, every quad with its own four vertices (flat
// shading), each vertex jittered by ~1e-7 m (the near-duplicates real exports carry), and parts
// that are separate solids overlapping where they meet:
//   - four wall boxes overlapping at the corners, the south one around a window opening whose
//     pane is recessed 0.2 m, the east one around a door whose leaf is recessed 0.2 m;
//   - a floor slab under the walls and a roof slab over them with a 0.5 m eave on every side;
//   - a pitched roof above it as an open sheet (no underside, open gables);
//   - a free-standing garden wall 4 m south of the house: a single one-sided quad.
// The house's local frame is NED with the ground at z = 0 and the house's south-west corner at
// the origin; its footprint is x in [0, 10] (north), y in [0, 8] (east), walls 3 m high.
// `offset_I` places it (a georeferenced world writes 1e6-scale coordinates into the file).

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace hoverguard::verdicts {

struct BuildingModelOptions {
  Eigen::Vector3d offset_I = Eigen::Vector3d::Zero();  // [m] NED position of the local origin
  bool flip_some_parts = false;  // reverse the winding of the west wall, the roof slab and the pane
  double jitter = 1e-7;          // [m] uniform per coordinate of every written vertex
  std::uint64_t seed = 1;        // of the jitter
};

struct BuildingPart {
  std::string name;
  std::vector<std::array<Eigen::Vector3d, 4>> quads_I;  // NED, counter-clockwise from outside
};

// The parts in the world frame (offset applied, no jitter), in the order they are written.
std::vector<BuildingPart> HouseParts(const BuildingModelOptions& options);

// The OBJ text: y-up file axes (x east, y up, z south: the world loader's `frame: y_up`),
// "%.9f" coordinates, quads as `f` lines, jittered and flipped as the options say.
std::string HouseObj(const BuildingModelOptions& options);

}  // namespace hoverguard::verdicts
