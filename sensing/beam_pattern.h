#pragma once
// Which directions a lidar fires, in its sensor frame S (NED-like: x forward, y right, z down).
//
// A spinning pattern: `elevations_deg` (one beam per entry, positive up) swept over `columns`
// azimuths per revolution, azimuth_c = 360 deg * c / columns from x toward y (clockwise seen from
// above), so d_S = (cos el cos az, cos el sin az, -sin el). An explicit pattern: a list of
// directions, one column. Rays are ordered column after column, i = column * beams + beam, so a
// column's beams are consecutive (they go to Embree as one packet).

#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace hoverguard {

struct BeamPattern {
  std::vector<double> elevations_deg;  // [deg] each in [-90, 90]; ignored if directions_S is set
  int columns = 1;                     // >= 1 azimuths per revolution; ignored if directions_S is set
  // If not empty, the pattern is exactly these directions (normalised on use; non-zero, finite).
  std::vector<Eigen::Vector3d> directions_S;

  // Throws std::invalid_argument, e.g. "lidar.pattern.elevations_deg[3] = 95: must be in [-90, 90]".
  void Validate(const std::string& path) const;

  bool is_explicit() const { return !directions_S.empty(); }
  int beams() const;    // rows: elevations, or the explicit directions' count
  int column_count() const;  // columns, or 1 for an explicit pattern
  std::size_t ray_count() const;
  // Unit directions in S, ray i = column * beams + beam. Validates (path "pattern").
  std::vector<Eigen::Vector3f> Directions() const;
};

// Spinning pattern with `beams` elevations evenly spaced over [min_deg, max_deg] (one beam: min).
BeamPattern UniformSpinningPattern(int beams, double min_deg, double max_deg, int columns);
// 16 beams at -15, -13, ..., +15 deg, 1800 columns (0.2 deg at 10 Hz): a VLP-16-class lidar.
BeamPattern Spinning16Pattern();
// 64 beams evenly over [-16.6, +16.6] deg (0.53 deg apart), 1024 or 2048 columns: an OS1-64 class.
BeamPattern Spinning64Pattern(int columns = 1024);
BeamPattern ExplicitPattern(std::vector<Eigen::Vector3d> directions_S);

}  // namespace hoverguard
