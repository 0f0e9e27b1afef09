#pragma once
// The avoidance-law seam (docs/ARCHITECTURE.md, "one loop, three seams"): given what perception
// delivered, the vehicle's state and the pilot's stick, a law produces the velocity reference
// controller (8) tracks, with the derivatives it needs (x_dot_r, x_ddot_r, x_r^(3)). The paper's
// multi-plane sigma law with its braking envelope is one implementation ("hua"), the stick
// straight to the controller through the joystick prefilter another ("none"); PX4's and
// ArduPilot's laws and CBF filters are others.
//
// A law is const after construction (its parameters); everything that changes during a flight is
// in its AvoidanceLawState, which the loop owns, copies for a snapshot (Clone) and passes back:
//   Initial(vehicle)                  -> the state at the start of the run;
//   Deliver(state, obstacles, vehicle)   a perception update reaches the law (after its latency);
//   Evaluate(state, stick, vehicle)   -> the reference at this control tick (no state change);
//   Step(state, stick, vehicle, output, dt)  advances the state over the control interval dt with
//                                        the inputs Evaluate() was given.
// Eigen and the standard library only: a law may fly on a vehicle.

#include <map>
#include <utility>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "control/normal_flow.h"
#include "control/perceived_obstacles.h"
#include "control/plane.h"
#include "control/reference_filter.h"
#include "control/reference_modification.h"

namespace hoverguard {

// What a law knows of the vehicle at a control tick (all of it measurable on board).
struct LawVehicleState {
  double t = 0.0;                                        // [s]
  Eigen::Vector3d p_I = Eigen::Vector3d::Zero();         // [m] NED
  Eigen::Vector3d xdot_I = Eigen::Vector3d::Zero();      // [m/s]
  Eigen::Vector3d xddot_I = Eigen::Vector3d::Zero();     // [m/s^2]
  Eigen::Quaterniond q_IB = Eigen::Quaterniond::Identity();
};

// The facts of the vehicle and its sensing a law may build on (derived from the mission by the
// loop, the same for every law).
struct LawPlatform {
  double dt_control = 2e-3;           // [s] the control interval
  ReferenceFilterParams prefilter;    // the joystick prefilter (control/reference_filter.h)
  double max_horizontal_accel = 0.0;  // [m/s^2] sqrt((T_max/m)^2 - g^2) (or with limits off, 2 m g)
  double vehicle_radius = 0.0;        // [m] the collision shape's bounding radius
  double sensing_range = 0.0;         // [m] where planes/returns are known (mission_config.h)
  double perception_period = 0.1;     // [s] between perception updates
  double latency = 0.0;               // [s] of a perception update
};

// What perception must deliver for a law (the loop refuses a law whose needs the perception
// mode cannot meet, before the run).
struct LawNeeds {
  bool planes = false;
  bool returns = false;
  bool normal_flow = false;  // Lemma 2's phi_perp from an optical-flow sensor (control/normal_flow.h)
};

struct LawOutput {
  VelocityReference reference;  // what controller (8) tracks
  // Diagnostics (telemetry and the summary; the loop never acts on them):
  Eigen::Vector3d limited_I = Eigen::Vector3d::Zero();     // the stick after the law's limits
  Eigen::Vector3d correction_I = Eigen::Vector3d::Zero();  // what the law adds to the prefiltered
                                                           // stick (hua: sum_i sigma_i n_i)
  double sigma_max = 0.0;   // [m/s] the largest single correction term (hua: sigma_i)
  int sigma_max_plane = -1; // the plane id it came from, -1 when none
  int planes = 0;           // obstacles the law keeps (hua: tracked planes, present or decaying)
  bool intervening = false; // the law changed the stick this tick (hua: |sum sigma n| > 0.05
                            // m/s or the envelope limiting)
};

// A law's flight state. Clone() copies it whole (snapshot and restore).
class AvoidanceLawState {
 public:
  virtual ~AvoidanceLawState() = default;
  virtual std::unique_ptr<AvoidanceLawState> Clone() const = 0;
};

// The law's own state behind the seam's base; a state of another law is a programming error
// (std::invalid_argument naming the law).
template <typename State>
const State& LawStateAs(const AvoidanceLawState& state, const char* law) {
  const auto* s = dynamic_cast<const State*>(&state);
  if (s == nullptr) throw std::invalid_argument(std::string(law) + ": the state is not its own");
  return *s;
}
template <typename State>
State& LawStateAs(AvoidanceLawState& state, const char* law) {
  auto* s = dynamic_cast<State*>(&state);
  if (s == nullptr) throw std::invalid_argument(std::string(law) + ": the state is not its own");
  return *s;
}

class AvoidanceLaw {
 public:
  virtual ~AvoidanceLaw() = default;
  virtual std::string name() const = 0;  // as in the mission file's avoidance.law
  virtual LawNeeds needs() const = 0;
  virtual std::unique_ptr<AvoidanceLawState> Initial(const LawVehicleState& vehicle) const = 0;
  virtual void Deliver(AvoidanceLawState& state, const PerceivedObstacles& obstacles,
                       const LawVehicleState& vehicle) const = 0;
  virtual LawOutput Evaluate(const AvoidanceLawState& state, const Eigen::Vector3d& stick_I,
                             const LawVehicleState& vehicle) const = 0;
  virtual void Step(AvoidanceLawState& state, const Eigen::Vector3d& stick_I,
                    const LawVehicleState& vehicle, const LawOutput& output, double dt) const = 0;
  // Laws with needs().normal_flow: the planes whose normal flow they want measured now, and the
  // readings (one per plane asked for), given at the control tick before Evaluate.
  virtual std::vector<Plane> FlowPlanes(const AvoidanceLawState&) const { return {}; }
  virtual void DeliverFlow(AvoidanceLawState&, const NormalFlowUpdate&) const {}
};

// A law's own parameters as written in the mission file's `avoidance.<law>:` section (text
// values). Each Get marks the key used; RequireAllUsed() refuses the keys the law did not read,
// so a parameter of another law is an error. Errors name path.key and the value
// (std::invalid_argument).
class LawParameters {
 public:
  LawParameters() = default;
  LawParameters(std::string path, std::map<std::string, std::string> values)
      : path_(std::move(path)), values_(std::move(values)) {}
  double Number(const std::string& key, double default_value) const;
  bool Flag(const std::string& key, bool default_value) const;  // true/false
  const std::string& path() const { return path_; }
  void RequireAllUsed() const;

 private:
  std::string path_;
  std::map<std::string, std::string> values_;
  mutable std::map<std::string, bool> used_;
};

}  // namespace hoverguard
