#include "src/mission/collision_monitor.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "control/parameter_checks.h"

namespace hoverguard {
namespace {

constexpr double kOpenRequery = 1.0;  // [m], see step 4 in collision_monitor.h

}  // namespace

CollisionMonitor::CollisionMonitor(const GroundTruth& truth, const ValidationConfig& config,
                                   const VehicleParams& vehicle, const Eigen::Vector3d& wind_I)
    : truth_(truth), config_(config), wind_I_(wind_I) {
  config_.Validate("validation");
  vehicle.Validate("vehicle");
  if (!wind_I.allFinite()) throw std::invalid_argument("wind_I: must be finite");
  model_.mass = vehicle.mass;
  model_.gravity = vehicle.gravity;
  model_.body_drag = 0.5 * vehicle.aero.air_density * vehicle.aero.drag_area;
  model_.ram_drag = vehicle.aero.ram_drag;
  model_.Validate();
  bounding_radius_ = config_.shape.BoundingRadius();
  capsule_ = config_.shape.kind == VehicleShapeKind::kCapsule && config_.shape.length > 0.0;
  inertia_ = vehicle.inertia_diagonal;
  for (const ObjectTopology& object : truth.Topology()) {
    ground_.push_back(object.kind == ObjectKind::kGroundPlane || object.kind == ObjectKind::kHeightfield);
  }
}

void CollisionMonitor::Record(CollisionMonitorState* state, double clearance, double t,
                              const Eigen::Vector3d& p_I, int object) const {
  if (clearance < state->min_clearance) {
    state->min_clearance = clearance;
    state->min_clearance_time = t;
    state->min_clearance_p_I = p_I;
    state->min_clearance_object = object;
  }
}

double CollisionMonitor::Measure(CollisionMonitorState* state, double t, const Eigen::Vector3d& p_I,
                                 const Eigen::Quaterniond& q_IB, LogClearance* log) const {
  // The nearest obstacle, and with `log` the nearest of each class (ground, other) apart.
  const ClearanceResult result =
      truth_.NearestClearance(p_I, config_.clearance_radius, log != nullptr ? &ground_ : nullptr);
  ++state->clearance_queries;
  const double bound = result.clearance_bound - bounding_radius_;
  if (log != nullptr) {
    *log = LogClearance{};
    log->nearest_id = result.nearest_object_id;
    for (const ObstacleClearance& o : result.obstacles) {  // by increasing signed distance
      const bool ground = ground_.at(static_cast<std::size_t>(o.object_id)) != 0;
      double& d = ground ? log->ground : log->obstacle;
      if (!std::isnan(d)) continue;
      d = o.signed_distance - bounding_radius_;
      if (!ground) log->obstacle_id = o.object_id;
      if (!std::isnan(log->ground) && !std::isnan(log->obstacle)) break;
    }
  }
  state->proof_clearance = bound;
  state->proof_p_I = p_I;
  state->has_proof = true;
  state->proof_found_obstacle = result.nearest_object_id >= 0;
  // Only a clearance measured against an obstacle is a value; "nothing within the radius" is not.
  if (result.nearest_object_id < 0) return bound;
  if (config_.shape.kind == VehicleShapeKind::kSphere || bound >= state->min_clearance) {
    Record(state, bound, t, p_I, result.nearest_object_id);  // a sphere's: exact
    return bound;
  }
  int object = -1;
  const double own = truth_.ShapeClearance(config_.shape, p_I, q_IB, config_.clearance_radius, &object);
  if (object >= 0) Record(state, own, t, p_I, object);
  if (log != nullptr && object >= 0) log->nearest_id = object;
  return object >= 0 ? own : bound;
}

double CollisionMonitor::AccelerationBound(const StepMotion& step) const {
  return StepAccelerationBound(model_, step.thrust, (step.v0_I - wind_I_ - step.gust_I).norm(), step.dt);
}

bool CollisionMonitor::Finish(CollisionMonitorState* state, double dt, bool contact) const {
  if (contact) {
    ++state->colliding_steps;
    state->contact_time += dt;
    if (!state->in_contact) ++state->contact_episodes;
  }
  state->in_contact = contact;
  return contact;
}

bool CollisionMonitor::CheckStep(CollisionMonitorState* state, const StepMotion& step,
                                 CollisionEvent* event) const {
  if (!(std::isfinite(step.dt) && step.dt > 0.0)) RequirePositive("step.dt", step.dt);  // message on failure only
  ++state->steps;
  const double a_bound = AccelerationBound(step);
  state->max_acceleration_bound = std::max(state->max_acceleration_bound, a_bound);
  const double deviation = ChordDeviation(a_bound, step.dt);
  if (config_.skip_rule && state->has_proof &&
      CanSkipStep(state->proof_clearance, state->proof_p_I, step.p0_I, step.p1_I, deviation)) {
    // No contact possible; the minimum clearance may still be here.
    const double lower = ClearanceLowerBound(state->proof_clearance, state->proof_p_I, step.p1_I);
    // Nothing within clearance_radius at the last query: no new minimum can be near yet; look
    // again once the vehicle may have come kOpenRequery closer (not every step in open space).
    const double candidate =
        state->proof_found_obstacle ? state->min_clearance : state->proof_clearance - kOpenRequery;
    if (lower < std::min(state->min_clearance, candidate)) Measure(state, step.t, step.p1_I, step.q1_IB);
    return Finish(state, step.dt, false);
  }
  ++state->checked_steps;
  Measure(state, step.t, step.p1_I, step.q1_IB);
  if (config_.skip_rule && CanSkipStep(state->proof_clearance, state->proof_p_I, step.p0_I, step.p1_I, deviation)) {
    return Finish(state, step.dt, false);  // the renewed proof covers the whole step
  }
  const CollisionCheck at_end = truth_.Collide(config_.shape, step.p1_I, step.q1_IB);
  CollisionCheck swept;
  if (!at_end.collides && config_.swept) {
    const double rotation = capsule_ ? StepRotationBound(inertia_, step.w0_B, step.torque_B, step.dt) : 0.0;
    swept = truth_.SweptCollide(config_.shape, step.p0_I, step.p1_I, step.q1_IB, deviation, rotation);
  }
  const CollisionCheck& hit = at_end.collides ? at_end : swept;
  if (!hit.collides) return Finish(state, step.dt, false);
  const ContactInfo& contact = hit.contacts.front();
  event->time = step.t;
  event->p_I = step.p1_I;
  event->object_id = hit.FirstObjectId();
  event->contact_I = contact.point_I;
  event->swept_only = !at_end.collides;
  event->inside = contact.shape_inside;
  if (event->swept_only) {
    // Measured at the contact: the chord's point nearest the surface (step 5).
    const Eigen::Vector3d chord = step.p1_I - step.p0_I;
    const double s = chord.squaredNorm() > 0.0
                         ? std::clamp((contact.core_point_I - step.p0_I).dot(chord) / chord.squaredNorm(), 0.0, 1.0)
                         : 1.0;
    const double clearance = !capsule_ ? (contact.shape_inside ? -bounding_radius_ - deviation
                                                               : contact.distance - bounding_radius_ - deviation)
                                       : (contact.shape_inside ? -hit.radius : contact.distance - hit.radius);
    Record(state, clearance, step.t - (1.0 - s) * step.dt, contact.core_point_I, contact.object_id);
  } else if (!(state->min_clearance <= 0.0)) {
    // An end-pose contact: the query at p1 (Measure) recorded its clearance, <= 0, unless
    // clearance_radius is below the shape's radius and it saw nothing: measure the shape itself.
    int object = -1;
    const double own = truth_.ShapeClearance(config_.shape, step.p1_I, step.q1_IB, config_.clearance_radius, &object);
    if (object >= 0) Record(state, own, step.t, step.p1_I, object);
  }
  return Finish(state, step.dt, true);
}

}  // namespace hoverguard
