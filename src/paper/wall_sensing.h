#pragma once
// Section V's fixed wall as the loop's Perception (src/loop/perception.h): every update is the
// one plane, whatever the pose (the single-wall law, control/wall_law.h, decides when it is
// sensed: d < detection_range). No state, no returns.

#include "control/plane.h"
#include "src/loop/perception.h"

namespace hoverguard {

class WallSensing : public Perception {
 public:
  explicit WallSensing(const Plane& wall) : wall_(wall) {}
  std::string name() const override { return "wall"; }
  bool CanDeliverReturns() const override { return false; }
  std::unique_ptr<PerceptionState> Initial() const override;
  PerceptionUpdate Update(PerceptionState& state, double t, const Eigen::Vector3d& p_I,
                          const Eigen::Quaterniond& q_IB) const override;

 private:
  Plane wall_;
};

}  // namespace hoverguard
