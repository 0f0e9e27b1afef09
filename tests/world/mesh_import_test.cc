#include "src/world/mesh_import.h"

#include <cmath>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "tests/scratch_dir.h"
#include "tests/world/test_geometry.h"

namespace hoverguard {
namespace {

const std::string kData = std::string(HOVERGUARD_SOURCE_DIR) + "/tests/world/data/";

MeshImportConfig Config(const std::string& file) {
  MeshImportConfig config;
  config.file = kData + file;
  return config;
}

// The MeshImportError message for `file`, or "(no error)".
std::string ImportError(const std::string& file) {
  try {
    ImportMesh(Config(file), "m");
  } catch (const MeshImportError& e) {
    return e.what();
  }
  return "(no error)";
}

Eigen::Vector3d Normal(const TriangleMesh& mesh, int k) {
  const Eigen::Vector3i& t = mesh.triangles[k];
  return (mesh.vertices_I[t[1]] - mesh.vertices_I[t[0]])
      .cross(mesh.vertices_I[t[2]] - mesh.vertices_I[t[0]])
      .normalized();
}

TEST(ImportMesh, YUpTriangleLandsWhereTheFrameConventionSays) {
  MeshImportConfig config = Config("y_up_triangle.obj");  // (0,0,0), (1,0,0), (0,2,0), normal +z
  config.frame = MeshFrame::kYUp;
  const MeshImportResult r = ImportMesh(config, "tri");
  ASSERT_EQ(r.objects.size(), 1u);
  const TriangleMesh& mesh = r.objects[0].mesh;
  ASSERT_EQ(mesh.triangles.size(), 1u);
  const Eigen::Vector3i& t = mesh.triangles[0];
  // x right -> east (+y), y up -> -z, z toward the viewer -> south (-x).
  EXPECT_TRUE(mesh.vertices_I[t[0]].isApprox(Eigen::Vector3d(0, 0, 0)));
  EXPECT_TRUE(mesh.vertices_I[t[1]].isApprox(Eigen::Vector3d(0, 1, 0)));
  EXPECT_TRUE(mesh.vertices_I[t[2]].isApprox(Eigen::Vector3d(0, 0, -2)));
  // It faced the viewer (+z in the file); it faces south in NED.
  EXPECT_TRUE(Normal(mesh, 0).isApprox(Eigen::Vector3d(-1, 0, 0)));
  EXPECT_EQ(r.objects[0].name, "tri");
  EXPECT_EQ(r.objects[0].kind, ObjectKind::kMesh);
}

TEST(ImportMesh, ScaleIsInFileAxesThenFrameThenPose) {
  MeshImportConfig config = Config("y_up_triangle.obj");
  config.frame = MeshFrame::kYUp;
  config.scale = Eigen::Vector3d(3, 0.5, 1);  // file x times 3, file y (up) halved
  config.pose_IO = Eigen::Isometry3d::Identity();
  config.pose_IO.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  config.pose_IO.translation() = Eigen::Vector3d(10, 20, -5);
  const TriangleMesh mesh = ImportMesh(config, "tri").objects[0].mesh;
  const Eigen::Vector3i& t = mesh.triangles[0];
  // (1,0,0)_F -> scaled (3,0,0) -> NED (0,3,0) -> yaw 90: (-3,0,0) -> + p.
  EXPECT_TRUE(mesh.vertices_I[t[1]].isApprox(Eigen::Vector3d(7, 20, -5)));
  // (0,2,0)_F -> (0,1,0) -> NED (0,0,-1) -> yaw leaves z -> + p.
  EXPECT_TRUE(mesh.vertices_I[t[2]].isApprox(Eigen::Vector3d(10, 20, -6)));
}

TEST(ImportMesh, MirroringNodeTransformKeepsTrianglesFacingOutward) {
  // glTF node: scale (-1, 1, 1), translation (0, 0, 2); the triangle (0,0,0), (1,0,0), (0,1,0)
  // faces +z in the file before the mirror, and still must afterwards.
  const MeshImportResult r = ImportMesh(Config("mirrored_triangle.gltf"), "g");
  const TriangleMesh& mesh = r.objects[0].mesh;
  ASSERT_EQ(mesh.triangles.size(), 1u);
  EXPECT_TRUE(Normal(mesh, 0).isApprox(Eigen::Vector3d(0, 0, 1)));
  const Eigen::AlignedBox3d b = mesh.Bounds();
  EXPECT_TRUE(b.min().isApprox(Eigen::Vector3d(-1, 0, 2)));
  EXPECT_TRUE(b.max().isApprox(Eigen::Vector3d(0, 1, 2)));
}

TEST(ImportMesh, OneObjectPerFileOrPerNode) {
  const MeshImportResult whole = ImportMesh(Config("two_parts.obj"), "parts");
  ASSERT_EQ(whole.objects.size(), 1u);
  EXPECT_EQ(whole.objects[0].mesh.triangles.size(), 3u);
  MeshImportConfig config = Config("two_parts.obj");
  config.split_nodes = true;
  const MeshImportResult split = ImportMesh(config, "parts");
  ASSERT_EQ(split.objects.size(), 2u);
  EXPECT_EQ(split.objects[0].name, "parts/left");
  EXPECT_EQ(split.objects[0].mesh.triangles.size(), 1u);
  EXPECT_EQ(split.objects[1].name, "parts/right");
  EXPECT_EQ(split.objects[1].mesh.triangles.size(), 2u);
  EXPECT_NEAR(split.objects[1].mesh.Bounds().min().x(), 5.0, 1e-12);
}

TEST(ImportMesh, DegenerateTrianglesAreDroppedAndCounted) {
  const MeshImportResult r = ImportMesh(Config("degenerate.obj"), "d");
  EXPECT_EQ(r.triangles_read, 4u);
  EXPECT_EQ(r.dropped_degenerate, 2u);
  EXPECT_EQ(r.objects[0].mesh.triangles.size(), 2u);
  // A larger threshold drops the small ones too: scaled by 0.1 the good ones have 0.005 m^2.
  MeshImportConfig config = Config("degenerate.obj");
  config.scale = Eigen::Vector3d::Constant(0.1);
  config.min_triangle_area = 0.01;
  EXPECT_THROW(
      {
        try {
          ImportMesh(config, "d");
        } catch (const MeshImportError& e) {
          EXPECT_NE(std::string(e.what()).find("all 4 triangles are degenerate"), std::string::npos);
          throw;
        }
      },
      MeshImportError);
}

TEST(ImportMesh, UnusableFilesAreRefusedWithTheFileAndTheReason) {
  struct Case {
    const char* file;
    const char* reason;
  };
  for (const Case& c : {
           Case{"truncated.obj", "assimp cannot read it"},  // a face cut to two indices
           Case{"garbage.stl", "binary STL: the header claims 710977657 triangles"},
           Case{"not_a_mesh.stl", "assimp cannot read it"},
           Case{"empty.obj", "empty file"},
           Case{"no_faces.obj", "contains no faces"},
           Case{"points_lines.obj", "only points and lines (3 points, 2 lines), no triangles"},
           // Cut after 2 of its 3 vertices: assimp 5.2.5 would load a point from it.
           Case{"truncated.ply", "PLY: the header claims 3 'vertex' elements of at least 6 bytes"},
           Case{"nan_vertex.obj", "non-finite vertex coordinate (nan, 0, 0)"},
           Case{"bad_index.obj", "vertex index out of range"},
           Case{"missing.obj", "no such file"},
           // assimp 5.2.5 never returns on these; refused before it sees them.
           // (files found by fuzzing).
           Case{"ply_header_truncated.ply", "PLY header without an end_header line"},
           Case{"ply_header_unterminated.ply", "PLY header line 8 'property ement face 1': malformed"},
           // Extensions outside kMeshExtensions are refused before assimp opens the file: its
           // LightWave scene reader reads through a null pointer on this one (found by fuzzing).
           Case{"lightwave_scene_null_read.lws", "extension '.lws' is not a mesh format hoverguard reads (obj, stl, ply, off, gltf, glb, dae, fbx, 3ds, ifc;"},
           Case{"ply_header_truncated.mesh", "extension '.mesh' is not a mesh format"},
           // A DirectX file named .gltf: both glTF readers decline it, and assimp's guess by
           // signature would read it with its DirectX reader; only the readers of
           // kMeshExtensions are registered, so it is refused.
           Case{"directx_named_gltf.gltf", "assimp cannot read it"},
           // assimp 5.2.5's glTF 2 reader reads through a null pointer on this GLB (an
           // exported one with a byte inserted, found by fuzzing): read first in a child
           // process, whose crash is the refusal.
           Case{"gltf_binary_null_read.glb", "assimp crashed (signal 11, Segmentation fault) reading it"},
           // A 6.7 KB GLB on which assimp allocates 2.2 GB (found by fuzzing): its JSON chunk's
           // claimed length is refused by the header check (mesh_header_check.h). (Before that
           // check, by the child's limit of 256 MiB + 64 bytes per byte of the file.)
           Case{"gltf_binary_huge_buffer.glb", "binary glTF: the JSON chunk claims 2037149940 bytes"},
           Case{"ply_header_nul.ply", "PLY header line 11 '\\x00end_header': a control character"},
           Case{"ply_header_mangled.ply", "PLY header line 3 'element vertex\\x103': a control character"},
           // assimp 5.2.5 aborts on an assertion in aiProcess_Triangulate for this one.
           Case{"ply_face_without_indices.ply", "of mesh 0 has no vertex indices"},
           Case{"", "not a regular file"},  // the data folder itself
       }) {
    const std::string message = ImportError(c.file);
    EXPECT_EQ(message.rfind(kData + c.file + ": ", 0), 0u) << message;
    EXPECT_NE(message.find(c.reason), std::string::npos) << c.file << ": " << message;
  }
}

// The extension is compared without regard to case (CAD tools on Windows write BUILDING.OBJ).
TEST(ImportMesh, ExtensionsAreCaseInsensitive) {
  const testing::ScratchDir scratch("mesh_case");
  const std::string file = scratch.Path("Y_UP_TRIANGLE.OBJ");
  std::filesystem::copy_file(kData + "y_up_triangle.obj", file, std::filesystem::copy_options::overwrite_existing);
  MeshImportConfig config;
  config.file = file;
  EXPECT_EQ(ImportMesh(config, "m").objects.at(0).mesh.triangles.size(), 1u);
}

// A file assimp reads only in part: a warning naming the file and what assimp dropped, kept in
// the result (and logged), never silence; a clamped index is refused.
TEST(ImportMesh, PartialLoadsWarnAndClampedIndicesAreRefused) {
  // Its second face has no index: assimp drops it and loads the other two.
  const MeshImportResult r = ImportMesh(Config("off_empty_face.off"), "m");
  EXPECT_EQ(r.objects[0].mesh.triangles.size(), 2u);
  ASSERT_EQ(r.warnings.size(), 2u);
  EXPECT_EQ(r.warnings[0], "OFF: Faces with zero indices aren't allowed");
  EXPECT_EQ(r.warnings[1], "OFF: The number of faces in the header is incorrect");
  // A whole file reads without warnings.
  EXPECT_TRUE(ImportMesh(Config("off_ok.off"), "m").warnings.empty());
  EXPECT_TRUE(ImportMesh(Config("two_parts.obj"), "m").warnings.empty());
  // Face 1 refers to vertex 7 of 4: assimp would clamp it to vertex 3.
  EXPECT_NE(ImportError("off_bad_index.off")
                .find("vertex index out of range (assimp: 'OFF: Vertex index is out of range'"),
            std::string::npos)
      << ImportError("off_bad_index.off");
  // Fewer vertices than the header says: refused, with what assimp logged.
  EXPECT_NE(ImportError("off_missing_vertices.off")
                .find("(assimp's log: OFF: The number of faces in the header is incorrect)"),
            std::string::npos)
      << ImportError("off_missing_vertices.off");
}

TEST(ImportMesh, SymbolicLinkLoopsAndDanglingLinksAreNamed) {
  namespace fs = std::filesystem;
  const testing::ScratchDir scratch("links");
  const fs::path& dir = scratch.path();
  fs::create_symlink(dir / "b.obj", dir / "a.obj");
  fs::create_symlink(dir / "a.obj", dir / "b.obj");
  fs::create_symlink(dir / "gone.obj", dir / "dangling.obj");
  MeshImportConfig config;
  auto error = [&](const std::string& name) {
    config.file = (dir / name).string();
    try {
      ImportMesh(config, "m");
    } catch (const MeshImportError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(error("a.obj"),
            (dir / "a.obj").string() + ": too many levels of symbolic links (a symbolic link loop)");
  EXPECT_EQ(error("dangling.obj"), (dir / "dangling.obj").string() +
                                       ": a symbolic link to a missing file (" +
                                       (dir / "gone.obj").string() + ")");
}

// Vertices pushed out of the world's limits (world_limits.h) by the scale or the pose: refused
// before any triangle is dropped, with the cause.
TEST(ImportMesh, ScaleOrPoseBeyondTheLimitsIsRefusedWithItsCause) {
  using Cause = MeshPlacementError::Cause;
  auto cause = [](const MeshImportConfig& config, const std::string& reason) {
    try {
      ImportMesh(config, "m");
    } catch (const MeshPlacementError& e) {
      EXPECT_NE(std::string(e.what()).find(reason), std::string::npos) << e.what();
      return e.cause();
    }
    ADD_FAILURE() << "not refused: " << reason;
    return Cause::kFileCoordinates;
  };
  MeshImportConfig config = Config("two_parts.obj");  // spans 7 m
  config.scale = Eigen::Vector3d::Constant(1e18);
  EXPECT_EQ(cause(config, "the mesh has a vertex at (1e+18, 0, 0) m, beyond |coordinate| <= 1e+08 m"), Cause::kScale);
  config.scale = Eigen::Vector3d::Constant(1e-18);  // would leave only degenerate triangles
  EXPECT_EQ(cause(config, "less than the least object size 0.001 m"), Cause::kScale);
  config.scale = Eigen::Vector3d::Constant(1e5);
  EXPECT_EQ(cause(config, "more than a world's limit of 1e+05 m"), Cause::kScale);
  config.scale = Eigen::Vector3d::Ones();
  config.pose_IO.translation() = Eigen::Vector3d(0, 2e8, 0);
  EXPECT_EQ(cause(config, "beyond |coordinate| <= 1e+08 m"), Cause::kPose);
  // Georeferenced placements within the limits load.
  config.pose_IO.translation() = Eigen::Vector3d(5e6, 6e5, -300);
  EXPECT_NO_THROW(ImportMesh(config, "m"));
}

TEST(ImportMesh, BadConfigIsRefusedWithItsPath) {
  MeshImportConfig config = Config("two_parts.obj");
  config.scale = Eigen::Vector3d(1, -2, 1);
  try {
    ImportMesh(config, "objects[1]");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("objects[1].scale[1] = -2"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hoverguard
