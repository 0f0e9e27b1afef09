// The bundled terrain's grid file, meshes/valley_terrain.png, is written by this test from the
// formula below (HOVERGUARD_WRITE_MESHES=<folder> writes it there). The test checks the committed
// file decodes to the formula within one height unit (1 mm), and that the loaded terrain world
// has what its mission needs: a valley along x with a clear floor, sides of 20-35 degrees, hills.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <png.h>

#include "src/world/grid_image.h"
#include "src/world/terrain.h"
#include "src/world/world_loader.h"
#include "tests/world/test_geometry.h"

namespace hoverguard {
namespace {

const std::string kRoot = HOVERGUARD_SOURCE_DIR;

// The grid: 241 rows (north-south) x 193 columns (east-west), 1.25 m apart, centred on
// (120, 0): x from -30 to 270 m north, y from -120 to 120 m east. Row 0 is the north edge.
constexpr int kRows = 241, kColumns = 193;
constexpr double kCell = 1.25;                  // [m]
constexpr double kCenterX = 120.0;              // [m]
constexpr double kHeightUnit = 0.001;           // [m] per grid unit (height_scale)
constexpr double kFloorHalfWidth = 13.0;        // [m]

double Smoothstep(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3 - 2 * t);
}
// min(a, b), rounded over a width k.
double SmoothMin(double a, double b, double k) { return 0.5 * (a + b - std::sqrt((a - b) * (a - b) + k * k)); }

// The valley's centreline (east offset [m]) and the height of its floor [m] at x north [m].
double ValleyCenter(double x) { return 4.0 * std::sin(2 * M_PI * x / 240.0); }
double ValleyFloor(double x) {
  return 0.025 * (x + 30.0) + 1.5 * std::exp(-std::pow((x - 130.0) / 18.0, 2));
}

// Height [m] above the datum at (x north, y east): a valley floor 26 m wide rising 2.5 % to the
// north with a 1.5 m hump at x = 130; its sides rise at tan(theta(x)) with theta between 20 and
// 35 degrees to ridges 19-36 m up (rounded over 8 m); beyond the ridges, rolling hills of up to
// 6 m, faded in over 40 m.
double ValleyHeight(double x, double y) {
  const double theta = (27.5 + 7.5 * std::sin(2 * M_PI * x / 170.0)) * M_PI / 180.0;
  const double offset = y - ValleyCenter(x);
  const double d = std::abs(offset) - kFloorHalfWidth;
  const double r = 4.0;  // rounds the foot of the sides
  const double ramp = d > 0 ? std::tan(theta) * (std::sqrt(d * d + r * r) - r) : 0.0;
  const double ridge = offset > 0 ? 30.0 + 6.0 * std::sin(2 * M_PI * x / 140.0 + 0.7)
                                  : 26.0 + 7.0 * std::sin(2 * M_PI * x / 110.0 + 2.1);
  const double side = SmoothMin(ramp, ridge, 8.0);
  const double beyond = Smoothstep(0.0, 40.0, d - ridge / std::tan(theta));
  const double hills = 3.0 * (1.0 + std::sin(2 * M_PI * x / 70.0 + 0.4) * std::sin(2 * M_PI * y / 55.0 + 1.3));
  return ValleyFloor(x) + std::max(side, 0.0) + beyond * hills;
}

double SampleX(int row) { return kCenterX + (0.5 * (kRows - 1) - row) * kCell; }
double SampleY(int column) { return (column - 0.5 * (kColumns - 1)) * kCell; }

std::vector<std::uint16_t> FormulaGrid() {
  std::vector<std::uint16_t> values(kRows * kColumns);
  for (int r = 0; r < kRows; ++r) {
    for (int c = 0; c < kColumns; ++c) {
      values[r * kColumns + c] =
          static_cast<std::uint16_t>(std::lround(ValleyHeight(SampleX(r), SampleY(c)) / kHeightUnit));
    }
  }
  return values;
}

void WritePng16(const std::string& path, const std::vector<std::uint16_t>& values) {
  FILE* file = std::fopen(path.c_str(), "wb");
  ASSERT_NE(file, nullptr) << path;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  png_init_io(png, file);
  png_set_compression_level(png, 9);
  png_set_IHDR(png, info, kColumns, kRows, 16, PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  std::vector<unsigned char> row(2 * kColumns);
  for (int r = 0; r < kRows; ++r) {
    for (int c = 0; c < kColumns; ++c) {  // PNG samples are big-endian
      row[2 * c] = static_cast<unsigned char>(values[r * kColumns + c] >> 8);
      row[2 * c + 1] = static_cast<unsigned char>(values[r * kColumns + c] & 0xff);
    }
    png_write_row(png, row.data());
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  std::fclose(file);
}

TEST(TerrainAssets, ValleyGridFileIsTheFormula) {
  const std::vector<std::uint16_t> expected = FormulaGrid();
  if (const char* folder = std::getenv("HOVERGUARD_WRITE_MESHES")) {
    WritePng16(std::string(folder) + "/valley_terrain.png", expected);
  }
  const GridImage image = ReadGridImage(kRoot + "/meshes/valley_terrain.png");
  EXPECT_EQ(image.format, "PNG 16-bit");
  ASSERT_EQ(image.rows, kRows);
  ASSERT_EQ(image.columns, kColumns);
  int off = 0;
  for (std::size_t k = 0; k < expected.size(); ++k) {
    off += std::abs(static_cast<int>(image.values[k]) - static_cast<int>(expected[k])) > 1;
  }
  EXPECT_EQ(off, 0) << "samples more than 1 mm from the formula";
}

// Vertical rays against the triangles whose horizontal bounds cover (x, y): brute force over
// 4 m buckets of triangles, independent of the grid layout.
class DownRays {
 public:
  explicit DownRays(const TriangleMesh& mesh) : mesh_(mesh) {
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
      Eigen::AlignedBox2d box;
      for (int k = 0; k < 3; ++k) box.extend(mesh.vertices_I[mesh.triangles[t][k]].head<2>());
      for (long i = Key(box.min().x()); i <= Key(box.max().x()); ++i) {
        for (long j = Key(box.min().y()); j <= Key(box.max().y()); ++j) buckets_[{i, j}].push_back(t);
      }
    }
  }
  // The height above the datum (-z) of the surface under (x, y); NaN if none.
  double Height(double x, double y) const {
    const auto it = buckets_.find({Key(x), Key(y)});
    double best = std::numeric_limits<double>::infinity();
    if (it != buckets_.end()) {
      for (std::size_t t : it->second) {
        const Eigen::Vector3i& tri = mesh_.triangles[t];
        best = std::min(best, testing::RayTriangle({x, y, -1000.0}, {0, 0, 1}, mesh_.vertices_I[tri[0]],
                                                   mesh_.vertices_I[tri[1]], mesh_.vertices_I[tri[2]]));
      }
    }
    return std::isinf(best) ? std::nan("") : 1000.0 - best;
  }

 private:
  static long Key(double v) { return static_cast<long>(std::floor(v / 4.0)); }
  const TriangleMesh& mesh_;
  std::map<std::pair<long, long>, std::vector<std::size_t>> buckets_;
};

// The terrain world as the lidar and the judge see it: ray casts straight down.
TEST(TerrainAssets, TerrainWorldHasAValleyWithTwentyToThirtyFiveDegreeSides) {
  WorldLoadReport report;
  const WorldModel world = LoadWorld(kRoot + "/worlds/terrain.yaml", report);
  ASSERT_EQ(world.objects.size(), 1u);
  const WorldObject& terrain = world.objects[0];
  EXPECT_EQ(terrain.kind, ObjectKind::kHeightfield);
  EXPECT_EQ(terrain.mesh.triangles.size(), 2u * (kRows - 1) * (kColumns - 1));
  ASSERT_EQ(report.entries.size(), 1u);
  EXPECT_EQ(report.entries[0].grid_rows, kRows);
  EXPECT_EQ(report.entries[0].grid_columns, kColumns);
  EXPECT_GT(report.entries[0].max_slope_deg, 30.0);
  EXPECT_LT(report.entries[0].max_slope_deg, 36.0);
  const DownRays rays(terrain.mesh);
  auto ground = [&](double x, double y) { return rays.Height(x, y); };
  // At samples the surface is the formula (within the 1 mm quantisation).
  EXPECT_NEAR(ground(SampleX(100), SampleY(40)), ValleyHeight(SampleX(100), SampleY(40)), 1e-3);
  // The mission's line y = 0 stays over the valley floor, and the sides rise 20-35 degrees:
  // the slope across the valley, measured between 6 m and 10 m up the side, on both sides.
  for (double x = 0; x <= 240; x += 10) {
    const double floor = ground(x, 0.0);
    EXPECT_NEAR(floor, ValleyFloor(x), 0.02) << "x = " << x;
    for (double sign : {-1.0, 1.0}) {
      double y6 = 0, y10 = 0;
      for (double y = 0; std::abs(y) < 100; y += sign * 0.1) {
        const double h = ground(x, y) - floor;
        if (y6 == 0 && h >= 6) y6 = y;
        if (h >= 10) {
          y10 = y;
          break;
        }
      }
      ASSERT_NE(y10, 0.0) << "x = " << x;
      EXPECT_GT(std::abs(y6), kFloorHalfWidth - 4.0) << "x = " << x;  // the floor is clear
      const double slope = std::atan2(4.0, std::abs(y10 - y6)) * 180 / M_PI;
      EXPECT_GE(slope, 18.0) << "x = " << x << " side " << sign;
      EXPECT_LE(slope, 36.0) << "x = " << x << " side " << sign;
    }
  }
  // Ridges at least 19 m above the floor on both sides.
  for (double x = -20; x <= 260; x += 20) {
    EXPECT_GT(ground(x, 100) - ground(x, 0), 19.0) << "x = " << x;
    EXPECT_GT(ground(x, -100) - ground(x, 0), 19.0) << "x = " << x;
  }
}

}  // namespace
}  // namespace hoverguard
