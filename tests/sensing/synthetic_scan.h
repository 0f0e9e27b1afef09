#pragma once
// Analytic scans of axis-aligned boxes for the local-map tests and benchmark: a spinning lidar
// (beams x columns) at a pose, each ray intersected with every box by the slab method.
// Independent of Embree, so the map is tested against exact geometry.

#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace hoverguard::testing {

struct SyntheticScan {
  Eigen::Vector3d origin_I = Eigen::Vector3d::Zero();  // the sensor position
  std::vector<Eigen::Vector3f> points_L;  // returns relative to origin_I, world axes (as
                                          // LidarScan::points_L), from double geometry
  std::vector<Eigen::Vector3f> miss_directions_S;
  Eigen::Vector3d PointI(std::size_t k) const { return origin_I + points_L[k].cast<double>(); }
};

inline double RayBox(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                     const Eigen::AlignedBox3d& box) {
  double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    const double inv = 1.0 / d[k];
    double a = (box.min()[k] - o[k]) * inv, b = (box.max()[k] - o[k]) * inv;
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    if (t0 > t1) return std::numeric_limits<double>::infinity();
  }
  return t0;
}

// Beams spread evenly over [-half_fov, +half_fov] of elevation, columns over 360 deg of azimuth
// (or over [-half_azimuth, half_azimuth] when given), sensor frame x forward, z down.
inline SyntheticScan ScanBoxes(const Eigen::Isometry3d& T_IS, const std::vector<Eigen::AlignedBox3d>& boxes,
                               int beams = 16, int columns = 1800, double half_fov_deg = 15.0,
                               double max_range = 100.0, double half_azimuth_deg = 180.0) {
  SyntheticScan scan;
  const Eigen::Vector3d o = T_IS.translation();
  scan.origin_I = o;
  for (int b = 0; b < beams; ++b) {
    const double elevation = (-half_fov_deg + 2.0 * half_fov_deg * b / (beams - 1)) * M_PI / 180.0;
    for (int c = 0; c < columns; ++c) {
      const double azimuth =
          (-half_azimuth_deg + 2.0 * half_azimuth_deg * (c + 0.5) / columns) * M_PI / 180.0;
      const Eigen::Vector3d d_S(std::cos(elevation) * std::cos(azimuth),
                                std::cos(elevation) * std::sin(azimuth), -std::sin(elevation));
      const Eigen::Vector3d d_I = T_IS.linear() * d_S;
      double t = std::numeric_limits<double>::infinity();
      for (const Eigen::AlignedBox3d& box : boxes) t = std::min(t, RayBox(o, d_I, box));
      if (t <= max_range) {
        scan.points_L.push_back((t * d_I).cast<float>());
      } else {
        scan.miss_directions_S.push_back(d_S.cast<float>());
      }
    }
  }
  return scan;
}

}  // namespace hoverguard::testing
