#include "control/cbf_composite_law.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "control/parameter_checks.h"

namespace hoverguard {

void CbfCompositeLawParams::Validate(const std::string& path) const {
  RequirePositive(path + ".epsilon", epsilon);
  RequireFinite(path + ".pole_0", pole_0);
  if (!(pole_0 < 0.0)) {
    throw std::invalid_argument(path + ".pole_0 = " + FormatValue(pole_0) + ": must be < 0");
  }
  RequirePositive(path + ".kappa", kappa);
  RequirePositive(path + ".gamma", gamma);
  RequirePositive(path + ".alpha", alpha);
  RequirePositive(path + ".clamp_xy", clamp_xy);
  RequirePositive(path + ".clamp_z", clamp_z);
  RequireFinite(path + ".lp_gain_out", lp_gain_out);
  if (!(lp_gain_out > 0.0 && lp_gain_out < 1.0)) {
    throw std::invalid_argument(path + ".lp_gain_out = " + FormatValue(lp_gain_out) +
                                ": must be in (0, 1)");
  }
  RequirePositive(path + ".ctrl_freq", ctrl_freq);
  RequirePositive(path + ".obs_to", obs_to);
  RequirePositive(path + ".k_v", k_v);
}

double CbfCompositeLawParams::OutputTimeConstant() const {
  // y_k+1 = (1 - g) y_k + g x_k at rate f decays as (1 - g)^(f t) = exp(-t / tau).
  return -1.0 / (ctrl_freq * std::log(1.0 - lp_gain_out));
}

CbfCompositeLaw::CbfCompositeLaw(const LawPlatform& platform, const CbfCompositeLawParams& params)
    : platform_(platform), params_(params), prefilter_(platform.prefilter) {
  params_.Validate("avoidance.cbf_composite");
  tau_ = params_.OutputTimeConstant();
}

std::unique_ptr<AvoidanceLawState> CbfCompositeLaw::Initial(const LawVehicleState& vehicle) const {
  auto state = std::make_unique<CbfCompositeLawState>();
  state->stick.v = vehicle.xdot_I;
  state->planes_time = vehicle.t;
  return state;
}

void CbfCompositeLaw::Deliver(AvoidanceLawState& state_base, const PerceivedObstacles& obstacles,
                              const LawVehicleState&) const {
  auto& state = static_cast<CbfCompositeLawState&>(state_base);
  state.planes = obstacles.planes;
  state.planes_time = obstacles.time;  // the source times out on the cloud's stamp
}

CompositeCbfTerms CbfCompositeLaw::Filter(const std::vector<Plane>& planes,
                                          const Eigen::Vector3d& p_I, const Eigen::Vector3d& v,
                                          const Eigen::Vector3d& a_nom) const {
  CompositeCbfTerms out;
  out.a_unclamped = out.a = a_nom;
  if (planes.empty()) return out;  // the source passes its input through
  const double eps2 = params_.epsilon * params_.epsilon;
  const double p0 = params_.pole_0, kappa = params_.kappa, gamma = params_.gamma;

  // Per plane: exponent e_i = -kappa tanh(nu1_i / gamma), computed once; weights relative to the
  // largest exponent so the sum never overflows (kappa = 70 gives exp(70) otherwise).
  const std::size_t n = planes.size();
  double e_max = -std::numeric_limits<double>::infinity();
  struct Term { double e, sech2, Lf_nu1; Eigen::Vector3d Lg_nu1; };
  Term stack_terms[64];
  std::vector<Term> heap_terms;
  Term* terms = stack_terms;
  if (n > 64) {
    heap_terms.resize(n);
    terms = heap_terms.data();
  }
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d& n_i = planes[i].n_I;
    const double d = planes[i].Distance(p_I), d_dot = n_i.dot(v);
    const double h0 = d * std::abs(d) - eps2;
    const double h0_dot = 2.0 * std::abs(d) * d_dot;
    const double nu1 = h0_dot - p0 * h0;
    const double th = std::tanh(nu1 / gamma);
    Term& t = terms[i];
    t.e = -kappa * th;
    t.sech2 = 1.0 - th * th;
    t.Lf_nu1 = 2.0 * (d >= 0.0 ? 1.0 : -1.0) * d_dot * d_dot - p0 * h0_dot;
    t.Lg_nu1 = 2.0 * std::abs(d) * n_i;
    e_max = std::max(e_max, t.e);
  }
  double sum = 0.0;
  for (std::size_t i = 0; i < n; ++i) sum += std::exp(terms[i].e - e_max);
  out.h = -(gamma / kappa) * (e_max + std::log(sum));
  double heaviest = -1.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double w = std::exp(terms[i].e - e_max) * terms[i].sech2 / sum;
    out.Lf_h += w * terms[i].Lf_nu1;
    out.Lg_h += w * terms[i].Lg_nu1;
    if (w > heaviest) {
      heaviest = w;
      out.heaviest_plane = planes[i].id;
    }
  }
  const double Lg2 = out.Lg_h.squaredNorm();
  if (Lg2 > 1e-5) out.eta = -(out.Lf_h + out.Lg_h.dot(a_nom) + params_.alpha * out.h) / Lg2;
  out.a_unclamped = a_nom + std::max(out.eta, 0.0) * out.Lg_h;
  out.a = out.a_unclamped;
  out.a.x() = std::clamp(out.a.x(), -params_.clamp_xy, params_.clamp_xy);
  out.a.y() = std::clamp(out.a.y(), -params_.clamp_xy, params_.clamp_xy);
  out.a.z() = std::clamp(out.a.z(), -params_.clamp_z, params_.clamp_z);
  return out;
}

CompositeCbfTerms CbfCompositeLaw::Current(const CbfCompositeLawState& state,
                                           const LawVehicleState& vehicle, int* planes_used) const {
  static const std::vector<Plane> kNone;
  const bool fresh = vehicle.t - state.planes_time <= params_.obs_to;
  const std::vector<Plane>& planes = fresh ? state.planes : kNone;
  *planes_used = static_cast<int>(planes.size());
  const Eigen::Vector3d v_r = state.stick.v + state.e;
  const Eigen::Vector3d a_nom = state.stick.a - params_.k_v * state.e;
  return Filter(planes, vehicle.p_I, v_r, a_nom);
}

LawOutput CbfCompositeLaw::Evaluate(const AvoidanceLawState& state_base,
                                    const Eigen::Vector3d& /*stick_I*/,
                                    const LawVehicleState& vehicle) const {
  // The stick reaches the law through the prefilter, whose state advances in Step.
  const auto& state = static_cast<const CbfCompositeLawState&>(state_base);
  LawOutput out;
  const CompositeCbfTerms terms = Current(state, vehicle, &out.planes);
  const Eigen::Vector3d D = terms.a - (state.stick.a - params_.k_v * state.e);
  const Eigen::Vector3d e_dot = -params_.k_v * state.e + state.D_f;
  out.reference.xdot = state.stick.v + state.e;
  out.reference.xddot = state.stick.a + e_dot;
  out.reference.x3 = state.stick.jerk - params_.k_v * e_dot + (D - state.D_f) / tau_;
  out.limited_I = out.reference.xdot;
  out.correction_I = state.e;
  out.sigma_max = std::max(terms.eta, 0.0) * terms.Lg_h.norm();
  out.sigma_max_plane = out.sigma_max > 0.0 ? terms.heaviest_plane : -1;
  out.intervening = state.e.norm() > 0.05;
  return out;
}

void CbfCompositeLaw::Step(AvoidanceLawState& state_base, const Eigen::Vector3d& stick_I,
                           const LawVehicleState& vehicle, const LawOutput&, double dt) const {
  auto& state = static_cast<CbfCompositeLawState&>(state_base);
  int planes_used = 0;
  const CompositeCbfTerms terms = Current(state, vehicle, &planes_used);
  const Eigen::Vector3d D = terms.a - (state.stick.a - params_.k_v * state.e);
  // Exact solution over dt of D_f_dot = (D - D_f) / tau, e_dot = -k e + D_f, D held:
  //   D_f(t) = D + (D_f0 - D) E_l,  e(t) = e0 E_k + D (1 - E_k) / k + (D_f0 - D) (E_l - E_k) / (k - l),
  // E_k = exp(-k t), E_l = exp(-l t), l = 1 / tau ((E_l - E_k) / (k - l) -> t E_k when k = l).
  const double k = params_.k_v, l = 1.0 / tau_;
  const double E_k = std::exp(-k * dt), E_l = std::exp(-l * dt);
  const double cross = std::abs(k - l) > 1e-9 * l ? (E_l - E_k) / (k - l) : dt * E_k;
  const Eigen::Vector3d D_f0 = state.D_f;
  state.e = state.e * E_k + D * (1.0 - E_k) / k + (D_f0 - D) * cross;
  state.D_f = D + (D_f0 - D) * E_l;
  state.stick = prefilter_.Step(state.stick, stick_I, dt);
}

std::unique_ptr<AvoidanceLaw> MakeCbfCompositeLaw(const LawPlatform& platform,
                                                  const LawParameters& params) {
  CbfCompositeLawParams p;
  p.epsilon = params.Number("epsilon", p.epsilon);
  p.pole_0 = params.Number("pole_0", p.pole_0);
  p.kappa = params.Number("kappa", p.kappa);
  p.gamma = params.Number("gamma", p.gamma);
  p.alpha = params.Number("alpha", p.alpha);
  p.clamp_xy = params.Number("clamp_xy", p.clamp_xy);
  p.clamp_z = params.Number("clamp_z", p.clamp_z);
  p.lp_gain_out = params.Number("lp_gain_out", p.lp_gain_out);
  p.ctrl_freq = params.Number("ctrl_freq", p.ctrl_freq);
  p.obs_to = params.Number("obs_to", p.obs_to);
  p.k_v = params.Number("k_v", p.k_v);
  p.Validate(params.path());
  params.RequireAllUsed();
  return std::make_unique<CbfCompositeLaw>(platform, p);
}

}  // namespace hoverguard
