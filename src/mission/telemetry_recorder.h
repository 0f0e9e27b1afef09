#pragma once
// The mission telemetry (MissionResult::telemetry, telemetry.csv) as a run observer
// (src/loop/run_observer.h): one TelemetrySample per log tick.

#include <vector>

#include "src/loop/run_observer.h"
#include "src/mission/telemetry_sample.h"

namespace hoverguard {

class TelemetryRecorder : public RunObserver {
 public:
  explicit TelemetryRecorder(std::vector<TelemetrySample>* rows) : rows_(rows) {}
  void OnLog(const ControlTick& tick) override;

 private:
  std::vector<TelemetrySample>* rows_;
};

}  // namespace hoverguard
