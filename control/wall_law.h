#pragma once
// The single-wall avoidance law of Section V ("wall", control/avoidance_law.h): one sigma filter
// (eq. (15), (16) or the static mode, control/sigma_filter.h) on one plane, the nearest of the
// last delivery, sensed while d < detection_range; the stick goes straight to the joystick
// prefilter (control/reference_filter.h), and
//   x_dot_r = x_dot_xi + sigma n0                                          (eq. (10))
// with sigma's derivatives (ModifyReference). The measurement is the paper's, exact: d = <x, n0>
// - c, d_dot = <x_dot, n0> (when measure_d_dot), d_ddot = <x_ddot, n0> (when measure_d_ddot),
// phi_perp = -d_dot / d. Before a plane is delivered x_dot_r = x_dot_xi.

#include <memory>
#include <string>

#include "control/avoidance_law.h"
#include "control/chi_function.h"
#include "control/reference_filter.h"
#include "control/sigma_filter.h"

namespace hoverguard {

struct WallLawParams {
  SigmaFilterParams sigma;
  PiecewiseChi::Params chi;
  double detection_range = 10.0;  // [m] > 0: the plane is sensed while d < this
  bool measure_d_dot = true;      // H.1: d_dot known (false: Simulation 2)
  bool measure_d_ddot = true;     // d_ddot known (static mode only)
  void Validate(const std::string& path) const;
};

struct WallLawState : AvoidanceLawState {
  ReferenceFilterState prefilter;  // x_dot_xi (rest at the start)
  SigmaState sigma;
  bool has_wall = false;
  Plane wall;
  std::unique_ptr<AvoidanceLawState> Clone() const override {
    return std::make_unique<WallLawState>(*this);
  }
};

class WallLaw : public AvoidanceLaw {
 public:
  WallLaw(const WallLawParams& params, const LawPlatform& platform);  // validates, path "wall"

  std::string name() const override { return "wall"; }
  LawNeeds needs() const override { return {true, false}; }
  std::unique_ptr<AvoidanceLawState> Initial(const LawVehicleState& vehicle) const override;
  void Deliver(AvoidanceLawState& state, const PerceivedObstacles& obstacles,
               const LawVehicleState& vehicle) const override;
  LawOutput Evaluate(const AvoidanceLawState& state, const Eigen::Vector3d& stick_I,
                     const LawVehicleState& vehicle) const override;
  void Step(AvoidanceLawState& state, const Eigen::Vector3d& stick_I, const LawVehicleState& vehicle,
            const LawOutput& output, double dt) const override;

  // What Evaluate() gives the filter, and the filter's output (for a trace; state has a wall).
  SigmaMeasurement Measure(const WallLawState& state, const LawVehicleState& vehicle) const;
  SigmaOutput Sigma(const WallLawState& state, const LawVehicleState& vehicle) const;

 private:
  WallLawParams params_;
  SigmaFilter filter_;
  ReferenceFilter prefilter_;
};

}  // namespace hoverguard
