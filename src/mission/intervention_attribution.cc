#include "src/mission/intervention_attribution.h"

namespace hoverguard {

void InterventionAttribution::OnPerception(const PerceptionEvent& event) {
  const auto& planes = event.update.planes;
  for (std::size_t i = 0; i < planes.size(); ++i) {
    Contact& c = contacts_[planes[i].id];
    c.p_I = i < event.update.contacts_I.size()
                ? event.update.contacts_I[i]
                : Eigen::Vector3d(event.body.p_I - planes[i].Distance(event.body.p_I) * planes[i].n_I);
    c.resolved = false;
  }
}

void InterventionAttribution::OnControl(const ControlTick& tick) {
  if (!tick.law_output.intervening) return;
  // No positive correction term: the envelope or the stick clamp alone changed the stick (the
  // law's sigma_max_plane is then only its first plane).
  if (plane_ids_ && !(tick.law_output.sigma_max > 0.0)) {
    ++limits_only_;
    return;
  }
  const auto it = plane_ids_ ? contacts_.find(tick.law_output.sigma_max_plane) : contacts_.end();
  if (it == contacts_.end()) {
    ++unattributed_;
    return;
  }
  Contact& c = it->second;
  if (!c.resolved) {
    c.object_id = c.p_I.allFinite() ? truth_.Clearance(c.p_I, kMatchRadius).nearest_object_id : -1;
    c.resolved = true;
  }
  if (c.object_id < 0) {
    ++unattributed_;
  } else {
    ++by_object_[c.object_id];
  }
}

}  // namespace hoverguard
