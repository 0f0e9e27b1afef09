#include "src/mission/collision_monitor.h"

#include <algorithm>
#include <stdexcept>

#include "control/parameter_checks.h"
#include "src/validation/skip_rule.h"

namespace hoverguard {
namespace {

constexpr double kOpenRequery = 1.0;  // [m], see step 3 in collision_monitor.h

}  // namespace

CollisionMonitor::CollisionMonitor(const GroundTruth& truth, const ValidationConfig& config,
                                   double a_bound)
    : truth_(truth), config_(config), a_bound_(a_bound) {
  config_.Validate("validation");
  RequirePositive("collision_monitor.a_bound", a_bound);
  bounding_radius_ = config_.shape.BoundingRadius();
}

double CollisionMonitor::Measure(CollisionMonitorState* state, double t,
                                 const Eigen::Vector3d& p_I) const {
  const ClearanceResult result = truth_.Clearance(p_I, config_.clearance_radius);
  ++state->clearance_queries;
  const double clearance = result.clearance_bound - bounding_radius_;
  state->proof_clearance = clearance;
  state->proof_time = t;
  state->speed_bound = 0.0;
  state->has_proof = true;
  state->proof_found_obstacle = result.nearest_object_id >= 0;
  // Only a clearance measured against an obstacle is a value; "nothing within the radius" is not.
  if (result.nearest_object_id >= 0 && clearance < state->min_clearance) {
    state->min_clearance = clearance;
    state->min_clearance_time = t;
    state->min_clearance_p_I = p_I;
    state->min_clearance_object = result.nearest_object_id;
  }
  return clearance;
}

bool CollisionMonitor::CheckStep(CollisionMonitorState* state, double t, double dt,
                                 const Eigen::Vector3d& p0_I, double v0,
                                 const Eigen::Vector3d& p1_I, const Eigen::Quaterniond& q1_IB,
                                 double v1, CollisionEvent* event) const {
  ++state->steps;
  state->speed_bound = std::max(state->speed_bound, std::max(v0, v1) + a_bound_ * dt);
  if (config_.skip_rule && state->has_proof) {
    const double elapsed = t - state->proof_time;
    const bool provably_clear =
        CanSkipCollisionCheck(state->proof_clearance, state->speed_bound, elapsed);
    const double lower_bound = state->proof_clearance - state->speed_bound * elapsed;
    // Nothing within clearance_radius at the last query: no new minimum can be near yet; look
    // again once the vehicle may have come kOpenRequery closer (not every step in open space).
    const double candidate =
        state->proof_found_obstacle ? state->min_clearance : state->proof_clearance - kOpenRequery;
    if (provably_clear && lower_bound >= std::min(state->min_clearance, candidate)) return false;
    if (provably_clear) {  // no contact possible, but the minimum clearance may be here
      Measure(state, t, p1_I);
      return false;
    }
  }
  ++state->checked_steps;
  Measure(state, t, p1_I);
  const CollisionCheck at_end = truth_.Collide(config_.shape, p1_I, q1_IB);
  CollisionCheck swept;
  if (!at_end.collides && config_.swept) swept = truth_.SweptCollide(config_.shape, p0_I, p1_I);
  const CollisionCheck& hit = at_end.collides ? at_end : swept;
  if (!hit.collides) return false;
  event->time = t;
  event->p_I = p1_I;
  event->object_id = hit.FirstObjectId();
  event->contact_I = hit.contacts.front().point_I;
  event->swept_only = !at_end.collides;
  return true;
}

}  // namespace hoverguard
