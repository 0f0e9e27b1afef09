#pragma once
// Mesh files read with assimp (the formats of kMeshExtensions) into world objects in NED.
// assimp stays inside mesh_import.cc: consumers never see its headers.

#include <array>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "src/world/frames.h"
#include "src/world/world_model.h"

namespace hoverguard {

// The file extensions ImportMesh reads (case-insensitive): the formats CAD, GIS and modelling
// tools export buildings and terrain in. assimp 5.2.5 reads ~70, but its readers of the others
// crash on malformed files (its LightWave scene reader reads through a null pointer, found by
// mesh_import_fuzz), so a file of another extension is refused before assimp opens it, and only
// the readers of these formats stay registered (assimp falls back to guessing the format by
// signature over all its readers when the ones of an extension decline a file).
inline constexpr std::array<const char*, 10> kMeshExtensions = {
    "obj", "stl", "ply", "off", "gltf", "glb", "dae", "fbx", "3ds", "ifc"};

// A mesh file that cannot be used: unreadable (missing, a symbolic link loop or a dangling
// link, not a regular file), an extension not in kMeshExtensions, not a mesh, a header claiming more elements than the file holds,
// no triangles, non-finite vertices.
// The message starts with the file's path.
class MeshImportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A mesh whose vertices leave the limits of world_limits.h once scaled and placed; `cause` says
// which input put them there.
class MeshPlacementError : public MeshImportError {
 public:
  enum class Cause { kFileCoordinates, kScale, kPose };
  MeshPlacementError(const std::string& message, Cause cause) : MeshImportError(message), cause_(cause) {}
  Cause cause() const { return cause_; }

 private:
  Cause cause_;
};

struct MeshImportConfig {
  std::string file;                                 // path of the mesh file
  // File units to metres, per file axis, applied before the frame conversion; each > 0.
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();
  MeshFrame frame = MeshFrame::kNed;                // the axes the file is written in
  // Placement of the converted mesh in I: v_I = pose_IO * R_IF * (scale .* (T_node * v_file)),
  // T_node the file's own node transforms (file units).
  Eigen::Isometry3d pose_IO = Eigen::Isometry3d::Identity();
  bool split_nodes = false;          // false: one object per file; true: one per assimp node
  double min_triangle_area = 1e-12;  // [m^2], >= 0: smaller triangles (after scaling) are dropped

  void Validate(const std::string& path) const;
};

struct MeshImportResult {
  std::vector<WorldObject> objects;  // kind kMesh, pose_IO and size unset
  std::size_t triangles_read = 0;    // triangles in the file, before dropping
  std::size_t dropped_degenerate = 0;
  std::size_t ignored_points = 0;    // point and line primitives in the file (not obstacles)
  std::size_t ignored_lines = 0;
  // The file's coordinates after its node transforms, before scale, frame and pose: which of
  // the file and the world file's fields put a vertex out of range (world_limits.h).
  Eigen::AlignedBox3d file_bounds;
  // What assimp warned of or reported as an error while still returning a scene (a face
  // dropped, an index clamped, a count that did not match): "<message>" or "<message> (x<n>)",
  // in order of first appearance. Each is also logged (spdlog warn) with the file's path.
  std::vector<std::string> warnings;
};

// Reads `config.file`. Its header is checked first (mesh_header_check.h): element counts that
// the file's size cannot hold are refused before assimp allocates for them. Objects are named `name` (one per file) or `name/<node name>`
// (`name/<k>` for unnamed nodes) with split_nodes. Degenerate triangles are dropped with a
// spdlog warning naming the file and count. Throws MeshImportError for a file that cannot be
// used, MeshPlacementError for vertices out of the world's limits (non-finite, beyond
// |coordinate| <= 1e8 m, a file spanning more than 1e5 m or less than 1 mm once scaled),
// std::invalid_argument for a bad config.
MeshImportResult ImportMesh(const MeshImportConfig& config, const std::string& name);

}  // namespace hoverguard
