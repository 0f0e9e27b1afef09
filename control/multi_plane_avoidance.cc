#include "control/multi_plane_avoidance.h"

#include <algorithm>
#include <cmath>
#include <set>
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
                                         double release_sigma, const PlaneMergeParams& merge,
                                         const ReferenceBoundParams& bound)
    : filter_(Validated(sigma, chi), chi), release_sigma_(release_sigma), merge_(merge), bound_(bound) {
  RequirePositive("avoidance.release_sigma", release_sigma_);
  merge_.Validate("avoidance.merge");
  bound_.Validate("avoidance.bound");
}

MultiPlaneAvoidanceState MultiPlaneAvoidance::UpdatePlanes(const MultiPlaneAvoidanceState& state,
                                                           const std::vector<Plane>& planes,
                                                           const Eigen::Vector3d& p_I) const {
  for (int j = 0; j < 3; ++j) RequireFinite("avoidance.p_I[" + std::to_string(j) + "]", p_I[j]);
  std::vector<Plane> seen = planes;
  for (const Plane& plane : seen) CheckPlane(plane);
  std::sort(seen.begin(), seen.end(), [](const Plane& a, const Plane& b) { return a.id < b.id; });
  for (size_t k = 1; k < seen.size(); ++k) {
    if (seen[k].id == seen[k - 1].id) {
      throw std::invalid_argument("avoidance.planes: id " + std::to_string(seen[k].id) +
                                  " is given twice");
    }
  }
  const std::vector<PlaneSigmaState>& old = state.planes;
  std::set<int> used;  // ids of the old entries and of the new ones
  for (const PlaneSigmaState& entry : old) used.insert(entry.plane.id);
  std::vector<bool> claimed(old.size(), false);
  MultiPlaneAvoidanceState next;
  next.planes.reserve(old.size() + seen.size());
  for (const std::vector<int>& group : GroupSurfaces(merge_, seen, p_I)) {
    const Plane& surface = seen[group.front()];
    // The entry it continues: shares a member's id or is the same surface; the largest sigma
    // (ties: the smaller id).
    int continued = -1;
    for (size_t i = 0; i < old.size(); ++i) {
      if (claimed[i]) continue;
      bool matches = SameSurface(merge_, old[i].plane, surface, p_I);
      for (int member : group) matches = matches || seen[member].id == old[i].plane.id;
      if (!matches) continue;
      if (continued < 0 || old[i].sigma.sigma > old[continued].sigma.sigma ||
          (old[i].sigma.sigma == old[continued].sigma.sigma &&
           old[i].plane.id < old[continued].plane.id)) {
        continued = static_cast<int>(i);
      }
    }
    if (continued >= 0) {
      claimed[continued] = true;
      PlaneSigmaState kept = old[continued];  // same id and filter state, the surface's n, c
      kept.plane = surface;
      kept.plane.id = old[continued].plane.id;
      kept.present = true;
      next.planes.push_back(kept);
      continue;
    }
    int id = surface.id;
    if (used.count(id)) {
      for (int member : group) {
        if (!used.count(seen[member].id)) {
          id = seen[member].id;
          break;
        }
      }
    }
    if (used.count(id)) id = *used.rbegin() + 1;
    used.insert(id);
    PlaneSigmaState fresh{surface, true, SigmaState{}};  // new: sigma(0) = 0
    fresh.plane.id = id;
    next.planes.push_back(fresh);
  }
  for (size_t i = 0; i < old.size(); ++i) {
    if (claimed[i]) continue;
    PlaneSigmaState lost = old[i];  // no longer seen: keep its last plane, decay its sigma
    lost.present = false;
    next.planes.push_back(lost);
  }
  std::sort(next.planes.begin(), next.planes.end(),
            [](const PlaneSigmaState& a, const PlaneSigmaState& b) { return a.plane.id < b.plane.id; });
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
  // The normal optical flow: measured (Section IV), or -d_dot/d with d floored as chi's argument
  // is (a collision stays finite).
  m.phi_perp = options.phi_perp_from_flow ? entry.flow_phi_perp
                                          : -m.d_dot / std::max(m.d, filter_.params().d_floor);
  return m;
}

MultiPlaneAvoidanceState MultiPlaneAvoidance::DeliverFlow(const MultiPlaneAvoidanceState& state,
                                                          const NormalFlowUpdate& flow) const {
  MultiPlaneAvoidanceState next = state;
  for (const NormalFlowReading& reading : flow.readings) {
    if (!reading.valid) continue;  // nothing seen: hold the last reading
    RequireFinite("avoidance.flow[id " + std::to_string(reading.plane_id) + "].phi_perp",
                  reading.phi_perp);
    const auto it = std::lower_bound(
        next.planes.begin(), next.planes.end(), reading.plane_id,
        [](const PlaneSigmaState& entry, int id) { return entry.plane.id < id; });
    if (it == next.planes.end() || it->plane.id != reading.plane_id) continue;  // since dropped
    it->flow_phi_perp = reading.phi_perp;
    it->flow_measured = true;
  }
  return next;
}

MultiPlaneAvoidanceOutput MultiPlaneAvoidance::Evaluate(
    const MultiPlaneAvoidanceState& state, const VelocityReference& joystick,
    const Eigen::Vector3d& p_I, const Eigen::Vector3d& xdot_I, const Eigen::Vector3d& xddot_I,
    const MultiPlaneMeasurementOptions& options) const {
  MultiPlaneAvoidanceOutput out;
  // Reused per thread: no allocation per control tick (Evaluate stays const and reentrant).
  thread_local std::vector<AvoidanceTerm> terms;
  terms.clear();
  const double d_star = filter_.chi().ActivationDistance();
  bool first = true;
  for (const PlaneSigmaState& entry : state.planes) {
    const SigmaMeasurement m = Measure(entry, p_I, xdot_I, xddot_I, options);
    const SigmaOutput sigma = filter_.Evaluate(entry.sigma, m);
    terms.push_back({entry.plane.n_I, sigma});
    out.sigma_sum_I += sigma.sigma * entry.plane.n_I;
    if (first || sigma.sigma > out.sigma_max) {
      out.sigma_max = sigma.sigma;
      out.sigma_max_plane_id = entry.plane.id;
    }
    first = false;
    if (sigma.sigma > 0.0 || (entry.present && m.d < d_star)) ++out.active;
  }
  const VelocityReference raw = ModifyReference(joystick, terms);  // eq. (10)
  const BoundedReference bounded = BoundReference(bound_, raw);
  out.reference = bounded.reference;
  out.unbounded_speed = raw.xdot.norm();
  out.reference_speed = out.reference.xdot.norm();
  out.speed_bounded = bounded.speed_bounded;
  out.accel_bounded = bounded.accel_bounded;
  return out;
}

MultiPlaneAvoidanceState MultiPlaneAvoidance::Step(const MultiPlaneAvoidanceState& state,
                                                   const Eigen::Vector3d& p_I,
                                                   const Eigen::Vector3d& xdot_I,
                                                   const Eigen::Vector3d& xddot_I, double dt,
                                                   const MultiPlaneMeasurementOptions& options) const {
  MultiPlaneAvoidanceState next = state;
  StepInPlace(&next, p_I, xdot_I, xddot_I, dt, options);
  return next;
}

void MultiPlaneAvoidance::StepInPlace(MultiPlaneAvoidanceState* state, const Eigen::Vector3d& p_I,
                                      const Eigen::Vector3d& xdot_I, const Eigen::Vector3d& xddot_I,
                                      double dt, const MultiPlaneMeasurementOptions& options) const {
  std::vector<PlaneSigmaState>& planes = state->planes;
  std::size_t kept = 0;
  for (std::size_t i = 0; i < planes.size(); ++i) {
    PlaneSigmaState& entry = planes[i];
    const SigmaMeasurement m = Measure(entry, p_I, xdot_I, xddot_I, options);
    entry.sigma = filter_.Step(entry.sigma, m, dt);
    if (!entry.present) {
      const SigmaOutput left = filter_.Evaluate(entry.sigma, m);  // undetected: chi = 0
      if (std::abs(left.sigma) < release_sigma_ && std::abs(left.sigma_dot) < release_sigma_) {
        continue;  // released: what is left of its term is below release_sigma
      }
    }
    if (kept != i) planes[kept] = entry;
    ++kept;
  }
  planes.resize(kept);
}

}  // namespace hoverguard
