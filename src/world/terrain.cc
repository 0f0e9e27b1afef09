#include "src/world/terrain.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "control/parameter_checks.h"
#include "src/world/generators.h"

namespace hoverguard {
namespace {

constexpr double kDegree = M_PI / 180.0;

// 6t^5 - 15t^4 + 10t^3: 0 and 1 at the ends with zero first and second derivatives.
double Quintic(double t) { return t * t * t * (t * (6.0 * t - 15.0) + 10.0); }

}  // namespace

HeightGrid HeightsFromImage(const GridImage& image, double height_scale, double height_offset) {
  HeightGrid grid;
  grid.rows = image.rows;
  grid.columns = image.columns;
  grid.heights.resize(image.values.size());
  for (std::size_t k = 0; k < image.values.size(); ++k) {
    grid.heights[k] = height_offset + height_scale * static_cast<double>(image.values[k]);
  }
  return grid;
}

void HeightfieldPlacement::Validate(const std::string& path) const {
  RequirePositive(path + ".cell_size", cell_size);
  RequireFinite(path + ".origin[0]", origin.x());
  RequireFinite(path + ".origin[1]", origin.y());
  RequireFinite(path + ".origin[2]", origin.z());
  RequireFinite(path + ".yaw", yaw_deg);
}

WorldObject MakeHeightfield(const std::string& name, const HeightGrid& grid,
                            const HeightfieldPlacement& placement, const std::string& path) {
  if (grid.rows < 2 || grid.columns < 2) {
    throw std::invalid_argument(path + ": a grid of " + std::to_string(grid.rows) + " rows x " +
                                std::to_string(grid.columns) +
                                " columns: a heightfield needs at least 2 x 2 samples");
  }
  if (grid.heights.size() != static_cast<std::size_t>(grid.rows) * grid.columns) {
    throw std::invalid_argument(path + ": " + std::to_string(grid.heights.size()) +
                                " heights for a grid of " + std::to_string(grid.rows) + " x " +
                                std::to_string(grid.columns));
  }
  double h_min = grid.heights[0], h_max = grid.heights[0];
  for (std::size_t k = 0; k < grid.heights.size(); ++k) {
    const double h = grid.heights[k];
    if (!std::isfinite(h)) {
      throw std::invalid_argument(path + ": height " + FormatValue(h) + " at row " +
                                  std::to_string(k / grid.columns) + ", column " +
                                  std::to_string(k % grid.columns) + ": must be finite");
    }
    h_min = std::min(h_min, h);
    h_max = std::max(h_max, h);
  }

  WorldObject object;
  object.name = name;
  object.kind = ObjectKind::kHeightfield;
  object.pose_IO = Eigen::Isometry3d::Identity();
  object.pose_IO.linear() =
      Eigen::AngleAxisd(placement.yaw_deg * kDegree, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  object.pose_IO.translation() = placement.origin;
  const double cell = placement.cell_size;
  object.size = Eigen::Vector3d((grid.rows - 1) * cell, (grid.columns - 1) * cell, h_max - h_min);

  const bool centred = placement.anchor == GridAnchor::kCenter;
  const double r0 = centred ? 0.5 * (grid.rows - 1) : 0.0;
  const double c0 = centred ? 0.5 * (grid.columns - 1) : 0.0;
  const double row_sign = placement.first_row_south ? 1.0 : -1.0;  // x_O per row
  auto sample_O = [&](int r, int c) {
    return Eigen::Vector3d(row_sign * (r - r0) * cell, (c - c0) * cell, -grid.At(r, c));
  };
  TriangleMesh& mesh = object.mesh;
  mesh.vertices_I.reserve(grid.heights.size());
  for (int r = 0; r < grid.rows; ++r) {
    for (int c = 0; c < grid.columns; ++c) mesh.vertices_I.push_back(object.pose_IO * sample_O(r, c));
  }
  // Every cell has the same layout in O's horizontal plane, so one winding test holds for all:
  // the normal's z in O of (r, c), (r + 1, c), (r + 1, c + 1) on a flat grid.
  const Eigen::Vector3d a = sample_O(0, 0) + Eigen::Vector3d(0, 0, grid.At(0, 0));
  const Eigen::Vector3d b = sample_O(1, 0) + Eigen::Vector3d(0, 0, grid.At(1, 0));
  const Eigen::Vector3d d = sample_O(1, 1) + Eigen::Vector3d(0, 0, grid.At(1, 1));
  const bool swap = (b - a).cross(d - a).z() > 0;  // that order faces down: reverse it
  mesh.triangles.reserve(2 * static_cast<std::size_t>(grid.rows - 1) * (grid.columns - 1));
  for (int r = 0; r + 1 < grid.rows; ++r) {
    for (int c = 0; c + 1 < grid.columns; ++c) {
      const int i00 = r * grid.columns + c, i01 = i00 + 1;
      const int i10 = i00 + grid.columns, i11 = i10 + 1;
      if (swap) {
        mesh.triangles.emplace_back(i00, i11, i10);
        mesh.triangles.emplace_back(i00, i01, i11);
      } else {
        mesh.triangles.emplace_back(i00, i10, i11);
        mesh.triangles.emplace_back(i00, i11, i01);
      }
    }
  }
  return object;
}

double MaxSlopeDegrees(const TriangleMesh& mesh) {
  double max_slope = 0.0;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Eigen::Vector3d n = (mesh.vertices_I[t[1]] - mesh.vertices_I[t[0]])
                                  .cross(mesh.vertices_I[t[2]] - mesh.vertices_I[t[0]]);
    const double norm = n.norm();
    if (norm == 0.0) continue;
    max_slope = std::max(max_slope, std::acos(std::clamp(-n.z() / norm, -1.0, 1.0)) / kDegree);
  }
  return max_slope;
}

void FractalTerrainConfig::Validate(const std::string& path) const {
  RequirePositive(path + ".size[0]", size.x());
  RequirePositive(path + ".size[1]", size.y());
  RequirePositive(path + ".cell_size", cell_size);
  RequireNonNegative(path + ".relief", relief);
  RequirePositive(path + ".wavelength", wavelength);
  RequireInRange(path + ".octaves", octaves, 1, 12);
  RequirePositive(path + ".persistence", persistence);
  RequireInRange(path + ".persistence", persistence, 0.0, 1.0);
  for (int axis = 0; axis < 2; ++axis) {
    const std::string field = path + ".size[" + std::to_string(axis) + "]";
    const double cells = std::floor(size[axis] / cell_size + 1e-9);
    if (cells < 1) {
      throw std::invalid_argument(field + " = " + FormatValue(size[axis]) + ": less than one cell (" +
                                  path + ".cell_size = " + FormatValue(cell_size) + ")");
    }
  }
  const double samples = (std::floor(size.x() / cell_size + 1e-9) + 1) *
                         (std::floor(size.y() / cell_size + 1e-9) + 1);
  if (samples > static_cast<double>(kMaxGridSamples)) {
    throw std::invalid_argument(path + ".cell_size = " + FormatValue(cell_size) + ": " +
                                FormatValue(samples) + " samples, more than the limit of " +
                                std::to_string(kMaxGridSamples));
  }
}

HeightGrid GenerateFractalTerrain(const FractalTerrainConfig& config, std::mt19937_64& rng) {
  config.Validate("fractal_terrain");
  HeightGrid grid;
  grid.rows = static_cast<int>(std::floor(config.size.x() / config.cell_size + 1e-9)) + 1;
  grid.columns = static_cast<int>(std::floor(config.size.y() / config.cell_size + 1e-9)) + 1;
  grid.heights.assign(static_cast<std::size_t>(grid.rows) * grid.columns, 0.0);
  double amplitude = 1.0;
  double spacing = config.wavelength;
  for (int k = 0; k < config.octaves; ++k) {
    // Lattice points i = 0 .. n - 1 cover [0, (n - 1) spacing] >= the grid's extent.
    const int lattice_rows = static_cast<int>(std::ceil((grid.rows - 1) * config.cell_size / spacing)) + 2;
    const int lattice_columns =
        static_cast<int>(std::ceil((grid.columns - 1) * config.cell_size / spacing)) + 2;
    std::vector<double> lattice(static_cast<std::size_t>(lattice_rows) * lattice_columns);
    for (double& value : lattice) value = 2.0 * UniformUnit(rng) - 1.0;
    auto at = [&](int i, int j) { return lattice[static_cast<std::size_t>(i) * lattice_columns + j]; };
    for (int r = 0; r < grid.rows; ++r) {
      const double u = r * config.cell_size / spacing;
      const int i = std::min(static_cast<int>(std::floor(u)), lattice_rows - 2);
      const double s = Quintic(u - i);
      for (int c = 0; c < grid.columns; ++c) {
        const double v = c * config.cell_size / spacing;
        const int j = std::min(static_cast<int>(std::floor(v)), lattice_columns - 2);
        const double t = Quintic(v - j);
        const double top = at(i, j) + t * (at(i, j + 1) - at(i, j));
        const double bottom = at(i + 1, j) + t * (at(i + 1, j + 1) - at(i + 1, j));
        grid.heights[static_cast<std::size_t>(r) * grid.columns + c] += amplitude * (top + s * (bottom - top));
      }
    }
    amplitude *= config.persistence;
    spacing *= 0.5;
  }
  const auto [lo, hi] = std::minmax_element(grid.heights.begin(), grid.heights.end());
  const double low = *lo, span = *hi - *lo;
  for (double& h : grid.heights) h = span > 0 ? config.relief * (h - low) / span : 0.0;
  return grid;
}

}  // namespace hoverguard
