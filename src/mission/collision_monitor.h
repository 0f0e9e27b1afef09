#pragma once
// Ground-truth validation of a run, step by step (FCL through ground_truth.h): whether the
// vehicle's shape touched the world during each dynamics step, and its exact minimum clearance.
//
// Per step p0 -> p1 (the centre's positions at the step's start and end):
//  1. Skip rule (skip_rule.h): the last clearance query at time t_q proved the bounding sphere
//     at least c away from every obstacle. No point of the shape can then touch one before
//     c / v_max, v_max bounding the centre's speed since t_q: the largest of |v| at the step
//     ends plus a_bound dt (the speed cannot grow by more than that within a step). While
//     c > v_max (t - t_q) the step needs no check.
//  2. Otherwise: a clearance query at p1 renews the proof, and the step is checked as a swept
//     volume (GroundTruth::SweptCollide: a capsule of the bounding radius around the segment,
//     which holds every position of the shape along the step, in any orientation; exact for a
//     sphere) plus the exact shape at p1 (GroundTruth::Collide). The swept check catches a thin
//     wall crossed within one step, which both end poses miss.
//  3. Exact minimum clearance: a query is also made whenever the proven lower bound
//     c - v_max (t - t_q) falls below the smallest clearance measured so far, so the reported
//     minimum is a measured value, never a bound. When the last query found nothing within
//     clearance_radius, the next is made once that bound has fallen by 1 m (not every step in
//     open space): a minimum larger than clearance_radius - bounding radius - 1 m may then be
//     missed by up to 1 m; smaller ones are exact.
// Clearance is the bounding sphere's: centre clearance minus BoundingRadius() (exact for the
// default sphere, a lower bound for a capsule).

#include <limits>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "src/mission/mission_config.h"
#include "src/validation/ground_truth.h"

namespace hoverguard {

struct CollisionEvent {
  double time = 0.0;                                   // [s] end of the colliding step
  Eigen::Vector3d p_I = Eigen::Vector3d::Zero();        // vehicle centre at that time
  Eigen::Vector3d contact_I = Eigen::Vector3d::Zero();  // a point of the overlap
  int object_id = -1;
  bool swept_only = false;  // found by the swept volume only (the end pose is clear)
};

struct CollisionMonitorState {
  double proof_clearance = 0.0;   // [m] bounding-sphere clearance at the last query
  double proof_time = 0.0;        // [s] time of that query
  double speed_bound = 0.0;       // [m/s] bound of the centre's speed since then
  bool has_proof = false;
  bool proof_found_obstacle = false;  // the last query found an obstacle within clearance_radius
  double min_clearance = std::numeric_limits<double>::infinity();  // [m] measured
  double min_clearance_time = 0.0;
  Eigen::Vector3d min_clearance_p_I = Eigen::Vector3d::Zero();
  int min_clearance_object = -1;
  long steps = 0, checked_steps = 0, clearance_queries = 0;
};

class CollisionMonitor {
 public:
  // a_bound [m/s^2] > 0 bounds the centre's acceleration (thrust_max / m + g + drag).
  CollisionMonitor(const GroundTruth& truth, const ValidationConfig& config, double a_bound);

  // The clearance at a pose, recorded (also renews the skip proof). Used at the start and
  // whenever the runner wants a measured value (telemetry).
  double Measure(CollisionMonitorState* state, double t, const Eigen::Vector3d& p_I) const;

  // One dynamics step from p0 (speed v0) to p1, q1 (speed v1) ending at time t, dt long.
  // Returns true and fills *event when the shape touched an obstacle during the step.
  bool CheckStep(CollisionMonitorState* state, double t, double dt, const Eigen::Vector3d& p0_I,
                 double v0, const Eigen::Vector3d& p1_I, const Eigen::Quaterniond& q1_IB,
                 double v1, CollisionEvent* event) const;

  const ValidationConfig& config() const { return config_; }

 private:
  const GroundTruth& truth_;
  ValidationConfig config_;
  double a_bound_;
  double bounding_radius_;
};

}  // namespace hoverguard
