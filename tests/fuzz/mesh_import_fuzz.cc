// Fuzz harness: a mesh file of any format assimp 5.2.5 reads, through ImportMesh (the header
// check of mesh_header_check.h, assimp, the project's validation and placement). Input: byte 0
// picks the file's extension from kExtensions (assimp's GetExtensionList, the common six first),
// the rest is the file's content, written to a scratch file on /dev/shm (ImportMesh reads a
// path, as the world loader does). MeshImportError (and MeshPlacementError) is the only
// exception it may throw (src/world/mesh_import.h); an accepted mesh has finite vertices and
// triangles indexing them.
#include <cstddef>
#include <cstdint>
#include <iterator>
#include <string>

#include <spdlog/spdlog.h>

#include "src/world/mesh_import.h"
#include "tests/fuzz/fuzz_support.h"

namespace {

const char* const kExtensions[] = {
    "obj", "stl", "ply", "off", "gltf", "glb", "3d", "3ds", "3mf", "ac", "ac3d", "acc", "amf",
    "ase", "ask", "assbin", "b3d", "blend", "bsp", "bvh", "cob", "csm", "dae", "dxf", "enff",
    "fbx", "hmp", "ifc", "ifczip", "iqm", "irr", "irrmesh", "lwo", "lws", "lxo", "md2", "md3",
    "md5anim", "md5camera", "md5mesh", "mdc", "mdl", "mesh", "mesh.xml", "mot", "ms3d", "ndo",
    "nff", "ogex", "pk3", "pmx", "prj", "q3o", "q3s", "raw", "scn", "sib", "smd", "step", "stp",
    "ter", "uc", "vta", "x", "x3d", "x3db", "xgl", "xml", "zae", "zgl"};
constexpr std::size_t kExtensionCount = std::size(kExtensions);

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool quiet = [] { spdlog::set_level(spdlog::level::off); return true; }();
  (void)quiet;
  if (size < 1) return 0;
  hoverguard::MeshImportConfig config;
  config.file = hoverguard::fuzz::ScratchDir() + "/input." + kExtensions[data[0] % kExtensionCount];
  hoverguard::fuzz::WriteBytes(config.file, data + 1, size - 1);
  try {
    const hoverguard::MeshImportResult result = hoverguard::ImportMesh(config, "fuzz");
    for (const hoverguard::WorldObject& object : result.objects) {
      const hoverguard::TriangleMesh& mesh = object.mesh;
      for (const Eigen::Vector3d& vertex : mesh.vertices_I) {
        if (!vertex.allFinite()) hoverguard::fuzz::Broken("accepted a non-finite vertex");
      }
      for (const auto& triangle : mesh.triangles) {
        for (int k = 0; k < 3; ++k) {
          if (triangle[k] < 0 || static_cast<std::size_t>(triangle[k]) >= mesh.vertices_I.size()) {
            hoverguard::fuzz::Broken("a triangle indexes a vertex the mesh does not have");
          }
        }
      }
    }
  } catch (const hoverguard::MeshImportError&) {
  }
  return 0;
}
