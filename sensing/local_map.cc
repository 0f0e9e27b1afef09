#include "sensing/local_map.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>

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
  // M-frame coordinates stay within 2 window_radius of the map origin (local_map.h).
  if (window_radius / resolution > 16383.5) {
    throw std::invalid_argument(path + ".window_radius = " + FormatValue(window_radius) + " is " +
                                std::to_string(std::llround(window_radius / resolution)) + " voxels of " +
                                path + ".resolution = " + FormatValue(resolution) +
                                ": must be <= 16383 (the octree's key range, 32767 voxels)");
  }
}

namespace {

using Index3 = Eigen::Matrix<long long, 3, 1>;
constexpr long long kKeyMax = 65535;  // OctoMap's keys (16 levels): voxel [0, res) is key 32768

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

// OcTreeBaseImpl::memoryUsage() given the leaf count, which it would recount by walking the tree.
std::size_t MemoryBytes(const octomap::OcTree& tree, std::size_t leaves) {
  using Base = octomap::OcTreeBaseImpl<octomap::OcTreeNode, octomap::AbstractOccupancyOcTree>;
  const std::size_t nodes = tree.size();
  return sizeof(Base) + tree.memoryUsageNode() * nodes + (nodes - leaves) * sizeof(octomap::OcTreeNode* [8]);
}

// Distinct voxel keys in the order first inserted: open addressing over a power-of-two table,
// emptied by resetting only the slots used (std::unordered_set allocated a node per key).
class KeySet {
 public:
  void Clear() {
    for (const std::size_t slot : used_) table_[slot] = kFree;
    used_.clear();
    keys_.clear();
  }
  void Insert(const octomap::OcTreeKey& key) {
    if (2 * (keys_.size() + 1) > table_.size()) Grow();
    const std::uint64_t packed = Pack(key);
    std::size_t slot = Slot(packed);
    while (table_[slot] != kFree) {
      if (table_[slot] == packed) return;
      slot = (slot + 1) & (table_.size() - 1);
    }
    table_[slot] = packed;
    used_.push_back(slot);
    keys_.push_back(key);
  }
  const std::vector<octomap::OcTreeKey>& keys() const { return keys_; }

 private:
  static constexpr std::uint64_t kFree = ~std::uint64_t{0};  // no key packs to this (48 bits)
  static std::uint64_t Pack(const octomap::OcTreeKey& k) {
    return std::uint64_t{k.k[0]} | std::uint64_t{k.k[1]} << 16 | std::uint64_t{k.k[2]} << 32;
  }
  std::size_t Slot(std::uint64_t packed) const {  // Fibonacci hashing: the product's top bits
    return static_cast<std::size_t>((packed * 0x9E3779B97F4A7C15ull) >> shift_);
  }
  void Grow() {
    const std::size_t size = std::max<std::size_t>(4096, 2 * table_.size());
    table_.assign(size, kFree);
    shift_ = 64;
    for (std::size_t s = size; s > 1; s >>= 1) --shift_;
    used_.clear();
    for (const octomap::OcTreeKey& key : keys_) {
      const std::uint64_t packed = Pack(key);
      std::size_t slot = Slot(packed);
      while (table_[slot] != kFree) slot = (slot + 1) & (size - 1);
      table_[slot] = packed;
      used_.push_back(slot);
    }
  }
  std::vector<std::uint64_t> table_;
  std::vector<std::size_t> used_;
  std::vector<octomap::OcTreeKey> keys_;
  int shift_ = 64;
};

}  // namespace

struct LocalMap::Impl {
  explicit Impl(const LocalMapParams& p)
      : params(p),
        tree(p.resolution),
        azimuth_bins(static_cast<int>(std::ceil(360.0 / p.azimuth_bin_deg))),
        elevation_bins(static_cast<int>(std::ceil(180.0 / p.elevation_bin_deg))),
        azimuth_step(2.0 * M_PI / azimuth_bins),
        elevation_step(M_PI / elevation_bins),
        range_image(static_cast<std::size_t>(azimuth_bins) * elevation_bins, kEmpty) {}

  static constexpr float kEmpty = -1.0f;

  // Bin of a sensor-frame direction (x forward, y right, z down; elevation positive up):
  // row * azimuth_bins + column.
  int Row(double x, double y, double z) const {
    const double elevation = FastAtan2(-z, std::sqrt(x * x + y * y));
    return std::clamp(static_cast<int>((elevation + 0.5 * M_PI) / elevation_step), 0, elevation_bins - 1);
  }
  int Column(double x, double y) const {
    const double azimuth = FastAtan2(y, x);
    return std::clamp(static_cast<int>((azimuth + M_PI) / azimuth_step), 0, azimuth_bins - 1);
  }
  int Bin(double x, double y, double z) const { return Row(x, y, z) * azimuth_bins + Column(x, y); }
  // Empties the range image: only the bins between the last scan's first and last hold anything.
  void ClearRangeImage() {
    if (written_lo <= written_hi) {
      std::fill(range_image.begin() + written_lo, range_image.begin() + written_hi + 1, kEmpty);
    }
    written_lo = static_cast<int>(range_image.size());
    written_hi = -1;
  }
  void Record(int index, double range) {
    float& bin = range_image[static_cast<std::size_t>(index)];
    const float r = static_cast<float>(range);
    if (bin == kEmpty || r < bin) bin = r;
    written_lo = std::min(written_lo, index);
    written_hi = std::max(written_hi, index);
  }
  void Record(const Eigen::Vector3d& p_S, double range) { Record(Bin(p_S.x(), p_S.y(), p_S.z()), range); }
  // True when row `e0` may hold a bin of this scan.
  bool RowWritten(int e0) const {
    return e0 * azimuth_bins <= written_hi && (e0 + 1) * azimuth_bins > written_lo;
  }
  // True when the rays around bin (row e0, column a0) all ended beyond `range_needed`.
  bool SeenThrough(int e0, int a0, double range_needed) const {
    if (range_image[e0 * azimuth_bins + a0] == kEmpty) return false;
    const int a_left = a0 == 0 ? azimuth_bins - 1 : a0 - 1;
    const int a_right = a0 == azimuth_bins - 1 ? 0 : a0 + 1;
    for (int e = std::max(e0 - 1, 0); e <= std::min(e0 + 1, elevation_bins - 1); ++e) {
      const float* row = range_image.data() + static_cast<std::ptrdiff_t>(e) * azimuth_bins;
      for (const int a : {a_left, a0, a_right}) {
        const float r = row[a];
        if (r != kEmpty && r <= range_needed) return false;
      }
    }
    return true;
  }
  // A ray direction's bin, and how far (in radians of direction) it is from the bin's edges.
  struct DirectionBin {
    int index = 0;
    float margin = 0.0f;
  };
  DirectionBin BinWithMargin(const Eigen::Vector3d& d) const {
    const double horizontal = std::sqrt(d.x() * d.x() + d.y() * d.y());
    const double u = (FastAtan2(d.y(), d.x()) + M_PI) / azimuth_step;
    const double v = (FastAtan2(-d.z(), horizontal) + 0.5 * M_PI) / elevation_step;
    const auto to_edge = [](double w) { return std::min(w - std::floor(w), std::ceil(w) - w); };
    // An azimuth error of e moves the direction by e cos(elevation).
    const double margin = std::min(to_edge(u) * azimuth_step * horizontal / d.norm(), to_edge(v) * elevation_step);
    return {Bin(d.x(), d.y(), d.z()), static_cast<float>(margin)};
  }
  // The bins of `directions_S`, computed when they differ from the last call's.
  const std::vector<DirectionBin>& DirectionBins(const std::vector<Eigen::Vector3f>& directions_S) {
    const bool same = directions_S.size() == cached_directions.size() &&
                      std::memcmp(directions_S.data(), cached_directions.data(),
                                  directions_S.size() * sizeof(Eigen::Vector3f)) == 0;
    if (!same) {
      cached_directions = directions_S;
      cached_bins.resize(directions_S.size());
      for (std::size_t i = 0; i < directions_S.size(); ++i) {
        cached_bins[i] = BinWithMargin(directions_S[i].cast<double>());
      }
    }
    return cached_bins;
  }
  // A node update that counts the leaves it creates (the tree is never pruned: every update is
  // lazy, so a new node means a new leaf at full depth).
  const octomap::OcTreeNode* Update(const octomap::OcTreeKey& key, bool occupied) {
    const std::size_t before = tree.size();
    const octomap::OcTreeNode* node = tree.updateNode(key, occupied, true);
    if (tree.size() != before) ++leaves;
    return node;
  }
  // Steps 2-4 of the header, after the range image is built. for_each_return(f) calls f(p_L)
  // for every return of the scan in order (relative to the sensor position, world axes).
  template <typename ForEachReturn>
  LocalMapStats CarveInsertAndWindow(const Eigen::Isometry3d& T_IS, ForEachReturn for_each_return);

  // The map frame M: its origin in the world, and a leaf's centre in M, from its key in double.
  Eigen::Vector3d OriginI() const { return origin_index.cast<double>() * params.resolution; }
  Eigen::Vector3d KeyCentre(const octomap::OcTreeKey& key, unsigned depth) const {
    return Eigen::Vector3d(tree.keyToCoord(key.k[0], depth), tree.keyToCoord(key.k[1], depth),
                           tree.keyToCoord(key.k[2], depth));
  }
  // Step 4: keeps the occupied leaves within window_radius of the sensor at p_I and re-centres M
  // on the voxel nearest it, shifting the kept keys by whole voxels.
  void RebuildWindow(const Eigen::Vector3d& p_I, LocalMapStats* stats);

  const LocalMapParams params;
  mutable octomap::OcTree tree;
  const int azimuth_bins, elevation_bins;
  const double azimuth_step, elevation_step;
  std::vector<float> range_image;
  int written_lo = 0, written_hi = -1;  // the first and last bin the last scan wrote (none yet)
  KeySet hit_keys;
  std::vector<octomap::OcTreeKey> scratch_keys;
  std::vector<Eigen::Vector3f> cached_directions;
  std::vector<DirectionBin> cached_bins;
  std::size_t leaves = 0;  // leaves in the tree, kept up to date by Update and the rebuild
  Eigen::Vector3d last_window_center = Eigen::Vector3d::Constant(NAN);
  Index3 origin_index = Index3::Zero();  // M's origin: origin_index x resolution in the world
};

void LocalMap::Impl::RebuildWindow(const Eigen::Vector3d& p_I, LocalMapStats* stats) {
  // (Rebuilding, not OctoMap's deleteNode: in 1.9.7 deleting leaves of a lazily updated tree
  // trips the assertion `children == NULL`.)
  const Index3 new_index = (p_I / params.resolution).array().round().cast<long long>();
  const Index3 shift = origin_index - new_index;  // new key = old key + shift
  const Eigen::Vector3d p_M = p_I - OriginI();
  octomap::OcTree kept(params.resolution);
  const double radius2 = params.window_radius * params.window_radius;
  std::size_t dropped = 0, kept_leaves = 0;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    const octomap::OcTreeKey key = it.getKey();
    const bool inside = (KeyCentre(key, it.getDepth()) - p_M).squaredNorm() <= radius2;
    octomap::OcTreeKey moved;
    bool in_keys = true;
    for (int j = 0; j < 3; ++j) {
      const long long k = static_cast<long long>(key.k[j]) + shift[j];
      in_keys = in_keys && k >= 0 && k <= kKeyMax;
      moved.k[j] = static_cast<octomap::key_type>(in_keys ? k : 0);
    }
    if (inside && in_keys && tree.isNodeOccupied(*it)) {
      kept.setNodeValue(moved, it->getLogOdds(), true);
      ++kept_leaves;
    } else {
      ++dropped;
    }
  }
  tree.swapContent(kept);
  leaves = kept_leaves;
  stats->deleted += dropped;
  last_window_center = p_I;
  origin_index = new_index;
}

template <typename ForEachReturn>
LocalMapStats LocalMap::Impl::CarveInsertAndWindow(const Eigen::Isometry3d& T_IS,
                                                   ForEachReturn for_each_return) {
  LocalMapStats stats;
  const Eigen::Vector3d origin_I = T_IS.translation();
  const Eigen::Matrix3d R_SI = T_IS.linear().transpose();
  const double max_range = params.max_range;
  // A sensor far from M's origin (a jump, or the first scan): re-centre before inserting.
  if ((origin_I - OriginI()).lpNorm<Eigen::Infinity>() > params.window_radius) {
    RebuildWindow(origin_I, &stats);
  }
  const Eigen::Vector3d origin = origin_I - OriginI();  // the sensor in M

  // 2. Carve voxels that rays passed through.
  scratch_keys.clear();
  const octomap::point3d lo(origin.x() - max_range, origin.y() - max_range, origin.z() - max_range);
  const octomap::point3d hi(origin.x() + max_range, origin.y() + max_range, origin.z() + max_range);
  for (auto it = tree.begin_leafs_bbx(lo, hi), end = tree.end_leafs_bbx(); it != end; ++it) {
    const Eigen::Vector3d c_S = R_SI * (KeyCentre(it.getKey(), it.getDepth()) - origin);
    const double range = c_S.norm();
    if (range > max_range || range <= params.resolution) continue;
    const int row = Row(c_S.x(), c_S.y(), c_S.z());
    if (!RowWritten(row)) continue;  // outside the scan's field of view: its bin is empty
    if (SeenThrough(row, Column(c_S.x(), c_S.y()), range + params.carve_margin)) {
      scratch_keys.push_back(it.getKey());
    }
  }
  for (const octomap::OcTreeKey& key : scratch_keys) {
    const octomap::OcTreeNode* node = Update(key, false);
    ++stats.carved;
    if (node != nullptr && !tree.isNodeOccupied(node)) ++stats.deleted;  // freed; dropped at the next rebuild
  }

  // 3. Hits, one update per distinct voxel.
  hit_keys.Clear();
  const double max_range2 = max_range * max_range;
  octomap::OcTreeKey key;
  for_each_return([&](const Eigen::Vector3f& p_L) {
    const Eigen::Vector3d q = p_L.cast<double>();
    if (!(q.squaredNorm() <= max_range2)) {  // beyond max_range, or not finite (NaN, inf)
      if (!q.allFinite()) ++stats.rejected_non_finite;
      return;
    }
    const Eigen::Vector3d m = origin + q;  // in M, in double
    if (tree.coordToKeyChecked(m.x(), m.y(), m.z(), key)) {
      hit_keys.Insert(key);
    } else {
      ++stats.rejected_out_of_keys;
    }
  });
  for (const octomap::OcTreeKey& hit : hit_keys.keys()) Update(hit, true);
  stats.inserted = hit_keys.keys().size();

  // 4. The window: whenever the vehicle has moved a quarter of the slack, rebuild the tree from
  // its occupied leaves within window_radius, re-centring M on the sensor.
  const double slack = params.window_radius - max_range + params.resolution;
  if (!(std::isfinite(last_window_center.x())) ||
      (origin_I - last_window_center).norm() > 0.25 * slack) {
    RebuildWindow(origin_I, &stats);
  }
  stats.occupied_voxels = leaves;
  stats.memory_bytes = MemoryBytes(tree, leaves);
  return stats;
}

namespace {
void RequireFinitePose(const Eigen::Isometry3d& T_IS) {
  if (!T_IS.matrix().allFinite()) {
    throw std::invalid_argument("LocalMap::InsertScan: the sensor pose T_IS is not finite");
  }
}
}  // namespace

LocalMap::LocalMap(const LocalMapParams& params) : params_(params) {
  params_.Validate();
  impl_ = std::make_unique<Impl>(params_);
}
LocalMap::~LocalMap() = default;
LocalMap::LocalMap(LocalMap&&) noexcept = default;
LocalMap& LocalMap::operator=(LocalMap&&) noexcept = default;
LocalMap::LocalMap(const LocalMap& other)
    : params_(other.params_), impl_(std::make_unique<Impl>(*other.impl_)) {}

LocalMapStats LocalMap::InsertScan(const Eigen::Isometry3d& T_IS,
                                   const std::vector<Eigen::Vector3f>& points_L,
                                   const std::vector<Eigen::Vector3f>& miss_directions_S,
                                   double miss_range) {
  RequireFinitePose(T_IS);
  Impl& m = *impl_;
  const Eigen::Matrix3d R_SI = T_IS.linear().transpose();

  // 1. Range image of this scan.
  m.ClearRangeImage();
  for (const Eigen::Vector3f& p : points_L) {
    const Eigen::Vector3d p_S = R_SI * p.cast<double>();
    const double range = p_S.norm();
    if (range > 0.0) m.Record(p_S, range);
  }
  for (const Eigen::Vector3f& direction : miss_directions_S) {
    m.Record(direction.cast<double>(), miss_range);
  }
  return m.CarveInsertAndWindow(T_IS, [&](auto&& f) {
    for (const Eigen::Vector3f& p : points_L) f(p);
  });
}

LocalMapStats LocalMap::InsertScan(const LidarScan& scan, const std::vector<Eigen::Vector3f>& directions_S,
                                   double miss_range) {
  if (directions_S.size() != scan.size()) {
    throw std::invalid_argument("LocalMap::InsertScan: " + std::to_string(directions_S.size()) +
                                " directions for a scan of " + std::to_string(scan.size()) + " rays");
  }
  RequireFinitePose(scan.T_IS);
  Impl& m = *impl_;
  const std::vector<Impl::DirectionBin>& bins = m.DirectionBins(directions_S);
  const Eigen::Matrix3d R_SI = scan.T_IS.linear().transpose();

  // 1. Range image of this scan, from the cached bins. The other overload bins a return by its
  // point brought back into the sensor frame, which float rounding of points_L (relative to the
  // sensor) moves off the ray's direction by at most ~1.2e-7 |p|_inf / range + 4e-7 rad. A
  // return closer than 4x that to its bin's edge is binned the other overload's way, so both
  // give the same range image. The range is |p| (there |R_SI p|, equal to 1e-16 relative).
  m.ClearRangeImage();
  const std::size_t n = scan.size();
  for (std::size_t i = 0; i < n; ++i) {
    const ReturnStatus status = scan.status[i];
    if (HasReturn(status)) {
      const Eigen::Vector3f& p = scan.points_L[i];
      const Eigen::Vector3d offset = p.cast<double>();
      const double range = offset.norm();
      if (!(range > 0.0)) continue;
      const double rounding = 1.2e-7 * p.lpNorm<Eigen::Infinity>() / range + 4e-7;
      if (bins[i].margin > 4.0 * rounding) {
        m.Record(bins[i].index, range);
      } else {
        m.Record(Eigen::Vector3d(R_SI * offset), range);
      }
    } else if (status == ReturnStatus::kMiss) {
      m.Record(bins[i].index, miss_range);
    }
  }
  return m.CarveInsertAndWindow(scan.T_IS, [&](auto&& f) {
    for (std::size_t i = 0; i < n; ++i) {
      if (HasReturn(scan.status[i])) f(scan.points_L[i]);
    }
  });
}

std::vector<Eigen::Vector3d> LocalMap::OccupiedVoxels(const Eigen::Vector3d& center_I,
                                                      double radius,
                                                      const Eigen::Vector3d& relative_to_I) const {
  std::vector<Eigen::Vector3d> voxels;
  const Impl& m = *impl_;
  const octomap::OcTree& tree = m.tree;
  const Eigen::Vector3d origin_I = m.OriginI();
  const Eigen::Vector3d center = center_I - origin_I;  // in M
  // The box's keys, clamped to the key range (nothing lies outside it).
  octomap::OcTreeKey lo, hi;
  for (int j = 0; j < 3; ++j) {
    const double a = std::floor((center[j] - radius) / params_.resolution) + 32768.0;
    const double b = std::floor((center[j] + radius) / params_.resolution) + 32768.0;
    if (!(a <= static_cast<double>(kKeyMax) && b >= 0.0)) return voxels;  // also NaN
    lo.k[j] = static_cast<octomap::key_type>(std::max(a, 0.0));
    hi.k[j] = static_cast<octomap::key_type>(std::min(b, static_cast<double>(kKeyMax)));
  }
  const Eigen::Vector3d shift = origin_I - relative_to_I;
  for (auto it = tree.begin_leafs_bbx(lo, hi), end = tree.end_leafs_bbx(); it != end; ++it) {
    const Eigen::Vector3d p = m.KeyCentre(it.getKey(), it.getDepth());
    if ((p - center).norm() <= radius && tree.isNodeOccupied(*it)) voxels.push_back(shift + p);
  }
  return voxels;
}

bool LocalMap::IsOccupied(const Eigen::Vector3d& p_I) const {
  const Eigen::Vector3d p = p_I - impl_->OriginI();
  octomap::OcTreeKey key;
  if (!impl_->tree.coordToKeyChecked(p.x(), p.y(), p.z(), key)) return false;  // nothing there
  const octomap::OcTreeNode* node = impl_->tree.search(key);
  return node != nullptr && impl_->tree.isNodeOccupied(node);
}

Eigen::Vector3d LocalMap::map_origin_I() const { return impl_->OriginI(); }
Eigen::Matrix<long long, 3, 1> LocalMap::map_origin_index() const { return impl_->origin_index; }

LocalMapStats LocalMap::Stats() const {
  LocalMapStats stats;
  stats.occupied_voxels = impl_->tree.getNumLeafNodes();  // a walk of the whole tree
  stats.memory_bytes = impl_->tree.memoryUsage();         // another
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
