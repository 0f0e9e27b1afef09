#include "src/mission/lidar_sensing.h"

#include <optional>

#include "src/mission/scan_returns.h"

namespace hoverguard {
namespace {

struct LidarSensingState : PerceptionState {
  LidarSensingState(const EmbreeScene& scene, const PerceptionConfig& config, double d_star,
                    std::uint64_t seed)
      : chain(scene, config, d_star, seed) {}
  std::unique_ptr<PerceptionState> Clone() const override {
    return std::make_unique<LidarSensingState>(*this);  // LidarPerception's copy (the map's)
  }
  LidarPerception chain;
  std::optional<Lidar> lidar;  // with returns: the chain's lidar, for their limits and beams
};

}  // namespace

LidarSensing::LidarSensing(const EmbreeScene& scene, const PerceptionConfig& config, double d_star,
                           std::uint64_t noise_seed, bool with_returns)
    : scene_(scene), config_(config), d_star_(d_star), noise_seed_(noise_seed),
      with_returns_(with_returns) {}

std::unique_ptr<PerceptionState> LidarSensing::Initial() const {
  return std::make_unique<LidarSensingState>(scene_, config_, d_star_, noise_seed_);
}

PerceptionUpdate LidarSensing::Update(PerceptionState& state, double t, const Eigen::Vector3d& p_I,
                                      const Eigen::Quaterniond& q_IB) const {
  return UpdateWithScanEdit(state, t, p_I, q_IB, {});
}

PerceptionUpdate LidarSensing::UpdateWithScanEdit(PerceptionState& state, double t,
                                                  const Eigen::Vector3d& p_I,
                                                  const Eigen::Quaterniond& q_IB,
                                                  const ScanEdit& edit) const {
  LidarSensingState& s = static_cast<LidarSensingState&>(state);
  PerceptionUpdate update = s.chain.Update(t, p_I, q_IB, edit);
  if (with_returns_) {
    if (!s.lidar) s.lidar.emplace(config_.lidar);
    update.returns = ScanReturns(s.chain.last_scan(), *s.lidar);
  }
  return update;
}

const LidarScan* LidarSensing::LastScan(const PerceptionState& state) const {
  return &static_cast<const LidarSensingState&>(state).chain.last_scan();
}

}  // namespace hoverguard
