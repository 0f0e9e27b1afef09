#include "src/faults/fault_report.h"

#include <cstdio>

#include <nlohmann/json.hpp>

namespace hoverguard {
namespace {

nlohmann::json ConfigObject(const FaultConfig& f) {
  nlohmann::json j;
  j["kind"] = FaultKindName(f.kind);
  for (const std::string& name : FaultFieldNames(f.kind)) {
    if (name.rfind("wind_mps", 0) == 0) continue;
    j[name] = FaultField(f, name, "fault");
  }
  if (f.kind == FaultKind::kGust) {
    j["wind_mps"] = {f.wind_mps.x(), f.wind_mps.y(), f.wind_mps.z()};
    j["shape"] = GustShapeName(f.shape);
  }
  return j;
}

// The counts that concern the record's kind.
std::vector<std::pair<const char*, long>> Counts(const FaultRecord& r) {
  const FaultActivity& a = r.activity;
  switch (r.config.kind) {
    case FaultKind::kBlackout:
      return {{"updates_dropped", a.updates_dropped}};
    case FaultKind::kDropoutBurst:
      return {{"bursts", static_cast<long>(r.windows.size())},
              {"scans_affected", a.scans_affected},
              {"returns_dropped", a.returns_dropped}};
    case FaultKind::kSpurious:
      return {{"scans_affected", a.scans_affected}, {"returns_injected", a.returns_injected}};
    case FaultKind::kFrozen:
      return {{"updates_repeated", a.updates_repeated}};
    case FaultKind::kLatencySpike:
      return {{"updates_delayed", a.updates_delayed}};
    case FaultKind::kGust:
      return {{"steps_active", r.steps_active}};
    case FaultKind::kThrustLoss:
      return {{"ticks_capped", r.ticks_capped}};
  }
  return {};
}

}  // namespace

std::string FaultConfigJson(const FaultConfig& fault) { return ConfigObject(fault).dump(); }

std::string FaultRecordsJson(const std::vector<FaultRecord>& records) {
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t i = 0; i < records.size(); ++i) {
    const FaultRecord& r = records[i];
    nlohmann::json j;
    j["index"] = i;
    j["kind"] = FaultKindName(r.config.kind);
    nlohmann::json parameters = ConfigObject(r.config);
    parameters.erase("kind");
    j["parameters"] = parameters;
    j["applies"] = r.applies;
    nlohmann::json windows = nlohmann::json::array();
    for (const TimeWindow& w : r.windows) windows.push_back({w.first, w.second});
    j["active"] = windows;
    for (const auto& [name, value] : Counts(r)) j[name] = value;
    out.push_back(j);
  }
  return out.dump();
}

std::string FaultRecordsText(const std::vector<FaultRecord>& records) {
  std::string out;
  char line[256];
  for (std::size_t i = 0; i < records.size(); ++i) {
    const FaultRecord& r = records[i];
    std::snprintf(line, sizeof line, "fault %zu %s %.2f-%.2f s:", i, FaultKindName(r.config.kind),
                  r.config.start_s, r.config.start_s + r.config.duration_s);
    out += line;
    if (!r.applies) {
      out += " no effect (this perception takes no scans)\n";
      continue;
    }
    if (r.windows.empty()) out += " never active (after the run's end);";
    for (const auto& [name, value] : Counts(r)) {
      std::snprintf(line, sizeof line, " %s %ld", name, value);
      out += line;
    }
    out += "\n";
  }
  return out;
}

}  // namespace hoverguard
