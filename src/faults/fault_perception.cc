#include "src/faults/fault_perception.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <random>
#include <stdexcept>

#include "sensing/lidar.h"
#include "src/world/generators.h"

namespace hoverguard {
namespace {

struct FaultyPerceptionState : PerceptionState {
  std::unique_ptr<PerceptionState> inner;
  std::mt19937_64 rng;
  std::vector<std::optional<PerceptionUpdate>> held;  // per frozen fault: the update it repeats
  std::vector<FaultActivity> activity;

  std::unique_ptr<PerceptionState> Clone() const override {
    auto copy = std::make_unique<FaultyPerceptionState>();
    copy->inner = inner ? inner->Clone() : nullptr;
    copy->rng = rng;
    copy->held = held;
    copy->activity = activity;
    return copy;
  }
};

// True with probability p from the generator (no draw when p = 1).
bool Happens(std::mt19937_64& rng, double p) { return p >= 1.0 || UniformUnit(rng) < p; }

void DropReturns(const FaultConfig& f, std::mt19937_64& rng, LidarScan& scan, FaultActivity& a) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (std::size_t i = 0; i < scan.size(); ++i) {
    if (!HasReturn(scan.status[i]) || !Happens(rng, f.probability)) continue;
    scan.status[i] = ReturnStatus::kDropout;
    scan.range[i] = nan;
    scan.points_S[i] = Eigen::Vector3f::Constant(nan);
    scan.points_L[i] = Eigen::Vector3f::Constant(nan);
    --scan.return_count;
    ++a.returns_dropped;
  }
}

void InjectReturns(const FaultConfig& f, std::mt19937_64& rng, const Lidar& lidar, LidarScan& scan,
                   FaultActivity& a) {
  const double min_range = lidar.config().min_range;
  const Eigen::Matrix3f R_IS = scan.T_IS.linear().cast<float>();
  const std::vector<Eigen::Vector3f>& directions = lidar.directions_S();
  for (std::size_t i = 0; i < scan.size(); ++i) {
    if (!Happens(rng, f.probability)) continue;
    const double truth =
        std::isfinite(scan.true_range[i]) ? scan.true_range[i] : lidar.config().max_range;
    const double top = std::min(f.max_range_m, truth);
    const double u = UniformUnit(rng);  // drawn for every chosen ray, so the stream is fixed
    if (!(top > min_range)) continue;   // a surface within min_range blocks the beam
    const float range = static_cast<float>(min_range + u * (top - min_range));
    if (!HasReturn(scan.status[i])) ++scan.return_count;
    scan.status[i] = ReturnStatus::kSpurious;
    scan.range[i] = range;
    scan.points_S[i] = range * directions[i];
    scan.points_L[i] = R_IS * scan.points_S[i];
    ++a.returns_injected;
  }
}

}  // namespace

std::vector<TimeWindow> DrawBurstWindows(const FaultConfig& fault, double horizon_s,
                                         std::uint64_t seed) {
  std::vector<TimeWindow> windows;
  std::mt19937_64 rng(seed);
  const double end = fault.start_s + fault.duration_s;
  const double last = std::min(end, horizon_s);
  double t = fault.start_s;
  while (true) {
    t += -std::log(1.0 - UniformUnit(rng)) / fault.rate_hz;
    if (!(t < last)) break;
    windows.emplace_back(t, std::min(t + fault.burst_s, end));
  }
  return windows;
}

FaultyPerception::FaultyPerception(const Perception& inner, std::vector<FaultConfig> faults,
                                   double horizon_s, std::uint64_t seed)
    : inner_(inner), faults_(std::move(faults)), bursts_(faults_.size()), seed_(seed) {
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    faults_[i].Validate("faults[" + std::to_string(i) + "]");
    if (faults_[i].kind == FaultKind::kDropoutBurst) {
      bursts_[i] = DrawBurstWindows(faults_[i], horizon_s, DeriveSeed(seed, i));
    }
  }
}

bool FaultyPerception::Active(std::size_t i, double t) const {
  const FaultConfig& f = faults_[i];
  if (!FaultIntervalContains(f.start_s, f.duration_s, t)) return false;
  if (f.kind != FaultKind::kDropoutBurst) return true;
  for (const TimeWindow& w : bursts_[i]) {
    if (FaultIntervalContains(w.first, w.second - w.first, t)) return true;
  }
  return false;
}

std::unique_ptr<PerceptionState> FaultyPerception::Initial() const {
  auto s = std::make_unique<FaultyPerceptionState>();
  s->inner = inner_.Initial();
  s->rng.seed(DeriveSeed(seed_, 1000));
  s->held.resize(faults_.size());
  s->activity.resize(faults_.size());
  return s;
}

PerceptionUpdate FaultyPerception::Update(PerceptionState& state, double t,
                                          const Eigen::Vector3d& p_I,
                                          const Eigen::Quaterniond& q_IB) const {
  FaultyPerceptionState& s = static_cast<FaultyPerceptionState&>(state);
  const std::size_t n = faults_.size();
  std::vector<bool> active(n);
  for (std::size_t i = 0; i < n; ++i) active[i] = !IsVehicleFault(faults_[i].kind) && Active(i, t);

  bool lost = false;  // 1. blackouts
  for (std::size_t i = 0; i < n; ++i) {
    if (active[i] && faults_[i].kind == FaultKind::kBlackout) {
      ++s.activity[i].updates_dropped;
      lost = true;
    }
  }
  if (lost) {
    PerceptionUpdate none;
    none.time = t;
    none.lost = true;
    return none;
  }

  std::optional<std::size_t> repeat;  // 2. frozen: the first active one holding an update
  for (std::size_t i = 0; i < n; ++i) {
    if (faults_[i].kind != FaultKind::kFrozen) continue;
    if (!active[i]) {
      s.held[i].reset();
    } else if (!repeat && s.held[i]) {
      repeat = i;
    }
  }
  PerceptionUpdate update;
  if (repeat) {
    update = *s.held[*repeat];
    update.time = t;
    update.lidar_ms = update.map_ms = update.planes_ms = 0.0;
    ++s.activity[*repeat].updates_repeated;
  } else {
    bool edits = false;  // 3. scan edits
    for (std::size_t i = 0; i < n; ++i) {
      if (active[i] && EditsScans(faults_[i].kind)) {
        edits = true;
        if (inner_.TakesScans()) ++s.activity[i].scans_affected;
      }
    }
    if (edits && inner_.TakesScans()) {
      const ScanEdit edit = [&](LidarScan& scan, const Lidar& lidar) {
        for (std::size_t i = 0; i < n; ++i) {
          if (!active[i]) continue;
          if (faults_[i].kind == FaultKind::kDropoutBurst)
            DropReturns(faults_[i], s.rng, scan, s.activity[i]);
          if (faults_[i].kind == FaultKind::kSpurious)
            InjectReturns(faults_[i], s.rng, lidar, scan, s.activity[i]);
        }
      };
      update = inner_.UpdateWithScanEdit(*s.inner, t, p_I, q_IB, edit);
    } else {
      update = inner_.Update(*s.inner, t, p_I, q_IB);
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (active[i] && faults_[i].kind == FaultKind::kFrozen) s.held[i] = update;
    }
  }

  for (std::size_t i = 0; i < n; ++i) {  // 4. latency spikes
    if (active[i] && faults_[i].kind == FaultKind::kLatencySpike &&
        Happens(s.rng, faults_[i].probability)) {
      update.delay += faults_[i].latency_s;
      ++s.activity[i].updates_delayed;
    }
  }
  return update;
}

const LidarScan* FaultyPerception::LastScan(const PerceptionState& state) const {
  return inner_.LastScan(*static_cast<const FaultyPerceptionState&>(state).inner);
}

std::vector<TimeWindow> FaultyPerception::Windows(std::size_t i, double horizon_s) const {
  const FaultConfig& f = faults_.at(i);
  std::vector<TimeWindow> out;
  if (f.kind == FaultKind::kDropoutBurst) {
    for (const TimeWindow& w : bursts_[i]) {
      if (w.first < horizon_s) out.emplace_back(w.first, std::min(w.second, horizon_s));
    }
  } else if (f.start_s < horizon_s) {
    out.emplace_back(f.start_s, std::min(f.start_s + f.duration_s, horizon_s));
  }
  return out;
}

const std::vector<FaultActivity>& FaultyPerception::Activity(const PerceptionState& state) {
  return static_cast<const FaultyPerceptionState&>(state).activity;
}

}  // namespace hoverguard
