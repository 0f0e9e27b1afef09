#include "control/ac_avoid_law.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "control/parameter_checks.h"

namespace hoverguard {
namespace {

constexpr double kAvoidAccelCmssMax = 100.0;  // [cm/s^2] AC_AVOID_ACCEL_CMSS_MAX

// World NED [m/s] <-> ArduPilot's NEU [cm/s].
Eigen::Vector3d ToNeuCm(const Eigen::Vector3d& v) { return {100.0 * v.x(), 100.0 * v.y(), -100.0 * v.z()}; }
Eigen::Vector3d FromNeuCm(const Eigen::Vector3d& v) { return {0.01 * v.x(), 0.01 * v.y(), -0.01 * v.z()}; }

}  // namespace

double YawOf(const Eigen::Quaterniond& q) {
  return std::atan2(2.0 * (q.w() * q.z() + q.x() * q.y()), 1.0 - 2.0 * (q.y() * q.y() + q.z() * q.z()));
}

void AcAvoidLaw::Params::Validate(const std::string& path) const {
  RequirePositive(path + ".avoid_margin", avoid_margin);
  if (avoid_behave != 0) {
    throw std::invalid_argument(path + ".avoid_behave = " + std::to_string(avoid_behave) +
                                ": only 0 (slide, Copter's default) is implemented");
  }
  RequireNonNegative(path + ".avoid_backup_spd", avoid_backup_spd);
  RequireNonNegative(path + ".avoid_backup_dz", avoid_backup_dz);
  RequireNonNegative(path + ".avoid_backz_spd", avoid_backz_spd);
  RequireNonNegative(path + ".avoid_accel_max", avoid_accel_max);
  RequireNonNegative(path + ".psc_ne_pos_p", psc_ne_pos_p);
  RequireNonNegative(path + ".psc_d_pos_p", psc_d_pos_p);
  RequirePositive(path + ".loit_acc_max", loit_acc_max);
  RequirePositive(path + ".pilot_accel_z", pilot_accel_z);
  RequireNonNegative(path + ".prx_filt", prx_filt);
}

AcAvoidLaw::AcAvoidLaw(const LawPlatform& platform, const Params& params)
    : platform_(platform), params_(params), filter_(platform.prefilter) {
  params_.Validate("avoidance.ac_avoid");
  RequirePositive("platform.dt_control", platform.dt_control);
  settings_.kP = params_.psc_ne_pos_p;
  settings_.accel_cmss = std::min(params_.loit_acc_max, kAvoidAccelCmssMax);
  settings_.kP_z = params_.psc_d_pos_p;
  settings_.accel_z_cmss = params_.pilot_accel_z;
  settings_.margin_cm = 100.0 * params_.avoid_margin;
  settings_.backup_deadzone_cm = 100.0 * params_.avoid_backup_dz;
  settings_.backup_speed_xy_cms = 100.0 * params_.avoid_backup_spd;
  settings_.backup_speed_z_cms = 100.0 * params_.avoid_backz_spd;
  settings_.accel_max_cmss = 100.0 * params_.avoid_accel_max;
  settings_.dt = platform.dt_control;
}

std::unique_ptr<AvoidanceLawState> AcAvoidLaw::Initial(const LawVehicleState& vehicle) const {
  auto state = std::make_unique<State>();
  state->filter.v = vehicle.xdot_I;
  state->stick_filter.v = vehicle.xdot_I;
  return state;
}

void AcAvoidLaw::Deliver(AvoidanceLawState& state, const PerceivedObstacles& obstacles,
                         const LawVehicleState& vehicle) const {
  State& s = static_cast<State&>(state);
  // AP_Proximity::update(): the driver pushes its scan, then the faces' timeout is checked.
  if (obstacles.returns.valid) {
    ac_avoid::PushScan(s.boundary, obstacles.returns.points_L, YawOf(vehicle.q_IB), vehicle.t,
                       params_.prx_filt);
  }
  ac_avoid::CheckFaceTimeout(s.boundary, vehicle.t);
}

Eigen::Vector3d AcAvoidLaw::Limited(const State& s, const Eigen::Vector3d& stick_I,
                                    const LawVehicleState& vehicle,
                                    ac_avoid::AdjustResult* result) const {
  *result = ac_avoid::AdjustVelocity(settings_, s.boundary, YawOf(vehicle.q_IB), ToNeuCm(stick_I),
                                     s.accel, vehicle.t);
  return FromNeuCm(result->velocity_cms);
}

LawOutput AcAvoidLaw::Evaluate(const AvoidanceLawState& state, const Eigen::Vector3d& stick_I,
                               const LawVehicleState& vehicle) const {
  const State& s = static_cast<const State&>(state);
  ac_avoid::AdjustResult adjust;
  LawOutput out;
  out.limited_I = Limited(s, stick_I, vehicle, &adjust);
  out.reference = ReferenceFilter::Output(s.filter);
  out.correction_I = s.filter.v - s.stick_filter.v;
  out.sigma_max = 0.01 * adjust.proximity.largest_cut_cms;
  out.sigma_max_plane = adjust.proximity.largest_cut_obstacle;
  out.planes = adjust.proximity.obstacles;
  out.intervening = (out.limited_I - stick_I).norm() > 0.05;
  return out;
}

void AcAvoidLaw::Step(AvoidanceLawState& state, const Eigen::Vector3d& stick_I,
                      const LawVehicleState& vehicle, const LawOutput& /*output*/, double dt) const {
  State& s = static_cast<State&>(state);
  ac_avoid::AdjustResult adjust;
  const Eigen::Vector3d limited = Limited(s, stick_I, vehicle, &adjust);  // what Evaluate gave
  s.accel = adjust.next;
  s.filter = filter_.Step(s.filter, limited, dt);
  s.stick_filter = filter_.Step(s.stick_filter, stick_I, dt);
  ac_avoid::CheckFaceTimeout(s.boundary, vehicle.t + dt);  // AP_Proximity::update at loop rate
}

std::unique_ptr<AvoidanceLaw> MakeAcAvoidLaw(const LawPlatform& platform, const LawParameters& params) {
  AcAvoidLaw::Params p;
  p.avoid_margin = params.Number("avoid_margin", p.avoid_margin);
  const double behave = params.Number("avoid_behave", p.avoid_behave);
  if (behave != 0.0) {
    throw std::invalid_argument(params.path() + ".avoid_behave = " + FormatValue(behave) +
                                ": only 0 (slide, Copter's default) is implemented");
  }
  p.avoid_backup_spd = params.Number("avoid_backup_spd", p.avoid_backup_spd);
  p.avoid_backup_dz = params.Number("avoid_backup_dz", p.avoid_backup_dz);
  p.avoid_backz_spd = params.Number("avoid_backz_spd", p.avoid_backz_spd);
  p.avoid_accel_max = params.Number("avoid_accel_max", p.avoid_accel_max);
  p.psc_ne_pos_p = params.Number("psc_ne_pos_p", p.psc_ne_pos_p);
  p.psc_d_pos_p = params.Number("psc_d_pos_p", p.psc_d_pos_p);
  p.loit_acc_max = params.Number("loit_acc_max", p.loit_acc_max);
  p.pilot_accel_z = params.Number("pilot_accel_z", p.pilot_accel_z);
  p.prx_filt = params.Number("prx_filt", p.prx_filt);
  p.Validate(params.path());
  params.RequireAllUsed();
  return std::make_unique<AcAvoidLaw>(platform, p);
}

}  // namespace hoverguard
