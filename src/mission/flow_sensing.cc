#include "src/mission/flow_sensing.h"

#include <random>
#include <utility>

namespace hoverguard {
namespace {

struct FlowSensingState : PerceptionState {
  FlowSensingState(std::unique_ptr<PerceptionState> inner_state, const std::mt19937_64& generator)
      : inner(std::move(inner_state)), rng(generator) {}
  std::unique_ptr<PerceptionState> Clone() const override {
    return std::make_unique<FlowSensingState>(inner->Clone(), rng);
  }
  std::unique_ptr<PerceptionState> inner;
  std::mt19937_64 rng;  // the flow's noise
};

}  // namespace

FlowSensing::FlowSensing(const Perception& inner, const EmbreeScene& scene,
                         const OpticalFlowConfig& config, std::uint64_t noise_seed)
    : inner_(inner), scene_(scene), sensor_(config), noise_seed_(noise_seed) {}

std::unique_ptr<PerceptionState> FlowSensing::Initial() const {
  return std::make_unique<FlowSensingState>(inner_.Initial(), std::mt19937_64(noise_seed_));
}

PerceptionUpdate FlowSensing::Update(PerceptionState& state, double t, const Eigen::Vector3d& p_I,
                                     const Eigen::Quaterniond& q_IB) const {
  return inner_.Update(*static_cast<FlowSensingState&>(state).inner, t, p_I, q_IB);
}

const LidarScan* FlowSensing::LastScan(const PerceptionState& state) const {
  return inner_.LastScan(*static_cast<const FlowSensingState&>(state).inner);
}

NormalFlowUpdate FlowSensing::MeasureFlow(PerceptionState& state, double t,
                                          const Eigen::Vector3d& p_I,
                                          const Eigen::Quaterniond& q_IB,
                                          const Eigen::Vector3d& xdot_I,
                                          const std::vector<Plane>& planes) const {
  FlowSensingState& s = static_cast<FlowSensingState&>(state);
  NormalFlowUpdate update;
  update.time = t;
  update.readings.reserve(planes.size());
  for (const Plane& plane : planes) {
    update.readings.push_back(MeasureNormalFlow(sensor_, scene_, p_I, q_IB, xdot_I, plane, s.rng));
  }
  return update;
}

}  // namespace hoverguard
