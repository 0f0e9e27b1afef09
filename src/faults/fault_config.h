#pragma once
// Injected faults (the mission file's `faults:` list, README.md "Faults"):
// each a kind, an interval [start_s, start_s + duration_s) (src/vehicle/vehicle_faults.h,
// FaultIntervalContains) and its magnitude. Perception faults act through FaultyPerception
// (fault_perception.h), vehicle faults through the loop's VehicleFaults:
//   blackout       no perception update is taken in the interval: the law flies on the planes it
//                  was last given (hua: their d_i keep following the vehicle's true motion);
//   dropout_burst  bursts start in the interval at random (Poisson, rate_hz) and last burst_s
//                  each; during a burst each return of a scan is lost with `probability`;
//   spurious       each ray of a scan in the interval returns, with `probability`, from nothing
//                  at a range uniform in [lidar min_range, min(max_range_m, its true range)];
//   frozen         the first update in the interval is delivered again at every update until
//                  its end (planes, contacts and returns identical, stamped with the new time);
//   latency_spike  each update taken in the interval reaches the law latency_s later than the
//                  mission's latency, with `probability`;
//   gust           wind_mps is added to the mission's wind (shape step or one_minus_cosine);
//   thrust_loss    the actuators' largest thrust is (1 - loss_percent / 100) of its value.
// Dropouts and spurious returns edit scans: the lidar's, or the oracle's noise-free scan when
// the law reads returns; oracle planes have no scan, and the summary says so ("applies": false).
// Random draws come from their own stream, DeriveSeed(mission seed, 5) (mission_runner.h): a
// mission without faults draws nothing new and flies as before, bit for bit.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "src/vehicle/vehicle_faults.h"
#include "src/vehicle/vehicle_params.h"

namespace hoverguard {

enum class FaultKind {
  kBlackout,
  kDropoutBurst,
  kSpurious,
  kFrozen,
  kLatencySpike,
  kGust,
  kThrustLoss
};
const char* FaultKindName(FaultKind kind);  // "blackout", "dropout_burst", ...
// Throws std::invalid_argument "<path> = "<text>": must be one of ..." for an unknown name.
FaultKind ParseFaultKind(const std::string& path, const std::string& text);
bool IsVehicleFault(FaultKind kind);  // gust, thrust_loss
bool EditsScans(FaultKind kind);      // dropout_burst, spurious

struct FaultConfig {
  FaultKind kind = FaultKind::kBlackout;
  double start_s = 0.0;      // [s] >= 0
  double duration_s = 1.0;   // [s] > 0
  double rate_hz = 1.0;      // dropout_burst: [1/s] in (0, 100], bursts per second
  double burst_s = 0.5;      // dropout_burst: [s] > 0, each burst's length
  double probability = 1.0;  // in (0, 1]: per return (dropout_burst), per ray (spurious), per
                             // update (latency_spike)
  double max_range_m = 2.0;  // spurious: [m] > the lidar's min_range
  double latency_s = 0.5;    // latency_spike: [s] in (0, 60], added to the mission's latency
  Eigen::Vector3d wind_mps = Eigen::Vector3d::Zero();  // gust: [m/s] NED, finite
  GustShape shape = GustShape::kStep;                  // gust
  double loss_percent = 50.0;                          // thrust_loss: [%] in [0, 100)
  // Throws std::invalid_argument naming "<path>.<field>" and the value.
  void Validate(const std::string& path) const;
};

// The numeric parameters of a kind by their file names, in a fixed order (the summary, a batch's
// drawn values and batch.faults[].field): "start_s", "duration_s", then the kind's own
// ("wind_mps[0]".."wind_mps[2]" for a gust).
const std::vector<std::string>& FaultFieldNames(FaultKind kind);
// A field by its name; std::invalid_argument "<path> = "<name>": not a parameter of kind <kind>
// (its parameters: ...)" for another.
double FaultField(const FaultConfig& fault, const std::string& name, const std::string& path);
void SetFaultField(FaultConfig* fault, const std::string& name, double value,
                   const std::string& path);

// Every fault of `faults` (path "faults[i]"), with what needs the mission: a spurious max range
// above the lidar's min_range, thrust losses against the vehicle's limits.
void ValidateFaults(const std::vector<FaultConfig>& faults, const std::string& path,
                    const ActuatorLimits& limits, double lidar_min_range);

// The gusts and thrust losses of `faults`, in their order.
VehicleFaults VehicleFaultsOf(const std::vector<FaultConfig>& faults);

// What a batch varies in a fault (the `batch:` section's `faults:` list, mission_variation.h):
// faults[fault].<field> drawn uniformly in [min, max] per run.
struct FaultVariation {
  int fault = 0;                // index into the mission's faults
  std::string field;            // one of FaultFieldNames(kind)
  double min = 0.0, max = 0.0;  // finite, min <= max, both valid values of the field
};
// Throws std::invalid_argument naming "<path>[j].<field>": a fault index out of range, a field
// the fault does not have, min > max, or min or max not a valid value (the fault validated with
// it, its message after the variation's path).
void ValidateFaultVariations(const std::vector<FaultVariation>& variations,
                             const std::vector<FaultConfig>& faults, const std::string& path,
                             const ActuatorLimits& limits, double lidar_min_range);

}  // namespace hoverguard
