#include "src/batch/batch_report.h"

#include <nlohmann/json.hpp>

namespace hoverguard {

std::string RunName(const RunKey& run) {
  return "run " + std::to_string(run.index) + " [" + run.law + "]";
}

std::string FailureText(const std::string& line) {
  const nlohmann::json run = nlohmann::json::parse(line);
  const auto it = run.find("failure");
  if (it == run.end() || !it->is_object()) return "not completed";
  return it->value("kind", std::string("?")) + " at t = " +
         it->value("time_s", nlohmann::json()).dump() +
         " s: " + it->value("message", std::string());
}

std::string CollidedAndFailedLines(const BatchOptions& options, const BatchResult& result) {
  const bool several_laws = result.laws.size() > 1;
  std::string out;
  for (const RunKey& run : result.collided) {
    out += "collided: " + RunName(run) +
           "; replay: " + ReplayCommand(options, run, several_laws) + "\n";
  }
  for (const BatchRun& run : result.runs) {
    if (!run.failed) continue;
    const RunKey key{run.index, run.law};
    out += "failed: " + RunName(key) + " (" + FailureText(run.line) +
           "); replay: " + ReplayCommand(options, key, several_laws) + "\n";
  }
  return out;
}

std::vector<JUnitCase> BatchJUnitCases(const BatchOptions& options, const BatchResult& result) {
  const bool several_laws = result.laws.size() > 1;
  std::vector<JUnitCase> cases;
  for (const BatchRun& run : result.runs) {
    const nlohmann::json j = nlohmann::json::parse(run.line);
    const RunKey key{run.index, run.law};
    JUnitCase c;
    c.name = RunName(key);
    c.classname = j.value("mission", std::string("mission"));
    const auto timing = j.find("timing");
    const bool timed = timing != j.end() && timing->is_object();
    c.time_s = timed ? timing->value("wall_ms", 0.0) / 1000.0 : 0.0;
    if (run.collided) {
      const nlohmann::json& col = j["collision"];
      c.failure = "collision with " + col.value("obstacle", std::string("?")) + " at t = " +
                  col["time_s"].dump() + " s";
    }
    if (run.failed) {
      c.failure +=
          std::string(c.failure.empty() ? "" : "; ") + "run failed: " + FailureText(run.line);
    }
    if (run.collided || run.failed) {
      c.failure_detail = "replay: " + ReplayCommand(options, key, several_laws);
    }
    c.system_out = "seed " + std::to_string(run.seed) + ", law " + run.law + ", min clearance " +
                   j["min_clearance_m"].dump() + " m";
    cases.push_back(std::move(c));
  }
  return cases;
}

}  // namespace hoverguard
