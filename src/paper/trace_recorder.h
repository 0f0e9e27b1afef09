#pragma once
// Section V's trace (WallSimulationResult) as a run observer (src/loop/run_observer.h) of a loop
// flying the single-wall law (control/wall_law.h): a TraceSample per log tick, and at every
// control tick the first detection of the wall and nothing else (the guard and saturation
// counts are the loop's, LoopStatistics).

#include "control/wall_law.h"
#include "src/loop/run_observer.h"
#include "src/paper/wall_simulation.h"

namespace hoverguard {

class TraceRecorder : public RunObserver {
 public:
  // The law must be the loop's; result outlives this object.
  TraceRecorder(const WallLaw& law, WallSimulationResult* result) : law_(law), result_(result) {}
  void OnControl(const ControlTick& tick) override;
  void OnLog(const ControlTick& tick) override;

 private:
  const WallLaw& law_;
  WallSimulationResult* result_;
};

}  // namespace hoverguard
