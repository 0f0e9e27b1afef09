#include "src/report/replay_recorder.h"

#include <algorithm>
#include <cmath>

#include "control/hua_law.h"
#include "sensing/lidar.h"

namespace hoverguard {

void ReplayRecorder::OnPerception(const PerceptionEvent& event) {
  ReplayScan scan;
  scan.t = event.t;
  scan.origin_I = event.body.p_I;
  returns_.clear();
  if (event.scan != nullptr) {
    scan.origin_I = event.scan->T_IS.translation();
    event.scan->CopyReturnPoints(false, &returns_);
  } else if (event.update.returns.valid) {
    scan.origin_I = event.update.returns.origin_I;
    returns_ = event.update.returns.points_L;
  }
  scan.returns_total = returns_.size();
  if (max_points_ > 0 && !returns_.empty()) {
    const std::size_t step = (returns_.size() + max_points_ - 1) / max_points_;
    scan.points_L.reserve(returns_.size() / step + 1);
    for (std::size_t i = 0; i < returns_.size(); i += step) scan.points_L.push_back(returns_[i]);
  }
  const auto& planes = event.update.planes;
  scan.planes.reserve(planes.size());
  for (std::size_t i = 0; i < planes.size(); ++i) {
    ReplayPlane plane;
    plane.id = planes[i].id;
    plane.n_I = planes[i].n_I;
    plane.c = planes[i].c;
    // Without an estimated contact, the foot of the perpendicular from the vehicle.
    plane.contact_I = i < event.update.contacts_I.size()
                          ? event.update.contacts_I[i]
                          : event.body.p_I - planes[i].Distance(event.body.p_I) * planes[i].n_I;
    scan.planes.push_back(plane);
  }
  out_->scans.push_back(std::move(scan));
}

void ReplayRecorder::OnLog(const ControlTick& tick) {
  ReplayFrame frame;
  frame.t = tick.t;
  frame.p_I = tick.body.p_I;
  const Eigen::Quaterniond& q = tick.body.q_IB;
  frame.q_IB = Eigen::Vector4d(q.w(), q.x(), q.y(), q.z());
  frame.v_I = tick.vehicle.xdot_I;
  frame.stick_I = tick.stick_I;
  frame.xdot_r_I = tick.law_output.reference.xdot;
  frame.clearance = tick.measured.clearance;
  frame.nearest_id = tick.measured.nearest_id;
  frame.ground_clearance = tick.measured.ground;
  frame.obstacle_clearance = tick.measured.obstacle;
  frame.thrust = tick.applied.thrust;
  const double cos_tilt = std::clamp(q.toRotationMatrix()(2, 2), -1.0, 1.0);  // <R e3, e3>
  frame.tilt_deg = std::acos(cos_tilt) * 180.0 / M_PI;
  frame.sigma_sum = tick.law_output.correction_I.norm();
  frame.intervening = tick.law_output.intervening;
  if (const auto* hua = dynamic_cast<const HuaLawState*>(&tick.law_state)) {
    for (const PlaneSigmaState& entry : hua->avoidance.planes) {
      if (entry.sigma.sigma > 0.0) frame.sigma.emplace_back(entry.plane.id, entry.sigma.sigma);
    }
  }
  out_->frames.push_back(std::move(frame));
}

}  // namespace hoverguard
