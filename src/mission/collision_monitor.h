#pragma once
// Ground-truth validation of a run, step by step (ground_truth.h): whether the vehicle's shape
// touched the world during each dynamics step, how long it stayed in contact, and its minimum
// clearance.
//
// Per step p0 -> p1 (the centre's positions at the step's start and end):
//  1. The step's path lies within delta = A dt^2 / 8 of its chord, A the step's acceleration
//     bound from the thrust actually applied, the air speed at the step's start and the drag
//     model (skip_rule.h: exact for any thrust, wind and speed, limits on or off).
//  2. Skip rule (skip_rule.h): the last clearance query, at p_q, proved the bounding sphere at
//     least c clear. While max(|p0 - p_q|, |p1 - p_q|) + delta < c the step cannot touch
//     anything and needs no check (exact: no speed bound is involved).
//  3. Otherwise a clearance query at p1 renews the proof; if the step is still not provably
//     clear, it is checked: the exact shape at p1 (GroundTruth::Collide), and the swept volume
//     (GroundTruth::SweptCollide: a capsule of the bounding radius + delta around the chord,
//     which holds every position of the shape along the step, in any orientation; exact for a
//     sphere, up to delta; a capsule vehicle's is tested from its end attitude and the angle
//     the body can turn through in the step, skip_rule.h (d), conservative by
//     (length / 2) theta + 1 mm beyond delta instead of length / 2). The swept check catches a
//     thin wall crossed within one step.
//  4. Minimum clearance: a query is also made whenever the proven lower bound c - |p1 - p_q|
//     falls below the smallest clearance measured so far, so the reported minimum is the
//     minimum over step ends (and the start), up to rounding, for every minimum below
//     clearance_radius - bounding radius - 1 m. When the last query found nothing within
//     clearance_radius, the next is made once the bound has fallen by 1 m (not every step in
//     open space): a larger minimum may be missed by up to 1 m, and "nothing near" stays +inf.
//     Between step ends the true clearance may dip below the sampled one by up to half the
//     step's length (v dt / 2: 5 mm at 10 m/s and 1 kHz).
//  5. At a contact the clearance is measured at the contact, so the recorded minimum is <= 0:
//     at the end pose (<= 0 by the query at p1), or, for a swept-only contact, at the chord's
//     point nearest the surface: its distance to the surface minus the radius the swept check
//     tested (the bounding radius and delta for a sphere).
//     With stop_on_collision false the run flies on and the monitor keeps counting colliding
//     steps, contact episodes (runs of consecutive colliding steps) and contact time.
// Clearance is the shape's own: centre distance minus the radius for a sphere (exact); for a
// capsule, its segment's distance minus its radius (GroundTruth::ShapeClearance), measured when
// the bounding sphere's lower bound could be a new minimum. Negative only inside a sheet's solid
// or a trusted closed component, or at a contact.

#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "src/loop/run_judge.h"
#include "src/mission/mission_config.h"
#include "src/validation/ground_truth.h"
#include "src/validation/skip_rule.h"
#include "src/vehicle/vehicle_params.h"

namespace hoverguard {

struct CollisionEvent {
  double time = 0.0;                                   // [s] end of the colliding step
  Eigen::Vector3d p_I = Eigen::Vector3d::Zero();        // vehicle centre at that time
  Eigen::Vector3d contact_I = Eigen::Vector3d::Zero();  // a surface point of the overlap
  int object_id = -1;
  bool swept_only = false;  // found by the swept volume only (the end pose is clear)
  bool inside = false;      // no surface touched: the shape is inside a proven solid
};

// StepMotion, one dynamics step as the loop knows it: src/loop/run_judge.h.

struct CollisionMonitorState {
  double proof_clearance = 0.0;   // [m] bounding-sphere clearance at the last query
  Eigen::Vector3d proof_p_I = Eigen::Vector3d::Zero();  // where that query was made
  bool has_proof = false;
  bool proof_found_obstacle = false;  // the last query found an obstacle within clearance_radius
  double min_clearance = std::numeric_limits<double>::infinity();  // [m] measured, see above
  double min_clearance_time = 0.0;
  Eigen::Vector3d min_clearance_p_I = Eigen::Vector3d::Zero();
  int min_clearance_object = -1;
  long steps = 0, checked_steps = 0, clearance_queries = 0;
  // Contacts (all of them, also after the first when the run flies on).
  long colliding_steps = 0;     // steps whose check found a contact
  long contact_episodes = 0;    // runs of consecutive colliding steps
  double contact_time = 0.0;    // [s] colliding_steps' total length
  bool in_contact = false;      // the last step collided
  double max_acceleration_bound = 0.0;  // [m/s^2] largest step bound A seen (skip_rule.h)
};

class CollisionMonitor {
 public:
  // The acceleration bound is built from the vehicle (mass, gravity, aero) and the constant
  // wind [m/s] (plus each step's StepMotion::gust_I: injected gusts). Throws
  // std::invalid_argument for an invalid config, vehicle or wind.
  CollisionMonitor(const GroundTruth& truth, const ValidationConfig& config, const VehicleParams& vehicle,
                   const Eigen::Vector3d& wind_I);

  // The shape's clearance at a pose, recorded (also renews the skip proof). Used at the start and
  // whenever the runner wants a measured value (telemetry). With `log` not null, the same query's
  // obstacles also give (no second query) the object the clearance is measured to, and the
  // bounding sphere's clearance to the ground (kGroundPlane, kHeightfield) and to the nearest
  // other object apart, each NaN (id -1) when none is within clearance_radius.
  double Measure(CollisionMonitorState* state, double t, const Eigen::Vector3d& p_I,
                 const Eigen::Quaterniond& q_IB, LogClearance* log = nullptr) const;

  // One dynamics step. Returns true and fills *event when the shape touched an obstacle during
  // it (every such step, not only the first).
  bool CheckStep(CollisionMonitorState* state, const StepMotion& step, CollisionEvent* event) const;

  // The step's acceleration bound A [m/s^2] (skip_rule.h (a), (b)).
  double AccelerationBound(const StepMotion& step) const;

  const ValidationConfig& config() const { return config_; }

 private:
  void Record(CollisionMonitorState* state, double clearance, double t, const Eigen::Vector3d& p_I,
              int object) const;
  bool Finish(CollisionMonitorState* state, double dt, bool contact) const;

  const GroundTruth& truth_;
  ValidationConfig config_;
  AccelerationBoundModel model_;
  Eigen::Vector3d wind_I_;
  double bounding_radius_;
  bool capsule_ = false;             // a capsule of length > 0: its swept check uses its attitude
  Eigen::Vector3d inertia_;          // [kg m^2] for the step's rotation bound (skip_rule.h (d))
  std::vector<char> ground_;         // per object id: a ground or heightfield sheet
};

}  // namespace hoverguard
