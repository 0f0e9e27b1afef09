#include "src/mission/oracle_sensing.h"

#include <chrono>
#include <random>

#include "src/mission/scan_returns.h"

namespace hoverguard {
namespace {

struct OracleSensingState : PerceptionState {
  explicit OracleSensingState(const OraclePerception& prototype) : oracle(prototype) {}
  std::unique_ptr<PerceptionState> Clone() const override {
    return std::make_unique<OracleSensingState>(*this);
  }
  OraclePerception oracle;
  bool has_scan = false;
  LidarScan scan;  // the noise-free scan of the last update (with returns)
};

LidarConfig NoiseFree(LidarConfig config) {
  config.noise = LidarNoise{};
  return config;
}

}  // namespace

OracleSensing::OracleSensing(const WorldModel& world, double range, const OracleParams& params,
                             const EmbreeScene* returns_scene, const LidarConfig& lidar)
    : prototype_(world, range, params), scene_(returns_scene) {
  if (scene_ != nullptr) lidar_ = std::make_unique<Lidar>(NoiseFree(lidar));
}

std::unique_ptr<PerceptionState> OracleSensing::Initial() const {
  return std::make_unique<OracleSensingState>(prototype_);
}

PerceptionUpdate OracleSensing::Update(PerceptionState& state, double t, const Eigen::Vector3d& p_I,
                                       const Eigen::Quaterniond& q_IB) const {
  return UpdateWithScanEdit(state, t, p_I, q_IB, {});
}

PerceptionUpdate OracleSensing::UpdateWithScanEdit(PerceptionState& state, double t,
                                                   const Eigen::Vector3d& p_I,
                                                   const Eigen::Quaterniond& q_IB,
                                                   const ScanEdit& edit) const {
  OracleSensingState& s = static_cast<OracleSensingState&>(state);
  const auto a = std::chrono::steady_clock::now();
  PerceptionUpdate update = s.oracle.Update(t, p_I);
  update.planes_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - a).count();
  if (scene_ != nullptr) {
    std::mt19937_64 unused(0);  // no noise stage is enabled
    lidar_->Scan(*scene_, p_I, q_IB, t, unused, &s.scan);
    s.has_scan = true;
    if (edit) edit(s.scan, *lidar_);
    update.returns = ScanReturns(s.scan, *lidar_);
  }
  return update;
}

const LidarScan* OracleSensing::LastScan(const PerceptionState& state) const {
  const OracleSensingState& s = static_cast<const OracleSensingState&>(state);
  return s.has_scan ? &s.scan : nullptr;
}

}  // namespace hoverguard
