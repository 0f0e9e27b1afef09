#pragma once
// What a run's faults did, for its summary (README "Faults"): per fault of the mission, its
// parameters, whether it could act on this run's perception, the windows in which it was
// active, and its counts. nlohmann-json stays in the .cc.

#include <string>
#include <vector>

#include "src/faults/fault_config.h"
#include "src/faults/fault_perception.h"

namespace hoverguard {

struct FaultRecord {
  FaultConfig config;
  // False for a scan fault (dropout_burst, spurious) on a perception without scans (oracle
  // planes for a law that reads no returns): it did nothing.
  bool applies = true;
  std::vector<TimeWindow> windows;  // [s] when it was active, within the time flown
  FaultActivity activity;           // perception faults
  long steps_active = 0;            // gust: dynamics steps it acted on
  long ticks_capped = 0;            // thrust_loss: control ticks whose thrust it cut
};

// {"kind", the kind's parameters by FaultFieldNames (wind_mps as a list, shape)}, as JSON text.
std::string FaultConfigJson(const FaultConfig& fault);
// The summary's "faults" array: per record {"index", "kind", "parameters", "applies", "active"
// [[begin, end], ...], and the kind's counts}, as JSON text.
std::string FaultRecordsJson(const std::vector<FaultRecord>& records);
// One line per fault for a person ("fault 0 blackout 10.00-11.50 s: 15 updates dropped").
std::string FaultRecordsText(const std::vector<FaultRecord>& records);

}  // namespace hoverguard
