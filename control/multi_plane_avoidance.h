#pragma once
// Eq. (10) summed over the tracked planes (docs/ARCHITECTURE.md's loop):
//   x_dot_r = x_dot_xi + sum_i sigma_i n_i,   sigma_i from its own SigmaFilter (eq. (15) by default),
// with the derivatives of ModifyReference(). Each tracked surface keeps one filter state:
//  - one surface counts once: the planes of an update that describe the same surface (normals
//    within merge.angle_deg, distances from the vehicle within merge.offset: GroupSurfaces,
//    control/plane_merge.h) are merged before their filters, from any perception (the oracle gives
//    a wall split into 40 pieces as one plane, a lidar tracker may give one wall as several), and
//    the surface is its nearest member's plane;
//  - a surface continues the tracked entry that shares an id with one of its members or describes
//    the same surface (same criterion), the one with the largest sigma when several do: that entry
//    keeps its id and filter state and takes the surface's n_i, c_i (the normal's change moves
//    x_dot_r by sigma_i (n_new - n_old)); the other entries it absorbs are treated as lost (below),
//    so their sigma decays and x_dot_r does not jump when pieces merge;
//  - a surface that continues no entry starts a new one at SigmaState{} (sigma(0) = 0 in (15),
//    (16)), so x_dot_r does not jump when a plane appears (the static mode, sigma = chi(d), jumps by
//    design when the plane is already within d*). Its id is its nearest member's, or the first
//    member id no entry uses, or one more than the largest id in use;
//  - an entry no surface continues is kept with its last plane and present = false: its chi input
//    is treated as undetected (chi = 0), so sigma_i decays through its filter instead of vanishing,
//    and the entry is dropped once |sigma_i| and |sigma_dot_i| are both below release_sigma.
// Between updates the planes are fixed in the world frame, so d_i = <p, n_i> - c_i and
// d_dot_i = <x_dot, n_i> follow the vehicle's own motion at control rate.
//
// Evaluate() then bounds the reference (control/reference_bound.h; hoverguard's addition, the
// paper's chi and so its x_dot_r are unbounded): |x_dot_r| < bound.max_speed, |x_ddot_r| <
// bound.max_accel, by smooth saturations whose derivatives are exact. No bound by default.

#include <memory>
#include <vector>

#include <Eigen/Core>

#include "control/chi_function.h"
#include "control/normal_flow.h"
#include "control/plane.h"
#include "control/plane_merge.h"
#include "control/reference_bound.h"
#include "control/reference_modification.h"
#include "control/sigma_filter.h"

namespace hoverguard {

struct PlaneSigmaState {
  Plane plane;          // last plane given for this id (world frame; id = plane.id)
  bool present = true;  // false: the tracker lost it; its sigma decays through its filter
  SigmaState sigma;
  // With MultiPlaneMeasurementOptions::phi_perp_from_flow: the last valid normal-flow reading for
  // this plane (DeliverFlow), held until the next; 0 until its first (a new plane's first flow
  // tick). Kept when an update continues the entry.
  double flow_phi_perp = 0.0;  // [1/s]
  bool flow_measured = false;
};

struct MultiPlaneAvoidanceState {
  std::vector<PlaneSigmaState> planes;  // by increasing id
};

// Which rates the controller is told (SigmaFilter's table): without d_dot the first-order mode
// supplies sigma_ddot = 0 and the static mode sigma_dot = sigma_ddot = 0 (Simulation 2).
struct MultiPlaneMeasurementOptions {
  bool has_d_dot = true;
  bool has_d_ddot = true;
  // Lemma 2's phi_perp (the optical-flow sigma modes): false, -d_dot/d from the plane's geometry;
  // true, each entry's flow_phi_perp, measured by an optical-flow sensor (DeliverFlow).
  bool phi_perp_from_flow = false;
};

struct MultiPlaneAvoidanceOutput {
  VelocityReference reference;  // joystick + sum of terms, with derivatives, bounded (see top)
  Eigen::Vector3d sigma_sum_I = Eigen::Vector3d::Zero();  // sum_i sigma_i n_i
  double sigma_max = 0.0;       // largest sigma_i (0 with no planes)
  int sigma_max_plane_id = -1;  // the id of the entry with the largest sigma_i (-1 with no planes)
  int active = 0;               // planes with sigma_i > 0 or present within d*
  double reference_speed = 0.0;  // [m/s] |x_dot_r| given to the controller (after the bound)
  double unbounded_speed = 0.0;  // [m/s] |x_dot_xi + sum_i sigma_i n_i|, before the bound
  bool speed_bounded = false;    // the speed bound changed x_dot_r
  bool accel_bounded = false;    // the acceleration bound changed x_ddot_r
};

class MultiPlaneAvoidance {
 public:
  // Validates `sigma` (path "avoidance.sigma"), `merge` ("avoidance.merge") and `bound`
  // ("avoidance.bound"); chi not null. release_sigma > 0: an absent plane is dropped once |sigma|
  // and |sigma_dot| are below it.
  MultiPlaneAvoidance(const SigmaFilterParams& sigma, std::shared_ptr<const ChiFunction> chi,
                      double release_sigma = 1e-4, const PlaneMergeParams& merge = {},
                      const ReferenceBoundParams& bound = {});

  // After a perception update taken with the vehicle at p_I: `planes` is the full set now seen
  // (merged into surfaces as described at the top). Throws std::invalid_argument on a repeated
  // id, a normal that is not finite and unit (| |n| - 1 | > 1e-4), a non-finite c or p_I.
  MultiPlaneAvoidanceState UpdatePlanes(const MultiPlaneAvoidanceState& state,
                                        const std::vector<Plane>& planes,
                                        const Eigen::Vector3d& p_I) const;

  // The measurement of each plane at the vehicle's state: detected = present, d = plane.Distance(p),
  // d_dot = <xdot, n>, d_ddot = <xddot, n>, phi_perp = -d_dot/d (or, with
  // options.phi_perp_from_flow, the entry's last flow reading); then ModifyReference(joystick,
  // terms), then BoundReference(bound, ...).
  MultiPlaneAvoidanceOutput Evaluate(const MultiPlaneAvoidanceState& state,
                                     const VelocityReference& joystick, const Eigen::Vector3d& p_I,
                                     const Eigen::Vector3d& xdot_I, const Eigen::Vector3d& xddot_I,
                                     const MultiPlaneMeasurementOptions& options = {}) const;

  // Advances every filter by dt with the same measurements; drops released absent planes.
  MultiPlaneAvoidanceState Step(const MultiPlaneAvoidanceState& state, const Eigen::Vector3d& p_I,
                                const Eigen::Vector3d& xdot_I, const Eigen::Vector3d& xddot_I,
                                double dt, const MultiPlaneMeasurementOptions& options = {}) const;
  // The same, in place (no copy of the state: the control loop's path).
  void StepInPlace(MultiPlaneAvoidanceState* state, const Eigen::Vector3d& p_I,
                   const Eigen::Vector3d& xdot_I, const Eigen::Vector3d& xddot_I, double dt,
                   const MultiPlaneMeasurementOptions& options = {}) const;

  // The readings (control/normal_flow.h) reach the entries with their plane ids: a valid one
  // replaces the entry's flow_phi_perp, an invalid one (nothing seen) keeps the last.
  MultiPlaneAvoidanceState DeliverFlow(const MultiPlaneAvoidanceState& state,
                                       const NormalFlowUpdate& flow) const;

  // The measurement Evaluate() and Step() give plane `entry`'s filter.
  SigmaMeasurement Measure(const PlaneSigmaState& entry, const Eigen::Vector3d& p_I,
                           const Eigen::Vector3d& xdot_I, const Eigen::Vector3d& xddot_I,
                           const MultiPlaneMeasurementOptions& options = {}) const;

  const SigmaFilter& filter() const { return filter_; }
  double release_sigma() const { return release_sigma_; }
  const PlaneMergeParams& merge() const { return merge_; }
  const ReferenceBoundParams& bound() const { return bound_; }

 private:
  SigmaFilter filter_;
  double release_sigma_;
  PlaneMergeParams merge_;
  ReferenceBoundParams bound_;
};

}  // namespace hoverguard
