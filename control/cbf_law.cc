#include "control/cbf_law.h"

#include <cmath>

#include <Eigen/Core>

#include "control/parameter_checks.h"

namespace hoverguard {

void CbfLawParams::Validate(const std::string& path) const {
  RequirePositive(path + ".d_s", d_s);
  RequirePositive(path + ".alpha", alpha);
  RequirePositive(path + ".v_max", v_max);
}

CbfLaw::CbfLaw(const LawPlatform& platform, const CbfLawParams& params)
    : platform_(platform), params_(params), prefilter_(platform.prefilter) {
  params_.Validate("avoidance.cbf");
}

std::unique_ptr<AvoidanceLawState> CbfLaw::Initial(const LawVehicleState& vehicle) const {
  auto state = std::make_unique<CbfLawState>();
  state->reference.v = vehicle.xdot_I;
  state->stick.v = vehicle.xdot_I;
  return state;
}

void CbfLaw::Deliver(AvoidanceLawState& state, const PerceivedObstacles& obstacles,
                     const LawVehicleState&) const {
  static_cast<CbfLawState&>(state).planes = obstacles.planes;
}

CbfSolution CbfLaw::Solve(const std::vector<Plane>& planes, const Eigen::Vector3d& p_I,
                          const Eigen::Vector3d& u_nom) const {
  const int m = static_cast<int>(planes.size());
  // Rows 0..m-1: n_i^T u >= -alpha (d_i - d_s); rows m..m+5: the box +-u_j >= -v_max.
  Eigen::MatrixXd A(m + 6, 3);
  Eigen::VectorXd b(m + 6);
  for (int i = 0; i < m; ++i) {
    A.row(i) = planes[i].n_I.transpose();
    b(i) = -params_.alpha * (planes[i].Distance(p_I) - params_.d_s);
  }
  for (int j = 0; j < 3; ++j) {
    A.row(m + 2 * j) = Eigen::RowVector3d::Unit(j);
    A.row(m + 2 * j + 1) = -Eigen::RowVector3d::Unit(j);
    b(m + 2 * j) = b(m + 2 * j + 1) = -params_.v_max;
  }
  CbfSolution out;
  SmallQpResult qp = SolveProjectionQp(A, b, u_nom);
  out.status = qp.status;
  if (qp.status == SmallQpStatus::kInfeasible) {
    // The least-violation fallback in (u, tau), tau = sqrt(kSlackWeight) t: plane rows
    // n_i^T u + tau / sqrt(w) >= b_i, the box unchanged, tau >= 0.
    const double root_w = std::sqrt(kSlackWeight);
    Eigen::MatrixXd A4 = Eigen::MatrixXd::Zero(m + 7, 4);
    Eigen::VectorXd b4(m + 7);
    A4.topLeftCorner(m + 6, 3) = A;
    A4.block(0, 3, m, 1).setConstant(1.0 / root_w);
    b4.head(m + 6) = b;
    A4(m + 6, 3) = 1.0;
    b4(m + 6) = 0.0;
    Eigen::Vector4d x0;
    x0 << u_nom, 0.0;
    qp = SolveProjectionQp(A4, b4, x0);
    out.slack = qp.x(3) / root_w;
  }
  out.u = qp.x.head<3>();
  for (int k = 0; k < qp.active_count; ++k) {
    if (qp.active[k] >= m) continue;  // a box row (or the fallback's tau >= 0)
    ++out.active_planes;
    if (qp.multiplier[k] > out.sigma_max) {
      out.sigma_max = qp.multiplier[k];
      out.sigma_max_plane = planes[qp.active[k]].id;
    }
  }
  return out;
}

LawOutput CbfLaw::Evaluate(const AvoidanceLawState& state_base, const Eigen::Vector3d& stick_I,
                           const LawVehicleState& vehicle) const {
  const auto& state = static_cast<const CbfLawState&>(state_base);
  const CbfSolution solution = Solve(state.planes, vehicle.p_I, stick_I);
  LawOutput out;
  out.reference = ReferenceFilter::Output(state.reference);
  out.limited_I = solution.u;
  out.correction_I = state.reference.v - state.stick.v;
  out.sigma_max = solution.sigma_max;
  out.sigma_max_plane = solution.sigma_max_plane;
  out.planes = static_cast<int>(state.planes.size());
  out.intervening = (solution.u - stick_I).norm() > 0.05;
  return out;
}

void CbfLaw::Step(AvoidanceLawState& state_base, const Eigen::Vector3d& stick_I,
                  const LawVehicleState&, const LawOutput& output, double dt) const {
  auto& state = static_cast<CbfLawState&>(state_base);
  state.reference = prefilter_.Step(state.reference, output.limited_I, dt);  // u* from Evaluate
  state.stick = prefilter_.Step(state.stick, stick_I, dt);
}

std::unique_ptr<AvoidanceLaw> MakeCbfLaw(const LawPlatform& platform, const LawParameters& params) {
  CbfLawParams p;
  p.d_s = params.Number("d_s", platform.vehicle_radius + CbfLawParams::kDefaultMargin);
  p.alpha = params.Number("alpha", p.alpha);
  p.v_max = params.Number("v_max", p.v_max);
  p.Validate(params.path());
  params.RequireAllUsed();
  return std::make_unique<CbfLaw>(platform, p);
}

}  // namespace hoverguard
