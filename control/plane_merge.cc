#include "control/plane_merge.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "control/parameter_checks.h"

namespace hoverguard {

void PlaneMergeParams::Validate(const std::string& path) const {
  RequireInRange(path + ".angle_deg", angle_deg, 0.0, 90.0);
  RequireNonNegative(path + ".offset", offset);
}

bool SameSurface(const PlaneMergeParams& params, const Plane& a, const Plane& b,
                 const Eigen::Vector3d& p_I) {
  if (!params.enabled) return false;
  const double cos_min = std::cos(params.angle_deg * M_PI / 180.0);
  if (a.n_I.dot(b.n_I) < cos_min) return false;
  return std::abs(a.Distance(p_I) - b.Distance(p_I)) <= params.offset;
}

std::vector<std::vector<int>> GroupSurfaces(const PlaneMergeParams& params,
                                            const std::vector<Plane>& planes,
                                            const Eigen::Vector3d& p_I) {
  std::vector<int> order(planes.size());
  std::iota(order.begin(), order.end(), 0);
  std::vector<double> d(planes.size());
  for (std::size_t i = 0; i < planes.size(); ++i) d[i] = planes[i].Distance(p_I);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    if (d[a] != d[b]) return d[a] < d[b];
    return planes[a].id < planes[b].id;
  });
  std::vector<std::vector<int>> groups;
  for (int i : order) {
    bool joined = false;
    for (std::vector<int>& group : groups) {
      if (SameSurface(params, planes[group.front()], planes[i], p_I)) {
        group.push_back(i);
        joined = true;
        break;
      }
    }
    if (!joined) groups.push_back({i});
  }
  return groups;
}

}  // namespace hoverguard
