#pragma once
// The lidar chain as the loop's Perception (src/loop/perception.h): each update is a
// LidarPerception update (lidar_perception.h: scan -> local map -> planes -> tracker) at the
// vehicle's pose; with_returns adds the scan's returns (scan_returns.h) for laws that read
// ranges. The chain (map, tracker, noise generator) is the PerceptionState; Clone() copies it
// (the local map's octree with it; the scene is shared), so a lidar run's LoopState can be
// snapshotted and continues bit for bit (tests/loop/closed_loop_test.cc).

#include <cstdint>

#include "sensing/embree_scene.h"
#include "src/loop/perception.h"
#include "src/mission/lidar_perception.h"
#include "src/mission/mission_config.h"

namespace hoverguard {

class LidarSensing : public Perception {
 public:
  // As LidarPerception's constructor; the scene must outlive this object.
  LidarSensing(const EmbreeScene& scene, const PerceptionConfig& config, double d_star,
               std::uint64_t noise_seed, bool with_returns);

  std::string name() const override { return "lidar"; }
  bool CanDeliverReturns() const override { return true; }
  std::unique_ptr<PerceptionState> Initial() const override;
  PerceptionUpdate Update(PerceptionState& state, double t, const Eigen::Vector3d& p_I,
                          const Eigen::Quaterniond& q_IB) const override;
  bool TakesScans() const override { return true; }
  PerceptionUpdate UpdateWithScanEdit(PerceptionState& state, double t, const Eigen::Vector3d& p_I,
                                      const Eigen::Quaterniond& q_IB,
                                      const ScanEdit& edit) const override;
  const LidarScan* LastScan(const PerceptionState& state) const override;

 private:
  const EmbreeScene& scene_;
  PerceptionConfig config_;
  double d_star_;
  std::uint64_t noise_seed_;
  bool with_returns_;
};

}  // namespace hoverguard
