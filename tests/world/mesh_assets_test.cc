// The generator of meshes/ and its check. Each asset is written by the functions below; the test
// compares the committed files with what they write, byte for byte, and loads each with the frame
// and units that meshes/README.md states. To regenerate after a change:
//   HOVERGUARD_WRITE_MESHES=/path/to/meshes ./mesh_assets_test
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "src/world/mesh_import.h"
#include "tests/world/test_geometry.h"

namespace hoverguard {
namespace {

namespace fs = std::filesystem;

std::string Num(double x) {
  if (std::abs(x) < 1e-9) x = 0;  // no "-0", no "1.5e-15" for cos(pi/2)
  char text[32];
  std::snprintf(text, sizeof(text), "%.6g", x);
  return text;
}

struct Polyhedron {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::vector<int>> faces;  // 0-based, counter-clockwise from outside

  // An axis-aligned box [lo, hi], as six quads.
  void AddBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
    const int base = static_cast<int>(vertices.size());
    for (int k = 0; k < 8; ++k) {
      vertices.emplace_back((k & 1) ? hi.x() : lo.x(), (k & 2) ? hi.y() : lo.y(),
                            (k & 4) ? hi.z() : lo.z());
    }
    for (const std::vector<int>& quad : std::vector<std::vector<int>>{
             {0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}}) {
      faces.push_back({base + quad[0], base + quad[1], base + quad[2], base + quad[3]});
    }
  }
};

// OBJ groups: name and polyhedron; faces as polygons (assimp triangulates them).
std::string WriteObj(const std::string& header,
                     const std::vector<std::pair<std::string, Polyhedron>>& groups) {
  std::ostringstream out;
  out << header;
  int base = 1;
  for (const auto& [name, poly] : groups) {
    out << "o " << name << "\n";
    for (const Eigen::Vector3d& v : poly.vertices) {
      out << "v " << Num(v.x()) << " " << Num(v.y()) << " " << Num(v.z()) << "\n";
    }
    for (const std::vector<int>& face : poly.faces) {
      out << "f";
      for (int i : face) out << " " << base + i;
      out << "\n";
    }
    base += static_cast<int>(poly.vertices.size());
  }
  return out.str();
}

// A 6 m x 8 m block, 9 m to the eaves, with a gable roof to 11 m; y up, base on y = 0.
std::string BuildingBlockObj() {
  Polyhedron p;
  const double x = 3, z = 4, eave = 9, ridge = 11;
  p.vertices = {{-x, 0, -z},    {x, 0, -z},    {x, 0, z},    {-x, 0, z},      // 0-3 base
                {-x, eave, -z}, {x, eave, -z}, {x, eave, z}, {-x, eave, z},   // 4-7 eaves
                {0, ridge, -z}, {0, ridge, z}};                               // 8-9 ridge
  p.faces = {{0, 1, 2, 3},                  // bottom, facing -y
             {3, 2, 6, 9, 7},               // front gable (+z), a pentagon
             {1, 0, 4, 8, 5},               // back gable (-z)
             {2, 1, 5, 6},                  // +x wall
             {0, 3, 7, 4},                  // -x wall
             {6, 5, 8, 9},                  // +x roof slope
             {4, 7, 9, 8}};                 // -x roof slope
  return WriteObj(
      "# hoverguard building block: 6 x 8 m footprint, eaves 9 m, ridge 11 m.\n"
      "# Frame y_up (x right, y up, z toward the viewer), metres. Written by\n"
      "# tests/world/mesh_assets_test.cc.\n",
      {{"building_block", p}});
}

// A tapered trunk, radius 25 cm at the foot to 15 cm at 600 cm, 12 facets; z up, centimetres.
std::string TreeTrunkStl() {
  const int n = 12;
  const double r0 = 25, r1 = 15, h = 600;
  std::vector<Eigen::Vector3d> bottom, top;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n;
    bottom.emplace_back(r0 * std::cos(a), r0 * std::sin(a), 0);
    top.emplace_back(r1 * std::cos(a), r1 * std::sin(a), h);
  }
  std::ostringstream out;
  auto facet = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
    const Eigen::Vector3d nrm = (b - a).cross(c - a).normalized();
    out << "  facet normal " << Num(nrm.x()) << " " << Num(nrm.y()) << " " << Num(nrm.z()) << "\n"
        << "    outer loop\n";
    for (const Eigen::Vector3d* v : {&a, &b, &c}) {
      out << "      vertex " << Num(v->x()) << " " << Num(v->y()) << " " << Num(v->z()) << "\n";
    }
    out << "    endloop\n  endfacet\n";
  };
  out << "solid tree_trunk\n";
  const Eigen::Vector3d c0(0, 0, 0), c1(0, 0, h);
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    facet(bottom[i], bottom[j], top[j]);
    facet(bottom[i], top[j], top[i]);
    facet(c1, top[i], top[j]);
    facet(c0, bottom[j], bottom[i]);
  }
  out << "endsolid tree_trunk\n";
  return out.str();
}

// A wall 4 m long (y), 0.2 m thick (x), 3 m high, with a 1.2 m x 1.0 m window whose sill is 1 m
// up; NED (z down), foot on z = 0, centred on x = y = 0. A closed genus-1 solid, 32 triangles.
std::string WallWindowPly() {
  const double tx = 0.1, wy = 2, h = 3, hy = 0.6, sill = 1, top = 2;
  // Ring k = 0..3: outer corners, then the window's corners.
  const double oy[4] = {-wy, wy, wy, -wy}, oz[4] = {0, 0, -h, -h};
  const double iy[4] = {-hy, hy, hy, -hy}, iz[4] = {-sill, -sill, -top, -top};
  std::vector<Eigen::Vector3d> v;
  for (double x : {-tx, tx}) {
    for (int k = 0; k < 4; ++k) v.emplace_back(x, oy[k], oz[k]);  // 0-3 front, 8-11 back
    for (int k = 0; k < 4; ++k) v.emplace_back(x, iy[k], iz[k]);  // 4-7 front, 12-15 back
  }
  std::vector<Eigen::Vector3i> t;
  // The rings below run clockwise seen from outside; quad() emits them reversed.
  auto quad = [&](int a, int b, int c, int d) { t.emplace_back(a, c, b); t.emplace_back(a, d, c); };
  for (int k = 0; k < 4; ++k) {
    const int j = (k + 1) % 4;
    quad(k, 4 + k, 4 + j, j);                // front face ring (x = -0.1), facing -x
    quad(8 + k, 8 + j, 12 + j, 12 + k);      // back face ring (x = +0.1), facing +x
    quad(4 + k, 12 + k, 12 + j, 4 + j);      // window reveal, facing into the hole
    quad(k, j, 8 + j, 8 + k);                // outer ends, bottom and top
  }
  std::ostringstream out;
  out << "ply\nformat ascii 1.0\n"
      << "comment hoverguard wall with a window: 4 m x 0.2 m x 3 m, window 1.2 m x 1.0 m, sill 1 m\n"
      << "comment frame ned (x north, y east, z down), metres; tests/world/mesh_assets_test.cc\n"
      << "element vertex " << v.size() << "\nproperty float x\nproperty float y\nproperty float z\n"
      << "element face " << t.size() << "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const Eigen::Vector3d& p : v) out << Num(p.x()) << " " << Num(p.y()) << " " << Num(p.z()) << "\n";
  for (const Eigen::Vector3i& f : t) out << "3 " << f[0] << " " << f[1] << " " << f[2] << "\n";
  return out.str();
}

// A 4 m x 5 m room, 2.6 m high, walls 0.15 m, a 0.9 m x 2.1 m door in the front (+z) wall, a
// ceiling and a table; y up, floor on y = 0. One OBJ object per part.
std::string SmallRoomObj() {
  const double t = 0.15, x = 2, z = 2.5, h = 2.6, door = 0.45, door_h = 2.1;
  auto box = [](Eigen::Vector3d lo, Eigen::Vector3d hi) {
    Polyhedron p;
    p.AddBox(lo, hi);
    return p;
  };
  Polyhedron front;
  front.AddBox({-x - t, 0, z}, {-door, door_h, z + t});
  front.AddBox({door, 0, z}, {x + t, door_h, z + t});
  front.AddBox({-x - t, door_h, z}, {x + t, h, z + t});
  return WriteObj(
      "# hoverguard small room: 4 m (x) by 5 m (z) inside, 2.6 m high, walls 0.15 m, a door\n"
      "# 0.9 m x 2.1 m in the front (+z) wall, a ceiling and a table. Frame y_up (x right, y up,\n"
      "# z toward the viewer), metres, floor at y = 0. Written by tests/world/mesh_assets_test.cc.\n",
      {{"floor", box({-x - t, -t, -z - t}, {x + t, 0, z + t})},
       {"ceiling", box({-x - t, h, -z - t}, {x + t, h + t, z + t})},
       {"wall_back", box({-x - t, 0, -z - t}, {x + t, h, -z})},
       {"wall_left", box({-x - t, 0, -z}, {-x, h, z})},
       {"wall_right", box({x, 0, -z}, {x + t, h, z})},
       {"wall_front", front},
       {"table", box({0.5, 0, -1.5}, {1.5, 0.75, -0.7})}});
}

struct Asset {
  const char* file;
  std::string (*make)();
};
const Asset kAssets[] = {{"building_block.obj", BuildingBlockObj},
                         {"tree_trunk.stl", TreeTrunkStl},
                         {"wall_window.ply", WallWindowPly},
                         {"small_room.obj", SmallRoomObj}};

const fs::path kMeshes = fs::path(HOVERGUARD_SOURCE_DIR) / "meshes";

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(MeshAssets, CommittedFilesAreWhatTheGeneratorWrites) {
  if (const char* dir = std::getenv("HOVERGUARD_WRITE_MESHES")) {
    for (const Asset& asset : kAssets) std::ofstream(fs::path(dir) / asset.file) << asset.make();
  }
  for (const Asset& asset : kAssets) {
    EXPECT_TRUE(ReadFile(kMeshes / asset.file) == asset.make())
        << "meshes/" << asset.file << " differs from what the generator writes";
  }
}

MeshImportResult Import(const std::string& file, MeshFrame frame, double scale = 1.0,
                        bool split = false) {
  MeshImportConfig config;
  config.file = (kMeshes / file).string();
  config.frame = frame;
  config.scale = Eigen::Vector3d::Constant(scale);
  config.split_nodes = split;
  return ImportMesh(config, file);
}

void ExpectBounds(const Eigen::AlignedBox3d& box, const Eigen::Vector3d& lo,
                  const Eigen::Vector3d& hi, double tol = 1e-6) {
  EXPECT_TRUE(box.min().isApprox(lo, tol) || (box.min() - lo).norm() < tol) << box.min().transpose();
  EXPECT_TRUE(box.max().isApprox(hi, tol) || (box.max() - hi).norm() < tol) << box.max().transpose();
}

TEST(MeshAssets, BuildingBlockIsAClosedGableHouseStandingOnTheGroundInNed) {
  const MeshImportResult r = Import("building_block.obj", MeshFrame::kYUp);
  ASSERT_EQ(r.objects.size(), 1u);
  const TriangleMesh& mesh = r.objects[0].mesh;
  EXPECT_EQ(mesh.triangles.size(), 16u);  // 7 polygons triangulated
  EXPECT_EQ(r.dropped_degenerate, 0u);
  EXPECT_EQ(testing::UnmatchedEdges(mesh), 0);
  EXPECT_NEAR(testing::EnclosedVolume(mesh), 6 * 8 * 9 + 0.5 * 6 * 2 * 8, 1e-9);  // 480 m^3
  // y_up -> NED: file z (8 m, toward the viewer) becomes x, file x (6 m) y, up is -z.
  ExpectBounds(mesh.Bounds(), {-4, -3, -11}, {4, 3, 0});
}

TEST(MeshAssets, TreeTrunkInCentimetresBecomesASixMetreTrunk) {
  const MeshImportResult r = Import("tree_trunk.stl", MeshFrame::kEnu, 0.01);
  ASSERT_EQ(r.objects.size(), 1u);
  const TriangleMesh& mesh = r.objects[0].mesh;
  EXPECT_EQ(mesh.triangles.size(), 48u);
  EXPECT_EQ(testing::UnmatchedEdges(mesh), 0);
  // Frustum of a regular 12-gon: (h/3)(A0 + A1 + sqrt(A0 A1)), A = 3 r^2 for n = 12.
  const double a0 = 3 * 0.25 * 0.25, a1 = 3 * 0.15 * 0.15;
  EXPECT_NEAR(testing::EnclosedVolume(mesh), 6.0 / 3.0 * (a0 + a1 + std::sqrt(a0 * a1)), 1e-6);
  ExpectBounds(mesh.Bounds(), {-0.25, -0.25, -6}, {0.25, 0.25, 0});
}

TEST(MeshAssets, WallWithWindowIsClosedAndTheWindowIsOpen) {
  const MeshImportResult r = Import("wall_window.ply", MeshFrame::kNed);
  ASSERT_EQ(r.objects.size(), 1u);
  const TriangleMesh& mesh = r.objects[0].mesh;
  EXPECT_EQ(mesh.triangles.size(), 32u);
  EXPECT_EQ(testing::UnmatchedEdges(mesh), 0);
  EXPECT_NEAR(testing::EnclosedVolume(mesh), 0.2 * (4 * 3 - 1.2 * 1.0), 1e-6);
  ExpectBounds(mesh.Bounds(), {-0.1, -2, -3}, {0.1, 2, 0});
  const Eigen::Vector3d along_x = Eigen::Vector3d::UnitX();
  EXPECT_TRUE(std::isinf(testing::RayMesh({-5, 0, -1.5}, along_x, mesh)));  // through the window
  EXPECT_NEAR(testing::RayMesh({-5, 1.0, -1.5}, along_x, mesh), 4.9, 1e-6);  // beside it
  EXPECT_NEAR(testing::RayMesh({-5, 0, -0.5}, along_x, mesh), 4.9, 1e-6);    // below the sill
}

TEST(MeshAssets, SmallRoomSplitsIntoItsPartsWithTheDoorFacingSouth) {
  const MeshImportResult r = Import("small_room.obj", MeshFrame::kYUp, 1.0, true);
  std::vector<std::string> names;
  double volume = 0;
  for (const WorldObject& o : r.objects) {
    names.push_back(o.name);
    volume += testing::EnclosedVolume(o.mesh);
  }
  EXPECT_EQ(names, (std::vector<std::string>{"small_room.obj/floor", "small_room.obj/ceiling",
                                             "small_room.obj/wall_back", "small_room.obj/wall_left",
                                             "small_room.obj/wall_right", "small_room.obj/wall_front",
                                             "small_room.obj/table"}));
  const double t = 0.15;
  const double slabs = 2 * (4 + 2 * t) * (5 + 2 * t) * t;
  const double walls = (4 + 2 * t) * 2.6 * t + 2 * 5 * 2.6 * t + ((4 + 2 * t) * 2.6 - 0.9 * 2.1) * t;
  EXPECT_NEAR(volume, slabs + walls + 1.0 * 0.75 * 0.8, 1e-5);  // float vertices
  WorldModel world;
  for (const WorldObject& o : r.objects) world.objects.push_back(o);
  // The door (file +z = NED south, -x) at y = 0, from the floor to 2.1 m: a ray from outside
  // heading north passes it and meets the back wall's inner face at x = 2.5.
  EXPECT_NEAR(testing::RayWorld({-10, 0, -1}, Eigen::Vector3d::UnitX(), world), 12.5, 1e-6);
  EXPECT_NEAR(testing::RayWorld({-10, 1, -1}, Eigen::Vector3d::UnitX(), world), 10 - 2.65, 1e-6);
  EXPECT_NEAR(testing::RayWorld({-10, 0, -2.3}, Eigen::Vector3d::UnitX(), world), 10 - 2.65, 1e-6);
}

}  // namespace
}  // namespace hoverguard
