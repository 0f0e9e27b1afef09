#pragma once
// The world's obstacles as the replay page draws them: the judge's own triangles
// (src/world/world_model.h), each object decimated for display only — never for a verdict —
// by vertex clustering when the world holds more than a budget of triangles.

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "src/world/world_model.h"

namespace hoverguard {

struct DisplayMesh {
  int id = 0;
  std::string name, kind;
  std::vector<float> vertices;        // x, y, z [m] NED, relative to the display origin
  std::vector<std::uint32_t> indices; // three per triangle
  std::size_t source_triangles = 0;   // the judge's triangles of this object
};

// Objects' triangles, relative to `origin_I`. When the world holds more than max_triangles
// (> 0), every object above its share (max_triangles x its part of the world's triangles) is
// clustered on a cubic grid whose cell grows until the object fits its share; triangles that
// collapse are dropped. Objects at or below their share are kept exactly.
std::vector<DisplayMesh> MakeDisplayMeshes(const WorldModel& world, const Eigen::Vector3d& origin_I,
                                           std::size_t max_triangles);

}  // namespace hoverguard
