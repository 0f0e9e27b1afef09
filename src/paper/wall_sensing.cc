#include "src/paper/wall_sensing.h"

namespace hoverguard {
namespace {

struct NoState : PerceptionState {
  std::unique_ptr<PerceptionState> Clone() const override { return std::make_unique<NoState>(); }
};

}  // namespace

std::unique_ptr<PerceptionState> WallSensing::Initial() const { return std::make_unique<NoState>(); }

PerceptionUpdate WallSensing::Update(PerceptionState&, double t, const Eigen::Vector3d& p_I,
                                     const Eigen::Quaterniond&) const {
  PerceptionUpdate update;
  update.time = t;
  update.planes = {wall_};
  update.contacts_I = {p_I - wall_.Distance(p_I) * wall_.n_I};  // the foot on the wall
  return update;
}

}  // namespace hoverguard
