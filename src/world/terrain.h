#pragma once
// Terrain: a grid of heights z(x, y) as one kHeightfield object (world_model.h), from a grid
// file (heightmap) or from a seeded fractal generator.
//
// NED: heights h are up, so a sample of height h lies at depth z_I = origin.z - h.

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "src/world/grid_image.h"
#include "src/world/world_model.h"

namespace hoverguard {

// Heights [m] above a datum (up positive) on a rows x columns grid, row-major.
struct HeightGrid {
  int rows = 0;
  int columns = 0;
  std::vector<double> heights;  // rows * columns; row r, column c at r * columns + c
  double At(int r, int c) const { return heights[static_cast<std::size_t>(r) * columns + c]; }
};

// h = height_offset + height_scale * value for each sample of a grid image.
HeightGrid HeightsFromImage(const GridImage& image, double height_scale, double height_offset);

enum class GridAnchor { kCenter, kCorner };

// Where a grid lies in I. The grid frame O has its origin at the anchor on the datum, x north
// and y east before the yaw, z down: with first_row_south false, row r and column c lie at
// x_O = (r0 - r) cell_size, y_O = (c - c0) cell_size, z_O = -h, where (r0, c0) is the grid's
// centre ((rows - 1) / 2, (columns - 1) / 2) for kCenter and (0, 0) for kCorner (the first
// sample of the first row: the north-west corner). With first_row_south, x_O = (r - r0) cell_size.
struct HeightfieldPlacement {
  double cell_size = 1.0;                            // [m] between neighbouring samples, > 0
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // [m] NED: (x, y) of the anchor, z the depth of h = 0
  GridAnchor anchor = GridAnchor::kCenter;
  double yaw_deg = 0.0;          // [deg] rotation of the grid about the anchor (90: columns run south)
  bool first_row_south = false;  // the grid's first row is its south edge (bottom-up rasters)
  void Validate(const std::string& path) const;
};

// The heightfield: one vertex per sample, two triangles per cell (split along the diagonal
// from (r, c) to (r + 1, c + 1)), counter-clockwise seen from above (normals up, -z in NED).
// pose_IO is the grid frame O; size = ((rows - 1) cell_size, (columns - 1) cell_size,
// max h - min h). Throws std::invalid_argument ("<path>...") for a grid smaller than 2 x 2 or
// a non-finite height.
WorldObject MakeHeightfield(const std::string& name, const HeightGrid& grid,
                            const HeightfieldPlacement& placement, const std::string& path);

// The steepest triangle of a heightfield [deg from horizontal].
double MaxSlopeDegrees(const TriangleMesh& mesh);

// Summed octaves of value noise: octave k (k = 0 .. octaves - 1) has random values, uniform in
// [-1, 1], on a square lattice of spacing wavelength / 2^k anchored at the first sample, blended
// between lattice points with the quintic smoothstep 6t^5 - 15t^4 + 10t^3 (so the surface is C2)
// and weighted persistence^k. The sum is scaled so the heights span exactly [0, relief].
// Draws: octave by octave, the lattice values row by row (UniformUnit, generators.h): the same
// seed gives the same heights on any standard library.
struct FractalTerrainConfig {
  Eigen::Vector2d size = Eigen::Vector2d(200, 200);  // [m] north and east extents, > 0
  double cell_size = 2.0;     // [m] > 0; rows = floor(size.x / cell_size) + 1, likewise columns
  double relief = 20.0;       // [m] >= 0: highest minus lowest sample
  double wavelength = 80.0;   // [m] > 0: the lattice spacing of the first octave
  int octaves = 4;            // in [1, 12]
  double persistence = 0.5;   // in (0, 1]: each octave's weight relative to the one before
  void Validate(const std::string& path) const;
};
HeightGrid GenerateFractalTerrain(const FractalTerrainConfig& config, std::mt19937_64& rng);

}  // namespace hoverguard
