#include "src/world/world_limits.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "control/parameter_checks.h"

namespace hoverguard {
namespace {

std::string Point(const Eigen::Vector3d& p) {
  return "(" + FormatValue(p.x()) + ", " + FormatValue(p.y()) + ", " + FormatValue(p.z()) + ")";
}

double LargestSide(const Eigen::AlignedBox3d& box) { return box.isEmpty() ? 0.0 : box.sizes().maxCoeff(); }

}  // namespace

double FloatStep(double x) {
  const double a = std::abs(x);
  if (a < static_cast<double>(std::numeric_limits<float>::min())) {
    return static_cast<double>(std::numeric_limits<float>::denorm_min());
  }
  int exponent = 0;
  std::frexp(a, &exponent);  // a = m 2^exponent, m in [0.5, 1)
  return std::ldexp(1.0, exponent - 1 - 23);
}

LimitCheck CheckVertexLimits(const std::vector<Eigen::Vector3d>& vertices_I) {
  LimitCheck check;
  for (const Eigen::Vector3d& v : vertices_I) {
    if (!v.allFinite()) {
      check.breach = LimitBreach::kNonFinite;
      check.reason = "has a non-finite vertex " + Point(v);
      return check;
    }
    if (v.cwiseAbs().maxCoeff() > kMaxCoordinate) {
      check.breach = LimitBreach::kTooFar;
      check.reason = "has a vertex at " + Point(v) + " m, beyond |coordinate| <= " +
                     FormatValue(kMaxCoordinate) + " m";
      return check;
    }
  }
  return check;
}

LimitCheck CheckExtentLimits(const Eigen::AlignedBox3d& bounds) {
  LimitCheck check;
  const double side = LargestSide(bounds);
  if (side > kMaxWorldExtent) {
    check.breach = LimitBreach::kTooLarge;
    check.reason = "spans " + FormatValue(side) + " m, more than a world's limit of " +
                   FormatValue(kMaxWorldExtent) + " m";
  } else if (side < kMinObjectExtent) {
    check.breach = LimitBreach::kTooSmall;
    check.reason = "spans " + FormatValue(side) + " m, less than the least object size " +
                   FormatValue(kMinObjectExtent) + " m (it would vanish)";
  }
  return check;
}

LimitCheck CheckObjectLimits(const TriangleMesh& mesh) {
  const LimitCheck vertices = CheckVertexLimits(mesh.vertices_I);
  return vertices.ok() ? CheckExtentLimits(mesh.Bounds()) : vertices;
}

LimitCheck CheckWorldLimits(const WorldModel& world) {
  LimitCheck check;
  if (world.objects.empty()) return check;
  const Eigen::AlignedBox3d bounds = world.Bounds();
  const double side = LargestSide(bounds);
  if (side > kMaxWorldExtent) {
    // Blame the object whose removal shrinks the world most along its longest axis: the one
    // lowest or highest on it, whichever stands farther from the next; a tie blames the later.
    int axis = 0;
    bounds.sizes().maxCoeff(&axis);
    int low = -1, high = -1;
    double low_value = 0, high_value = 0;
    double second_low = std::numeric_limits<double>::infinity();
    double second_high = -std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < world.objects.size(); ++k) {
      const Eigen::AlignedBox3d b = world.objects[k].mesh.Bounds();
      if (b.isEmpty()) continue;
      if (low < 0 || b.min()[axis] <= low_value) {
        if (low >= 0) second_low = low_value;
        low = static_cast<int>(k);
        low_value = b.min()[axis];
      } else {
        second_low = std::min(second_low, b.min()[axis]);
      }
      if (high < 0 || b.max()[axis] >= high_value) {
        if (high >= 0) second_high = high_value;
        high = static_cast<int>(k);
        high_value = b.max()[axis];
      } else {
        second_high = std::max(second_high, b.max()[axis]);
      }
    }
    const double gain_low = second_low - low_value;
    const double gain_high = high_value - second_high;
    check.object = gain_low > gain_high || (gain_low == gain_high && low > high) ? low : high;
    const double beyond = check.object == low ? gain_low : gain_high;
    static const char* kAxis[3] = {"x", "y", "z"};
    check.breach = LimitBreach::kTooFar;
    check.reason = "the world spans " + FormatValue(side) + " m, more than the limit of " +
                   FormatValue(kMaxWorldExtent) + " m: object '" + world.objects[check.object].name +
                   "' lies " + FormatValue(std::round(beyond)) + " m along " + kAxis[axis] + " beyond all the others";
    return check;
  }
  const double step = FloatStep(0.5 * side);
  double smallest = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < world.objects.size(); ++k) {
    const double s = LargestSide(world.objects[k].mesh.Bounds());
    if (s < smallest) {
      smallest = s;
      check.object = static_cast<int>(k);
    }
  }
  if (smallest < kMinObjectFloatSteps * step) {
    check.breach = LimitBreach::kTooSmall;
    check.reason = "object '" + world.objects[check.object].name + "' spans " + FormatValue(smallest) +
                   " m, less than " + std::to_string(kMinObjectFloatSteps) + " float steps of " +
                   FormatValue(step) + " m in a world " + FormatValue(side) +
                   " m across (it would collapse in the lidar's single-precision scene)";
    return check;
  }
  check.object = -1;
  return check;
}

}  // namespace hoverguard
