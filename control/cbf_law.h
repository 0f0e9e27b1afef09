#pragma once
// The velocity-level control-barrier-function filter ("cbf"; Xu & Sreenath, ICRA 2018, with a
// single integrator as the model, as teleoperation CBF filters commonly use): every delivered
// plane i (unit normal n_i toward free space, distance d_i = <p, n_i> - c_i at the vehicle's
// position this tick) gives the barrier h_i = d_i - d_s, whose rate under the velocity input u
// is h_i_dot = n_i^T u; the filter keeps h_i_dot >= -alpha h_i for all planes at once:
//   u* = argmin 1/2 |u - u_nom|^2   s.t.  n_i^T u >= -alpha h_i  (every plane),
//                                         -v_max <= u_x, u_y, u_z <= v_max  (a box: exact linear
//                                         rows; the speed may reach sqrt(3) v_max diagonally),
// u_nom = the pilot's stick (world frame), solved exactly by control/small_qp.h. KKT gives
// u* = u_nom + sum_i lambda_i n_i, lambda_i >= 0: each plane's lambda_i n_i is the analogue of the
// paper's sigma_i n_i, and with one plane and no active box row
//   u* = u_nom + max(0, -alpha h - n^T u_nom) n,
// exactly the shape of the paper's correction sigma n0 (eq. (10)).
// Infeasible (only when some h_i < 0: the vehicle is inside d_s of conflicting planes, e.g. a
// corridor narrower than 2 d_s, or a push-back alpha |h_i| beyond v_max): the status is reported
// and the fallback is the least-violation solution: every plane row is relaxed by one common
// slack t >= 0 charged kSlackWeight t^2 (box rows stay hard), i.e. the QP in (u, t)
//   min 1/2 |u - u_nom|^2 + 1/2 kSlackWeight t^2  s.t.  n_i^T u + t >= -alpha h_i,  box,  t >= 0,
// always feasible; its t is the smallest uniform violation to within O(|u - u_nom|^2 / kSlackWeight).
// Between perception updates the planes stay fixed in the world (docs/ARCHITECTURE.md), so d_i
// follows the vehicle's own motion at control rate; an update replaces them all.
//
// Output: u* is the input of the joystick prefilter (ReferenceFilter with platform.prefilter,
// control/reference_filter.h), whose state (v, v_dot, v_ddot) is the reference
// (x_dot_r, x_ddot_r, x_r^(3)) controller (8) tracks: bounded and consistent derivatives, at the
// cost of the prefilter's lag (mean delay 3 / bandwidth = 0.3 s at 10 rad/s) behind u*; at
// alpha = 1/s that lag costs no clearance (tests/control/cbf_law_test.cc: the kinematic flights
// stop at d_s to 1 mm). d_s's default margin (0.5 m beyond the vehicle radius) is for what those
// flights do not have: the real loop's tracking error and plane-fit error from a noisy lidar
// (a stale tangent plane of a convex obstacle stays a supporting plane: conservative).
// Diagnostics: limited_I = u*, correction_I = reference - the prefiltered stick alone,
// sigma_max = the largest plane multiplier lambda_i [m/s], intervening = |u* - stick| > 0.05 m/s.

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "control/avoidance_law.h"
#include "control/plane.h"
#include "control/reference_filter.h"
#include "control/small_qp.h"

namespace hoverguard {

struct CbfLawParams {
  static constexpr double kDefaultMargin = 0.5;  // [m] d_s's default beyond the vehicle radius
  double d_s = 0.5;     // [m] > 0 ("d_s"): safety distance, h_i = d_i - d_s; the factory's
                        //   default: platform.vehicle_radius + kDefaultMargin
  double alpha = 1.0;   // [1/s] > 0 ("alpha"): class-K gain; approaching at speed v, the filter acts
                        //   from h = v / alpha on and decelerates by alpha v (2 m/s^2 at 2 m/s),
                        //   slow against the prefilter's bandwidth (10 rad/s) so its lag stays small
  double v_max = 10.0;  // [m/s] > 0 ("v_max"): the box |u_x|, |u_y|, |u_z| <= v_max (PX4's
                        //   MPC_VEL_MANUAL default, the stick's full deflection there)
  void Validate(const std::string& path) const;
};

struct CbfLawState : AvoidanceLawState {
  std::vector<Plane> planes;          // the last update's planes (world frame)
  ReferenceFilterState reference;     // the prefilter driven by u*: the reference
  ReferenceFilterState stick;         // the prefilter driven by the stick alone (correction_I)
  std::unique_ptr<AvoidanceLawState> Clone() const override {
    return std::make_unique<CbfLawState>(*this);
  }
};

// One tick's QP.
struct CbfSolution {
  Eigen::Vector3d u = Eigen::Vector3d::Zero();  // u*
  SmallQpStatus status = SmallQpStatus::kOptimal;  // kInfeasible: u is the fallback's
  double slack = 0.0;         // [m/s] the fallback's common relaxation t (0 when feasible)
  double sigma_max = 0.0;     // [m/s] the largest plane multiplier lambda_i
  int sigma_max_plane = -1;   // its plane id, -1 when no plane row is active
  int active_planes = 0;      // plane rows in the active set
};

class CbfLaw : public AvoidanceLaw {
 public:
  static constexpr double kSlackWeight = 1e6;  // the fallback's weight on t^2 (dimensionless)

  CbfLaw(const LawPlatform& platform, const CbfLawParams& params);  // validates ("avoidance.cbf")

  std::string name() const override { return "cbf"; }
  LawNeeds needs() const override { return {true, false}; }
  std::unique_ptr<AvoidanceLawState> Initial(const LawVehicleState& vehicle) const override;
  void Deliver(AvoidanceLawState& state, const PerceivedObstacles& obstacles,
               const LawVehicleState& vehicle) const override;
  LawOutput Evaluate(const AvoidanceLawState& state, const Eigen::Vector3d& stick_I,
                     const LawVehicleState& vehicle) const override;
  void Step(AvoidanceLawState& state, const Eigen::Vector3d& stick_I,
            const LawVehicleState& vehicle, const LawOutput& output, double dt) const override;

  // The QP at position p_I with nominal input u_nom.
  CbfSolution Solve(const std::vector<Plane>& planes, const Eigen::Vector3d& p_I,
                    const Eigen::Vector3d& u_nom) const;
  const CbfLawParams& params() const { return params_; }

 private:
  LawPlatform platform_;
  CbfLawParams params_;
  ReferenceFilter prefilter_;
};

// Keys (avoidance.cbf): d_s [m] (default platform.vehicle_radius + 0.5), alpha [1/s] (1),
// v_max [m/s] (10). Validates, refuses unknown keys.
std::unique_ptr<AvoidanceLaw> MakeCbfLaw(const LawPlatform& platform, const LawParameters& params);

}  // namespace hoverguard
