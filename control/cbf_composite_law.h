#pragma once
// The composite control-barrier-function filter ("cbf_composite"): Molnar & Ames (L-CSS 2023)
// log-sum-exp composition of relative-degree-2 barriers as in Harms et al. (ICRA 2025) and
// ntnu-arl's composite_cbf (src/CbfSafetyFilter.cpp, CbfSafetyFilter::apply_filter; defaults from
// config/sim.yaml). The model is a double integrator p_ddot = a, the input an acceleration.
//
// Obstacles (hoverguard's choice; the source takes a point cloud r_i, obstacle minus vehicle):
// each delivered plane i is one obstacle whose point is the plane's nearest point,
// r_i = -d_i n_i, d_i = <p, n_i> - c_i. Its derivatives are the plane's, not those of a fixed
// point: the source's fixed points give L_f nu1_i = 2 (v + p0 r_i)^T v, a plane
// 2 (n_i^T v)^2 + 2 p0 r_i^T v (motion along the plane does not approach it). With d_i|d_i| in
// place of |r_i|^2 (equal for d_i >= 0, keeps its sign behind the plane), per obstacle
//   h0_i = d_i |d_i| - eps^2,                h0_i_dot = 2 |d_i| n_i^T v,
//   nu1_i = h0_i_dot - p0 h0_i,              (the source's nu1_i = -2 r_i^T v - p0 h0_i)
//   L_f nu1_i = 2 sign(d_i) (n_i^T v)^2 - p0 h0_i_dot,   L_g nu1_i = 2 |d_i| n_i  (= -2 r_i),
// composed (smooth minimum, conservative: min_i - (gamma/kappa) ln N <= h <= min_i of
// gamma tanh(nu1_i / gamma))
//   h = -(gamma / kappa) ln sum_i exp(-kappa tanh(nu1_i / gamma)),
//   L_f h = sum_i w_i L_f nu1_i,  L_g h = sum_i w_i L_g nu1_i,
//   w_i = exp(-kappa tanh(nu1_i/gamma)) (1 - tanh^2(nu1_i/gamma)) / sum_j exp(-kappa tanh(nu1_j/gamma)),
// and the closed-form QP solution (the source's: Molnar & Ames' single-constraint QP)
//   eta = -(L_f h + L_g h^T a_nom + alpha h) / |L_g h|^2  (0 when |L_g h|^2 <= 1e-5),
//   a = clamp(a_nom + max(eta, 0) L_g h)   per axis, |a_x|, |a_y| <= clamp_xy, |a_z| <= clamp_z,
// (no planes: a = a_nom, unclamped, as the source passes its input through).
// The obstacle timeout (obs_to) clears planes not refreshed for obs_to seconds.
//
// The nominal acceleration (hoverguard's choice; the source takes an acceleration command):
// the pilot's stick through the joystick prefilter (control/reference_filter.h,
// platform.prefilter; it replaces the source's input low-pass lp_gain_in) gives x_xi, and
//   v_r = x_dot_xi + e,   a_nom = x_ddot_xi - k_v e,
// e the law's velocity correction, pulled back to 0 at rate k_v. The filter's acceleration
// correction D = a - a_nom passes through the source's output low-pass (gain lp_gain_out per tick
// at ctrl_freq) in its continuous form, D_f_dot = (D - D_f) / tau, tau = -1 / (ctrl_freq
// ln(1 - lp_gain_out)) = 10.9 ms, and drives e_dot = -k_v e + D_f. The source low-passes its
// whole output; here the prefilter already smooths the nominal part, so only the correction is
// low-passed: with no obstacle (D = 0) the reference is the prefiltered stick exactly.
// The barrier's state is (vehicle position, v_r): v_r is what the law integrates and controller
// (8) tracks (the source reads odometry velocity, its acceleration going to the vehicle directly).
//
// Output (the law's own integration, exact over dt for a held D):
//   x_dot_r = x_dot_xi + e,  x_ddot_r = x_ddot_xi + e_dot,  x_r^(3) = x_xi^(3) - k_v e_dot + D_dot_f,
// bounded (|D_f| within the clamp plus |a_nom|) and consistent.
// Diagnostics: limited_I = v_r, correction_I = e, sigma_max = max(eta, 0) |L_g h| [m/s^2, the
// acceleration correction before the clamp], sigma_max_plane = the plane of the largest weight w_i,
// intervening = |e| > 0.05 m/s.

#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "control/avoidance_law.h"
#include "control/plane.h"
#include "control/reference_filter.h"

namespace hoverguard {

struct CbfCompositeLawParams {
  double epsilon = 0.7;      // [m] > 0 ("epsilon", composite_cbf epsilon 0.7): safety radius
  double pole_0 = -2.5;      // [1/s] < 0 ("pole_0", pole_0 -2.5): pole of the first-order barrier
  double kappa = 70.0;       // [-] > 0 ("kappa", 70): log-sum-exp sharpness
  double gamma = 40.0;       // [m^2/s] > 0 ("gamma", 40): tanh saturation scale of nu1
  double alpha = 2.0;        // [1/s] > 0 ("alpha", 2): class-K gain on h
  double clamp_xy = 3.0;     // [m/s^2] > 0 ("clamp_xy", 3): output clamp, horizontal axes
  double clamp_z = 3.0;      // [m/s^2] > 0 ("clamp_z", 3): output clamp, vertical axis
  double lp_gain_out = 0.6;  // [-] in (0, 1) ("lp_gain_out", 0.6): output low-pass gain per tick
  double ctrl_freq = 100.0;  // [Hz] > 0 ("ctrl_freq", 100): the rate lp_gain_out refers to
  double obs_to = 1.0;       // [s] > 0 ("obs_to", 1): obstacle timeout
  double k_v = 1.8;          // [1/s] > 0 ("k_v", hoverguard's; PX4 MPC_XY_VEL_P_ACC 1.8): a_nom's
                             //   velocity gain toward the prefiltered stick
  void Validate(const std::string& path) const;
  double OutputTimeConstant() const;  // [s] tau of the output low-pass
};

struct CbfCompositeLawState : AvoidanceLawState {
  std::vector<Plane> planes;  // the last update's planes (world frame)
  double planes_time = 0.0;   // [s] when they were delivered (vehicle clock)
  ReferenceFilterState stick;  // the prefiltered stick x_xi
  Eigen::Vector3d e = Eigen::Vector3d::Zero();    // [m/s] velocity correction: v_r = x_dot_xi + e
  Eigen::Vector3d D_f = Eigen::Vector3d::Zero();  // [m/s^2] low-passed acceleration correction
  std::unique_ptr<AvoidanceLawState> Clone() const override {
    return std::make_unique<CbfCompositeLawState>(*this);
  }
};

// One evaluation of the composite barrier and its filter.
struct CompositeCbfTerms {
  double h = 0.0;                                  // [m^2/s] composite barrier
  double Lf_h = 0.0;                               // [m^2/s^2]
  Eigen::Vector3d Lg_h = Eigen::Vector3d::Zero();  // [m]
  double eta = 0.0;                                // [1/s^2 ...] the multiplier (before max(., 0))
  Eigen::Vector3d a_unclamped = Eigen::Vector3d::Zero();  // a_nom + max(eta, 0) L_g h
  Eigen::Vector3d a = Eigen::Vector3d::Zero();     // [m/s^2] after the clamp
  int heaviest_plane = -1;                         // id of the plane of the largest weight w_i
};

class CbfCompositeLaw : public AvoidanceLaw {
 public:
  // Validates ("avoidance.cbf_composite").
  CbfCompositeLaw(const LawPlatform& platform, const CbfCompositeLawParams& params);

  std::string name() const override { return "cbf_composite"; }
  LawNeeds needs() const override { return {true, false}; }
  std::unique_ptr<AvoidanceLawState> Initial(const LawVehicleState& vehicle) const override;
  void Deliver(AvoidanceLawState& state, const PerceivedObstacles& obstacles,
               const LawVehicleState& vehicle) const override;
  LawOutput Evaluate(const AvoidanceLawState& state, const Eigen::Vector3d& stick_I,
                     const LawVehicleState& vehicle) const override;
  void Step(AvoidanceLawState& state, const Eigen::Vector3d& stick_I,
            const LawVehicleState& vehicle, const LawOutput& output, double dt) const override;

  // The barrier and filtered acceleration at position p_I, barrier velocity v, nominal a_nom.
  CompositeCbfTerms Filter(const std::vector<Plane>& planes, const Eigen::Vector3d& p_I,
                           const Eigen::Vector3d& v, const Eigen::Vector3d& a_nom) const;
  const CbfCompositeLawParams& params() const { return params_; }

 private:
  // The filter at this tick for the state's v_r and a_nom (planes past obs_to dropped).
  CompositeCbfTerms Current(const CbfCompositeLawState& state, const LawVehicleState& vehicle,
                            int* planes_used) const;

  LawPlatform platform_;
  CbfCompositeLawParams params_;
  ReferenceFilter prefilter_;
  double tau_;  // [s] output low-pass time constant
};

// Keys (avoidance.cbf_composite), the source's names: epsilon, pole_0, kappa, gamma, alpha,
// clamp_xy, clamp_z, lp_gain_out, ctrl_freq, obs_to; and k_v. Validates, refuses unknown keys.
std::unique_ptr<AvoidanceLaw> MakeCbfCompositeLaw(const LawPlatform& platform,
                                                  const LawParameters& params);

}  // namespace hoverguard
