// Fuzz harness: a mesh file through ImportMesh (its extension check, the header check of
// mesh_header_check.h, assimp with only the readers of kMeshExtensions, the project's validation
// and placement). Input: byte 0 picks the file's extension, (byte 0 - '0') mod 11 into
// kMeshExtensions (the digits '0'..'9' pick obj .. ifc, so a seed's first byte is readable) and
// one extension ImportMesh refuses (':', LightWave's lws); the rest is the file's content,
// written to a scratch file on /dev/shm (ImportMesh reads a path, as the world loader does).
// MeshImportError (and MeshPlacementError) is the only exception it may throw
// (src/world/mesh_import.h); an accepted mesh has finite vertices and triangles indexing them.
#include <cstddef>
#include <cstdint>
#include <string>

#include <spdlog/spdlog.h>

#include "src/world/mesh_import.h"
#include "tests/fuzz/fuzz_support.h"

namespace {

std::string Extension(std::uint8_t byte) {
  constexpr std::size_t kCount = hoverguard::kMeshExtensions.size() + 1;
  const std::size_t k = static_cast<std::uint8_t>(byte - '0') % kCount;
  return k < hoverguard::kMeshExtensions.size() ? hoverguard::kMeshExtensions[k] : "lws";
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const bool quiet = [] { spdlog::set_level(spdlog::level::off); return true; }();
  (void)quiet;
  if (size < 1) return 0;
  hoverguard::MeshImportConfig config;
  config.file = hoverguard::fuzz::ScratchDir() + "/input." + Extension(data[0]);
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
