#include "control/px4_obstacle_map.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include "control/parameter_checks.h"

namespace hoverguard {

namespace {
constexpr double kDegPerRad = 180.0 / M_PI;

double Wrap360(double deg) {
  double w = std::fmod(deg, 360.0);
  if (w < 0.0) w += 360.0;
  return w;
}

int BinAtAngle(double deg) {  // ObstacleMath::get_bin_at_angle: round(wrap_360(angle) / 5)
  return Px4WrapBin(static_cast<int>(std::lround(Wrap360(deg) / kPx4BinSizeDeg)));
}
}  // namespace

int Px4WrapBin(int bin) { return ((bin % kPx4BinCount) + kPx4BinCount) % kPx4BinCount; }

double Px4Yaw(const Eigen::Quaterniond& q_IB) {
  const Eigen::Matrix3d R = q_IB.toRotationMatrix();
  return std::atan2(R(1, 0), R(0, 0));
}

Eigen::Vector2d Px4BinDirection(int bin, double yaw) {
  return Px4BinDirection(bin, std::cos(yaw), std::sin(yaw));
}

Eigen::Vector2d Px4BinDirection(int bin, double cos_yaw, double sin_yaw) {
  static const std::array<Eigen::Vector2d, kPx4BinCount> body = [] {
    std::array<Eigen::Vector2d, kPx4BinCount> u;
    for (int i = 0; i < kPx4BinCount; ++i) {
      const double a = i * kPx4BinSizeDeg / kDegPerRad;
      u[i] = Eigen::Vector2d(std::cos(a), std::sin(a));
    }
    return u;
  }();
  const Eigen::Vector2d& u = body[Px4WrapBin(bin)];
  return {cos_yaw * u.x() - sin_yaw * u.y(), sin_yaw * u.x() + cos_yaw * u.y()};
}

int Px4BinAtDirection(const Eigen::Vector2d& direction, double yaw) {
  return BinAtAngle((std::atan2(direction.y(), direction.x()) - yaw) * kDegPerRad);
}

int Px4SetpointIndex(const Eigen::Vector2d& direction, double yaw) {
  const double deg = Wrap360((std::atan2(direction.y(), direction.x()) - yaw) * kDegPerRad);
  return Px4WrapBin(static_cast<int>(std::floor(deg / kPx4BinSizeDeg)));
}

void AddPx4Returns(const RangeReturns& returns, double time, double yaw, double band_half_height,
                   Px4ObstacleMap* map) {
  if (!(returns.min_range >= 0.0) || !(returns.max_range > returns.min_range) ||
      !std::isfinite(returns.max_range)) {
    throw std::invalid_argument("returns: min_range = " + FormatValue(returns.min_range) +
                                ", max_range = " + FormatValue(returns.max_range) +
                                ": need 0 <= min_range < max_range < inf");
  }
  std::array<double, kPx4BinCount> nearest;
  nearest.fill(returns.max_range);  // a bin without a return in the band is free to max range
  const float band = static_cast<float>(band_half_height);
  for (const Eigen::Vector3f& p : returns.points_L) {
    if (!(std::abs(p.z()) <= band)) continue;  // outside the band (or NaN)
    const double x = p.x(), y = p.y();
    const double horizontal = std::sqrt(x * x + y * y);
    if (!(horizontal > 0.0) || !std::isfinite(horizontal)) continue;  // no azimuth, or not finite
    const int bin = BinAtAngle((std::atan2(y, x) - yaw) * kDegPerRad);
    nearest[bin] = std::min(nearest[bin], horizontal);
  }
  for (int i = 0; i < kPx4BinCount; ++i) {
    map->distance[i] = nearest[i];
    map->timestamp[i] = time;
    map->max_range[i] = returns.max_range;
    map->fov[i] = true;
  }
  map->newest = std::max(map->newest, time);
  map->min_distance = std::min(map->min_distance, returns.min_range);
}

Px4MapView ViewPx4Map(const Px4ObstacleMap& map, double t) {
  Px4MapView view;
  const bool fresh = t - map.newest < kPx4RangeStreamTimeout;
  for (int i = 0; i < kPx4BinCount; ++i) {
    const bool stale = t - map.timestamp[i] > kPx4RangeStreamTimeout;
    const double d = stale ? Px4ObstacleMap::kEmpty : map.distance[i];
    view.distance[i] = d;
    if (d == Px4ObstacleMap::kEmpty) continue;
    if (fresh) view.data_present = true;
    if (d < view.closest_distance) {
      view.closest_distance = d;
      view.closest_bin = i;
    }
  }
  return view;
}

int Px4GuidedIndex(const Px4MapView& view, int index, double cp_dist, double cp_guide_ang_deg) {
  const int guidance_bins = static_cast<int>(std::floor(cp_guide_ang_deg / kPx4BinSizeDeg));
  double best_cost = 99.99;  // PX4's 9999 cm
  int best = index;
  for (int i = index - guidance_bins; i <= index + guidance_bins; ++i) {
    const int bin = Px4WrapBin(i);
    if (view.distance[bin] == Px4ObstacleMap::kEmpty) continue;
    double mean = 0.0;
    for (int j = i - 1; j <= i + 1; ++j) {
      const double d = view.distance[Px4WrapBin(j)];
      mean += d == Px4ObstacleMap::kEmpty ? cp_dist : d;
    }
    mean /= 3.0;
    const double cost = 0.5 * cp_dist * std::abs(i - index) - mean - view.distance[bin];
    if (cost < best_cost) {
      best_cost = cost;
      best = bin;
    }
  }
  return best;
}

}  // namespace hoverguard
