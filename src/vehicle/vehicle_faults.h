#pragma once
// Injected vehicle faults (the mission file's `faults:`, src/faults/fault_config.h): wind gusts
// added to the mission's constant wind, and thrust losses that lower the actuators' largest
// thrust, each over an interval of time. Plain data and pure functions of time: the closed loop
// (src/loop/closed_loop.h) asks them at every dynamics step and control tick, so they need no
// state of their own (docs/ARCHITECTURE.md, "one loop, three seams").
//
// An interval [start_s, start_s + duration_s) contains t when start_s <= t + 1e-9 and
// t + 1e-9 < start_s + duration_s: dynamics times t = k dt carry rounding, and a fault from
// 10 s for 1.5 s acts on exactly the steps 10.000, ..., 11.499 at dt = 1 ms.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "src/vehicle/vehicle_params.h"

namespace hoverguard {

bool FaultIntervalContains(double start_s, double duration_s, double t);

enum class GustShape {
  kStep,            // the full wind_I over the whole interval
  kOneMinusCosine,  // wind_I (1 - cos(2 pi (t - start) / duration)) / 2: the discrete gust of
                    // aircraft load standards, peak wind_I at mid-interval, zero at both ends
};
const char* GustShapeName(GustShape shape);  // "step", "one_minus_cosine"

struct WindGust {
  double start_s = 0.0;     // [s] >= 0
  double duration_s = 1.0;  // [s] > 0
  Eigen::Vector3d wind_I =
      Eigen::Vector3d::Zero();  // [m/s] NED, finite: added to the mission's wind
  GustShape shape = GustShape::kStep;
  Eigen::Vector3d At(double t) const;  // [m/s] the added wind at t (zero outside the interval)
};

struct ThrustLoss {
  double start_s = 0.0;     // [s] >= 0
  double duration_s = 1.0;  // [s] > 0
  double fraction = 0.0;    // in [0, 1): limits.thrust_max is (1 - fraction) of its value
};

struct VehicleFaults {
  std::vector<WindGust> gusts;
  std::vector<ThrustLoss> thrust_losses;

  bool empty() const { return gusts.empty() && thrust_losses.empty(); }
  // [m/s] base_I plus every gust's At(t).
  Eigen::Vector3d Wind(const Eigen::Vector3d& base_I, double t) const;
  // base with thrust_max multiplied by (1 - fraction) of every loss active at t.
  ActuatorLimits Limits(const ActuatorLimits& base, double t) const;
  // [m/s] the sum of the gusts' |wind_I|: |Wind(base, t)| <= |base| + this at every t.
  double MaxGustSpeed() const;
  // Throws std::invalid_argument naming "<path>.gusts[i].<field>" (bad times, non-finite wind,
  // fraction outside [0, 1)), or a loss with `limits` off, or one that puts thrust_max below
  // thrust_min.
  void Validate(const std::string& path, const ActuatorLimits& limits) const;
};

}  // namespace hoverguard
