#include "sensing/local_map.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>
#include <unordered_set>

#include <octomap/OcTree.h>

#include "control/parameter_checks.h"

namespace hoverguard {

void LocalMapParams::Validate(const std::string& path) const {
  RequirePositive(path + ".resolution", resolution);
  RequirePositive(path + ".max_range", max_range);
  RequirePositive(path + ".window_radius", window_radius);
  if (window_radius < max_range) {
    throw std::invalid_argument(path + ".window_radius = " + FormatValue(window_radius) +
                                ": must be >= " + path + ".max_range = " + FormatValue(max_range));
  }
  RequireNonNegative(path + ".carve_margin", carve_margin);
  RequireInRange(path + ".azimuth_bin_deg", azimuth_bin_deg, 1e-3, 90.0);
  RequireInRange(path + ".elevation_bin_deg", elevation_bin_deg, 1e-3, 90.0);
}

namespace {

// atan2 within 1e-5 rad (Abramowitz and Stegun 4.4.49 on [0, 1], extended by octant symmetry):
// 0.0006 deg, far below the range image's bins, and ~5x cheaper than std::atan2, which was a
// quarter of the map's time. Recording and lookup use the same function, so bins stay consistent.
double FastAtan2(double y, double x) {
  const double ax = std::abs(x), ay = std::abs(y);
  const double hi = std::max(ax, ay), lo = std::min(ax, ay);
  if (hi == 0.0) return 0.0;
  const double a = lo / hi, s = a * a;
  double r = a * (0.9998660 + s * (-0.3302995 + s * (0.1801410 + s * (-0.0851330 + s * 0.0208351))));
  if (ay > ax) r = 0.5 * M_PI - r;
  if (x < 0.0) r = M_PI - r;
  return y < 0.0 ? -r : r;
}

}  // namespace

struct LocalMap::Impl {
  explicit Impl(const LocalMapParams& p)
      : tree(p.resolution),
        azimuth_bins(static_cast<int>(std::ceil(360.0 / p.azimuth_bin_deg))),
        elevation_bins(static_cast<int>(std::ceil(180.0 / p.elevation_bin_deg))),
        azimuth_step(2.0 * M_PI / azimuth_bins),
        elevation_step(M_PI / elevation_bins),
        range_image(static_cast<std::size_t>(azimuth_bins) * elevation_bins, kEmpty) {}

  static constexpr float kEmpty = -1.0f;

  // Bin of a sensor-frame direction (x forward, y right, z down; elevation positive up).
  int Bin(double x, double y, double z) const {
    const double azimuth = FastAtan2(y, x);
    const double elevation = FastAtan2(-z, std::sqrt(x * x + y * y));
    int a = static_cast<int>((azimuth + M_PI) / azimuth_step);
    int e = static_cast<int>((elevation + 0.5 * M_PI) / elevation_step);
    a = std::clamp(a, 0, azimuth_bins - 1);
    e = std::clamp(e, 0, elevation_bins - 1);
    return e * azimuth_bins + a;
  }
  void Record(const Eigen::Vector3d& p_S, double range) {
    float& bin = range_image[Bin(p_S.x(), p_S.y(), p_S.z())];
    const float r = static_cast<float>(range);
    if (bin == kEmpty || r < bin) bin = r;
  }
  // True when the rays around bin `index` all ended beyond `range_needed`.
  bool SeenThrough(int index, double range_needed) const {
    const int e0 = index / azimuth_bins, a0 = index % azimuth_bins;
    if (range_image[index] == kEmpty) return false;
    for (int de = -1; de <= 1; ++de) {
      const int e = e0 + de;
      if (e < 0 || e >= elevation_bins) continue;
      for (int da = -1; da <= 1; ++da) {
        const int a = (a0 + da + azimuth_bins) % azimuth_bins;
        const float r = range_image[e * azimuth_bins + a];
        if (r != kEmpty && r <= range_needed) return false;
      }
    }
    return true;
  }

  mutable octomap::OcTree tree;
  const int azimuth_bins, elevation_bins;
  const double azimuth_step, elevation_step;
  std::vector<float> range_image;
  std::unordered_set<octomap::OcTreeKey, octomap::OcTreeKey::KeyHash> hit_keys;
  std::vector<octomap::OcTreeKey> scratch_keys;
  Eigen::Vector3d last_window_center = Eigen::Vector3d::Constant(NAN);
};

LocalMap::LocalMap(const LocalMapParams& params) : params_(params) {
  params_.Validate();
  impl_ = std::make_unique<Impl>(params_);
}
LocalMap::~LocalMap() = default;
LocalMap::LocalMap(LocalMap&&) noexcept = default;
LocalMap& LocalMap::operator=(LocalMap&&) noexcept = default;

LocalMapStats LocalMap::InsertScan(const Eigen::Isometry3d& T_IS,
                                   const std::vector<Eigen::Vector3f>& points_I,
                                   const std::vector<Eigen::Vector3f>& miss_directions_S,
                                   double miss_range) {
  Impl& m = *impl_;
  octomap::OcTree& tree = m.tree;
  LocalMapStats stats;
  const Eigen::Vector3d origin = T_IS.translation();
  const Eigen::Matrix3d R_SI = T_IS.linear().transpose();
  const double max_range = params_.max_range;

  // 1. Range image of this scan.
  std::fill(m.range_image.begin(), m.range_image.end(), Impl::kEmpty);
  for (const Eigen::Vector3f& p : points_I) {
    const Eigen::Vector3d p_S = R_SI * (p.cast<double>() - origin);
    const double range = p_S.norm();
    if (range > 0.0) m.Record(p_S, range);
  }
  for (const Eigen::Vector3f& direction : miss_directions_S) {
    m.Record(direction.cast<double>(), miss_range);
  }

  // 2. Carve voxels that rays passed through.
  m.scratch_keys.clear();
  const octomap::point3d lo(origin.x() - max_range, origin.y() - max_range, origin.z() - max_range);
  const octomap::point3d hi(origin.x() + max_range, origin.y() + max_range, origin.z() + max_range);
  for (auto it = tree.begin_leafs_bbx(lo, hi), end = tree.end_leafs_bbx(); it != end; ++it) {
    const octomap::point3d c = it.getCoordinate();
    const Eigen::Vector3d c_S = R_SI * (Eigen::Vector3d(c.x(), c.y(), c.z()) - origin);
    const double range = c_S.norm();
    if (range > max_range || range <= params_.resolution) continue;
    if (m.SeenThrough(m.Bin(c_S.x(), c_S.y(), c_S.z()), range + params_.carve_margin)) {
      m.scratch_keys.push_back(it.getKey());
    }
  }
  for (const octomap::OcTreeKey& key : m.scratch_keys) {
    const octomap::OcTreeNode* node = tree.updateNode(key, false, true);
    ++stats.carved;
    if (node != nullptr && !tree.isNodeOccupied(node)) ++stats.deleted;  // freed; dropped at the next rebuild
  }

  // 3. Hits, one update per distinct voxel.
  m.hit_keys.clear();
  const double max_range2 = max_range * max_range;
  octomap::OcTreeKey key;
  for (const Eigen::Vector3f& p : points_I) {
    if ((p.cast<double>() - origin).squaredNorm() > max_range2) continue;
    if (tree.coordToKeyChecked(octomap::point3d(p.x(), p.y(), p.z()), key)) m.hit_keys.insert(key);
  }
  for (const octomap::OcTreeKey& hit : m.hit_keys) tree.updateNode(hit, true, true);
  stats.inserted = m.hit_keys.size();

  // 4. The window: whenever the vehicle has moved a quarter of the slack, rebuild the tree from
  // its occupied leaves within window_radius. (Rebuilding, not OctoMap's deleteNode: in 1.9.7
  // deleting leaves of a lazily updated tree trips the assertion `children == NULL`.)
  const double slack = params_.window_radius - max_range + params_.resolution;
  if (!(std::isfinite(m.last_window_center.x())) ||
      (origin - m.last_window_center).norm() > 0.25 * slack) {
    octomap::OcTree kept(params_.resolution);
    const double radius2 = params_.window_radius * params_.window_radius;
    std::size_t dropped = 0;
    for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
      const octomap::point3d c = it.getCoordinate();
      const bool inside = (Eigen::Vector3d(c.x(), c.y(), c.z()) - origin).squaredNorm() <= radius2;
      if (inside && tree.isNodeOccupied(*it)) {
        kept.setNodeValue(it.getKey(), it->getLogOdds(), true);
      } else {
        ++dropped;
      }
    }
    tree.swapContent(kept);
    stats.deleted += dropped;
    m.last_window_center = origin;
  }
  const LocalMapStats totals = Stats();
  stats.occupied_voxels = totals.occupied_voxels;
  stats.memory_bytes = totals.memory_bytes;
  return stats;
}

std::vector<Eigen::Vector3d> LocalMap::OccupiedVoxels(const Eigen::Vector3d& center,
                                                      double radius) const {
  std::vector<Eigen::Vector3d> voxels;
  const octomap::OcTree& tree = impl_->tree;
  const octomap::point3d lo(center.x() - radius, center.y() - radius, center.z() - radius);
  const octomap::point3d hi(center.x() + radius, center.y() + radius, center.z() + radius);
  for (auto it = tree.begin_leafs_bbx(lo, hi), end = tree.end_leafs_bbx(); it != end; ++it) {
    const octomap::point3d c = it.getCoordinate();
    const Eigen::Vector3d p(c.x(), c.y(), c.z());
    if ((p - center).norm() <= radius && tree.isNodeOccupied(*it)) voxels.push_back(p);
  }
  return voxels;
}

bool LocalMap::IsOccupied(const Eigen::Vector3d& p) const {
  const octomap::OcTreeNode* node = impl_->tree.search(p.x(), p.y(), p.z());
  return node != nullptr && impl_->tree.isNodeOccupied(node);
}

LocalMapStats LocalMap::Stats() const {
  LocalMapStats stats;
  stats.occupied_voxels = impl_->tree.getNumLeafNodes();
  stats.memory_bytes = impl_->tree.memoryUsage();
  return stats;
}

void LocalMap::WriteBinary(const std::string& path) const {
  {
    std::ofstream probe(path, std::ios::binary);
    if (!probe) throw std::runtime_error(path + ": cannot open for writing");
  }
  impl_->tree.updateInnerOccupancy();
  if (!impl_->tree.writeBinaryConst(path)) throw std::runtime_error(path + ": write failed");
}

}  // namespace hoverguard
