#pragma once
// The perception faults of a mission (fault_config.h) as a decorator over the loop's Perception
// seam (src/loop/perception.h): it wraps the lidar chain or the oracle alike. At each update at
// time t, in this order:
//   1. an active blackout loses the update (PerceptionUpdate::lost): the wrapped perception is
//      not asked (the lidar takes no scan, its map and tracker stay as they were);
//   2. an active frozen fault that holds an update delivers a copy of it stamped t (the wrapped
//      perception is not asked); else the update is taken and, while frozen is active, held;
//   3. taking an update, the active dropout bursts and spurious faults edit its raw scan
//      (Perception::UpdateWithScanEdit; in list order: each dropout loses each return with its
//      probability, each spurious fault replaces each ray's outcome with a spurious return with
//      its probability). A perception without scans (oracle planes) is asked as usual;
//   4. each active latency spike adds latency_s to PerceptionUpdate::delay, with its probability.
// The state (the wrapped perception's, the fault generator, the held updates, the counts) is
// the PerceptionState, so LoopState::Clone continues a faulty run exactly (where the wrapped
// state can be copied). The bursts' windows are drawn once, at construction, from the seed.

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "src/faults/fault_config.h"
#include "src/loop/perception.h"

namespace hoverguard {

using TimeWindow = std::pair<double, double>;  // [s] [begin, end)

// What one fault did over a run (the counts that concern its kind; the others stay 0).
struct FaultActivity {
  long updates_dropped = 0;   // blackout: updates not taken
  long updates_repeated = 0;  // frozen: held updates delivered again
  long updates_delayed = 0;   // latency_spike
  long scans_affected = 0;    // dropout_burst, spurious: scans taken while it was active
  long returns_dropped = 0;   // dropout_burst
  long returns_injected = 0;  // spurious
};

// The windows in which a dropout burst fault's bursts are active, up to horizon_s: onsets of a
// Poisson process of rate rate_hz from start_s (exponential gaps -ln(1 - u) / rate_hz, u from
// UniformUnit), each lasting burst_s, both cut at the fault's end.
std::vector<TimeWindow> DrawBurstWindows(const FaultConfig& fault, double horizon_s,
                                         std::uint64_t seed);

class FaultyPerception : public Perception {
 public:
  // `faults`: the mission's list (vehicle faults are skipped; indices are the list's). `seed`:
  // the faults' stream (bursts from DeriveSeed(seed, i) for fault i, the per-ray and per-update
  // draws from DeriveSeed(seed, 1000)). `inner` must outlive this object.
  FaultyPerception(const Perception& inner, std::vector<FaultConfig> faults, double horizon_s,
                   std::uint64_t seed);

  std::string name() const override { return inner_.name(); }
  bool CanDeliverReturns() const override { return inner_.CanDeliverReturns(); }
  bool TakesScans() const override { return inner_.TakesScans(); }
  std::unique_ptr<PerceptionState> Initial() const override;
  PerceptionUpdate Update(PerceptionState& state, double t, const Eigen::Vector3d& p_I,
                          const Eigen::Quaterniond& q_IB) const override;
  const LidarScan* LastScan(const PerceptionState& state) const override;

  const std::vector<FaultConfig>& faults() const { return faults_; }
  // Fault i's active windows up to horizon_s: the burst windows of a dropout burst, else its
  // interval cut at horizon_s (empty when it starts after it).
  std::vector<TimeWindow> Windows(std::size_t i, double horizon_s) const;
  // Per fault of faults(), what it did so far in a state of this perception.
  static const std::vector<FaultActivity>& Activity(const PerceptionState& state);

 private:
  bool Active(std::size_t i, double t) const;

  const Perception& inner_;
  std::vector<FaultConfig> faults_;
  std::vector<std::vector<TimeWindow>> bursts_;  // per fault (dropout bursts only)
  std::uint64_t seed_;
};

}  // namespace hoverguard
