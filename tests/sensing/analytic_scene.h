#pragma once
// A compact analytic scene for the plane tests and benchmark: vertical cylinders (trunks) and
// vertical panels (walls) scanned by a level 16 x 1800 spinning lidar (elevations -15..+15 deg
// every 2 deg, azimuths every 0.2 deg) with 2 cm Gaussian range noise, voxelised at 0.1 m as
// LocalMap::OccupiedVoxels returns them. Each ray is intersected exactly with every shape, so
// the planes are tested against exact geometry, independently of Embree. (Axis-aligned boxes
// for the local-map tests are in synthetic_scan.h; plane_extraction_test.cc has its own oriented
// boxes, finite cylinders and panels with openings, and voxelises with VoxelCentres below.)

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <tuple>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross

namespace hoverguard::testing {

struct Trunk {  // an infinite vertical cylinder
  Eigen::Vector3d c;
  double r;
};
struct Wall {  // vertical panel through c, along unit u (horizontal), half length and height
  Eigen::Vector3d c, u;
  double half_u, half_v;
};

// Occupied voxel centres of the points (OctoMap keys: voxel boundaries at multiples of `res`),
// sorted by key.
inline std::vector<Eigen::Vector3d> VoxelCentres(const std::vector<Eigen::Vector3d>& points,
                                                 double res = 0.1) {
  std::set<std::tuple<long, long, long>> keys;
  for (const Eigen::Vector3d& p : points) {
    keys.emplace(std::lround(std::floor(p.x() / res)), std::lround(std::floor(p.y() / res)),
                 std::lround(std::floor(p.z() / res)));
  }
  std::vector<Eigen::Vector3d> centres;
  for (const auto& [x, y, z] : keys) centres.emplace_back((x + 0.5) * res, (y + 0.5) * res, (z + 0.5) * res);
  return centres;
}

// The voxelised returns (within 60 m) of one scan from o. Draws one normal per return from rng.
inline std::vector<Eigen::Vector3d> ScanVoxels(const Eigen::Vector3d& o, const std::vector<Trunk>& trunks,
                                               const std::vector<Wall>& walls, std::mt19937_64& rng) {
  constexpr double kDeg = M_PI / 180.0;
  std::normal_distribution<double> noise(0.0, 0.02);
  std::vector<Eigen::Vector3d> points;
  for (int b = 0; b < 16; ++b) {
    const double el = (-15.0 + 2.0 * b) * kDeg;
    for (int k = 0; k < 1800; ++k) {
      const double az = (-180.0 + 0.2 * (k + 0.5)) * kDeg;
      const Eigen::Vector3d d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), -std::sin(el));
      double t = std::numeric_limits<double>::infinity();
      for (const Trunk& tr : trunks) {
        const Eigen::Vector2d w = (o - tr.c).head<2>(), dp = d.head<2>();
        const double a = dp.squaredNorm(), bb = 2 * dp.dot(w), cc = w.squaredNorm() - tr.r * tr.r;
        const double disc = bb * bb - 4 * a * cc;
        if (disc >= 0 && a > 1e-12) {
          const double t0 = (-bb - std::sqrt(disc)) / (2 * a);
          if (t0 > 0) t = std::min(t, t0);
        }
      }
      for (const Wall& wall : walls) {
        const Eigen::Vector3d n = wall.u.cross(Eigen::Vector3d::UnitZ());
        const double den = d.dot(n);
        if (std::abs(den) < 1e-12) continue;
        const double t0 = (wall.c - o).dot(n) / den;
        if (t0 <= 0) continue;
        const Eigen::Vector3d x = o + t0 * d - wall.c;
        if (std::abs(x.dot(wall.u)) <= wall.half_u && std::abs(x.z()) <= wall.half_v) t = std::min(t, t0);
      }
      if (t > 60.0) continue;
      points.push_back(o + (t + noise(rng)) * d);
    }
  }
  return VoxelCentres(points);
}

}  // namespace hoverguard::testing
