#pragma once
// The perception seam (docs/ARCHITECTURE.md, "one loop, three seams"): what the closed loop
// asks at every perception update, at the vehicle's current pose. The loop queues each update
// and delivers it to the avoidance law `latency` later; it never knows which perception it has.
// Implementations live beside what they wrap: the lidar chain (src/mission/lidar_sensing.h),
// the oracle (src/mission/oracle_sensing.h), Section V's fixed wall (src/paper/wall_sensing.h).
//
// A Perception is const after construction (its sensors, its world); everything an update
// changes is in its PerceptionState, which the loop owns (LoopState) and copies for a snapshot.

#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "control/normal_flow.h"
#include "control/perceived_obstacles.h"
#include "control/plane.h"

namespace hoverguard {

struct LidarScan;  // sensing/lidar.h

// One update: what the law gets (PerceivedObstacles: time, planes with unique ids, and the
// scan's returns only when the law's needs() ask for them), plus what the run reports.
struct PerceptionUpdate : PerceivedObstacles {
  std::vector<Eigen::Vector3d> contacts_I;  // per plane, its estimated nearest surface point
  double lidar_ms = 0.0, map_ms = 0.0, planes_ms = 0.0;  // wall time per stage
  std::size_t return_count = 0;             // lidar returns inserted into the map (lidar mode)
  std::size_t map_rejected = 0;             // returns the local map could not insert (lidar
                                            // mode; non-finite or out of its key range)
  // Injected faults (src/faults/fault_perception.h): a lost update (a blackout) is neither
  // shown to the observers, counted nor delivered; `delay` [s] >= 0 is added to the loop's
  // latency (updates are still delivered in the order they were taken).
  bool lost = false;
  double delay = 0.0;
};

class Lidar;  // sensing/lidar.h
// A change made to each raw scan before the perception uses it (injected dropouts and spurious
// returns, src/faults/fault_perception.h), given the lidar that took it (its rays, its limits).
// It keeps LidarScan::return_count right.
using ScanEdit = std::function<void(LidarScan& scan, const Lidar& lidar)>;

class PerceptionState {
 public:
  virtual ~PerceptionState() = default;
  // A copy that continues the same way (the lidar chain's copies its local map).
  virtual std::unique_ptr<PerceptionState> Clone() const = 0;
};

class Perception {
 public:
  virtual ~Perception() = default;
  virtual std::string name() const = 0;  // "lidar", "oracle", "wall"
  // Whether it can deliver returns (RangeReturns) when a law needs them.
  virtual bool CanDeliverReturns() const = 0;
  virtual std::unique_ptr<PerceptionState> Initial() const = 0;
  // A measurement at time t with the body at (p_I, q_IB).
  virtual PerceptionUpdate Update(PerceptionState& state, double t, const Eigen::Vector3d& p_I,
                                  const Eigen::Quaterniond& q_IB) const = 0;
  // Whether Update() takes a scan that a ScanEdit can change (the lidar chain; the oracle when
  // it casts returns).
  virtual bool TakesScans() const { return false; }
  // Update() with `edit` applied to the raw scan first (an empty edit: exactly Update()).
  // Perceptions that take no scan ignore it.
  virtual PerceptionUpdate UpdateWithScanEdit(PerceptionState& state, double t,
                                              const Eigen::Vector3d& p_I,
                                              const Eigen::Quaterniond& q_IB,
                                              const ScanEdit& /*edit*/) const {
    return Update(state, t, p_I, q_IB);
  }
  // The scan the last Update() came from, or nullptr when there is none (observers only).
  virtual const LidarScan* LastScan(const PerceptionState&) const { return nullptr; }
  // Optical flow (Section IV; src/mission/flow_sensing.h): whether it measures the normal flow
  // of planes, and one measurement at time t of the body at (p_I, q_IB) moving at xdot_I, per
  // plane asked for (a law's FlowPlanes), in their order. The loop asks every flow_every steps.
  virtual bool MeasuresFlow() const { return false; }
  virtual NormalFlowUpdate MeasureFlow(PerceptionState&, double t, const Eigen::Vector3d& p_I,
                                       const Eigen::Quaterniond& q_IB,
                                       const Eigen::Vector3d& xdot_I,
                                       const std::vector<Plane>& planes) const;
};

}  // namespace hoverguard
