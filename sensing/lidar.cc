#include "sensing/lidar.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <boost/random/normal_distribution.hpp>

#include "control/parameter_checks.h"

namespace hoverguard {

void LidarNoise::Validate(const std::string& path) const {
  RequireNonNegative(path + ".range_sigma", range_sigma);
  RequireInRange(path + ".dropout_probability", dropout_probability, 0.0, 1.0);
  RequireInRange(path + ".spurious_probability", spurious_probability, 0.0, 1.0);
  RequirePositive(path + ".spurious_max_range", spurious_max_range);
}

void LidarConfig::Validate(const std::string& path) const {
  pattern.Validate(path + ".pattern");
  RequirePositive(path + ".rate_hz", rate_hz);
  RequireNonNegative(path + ".min_range", min_range);
  RequirePositive(path + ".max_range", max_range);
  RequireLess(path + ".min_range", min_range, path + ".max_range", max_range);
  mount.Validate(path + ".mount");
  noise.Validate(path + ".noise");
  if (noise.spurious_probability > 0.0) {
    RequireLess(path + ".min_range", min_range, path + ".noise.spurious_max_range",
                noise.spurious_max_range);
  }
  if (batching != RayBatching::kSingle && batching != RayBatching::kPacket8 &&
      batching != RayBatching::kPacket16) {
    throw std::invalid_argument(path + ".batching = " + std::to_string(static_cast<int>(batching)) +
                                ": must be single, packet8 or packet16");
  }
}

LidarConfig Spinning16Lidar() {
  LidarConfig config;
  config.pattern = Spinning16Pattern();
  config.rate_hz = 10.0;
  config.min_range = 0.5;
  config.max_range = 100.0;
  return config;
}

LidarConfig Spinning64Lidar(int columns) {
  LidarConfig config;
  config.pattern = Spinning64Pattern(columns);
  config.rate_hz = 10.0;
  config.min_range = 0.3;
  config.max_range = 120.0;
  return config;
}

const char* ReturnStatusName(ReturnStatus status) {
  switch (status) {
    case ReturnStatus::kHit: return "hit";
    case ReturnStatus::kMiss: return "miss";
    case ReturnStatus::kTooClose: return "too_close";
    case ReturnStatus::kDropout: return "dropout";
    case ReturnStatus::kSpurious: return "spurious";
  }
  return "unknown";
}

void LidarScan::Resize(int beams_in, int columns_in) {
  beams = beams_in;
  columns = columns_in;
  const std::size_t n = static_cast<std::size_t>(beams) * static_cast<std::size_t>(columns);
  status.resize(n);
  range.resize(n);
  true_range.resize(n);
  object_id.resize(n);
  points_S.resize(n);
  points_L.resize(n);
}

void LidarScan::CopyReturnPoints(bool sensor_frame, std::vector<Eigen::Vector3f>* out) const {
  const std::vector<Eigen::Vector3f>& points = sensor_frame ? points_S : points_L;
  out->clear();
  out->reserve(return_count);
  for (std::size_t i = 0; i < status.size(); ++i) {
    if (HasReturn(status[i])) out->push_back(points[i]);
  }
}

Lidar::Lidar(const LidarConfig& config) : config_(config) {
  config_.Validate("lidar");
  directions_S_ = config_.pattern.Directions();
  for (const Eigen::Vector3f& d : directions_S_) {
    const double elevation = std::asin(std::clamp(-static_cast<double>(d.z()), -1.0, 1.0));
    min_elevation_rad_ = std::min(min_elevation_rad_, elevation);
    max_elevation_rad_ = std::max(max_elevation_rad_, elevation);
  }
}

double Lidar::ColumnTimeOffset(int column) const {
  return column / (config_.rate_hz * config_.pattern.column_count());
}

void Lidar::Scan(const EmbreeScene& scene, const Eigen::Vector3d& p_IB,
                 const Eigen::Quaterniond& q_IB, double time, std::mt19937_64& rng,
                 LidarScan* scan) const {
  const int beams = config_.pattern.beams();
  const int columns = config_.pattern.column_count();
  scan->Resize(beams, columns);
  scan->time = time;
  scan->T_IB = Eigen::Isometry3d::Identity();
  scan->T_IB.linear() = q_IB.normalized().toRotationMatrix();
  scan->T_IB.translation() = p_IB;
  scan->T_IS = config_.mount.SensorPose(p_IB, q_IB);

  // The scene moves the origin into its own float frame once per fan (embree_scene.h); the points
  // are computed relative to the sensor (frame L), so nothing here is a world-frame float.
  RayFan fan;
  fan.origin_I = scan->T_IS.translation();
  fan.R_IS = scan->T_IS.linear().cast<float>();
  fan.t_far = static_cast<float>(config_.max_range);

  const LidarNoise& noise = config_.noise;
  const float min_range = static_cast<float>(config_.min_range);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const Eigen::Vector3f no_point = Eigen::Vector3f::Constant(nan);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  // Boost's ziggurat: one 64-bit draw per sample almost always, 12.8 ns a sample here against
  // 26 ns for std::normal_distribution's Marsaglia polar method (two draws, a log and a sqrt per
  // pair); equally exact. Header-only and deterministic: the same seed gives the same scan.
  boost::random::normal_distribution<double> gaussian(0.0, noise.range_sigma > 0.0 ? noise.range_sigma : 1.0);
  std::size_t returns = 0;
  const std::size_t n = directions_S_.size();
  // Cast and post-process chunk by chunk, so a chunk's ranges and ids are still in L1 when read.
  constexpr std::size_t kChunk = 512;
  for (std::size_t first = 0; first < n; first += kChunk) {
    const std::size_t end = std::min(n, first + kChunk);
    fan.directions_S = directions_S_.data() + first;
    fan.count = end - first;
    scene.CastFan(fan, config_.batching, scan->true_range.data() + first,
                  scan->object_id.data() + first);
    for (std::size_t i = first; i < end; ++i) {
      const float t = scan->true_range[i];
      const bool struck = std::isfinite(t);
      ReturnStatus status;
      float r = nan;
      if (struck && t < min_range) {
        status = ReturnStatus::kTooClose;
      } else if (noise.spurious_probability > 0.0 && uniform(rng) < noise.spurious_probability) {
        status = ReturnStatus::kSpurious;
        const double hi = std::min(noise.spurious_max_range, struck ? double(t) : config_.max_range);
        r = static_cast<float>(config_.min_range + (hi - config_.min_range) * uniform(rng));
      } else if (!struck) {
        status = ReturnStatus::kMiss;
      } else if (noise.dropout_probability > 0.0 && uniform(rng) < noise.dropout_probability) {
        status = ReturnStatus::kDropout;
      } else {
        status = ReturnStatus::kHit;
        r = noise.range_sigma > 0.0 ? static_cast<float>(t + gaussian(rng)) : t;
      }
      scan->status[i] = status;
      scan->range[i] = r;
      if (HasReturn(status)) {
        ++returns;
        const Eigen::Vector3f& d_S = directions_S_[i];
        scan->points_S[i] = r * d_S;
        scan->points_L[i] = r * (fan.R_IS * d_S);
      } else {
        scan->points_S[i] = no_point;
        scan->points_L[i] = no_point;
      }
    }
  }
  scan->return_count = returns;
}

LidarScan Lidar::Scan(const EmbreeScene& scene, const Eigen::Vector3d& p_IB,
                      const Eigen::Quaterniond& q_IB, double time, std::mt19937_64& rng) const {
  LidarScan scan;
  Scan(scene, p_IB, q_IB, time, rng, &scan);
  return scan;
}

}  // namespace hoverguard
