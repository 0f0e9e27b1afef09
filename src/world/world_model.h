#pragma once
// The world as every consumer sees it: obstacles as triangle meshes in the inertial NED frame
// (x north, y east, z down, metres). Built once by the loader; Embree's scene (sensing/) and
// FCL's BVHs (src/validation/) are both made from these same triangles.

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace hoverguard {

struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices_I;  // [m], world frame
  std::vector<Eigen::Vector3i> triangles;   // vertex indices, counter-clockwise seen from outside

  // Removes triangles whose area is below min_area [m^2] or that repeat a vertex index;
  // returns how many were removed. Unreferenced vertices are kept.
  std::size_t DropDegenerateTriangles(double min_area = 1e-12);
  Eigen::AlignedBox3d Bounds() const;
};

// kGroundPlane and kHeightfield are sheets over a solid below them (NED: +z): a point under the
// sheet is inside. kHeightfield is a terrain z(x, y) on a grid (one triangle pair per cell).
enum class ObjectKind { kMesh, kBox, kCylinder, kSphere, kGroundPlane, kHeightfield };
const char* ObjectKindName(ObjectKind kind);  // "mesh", "box", "cylinder", "sphere", "ground", "heightfield"

// One obstacle: the unit of ground-truth clearance and of plane extraction.
struct WorldObject {
  int id = 0;             // its index in WorldModel::objects
  std::string name;       // from the world file, or "<generator>/<index>"
  ObjectKind kind = ObjectKind::kMesh;
  TriangleMesh mesh;      // triangulated surface, world frame
  // Primitives keep their analytic description (for analytic checks); meshes leave it unset.
  Eigen::Isometry3d pose_IO = Eigen::Isometry3d::Identity();  // object frame O in I
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // box: full extents; cylinder: (r, r, length
                                                   // along O's z); sphere: (r, r, r); ground: (side, side, 0)
  // heightfield: O is the grid frame (terrain.h): origin at the grid's anchor (its centre or its
  // first sample) on the datum (height 0), x north and y east before the grid's yaw, z down;
  // size = (extent along O's x, extent along O's y, highest minus lowest sample) [m].
};

struct WorldModel {
  std::string source;  // the file it was loaded from, or a description
  std::vector<WorldObject> objects;

  std::size_t TriangleCount() const;
  Eigen::AlignedBox3d Bounds() const;
};

}  // namespace hoverguard
