#include "src/world/mesh_header_check.h"

#include <chrono>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "src/world/mesh_import.h"
#include "src/world/world_model.h"
#include "tests/scratch_dir.h"

namespace hoverguard {
namespace {

const std::string kData = std::string(HOVERGUARD_SOURCE_DIR) + "/tests/world/data/";

std::string HeaderError(const std::string& file) {
  try {
    CheckMeshHeader(kData + file, std::filesystem::file_size(kData + file));
  } catch (const MeshImportError& e) {
    return e.what();
  }
  return "(no error)";
}

// Each header claims more elements than its file can hold: refused by the header check alone
// (CheckMeshHeader never runs assimp), naming the count and the sizes.
TEST(CheckMeshHeader, CountsTheFileCannotHoldAreRefused) {
  struct Case {
    const char* file;
    const char* reason;
  };
  for (const Case& c : {
           // 309 bytes claiming 4e9 faces: assimp 5.2.5 allocated 16 GB for a minute.
           Case{"off_huge_face_count.off",
                "OFF: the header claims 4000000000 faces of at least 2 bytes each (8000000000 bytes), but "},
           Case{"ply_ascii_huge_count.ply",
                "PLY: the header claims 3000000000 'face' elements of at least 2 bytes each"},
           Case{"ply_binary_huge_count.ply",
                "PLY: the header claims 1000000 'vertex' elements of at least 12 bytes each (12000000 "
                "bytes), but 49 bytes follow"},
           Case{"stl_truncated_binary.stl",
                "binary STL: the header claims 1000 triangles, which need 84 + 50 x 1000 = 50084 bytes, "
                "but the file has 184"},
           // 84 + 50 n wraps to the file's size in 32 bits: assimp would read it as binary.
           Case{"stl_wrapping_count.stl", "claims 2147483650 triangles"},
           // A byte 0xff in a <p> list (found by fuzzing: in a 17 KB file it made assimp 5.2.5
           // allocate 2.4 GB).
           Case{"collada_stray_index_byte.dae",
                "Collada: the index list <p> at byte 2720 holds '\\xff' at byte 2727, not an index"},
           // GLBs found by fuzzing: 25 bytes claiming 4 GB, on which assimp 5.2.5 allocated 3.5 GB
           // for the JSON chunk; an exported GLB with 3 bytes inserted into its JSON chunk's
           // length (assimp allocated 2.2 GB). Named .glb; a GLB is recognised by its signature.
           Case{"gltf_binary_huge_json_chunk.glb",
                "binary glTF: the header claims a length of 4294908496 bytes, but the file has 25"},
           Case{"gltf_binary_huge_buffer.glb",
                "binary glTF: the JSON chunk claims 2037149940 bytes, which need 20 + 2037149940 = "
                "2037149960 bytes, but the file has 6765: refused before assimp"},
       }) {
    const std::string message = HeaderError(c.file);
    EXPECT_EQ(message.rfind(kData + c.file + ": ", 0), 0u) << message;
    EXPECT_NE(message.find(c.reason), std::string::npos) << c.file << ": " << message;
  }
}

TEST(CheckMeshHeader, ConsistentHeadersPass) {
  for (const char* file : {"off_ok.off", "ply_binary_ok.ply", "stl_ok_binary.stl",
                           "ply_face_without_indices.ply", "two_parts.obj",
                           "y_up_triangle_assimp_export.dae", "small_room_assimp_export.glb"}) {
    EXPECT_EQ(HeaderError(file), "(no error)") << file;
  }
  const std::string meshes = std::string(HOVERGUARD_SOURCE_DIR) + "/meshes/";
  for (const char* file : {"wall_window.ply", "tree_trunk.stl"}) {
    EXPECT_NO_THROW(CheckMeshHeader(meshes + file, std::filesystem::file_size(meshes + file))) << file;
  }
}

// A Collada file (assimp's export of y_up_triangle.obj) passes the check and imports whole.
TEST(CheckMeshHeader, ColladaWithIntegerIndexListsImports) {
  MeshImportConfig config;
  config.file = kData + "y_up_triangle_assimp_export.dae";
  const MeshImportResult result = ImportMesh(config, "m");
  ASSERT_EQ(result.objects.size(), 1u);
  EXPECT_EQ(result.objects[0].mesh.triangles.size(), 1u);
  EXPECT_EQ(result.objects[0].mesh.vertices_I.size(), 3u);
}

// A GLB (assimp's export of meshes/small_room.obj) passes the check and imports whole: the
// triangles of the OBJ it was written from.
TEST(CheckMeshHeader, ExportedGlbImportsWhole) {
  MeshImportConfig glb_config;
  glb_config.file = kData + "small_room_assimp_export.glb";
  MeshImportConfig obj_config;
  obj_config.file = std::string(HOVERGUARD_SOURCE_DIR) + "/meshes/small_room.obj";
  const WorldModel glb{"glb", ImportMesh(glb_config, "m").objects};
  const WorldModel obj{"obj", ImportMesh(obj_config, "m").objects};
  EXPECT_GT(obj.TriangleCount(), 0u);
  EXPECT_EQ(glb.TriangleCount(), obj.TriangleCount());
}

// A GLB is checked by its signature whatever its extension: assimp 5.2.5 hands a file the
// readers of its extension decline to the reader whose signature matches.
TEST(CheckMeshHeader, GlbUnderAnotherExtensionIsCheckedToo) {
  const testing::ScratchDir scratch("mesh_header_glb_as_fbx");
  const std::string file = scratch.Path("huge_json_chunk.fbx");
  std::filesystem::copy_file(kData + "gltf_binary_huge_json_chunk.glb", file);
  try {
    CheckMeshHeader(file, std::filesystem::file_size(file));
    FAIL() << "passed";
  } catch (const MeshImportError& e) {
    EXPECT_NE(std::string(e.what()).find(file + ": binary glTF: the header claims a length of 4294908496 bytes"),
              std::string::npos)
        << e.what();
  }
}

// Through ImportMesh: the 309-byte OFF is refused before assimp runs. (Loosely timed: assimp
// would spend tens of seconds allocating; the check reads 309 bytes.)
TEST(CheckMeshHeader, ImportRefusesTheHugeOffBeforeAssimp) {
  MeshImportConfig config;
  config.file = kData + "off_huge_face_count.off";
  const auto start = std::chrono::steady_clock::now();
  try {
    ImportMesh(config, "m");
    FAIL() << "imported";
  } catch (const MeshImportError& e) {
    EXPECT_NE(std::string(e.what()).find("refused before assimp"), std::string::npos) << e.what();
  }
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 5.0);
}

}  // namespace
}  // namespace hoverguard
