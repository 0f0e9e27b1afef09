#include "src/world/terrain.h"

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "tests/world/test_geometry.h"

namespace hoverguard {
namespace {

// 3 rows x 4 columns, h = 10 r + c (row 0 the lowest).
HeightGrid Ramp() {
  HeightGrid grid;
  grid.rows = 3;
  grid.columns = 4;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) grid.heights.push_back(10.0 * r + c);
  }
  return grid;
}

Eigen::Vector3d Normal(const TriangleMesh& mesh, const Eigen::Vector3i& t) {
  return (mesh.vertices_I[t[1]] - mesh.vertices_I[t[0]]).cross(mesh.vertices_I[t[2]] - mesh.vertices_I[t[0]]);
}

std::string Error(const HeightGrid& grid, const HeightfieldPlacement& placement) {
  try {
    MakeHeightfield("t", grid, placement, "objects[0].path = g.pgm");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(MakeHeightfield, CentredGridRowsRunSouthColumnsEastHeightsUp) {
  HeightfieldPlacement placement;
  placement.cell_size = 2.0;
  placement.origin = Eigen::Vector3d(100, -50, 5);
  const WorldObject t = MakeHeightfield("terrain", Ramp(), placement, "p");
  EXPECT_EQ(t.kind, ObjectKind::kHeightfield);
  EXPECT_EQ(t.name, "terrain");
  ASSERT_EQ(t.mesh.vertices_I.size(), 12u);
  EXPECT_EQ(t.mesh.triangles.size(), 2u * 2u * 3u);
  // Row 0 is the north edge: x = 100 + 2 (1 - 0); column 0 the west: y = -50 + 2 (0 - 1.5).
  EXPECT_TRUE(t.mesh.vertices_I[0].isApprox(Eigen::Vector3d(102, -53, 5)));
  // Row 2, column 3: x = 100 - 2, y = -50 + 3, h = 23 above the datum at z = 5.
  EXPECT_TRUE(t.mesh.vertices_I[11].isApprox(Eigen::Vector3d(98, -47, 5 - 23)));
  EXPECT_TRUE(t.pose_IO.translation().isApprox(placement.origin));
  EXPECT_TRUE(t.size.isApprox(Eigen::Vector3d(4, 6, 23)));
  // Every triangle faces up (NED -z), and a vertical ray meets the surface at the interpolated
  // heights of its triangle (here all on the plane h = 10 r + c).
  for (const Eigen::Vector3i& tri : t.mesh.triangles) EXPECT_LT(Normal(t.mesh, tri).z(), 0.0);
  EXPECT_NEAR(testing::RayMesh({100, -50 + 0.5, -100}, {0, 0, 1}, t.mesh), 100 + 5 - 11.75, 1e-12);
  EXPECT_NEAR(MaxSlopeDegrees(t.mesh), std::atan(std::hypot(10.0 / 2, 1.0 / 2)) * 180 / M_PI, 1e-9);
}

TEST(MakeHeightfield, CornerAnchorFirstRowSouthAndYaw) {
  HeightfieldPlacement placement;
  placement.cell_size = 1.0;
  placement.anchor = GridAnchor::kCorner;
  placement.first_row_south = true;
  const WorldObject south = MakeHeightfield("t", Ramp(), placement, "p");
  // Row 0 column 0 at the origin; rows run north.
  EXPECT_TRUE(south.mesh.vertices_I[0].isApprox(Eigen::Vector3d(0, 0, 0)));
  EXPECT_TRUE(south.mesh.vertices_I[4].isApprox(Eigen::Vector3d(1, 0, -10)));
  for (const Eigen::Vector3i& tri : south.mesh.triangles) EXPECT_LT(Normal(south.mesh, tri).z(), 0.0);
  // Yaw 90 about the anchor: the column axis (east) turns south.
  placement.first_row_south = false;
  placement.yaw_deg = 90;
  const WorldObject yawed = MakeHeightfield("t", Ramp(), placement, "p");
  EXPECT_TRUE(yawed.mesh.vertices_I[3].isApprox(Eigen::Vector3d(-3, 0, -3), 1e-12));
  EXPECT_TRUE(yawed.mesh.vertices_I[4].isApprox(Eigen::Vector3d(0, -1, -10), 1e-12));
  for (const Eigen::Vector3i& tri : yawed.mesh.triangles) EXPECT_LT(Normal(yawed.mesh, tri).z(), 0.0);
}

TEST(MakeHeightfield, SmallOrNonFiniteGridsAreRefusedWithTheSource) {
  HeightGrid line;
  line.rows = 1;
  line.columns = 5;
  line.heights.assign(5, 0.0);
  EXPECT_EQ(Error(line, {}), "objects[0].path = g.pgm: a grid of 1 rows x 5 columns: a heightfield "
                             "needs at least 2 x 2 samples");
  HeightGrid bad = Ramp();
  bad.heights[6] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(Error(bad, {}), "objects[0].path = g.pgm: height inf at row 1, column 2: must be finite");
  HeightfieldPlacement placement;
  placement.cell_size = 0;
  EXPECT_THROW(placement.Validate("objects[0]"), std::invalid_argument);
}

TEST(HeightsFromImage, OffsetPlusScaleTimesTheStoredValue) {
  GridImage image;
  image.rows = 1;
  image.columns = 2;
  image.values = {0, 65535};
  const HeightGrid grid = HeightsFromImage(image, 0.001, -5.0);
  EXPECT_DOUBLE_EQ(grid.heights[0], -5.0);
  EXPECT_DOUBLE_EQ(grid.heights[1], 60.535);
}

TEST(GenerateFractalTerrain, SeededSpansTheReliefAndIsSmooth) {
  FractalTerrainConfig config;
  config.size = {100, 60};
  config.cell_size = 1.0;
  config.relief = 12.0;
  config.wavelength = 40.0;
  std::mt19937_64 a(7), b(7), c(8);
  const HeightGrid ga = GenerateFractalTerrain(config, a);
  EXPECT_EQ(ga.rows, 101);
  EXPECT_EQ(ga.columns, 61);
  EXPECT_EQ(ga.heights, GenerateFractalTerrain(config, b).heights);
  EXPECT_NE(ga.heights, GenerateFractalTerrain(config, c).heights);
  const auto [lo, hi] = std::minmax_element(ga.heights.begin(), ga.heights.end());
  EXPECT_EQ(*lo, 0.0);
  EXPECT_NEAR(*hi, 12.0, 1e-12);
  // Heights scale with the relief.
  config.relief = 24.0;
  std::mt19937_64 e(7);
  const HeightGrid twice = GenerateFractalTerrain(config, e);
  for (std::size_t k = 0; k < ga.heights.size(); k += 97) EXPECT_NEAR(twice.heights[k], 2 * ga.heights[k], 1e-12);
  // One octave: at the lattice rows (every wavelength / cell_size = 40 rows) the quintic blend
  // has zero first and second derivatives across the rows, so the central difference there is
  // tiny (third order), unlike elsewhere.
  config.octaves = 1;
  std::mt19937_64 d(7);
  const HeightGrid one = GenerateFractalTerrain(config, d);
  double at_lattice = 0, elsewhere = 0;
  for (int r = 1; r + 1 < one.rows; ++r) {
    for (int k = 0; k < one.columns; ++k) {
      const double diff = std::abs(one.At(r + 1, k) - one.At(r - 1, k));
      (r % 40 == 0 ? at_lattice : elsewhere) = std::max(r % 40 == 0 ? at_lattice : elsewhere, diff);
    }
  }
  EXPECT_LT(at_lattice, 0.03);
  EXPECT_GT(elsewhere, 0.3);
}

TEST(GenerateFractalTerrain, BadConfigsNameTheirField) {
  FractalTerrainConfig config;
  config.octaves = 13;
  EXPECT_THROW(config.Validate("objects[1]"), std::invalid_argument);
  config = FractalTerrainConfig();
  config.cell_size = 500;
  try {
    config.Validate("objects[1]");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "objects[1].size[0] = 200: less than one cell (objects[1].cell_size = 500)");
  }
  config = FractalTerrainConfig();
  config.cell_size = 0.01;
  try {
    config.Validate("objects[1]");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("objects[1].cell_size = 0.01: 400040001 samples, more than the limit of 4194304"),
              std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hoverguard
