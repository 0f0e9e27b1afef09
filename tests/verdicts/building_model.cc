#include "tests/verdicts/building_model.h"

#include <cstdio>
#include <random>
#include <utility>

namespace hoverguard::verdicts {
namespace {

using Quad = std::array<Eigen::Vector3d, 4>;

// The six faces of the box [lo, hi], each counter-clockwise seen from outside.
std::vector<Quad> BoxQuads(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  auto v = [&](int i, int j, int k) {
    return Eigen::Vector3d(i ? hi.x() : lo.x(), j ? hi.y() : lo.y(), k ? hi.z() : lo.z());
  };
  // Outward normal n: the quad (a, b, c, d) satisfies (b - a) x (c - a) . n > 0.
  return {
      {v(0, 0, 0), v(0, 0, 1), v(0, 1, 1), v(0, 1, 0)},  // -x
      {v(1, 0, 0), v(1, 1, 0), v(1, 1, 1), v(1, 0, 1)},  // +x
      {v(0, 0, 0), v(1, 0, 0), v(1, 0, 1), v(0, 0, 1)},  // -y
      {v(0, 1, 0), v(0, 1, 1), v(1, 1, 1), v(1, 1, 0)},  // +y
      {v(0, 0, 0), v(0, 1, 0), v(1, 1, 0), v(1, 0, 0)},  // -z
      {v(0, 0, 1), v(1, 0, 1), v(1, 1, 1), v(0, 1, 1)},  // +z
  };
}

BuildingPart Box(std::string name, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  return {std::move(name), BoxQuads(lo, hi)};
}

}  // namespace

std::vector<BuildingPart> HouseParts(const BuildingModelOptions& options) {
  using V = Eigen::Vector3d;
  const double t = 0.3, h = 3.0;  // wall thickness and height [m]
  std::vector<BuildingPart> parts;
  // South wall (x in [0, t]) around a window y in [3.4, 4.6], 1.0 to 2.2 m up; the pieces
  // overlap each other by 0.1 m, as exported wall segments do.
  parts.push_back(Box("wall_south_left", V(0, 0, -h), V(t, 3.5, 0)));
  parts.push_back(Box("wall_south_right", V(0, 4.5, -h), V(t, 8, 0)));
  parts.push_back(Box("wall_south_below_window", V(0, 3.3, -1.0), V(t, 4.7, 0)));
  parts.push_back(Box("wall_south_above_window", V(0, 3.3, -h), V(t, 4.7, -2.2)));
  parts.push_back(Box("window_pane", V(0.2, 3.4, -2.2), V(0.25, 4.6, -1.0)));  // 0.2 m recess
  parts.push_back(Box("wall_north", V(10 - t, 0, -h), V(10, 8, 0)));
  parts.push_back(Box("wall_west", V(0, 0, -h), V(10, t, 0)));  // overlaps south and north
  // East wall (y in [8 - t, 8]) around a door x in [4.5, 5.5], 2.1 m high.
  parts.push_back(Box("wall_east_south", V(0, 8 - t, -h), V(4.6, 8, 0)));
  parts.push_back(Box("wall_east_north", V(5.4, 8 - t, -h), V(10, 8, 0)));
  parts.push_back(Box("wall_east_above_door", V(4.4, 8 - t, -h), V(5.6, 8, -2.1)));
  parts.push_back(Box("door_leaf", V(4.5, 7.75, -2.1), V(5.5, 7.8, 0)));  // 0.2 m recess
  parts.push_back(Box("floor_slab", V(0, 0, -0.2), V(10, 8, 0)));
  parts.push_back(Box("roof_slab", V(-0.5, -0.5, -3.25), V(10.5, 8.5, -2.95)));  // 0.5 m eave
  // Pitched roof: two open slopes from the slab's edges up to a ridge along x at y = 4.
  const V ridge_s(-0.5, 4, -4.5), ridge_n(10.5, 4, -4.5);
  parts.push_back({"roof_pitched",
                   {{V(-0.5, -0.5, -3.25), ridge_s, ridge_n, V(10.5, -0.5, -3.25)},
                    {V(-0.5, 8.5, -3.25), V(10.5, 8.5, -3.25), ridge_n, ridge_s}}});
  // Garden wall: one quad facing south (-x), 4 m in front of the house.
  parts.push_back({"garden_wall", {{V(-4, 10, 0), V(-4, 14, 0), V(-4, 14, -2), V(-4, 10, -2)}}});

  for (BuildingPart& part : parts) {
    const bool flip = options.flip_some_parts && (part.name == "wall_west" ||
                                                  part.name == "roof_slab" ||
                                                  part.name == "window_pane");
    for (Quad& q : part.quads_I) {
      for (Eigen::Vector3d& v : q) v += options.offset_I;
      if (flip) std::swap(q[1], q[3]);
    }
  }
  return parts;
}

std::string HouseObj(const BuildingModelOptions& options) {
  std::mt19937_64 rng(options.seed);
  // Uniform in [-jitter, jitter] from the generator's raw bits (portable, no std:: distribution).
  auto jitter = [&] {
    return options.jitter * (2.0 * static_cast<double>(rng() >> 11) * 0x1.0p-53 - 1.0);
  };
  std::string obj = "# hoverguard verdict-test house, y-up, exported per part\n";
  char line[160];
  int next_vertex = 1;
  for (const BuildingPart& part : HouseParts(options)) {
    obj += "o " + part.name + "\n";
    for (const Quad& q : part.quads_I) {
      for (const Eigen::Vector3d& v : q) {
        // NED (n, e, d) -> y-up file axes (x east, y up, z south) = (e, -d, -n).
        std::snprintf(line, sizeof line, "v %.9f %.9f %.9f\n", v.y() + jitter(), -v.z() + jitter(),
                      -v.x() + jitter());
        obj += line;
      }
      std::snprintf(line, sizeof line, "f %d %d %d %d\n", next_vertex, next_vertex + 1,
                    next_vertex + 2, next_vertex + 3);
      obj += line;
      next_vertex += 4;
    }
  }
  return obj;
}

}  // namespace hoverguard::verdicts
