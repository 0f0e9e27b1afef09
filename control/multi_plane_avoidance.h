#pragma once
// Eq. (10) summed over the tracked planes (DESIGN.md's loop):
//   x_dot_r = x_dot_xi + sum_i sigma_i n_i,   sigma_i from its own SigmaFilter (eq. (15) by default),
// with the derivatives of ModifyReference(). Each plane id keeps one filter state:
//  - a new id starts at SigmaState{} (sigma(0) = 0 in (15), (16)), so x_dot_r does not jump when a
//    plane appears (the static mode, sigma = chi(d), jumps by design when the plane is already
//    within d*);
//  - a known id takes the new n_i, c_i and keeps its state (the normal's change moves x_dot_r by
//    sigma_i (n_new - n_old); the tracker keeps that small);
//  - an id the tracker no longer gives is kept with its last plane and present = false: its chi input
//    is treated as undetected (chi = 0), so sigma_i decays through its filter instead of vanishing,
//    and the entry is dropped once |sigma_i| and |sigma_dot_i| are both below release_sigma.
// Between updates the planes are fixed in the world frame, so d_i = <p, n_i> - c_i and
// d_dot_i = <x_dot, n_i> follow the vehicle's own motion at control rate.

#include <memory>
#include <vector>

#include <Eigen/Core>

#include "control/chi_function.h"
#include "control/plane.h"
#include "control/reference_modification.h"
#include "control/sigma_filter.h"

namespace hoverguard {

struct PlaneSigmaState {
  Plane plane;          // last plane given for this id (world frame; id = plane.id)
  bool present = true;  // false: the tracker lost it; its sigma decays through its filter
  SigmaState sigma;
};

struct MultiPlaneAvoidanceState {
  std::vector<PlaneSigmaState> planes;  // by increasing id
};

// Which rates the controller is told (SigmaFilter's table): without d_dot the first-order mode
// supplies sigma_ddot = 0 and the static mode sigma_dot = sigma_ddot = 0 (Simulation 2).
struct MultiPlaneMeasurementOptions {
  bool has_d_dot = true;
  bool has_d_ddot = true;
};

struct MultiPlaneAvoidanceOutput {
  VelocityReference reference;                            // joystick + sum of terms, with derivatives
  Eigen::Vector3d sigma_sum_I = Eigen::Vector3d::Zero();  // sum_i sigma_i n_i
  double sigma_max = 0.0;                                 // largest sigma_i (0 with no planes)
  int active = 0;                                         // planes with sigma_i > 0 or present within d*
};

class MultiPlaneAvoidance {
 public:
  // Validates `sigma` (path "avoidance.sigma"); chi not null. release_sigma > 0: an absent plane is
  // dropped once |sigma| and |sigma_dot| are below it.
  MultiPlaneAvoidance(const SigmaFilterParams& sigma, std::shared_ptr<const ChiFunction> chi,
                      double release_sigma = 1e-4);

  // After a perception update: `planes` is the full set now seen. Throws std::invalid_argument on a
  // repeated id, a normal that is not finite and unit (| |n| - 1 | > 1e-4) or a non-finite c.
  MultiPlaneAvoidanceState UpdatePlanes(const MultiPlaneAvoidanceState& state,
                                        const std::vector<Plane>& planes) const;

  // The measurement of each plane at the vehicle's state: detected = present, d = plane.Distance(p),
  // d_dot = <xdot, n>, d_ddot = <xddot, n>, phi_perp = -d_dot/d; then ModifyReference(joystick, terms).
  MultiPlaneAvoidanceOutput Evaluate(const MultiPlaneAvoidanceState& state,
                                     const VelocityReference& joystick, const Eigen::Vector3d& p_I,
                                     const Eigen::Vector3d& xdot_I, const Eigen::Vector3d& xddot_I,
                                     const MultiPlaneMeasurementOptions& options = {}) const;

  // Advances every filter by dt with the same measurements; drops released absent planes.
  MultiPlaneAvoidanceState Step(const MultiPlaneAvoidanceState& state, const Eigen::Vector3d& p_I,
                                const Eigen::Vector3d& xdot_I, const Eigen::Vector3d& xddot_I,
                                double dt, const MultiPlaneMeasurementOptions& options = {}) const;

  // The measurement Evaluate() and Step() give plane `entry`'s filter.
  SigmaMeasurement Measure(const PlaneSigmaState& entry, const Eigen::Vector3d& p_I,
                           const Eigen::Vector3d& xdot_I, const Eigen::Vector3d& xddot_I,
                           const MultiPlaneMeasurementOptions& options = {}) const;

  const SigmaFilter& filter() const { return filter_; }
  double release_sigma() const { return release_sigma_; }

 private:
  SigmaFilter filter_;
  double release_sigma_;
};

}  // namespace hoverguard
