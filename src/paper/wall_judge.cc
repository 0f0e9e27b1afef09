#include "src/paper/wall_judge.h"

#include <cmath>

namespace hoverguard {

std::unique_ptr<JudgeState> WallJudge::Initial(const RigidBodyState& body) const {
  auto state = std::make_unique<WallJudgeState>();
  state->min_d = wall_.Distance(body.p_I);
  return state;
}

StepVerdict WallJudge::After(JudgeState& state, const StepMotion& step,
                             const RigidBodyState& body) const {
  WallJudgeState& s = static_cast<WallJudgeState&>(state);
  const double d = wall_.Distance(body.p_I);
  if (d < s.min_d) {
    s.min_d = d;
    s.min_d_time = step.t;
  }
  if (!std::isfinite(d) || !body.VelocityInertial().allFinite() || !body.q_IB.coeffs().allFinite()) {
    s.finite = false;
    return StepVerdict::kFailed;
  }
  return StepVerdict::kContinue;
}

}  // namespace hoverguard
