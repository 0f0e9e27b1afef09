#include "src/faults/fault_config.h"

#include <stdexcept>

#include "control/parameter_checks.h"

namespace hoverguard {
namespace {

struct KindInfo {
  FaultKind kind;
  const char* name;
  std::vector<std::string> fields;
};

const std::vector<KindInfo>& Kinds() {
  static const std::vector<KindInfo> kinds = {
      {FaultKind::kBlackout, "blackout", {"start_s", "duration_s"}},
      {FaultKind::kDropoutBurst,
       "dropout_burst",
       {"start_s", "duration_s", "rate_hz", "burst_s", "probability"}},
      {FaultKind::kSpurious, "spurious", {"start_s", "duration_s", "probability", "max_range_m"}},
      {FaultKind::kFrozen, "frozen", {"start_s", "duration_s"}},
      {FaultKind::kLatencySpike,
       "latency_spike",
       {"start_s", "duration_s", "latency_s", "probability"}},
      {FaultKind::kGust,
       "gust",
       {"start_s", "duration_s", "wind_mps[0]", "wind_mps[1]", "wind_mps[2]"}},
      {FaultKind::kThrustLoss, "thrust_loss", {"start_s", "duration_s", "loss_percent"}},
  };
  return kinds;
}

const KindInfo& Info(FaultKind kind) {
  for (const KindInfo& k : Kinds()) {
    if (k.kind == kind) return k;
  }
  throw std::logic_error("unknown fault kind");
}

double* FieldPointer(FaultConfig* f, const std::string& name) {
  if (name == "start_s") return &f->start_s;
  if (name == "duration_s") return &f->duration_s;
  if (name == "rate_hz") return &f->rate_hz;
  if (name == "burst_s") return &f->burst_s;
  if (name == "probability") return &f->probability;
  if (name == "max_range_m") return &f->max_range_m;
  if (name == "latency_s") return &f->latency_s;
  if (name == "loss_percent") return &f->loss_percent;
  if (name == "wind_mps[0]") return &f->wind_mps[0];
  if (name == "wind_mps[1]") return &f->wind_mps[1];
  if (name == "wind_mps[2]") return &f->wind_mps[2];
  return nullptr;
}

std::string Joined(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

// The field named `name` of a fault of its kind, or an error naming path and kind.
double* KindField(FaultConfig* f, const std::string& name, const std::string& path) {
  const KindInfo& info = Info(f->kind);
  for (const std::string& field : info.fields) {
    if (field == name) return FieldPointer(f, name);
  }
  throw std::invalid_argument(path + " = \"" + name + "\": not a parameter of kind " + info.name +
                              " (its parameters: " + Joined(info.fields) + ")");
}

void RequireProbability(const std::string& path, double p) {
  RequireInRange(path, p, 0.0, 1.0);
  if (p <= 0.0) throw std::invalid_argument(path + " = " + FormatValue(p) + ": must be > 0");
}

}  // namespace

const char* FaultKindName(FaultKind kind) { return Info(kind).name; }

FaultKind ParseFaultKind(const std::string& path, const std::string& text) {
  std::vector<std::string> names;
  for (const KindInfo& k : Kinds()) {
    if (text == k.name) return k.kind;
    names.push_back(k.name);
  }
  throw std::invalid_argument(path + " = \"" + text + "\": must be one of " + Joined(names));
}

bool IsVehicleFault(FaultKind kind) {
  return kind == FaultKind::kGust || kind == FaultKind::kThrustLoss;
}
bool EditsScans(FaultKind kind) {
  return kind == FaultKind::kDropoutBurst || kind == FaultKind::kSpurious;
}

const std::vector<std::string>& FaultFieldNames(FaultKind kind) { return Info(kind).fields; }

double FaultField(const FaultConfig& fault, const std::string& name, const std::string& path) {
  FaultConfig copy = fault;
  return *KindField(&copy, name, path);
}

void SetFaultField(FaultConfig* fault, const std::string& name, double value,
                   const std::string& path) {
  *KindField(fault, name, path) = value;
}

void FaultConfig::Validate(const std::string& path) const {
  RequireNonNegative(path + ".start_s", start_s);
  RequirePositive(path + ".duration_s", duration_s);
  switch (kind) {
    case FaultKind::kBlackout:
    case FaultKind::kFrozen:
      break;
    case FaultKind::kDropoutBurst:
      RequirePositive(path + ".rate_hz", rate_hz);
      RequireInRange(path + ".rate_hz", rate_hz, 0.0, 100.0);
      RequirePositive(path + ".burst_s", burst_s);
      RequireProbability(path + ".probability", probability);
      break;
    case FaultKind::kSpurious:
      RequireProbability(path + ".probability", probability);
      RequirePositive(path + ".max_range_m", max_range_m);
      break;
    case FaultKind::kLatencySpike:
      RequirePositive(path + ".latency_s", latency_s);
      RequireInRange(path + ".latency_s", latency_s, 0.0, 60.0);
      RequireProbability(path + ".probability", probability);
      break;
    case FaultKind::kGust:
      for (int i = 0; i < 3; ++i)
        RequireFinite(path + ".wind_mps[" + std::to_string(i) + "]", wind_mps[i]);
      break;
    case FaultKind::kThrustLoss:
      RequireInRange(path + ".loss_percent", loss_percent, 0.0, 100.0);
      if (loss_percent >= 100.0) {
        throw std::invalid_argument(path + ".loss_percent = " + FormatValue(loss_percent) +
                                    ": must be < 100");
      }
      break;
  }
}

void ValidateFaults(const std::vector<FaultConfig>& faults, const std::string& path,
                    const ActuatorLimits& limits, double lidar_min_range) {
  double scale = 1.0;  // every thrust loss at once: the lowest thrust_max the run may see
  for (std::size_t i = 0; i < faults.size(); ++i) {
    const std::string p = path + "[" + std::to_string(i) + "]";
    const FaultConfig& f = faults[i];
    f.Validate(p);
    if (f.kind == FaultKind::kSpurious && !(f.max_range_m > lidar_min_range)) {
      throw std::invalid_argument(p + ".max_range_m = " + FormatValue(f.max_range_m) +
                                  ": must be > the lidar's min_range " +
                                  FormatValue(lidar_min_range));
    }
    if (f.kind == FaultKind::kThrustLoss) {
      if (!limits.enabled) {
        throw std::invalid_argument(p + ".loss_percent = " + FormatValue(f.loss_percent) +
                                    ": a thrust loss lowers vehicle.limits.thrust_max, and the "
                                    "limits are off");
      }
      scale *= 1.0 - f.loss_percent / 100.0;
      if (scale * limits.thrust_max < limits.thrust_min) {
        throw std::invalid_argument(
            p + ".loss_percent = " + FormatValue(f.loss_percent) + ": leaves thrust_max " +
            FormatValue(scale * limits.thrust_max) + " N below vehicle.limits.thrust_min " +
            FormatValue(limits.thrust_min) + " N");
      }
    }
  }
}

VehicleFaults VehicleFaultsOf(const std::vector<FaultConfig>& faults) {
  VehicleFaults out;
  for (const FaultConfig& f : faults) {
    if (f.kind == FaultKind::kGust) {
      out.gusts.push_back({f.start_s, f.duration_s, f.wind_mps, f.shape});
    } else if (f.kind == FaultKind::kThrustLoss) {
      out.thrust_losses.push_back({f.start_s, f.duration_s, f.loss_percent / 100.0});
    }
  }
  return out;
}

void ValidateFaultVariations(const std::vector<FaultVariation>& variations,
                             const std::vector<FaultConfig>& faults, const std::string& path,
                             const ActuatorLimits& limits, double lidar_min_range) {
  for (std::size_t j = 0; j < variations.size(); ++j) {
    const std::string p = path + "[" + std::to_string(j) + "]";
    const FaultVariation& v = variations[j];
    if (v.fault < 0 || static_cast<std::size_t>(v.fault) >= faults.size()) {
      throw std::invalid_argument(p + ".fault = " + std::to_string(v.fault) + ": the mission has " +
                                  std::to_string(faults.size()) + " fault(s) (faults[0.." +
                                  std::to_string(static_cast<long>(faults.size()) - 1) + "])");
    }
    FaultConfig probe = faults[static_cast<std::size_t>(v.fault)];
    KindField(&probe, v.field, p + ".field");
    RequireFinite(p + ".min", v.min);
    RequireFinite(p + ".max", v.max);
    if (v.min > v.max) {
      throw std::invalid_argument(p + ".min = " + FormatValue(v.min) + ": must be <= " + p +
                                  ".max = " + FormatValue(v.max));
    }
    for (const auto& [end, value] :
         {std::pair<const char*, double>{"min", v.min}, {"max", v.max}}) {
      std::vector<FaultConfig> drawn = faults;
      SetFaultField(&drawn[static_cast<std::size_t>(v.fault)], v.field, value, p + ".field");
      try {
        ValidateFaults(drawn, "faults", limits, lidar_min_range);
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(p + "." + end + " = " + FormatValue(value) + ": " + e.what());
      }
    }
  }
}

}  // namespace hoverguard
