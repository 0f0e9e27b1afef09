#include "sensing/plane_extraction.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <pcl/common/centroid.h>
#include <pcl/common/eigen.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

#include "control/parameter_checks.h"

namespace hoverguard {

namespace {

void RequireAtLeast(const std::string& path, int value, int lo) {
  if (value < lo) {
    throw std::invalid_argument(path + " = " + std::to_string(value) + ": must be >= " +
                                std::to_string(lo));
  }
}

using Clock = std::chrono::steady_clock;
double Ms(Clock::time_point since) {
  return std::chrono::duration<double, std::milli>(Clock::now() - since).count();
}

constexpr double kDegToRad = M_PI / 180.0;

// Grid cell coordinates packed in 3 x 14 bits (+-8191 cells: the crop is tens of metres), and a
// 20-bit obstacle label above them for the per-obstacle cell map.
constexpr int kAxisBits = 14;
constexpr int64_t kAxisOffset = int64_t{1} << (kAxisBits - 1);
inline uint64_t PackCell(int ix, int iy, int iz) {
  return (static_cast<uint64_t>(ix + kAxisOffset) << (2 * kAxisBits)) |
         (static_cast<uint64_t>(iy + kAxisOffset) << kAxisBits) |
         static_cast<uint64_t>(iz + kAxisOffset);
}
inline uint64_t WithLabel(uint64_t cell, int label) {
  return cell | (static_cast<uint64_t>(label) << (3 * kAxisBits));
}

// The grid's cells by packed key (open addressing, linear probing, a multiplicative hash), in
// place of std::unordered_map (libstdc++'s identity hash, a division and a node per lookup):
// BM_ExtractAndTrack50Trunks 1.38-1.46 -> 1.20 ms. The cells' indices are assigned in insertion
// order, so nothing depends on the table's layout.
class CellTable {
 public:
  // Empties the table, sized for up to n keys (load <= 1/2).
  void Reset(std::size_t n) {
    std::size_t capacity = 16;
    int bits = 4;
    while (capacity < 2 * n) {
      capacity <<= 1;
      ++bits;
    }
    keys_.assign(capacity, kEmpty);
    values_.resize(capacity);
    mask_ = capacity - 1;
    shift_ = 64 - bits;
  }
  // The value of key, after storing `value` for it when it was absent (*inserted says which).
  int Insert(uint64_t key, int value, bool* inserted) {
    for (std::size_t s = Slot(key);; s = (s + 1) & mask_) {
      if (keys_[s] == key) {
        *inserted = false;
        return values_[s];
      }
      if (keys_[s] == kEmpty) {
        keys_[s] = key;
        values_[s] = value;
        *inserted = true;
        return value;
      }
    }
  }
  int Find(uint64_t key) const {  // -1 when absent
    for (std::size_t s = Slot(key);; s = (s + 1) & mask_) {
      if (keys_[s] == key) return values_[s];
      if (keys_[s] == kEmpty) return -1;
    }
  }

 private:
  static constexpr uint64_t kEmpty = ~uint64_t{0};  // no key: 3 x 14 + 20 bits < 64
  std::size_t Slot(uint64_t key) const { return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> shift_); }
  std::vector<uint64_t> keys_;
  std::vector<int> values_;
  std::size_t mask_ = 0;
  int shift_ = 60;
};

struct UnionFind {
  std::vector<int> parent;
  void Reset(int n) {
    parent.resize(n);
    std::iota(parent.begin(), parent.end(), 0);
  }
  int Find(int a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  }
  void Unite(int a, int b) {
    a = Find(a);
    b = Find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

// A plane during extraction, in coordinates relative to the vehicle (p at the origin), so that
// d = -c_rel.
struct LocalPlane {
  Eigen::Vector3d n = Eigen::Vector3d::UnitX();
  double c_rel = 0.0;
  SurfaceKind kind = SurfaceKind::kPlanar;
  Eigen::Vector3d contact = Eigen::Vector3d::Zero();
  std::vector<int> support;  // indices of the fitted points (planar: the merge refits on them)
  std::vector<int> hull;     // planar: the support's convex hull in the plane (point indices)
  bool hull_ready = false;   // hull is that of the current support and plane (made on demand)
  Eigen::Vector3d spread_axis = Eigen::Vector3d::Zero();  // the support's long axis (or zero)
  int support_points = 0;
  double rms = 0.0;
  int obstacle = -1;
  int patches = 1;
  bool alive = true;
  double Distance() const { return -c_rel; }
};

double AngleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

// An orthonormal basis (u, v) of the plane with normal n; the hull and the support box do not
// depend on which one.
void PlaneBasis(const Eigen::Vector3d& n, Eigen::Vector3d* u, Eigen::Vector3d* v) {
  int k = 0;
  if (std::abs(n[1]) < std::abs(n[k])) k = 1;
  if (std::abs(n[2]) < std::abs(n[k])) k = 2;
  *u = n.cross(Eigen::Vector3d::Unit(k)).normalized();
  *v = n.cross(*u);
}

double Cross2(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
}

// The closest point to x of the convex polygon `poly` (counter-clockwise; 1 or 2 vertices: a
// point or a segment), and whether x is inside it.
Eigen::Vector2d ClosestOnPolygon(const std::vector<Eigen::Vector2d>& poly, const Eigen::Vector2d& x,
                                 bool* inside) {
  const int m = static_cast<int>(poly.size());
  *inside = m >= 3;
  for (int k = 0; k < m && *inside; ++k) *inside = Cross2(poly[k], poly[(k + 1) % m], x) >= 0.0;
  if (*inside) return x;
  Eigen::Vector2d best = poly[0];
  for (int k = 0; k < m; ++k) {
    const Eigen::Vector2d a = poly[k], e = poly[(k + 1) % m] - a;
    const double len2 = e.squaredNorm();
    const double t = len2 > 0.0 ? std::clamp((x - a).dot(e) / len2, 0.0, 1.0) : 0.0;
    const Eigen::Vector2d c = a + t * e;
    if ((c - x).squaredNorm() < (best - x).squaredNorm()) best = c;
  }
  return best;
}

bool SegmentsCross(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                   const Eigen::Vector2d& d) {
  return Cross2(a, b, c) * Cross2(a, b, d) < 0.0 && Cross2(c, d, a) * Cross2(c, d, b) < 0.0;
}

// The distance between two convex polygons (0 when they overlap).
double PolygonGap(const std::vector<Eigen::Vector2d>& A, const std::vector<Eigen::Vector2d>& B) {
  double gap = std::numeric_limits<double>::infinity();
  bool inside = false;
  for (const Eigen::Vector2d& a : A) {
    gap = std::min(gap, (ClosestOnPolygon(B, a, &inside) - a).norm());
    if (inside) return 0.0;
  }
  for (const Eigen::Vector2d& b : B) {
    gap = std::min(gap, (ClosestOnPolygon(A, b, &inside) - b).norm());
    if (inside) return 0.0;
  }
  const int na = static_cast<int>(A.size()), nb = static_cast<int>(B.size());
  for (int i = 0; na > 1 && i < na; ++i) {
    for (int j = 0; nb > 1 && j < nb; ++j) {
      if (SegmentsCross(A[i], A[(i + 1) % na], B[j], B[(j + 1) % nb])) return 0.0;
    }
  }
  return gap;
}

}  // namespace

double SupportBox::Distance(const Eigen::Vector3d& x_I) const {
  const Eigen::Vector3d y = axes_I.transpose() * (x_I - centre_I);
  return (y.cwiseAbs() - half).cwiseMax(0.0).norm();
}

bool SupportBox::SegmentHits(const Eigen::Vector3d& a_I, const Eigen::Vector3d& b_I, double margin) const {
  // Far from the box's bounding sphere: no hit (most pairs of the tracker's occlusion test).
  const Eigen::Vector3d ab = b_I - a_I, ac = centre_I - a_I;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp(ac.dot(ab) / len2, 0.0, 1.0) : 0.0;
  const double reach = half.norm() + margin;
  if ((ac - t * ab).squaredNorm() > reach * reach) return false;
  // The slab test in the box's frame.
  const Eigen::Vector3d a = axes_I.transpose() * (a_I - centre_I), d = axes_I.transpose() * (b_I - a_I);
  const Eigen::Vector3d h = half.array() + margin;
  double t0 = 0.0, t1 = 1.0;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-12) {
      if (std::abs(a[k]) > h[k]) return false;
      continue;
    }
    double lo = (-h[k] - a[k]) / d[k], hi = (h[k] - a[k]) / d[k];
    if (lo > hi) std::swap(lo, hi);
    t0 = std::max(t0, lo);
    t1 = std::min(t1, hi);
    if (t0 > t1) return false;
  }
  return true;
}

const char* SurfaceKindName(SurfaceKind kind) {
  switch (kind) {
    case SurfaceKind::kPlanar: return "planar";
    case SurfaceKind::kCurved: return "curved";
  }
  return "unknown";
}

void PlaneExtractionParams::Validate(const std::string& path) const {
  RequirePositive(path + ".d_star", d_star);
  RequireNonNegative(path + ".range_margin", range_margin);
  RequireNonNegative(path + ".foot_tolerance", foot_tolerance);
  RequireInRange(path + ".foot_view_cone_deg", foot_view_cone_deg, 1e-6, 45.0);
  RequireInRange(path + ".unseen_extension_max_tilt_deg", unseen_extension_max_tilt_deg, 0.0, 90.0);
  if (clustering != ClusteringMethod::kVoxelGrid && clustering != ClusteringMethod::kPclEuclidean) {
    throw std::invalid_argument(path + ".clustering = " + std::to_string(static_cast<int>(clustering)) +
                                ": must be kVoxelGrid or kPclEuclidean");
  }
  RequirePositive(path + ".cluster_cell", cluster_cell);
  RequireAtLeast(path + ".min_cluster_points", min_cluster_points, 1);
  RequireInRange(path + ".facing_angle_deg", facing_angle_deg, 0.0, 90.0);
  RequirePositive(path + ".fit_radius_min", fit_radius_min);
  RequireNonNegative(path + ".fit_radius_per_m", fit_radius_per_m);
  RequirePositive(path + ".fit_radius_max", fit_radius_max);
  if (fit_radius_max < fit_radius_min) {
    throw std::invalid_argument(path + ".fit_radius_max = " + FormatValue(fit_radius_max) +
                                ": must be >= " + path + ".fit_radius_min = " +
                                FormatValue(fit_radius_min));
  }
  RequireAtLeast(path + ".min_fit_points", min_fit_points, 3);
  RequirePositive(path + ".planar_rms_max", planar_rms_max);
  RequirePositive(path + ".min_planar_extent", min_planar_extent);
  RequireAtLeast(path + ".min_planar_points", min_planar_points, 3);
  for (std::size_t k = 0; k < grow_lateral_steps.size(); ++k) {
    const std::string field = path + ".grow_lateral_steps[" + std::to_string(k) + "]";
    RequirePositive(field, grow_lateral_steps[k]);
    if (k > 0) {
      RequireLess(path + ".grow_lateral_steps[" + std::to_string(k - 1) + "]", grow_lateral_steps[k - 1],
                  field, grow_lateral_steps[k]);
    }
  }
  RequireNonNegative(path + ".min_grown_extent", min_grown_extent);
  RequirePositive(path + ".core_depth", core_depth);
  RequireNonNegative(path + ".core_radius", core_radius);
  RequirePositive(path + ".contact_reach", contact_reach);
  RequireInRange(path + ".axis_max_turn_deg", axis_max_turn_deg, 0.0, 90.0);
  RequireInRange(path + ".axis_spread_angle_deg", axis_spread_angle_deg, 0.0, 90.0);
  RequireInRange(path + ".axis_curvature_ratio", axis_curvature_ratio, 0.0, 1.0);
  RequireAtLeast(path + ".min_axis_points", min_axis_points, 6);
  if (!(std::isfinite(axis_refine_scale) && axis_refine_scale >= 1.0)) {
    throw std::invalid_argument(path + ".axis_refine_scale = " + FormatValue(axis_refine_scale) +
                                ": must be finite and >= 1");
  }
  RequireInRange(path + ".axis_refine_angle_deg", axis_refine_angle_deg, 0.0, 90.0);
  RequireFinite(path + ".core_bias", core_bias);
  RequirePositive(path + ".edge_min_face_width", edge_min_face_width);
  RequirePositive(path + ".edge_min_narrow_face_width", edge_min_narrow_face_width);
  if (edge_min_narrow_face_width > edge_min_face_width) {
    throw std::invalid_argument(path + ".edge_min_narrow_face_width = " + FormatValue(edge_min_narrow_face_width) +
                                ": must be <= " + path + ".edge_min_face_width = " +
                                FormatValue(edge_min_face_width));
  }
  RequireNonNegative(path + ".edge_max_curvature", edge_max_curvature);
  RequireInRange(path + ".edge_min_angle_deg", edge_min_angle_deg, 0.0, 90.0);
  RequireNonNegative(path + ".explain_offset", explain_offset);
  RequireNonNegative(path + ".explain_radius", explain_radius);
  RequireInRange(path + ".explain_angle_deg", explain_angle_deg, 0.0, 45.0);
  RequireInRange(path + ".merge_angle_deg", merge_angle_deg, 0.0, 90.0);
  RequireNonNegative(path + ".merge_offset", merge_offset);
  RequireNonNegative(path + ".merge_max_gap", merge_max_gap);
  RequireInRange(path + ".curved_on_planar_angle_deg", curved_on_planar_angle_deg, 0.0, 90.0);
  // The cell grid packs +-8191 cells per axis around the vehicle.
  const double crop = d_star + range_margin + fit_radius_max;
  if (crop / cluster_cell >= static_cast<double>(kAxisOffset - 2)) {
    throw std::invalid_argument(path + ".cluster_cell = " + FormatValue(cluster_cell) +
                                ": too small for a crop radius of " + FormatValue(crop) + " m");
  }
}

struct PlaneExtractor::Impl {
  explicit Impl(const PlaneExtractionParams& p) : params(p), cloud(new pcl::PointCloud<pcl::PointXYZ>) {}

  const PlaneExtractionParams params;
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud;  // cropped points relative to the vehicle
  std::vector<int> grow_scratch, axis_scratch;
  // KeepConnected's scratch: the cells of the growth candidates, and the flood fill over them.
  std::vector<std::array<int, 2>> grow_cell_xy;
  std::vector<int> grow_stack;
  std::vector<unsigned char> grow_reached;
  std::vector<unsigned char> surface_minimum;  // per point: a candidate by SurfaceMinimum
  int axis_seed = -1;        // the contact of the current Tangent fit, for the axis' larger ball
  double axis_radius = 0.0;
  std::vector<float> range;
  std::vector<int> label;  // obstacle per point, -1 for noise
  // The band of elevations the cropped points span (sines): where the sensor has looked.
  double sin_elevation_lo = 0.0, sin_elevation_hi = 0.0;
  std::vector<Eigen::Vector2d> hull_a, hull_b;  // scratch polygons
  std::vector<std::pair<Eigen::Vector2d, int>> hull_points;

  // Cells: keyed by (cell, obstacle label) so that each holds the points of one obstacle.
  CellTable cell_map;
  std::vector<uint64_t> cell_key;
  std::vector<int> cell_xyz;    // 3 per cell
  std::vector<int> cell_label;  // -1 before labelling
  std::vector<int> cell_start, cell_count, cell_nearest;
  std::vector<int> point_cell, sorted_points;
  // The occupied cells among each cell's 26 neighbours (all of its obstacle), found once by the
  // voxel-grid clustering (cell_adjacency; the PCL clustering leaves it off: then looked up).
  bool cell_adjacency = false;
  std::vector<std::pair<int, int>> cell_pairs;
  std::vector<int> adjacent_start, adjacent;
  std::vector<int> obstacle_start, obstacle_count, obstacle_points;
  UnionFind uf;
  std::vector<int> scratch, cap, local_core;
  pcl::Indices pcl_indices;

  template <typename Vec>
  void Crop(const std::vector<Vec>& points_I, const Eigen::Vector3d& p_I, double radius) {
    cloud->clear();
    range.clear();
    sin_elevation_lo = std::numeric_limits<double>::infinity();
    sin_elevation_hi = -sin_elevation_lo;
    const double r2 = radius * radius;
    for (const Vec& q : points_I) {
      const Eigen::Vector3d rel = q.template cast<double>() - p_I;
      const double d2 = rel.squaredNorm();
      if (!(d2 <= r2)) continue;  // also drops NaN
      cloud->push_back(pcl::PointXYZ(static_cast<float>(rel.x()), static_cast<float>(rel.y()),
                                     static_cast<float>(rel.z())));
      const double r = std::sqrt(d2);
      range.push_back(static_cast<float>(r));
      if (r > 0.0) {
        const double se = -rel.z() / r;  // NED: up is -z
        sin_elevation_lo = std::min(sin_elevation_lo, se);
        sin_elevation_hi = std::max(sin_elevation_hi, se);
      }
    }
  }

  Eigen::Vector3d Point(int i) const {
    const pcl::PointXYZ& q = (*cloud)[i];
    return Eigen::Vector3d(q.x, q.y, q.z);
  }

  void CellOf(int i, int* xyz) const {
    const pcl::PointXYZ& q = (*cloud)[i];
    const double s = params.cluster_cell;
    xyz[0] = static_cast<int>(std::floor(q.x / s));
    xyz[1] = static_cast<int>(std::floor(q.y / s));
    xyz[2] = static_cast<int>(std::floor(q.z / s));
  }

  // Builds the cell map keyed by (cell, label of the point), points sorted by cell, and each
  // cell's nearest point.
  void BuildCells() {
    const int n = static_cast<int>(cloud->size());
    cell_map.Reset(static_cast<std::size_t>(n));
    cell_key.clear();
    cell_xyz.clear();
    cell_label.clear();
    point_cell.resize(n);
    for (int i = 0; i < n; ++i) {
      int xyz[3];
      CellOf(i, xyz);
      const int lab = label.empty() ? -1 : label[i];
      const uint64_t key = WithLabel(PackCell(xyz[0], xyz[1], xyz[2]), lab < 0 ? 0 : lab + 1);
      bool inserted = false;
      const int cell = cell_map.Insert(key, static_cast<int>(cell_key.size()), &inserted);
      if (inserted) {
        cell_key.push_back(key);
        cell_xyz.insert(cell_xyz.end(), xyz, xyz + 3);
        cell_label.push_back(lab);
      }
      point_cell[i] = cell;
    }
    const int cells = static_cast<int>(cell_key.size());
    cell_count.assign(cells, 0);
    for (int i = 0; i < n; ++i) ++cell_count[point_cell[i]];
    cell_start.assign(cells + 1, 0);
    for (int c = 0; c < cells; ++c) cell_start[c + 1] = cell_start[c] + cell_count[c];
    sorted_points.resize(n);
    scratch.assign(cell_start.begin(), cell_start.end() - 1);
    cell_nearest.assign(cells, -1);
    for (int i = 0; i < n; ++i) {
      const int c = point_cell[i];
      sorted_points[scratch[c]++] = i;
      if (cell_nearest[c] < 0 || range[i] < range[cell_nearest[c]]) cell_nearest[c] = i;
    }
  }

  // Calls f(o) for each occupied cell o of cell c's obstacle among its 26 neighbours, until f
  // returns false.
  template <typename F>
  void ForEachNeighbour(int c, F f) const {
    if (cell_adjacency) {
      for (int k = adjacent_start[c]; k < adjacent_start[c + 1]; ++k) {
        if (!f(adjacent[k])) return;
      }
      return;
    }
    const int* xyz = &cell_xyz[3 * c];
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dz = -1; dz <= 1; ++dz) {
          if (dx == 0 && dy == 0 && dz == 0) continue;
          const int o = FindCell(xyz[0] + dx, xyz[1] + dy, xyz[2] + dz, cell_label[c]);
          if (o >= 0 && !f(o)) return;
        }
      }
    }
  }

  int FindCell(int x, int y, int z, int lab) const {
    return cell_map.Find(WithLabel(PackCell(x, y, z), lab < 0 ? 0 : lab + 1));
  }

  // Obstacles: connected components of occupied cells (26-neighbourhood).
  void ClusterVoxelGrid() {
    label.clear();
    BuildCells();  // unlabelled: one cell per grid cell
    const int cells = static_cast<int>(cell_key.size());
    uf.Reset(cells);
    cell_pairs.clear();
    for (int c = 0; c < cells; ++c) {
      const int* xyz = &cell_xyz[3 * c];
      for (int dx = -1; dx <= 1; ++dx) {
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dz = -1; dz <= 1; ++dz) {
            // Each pair once: only the 13 "forward" neighbours.
            if (dx * 9 + dy * 3 + dz <= 0) continue;
            const int o = FindCell(xyz[0] + dx, xyz[1] + dy, xyz[2] + dz, -1);
            if (o < 0) continue;
            uf.Unite(c, o);
            cell_pairs.push_back({c, o});
          }
        }
      }
    }
    // Adjacent cells are connected, so of one obstacle: the neighbour lists hold for the labelled
    // cells too.
    adjacent_start.assign(cells + 1, 0);
    for (const auto& [a, b] : cell_pairs) {
      ++adjacent_start[a + 1];
      ++adjacent_start[b + 1];
    }
    for (int c = 0; c < cells; ++c) adjacent_start[c + 1] += adjacent_start[c];
    adjacent.resize(2 * cell_pairs.size());
    {
      std::vector<int>& fill = scratch;
      fill.assign(adjacent_start.begin(), adjacent_start.end() - 1);
      for (const auto& [a, b] : cell_pairs) {
        adjacent[fill[a]++] = b;
        adjacent[fill[b]++] = a;
      }
    }
    cell_adjacency = true;
    std::vector<int>& size = scratch;
    size.assign(cells, 0);
    for (int c = 0; c < cells; ++c) size[uf.Find(c)] += cell_count[c];
    std::vector<int> compact(cells, -1);
    int obstacles = 0;
    for (int c = 0; c < cells; ++c) {
      const int root = uf.Find(c);
      if (size[root] < params.min_cluster_points) continue;
      if (compact[root] < 0) compact[root] = obstacles++;
      cell_label[c] = compact[root];
    }
    // Relabel the cell keys with their obstacle so that FindCell(.., label) works.
    cell_map.Reset(static_cast<std::size_t>(cells));
    for (int c = 0; c < cells; ++c) {
      const int lab = cell_label[c];
      const int* xyz = &cell_xyz[3 * c];
      cell_key[c] = WithLabel(PackCell(xyz[0], xyz[1], xyz[2]), lab < 0 ? 0 : lab + 1);
      bool inserted = false;
      cell_map.Insert(cell_key[c], c, &inserted);
    }
    label.resize(cloud->size());
    for (std::size_t i = 0; i < cloud->size(); ++i) label[i] = cell_label[point_cell[i]];
    GroupObstacles(obstacles);
  }

  void ClusterPclEuclidean() {
    cell_adjacency = false;
    label.assign(cloud->size(), -1);
    int obstacles = 0;
    if (!cloud->empty()) {
      pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
      tree->setInputCloud(cloud);
      std::vector<pcl::PointIndices> clusters;
      pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
      ec.setClusterTolerance(params.cluster_cell);
      ec.setMinClusterSize(params.min_cluster_points);
      ec.setMaxClusterSize(std::numeric_limits<int>::max());
      ec.setSearchMethod(tree);
      ec.setInputCloud(cloud);
      ec.extract(clusters);
      for (const pcl::PointIndices& cluster : clusters) {
        for (const auto i : cluster.indices) label[i] = obstacles;
        ++obstacles;
      }
    }
    BuildCells();
    GroupObstacles(obstacles);
  }

  void GroupObstacles(int obstacles) {
    obstacle_count.assign(obstacles, 0);
    for (int lab : label) {
      if (lab >= 0) ++obstacle_count[lab];
    }
    obstacle_start.assign(obstacles + 1, 0);
    for (int o = 0; o < obstacles; ++o) obstacle_start[o + 1] = obstacle_start[o] + obstacle_count[o];
    obstacle_points.resize(obstacle_start[obstacles]);
    scratch.assign(obstacle_start.begin(), obstacle_start.end() - 1);
    for (std::size_t i = 0; i < label.size(); ++i) {
      if (label[i] >= 0) obstacle_points[scratch[label[i]]++] = static_cast<int>(i);
    }
  }

  // Cells whose nearest point is nearer than the nearest point of every neighbouring cell of the
  // same obstacle (ties broken by index): local minima of the distance, nearest first.
  std::vector<int> Candidates() {
    std::vector<int> out;
    const int cells = static_cast<int>(cell_key.size());
    surface_minimum.assign(cloud->size(), 0);
    for (int c = 0; c < cells; ++c) {
      const int lab = cell_label[c];
      if (lab < 0) continue;
      const float r = range[cell_nearest[c]];
      bool minimum = true;
      ForEachNeighbour(c, [&](int o) {
        const float ro = range[cell_nearest[o]];
        if (ro < r || (ro == r && o < c)) minimum = false;
        return minimum;
      });
      if (!minimum && SurfaceMinimum(c)) {
        minimum = true;
        surface_minimum[cell_nearest[c]] = 1;
      }
      if (minimum) out.push_back(cell_nearest[c]);
    }
    std::sort(out.begin(), out.end(), [&](int a, int b) { return range[a] < range[b]; });
    return out;
  }

  // A cell that is no local minimum among the cells may still hold one of its surface: facing
  // the far wall of a corridor from near a side wall, the side wall's points next to the corner
  // are nearer and lie in the cells next to the far wall's nearest cell. True when no point of
  // the obstacle within cluster_cell of the cell's nearest point q is nearer than q, and the
  // points of q's fit ball that are not nearer than q (SurfacePatch) form a planar patch facing
  // the vehicle within facing_angle_deg: not the nearest point of one ring of a surface seen at
  // a slant (its rings lie farther apart than cluster_cell), nor a trunk's front.
  bool SurfaceMinimum(int c) {
    if (params.facing_angle_deg <= 0.0) return false;
    if (!PointMinimum(c)) return false;
    const int q = cell_nearest[c];
    std::vector<int>& patch = axis_scratch;
    SurfacePatch(q, FitRadius(range[q]), &patch);
    if (static_cast<int>(patch.size()) < params.min_planar_points) return false;
    const Pca pca = ComputePca(patch);
    if (!(std::sqrt(pca.values[0]) <= params.planar_rms_max && std::sqrt(pca.values[1]) >= params.min_planar_extent)) {
      return false;
    }
    const Eigen::Vector3d u = Point(q).normalized();  // from the vehicle (at the origin)
    return std::abs(pca.axes.col(0).dot(u)) >= std::cos(params.facing_angle_deg * kDegToRad);
  }

  // The points of the obstacle within `radius` of q that are not nearer than q.
  void SurfacePatch(int q, double radius, std::vector<int>* out) const {
    Neighbourhood(q, radius, out);
    const float r = range[q];
    out->erase(std::remove_if(out->begin(), out->end(), [&](int i) { return range[i] < r; }), out->end());
  }

  double FitRadius(double r) const {
    return std::clamp(params.fit_radius_min + params.fit_radius_per_m * r, params.fit_radius_min,
                      params.fit_radius_max);
  }

  // True when no point of the obstacle within cluster_cell of cell c's nearest point is nearer.
  bool PointMinimum(int c) const {
    const int q = cell_nearest[c];
    const float r = range[q];
    const Eigen::Vector3d x = Point(q);
    const double r2 = params.cluster_cell * params.cluster_cell;
    int nearer[26];
    int count = 0;
    bool reached = false;
    ForEachNeighbour(c, [&](int o) {
      if (!(range[cell_nearest[o]] < r)) return true;
      // Usually the nearer cell's own nearest point is within reach: no scan of its points.
      if ((Point(cell_nearest[o]) - x).squaredNorm() <= r2) {
        reached = true;
        return false;
      }
      nearer[count++] = o;
      return true;
    });
    if (reached) return false;
    for (int k = 0; k < count; ++k) {
      const int o = nearer[k];
      for (int idx = cell_start[o]; idx < cell_start[o + 1]; ++idx) {
        const int i = sorted_points[idx];
        if (range[i] < r && (Point(i) - x).squaredNorm() <= r2) return false;
      }
    }
    return true;
  }

  // The obstacle's points within `radius` of point q0.
  void Neighbourhood(int q0, double radius, std::vector<int>* out) const {
    out->clear();
    const int lab = label[q0];
    const Eigen::Vector3d c = Point(q0);
    const double r2 = radius * radius;
    const int k = static_cast<int>(std::ceil(radius / params.cluster_cell));
    const int lookups = (2 * k + 1) * (2 * k + 1) * (2 * k + 1);
    if (obstacle_count[lab] <= 4 * lookups) {
      for (int idx = obstacle_start[lab]; idx < obstacle_start[lab + 1]; ++idx) {
        const int i = obstacle_points[idx];
        if ((Point(i) - c).squaredNorm() <= r2) out->push_back(i);
      }
      return;
    }
    int xyz[3];
    CellOf(q0, xyz);
    for (int dx = -k; dx <= k; ++dx) {
      for (int dy = -k; dy <= k; ++dy) {
        for (int dz = -k; dz <= k; ++dz) {
          const int o = FindCell(xyz[0] + dx, xyz[1] + dy, xyz[2] + dz, lab);
          if (o < 0) continue;
          for (int idx = cell_start[o]; idx < cell_start[o + 1]; ++idx) {
            const int i = sorted_points[idx];
            if ((Point(i) - c).squaredNorm() <= r2) out->push_back(i);
          }
        }
      }
    }
  }

  struct Pca {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();  // columns: eigenvectors, ascending
    Eigen::Vector3d values = Eigen::Vector3d::Zero();
  };
  Pca ComputePca(const std::vector<int>& indices) {
    pcl_indices.assign(indices.begin(), indices.end());
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    Eigen::Vector4d centroid = Eigen::Vector4d::Zero();
    pcl::computeMeanAndCovarianceMatrix(*cloud, pcl_indices, cov, centroid);
    Pca pca;
    pca.mean = centroid.head<3>();
    pcl::eigen33(cov, pca.axes, pca.values);
    pca.values = pca.values.cwiseMax(0.0);
    return pca;
  }

  // The plane at contact q0 (see the header, step 4).
  LocalPlane Fit(int q0) {
    const PlaneExtractionParams& P = params;
    LocalPlane plane;
    plane.obstacle = label[q0];
    const double r_q0 = range[q0];
    const double radius = FitRadius(r_q0);
    std::vector<int> ball;
    // A surface minimum's ball leaves out the nearer surface beside it (the corridor's side
    // wall), which would make it read as a corner.
    if (surface_minimum[q0]) {
      SurfacePatch(q0, radius, &ball);
    } else {
      Neighbourhood(q0, radius, &ball);
    }
    double r0 = r_q0;
    for (int i : ball) r0 = std::min<double>(r0, range[i]);
    plane.support_points = static_cast<int>(ball.size());
    if (static_cast<int>(ball.size()) < P.min_fit_points) return Tangent(ball, r0, nullptr, &plane);
    // PCA of the radius neighbourhood. (A cap of the points nearest in range would be centred
    // on the true closest point, but on voxel centres it selects the voxels in front of the
    // surface: 3.6 cm of bias and 1.3 deg median normal error on a wall, against 0.2 cm and
    // 0.5 deg for the ball.)
    const Pca pca = ComputePca(ball);
    Eigen::Vector3d n = pca.axes.col(0);
    if (n.dot(pca.mean) > 0.0) n = -n;  // toward the vehicle (at the origin)
    plane.rms = std::sqrt(pca.values[0]);
    if (plane.rms <= P.planar_rms_max && std::sqrt(pca.values[1]) >= P.min_planar_extent &&
        static_cast<int>(ball.size()) >= P.min_planar_points) {
      // A shallow convex crease (faces 20-40 deg apart: two hill flanks, a low roof's ridge, a
      // 150 deg corner) stays within planar_rms_max across a ball, and its PCA plane blends the
      // faces (6-14 deg off the tangent plane at the crease). When the ball splits into two such
      // faces (EdgeFit, across the quadric's axis) and the vehicle is in the crease's edge region,
      // the tangent plane at the crease line instead.
      if (P.edge_fit && static_cast<int>(ball.size()) >= P.min_axis_points) {
        const Eigen::Vector3d a = Axis(ball, pca);
        Eigen::Vector3d n0 = n - n.dot(a) * a;
        if (a.squaredNorm() > 0.5 && n0.norm() > 0.5) {
          n0.normalize();
          LocalPlane edge = plane;
          bool on_edge = false;
          if (EdgeFit(ball, a, pca.mean, n0, &edge, &on_edge) && on_edge) return edge;
        }
      }
      plane.kind = SurfaceKind::kPlanar;
      plane.n = n;
      plane.spread_axis = pca.axes.col(2);
      plane.c_rel = n.dot(pca.mean);
      plane.contact = n * plane.c_rel;  // foot of the vehicle on the plane
      plane.support = ball;
      // A thin trunk's front strip reads flat at range, with a normal that errs by 5-15 deg; grown
      // over the visible surface it stays a narrow vertical strip, where a wall widens.
      if (Grow(pca.mean, std::sqrt(pca.values[1]), &plane) >= P.min_grown_extent) return plane;
      plane.support.clear();
      plane.support_points = static_cast<int>(ball.size());
      plane.rms = std::sqrt(pca.values[0]);
    }
    axis_seed = q0;
    axis_radius = radius;
    return Tangent(ball, r0, &pca, &plane);
  }

  // Refits a planar patch on every cropped point near its plane, in growing discs around the
  // patch's centroid (grow_lateral_steps, then unbounded): a wall's normal from a 1 m ball errs
  // by up to ~5 deg at close range (few rings), from the whole visible wall by a fraction of a
  // degree; the ground is one plane. Returns the middle spread sqrt(lambda1) of the final support.
  double Grow(const Eigen::Vector3d& centre, double extent, LocalPlane* plane) {
    const PlaneExtractionParams& P = params;
    const int n_points = static_cast<int>(cloud->size());
    std::vector<int>& sel = grow_scratch;
    const std::size_t steps = P.grow_lateral_steps.size();
    for (std::size_t step = 0; step <= steps; ++step) {
      const double lateral_max = step < steps ? P.grow_lateral_steps[step] : 1e9;
      sel.clear();
      const double l2 = lateral_max * lateral_max;
      for (int i = 0; i < n_points; ++i) {
        const Eigen::Vector3d q = Point(i);
        const double off = plane->n.dot(q) - plane->c_rel;
        if (std::abs(off) > P.explain_offset) continue;
        if ((q - centre - (plane->n.dot(q - centre)) * plane->n).squaredNorm() > l2) continue;
        sel.push_back(i);
      }
      KeepConnected(*plane, &sel);
      if (static_cast<int>(sel.size()) <= plane->support_points) continue;
      const Pca pca = ComputePca(sel);
      if (!(std::sqrt(pca.values[0]) <= P.planar_rms_max)) return extent;
      Eigen::Vector3d nn = pca.axes.col(0);
      if (nn.dot(pca.mean) > 0.0) nn = -nn;
      if (AngleBetween(nn, plane->n) > P.merge_angle_deg * kDegToRad) return extent;
      extent = std::sqrt(pca.values[1]);
      plane->n = nn;
      plane->spread_axis = pca.axes.col(2);
      plane->c_rel = nn.dot(pca.mean);
      plane->contact = nn * plane->c_rel;
      plane->rms = std::sqrt(pca.values[0]);
      plane->support = sel;
      plane->support_points = static_cast<int>(sel.size());
    }
    return extent;
  }

  // Keeps the points of sel (candidates of a growing patch: near its plane) that are connected
  // to the patch's current support through sel, in the plane: cells of g = max(merge_max_gap,
  // cluster_cell) in the plane's basis, each linked to those up to two cells away (points up
  // to 2 g apart always link, none beyond 4.2 g: with g / 2 cells, the forest's ground split
  // into pieces at trunks' shadows, 3.5 -> 7.0 deg p95 in its mission), so a wall stays one patch across a window
  // or a door (the gap Merge bridges too). A plane extended beyond its surface cuts other
  // surfaces along strips (a wall's plane the ground along the wall's line, a roof slope's
  // plane the ground 12 m away); those points lie on the plane but are no part of the patch,
  // and with them its hull covered air: a garden wall's plane kept 14 m long behind a vehicle,
  // a roof's plane 0.4 m under one flying beside the house.
  void KeepConnected(const LocalPlane& plane, std::vector<int>* sel) {
    if (sel->empty()) return;
    const double cell = std::max(params.merge_max_gap, params.cluster_cell);
    Eigen::Vector3d u, v;
    PlaneBasis(plane.n, &u, &v);
    const Eigen::Vector3f uf = u.cast<float>(), vf = v.cast<float>();
    const float inv = static_cast<float>(1.0 / cell);
    // Cells in a dense grid over the selection's extent in the plane (the crop is tens of
    // metres: a few hundred cells).
    std::vector<std::array<int, 2>>& xy = grow_cell_xy;
    xy.resize(sel->size());
    int lo[2] = {std::numeric_limits<int>::max(), std::numeric_limits<int>::max()};
    int hi[2] = {std::numeric_limits<int>::min(), std::numeric_limits<int>::min()};
    for (std::size_t k = 0; k < sel->size(); ++k) {
      const Eigen::Vector3f x = (*cloud)[(*sel)[k]].getVector3fMap();
      xy[k] = {static_cast<int>(std::floor(x.dot(uf) * inv)), static_cast<int>(std::floor(x.dot(vf) * inv))};
      for (int a = 0; a < 2; ++a) {
        lo[a] = std::min(lo[a], xy[k][a]);
        hi[a] = std::max(hi[a], xy[k][a]);
      }
    }
    const int W = hi[0] - lo[0] + 1, H = hi[1] - lo[1] + 1;
    if (W <= 3 && H <= 3) return;  // every cell links to every other
    // 0: empty, 1: occupied, 2: reached.
    std::vector<unsigned char>& grid = grow_reached;
    grid.assign(static_cast<std::size_t>(W) * H, 0);
    for (const auto& c : xy) grid[(c[0] - lo[0]) * H + (c[1] - lo[1])] = 1;
    std::vector<int>& stack = grow_stack;
    stack.clear();
    for (int i : plane.support) {
      const Eigen::Vector3f x = (*cloud)[i].getVector3fMap();
      const int cx = static_cast<int>(std::floor(x.dot(uf) * inv)) - lo[0];
      const int cy = static_cast<int>(std::floor(x.dot(vf) * inv)) - lo[1];
      if (cx < 0 || cy < 0 || cx >= W || cy >= H) continue;
      unsigned char& g = grid[cx * H + cy];
      if (g == 1) {
        g = 2;
        stack.push_back(cx * H + cy);
      }
    }
    while (!stack.empty()) {
      const int c = stack.back();
      stack.pop_back();
      const int cx = c / H, cy = c % H;
      for (int x = std::max(0, cx - 2); x <= std::min(W - 1, cx + 2); ++x) {
        for (int y = std::max(0, cy - 2); y <= std::min(H - 1, cy + 2); ++y) {
          unsigned char& g = grid[x * H + y];
          if (g != 1) continue;
          g = 2;
          stack.push_back(x * H + y);
        }
      }
    }
    std::size_t kept = 0;
    for (std::size_t k = 0; k < sel->size(); ++k) {
      if (grid[(xy[k][0] - lo[0]) * H + (xy[k][1] - lo[1])] == 2) (*sel)[kept++] = (*sel)[k];
    }
    sel->resize(kept);
  }

  // The axis of a cylinder-like neighbourhood (a trunk's generator, a box's edge): the in-plane
  // direction of least curvature of the quadric h = a + b.x + x'Kx/2 fitted in the PCA frame,
  // when it is clearly less curved than the other. Zero when there is none (a sphere, a vertex).
  Eigen::Vector3d Axis(const std::vector<int>& ball, const Pca& pca) const {
    const Eigen::Vector3d u = pca.axes.col(1), v = pca.axes.col(2), w = pca.axes.col(0);
    Eigen::Matrix<double, 6, 6> AtA = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> Atb = Eigen::Matrix<double, 6, 1>::Zero();
    for (int i : ball) {
      const Eigen::Vector3d x = Point(i) - pca.mean;
      const double t = x.dot(u), s = x.dot(v);
      Eigen::Matrix<double, 6, 1> row;
      row << 1.0, t, s, 0.5 * t * t, t * s, 0.5 * s * s;
      AtA.selfadjointView<Eigen::Lower>().rankUpdate(row);
      Atb += row * x.dot(w);
    }
    AtA = AtA.selfadjointView<Eigen::Lower>();
    AtA.diagonal().array() += 1e-9;
    const Eigen::Matrix<double, 6, 1> coef = AtA.ldlt().solve(Atb);
    Eigen::Matrix2d K;
    K << coef[3], coef[4], coef[4], coef[5];
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(K);
    const Eigen::Vector2d k = eig.eigenvalues().cwiseAbs();
    const int flat = k[0] <= k[1] ? 0 : 1;
    if (!(k[flat] <= params.axis_curvature_ratio * k[1 - flat])) return Eigen::Vector3d::Zero();
    const Eigen::Vector2d e = eig.eigenvectors().col(flat);
    return (e[0] * u + e[1] * v).normalized();
  }

  // One face of an edge: its plane (n toward the vehicle, <x, n> = c on it), and the flatness
  // and width of its points across the edge.
  struct Face {
    Eigen::Vector3d n = Eigen::Vector3d::UnitX(), mean = Eigen::Vector3d::Zero();
    double c = 0.0, rms = 0.0, curvature = 0.0, width = 0.0;
  };
  struct SidePoint {
    double s, h;  // across the edge and toward the vehicle, from the core's mean
    int i;
  };
  std::vector<SidePoint> side_scratch;
  std::vector<int> face_scratch[2];
  std::vector<double> prefix_scratch;

  // The PCA plane of pts, oriented toward the vehicle.
  Face FitFace(const std::vector<int>& pts) {
    Face f;
    const Pca pca = ComputePca(pts);
    f.n = pca.axes.col(0);
    if (f.n.dot(pca.mean) > 0.0) f.n = -f.n;
    f.mean = pca.mean;
    f.c = f.n.dot(pca.mean);
    f.rms = std::sqrt(pca.values[0]);
    return f;
  }

  // A face's curvature across the edge direction e (its points' w = c0 + c1 u + c2 u^2 in its
  // plane's frame, u across the edge, w along the normal: curvature 2 c2, a trunk's 1/R) and the
  // width of its points along u.
  void FaceShape(const std::vector<int>& pts, const Eigen::Vector3d& e, Face* f) const {
    const Eigen::Vector3d l = e.cross(f->n).normalized();
    Eigen::Matrix3d AtA = Eigen::Matrix3d::Zero();
    Eigen::Vector3d Atb = Eigen::Vector3d::Zero();
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (int i : pts) {
      const Eigen::Vector3d x = Point(i) - f->mean;
      const double u = x.dot(l), w = x.dot(f->n);
      lo = std::min(lo, u);
      hi = std::max(hi, u);
      const Eigen::Vector3d row(1.0, u, u * u);
      AtA.selfadjointView<Eigen::Lower>().rankUpdate(row);
      Atb += row * w;
    }
    AtA = AtA.selfadjointView<Eigen::Lower>();
    AtA.diagonal().array() += 1e-9;
    f->curvature = 2.0 * AtA.ldlt().solve(Atb)[2];
    f->width = hi - lo;
  }

  // A box's edge (step 4): the points pts around a curved contact split into two flat faces
  // meeting at a convex edge along (about) the axis a. q is the core's mean, n0 the tangent
  // plane's normal from it (perpendicular to a). On success, sets the plane to the tangent plane
  // at the closest point to the vehicle of the wedge the two faces' planes bound, and returns true.
  bool EdgeFit(const std::vector<int>& pts, const Eigen::Vector3d& a, const Eigen::Vector3d& q,
               const Eigen::Vector3d& n0, LocalPlane* plane, bool* on_edge = nullptr) {
    const PlaneExtractionParams& P = params;
    const int N = static_cast<int>(pts.size());
    const int min_side = P.min_fit_points;
    if (N < 2 * min_side) return false;
    // The cross-section perpendicular to the axis: (s, h) of at most ~kSplitPoints of the points
    // (the split only seeds the faces' fits, which take them all), sorted by s.
    constexpr int kSplitPoints = 128;
    const Eigen::Vector3d es = a.cross(n0).normalized();
    std::vector<SidePoint>& sp = side_scratch;
    sp.clear();
    const int stride = (N + kSplitPoints - 1) / kSplitPoints;
    for (int k = 0; k < N; k += stride) {
      const Eigen::Vector3d x = Point(pts[k]) - q;
      sp.push_back({x.dot(es), x.dot(n0), pts[k]});
    }
    std::sort(sp.begin(), sp.end(), [](const SidePoint& l, const SidePoint& r) { return l.s < r.s; });
    const int M = static_cast<int>(sp.size());
    if (M < 2 * min_side) return false;
    // Prefix sums of s, h, s^2, s h, h^2, so that each split of the sorted points into two runs
    // costs O(1): the split whose two total-least-squares lines leave the least residual.
    std::vector<double>& ps = prefix_scratch;
    ps.assign(5 * (M + 1), 0.0);
    for (int k = 0; k < M; ++k) {
      const double s = sp[k].s, h = sp[k].h;
      const double* prev = &ps[5 * k];
      double* cur = &ps[5 * (k + 1)];
      cur[0] = prev[0] + s;
      cur[1] = prev[1] + h;
      cur[2] = prev[2] + s * s;
      cur[3] = prev[3] + s * h;
      cur[4] = prev[4] + h * h;
    }
    // The covariance (sxx, sxy, syy) of the run [lo, hi).
    const auto covariance = [&](int lo, int hi, double* cov) {
      const double m = hi - lo;
      const double* A = &ps[5 * lo];
      const double* B = &ps[5 * hi];
      const double ms = (B[0] - A[0]) / m, mh = (B[1] - A[1]) / m;
      cov[0] = (B[2] - A[2]) / m - ms * ms;
      cov[1] = (B[3] - A[3]) / m - ms * mh;
      cov[2] = (B[4] - A[4]) / m - mh * mh;
    };
    const auto residual = [&](int lo, int hi) {
      double cov[3];
      covariance(lo, hi, cov);
      const double half = 0.5 * (cov[0] - cov[2]);
      return (hi - lo) * (0.5 * (cov[0] + cov[2]) - std::sqrt(half * half + cov[1] * cov[1]));
    };
    // The extent of the run [lo, hi) along its line.
    const auto width = [&](int lo, int hi) {
      double cov[3];
      covariance(lo, hi, cov);
      const double theta = 0.5 * std::atan2(2.0 * cov[1], cov[0] - cov[2]);
      const double cs = std::cos(theta), sn = std::sin(theta);
      double wlo = std::numeric_limits<double>::infinity(), whi = -wlo;
      for (int k = lo; k < hi; ++k) {
        const double t = cs * sp[k].s + sn * sp[k].h;
        wlo = std::min(wlo, t);
        whi = std::max(whi, t);
      }
      return whi - wlo;
    };
    // Every step-th split, then each one around the best (the reassignment below refines it).
    int split = -1;
    double least = std::numeric_limits<double>::infinity();
    const auto scan = [&](int from, int to, int step) {
      for (int k = std::max(from, min_side); k <= std::min(to, M - min_side); k += step) {
        const double r = residual(0, k) + residual(k, M);
        if (r < least) {
          least = r;
          split = k;
        }
      }
    };
    const int step = std::max(1, M / 48);
    scan(min_side, M - min_side, step);
    if (split < 0) return false;
    if (step > 1) scan(split - step + 1, split + step - 1, 1);
    // A trunk's halves are narrower than faces of edge_min_face_width: most trunks stop here,
    // before any 3-D fit (the reassignment below moves a few points, hence the slack).
    {
      const double wa = width(0, split), wb = width(split, M);
      if (!(std::max(wa, wb) >= 0.8 * P.edge_min_face_width &&
            std::min(wa, wb) >= 0.8 * P.edge_min_narrow_face_width)) {
        return false;
      }
    }
    // The two faces in 3-D: PCA of each run, then each point to the nearer plane (the split by s
    // mixes the faces near the edge when one is seen at grazing incidence), twice.
    std::vector<int>& A = face_scratch[0];
    std::vector<int>& B = face_scratch[1];
    A.clear();
    B.clear();
    for (int k = 0; k < M; ++k) (k < split ? A : B).push_back(sp[k].i);
    Face fa, fb;
    for (int iter = 0;; ++iter) {
      if (static_cast<int>(A.size()) < min_side || static_cast<int>(B.size()) < min_side) return false;
      fa = FitFace(A);
      fb = FitFace(B);
      if (iter == 2) break;
      A.clear();
      B.clear();
      for (int i : pts) {
        const Eigen::Vector3d x = Point(i);
        (std::abs(fa.n.dot(x) - fa.c) <= std::abs(fb.n.dot(x) - fb.c) ? A : B).push_back(i);
      }
    }
    if (!(fa.rms <= P.planar_rms_max && fb.rms <= P.planar_rms_max)) return false;
    const double angle = AngleBetween(fa.n, fb.n);
    if (!(angle >= P.edge_min_angle_deg * kDegToRad && angle <= M_PI - P.edge_min_angle_deg * kDegToRad)) {
      return false;
    }
    // Convex: each face lies behind the other's plane.
    if (!(fb.n.dot(fa.mean) < fb.c && fa.n.dot(fb.mean) < fa.c)) return false;
    const Eigen::Vector3d e = fa.n.cross(fb.n).normalized();
    FaceShape(A, e, &fa);
    FaceShape(B, e, &fb);
    if (!(std::max(fa.width, fb.width) >= P.edge_min_face_width &&
          std::min(fa.width, fb.width) >= P.edge_min_narrow_face_width)) {
      return false;
    }
    if (!(std::max(std::abs(fa.curvature), std::abs(fb.curvature)) <= P.edge_max_curvature)) return false;
    // The closest point to the vehicle (the origin) of the wedge <x, n_a> <= c_a, <x, n_b> <= c_b:
    // the foot on a face when it lies behind the other face's plane, else the edge line's point.
    if (!(fa.c < 0.0 || fb.c < 0.0)) return false;  // the vehicle inside the wedge
    Eigen::Vector3d x;
    bool edge_line = false;
    if (fa.c < 0.0 && fb.n.dot(fa.c * fa.n) <= fb.c) {
      x = fa.c * fa.n;
    } else if (fb.c < 0.0 && fa.n.dot(fb.c * fb.n) <= fa.c) {
      x = fb.c * fb.n;
    } else {
      const double g = fa.n.dot(fb.n), det = 1.0 - g * g;
      x = ((fa.c - g * fb.c) * fa.n + (fb.c - g * fa.c) * fb.n) / det;
      edge_line = true;
    }
    const double d = x.norm();
    if (!(d > 1e-6)) return false;
    // The faces' planes meet where the faces are: a wedge point far from every point of them
    // (two faces of different features, or a face fitted across a crease, whose planes meet in
    // the air) is no edge of this surface.
    if (!NearAnyPoint(pts, x, FitRadius(d))) return false;
    plane->kind = SurfaceKind::kCurved;
    plane->n = -x / d;
    plane->c_rel = -d;
    plane->contact = x;
    plane->support = pts;
    plane->support_points = static_cast<int>(pts.size());
    // (In front of both faces' planes: a shallow crease's edge region.)
    if (on_edge != nullptr) *on_edge = edge_line && fa.c < 0.0 && fb.c < 0.0 && fa.n.dot(fb.n) >= 0.0;
    return true;
  }

  // True when a point of pts lies within `reach` of x (relative to the vehicle).
  bool NearAnyPoint(const std::vector<int>& pts, const Eigen::Vector3d& x, double reach) const {
    const Eigen::Vector3f xf = x.cast<float>();
    const float r2 = static_cast<float>(reach * reach);
    for (int i : pts) {
      if (((*cloud)[i].getVector3fMap() - xf).squaredNorm() <= r2) return true;
    }
    return false;
  }

  // The tangent plane at the closest point of a curved or non-smooth surface, from the core.
  LocalPlane Tangent(const std::vector<int>& ball, double r0, const Pca* pca, LocalPlane* plane) {
    const PlaneExtractionParams& P = params;
    std::vector<int>& core = cap;
    core.clear();
    int nearest = -1;
    for (int i : ball) {
      if (range[i] <= r0 + P.core_depth) {
        core.push_back(i);
        if (nearest < 0 || range[i] < range[nearest]) nearest = i;
      }
    }
    plane->spread_axis = pca != nullptr ? Eigen::Vector3d(pca->axes.col(2)) : Eigen::Vector3d::Zero();
    const bool with_axis = pca != nullptr && static_cast<int>(ball.size()) >= P.min_axis_points;
    bool axis_rejected = false;
    bool wide_turn = false;  // removing the axis turns n by >= 45 deg (see below)
    Eigen::Vector3d a = Eigen::Vector3d::Zero();
    const std::vector<int>* edge_points = &ball;  // the larger ball when there is one
    if (with_axis) {
      // The axis from a ball axis_refine_scale (2) x as large (on the same obstacle): the
      // generator's direction from a 1 m ball errs by 2-4 deg, which tilts the normal by as much.
      a = Axis(ball, *pca);
      if (axis_seed >= 0 && P.axis_refine_scale > 1.0) {
        std::vector<int>& big = axis_scratch;
        Neighbourhood(axis_seed, P.axis_refine_scale * axis_radius, &big);
        if (big.size() > ball.size()) {
          edge_points = &big;
          const Pca pb = ComputePca(big);
          const Eigen::Vector3d ab = Axis(big, pb);
          // Only a refinement: a box's edge seen with both faces in the larger ball may give
          // another direction of least curvature.
          if (ab.squaredNorm() > 0.5 && a.squaredNorm() > 0.5 &&
              std::abs(ab.dot(a)) >= std::cos(P.axis_refine_angle_deg * kDegToRad)) {
            a = ab;
          }
        }
      }
    }
    axis_seed = -1;
    // The core near the nearest point m: across the axis within core_radius of m (the axis'
    // core), or within core_radius of m (the local core). At a rim or an edge the surface seen
    // almost head-on has a nearly flat range, so the whole core spreads along it to one side of
    // the edge (0.2-0.5 m at 2 m) and its mean, hence the normal, leans toward that face (9-18 deg
    // at a window's jamb); on a trunk the core is symmetric about m across the axis and the axis'
    // core keeps it.
    std::vector<int>& local = local_core;
    local.clear();
    if (P.core_radius > 0.0 && nearest >= 0) {
      const Eigen::Vector3d m = Point(nearest);
      const double r2 = P.core_radius * P.core_radius;
      const bool across = a.squaredNorm() > 0.5;
      std::size_t kept = 0;
      for (int i : core) {
        Eigen::Vector3d x = Point(i) - m;
        if (x.squaredNorm() <= r2) local.push_back(i);
        if (across) x -= x.dot(a) * a;
        if (x.squaredNorm() <= r2) core[kept++] = i;
      }
      core.resize(kept);
    } else {
      local = core;
    }
    const auto mean_of = [&](const std::vector<int>& pts) {
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      for (int i : pts) sum += Point(i);
      return Eigen::Vector3d(sum / static_cast<double>(pts.size()));
    };
    const Eigen::Vector3d q = mean_of(core);
    Eigen::Vector3d n = -q.normalized();
    if (with_axis) {
      // Along a trunk's generator or a box's edge the normal at the closest point is
      // perpendicular to it: remove the core direction's component along the axis (the core's
      // vertical extent follows the tilted rings, the axis does not).
      if (a.squaredNorm() > 0.5) plane->spread_axis = a;
      // The removal turns n by asin|<n, a>|: on a trunk or an edge seen from beside its core is
      // symmetric along the axis about the vehicle's foot and that is a few degrees. More is no
      // axis of this surface (a window's corner: two rims and the pane in one ball, where the
      // quadric's flattest direction lay along the wall and removing it turned the normal by
      // 9-18 deg): then no axis, and the tangent plane at the local core (below).
      // (A trunk's axis is also the ball's direction of largest spread, within
      // axis_spread_angle_deg; such an axis is kept, whatever the turn.)
      const bool along_spread = std::abs(a.dot(pca->axes.col(2))) >= std::cos(P.axis_spread_angle_deg * kDegToRad);
      // (An axis within 45 deg of the line of sight, turning n by more than 45 deg, is a ground
      // ring seen edge-on, whose removal gives the ground's normal: kept.)
      const double turn = std::abs(n.dot(a));
      // (Nor on a patch of fewer than 4 min_planar_points points: the ground's near patch, whose
      // level-ring axis removal brings the normal to the vertical.)
      const bool large_ball = static_cast<int>(ball.size()) >= 4 * P.min_planar_points;
      if (!along_spread && turn > std::sin(P.axis_max_turn_deg * kDegToRad) && turn < M_SQRT1_2 && large_ball) {
        a = Eigen::Vector3d::Zero();
        axis_rejected = true;
      }
      // A ground ring's removal leaves the contact on the ring (<= 0.07 m from a point in the
      // terrain flights, <= 0.14 m in the house's); a sphere's (the room's lamp seen from beside and below: equal
      // curvatures, so the quadric's flattest direction is arbitrary) turned n by 46 deg and
      // left the contact 0.6-0.9 m off the lamp, in the air: 11 false planes up to 1.1 m too
      // near. Such a turn is kept only with its contact within the fit radius of a point.
      wide_turn = turn >= M_SQRT1_2;
      const Eigen::Vector3d np = n - n.dot(a) * a;
      if (np.norm() > 0.5) n = np.normalized();
      // A box's edge: the tangent plane from its two faces' planes instead (see EdgeFit).
      if (P.edge_fit && a.squaredNorm() > 0.5 && EdgeFit(*edge_points, a, q, n, plane)) return *plane;
    }
    const auto core_depth = [&](const Eigen::Vector3d& normal, const std::vector<int>& pts) {
      double depth = 0.0;
      for (int i : pts) depth -= normal.dot(Point(i));
      return depth / static_cast<double>(pts.size()) - P.core_bias;
    };
    double d = core_depth(n, core);
    // With the axis' component removed the contact moves along the axis to the vehicle's foot
    // on it (a trunk's generator at the vehicle's height): only where the surface reaches. Past
    // a surface's end (an eave's edge or a wall's top seen from above, a ground ring whose
    // "axis" is its tangent) the foot lies in the air, metres from every point, with a normal
    // up to 140 deg off: then the tangent plane at the core itself.
    // The contact must also lie on the data (within contact_reach of a point): at a window's
    // corner (two rims and the jamb in one ball) or an eave's corner the quadric's direction of
    // least curvature is no axis of the surface, and removing it tilted the normal by 14-20 deg
    // with a contact 0.15-0.35 m off every point. Then, too, the tangent plane at the local core.
    const double reach = std::min((wide_turn ? 1.0 : 2.0) * FitRadius(d), P.contact_reach);
    if (axis_rejected || !NearAnyPoint(ball, -d * n, reach)) {
      const Eigen::Vector3d ql = mean_of(local);
      n = -ql.normalized();
      d = core_depth(n, local);
    }
    plane->kind = SurfaceKind::kCurved;
    plane->n = n;
    plane->c_rel = -d;
    plane->contact = -n * d;
    plane->support = ball;
    plane->support_points = static_cast<int>(ball.size());
    return *plane;
  }

  // The convex hull (Andrew's monotone chain) of a planar plane's support projected into its
  // plane: the support's shape in the plane's own frame (step 8), whatever its orientation.
  void ComputeHull(LocalPlane* plane) {
    if (plane->hull_ready) return;
    plane->hull_ready = true;
    Eigen::Vector3d u, v;
    PlaneBasis(plane->n, &u, &v);
    std::vector<std::pair<Eigen::Vector2d, int>>& pts = hull_points;
    pts.clear();
    for (int i : plane->support) {
      const Eigen::Vector3d x = Point(i);
      pts.push_back({Eigen::Vector2d(x.dot(u), x.dot(v)), i});
    }
    // Akl-Toussaint: the points strictly inside the octagon of the extreme points along u, v and
    // the diagonals are no hull vertices; dropping them first leaves a few per cent to sort.
    if (pts.size() > 64) {
      const Eigen::Vector2d dirs[8] = {{1, 0}, {1, 1}, {0, 1}, {-1, 1}, {-1, 0}, {-1, -1}, {0, -1}, {1, -1}};
      Eigen::Vector2d ext[8];
      double best[8];
      for (int k = 0; k < 8; ++k) best[k] = -std::numeric_limits<double>::infinity();
      for (const auto& q : pts) {
        for (int k = 0; k < 8; ++k) {
          const double h = dirs[k].dot(q.first);
          if (h > best[k]) {
            best[k] = h;
            ext[k] = q.first;
          }
        }
      }
      const auto strictly_inside = [&](const Eigen::Vector2d& x) {
        for (int k = 0; k < 8; ++k) {
          const Eigen::Vector2d& a = ext[k];
          const Eigen::Vector2d& b = ext[(k + 1) % 8];
          if (a == b) continue;
          if (Cross2(a, b, x) <= 0.0) return false;
        }
        return true;
      };
      pts.erase(std::remove_if(pts.begin(), pts.end(), [&](const auto& q) { return strictly_inside(q.first); }),
                pts.end());
    }
    std::sort(pts.begin(), pts.end(), [](const auto& a, const auto& b) {
      return a.first.x() != b.first.x() ? a.first.x() < b.first.x() : a.first.y() < b.first.y();
    });
    pts.erase(std::unique(pts.begin(), pts.end(), [](const auto& a, const auto& b) { return a.first == b.first; }),
              pts.end());
    plane->hull.clear();
    const int m = static_cast<int>(pts.size());
    if (m < 3) {
      for (const auto& q : pts) plane->hull.push_back(q.second);
      return;
    }
    std::vector<int> chain(2 * m);
    int k = 0;
    for (int i = 0; i < m; ++i) {  // lower hull
      while (k >= 2 && Cross2(pts[chain[k - 2]].first, pts[chain[k - 1]].first, pts[i].first) <= 0.0) --k;
      chain[k++] = i;
    }
    for (int i = m - 2, lower = k + 1; i >= 0; --i) {  // upper hull
      while (k >= lower && Cross2(pts[chain[k - 2]].first, pts[chain[k - 1]].first, pts[i].first) <= 0.0) --k;
      chain[k++] = i;
    }
    for (int j = 0; j + 1 < k; ++j) plane->hull.push_back(pts[chain[j]].second);
  }

  // The plane's hull vertices in its basis (u, v).
  void ProjectHull(const LocalPlane& plane, const Eigen::Vector3d& u, const Eigen::Vector3d& v,
                   std::vector<Eigen::Vector2d>* out) const {
    out->clear();
    for (int i : plane.hull) {
      const Eigen::Vector3d x = Point(i);
      out->emplace_back(x.dot(u), x.dot(v));
    }
  }

  // The gap between two planar supports, measured in a's plane.
  double SupportGap(const LocalPlane& a, const LocalPlane& b) {
    Eigen::Vector3d u, v;
    PlaneBasis(a.n, &u, &v);
    ProjectHull(a, u, v, &hull_a);
    ProjectHull(b, u, v, &hull_b);
    if (hull_a.empty() || hull_b.empty()) return std::numeric_limits<double>::infinity();
    return PolygonGap(hull_a, hull_b);
  }

  // Step 8: whether the sensor looked at the plane's foot f (relative to the vehicle) and saw
  // nothing there. Over the points within foot_view_cone_deg of the direction of f: one on the
  // plane (within explain_offset) or in front of it (an occluder) says no; one behind it says
  // the rays went through the plane there, yes. With no point in the cone: yes when f's elevation
  // lies within the band of elevations the points span (the sensor looked and got no return:
  // sky), no otherwise (the sensor never looked: the ground under a low vehicle, whose lidar sees
  // +-15 deg).
  bool FootSeenEmpty(const LocalPlane& plane, const Eigen::Vector3d& f) const {
    const double r_f = f.norm();
    if (!(r_f > 1e-9)) return false;
    const Eigen::Vector3d fhat = f / r_f;
    const double se = -fhat.z();
    const double cone = params.foot_view_cone_deg * kDegToRad, cos_cone = std::cos(cone);
    // No point can lie in a cone wholly outside the band: the sensor never looked there.
    const double el = std::asin(std::clamp(se, -1.0, 1.0));
    if (std::sin(std::min(M_PI_2, el + cone)) < sin_elevation_lo ||
        std::sin(std::max(-M_PI_2, el - cone)) > sin_elevation_hi) {
      return false;
    }
    bool behind = false;
    const int n = static_cast<int>(cloud->size());
    const float fx = static_cast<float>(fhat.x()), fy = static_cast<float>(fhat.y()),
                fz = static_cast<float>(fhat.z()), cf = static_cast<float>(cos_cone);
    for (int i = 0; i < n; ++i) {
      const pcl::PointXYZ& c = (*cloud)[i];
      if (c.x * fx + c.y * fy + c.z * fz < cf * range[i]) continue;  // outside the cone
      const Eigen::Vector3d x = Point(i);
      const double off = plane.n.dot(x) - plane.c_rel;  // > 0 toward the vehicle
      if (off >= -params.explain_offset) return false;
      behind = true;
    }
    if (behind) return true;
    return se >= sin_elevation_lo && se <= sin_elevation_hi;
  }

  // Step 8, a foot the sensor never looked at: the support's quadric height over its plane,
  // h(s, t) = a + b s + c t + (K11 s^2 + 2 K12 s t + K22 t^2) / 2, is extended to its point
  // closest to the vehicle (a hillside or a dome seen only at the lidar's lowest beams curves
  // away from the fitted plane, which extended would come nearer than the surface), and the plane
  // becomes the quadric's tangent plane there. On a flat patch the quadric is the plane. Skipped
  // when the support is narrower than edge_min_face_width in either direction (its curvature
  // across is not known) or the closest point does not converge within that reach.
  void ExtrapolateCurved(double d_seen, LocalPlane* plane) {
    const std::vector<int>& pts = plane->support;
    if (static_cast<int>(pts.size()) < 4 * params.min_planar_points) return;
    Eigen::Vector3d u, v;
    PlaneBasis(plane->n, &u, &v);
    const Eigen::Vector3d n = plane->n, o = plane->c_rel * n;  // o: the foot, on the plane
    // The support's spread in the plane, to refuse a strip.
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (int i : pts) mean += Eigen::Vector2d((Point(i) - o).dot(u), (Point(i) - o).dot(v));
    mean /= static_cast<double>(pts.size());
    Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
    double reach = 0.0;
    for (int i : pts) {
      const Eigen::Vector3d x = Point(i) - o;
      const Eigen::Vector2d w(x.dot(u) - mean.x(), x.dot(v) - mean.y());
      cov += w * w.transpose();
      reach = std::max(reach, w.norm());
    }
    cov /= static_cast<double>(pts.size());
    const double narrow = 2.0 * std::sqrt(std::max(0.0, Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(cov).eigenvalues()[0]));
    if (!(narrow >= params.edge_min_face_width)) return;
    Eigen::Matrix<double, 6, 6> AtA = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> Atb = Eigen::Matrix<double, 6, 1>::Zero();
    for (int i : pts) {
      const Eigen::Vector3d x = Point(i) - o;
      const Eigen::Vector2d w(x.dot(u) - mean.x(), x.dot(v) - mean.y());
      Eigen::Matrix<double, 6, 1> row;
      row << 1.0, w.x(), w.y(), 0.5 * w.x() * w.x(), w.x() * w.y(), 0.5 * w.y() * w.y();
      AtA.selfadjointView<Eigen::Lower>().rankUpdate(row);
      Atb += row * x.dot(n);
    }
    AtA = AtA.selfadjointView<Eigen::Lower>();
    AtA.diagonal().array() += 1e-9;
    const Eigen::Matrix<double, 6, 1> k = AtA.ldlt().solve(Atb);
    // The quadric must fit (a patch that bends into another surface, a wall into the ground at
    // its foot, is no smooth hill).
    double sq = 0.0;
    for (int i : pts) {
      const Eigen::Vector3d x = Point(i) - o;
      const double a = x.dot(u) - mean.x(), b = x.dot(v) - mean.y();
      const double r = x.dot(n) - (k[0] + k[1] * a + k[2] * b + 0.5 * k[3] * a * a + k[4] * a * b + 0.5 * k[5] * b * b);
      sq += r * r;
    }
    if (!(std::sqrt(sq / static_cast<double>(pts.size())) <= params.planar_rms_max)) return;
    const auto surface = [&](const Eigen::Vector2d& w, Eigen::Vector3d* x, Eigen::Vector3d* normal) {
      const double h = k[0] + k[1] * w.x() + k[2] * w.y() + 0.5 * k[3] * w.x() * w.x() + k[4] * w.x() * w.y() +
                       0.5 * k[5] * w.y() * w.y();
      const double hs = k[1] + k[3] * w.x() + k[4] * w.y(), ht = k[2] + k[4] * w.x() + k[5] * w.y();
      *x = o + (mean.x() + w.x()) * u + (mean.y() + w.y()) * v + h * n;
      *normal = (n - hs * u - ht * v).normalized();
    };
    // The closest point to the vehicle (the origin): project it onto the tangent plane at the
    // current point, repeatedly, starting at the foot.
    Eigen::Vector2d w = -mean;
    Eigen::Vector3d x, normal;
    bool converged = false;
    for (int it = 0; it < 20 && !converged; ++it) {
      surface(w, &x, &normal);
      const Eigen::Vector3d foot = normal.dot(x) * normal;  // the origin's foot on the tangent plane
      const Eigen::Vector2d next((foot - o).dot(u) - mean.x(), (foot - o).dot(v) - mean.y());
      converged = (next - w).norm() < 1e-4;
      w = next;
      if (!(w.norm() <= reach)) return;
    }
    if (!converged) return;
    surface(w, &x, &normal);
    if (normal.dot(x) > 0.0) normal = -normal;  // toward the vehicle
    const double d = -normal.dot(x);
    // A gentle hill or dome only (the tangent plane turns by at most merge_angle_deg x 4 = 32 deg
    // from the fitted plane).
    if (!(d > 0.0) || AngleBetween(normal, n) > 4.0 * params.merge_angle_deg * kDegToRad) return;
    // Never farther than the support's nearest seen part: the surface reaches at least there.
    if (!(d <= d_seen)) return;
    plane->n = normal;
    plane->c_rel = -d;
    plane->contact = x;
  }

  // The support box of a plane: its fitted points' extent along n and along the principal axes
  // of their spread in the plane (never the world's axes).
  void SupportBoxOf(const LocalPlane& plane, const Eigen::Vector3d& p_I, SupportBox* box) const {
    const Eigen::Vector3d n = plane.n;
    Eigen::Vector3d u, v;
    PlaneBasis(n, &u, &v);
    const std::vector<int>& pts = plane.support;
    if (pts.empty()) {
      box->centre_I = plane.contact + p_I;
      box->axes_I << n, u, v;
      box->half.setZero();
      return;
    }
    const Eigen::Vector3d along = plane.spread_axis - plane.spread_axis.dot(n) * n;
    Eigen::Matrix3d axes;
    if (along.norm() > 0.5) {  // the fit's own long axis: one pass
      const Eigen::Vector3d a1 = along.normalized();
      axes << n, a1, n.cross(a1);
      Extents(pts, axes, p_I, box);
      return;
    }
    // The in-plane spread about the contact (one pass; the contact is near the points, so the
    // sums do not cancel).
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    Eigen::Matrix2d sum2 = Eigen::Matrix2d::Zero();
    for (int i : pts) {
      const Eigen::Vector3d x = Point(i) - plane.contact;
      const Eigen::Vector2d w(x.dot(u), x.dot(v));
      sum += w;
      sum2 += w * w.transpose();
    }
    const double m = static_cast<double>(pts.size());
    const Eigen::Matrix2d cov = sum2 / m - (sum / m) * (sum / m).transpose();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
    const Eigen::Vector2d e = eig.eigenvectors().col(1);
    const Eigen::Vector3d a1 = (e.x() * u + e.y() * v).normalized(), a2 = n.cross(a1);
    axes << n, a1, a2;
    Extents(pts, axes, p_I, box);
  }

  // The box with the given axes (columns) around the points.
  void Extents(const std::vector<int>& pts, const Eigen::Matrix3d& axes, const Eigen::Vector3d& p_I,
               SupportBox* box) const {
    // In float, as the cropped points are stored (relative to the vehicle: within tens of metres).
    const Eigen::Matrix3f At = axes.transpose().cast<float>();
    Eigen::Vector3f lo = Eigen::Vector3f::Constant(std::numeric_limits<float>::infinity()), hi = -lo;
    for (int i : pts) {
      const Eigen::Vector3f y = At * (*cloud)[i].getVector3fMap();
      lo = lo.cwiseMin(y);
      hi = hi.cwiseMax(y);
    }
    box->axes_I = axes;
    box->centre_I = axes * (0.5 * (lo + hi)).cast<double>() + p_I;
    box->half = (0.5 * (hi - lo)).cast<double>();
  }

  // True when a new plane repeats an accepted plane of its obstacle: normals within
  // merge_angle_deg and each contact within explain_offset of the other plane, near each other
  // (noise makes several local minima around one closest point).
  bool Duplicate(const LocalPlane& plane, const std::vector<LocalPlane>& accepted) const {
    const double max_angle = params.merge_angle_deg * kDegToRad;
    for (const LocalPlane& pl : accepted) {
      if (pl.obstacle != plane.obstacle) continue;
      if (AngleBetween(pl.n, plane.n) > max_angle) continue;
      if (std::abs(pl.n.dot(plane.contact) - pl.c_rel) > params.explain_offset) continue;
      if (std::abs(plane.n.dot(pl.contact) - plane.c_rel) > params.explain_offset) continue;
      if ((pl.contact - plane.contact).norm() <= params.explain_radius ||
          (pl.kind == SurfaceKind::kPlanar && plane.kind == SurfaceKind::kPlanar)) {
        return true;
      }
    }
    return false;
  }

  // True when point i is explained by an accepted plane of its obstacle.
  bool Explained(int i, const std::vector<LocalPlane>& accepted) const {
    const Eigen::Vector3d q = Point(i);
    for (const LocalPlane& pl : accepted) {
      const double offset = std::abs(pl.n.dot(q) - pl.c_rel);
      // A planar patch explains points of any obstacle: slivers of one wall seen at grazing
      // incidence are separate components.
      if (pl.kind == SurfaceKind::kPlanar) {
        // A planar patch's normal error tilts it by up to explain_angle far from its contact.
        const double lateral = (q - pl.contact - pl.n.dot(q - pl.contact) * pl.n).norm();
        if (offset <= params.explain_offset + lateral * std::tan(params.explain_angle_deg * kDegToRad)) return true;
        continue;
      }
      if (pl.obstacle != label[i] || offset > params.explain_offset) continue;
      // Within explain_radius along its axis (a trunk's generator, an edge) but within its fit
      // ball across it: the tangent plane at an eave's edge, tilted down toward the vehicle,
      // passes within explain_offset of the wall under it too.
      const Eigen::Vector3d dq = q - pl.contact;
      if (dq.norm() > params.explain_radius) continue;
      const Eigen::Vector3d a = pl.spread_axis - pl.spread_axis.dot(pl.n) * pl.n;
      if (a.squaredNorm() < 0.25) return true;
      const Eigen::Vector3d an = a.normalized();
      if ((dq - dq.dot(an) * an).norm() <= FitRadius(range[i])) return true;
    }
    return false;
  }

  template <typename Vec>
  PlaneExtractionResult Run(const std::vector<Vec>& points_I, const Eigen::Vector3d& p_I,
                            double crop_radius);

  // Drops the curved planes whose contact lies on a (merged) planar plane: the rim of a window
  // or the end of a wall is nearer than the wall's own first candidate when the vehicle faces
  // the opening, and its sliver of rings reads curved, tilted toward the vehicle by 10-15 deg.
  void DropCurvedOnPlanar(std::vector<LocalPlane>* planes) const {
    const double tan_a = std::tan(params.explain_angle_deg * kDegToRad);
    const double max_angle = params.curved_on_planar_angle_deg * kDegToRad;
    for (LocalPlane& C : *planes) {
      if (!C.alive || C.kind != SurfaceKind::kCurved) continue;
      for (const LocalPlane& pl : *planes) {
        if (!pl.alive || pl.kind != SurfaceKind::kPlanar) continue;
        if (AngleBetween(pl.n, C.n) > max_angle) continue;
        const Eigen::Vector3d q = C.contact;
        const double offset = std::abs(pl.n.dot(q) - pl.c_rel);
        const double lateral = (q - pl.contact - pl.n.dot(q - pl.contact) * pl.n).norm();
        if (offset <= params.explain_offset + lateral * tan_a) {
          C.alive = false;
          break;
        }
      }
    }
  }

  // Merges coplanar planar patches (union-find over pairs) and refits each merged set.
  void Merge(std::vector<LocalPlane>* planes) {
    const int n = static_cast<int>(planes->size());
    const double max_angle = params.merge_angle_deg * kDegToRad;
    uf.Reset(n);
    for (int a = 0; a < n; ++a) {
      LocalPlane& A = (*planes)[a];
      if (A.kind != SurfaceKind::kPlanar) continue;
      for (int b = a + 1; b < n; ++b) {
        LocalPlane& B = (*planes)[b];
        if (B.kind != SurfaceKind::kPlanar) continue;
        if (AngleBetween(A.n, B.n) > max_angle) continue;
        if (std::abs(A.c_rel - B.c_rel) > params.merge_offset) continue;
        ComputeHull(&A);
        ComputeHull(&B);
        if (SupportGap(A, B) > params.merge_max_gap) continue;
        uf.Unite(a, b);
      }
    }
    for (int a = 0; a < n; ++a) {
      const int root = uf.Find(a);
      if (root == a) continue;
      LocalPlane& R = (*planes)[root];
      LocalPlane& A = (*planes)[a];
      R.support.insert(R.support.end(), A.support.begin(), A.support.end());
      R.patches += A.patches;
      A.alive = false;
    }
    for (LocalPlane& R : *planes) {
      if (!R.alive || R.patches == 1) continue;
      std::sort(R.support.begin(), R.support.end());
      R.support.erase(std::unique(R.support.begin(), R.support.end()), R.support.end());
      const Pca pca = ComputePca(R.support);
      Eigen::Vector3d nn = pca.axes.col(0);
      if (nn.dot(pca.mean) > 0.0) nn = -nn;
      R.n = nn;
      R.spread_axis = pca.axes.col(2);
      R.c_rel = nn.dot(pca.mean);
      R.contact = nn * R.c_rel;
      R.rms = std::sqrt(pca.values[0]);
      R.support_points = static_cast<int>(R.support.size());
      R.hull_ready = false;
    }
  }
};

template <typename Vec>
PlaneExtractionResult PlaneExtractor::Impl::Run(const std::vector<Vec>& points_I,
                                                const Eigen::Vector3d& p_I, double crop_radius) {
  Impl& impl = *this;
  const PlaneExtractionParams& P = impl.params;
  PlaneExtractionResult result;
  PlaneExtractionStats& stats = result.stats;
  stats.input_points = points_I.size();
  if (!p_I.allFinite()) {
    throw std::invalid_argument("PlaneExtractor::Extract: vehicle position is not finite");
  }
  auto t0 = Clock::now();
  impl.Crop(points_I, p_I, crop_radius);
  stats.cropped_points = impl.cloud->size();
  stats.crop_ms = Ms(t0);

  t0 = Clock::now();
  if (P.clustering == ClusteringMethod::kPclEuclidean) {
    impl.ClusterPclEuclidean();
  } else {
    impl.ClusterVoxelGrid();
  }
  stats.obstacles = impl.obstacle_count.size();
  stats.cluster_ms = Ms(t0);

  t0 = Clock::now();
  const std::vector<int> candidates = impl.Candidates();
  stats.candidates = candidates.size();
  std::vector<LocalPlane> planes;
  for (int q0 : candidates) {
    if (impl.Explained(q0, planes)) continue;
    ++stats.fits;
    LocalPlane plane = impl.Fit(q0);
    if (!impl.Duplicate(plane, planes)) planes.push_back(std::move(plane));
  }
  stats.fit_ms = Ms(t0);

  t0 = Clock::now();
  impl.Merge(&planes);
  impl.DropCurvedOnPlanar(&planes);
  const double d_report = P.d_star + P.range_margin;
  for (LocalPlane& pl : planes) {
    if (!pl.alive || !pl.n.allFinite()) continue;
    // 8. A planar patch whose foot (the vehicle's projection onto its plane) lies outside its
    // support's convex hull in the plane (plus foot_tolerance), where the sensor looked and saw
    // nothing (a wall seen past its end, round a corner), gives the tangent plane at the hull's
    // closest point q instead: the hull holds the patch, so the patch lies behind that plane
    // (projection onto a convex set), and q lies on the fitted plane, so the new plane is never
    // nearer than it. Where the sensor did not look (the ground under a low vehicle), the fitted
    // plane is kept: the surface is taken to go on.
    // (Skipped for a plane beyond d_report, which the tangent plane only moves farther.)
    if (pl.kind == SurfaceKind::kPlanar && pl.Distance() <= d_report) impl.ComputeHull(&pl);
    if (pl.kind == SurfaceKind::kPlanar && pl.Distance() <= d_report && !pl.hull.empty()) {
      Eigen::Vector3d u, v;
      PlaneBasis(pl.n, &u, &v);
      impl.ProjectHull(pl, u, v, &impl.hull_a);
      const Eigen::Vector3d foot = -pl.Distance() * pl.n;  // relative to the vehicle at 0
      bool inside = false;
      const Eigen::Vector2d f2(foot.dot(u), foot.dot(v));
      const Eigen::Vector2d q2 = ClosestOnPolygon(impl.hull_a, f2, &inside);
      const Eigen::Vector3d q = foot + (q2 - f2).x() * u + (q2 - f2).y() * v;
      if ((q2 - f2).norm() > P.foot_tolerance && q.norm() > 1e-6) {
        // Up is -z (NED): the plane faces up within the tilt when -n_z >= cos(tilt).
        const bool may_extend = P.unseen_extension_max_tilt_deg > 0.0 &&
                                -pl.n.z() >= std::cos(P.unseen_extension_max_tilt_deg * kDegToRad);
        if (may_extend && !impl.FootSeenEmpty(pl, foot)) {
          impl.ExtrapolateCurved(q.norm(), &pl);
        } else {
          pl.n = -q.normalized();
          pl.c_rel = pl.n.dot(q);
          pl.contact = q;
        }
      }
    }
    if (!(pl.Distance() <= d_report)) continue;
    ExtractedPlane out;
    out.plane.id = 0;
    out.plane.n_I = pl.n;
    out.plane.c = pl.c_rel + pl.n.dot(p_I);
    out.kind = pl.kind;
    out.contact_I = pl.contact + p_I;
    out.distance = pl.Distance();
    impl.SupportBoxOf(pl, p_I, &out.support);
    out.support_points = pl.support_points;
    out.rms = pl.rms;
    out.obstacle = pl.obstacle;
    out.patches = pl.patches;
    result.planes.push_back(out);
  }
  std::sort(result.planes.begin(), result.planes.end(),
            [](const ExtractedPlane& a, const ExtractedPlane& b) { return a.distance < b.distance; });
  stats.planes = result.planes.size();
  stats.merge_ms = Ms(t0);
  return result;
}

PlaneExtractor::PlaneExtractor(const PlaneExtractionParams& params) : params_(params) {
  params_.Validate();
  impl_ = std::make_unique<Impl>(params_);
}
PlaneExtractor::~PlaneExtractor() = default;
PlaneExtractor::PlaneExtractor(PlaneExtractor&&) noexcept = default;
PlaneExtractor& PlaneExtractor::operator=(PlaneExtractor&&) noexcept = default;

double PlaneExtractor::CropRadius() const {
  return params_.d_star + params_.range_margin + params_.fit_radius_max;
}

PlaneExtractionResult PlaneExtractor::Extract(const std::vector<Eigen::Vector3d>& points_I,
                                              const Eigen::Vector3d& p_I) {
  return impl_->Run(points_I, p_I, CropRadius());
}

PlaneExtractionResult PlaneExtractor::Extract(const std::vector<Eigen::Vector3f>& points_I,
                                              const Eigen::Vector3d& p_I) {
  return impl_->Run(points_I, p_I, CropRadius());
}

}  // namespace hoverguard
