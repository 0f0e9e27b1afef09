#include "sensing/plane_extraction.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <cstdlib>
#include <functional>
#include <limits>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "tests/sensing/analytic_scene.h"

namespace hoverguard {
namespace {

using Eigen::Vector3d;
using testing::VoxelCentres;  // occupied voxel centres, as LocalMap::OccupiedVoxels returns them

// ---------------------------------------------------------------------------------------------
// Analytic scene: a spinning lidar's rays intersected exactly with oriented boxes, finite
// cylinders and thin panels (with rectangular openings), Gaussian range noise, voxelisation
// (VoxelCentres, tests/sensing/analytic_scene.h).

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDeg = M_PI / 180.0;

struct Shape {
  virtual ~Shape() = default;
  virtual double Ray(const Vector3d& o, const Vector3d& d) const = 0;  // kInf on a miss
};

struct Box : Shape {
  Eigen::Isometry3d T_IB = Eigen::Isometry3d::Identity();
  Vector3d half = Vector3d::Ones();
  double Ray(const Vector3d& o_I, const Vector3d& d_I) const override {
    const Vector3d o = T_IB.inverse() * o_I, d = T_IB.linear().transpose() * d_I;
    double t0 = 0.0, t1 = kInf;
    for (int k = 0; k < 3; ++k) {
      double a = (-half[k] - o[k]) / d[k], b = (half[k] - o[k]) / d[k];
      if (a > b) std::swap(a, b);
      t0 = std::max(t0, a);
      t1 = std::min(t1, b);
      if (t0 > t1) return kInf;
    }
    return t0 > 0.0 ? t0 : kInf;
  }
  Vector3d Closest(const Vector3d& p_I) const {
    const Vector3d p = T_IB.inverse() * p_I;
    return T_IB * p.cwiseMax(-half).cwiseMin(half);
  }
};

struct Cylinder : Shape {
  Vector3d center = Vector3d::Zero();
  Vector3d axis = Vector3d::UnitZ();
  double radius = 0.3, half_height = 5.0;
  double Ray(const Vector3d& o, const Vector3d& d) const override {
    const Vector3d w = o - center;
    const Vector3d dp = d - d.dot(axis) * axis, wp = w - w.dot(axis) * axis;
    const double a = dp.squaredNorm(), b = 2.0 * dp.dot(wp), c = wp.squaredNorm() - radius * radius;
    const double disc = b * b - 4 * a * c;
    if (a < 1e-12 || disc < 0.0) return kInf;
    for (double t : {(-b - std::sqrt(disc)) / (2 * a), (-b + std::sqrt(disc)) / (2 * a)}) {
      if (t > 0.0 && std::abs((w + t * d).dot(axis)) <= half_height) return t;
    }
    return kInf;
  }
};

// A thin rectangle through `center` spanned by unit u, v, with openings [u0,u1] x [v0,v1].
struct Panel : Shape {
  Vector3d center = Vector3d::Zero(), u = Vector3d::UnitX(), v = Vector3d::UnitZ();
  double half_u = 10.0, half_v = 5.0;
  std::vector<Eigen::Vector4d> holes;
  Vector3d Normal() const { return u.cross(v).normalized(); }
  double Ray(const Vector3d& o, const Vector3d& d) const override {
    const Vector3d n = Normal();
    const double den = d.dot(n);
    if (std::abs(den) < 1e-12) return kInf;
    const double t = (center - o).dot(n) / den;
    if (t <= 0.0) return kInf;
    const Vector3d x = o + t * d - center;
    const double a = x.dot(u), b = x.dot(v);
    if (std::abs(a) > half_u || std::abs(b) > half_v) return kInf;
    for (const Eigen::Vector4d& h : holes) {
      if (a > h[0] && a < h[1] && b > h[2] && b < h[3]) return kInf;
    }
    return t;
  }
};

struct Lidar {
  int beams = 16, columns = 1800;
  double half_fov_deg = 15.0, max_range = 60.0, sigma = 0.02;
};

// Sensor frame x forward, z down (NED-like), elevation positive up, as tests/sensing/synthetic_scan.h.
std::vector<Vector3d> Scan(const Eigen::Isometry3d& T_IS, const std::vector<const Shape*>& shapes,
                           std::mt19937_64& rng, const Lidar& lidar = {}) {
  std::normal_distribution<double> noise(0.0, lidar.sigma);
  std::vector<Vector3d> points;
  const Vector3d o = T_IS.translation();
  for (int b = 0; b < lidar.beams; ++b) {
    const double el = (-lidar.half_fov_deg + 2.0 * lidar.half_fov_deg * b / (lidar.beams - 1)) * kDeg;
    for (int c = 0; c < lidar.columns; ++c) {
      const double az = (-180.0 + 360.0 * (c + 0.5) / lidar.columns) * kDeg;
      const Vector3d d = T_IS.linear() * Vector3d(std::cos(el) * std::cos(az),
                                                  std::cos(el) * std::sin(az), -std::sin(el));
      double t = kInf;
      for (const Shape* s : shapes) t = std::min(t, s->Ray(o, d));
      if (t <= lidar.max_range) points.push_back(o + (t + noise(rng)) * d);
    }
  }
  return points;
}

// A level sensor (gyro-stabilised, as the paper's [18]) by default. Tilted +-10 deg (measured with
// kTiltDeg = 10), the wall stays at 0.05 deg and the cylinder at 2.3 deg at the 95th percentile;
// the box corner, whose edge plane comes from its two faces' planes, at 0.35 deg
// (BoxCornerWithATiltedLidar; 4.7 deg from the core's tangent plane, whose edge axis from
// slanted rings errs by several degrees).
constexpr double kTiltDeg = 0.0;
// A sensor at p with yaw uniform and roll, pitch within +-tilt_deg (the vehicle tilts to fly).
Eigen::Isometry3d RandomPose(const Vector3d& p, std::mt19937_64& rng, double tilt_deg = kTiltDeg) {
  std::uniform_real_distribution<double> yaw(-M_PI, M_PI), tilt(-tilt_deg * kDeg, tilt_deg * kDeg);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translate(p);
  // One draw per statement (the order of a call's arguments is the compiler's; this is the order
  // the scenes' bounds were measured with, every compiler the same).
  const double roll = tilt(rng);
  const double pitch = tilt(rng);
  const double heading = yaw(rng);
  T.rotate(Eigen::AngleAxisd(heading, Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Vector3d::UnitY()) *
           Eigen::AngleAxisd(roll, Vector3d::UnitX()));
  return T;
}

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(pos);
  const double f = pos - i;
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

double AngleDeg(const Vector3d& a, const Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) / kDeg;
}

// Errors of one geometry over many poses: the normal error [deg] and the distance error as a
// fraction of the allowed max(0.1 m, 2% of d) (so <= 1 passes).
struct Errors {
  std::vector<double> normal_deg, distance_ratio, distance_m;
  int poses = 0, wrong_count = 0;
  void Add(const ExtractedPlane& plane, const Vector3d& n_true, double d_true) {
    normal_deg.push_back(AngleDeg(plane.plane.n_I, n_true));
    const double err = plane.distance - d_true;
    distance_m.push_back(std::abs(err));
    distance_ratio.push_back(std::abs(err) / std::max(0.1, 0.02 * d_true));
  }
  void Report(const char* name) const {
    std::printf("[%s] poses %d, wrong plane count %d; normal error p50 %.2f p95 %.2f max %.2f deg; "
                "distance error p50 %.3f p95 %.3f max %.3f m; p95 of error/allowed %.2f\n",
                name, poses, wrong_count, Percentile(normal_deg, 0.5), Percentile(normal_deg, 0.95),
                Percentile(normal_deg, 1.0), Percentile(distance_m, 0.5), Percentile(distance_m, 0.95),
                Percentile(distance_m, 1.0), Percentile(distance_ratio, 0.95));
  }
  void Expect() const {
    ASSERT_FALSE(normal_deg.empty());
    EXPECT_LE(Percentile(normal_deg, 0.95), 3.0);
    EXPECT_LE(Percentile(distance_ratio, 0.95), 1.0);
    EXPECT_LE(wrong_count, poses / 20);  // the right number of planes in >= 95% of poses
  }
};

// Prints the planes of a result (for the first few failures of a test).
void Dump(const char* what, const PlaneExtractionResult& r, const Vector3d& n_true, double d_true) {
  static int printed = 0;
  if (++printed > 12) return;
  std::printf("  %s: truth n = (%.3f %.3f %.3f), d = %.3f; %zu planes (%zu obstacles, %zu candidates, %zu fits)\n",
              what, n_true.x(), n_true.y(), n_true.z(), d_true, r.planes.size(), r.stats.obstacles,
              r.stats.candidates, r.stats.fits);
  for (const ExtractedPlane& p : r.planes) {
    std::printf("    %s n = (%.3f %.3f %.3f) d = %.3f err %.2f deg, support %d, rms %.3f, patches %d\n",
                SurfaceKindName(p.kind), p.plane.n_I.x(), p.plane.n_I.y(), p.plane.n_I.z(), p.distance,
                std::atan2(p.plane.n_I.cross(n_true).norm(), p.plane.n_I.dot(n_true)) / kDeg,
                p.support_points, p.rms, p.patches);
  }
}

// The extracted plane nearest (in normal) to the truth, or null.
const ExtractedPlane* Nearest(const PlaneExtractionResult& r, const Vector3d& n_true) {
  const ExtractedPlane* best = nullptr;
  for (const ExtractedPlane& p : r.planes) {
    if (!best || AngleDeg(p.plane.n_I, n_true) < AngleDeg(best->plane.n_I, n_true)) best = &p;
  }
  return best;
}

Vector3d Horizontal(double yaw) { return Vector3d(std::cos(yaw), std::sin(yaw), 0.0); }

constexpr int kPoses = 150;

// ---------------------------------------------------------------------------------------------

TEST(PlaneExtraction, WallGivesItsPlaneOverRandomPoses) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> yaw(-M_PI, M_PI), dist(0.5, 10.5), lateral(-5, 5), height(-2, 2);
  PlaneExtractor extractor({});
  Errors errors, raw_errors;
  for (int k = 0; k < kPoses; ++k) {
    Panel wall;
    wall.u = Horizontal(yaw(rng));
    wall.v = Vector3d::UnitZ();
    wall.half_u = 20.0;
    wall.half_v = 10.0;
    const Vector3d n = wall.Normal();
    const double d = dist(rng);
    const double h = height(rng);
    const double l = lateral(rng);
    const Vector3d p = d * n + l * wall.u + h * wall.v;
    const auto points = Scan(RandomPose(p, rng), {&wall}, rng);
    const auto result = extractor.Extract(VoxelCentres(points), p);
    ++errors.poses;
    if (result.planes.size() != 1) {
      ++errors.wrong_count;
      Dump("wall", result, n, d);
    }
    if (const ExtractedPlane* plane = Nearest(result, n)) errors.Add(*plane, n, d);
    // The same from the raw returns.
    const auto raw = extractor.Extract(points, p);
    ++raw_errors.poses;
    if (raw.planes.size() != 1) ++raw_errors.wrong_count;
    if (const ExtractedPlane* plane = Nearest(raw, n)) raw_errors.Add(*plane, n, d);
  }
  errors.Report("wall, voxels");
  raw_errors.Report("wall, raw points");
  errors.Expect();
  raw_errors.Expect();
}

// The vehicle around the vertical edge at (+2, +2) of a 4 x 4 x 12 m box (random yaw), in the
// edge region (the tangent plane through the edge) and in front of either face, from a sensor
// tilted by up to tilt_deg.
Errors BoxCornerErrors(const PlaneExtractionParams& params, double tilt_deg, const char* name,
                       int* edge_region) {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> yaw(-M_PI, M_PI), uv(-1.5, 8.0), height(-2, 2);
  PlaneExtractor extractor(params);
  Errors errors;
  *edge_region = 0;
  while (errors.poses < kPoses) {
    Box box;
    box.half = Vector3d(2.0, 2.0, 6.0);
    box.T_IB.rotate(Eigen::AngleAxisd(yaw(rng), Vector3d::UnitZ()));
    const double z = height(rng);
    const double y = uv(rng);
    const double x = uv(rng);
    const Vector3d p_B(2.0 + x, 2.0 + y, z);
    const Vector3d p = box.T_IB * p_B;
    const Vector3d q = box.Closest(p);
    const double d = (p - q).norm();
    if (d < 0.5 || d > 10.5) continue;
    const Vector3d n = (p - q) / d;
    if (p_B.x() > 2.0 && p_B.y() > 2.0) ++*edge_region;
    const auto result = extractor.Extract(VoxelCentres(Scan(RandomPose(p, rng, tilt_deg), {&box}, rng)), p);
    ++errors.poses;
    if (result.planes.size() != 1) {
      ++errors.wrong_count;
      Dump(name, result, n, d);
    }
    if (const ExtractedPlane* plane = Nearest(result, n)) {
      errors.Add(*plane, n, d);
      if (errors.normal_deg.back() > 3.0 || errors.distance_ratio.back() > 1.0) Dump(name, result, n, d);
    }
  }
  errors.Report(name);
  std::printf("[%s] %d of %d poses in the edge region\n", name, *edge_region, errors.poses);
  return errors;
}

TEST(PlaneExtraction, BoxCornerGivesTheTangentPlaneAtItsClosestPoint) {
  int edge_region = 0;
  const Errors errors = BoxCornerErrors({}, kTiltDeg, "box corner", &edge_region);
  EXPECT_GT(edge_region, kPoses / 4);
  errors.Expect();
  // The edge's plane from its two faces' planes, against the core's tangent plane alone (the
  // figure before edge_fit: p95 2.76 deg): the faces' planes come from hundreds of points.
  EXPECT_LE(Percentile(errors.normal_deg, 0.95), 1.5);
  PlaneExtractionParams core_only;
  core_only.edge_fit = false;
  BoxCornerErrors(core_only, kTiltDeg, "box corner, core tangent plane only (edge_fit = false)", &edge_region);
}

TEST(PlaneExtraction, BoxCornerWithATiltedLidar) {
  int edge_region = 0;
  const Errors errors = BoxCornerErrors({}, 10.0, "box corner, sensor tilted +-10 deg", &edge_region);
  EXPECT_GT(edge_region, kPoses / 4);
  errors.Expect();
}

TEST(PlaneExtraction, CylinderGivesItsTangentPlaneWithARadialNormal) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> azimuth(-M_PI, M_PI), dist(0.5, 10.5), radius(0.15, 0.5),
      height(-2, 2);
  PlaneExtractor extractor({});
  PlaneExtractionParams core_only;
  core_only.edge_fit = false;
  PlaneExtractor core_extractor(core_only);
  Errors errors;
  int taken_for_edges = 0;
  for (int k = 0; k < kPoses; ++k) {
    Cylinder trunk;
    trunk.radius = radius(rng);
    trunk.half_height = 6.0;
    const Vector3d n = Horizontal(azimuth(rng));
    const double d = dist(rng);
    const Vector3d p = (trunk.radius + d) * n + height(rng) * Vector3d::UnitZ();
    const auto voxels = VoxelCentres(Scan(RandomPose(p, rng), {&trunk}, rng));
    const auto result = extractor.Extract(voxels, p);
    ++errors.poses;
    if (result.planes.size() != 1) {
      ++errors.wrong_count;
      Dump("cylinder", result, n, d);
    }
    // A trunk is never taken for a box's edge: the same planes as without the edge fit.
    const auto core = core_extractor.Extract(voxels, p);
    bool same = core.planes.size() == result.planes.size();
    for (std::size_t i = 0; same && i < core.planes.size(); ++i) {
      same = AngleDeg(core.planes[i].plane.n_I, result.planes[i].plane.n_I) < 1e-9 &&
             core.planes[i].distance == result.planes[i].distance;
    }
    if (!same) ++taken_for_edges;
    if (const ExtractedPlane* plane = Nearest(result, n)) {
      errors.Add(*plane, n, d);
      if (errors.normal_deg.back() > 3.0 || errors.distance_ratio.back() > 1.0) {
        std::printf("  R = %.2f\n", trunk.radius);
        Dump("cylinder error", result, n, d);
      }
    }
  }
  errors.Report("cylinder");
  std::printf("[cylinder] %d of %d poses taken for a box's edge\n", taken_for_edges, errors.poses);
  errors.Expect();
  EXPECT_EQ(taken_for_edges, 0);
}

TEST(PlaneExtraction, CorridorGivesTwoPlanesWithOppositeNormals) {
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> yaw(-M_PI, M_PI), width(2.0, 8.0), unit(0.0, 1.0), height(-2, 2);
  PlaneExtractor extractor({});
  Errors errors;
  for (int k = 0; k < kPoses; ++k) {
    const double w = width(rng);
    const Vector3d axis = Horizontal(yaw(rng));
    const Vector3d across = Vector3d::UnitZ().cross(axis);
    Panel left, right;
    for (Panel* wall : {&left, &right}) {
      wall->u = axis;
      wall->v = Vector3d::UnitZ();
      wall->half_u = 30.0;
      wall->half_v = 8.0;
    }
    left.center = -0.5 * w * across;
    right.center = 0.5 * w * across;
    const double y = -0.5 * w + 0.5 + (w - 1.0) * unit(rng);  // >= 0.5 m from both walls
    const Vector3d p = y * across + height(rng) * Vector3d::UnitZ();
    const auto result = extractor.Extract(VoxelCentres(Scan(RandomPose(p, rng), {&left, &right}, rng)), p);
    ++errors.poses;
    const ExtractedPlane* a = Nearest(result, across);
    const ExtractedPlane* b = Nearest(result, -across);
    if (result.planes.size() != 2 || a == b) {
      ++errors.wrong_count;
      Dump("corridor", result, across, y + 0.5 * w);
      continue;
    }
    EXPECT_LT(a->plane.n_I.dot(b->plane.n_I), -0.99);
    errors.Add(*a, across, y + 0.5 * w);
    errors.Add(*b, -across, 0.5 * w - y);
  }
  errors.Report("corridor (both walls)");
  errors.Expect();
}

TEST(PlaneExtraction, WallWithAWindowIsOnePlane) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> dist(1.0, 8.0), lateral(-3.0, 3.0), height(-1.0, 1.0);
  PlaneExtractor extractor({});
  Panel wall;  // 12 x 6 m, normal -y; a 2 m x 1.5 m window centred on the sensor's heights
  wall.u = Vector3d::UnitX();
  wall.v = Vector3d::UnitZ();
  wall.half_u = 6.0;
  wall.half_v = 3.0;
  wall.holes = {Eigen::Vector4d(-1.0, 1.0, -0.75, 0.75)};
  const Vector3d n = wall.Normal();
  int one_plane = 0, poses = 0, facing_window = 0;
  std::vector<double> normal_deg;
  for (; poses < 60; ++poses) {
    const double d = dist(rng);
    // Half the poses straight in front of the window, the foot in the opening.
    const double x = poses % 2 == 0 ? 0.5 * lateral(rng) / 3.0 : lateral(rng);
    if (std::abs(x) < 1.0) ++facing_window;
    const Vector3d p = d * n + x * wall.u + 0.5 * height(rng) * wall.v;
    const auto result = extractor.Extract(VoxelCentres(Scan(RandomPose(p, rng), {&wall}, rng)), p);
    if (result.planes.size() == 1) {
      ++one_plane;
      normal_deg.push_back(AngleDeg(result.planes[0].plane.n_I, n));
      EXPECT_NEAR(result.planes[0].distance, d, std::max(0.1, 0.02 * d));
    }
  }
  std::printf("[window] one plane in %d of %d poses (%d facing the opening); normal p95 %.2f deg\n",
              one_plane, poses, facing_window, Percentile(normal_deg, 0.95));
  EXPECT_GE(one_plane, poses * 95 / 100);
  EXPECT_GT(facing_window, poses / 3);
  EXPECT_LE(Percentile(normal_deg, 0.95), 3.0);
}

TEST(PlaneExtraction, PlanesBeyondDStarPlusMarginAreNotReported) {
  std::mt19937_64 rng(6);
  PlaneExtractionParams params;  // d* + margin = 11 m
  PlaneExtractor extractor(params);
  Panel wall;
  wall.u = Vector3d::UnitX();
  wall.v = Vector3d::UnitZ();
  wall.half_u = 20.0;
  const Vector3d n = wall.Normal();
  for (const double d : {10.5, 11.5}) {
    const Vector3d p = d * n;
    const auto result = extractor.Extract(VoxelCentres(Scan(RandomPose(p, rng, 0.0), {&wall}, rng)), p);
    EXPECT_EQ(result.planes.size(), d < 11.0 ? 1u : 0u) << "wall at " << d;
    for (const ExtractedPlane& plane : result.planes) EXPECT_LE(plane.distance, 11.0);
  }
  // Trunks at 10.6 m and at 11.4 m from the vehicle: only the first.
  Cylinder near, far;
  near.center = Vector3d(10.6 + near.radius, 0, 0);
  far.center = Vector3d(0, 11.4 + far.radius, 0);
  const auto result = extractor.Extract(
      VoxelCentres(Scan(RandomPose(Vector3d::Zero(), rng, 0.0), {&near, &far}, rng)), Vector3d::Zero());
  ASSERT_EQ(result.planes.size(), 1u);
  EXPECT_LT(AngleDeg(result.planes[0].plane.n_I, -Vector3d::UnitX()), 3.0);
  // Shrinking d* drops it too.
  params.d_star = 5.0;
  EXPECT_TRUE(PlaneExtractor(params).Extract(
      VoxelCentres(Scan(RandomPose(Vector3d::Zero(), rng, 0.0), {&near, &far}, rng)), Vector3d::Zero())
                  .planes.empty());
}

// Everything standing on the ground is one connected component; every trunk still gets its own
// plane (a local minimum of the distance), and the ground one plane.
TEST(PlaneExtraction, TrunksStandingOnTheGroundEachGetAPlane) {
  std::mt19937_64 rng(7);
  Box ground;
  ground.half = Vector3d(30, 30, 0.25);
  ground.T_IB.translate(Vector3d(0, 0, 2.25));  // top at z = 2 (NED: 2 m below the vehicle)
  std::vector<std::unique_ptr<Cylinder>> trunks;
  std::vector<const Shape*> shapes = {&ground};
  std::vector<Vector3d> centres = {{3, 0, 0}, {0, 4, 0}, {-5, -2, 0}, {2, -6, 0}, {-3, 6, 0}, {7, 5, 0}};
  for (const Vector3d& c : centres) {
    trunks.push_back(std::make_unique<Cylinder>());
    trunks.back()->center = c + Vector3d(0, 0, -2.0);  // from z = -8 to 4 (into the ground)
    trunks.back()->half_height = 6.0;
    trunks.back()->radius = 0.25;
    shapes.push_back(trunks.back().get());
  }
  PlaneExtractor extractor({});
  const Vector3d p = Vector3d::Zero();
  // 64 beams: a 16-beam lidar's rings are > 1 m apart on the ground beyond 7.5 m from 2 m up,
  // each an isolated circle, from which no ground plane can be fitted.
  Lidar lidar;
  lidar.beams = 64;
  const auto result = extractor.Extract(VoxelCentres(Scan(RandomPose(p, rng, 0.0), shapes, rng, lidar)), p);
  // A level +-15 deg lidar 2 m up first sees the ground 2 / tan 15 = 7.46 m away, so the feet of
  // the nearer trunks are never seen and nothing joins them to the ground: only the trunk at
  // 8.6 m shares the ground's component. 6 obstacles: the ground (with it) and five trunks.
  EXPECT_EQ(result.stats.obstacles, 6u);
  int ground_planes = 0;
  for (const ExtractedPlane& plane : result.planes) {
    if (AngleDeg(plane.plane.n_I, -Vector3d::UnitZ()) < 3.0) {
      ++ground_planes;
      EXPECT_NEAR(plane.distance, 2.0, 0.1);
    }
  }
  EXPECT_EQ(ground_planes, 1);
  for (const Vector3d& c : centres) {
    const Vector3d n_true = -Vector3d(c.x(), c.y(), 0).normalized();
    const double d_true = c.norm() - 0.25;
    const ExtractedPlane* plane = Nearest(result, n_true);
    ASSERT_NE(plane, nullptr);
    EXPECT_LT(AngleDeg(plane->plane.n_I, n_true), 3.0) << "trunk at " << c.transpose();
    EXPECT_NEAR(plane->distance, d_true, std::max(0.1, 0.02 * d_true)) << "trunk at " << c.transpose();
  }
  EXPECT_EQ(result.planes.size(), centres.size() + 1);
}

// The support box lies in the plane's own frame: a slanted wall's box hugs the wall, so a point
// 1 m in front of it is 1 m away, not inside an axis-aligned box that is mostly air.
TEST(PlaneExtraction, SupportBoxIsThePointsBoxInThePlanesFrame) {
  std::mt19937_64 rng(9);
  Panel wall;  // 30 deg from the x axis, tilted 35 deg back from vertical
  wall.u = Horizontal(30 * kDeg);
  wall.v = Eigen::AngleAxisd(35 * kDeg, wall.u) * Vector3d::UnitZ();
  wall.half_u = 6.0;
  wall.half_v = 3.0;
  const Vector3d n = wall.Normal();
  const Vector3d p = 3.0 * n;
  const auto result = PlaneExtractor({}).Extract(VoxelCentres(Scan(RandomPose(p, rng), {&wall}, rng)), p);
  ASSERT_EQ(result.planes.size(), 1u);
  const SupportBox& box = result.planes[0].support;
  EXPECT_GT(std::abs(box.axes_I.col(0).dot(n)), std::cos(1.0 * kDeg));  // its first axis: the normal
  EXPECT_LT(box.half[0], 0.15);  // the depth of the voxel centres (an axis-aligned box: metres)
  EXPECT_NEAR(box.Distance(p), 3.0, 0.15);
  EXPECT_NEAR(box.Distance(wall.center + 0.5 * n), 0.5, 0.15);
  EXPECT_EQ(box.Distance(wall.center), 0.0);
  EXPECT_TRUE(box.SegmentHits(p, wall.center - n, 0.0));
  EXPECT_FALSE(box.SegmentHits(p, wall.center + 0.5 * n, 0.1));
}

// All geometry is relative to the vehicle: the same scene 1 km away gives the same planes.
TEST(PlaneExtraction, PlanesMoveWithATranslationOfTheInput) {
  std::mt19937_64 rng(10);
  Box box;
  box.half = Vector3d(2.0, 2.0, 6.0);
  box.T_IB.rotate(Eigen::AngleAxisd(0.4, Vector3d::UnitZ()));
  Panel ground;
  ground.center = Vector3d(0, 0, 2.0);
  ground.u = Vector3d::UnitX();
  ground.v = Vector3d::UnitY();
  ground.half_u = ground.half_v = 20.0;
  const Vector3d p(4.0, 3.0, 0.0);
  const auto voxels = VoxelCentres(Scan(RandomPose(p, rng), {&box, &ground}, rng, Lidar{64}));
  const Vector3d offset(1000.0, -2000.0, 50.0);
  std::vector<Vector3d> moved;
  for (const Vector3d& x : voxels) moved.push_back(x + offset);
  PlaneExtractor extractor({});
  const auto a = extractor.Extract(voxels, p);
  const auto b = extractor.Extract(moved, p + offset);
  ASSERT_GE(a.planes.size(), 2u);
  ASSERT_EQ(a.planes.size(), b.planes.size());
  for (std::size_t i = 0; i < a.planes.size(); ++i) {
    EXPECT_LT(AngleDeg(a.planes[i].plane.n_I, b.planes[i].plane.n_I), 1e-4);
    EXPECT_NEAR(a.planes[i].distance, b.planes[i].distance, 1e-5);
    EXPECT_LT((a.planes[i].contact_I + offset - b.planes[i].contact_I).norm(), 1e-5);
  }
}

TEST(PlaneExtraction, PclEuclideanClusteringAgreesOnSeparatedObstacles) {
  std::mt19937_64 rng(8);
  std::vector<std::unique_ptr<Cylinder>> trunks;
  std::vector<const Shape*> shapes;
  for (int k = 0; k < 8; ++k) {
    trunks.push_back(std::make_unique<Cylinder>());
    trunks.back()->center = (2.0 + k) * Horizontal(0.8 * k);
    shapes.push_back(trunks.back().get());
  }
  const auto voxels = VoxelCentres(Scan(RandomPose(Vector3d::Zero(), rng), shapes, rng));
  PlaneExtractionParams params;
  const auto grid = PlaneExtractor(params).Extract(voxels, Vector3d::Zero());
  params.clustering = ClusteringMethod::kPclEuclidean;
  const auto pcl = PlaneExtractor(params).Extract(voxels, Vector3d::Zero());
  EXPECT_EQ(grid.stats.obstacles, 8u);
  EXPECT_EQ(pcl.stats.obstacles, 8u);
  ASSERT_EQ(grid.planes.size(), 8u);
  ASSERT_EQ(pcl.planes.size(), 8u);
  for (std::size_t i = 0; i < 8; ++i) {
    EXPECT_LT(AngleDeg(grid.planes[i].plane.n_I, pcl.planes[i].plane.n_I), 1e-6);
    EXPECT_NEAR(grid.planes[i].distance, pcl.planes[i].distance, 1e-9);
  }
}

TEST(PlaneExtraction, EmptyAndDegenerateInputGiveNoPlaneOrAFinitePlane) {
  PlaneExtractor extractor({});
  EXPECT_TRUE(extractor.Extract(std::vector<Vector3d>{}, Vector3d::Zero()).planes.empty());
  // A single voxel (a wire seen end-on): the direction to it.
  const auto one = extractor.Extract(std::vector<Vector3d>(3, Vector3d(2, 0, 0)), Vector3d::Zero());
  ASSERT_EQ(one.planes.size(), 1u);
  EXPECT_LT(AngleDeg(one.planes[0].plane.n_I, -Vector3d::UnitX()), 1e-6);
  EXPECT_NEAR(one.planes[0].distance, 2.0, 1e-6);
  // A wire along y at x = 3: a line of voxels, the plane faces the vehicle.
  std::vector<Vector3d> wire;
  for (double y = -3; y <= 3; y += 0.1) wire.emplace_back(3.05, y, 0.05);
  const auto line = extractor.Extract(wire, Vector3d(0, 0, 0.05));
  ASSERT_EQ(line.planes.size(), 1u);
  EXPECT_LT(AngleDeg(line.planes[0].plane.n_I, -Vector3d::UnitX()), 3.0);
  EXPECT_NEAR(line.planes[0].distance, 3.05, 0.1);
  EXPECT_THROW(extractor.Extract(wire, Vector3d(NAN, 0, 0)), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// Scenes of convex solids (oriented boxes, spheres) for terrain and building features, at every
// yaw (15 deg steps), compared with the analytic truth of each solid: its closest point q to the
// vehicle, the distance |p - q| and the normal (p - q)/|p - q| (the tangent plane at the closest
// point of a convex solid, the safe plane of plane_extraction.h).

struct Sphere : Shape {
  Vector3d center = Vector3d::Zero();
  double radius = 1.0;
  double Ray(const Vector3d& o, const Vector3d& d) const override {
    const Vector3d w = o - center;
    const double b = w.dot(d), c = w.squaredNorm() - radius * radius, disc = b * b - c;
    if (disc < 0.0) return kInf;
    for (double t : {-b - std::sqrt(disc), -b + std::sqrt(disc)}) {
      if (t > 0.0) return t;
    }
    return kInf;
  }
  Vector3d Closest(const Vector3d& p) const {
    const Vector3d w = p - center;
    return w.norm() <= radius ? p : Vector3d(center + radius * w.normalized());
  }
};

struct Solid {
  std::unique_ptr<Box> box;
  std::unique_ptr<Sphere> sphere;
  const Shape* shape() const { return box ? static_cast<const Shape*>(box.get()) : sphere.get(); }
  Vector3d Closest(const Vector3d& p) const { return box ? box->Closest(p) : sphere->Closest(p); }
};

struct SolidScene {
  std::vector<Solid> solids;
  // True for a closest point on the rim of an opening (a window's or a door's reveal edge):
  // represented, by design, by the wall's plane across the opening (plane_extraction.h), so only
  // checked to be covered: some plane no farther than it (plus the allowance).
  std::function<bool(const Vector3d&)> on_rim;
  void AddBox(const Eigen::Isometry3d& T_IB, const Vector3d& half) {
    Solid s;
    s.box = std::make_unique<Box>();
    s.box->T_IB = T_IB;
    s.box->half = half;
    solids.push_back(std::move(s));
  }
  void AddSphere(const Vector3d& c, double r) {
    Solid s;
    s.sphere = std::make_unique<Sphere>();
    s.sphere->center = c;
    s.sphere->radius = r;
    solids.push_back(std::move(s));
  }
  std::vector<const Shape*> Shapes() const {
    std::vector<const Shape*> out;
    for (const Solid& s : solids) out.push_back(s.shape());
    return out;
  }
  double Ray(const Vector3d& o, const Vector3d& d) const {
    double t = kInf;
    for (const Solid& s : solids) t = std::min(t, s.shape()->Ray(o, d));
    return t;
  }
  double Clearance(const Vector3d& x) const {
    double d = kInf;
    for (const Solid& s : solids) d = std::min(d, (s.Closest(x) - x).norm());
    return d;
  }
};

// A box whose frame is T (a rotation about z by yaw, then `local`), half extents `half`.
Eigen::Isometry3d Yawed(double yaw, const Eigen::Isometry3d& local) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.rotate(Eigen::AngleAxisd(yaw, Vector3d::UnitZ()));
  return T * local;
}
Eigen::Isometry3d At(const Vector3d& t, const Eigen::Matrix3d& R = Eigen::Matrix3d::Identity()) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translate(t);
  T.rotate(R);
  return T;
}

// Errors over the solids of many poses, within d_eval of the vehicle.
struct SceneErrors {
  double d_eval = 5.0;
  std::vector<double> normal_deg, distance_ratio;
  int compared = 0, missing = 0, hidden = 0 /* or outside the field of view */, rims = 0, rims_uncovered = 0;
  int planes = 0, too_near = 0;  // reported planes; those nearer than their solid by > allowance
  double worst_too_near = 0.0;   // [m] the largest (d_true - allowance) - d_plane
};

double Allowance(double d) { return std::max(0.1, 0.02 * d); }

// Compares the planes of one pose with the scene's solids:
//  - every solid within d_eval whose closest point q is a closest point of the whole scene (from
//    0.1 m above it toward p nothing is nearer) and visible from p (a ray toward it reaches it):
//    the plane whose contact is nearest to q (within 0.5 m), its normal against (p - q)/|p - q|
//    and its distance against |p - q|; none: missing. Rims (on_rim) are only checked for cover.
//  - every reported plane within d_eval + allowance: its distance is never less than the true
//    distance of the solid nearest to its contact by more than the allowance (no plane in free
//    space nearer than the obstacle it was fitted on: the 3850 m/s incident).
void CompareScene(const SolidScene& scene, const Vector3d& p, const PlaneExtractionResult& result,
                  SceneErrors* e, const char* name, bool dump, double fov_deg) {
  bool bad = false;
  for (const Solid& s : scene.solids) {
    const Vector3d q = s.Closest(p);
    const double d = (p - q).norm();
    if (d > e->d_eval || d < 0.3) continue;
    const Vector3d n = (p - q) / d;
    if (scene.Clearance(q + 0.1 * n) < 0.1 - 1e-6) continue;  // buried in another solid
    if (scene.Ray(p, -n) < d - 0.05 || std::abs(std::asin(n.z())) > fov_deg * kDeg) {
      ++e->hidden;
      continue;
    }
    if (scene.on_rim && scene.on_rim(q)) {
      ++e->rims;
      bool covered = false;
      for (const ExtractedPlane& pl : result.planes) {
        covered = covered || (pl.distance <= d + Allowance(d) && pl.plane.Distance(q) <= Allowance(d));
      }
      if (!covered) ++e->rims_uncovered;
      continue;
    }
    ++e->compared;
    const ExtractedPlane* best = nullptr;
    for (const ExtractedPlane& pl : result.planes) {
      const double gap = (pl.contact_I - q).norm();
      if (gap < 0.5 && (best == nullptr || gap < (best->contact_I - q).norm())) best = &pl;
    }
    if (best == nullptr) {
      ++e->missing;
      bad = true;
      if (dump) std::printf("  [%s] MISSING q (%.2f %.2f %.2f) n (%.3f %.3f %.3f) d %.2f\n", name, q.x(), q.y(),
                            q.z(), n.x(), n.y(), n.z(), d);
      continue;
    }
    e->normal_deg.push_back(AngleDeg(best->plane.n_I, n));
    e->distance_ratio.push_back(std::abs(best->distance - d) / Allowance(d));
    if (e->normal_deg.back() > 5.0 || e->distance_ratio.back() > 1.0) {
      bad = true;
      if (dump) std::printf("  [%s] BAD q (%.2f %.2f %.2f) n (%.3f %.3f %.3f) d %.2f: err %.1f deg, d %.3f\n", name,
                            q.x(), q.y(), q.z(), n.x(), n.y(), n.z(), d, e->normal_deg.back(), best->distance);
    }
  }
  for (const ExtractedPlane& pl : result.planes) {
    if (pl.distance > e->d_eval + Allowance(e->d_eval)) continue;
    ++e->planes;
    double d_true = kInf, gap = kInf;
    for (const Solid& s : scene.solids) {
      const double g = (s.Closest(pl.contact_I) - pl.contact_I).norm();
      if (g < gap) {
        gap = g;
        d_true = (s.Closest(p) - p).norm();
      }
    }
    const double short_by = d_true - Allowance(d_true) - pl.distance;
    if (short_by > 0.0) {
      ++e->too_near;
      e->worst_too_near = std::max(e->worst_too_near, short_by);
      bad = true;
      if (dump) std::printf("  [%s] TOO NEAR %s n (%.4f %.4f %.4f) d %.3f, truth %.3f\n", name, SurfaceKindName(pl.kind),
                            pl.plane.n_I.x(), pl.plane.n_I.y(), pl.plane.n_I.z(), pl.distance, d_true);
    }
  }
  if (bad && dump) {
    std::printf("  [%s] at p (%.2f %.2f %.2f):\n", name, p.x(), p.y(), p.z());
    for (const ExtractedPlane& pl : result.planes) {
      std::printf("    %s n (%.3f %.3f %.3f) d %.3f contact (%.2f %.2f %.2f) support %d patches %d\n",
                  SurfaceKindName(pl.kind), pl.plane.n_I.x(), pl.plane.n_I.y(), pl.plane.n_I.z(), pl.distance,
                  pl.contact_I.x(), pl.contact_I.y(), pl.contact_I.z(), pl.support_points, pl.patches);
    }
  }
}

void ReportScene(const char* name, const SceneErrors& e) {
  std::printf("[%s] within %.1f m: %d compared (%d without a plane, %d hidden), rims %d (%d uncovered); normal "
              "p50 %.2f p95 %.2f max %.2f deg; distance error/allowed p95 %.2f; planes %d, %d too near "
              "(worst by %.3f m beyond the allowance)\n",
              name, e.d_eval, e.compared, e.missing, e.hidden, e.rims, e.rims_uncovered,
              Percentile(e.normal_deg, 0.5), Percentile(e.normal_deg, 0.95), Percentile(e.normal_deg, 1.0),
              Percentile(e.distance_ratio, 0.95), e.planes, e.too_near, e.worst_too_near);
}

// The targets within d_eval (the defaults): p95 normal <= 5 deg, p95 distance error <=
// the allowance, >= 95% of the compared solids with a plane and of the rims covered, no plane
// nearer than its solid beyond the allowance. Where a scene does not meet them yet, its test
// states the figure it reaches instead (and sensing/README.md says why).
struct SceneLimits {
  double normal_p95_deg = 5.0;
  double distance_ratio_p95 = 1.0;
  double missing_fraction = 0.05;
  double too_near_fraction = 0.0;
  double too_near_worst = 0.0;  // [m] beyond the allowance
  double rims_uncovered_fraction = 0.05;
};
void ExpectScene(const SceneErrors& e, const SceneLimits& limits = {}) {
  ASSERT_GT(e.compared, 0);
  EXPECT_LE(Percentile(e.normal_deg, 0.95), limits.normal_p95_deg);
  EXPECT_LE(Percentile(e.distance_ratio, 0.95), limits.distance_ratio_p95);
  EXPECT_LE(e.missing, std::max(1.0, limits.missing_fraction * e.compared));
  EXPECT_LE(e.rims_uncovered, std::max(1.0, limits.rims_uncovered_fraction * e.rims));
  EXPECT_LE(e.too_near, limits.too_near_fraction * e.planes);
  EXPECT_LE(e.worst_too_near, limits.too_near_worst);
}

// The scenes are single scans, with no map remembering the ground under the vehicle: they fly
// the unseen-foot extension (off by default: PlaneExtractionParams::unseen_extension_max_tilt_deg),
// except DefaultNeverComesNearerThanWhatItSaw.
PlaneExtractionParams WithUnseenExtension() {
  PlaneExtractionParams params;
  params.unseen_extension_max_tilt_deg = 50.0;
  return params;
}

// Runs `poses` samples per yaw (0, 15, ..., 345 deg) of a scene built by make(yaw) with the
// vehicle at pose(yaw, rng); both d_eval = 2.5 m (the missions' d*) and 5 m are evaluated.
template <typename Make, typename Pose>
std::pair<SceneErrors, SceneErrors> RunScene(const char* name, Make make, Pose pose, int poses_per_yaw,
                                            std::uint64_t seed,
                                            const PlaneExtractionParams& params = WithUnseenExtension(),
                                            const Lidar& lidar = {}, double fov_deg = 90.0) {
  std::mt19937_64 rng(seed);
  PlaneExtractor extractor(params);
  SceneErrors near, far;
  near.d_eval = 2.5;
  far.d_eval = 5.0;
  const bool dump = std::getenv("HOVERGUARD_PLANE_DUMP") != nullptr;
  for (int k = 0; k < 24; ++k) {
    const double yaw = 15.0 * k * kDeg;
    const SolidScene scene = make(yaw);
    for (int j = 0; j < poses_per_yaw; ++j) {
      Vector3d p;
      do {
        p = pose(yaw, rng);
      } while (scene.Clearance(p) < 0.5);
      const auto result = extractor.Extract(VoxelCentres(Scan(RandomPose(p, rng), scene.Shapes(), rng, lidar)), p);
      CompareScene(scene, p, result, &near, name, false, fov_deg);
      CompareScene(scene, p, result, &far, name, dump, fov_deg);
    }
  }
  ReportScene(name, near);
  ReportScene(name, far);
  return {std::move(near), std::move(far)};
}

Eigen::Matrix3d Rz(double a) { return Eigen::AngleAxisd(a, Vector3d::UnitZ()).toRotationMatrix(); }
Eigen::Matrix3d Ry(double a) { return Eigen::AngleAxisd(a, Vector3d::UnitY()).toRotationMatrix(); }

// Ground rising toward +x (local) at `slope`: a 100 m x 100 m x 2 m slab through the origin,
// its top face the plane z = -x tan(slope) (NED: up is -z).
SolidScene TiltedGround(double yaw, double slope) {
  SolidScene s;
  const Eigen::Matrix3d R = Ry(slope);  // rotates the slab's top (-z face) toward +x
  s.AddBox(Yawed(yaw, At(R * Vector3d(0, 0, 1.0), R)), Vector3d(50, 50, 1.0));
  return s;
}

// The vehicle at a perpendicular height of 1-4.5 m over the slope, within 4 m of the origin.
Vector3d OverSlope(double yaw, double slope, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> along(-4, 4), height(1.0, 4.5);
  const Eigen::Matrix3d R = Rz(yaw) * Ry(slope);
  const double h = height(rng);
  const double y = along(rng);
  const double x = along(rng);
  return R * Vector3d(x, y, -h);
}

TEST(PlaneExtractionScenes, TiltedGroundAtEveryYawGivesTheSlopesPlane) {
  // On a 10 deg slope the 0.1 m voxel centres form level terraces 0.57 m wide: a patch on one
  // or two of them reads level (10 deg off) and, extended to the unseen foot, comes near.
  const SceneLimits kTerraces{5.0, 1.0, 0.06, 0.05, 0.6};
  for (const double slope_deg : {10.0, 30.0, 35.0, 40.0}) {
    const double slope = slope_deg * kDeg;
    char name[64];
    std::snprintf(name, sizeof name, "ground tilted %.0f deg", slope_deg);
    SCOPED_TRACE(name);
    const auto [near, far] = RunScene(
        name, [&](double yaw) { return TiltedGround(yaw, slope); },
        [&](double yaw, std::mt19937_64& rng) { return OverSlope(yaw, slope, rng); }, 4, 31);
    ExpectScene(near, slope_deg < 20 ? kTerraces : SceneLimits{});
    ExpectScene(far, slope_deg < 20 ? kTerraces : SceneLimits{});
  }
}

// The default (no unseen-foot extension): whatever the scene, no plane comes nearer than the
// surface (beyond the allowance max(0.1 m, 2 % d)) — on tilted ground at every yaw and on a dome
// whose closest point the lidar never sees. The price: where the foot is unseen the plane is the
// tangent plane at the nearest point seen, whose normal may be off the true one (counted as
// "without a plane" by the scene report); in missions the map remembers the ground under the
// vehicle (tests/verdicts/terrain_flights_test.cc: p95 0.2-0.7 deg along the valley).
TEST(PlaneExtractionScenes, DefaultNeverComesNearerThanWhatItSaw) {
  const PlaneExtractionParams defaults;
  ASSERT_EQ(defaults.unseen_extension_max_tilt_deg, 0.0);
  for (const double slope_deg : {10.0, 35.0}) {
    const double slope = slope_deg * kDeg;
    SCOPED_TRACE(slope_deg);
    const auto [near, far] = RunScene(
        "ground tilted, default", [&](double yaw) { return TiltedGround(yaw, slope); },
        [&](double yaw, std::mt19937_64& rng) { return OverSlope(yaw, slope, rng); }, 4, 31, defaults);
    EXPECT_EQ(near.too_near, 0);
    EXPECT_EQ(far.too_near, 0);
  }
  const auto [near, far] = RunScene(
      "dome R 4 m, default",
      [](double) {
        SolidScene s;
        s.AddSphere(Vector3d::Zero(), 4.0);
        s.AddBox(At(Vector3d(0, 0, 1.0)), Vector3d(50, 50, 1.0));
        return s;
      },
      [](double yaw, std::mt19937_64& rng) {
        std::uniform_real_distribution<double> elevation(10 * kDeg, 60 * kDeg), h(1.0, 4.5);
        const double e = elevation(rng);
        return Vector3d((4.0 + h(rng)) * Vector3d(std::cos(e) * std::cos(yaw), std::cos(e) * std::sin(yaw), -std::sin(e)));
      },
      4, 33, defaults);
  EXPECT_EQ(near.too_near, 0);
  EXPECT_EQ(far.too_near, 0);
}

// A hillside: the flank (20-45 deg slope) of a hill of radius 30 m; the vehicle 1-4.5 m off it.
TEST(PlaneExtractionScenes, HillsideAtEveryYaw) {
  static constexpr double kR = 30.0;
  const auto [near, far] = RunScene(
      "hillside R 30 m",
      [](double) {
        SolidScene s;
        s.AddSphere(Vector3d(0, 0, kR), kR);  // top at the origin (NED: up is -z)
        return s;
      },
      [](double yaw, std::mt19937_64& rng) {
        std::uniform_real_distribution<double> polar(20 * kDeg, 45 * kDeg), h(1.0, 4.5), jitter(-0.2, 0.2);
        const double t = polar(rng), a = yaw + jitter(rng);
        const Vector3d u(std::sin(t) * std::cos(a), std::sin(t) * std::sin(a), -std::cos(t));
        return Vector3d(Vector3d(0, 0, kR) + (kR + h(rng)) * u);
      },
      4, 32);
  // Not at the target (sensing/README.md): the closest point is never seen.
  ExpectScene(near, {7.0, 1.8, 0.06, 0.25, 0.55});
  ExpectScene(far, {7.7, 2.3, 0.4, 0.5, 1.15});
}

// A dome (radius 4 m) on the ground; the vehicle around it, 1-4.5 m off, seen from beside and
// from above.
TEST(PlaneExtractionScenes, DomeOnTheGroundAtEveryYaw) {
  const auto [near, far] = RunScene(
      "dome R 4 m on the ground",
      [](double) {
        SolidScene s;
        s.AddSphere(Vector3d::Zero(), 4.0);
        s.AddBox(At(Vector3d(0, 0, 1.0)), Vector3d(50, 50, 1.0));  // top at z = 0
        return s;
      },
      [](double yaw, std::mt19937_64& rng) {
        std::uniform_real_distribution<double> elevation(10 * kDeg, 60 * kDeg), h(1.0, 4.5), jitter(-0.2, 0.2);
        const double e = elevation(rng), a = yaw + jitter(rng);
        return Vector3d((4.0 + h(rng)) * Vector3d(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), -std::sin(e)));
      },
      4, 33);
  // Not at the target (sensing/README.md): the closest point is never seen. (With the extension
  // limited to planes facing up, the dome's steep flanks no longer extend: p95 6.6 and 8.0 deg.)
  ExpectScene(near, {7.0, 0.6, 0.62, 0.55, 1.95});
  ExpectScene(far, {8.5, 0.9, 0.78, 0.4, 1.95});
}

// A pitched roof (two 0.2 m slabs meeting at a ridge 6 m up, overlapping under it, as modellers
// build them) at 30 and 45 deg; the vehicle 1-4.5 m above either slope or the ridge.
TEST(PlaneExtractionScenes, PitchedRoofAtEveryYaw) {
  for (const double pitch_deg : {30.0, 45.0}) {
    const double pitch = pitch_deg * kDeg;
    char name[64];
    std::snprintf(name, sizeof name, "pitched roof %.0f deg", pitch_deg);
    SCOPED_TRACE(name);
    const Vector3d ridge(0, 0, -6.0);
    const auto [near, far] = RunScene(
        name,
        [&](double yaw) {
          SolidScene s;
          for (const double side : {1.0, -1.0}) {
            const Vector3d down(side * std::cos(pitch), 0, std::sin(pitch));  // down the slope
            const Vector3d up_n(side * std::sin(pitch), 0, -std::cos(pitch));  // the slab's top normal
            Eigen::Matrix3d R;
            R << down, Vector3d::UnitY(), down.cross(Vector3d::UnitY());
            s.AddBox(Yawed(yaw, At(ridge + 3.0 * down - 0.1 * up_n, R)), Vector3d(3.0, 6.0, 0.1));
          }
          return s;
        },
        [&](double yaw, std::mt19937_64& rng) {
          std::uniform_real_distribution<double> across(-4.5, 4.5), along(-3.0, 3.0), h(1.0, 4.5);
          const double x = across(rng);
          const double side = x >= 0 ? 1.0 : -1.0;
          const Vector3d on_roof = ridge + Vector3d(x, along(rng), std::abs(x) * std::tan(pitch));
          const Vector3d up_n(side * std::sin(pitch), 0, -std::cos(pitch));
          return Vector3d(Rz(yaw) * (on_roof + h(rng) * up_n));
        },
        4, 34);
    ExpectScene(near, {5.0, 1.0, 0.42, 0.13, 1.7});
    ExpectScene(far, {5.0, 1.0, 0.65, 0.08, 1.7});
  }
}

// Building features on the ground, 6 m tall walls 0.3 m thick; the vehicle 0.5-4 m above the
// ground. The level 16-beam lidar sees +-15 deg: closest points beyond that are never seen and
// not compared (RunScene's fov_deg).
constexpr double kWallHalf = 0.15;

SolidScene GroundScene(double yaw) {
  SolidScene s;
  s.AddBox(Yawed(yaw, At(Vector3d(0, 0, 1.0))), Vector3d(50, 50, 1.0));  // top at z = 0
  return s;
}
// A wall box from (x0, y0) to (x1, y1) (local, horizontal), 0.3 m thick, from the ground to z_top.
void AddWall(SolidScene* s, double yaw, const Eigen::Vector2d& a, const Eigen::Vector2d& b, double z_lo,
             double z_hi, double half_thickness = kWallHalf) {
  const Eigen::Vector2d d = b - a;
  Eigen::Matrix3d R = Rz(std::atan2(d.y(), d.x()));
  const Eigen::Vector2d m = 0.5 * (a + b);
  s->AddBox(Yawed(yaw, At(Vector3d(m.x(), m.y(), 0.5 * (z_lo + z_hi)), R)),
            Vector3d(0.5 * d.norm(), half_thickness, 0.5 * (z_hi - z_lo)));
}
Vector3d Height(std::mt19937_64& rng) { return Vector3d(0, 0, -std::uniform_real_distribution<double>(0.5, 4.0)(rng)); }

TEST(PlaneExtractionScenes, OutsideCornerOfABuilding) {
  const auto [near, far] = RunScene(
      "outside corner",
      [](double yaw) {
        SolidScene s = GroundScene(yaw);
        s.AddBox(Yawed(yaw, At(Vector3d(-5, -5, -3))), Vector3d(5, 5, 3));  // corner at (0, 0)
        return s;
      },
      [](double yaw, std::mt19937_64& rng) {
        std::uniform_real_distribution<double> uv(-3.0, 4.5);
        Vector3d p;
        do {
          const double y = uv(rng);
          const double x = uv(rng);
          p = Vector3d(x, y, 0);
        } while (p.x() < 0.5 && p.y() < 0.5);
        return Vector3d(Rz(yaw) * (p + Height(rng)));
      },
      4, 41, {}, {}, 16.0);
  ExpectScene(near);
  ExpectScene(far);
}

TEST(PlaneExtractionScenes, InsideCornerOfTwoWalls) {
  const auto [near, far] = RunScene(
      "inside corner",
      [](double yaw) {
        SolidScene s = GroundScene(yaw);
        AddWall(&s, yaw, {-kWallHalf, -kWallHalf}, {8, -kWallHalf}, -6, 0);  // along x, face y = 0
        AddWall(&s, yaw, {-kWallHalf, -kWallHalf}, {-kWallHalf, 8}, -6, 0);  // along y, face x = 0
        return s;
      },
      [](double yaw, std::mt19937_64& rng) {
        std::uniform_real_distribution<double> uv(0.6, 4.5);
        const Vector3d h = Height(rng);
        const double y = uv(rng);
        const double x = uv(rng);
        return Vector3d(Rz(yaw) * (Vector3d(x, y, 0) + h));
      },
      4, 42, {}, {}, 16.0);
  ExpectScene(near, {5.0, 1.0, 0.05, 0.04, 0.06});
  ExpectScene(far, {5.0, 1.0, 0.05, 0.02, 0.06});
}

// A wall (face y = 0, 12 m long) with an opening [x0, x1] x [z0, z1] (z up negative) whose pane
// is set `depth` into it; the vehicle in front, within 3 m of the opening's middle.
SolidScene RecessScene(double yaw, double x0, double x1, double z_top, double z_bottom, double depth) {
  SolidScene s = GroundScene(yaw);
  const double t = 2 * kWallHalf;  // the wall from y = 0 (outer face) to y = -t
  const auto wall = [&](double xa, double xb, double za, double zb) {  // za < zb (za higher)
    if (xb - xa < 1e-6 || zb - za < 1e-6) return;
    s.AddBox(Yawed(yaw, At(Vector3d(0.5 * (xa + xb), -0.5 * t, 0.5 * (za + zb)))),
             Vector3d(0.5 * (xb - xa), 0.5 * t, 0.5 * (zb - za)));
  };
  wall(-6, x0, -6, 0);
  wall(x1, 6, -6, 0);
  wall(x0, x1, -6, z_top);
  wall(x0, x1, z_bottom, 0);
  // The pane (glass or a door), 4 cm thick, its face `depth` behind the wall's face.
  s.AddBox(Yawed(yaw, At(Vector3d(0.5 * (x0 + x1), -depth - 0.02, 0.5 * (z_top + z_bottom)))),
           Vector3d(0.5 * (x1 - x0), 0.02, 0.5 * (z_bottom - z_top)));
  const Eigen::Matrix3d R = Rz(-yaw);
  s.on_rim = [=](const Vector3d& q_I) {
    const Vector3d q = R * q_I;  // local
    if (q.y() < -depth + 0.01 || q.y() > 0.01) return false;  // on the pane or in front
    const bool in_x = q.x() > x0 - 0.01 && q.x() < x1 + 0.01, in_z = q.z() > z_top - 0.01 && q.z() < z_bottom + 0.01;
    const bool on_x = std::abs(q.x() - x0) < 0.01 || std::abs(q.x() - x1) < 0.01;
    const bool on_z = std::abs(q.z() - z_top) < 0.01 || std::abs(q.z() - z_bottom) < 0.01;
    return (on_x && in_z) || (on_z && in_x);
  };
  return s;
}

Vector3d InFrontOfAWall(double yaw, double x_mid, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> d(0.8, 4.5), lateral(-3.0, 3.0);
  const Vector3d h = Height(rng);
  const double y = d(rng);
  const double x = lateral(rng);
  return Vector3d(Rz(yaw) * (Vector3d(x_mid + x, y, 0) + h));
}

TEST(PlaneExtractionScenes, WindowRecess) {
  for (const double depth : {0.2, 0.3}) {
    char name[64];
    std::snprintf(name, sizeof name, "window recess %.1f m", depth);
    SCOPED_TRACE(name);
    const auto [near, far] = RunScene(
        name, [&](double yaw) { return RecessScene(yaw, -0.6, 0.6, -2.5, -1.0, depth); },
        [](double yaw, std::mt19937_64& rng) { return InFrontOfAWall(yaw, 0.0, rng); }, 4, 43, {}, {}, 16.0);
    ExpectScene(near, {5.0, 1.0, 0.05, 0.0, 0.0, 0.2});
    ExpectScene(far, {5.0, 1.0, 0.05, 0.0, 0.0, 0.1});
  }
}

TEST(PlaneExtractionScenes, DoorRecess) {
  for (const double depth : {0.2, 0.3}) {
    char name[64];
    std::snprintf(name, sizeof name, "door recess %.1f m", depth);
    SCOPED_TRACE(name);
    const auto [near, far] = RunScene(
        name, [&](double yaw) { return RecessScene(yaw, -0.5, 0.5, -2.1, 0.0, depth); },
        [](double yaw, std::mt19937_64& rng) { return InFrontOfAWall(yaw, 0.0, rng); }, 4, 44, {}, {}, 16.0);
    ExpectScene(near, {5.0, 1.0, 0.05, 0.0, 0.0, 0.25});
    ExpectScene(far, {5.0, 1.0, 0.05, 0.0, 0.0, 0.1});
  }
}

// A 4 m wall (face y = 0) under a 0.25 m roof slab overhanging it by 0.3-0.6 m; the vehicle
// beside the wall from 2 m below the eave to 1 m above it.
TEST(PlaneExtractionScenes, Eave) {
  for (const double overhang : {0.3, 0.6}) {
    char name[64];
    std::snprintf(name, sizeof name, "eave %.1f m", overhang);
    SCOPED_TRACE(name);
    const auto [near, far] = RunScene(
        name,
        [&](double yaw) {
          SolidScene s = GroundScene(yaw);
          AddWall(&s, yaw, {-6, -kWallHalf}, {6, -kWallHalf}, -4.0, 0.0);
          s.AddBox(Yawed(yaw, At(Vector3d(0, 0.5 * (overhang - 4.0), -4.125))),
                   Vector3d(6.5, 0.5 * (overhang + 4.0), 0.125));
          return s;
        },
        [](double yaw, std::mt19937_64& rng) {
          std::uniform_real_distribution<double> d(0.8, 4.5), lateral(-4.0, 4.0), z(-5.0, -2.0);
          const double h = z(rng);
          const double y = d(rng);
          const double x = lateral(rng);
          return Vector3d(Rz(yaw) * Vector3d(x, y, h));
        },
        4, 45, {}, {}, 16.0);
    ExpectScene(near, {10.6, 3.1, 0.26, 0.26, 2.65});
    ExpectScene(far, {7.3, 2.8, 0.24, 0.15, 2.65});
  }
}

// A crease: two flat faces (0.2 m slabs, 8 m tall, 6 m long) meeting along a vertical line at an
// angle alpha of 90, 120 or 150 deg between them, at every yaw; the vehicle 0.8-3 m from the line,
// outside the wedge (convex: an eave's or a crest's edge, a building's corner) or inside it
// (concave: a jamb and its pane, a room's corner, a valley). Near the line one fit ball holds both
// faces (issues 8 and 15: the flights' rims and crests).
SolidScene CreaseScene(double yaw, double alpha, bool convex) {
  SolidScene s;
  const Vector3d a = Vector3d::UnitX(), n_a = Vector3d::UnitY();  // face A; the wedge is on +n_a
  const Vector3d b(std::cos(alpha), std::sin(alpha), 0.0), n_b(std::sin(alpha), -std::cos(alpha), 0.0);
  const double inward = convex ? 0.1 : -0.1;  // convex: the slabs fill the wedge behind its faces
  Eigen::Matrix3d R_b;
  R_b << b, n_b, -Vector3d::UnitZ();
  s.AddBox(Yawed(yaw, At(3.0 * a + inward * n_a + Vector3d(0, 0, -2.0))), Vector3d(3.0, 0.1, 4.0));
  s.AddBox(Yawed(yaw, At(3.0 * b + inward * n_b + Vector3d(0, 0, -2.0), R_b)), Vector3d(3.0, 0.1, 4.0));
  return s;
}

TEST(PlaneExtractionScenes, CreaseOfTwoFaces) {
  // The targets where the extraction meets them, else the figure it reaches today. The
  // plane compared is the one whose contact is nearest to the solid's closest point.
  struct Case {
    double alpha_deg;
    bool convex;
    SceneLimits near, far;
  };
  const Case cases[] = {
      {90.0, true, {}, {}},
      {120.0, true, {}, {}},
      // Faces 30 deg apart: the ball at the crease stays within planar_rms_max; its PCA plane
      // blended the faces (p95 6.18 and 5.82 deg, max 13.6) before the planar ball's edge fit
      // (step 4), which leaves p95 5.16 and 5.12 deg (max 13.0: balls that fail its tests).
      {150.0, true, {5.2}, {5.2}},
      {90.0, false, {}, {}},
      // Concave: the farther face's foot, inside the fit ball of the nearer face's contact, is
      // often no candidate of its own (without a plane: 16 of 151, 20 of 162; 6 of 113, 9 of 119).
      {120.0, false, {5.0, 1.0, 0.11}, {5.0, 1.0, 0.125}},
      {150.0, false, {5.0, 1.0, 0.055}, {5.0, 1.0, 0.08}},
  };
  std::uint64_t seed = 46;
  for (const Case& c : cases) {
    const double alpha = c.alpha_deg * kDeg;
    char name[64];
    std::snprintf(name, sizeof name, "%s crease %.0f deg", c.convex ? "convex" : "concave", c.alpha_deg);
    SCOPED_TRACE(name);
    const auto [near, far] = RunScene(
        name, [&](double yaw) { return CreaseScene(yaw, alpha, c.convex); },
        [&](double yaw, std::mt19937_64& rng) {
          // Around the line: inside the wedge (0, alpha) or outside it (alpha, 360 deg), 10 deg
          // clear of grazing either face.
          std::uniform_real_distribution<double> r(0.8, 3.0);
          std::uniform_real_distribution<double> phi = c.convex
              ? std::uniform_real_distribution<double>(alpha + 10 * kDeg, 350 * kDeg)
              : std::uniform_real_distribution<double>(10 * kDeg, alpha - 10 * kDeg);
          const Vector3d h = Height(rng);
          const double f = phi(rng);
          const double d = r(rng);
          return Vector3d(Rz(yaw) * (d * Vector3d(std::cos(f), std::sin(f), 0.0) + h));
        },
        4, seed++, {}, {}, 16.0);
    ExpectScene(near, c.near);
    ExpectScene(far, c.far);
  }
}

TEST(PlaneExtraction, BadParametersAreRefusedWithFieldAndValue) {
  const auto message = [](const PlaneExtractionParams& p) {
    try {
      p.Validate();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  PlaneExtractionParams p;
  EXPECT_EQ(message(p), "accepted");
  p.d_star = -1.0;
  EXPECT_EQ(message(p), "plane_extraction.d_star = -1: must be finite and > 0");
  p = {};
  p.cluster_cell = 0.0;
  EXPECT_EQ(message(p), "plane_extraction.cluster_cell = 0: must be finite and > 0");
  p = {};
  p.fit_radius_max = 0.2;
  EXPECT_EQ(message(p),
            "plane_extraction.fit_radius_max = 0.2: must be >= plane_extraction.fit_radius_min = 0.4");
  p = {};
  p.merge_angle_deg = 120.0;
  EXPECT_EQ(message(p), "plane_extraction.merge_angle_deg = 120: must be in [0, 90]");
  p = {};
  p.min_fit_points = 2;
  EXPECT_EQ(message(p), "plane_extraction.min_fit_points = 2: must be >= 3");
  p = {};
  p.range_margin = NAN;
  EXPECT_EQ(message(p), "plane_extraction.range_margin = nan: must be finite and >= 0");
  p = {};
  p.cluster_cell = 1e-4;
  EXPECT_NE(message(p).find("plane_extraction.cluster_cell = 0.0001: too small"), std::string::npos);
  p = {};
  p.grow_lateral_steps = {3.0, 2.0};
  EXPECT_EQ(message(p), "plane_extraction.grow_lateral_steps[0] = 3 must be < "
                        "plane_extraction.grow_lateral_steps[1] = 2");
  p.grow_lateral_steps = {-1.0};
  EXPECT_EQ(message(p), "plane_extraction.grow_lateral_steps[0] = -1: must be finite and > 0");
  p.grow_lateral_steps = {};  // straight to the whole plane
  EXPECT_EQ(message(p), "accepted");
  p = {};
  p.min_grown_extent = -0.15;
  EXPECT_EQ(message(p), "plane_extraction.min_grown_extent = -0.15: must be finite and >= 0");
  p = {};
  p.min_axis_points = 5;
  EXPECT_EQ(message(p), "plane_extraction.min_axis_points = 5: must be >= 6");
  p = {};
  p.axis_refine_scale = 0.5;
  EXPECT_EQ(message(p), "plane_extraction.axis_refine_scale = 0.5: must be finite and >= 1");
  p.axis_refine_scale = NAN;
  EXPECT_EQ(message(p), "plane_extraction.axis_refine_scale = nan: must be finite and >= 1");
  p = {};
  p.axis_refine_angle_deg = 95.0;
  EXPECT_EQ(message(p), "plane_extraction.axis_refine_angle_deg = 95: must be in [0, 90]");
  p = {};
  p.facing_angle_deg = NAN;
  EXPECT_EQ(message(p), "plane_extraction.facing_angle_deg = nan: must be in [0, 90]");
  p = {};
  p.curved_on_planar_angle_deg = -1.0;
  EXPECT_EQ(message(p), "plane_extraction.curved_on_planar_angle_deg = -1: must be in [0, 90]");
  p = {};
  p.edge_min_face_width = 0.0;
  EXPECT_EQ(message(p), "plane_extraction.edge_min_face_width = 0: must be finite and > 0");
  p = {};
  p.edge_max_curvature = -0.5;
  EXPECT_EQ(message(p), "plane_extraction.edge_max_curvature = -0.5: must be finite and >= 0");
  p = {};
  p.edge_min_angle_deg = 100.0;
  EXPECT_EQ(message(p), "plane_extraction.edge_min_angle_deg = 100: must be in [0, 90]");
  p = {};
  p.planar_rms_max = -0.05;
  EXPECT_THROW(PlaneExtractor{p}, std::invalid_argument);
}

}  // namespace
}  // namespace hoverguard
