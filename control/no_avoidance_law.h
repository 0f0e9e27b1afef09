#pragma once
// The "none" avoidance law (control/avoidance_law.h): no avoidance, the pilot's stick straight
// through the joystick prefilter (control/reference_filter.h) to controller (8):
// x_dot_r = x_dot_xi. Needs nothing from perception; has no parameters.

#include <memory>

#include "control/avoidance_law.h"
#include "control/reference_filter.h"

namespace hoverguard {

struct NoAvoidanceLawState : AvoidanceLawState {
  ReferenceFilterState prefilter;  // rest at the start
  std::unique_ptr<AvoidanceLawState> Clone() const override {
    return std::make_unique<NoAvoidanceLawState>(*this);
  }
};

class NoAvoidanceLaw : public AvoidanceLaw {
 public:
  explicit NoAvoidanceLaw(const LawPlatform& platform);  // validates the prefilter

  std::string name() const override { return "none"; }
  LawNeeds needs() const override { return {}; }
  std::unique_ptr<AvoidanceLawState> Initial(const LawVehicleState& vehicle) const override;
  void Deliver(AvoidanceLawState& state, const PerceivedObstacles& obstacles,
               const LawVehicleState& vehicle) const override;
  LawOutput Evaluate(const AvoidanceLawState& state, const Eigen::Vector3d& stick_I,
                     const LawVehicleState& vehicle) const override;
  void Step(AvoidanceLawState& state, const Eigen::Vector3d& stick_I, const LawVehicleState& vehicle,
            const LawOutput& output, double dt) const override;

 private:
  ReferenceFilter prefilter_;
};

// The registry's factory (src/mission/law_registry.cc): "none" has no parameters.
std::unique_ptr<AvoidanceLaw> MakeNoAvoidanceLaw(const LawPlatform& platform,
                                                 const LawParameters& parameters);

}  // namespace hoverguard
