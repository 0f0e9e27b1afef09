#pragma once
// The oracle as the loop's Perception (src/loop/perception.h): each update is the true tangent
// planes within `range` of the vehicle (oracle_perception.h; planes_ms is its wall time). With a
// scene (laws that read ranges), the update also carries the returns of a noise-free scan of the
// true world along the mission lidar's rays at the same pose (no dropouts, no spurious returns,
// exact ranges), so oracle runs work for every law. The oracle's state (its previous planes, for
// the ids) and the scan buffer are the PerceptionState, copied for a snapshot.

#include <memory>

#include "sensing/embree_scene.h"
#include "sensing/lidar.h"
#include "src/loop/perception.h"
#include "src/mission/oracle_perception.h"
#include "src/world/world_model.h"

namespace hoverguard {

class OracleSensing : public Perception {
 public:
  // As OraclePerception's constructor. `returns_scene`: nullptr for planes only, else the
  // scene the returns are cast in (it must outlive this object) with `lidar` (its noise is
  // ignored).
  OracleSensing(const WorldModel& world, double range, const OracleParams& params,
                const EmbreeScene* returns_scene = nullptr, const LidarConfig& lidar = {});

  std::string name() const override { return "oracle"; }
  bool CanDeliverReturns() const override { return scene_ != nullptr; }
  std::unique_ptr<PerceptionState> Initial() const override;
  PerceptionUpdate Update(PerceptionState& state, double t, const Eigen::Vector3d& p_I,
                          const Eigen::Quaterniond& q_IB) const override;
  bool TakesScans() const override { return scene_ != nullptr; }
  PerceptionUpdate UpdateWithScanEdit(PerceptionState& state, double t, const Eigen::Vector3d& p_I,
                                      const Eigen::Quaterniond& q_IB,
                                      const ScanEdit& edit) const override;
  const LidarScan* LastScan(const PerceptionState& state) const override;

 private:
  OraclePerception prototype_;  // built once; each run's state starts as a copy
  const EmbreeScene* scene_;
  std::unique_ptr<Lidar> lidar_;
};

}  // namespace hoverguard
