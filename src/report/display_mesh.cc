#include "src/report/display_mesh.h"

#include <cmath>
#include <map>
#include <tuple>

namespace hoverguard {
namespace {

// Vertex clustering with cell `cell` [m]: one vertex per occupied cell (the mean of its
// members), triangles whose three corners share fewer than three cells dropped.
void Cluster(const TriangleMesh& mesh, const Eigen::Vector3d& origin_I, double cell,
             DisplayMesh* out) {
  std::map<std::tuple<long, long, long>, std::uint32_t> cell_of;
  std::vector<Eigen::Vector3d> sum;
  std::vector<int> members;
  std::vector<std::uint32_t> remap(mesh.vertices_I.size());
  for (std::size_t i = 0; i < mesh.vertices_I.size(); ++i) {
    const Eigen::Vector3d p = mesh.vertices_I[i] - origin_I;
    const auto key = std::make_tuple(static_cast<long>(std::floor(p.x() / cell)),
                                     static_cast<long>(std::floor(p.y() / cell)),
                                     static_cast<long>(std::floor(p.z() / cell)));
    auto [it, inserted] = cell_of.emplace(key, static_cast<std::uint32_t>(sum.size()));
    if (inserted) {
      sum.push_back(Eigen::Vector3d::Zero());
      members.push_back(0);
    }
    sum[it->second] += p;
    ++members[it->second];
    remap[i] = it->second;
  }
  out->vertices.clear();
  out->indices.clear();
  for (std::size_t k = 0; k < sum.size(); ++k) {
    const Eigen::Vector3d mean = sum[k] / members[k];
    for (int a = 0; a < 3; ++a) out->vertices.push_back(static_cast<float>(mean[a]));
  }
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const std::uint32_t a = remap[t[0]], b = remap[t[1]], c = remap[t[2]];
    if (a == b || b == c || a == c) continue;
    out->indices.insert(out->indices.end(), {a, b, c});
  }
}

}  // namespace

std::vector<DisplayMesh> MakeDisplayMeshes(const WorldModel& world, const Eigen::Vector3d& origin_I,
                                           std::size_t max_triangles) {
  const std::size_t total = world.TriangleCount();
  std::vector<DisplayMesh> meshes;
  for (const WorldObject& object : world.objects) {
    DisplayMesh out;
    out.id = object.id;
    out.name = object.name;
    out.kind = ObjectKindName(object.kind);
    const TriangleMesh& mesh = object.mesh;
    out.source_triangles = mesh.triangles.size();
    const double share = total > 0 ? static_cast<double>(max_triangles) *
                                         static_cast<double>(mesh.triangles.size()) / total
                                   : 0.0;
    if (max_triangles == 0 || total <= max_triangles || mesh.triangles.size() <= share) {
      for (const Eigen::Vector3d& v : mesh.vertices_I) {
        const Eigen::Vector3d p = v - origin_I;
        out.vertices.insert(out.vertices.end(), {static_cast<float>(p.x()),
                                                 static_cast<float>(p.y()),
                                                 static_cast<float>(p.z())});
      }
      for (const Eigen::Vector3i& t : mesh.triangles) {
        out.indices.insert(out.indices.end(), {static_cast<std::uint32_t>(t[0]),
                                               static_cast<std::uint32_t>(t[1]),
                                               static_cast<std::uint32_t>(t[2])});
      }
    } else {
      // Start from the cell of a uniform surface sampling at the share, grow by 1.5x until it fits.
      const Eigen::AlignedBox3d box = mesh.Bounds();
      double area = 0.0;
      for (const Eigen::Vector3i& t : mesh.triangles) {
        area += 0.5 * (mesh.vertices_I[t[1]] - mesh.vertices_I[t[0]])
                          .cross(mesh.vertices_I[t[2]] - mesh.vertices_I[t[0]])
                          .norm();
      }
      double cell = std::max(std::sqrt(2.0 * area / std::max(share, 1.0)),
                             1e-6 * std::max(1.0, box.diagonal().norm()));
      for (int round = 0; round < 60; ++round, cell *= 1.5) {
        Cluster(mesh, origin_I, cell, &out);
        if (out.indices.size() / 3 <= std::max(share, 1.0)) break;
      }
    }
    meshes.push_back(std::move(out));
  }
  return meshes;
}

}  // namespace hoverguard
