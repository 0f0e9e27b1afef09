#include "control/multi_plane_avoidance.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "control/parameter_checks.h"

namespace hoverguard {

namespace {

// Validates before SigmaFilter's constructor does, so that the path reads "avoidance.sigma...".
const SigmaFilterParams& Validated(const SigmaFilterParams& sigma,
                                   const std::shared_ptr<const ChiFunction>& chi) {
  sigma.Validate("avoidance.sigma");
  if (!chi) throw std::invalid_argument("avoidance.chi: a chi function is required");
  return sigma;
}

void CheckPlane(const Plane& plane) {
  const std::string path = "avoidance.planes[id " + std::to_string(plane.id) + "]";
  for (int j = 0; j < 3; ++j) RequireFinite(path + ".n_I[" + std::to_string(j) + "]", plane.n_I[j]);
  RequireInRange(path + ".|n_I|", plane.n_I.norm(), 1.0 - 1e-4, 1.0 + 1e-4);
  RequireFinite(path + ".c", plane.c);
}

}  // namespace

MultiPlaneAvoidance::MultiPlaneAvoidance(const SigmaFilterParams& sigma,
                                         std::shared_ptr<const ChiFunction> chi,
                                         double release_sigma)
    : filter_(Validated(sigma, chi), chi), release_sigma_(release_sigma) {
  RequirePositive("avoidance.release_sigma", release_sigma_);
}

MultiPlaneAvoidanceState MultiPlaneAvoidance::UpdatePlanes(const MultiPlaneAvoidanceState& state,
                                                           const std::vector<Plane>& planes) const {
  std::vector<Plane> seen = planes;
  for (const Plane& plane : seen) CheckPlane(plane);
  std::sort(seen.begin(), seen.end(), [](const Plane& a, const Plane& b) { return a.id < b.id; });
  for (size_t k = 1; k < seen.size(); ++k) {
    if (seen[k].id == seen[k - 1].id) {
      throw std::invalid_argument("avoidance.planes: id " + std::to_string(seen[k].id) +
                                  " is given twice");
    }
  }
  // Merge two id-sorted lists: the tracked entries and the planes now seen.
  std::vector<PlaneSigmaState> old = state.planes;
  std::sort(old.begin(), old.end(), [](const PlaneSigmaState& a, const PlaneSigmaState& b) {
    return a.plane.id < b.plane.id;
  });
  MultiPlaneAvoidanceState next;
  next.planes.reserve(old.size() + seen.size());
  size_t i = 0, k = 0;
  while (i < old.size() || k < seen.size()) {
    if (k == seen.size() || (i < old.size() && old[i].plane.id < seen[k].id)) {
      PlaneSigmaState lost = old[i++];  // no longer seen: keep its last plane, decay its sigma
      lost.present = false;
      next.planes.push_back(lost);
    } else if (i == old.size() || seen[k].id < old[i].plane.id) {
      next.planes.push_back({seen[k++], true, SigmaState{}});  // new: sigma(0) = 0
    } else {
      PlaneSigmaState kept = old[i++];  // known: new n, c, same filter state
      kept.plane = seen[k++];
      kept.present = true;
      next.planes.push_back(kept);
    }
  }
  return next;
}

SigmaMeasurement MultiPlaneAvoidance::Measure(const PlaneSigmaState& entry,
                                              const Eigen::Vector3d& p_I,
                                              const Eigen::Vector3d& xdot_I,
                                              const Eigen::Vector3d& xddot_I,
                                              const MultiPlaneMeasurementOptions& options) const {
  SigmaMeasurement m;
  m.detected = entry.present;
  m.d = entry.plane.Distance(p_I);
  m.has_d_dot = options.has_d_dot;
  m.d_dot = entry.plane.DistanceRate(xdot_I);
  m.has_d_ddot = options.has_d_ddot;
  m.d_ddot = xddot_I.dot(entry.plane.n_I);
  // The normal optical flow -d_dot/d, with d floored as chi's argument is (a collision stays finite).
  m.phi_perp = -m.d_dot / std::max(m.d, filter_.params().d_floor);
  return m;
}

MultiPlaneAvoidanceOutput MultiPlaneAvoidance::Evaluate(
    const MultiPlaneAvoidanceState& state, const VelocityReference& joystick,
    const Eigen::Vector3d& p_I, const Eigen::Vector3d& xdot_I, const Eigen::Vector3d& xddot_I,
    const MultiPlaneMeasurementOptions& options) const {
  MultiPlaneAvoidanceOutput out;
  std::vector<AvoidanceTerm> terms;
  terms.reserve(state.planes.size());
  const double d_star = filter_.chi().ActivationDistance();
  bool first = true;
  for (const PlaneSigmaState& entry : state.planes) {
    const SigmaMeasurement m = Measure(entry, p_I, xdot_I, xddot_I, options);
    const SigmaOutput sigma = filter_.Evaluate(entry.sigma, m);
    terms.push_back({entry.plane.n_I, sigma});
    out.sigma_sum_I += sigma.sigma * entry.plane.n_I;
    out.sigma_max = first ? sigma.sigma : std::max(out.sigma_max, sigma.sigma);
    first = false;
    if (sigma.sigma > 0.0 || (entry.present && m.d < d_star)) ++out.active;
  }
  out.reference = ModifyReference(joystick, terms);  // eq. (10)
  return out;
}

MultiPlaneAvoidanceState MultiPlaneAvoidance::Step(const MultiPlaneAvoidanceState& state,
                                                   const Eigen::Vector3d& p_I,
                                                   const Eigen::Vector3d& xdot_I,
                                                   const Eigen::Vector3d& xddot_I, double dt,
                                                   const MultiPlaneMeasurementOptions& options) const {
  MultiPlaneAvoidanceState next;
  next.planes.reserve(state.planes.size());
  for (const PlaneSigmaState& entry : state.planes) {
    const SigmaMeasurement m = Measure(entry, p_I, xdot_I, xddot_I, options);
    PlaneSigmaState stepped = entry;
    stepped.sigma = filter_.Step(entry.sigma, m, dt);
    if (!stepped.present) {
      const SigmaOutput left = filter_.Evaluate(stepped.sigma, m);  // undetected: chi = 0
      if (std::abs(left.sigma) < release_sigma_ && std::abs(left.sigma_dot) < release_sigma_) {
        continue;  // released: what is left of its term is below release_sigma
      }
    }
    next.planes.push_back(stepped);
  }
  return next;
}

}  // namespace hoverguard
