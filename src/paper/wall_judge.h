#pragma once
// Section V's judge (src/loop/run_judge.h): the distance d to the wall after every dynamics step,
// its minimum and when, and the run's end when the state is no longer finite (d, x_dot or the
// attitude). Never ends a run otherwise: the paper's runs have no goal and no collision check.

#include "control/plane.h"
#include "src/loop/run_judge.h"

namespace hoverguard {

struct WallJudgeState : JudgeState {
  double min_d = 0.0, min_d_time = 0.0;  // over the run, from d(0)
  bool finite = true;                    // every state stayed finite
  std::unique_ptr<JudgeState> Clone() const override {
    return std::make_unique<WallJudgeState>(*this);
  }
};

class WallJudge : public RunJudge {
 public:
  explicit WallJudge(const Plane& wall) : wall_(wall) {}
  std::unique_ptr<JudgeState> Initial(const RigidBodyState& body) const override;
  bool Before(JudgeState&, double, const RigidBodyState&) const override { return false; }
  StepVerdict After(JudgeState& state, const StepMotion& step,
                    const RigidBodyState& body) const override;

 private:
  Plane wall_;
};

}  // namespace hoverguard
