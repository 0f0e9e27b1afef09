#include "src/batch/batch_summary.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "src/batch/batch_statistics.h"

namespace hoverguard {
namespace {

nlohmann::json Number(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

double Get(const nlohmann::json& run, const char* key) {
  const auto it = run.find(key);
  return it == run.end() || !it->is_number() ? NAN : it->get<double>();
}

nlohmann::json Stats(const std::vector<double>& values) {
  const Summary5 s = Summarise(values);
  return {{"samples", s.count}, {"mean", Number(s.mean)}, {"p50", Number(s.p50)},
          {"p95", Number(s.p95)}, {"max", Number(s.max)}};
}

nlohmann::json Rate(long k, long n) {
  const ProportionInterval rate = WilsonInterval(k, n);
  return {{"estimate", rate.estimate}, {"ci95_lower", rate.lower}, {"ci95_upper", rate.upper},
          {"method", "wilson"}};
}

// A number inside a run's nested object ("perception", "angle_p95_deg"); NaN when absent or null.
double GetIn(const nlohmann::json& run, const char* object, const char* key) {
  const auto it = run.find(object);
  return it == run.end() || !it->is_object() ? NAN : Get(*it, key);
}

bool Failed(const nlohmann::json& run) {
  const auto it = run.find("failure");
  return (it != run.end() && !it->is_null()) || !run.value("completed", true);
}

// The statistics of one group of runs (all of them, or one perception mode).
nlohmann::json Group(const std::vector<const nlohmann::json*>& runs) {
  long collisions = 0, goals = 0, failures = 0;
  long plane_samples = 0, false_planes = 0;
  std::vector<double> clearance, intent, intervention, time_to_goal, tilt, sigma_max, xdot_r_max;
  std::vector<double> angle_p95, distance_p95, false_plane_error;
  for (const nlohmann::json* r : runs) {
    collisions += (*r)["collided"].get<bool>();
    goals += (*r)["goal_reached"].get<bool>();
    if (Failed(*r)) {
      ++failures;
      continue;  // counted; its metrics describe a diverged simulation
    }
    const double c = Get(*r, "min_clearance_m");
    if (std::isfinite(c)) clearance.push_back(c);
    for (auto [key, out] : {std::pair{"intent_rms_mps", &intent},
                            std::pair{"intervention_fraction", &intervention},
                            std::pair{"max_tilt_deg", &tilt}}) {
      const double value = Get(*r, key);
      if (std::isfinite(value)) out->push_back(value);  // null: not measured in that run
    }
    if ((*r)["goal_reached"].get<bool>()) time_to_goal.push_back(Get(*r, "time_to_goal_s"));
    if (const auto a = r->find("avoidance"); a != r->end() && a->is_object()) {
      const double s = GetIn(*a, "sigma_max_mps", "value"), x = GetIn(*a, "xdot_r_max_mps", "value");
      if (std::isfinite(s)) sigma_max.push_back(s);
      if (std::isfinite(x)) xdot_r_max.push_back(x);
    }
    if (const auto p = r->find("perception"); p != r->end() && p->is_object()) {
      plane_samples += p->value("samples", 0L);
      false_planes += p->value("false_planes", 0L);
      for (auto [key, out] : {std::pair{"angle_p95_deg", &angle_p95},
                              std::pair{"distance_p95_m", &distance_p95},
                              std::pair{"false_plane_max_error_m", &false_plane_error}}) {
        const double value = Get(*p, key);
        if (std::isfinite(value)) out->push_back(value);  // null: no sample in that run
      }
    }
  }
  const long n = static_cast<long>(runs.size());
  const ProportionInterval goal_rate = WilsonInterval(goals, n);
  nlohmann::json g;
  g["runs"] = n;
  g["runs_completed"] = n - failures;
  g["collisions"] = collisions;
  g["collision_rate"] = Rate(collisions, n);
  g["failures"] = failures;
  g["failure_rate"] = Rate(failures, n);
  g["goal_reached"] = goals;
  g["goal_rate"] = {{"estimate", goal_rate.estimate}, {"ci95_lower", goal_rate.lower},
                    {"ci95_upper", goal_rate.upper}};
  g["min_clearance_m"] = {{"min", Number(Percentile(clearance, 0))},
                          {"p1", Number(Percentile(clearance, 1))},
                          {"p5", Number(Percentile(clearance, 5))},
                          {"p50", Number(Percentile(clearance, 50))},
                          {"runs_with_obstacle_in_range", static_cast<long>(clearance.size())}};
  g["intent_rms_mps"] = Stats(intent);
  g["intervention_fraction"] = Stats(intervention);
  g["max_tilt_deg"] = Stats(tilt);
  g["time_to_goal_s"] = Stats(time_to_goal);
  g["sigma_max_mps"] = Stats(sigma_max);
  g["xdot_r_max_mps"] = Stats(xdot_r_max);
  g["perception"] = {{"samples", plane_samples},
                     {"false_planes", false_planes},
                     {"angle_p95_deg", Stats(angle_p95)},
                     {"distance_p95_m", Stats(distance_p95)},
                     {"false_plane_max_error_m", Stats(false_plane_error)}};
  return g;
}

}  // namespace

std::string ReplayArguments(const std::string& mission, std::uint64_t seed, long index) {
  return "run " + mission + " --batch-seed " + std::to_string(seed) + " --run-index " +
         std::to_string(index);
}

std::string BatchSummaryJson(const std::vector<std::string>& run_lines, const std::string& mission,
                             std::uint64_t seed, long runs_expected, const BatchTiming& timing) {
  std::vector<nlohmann::json> runs;
  runs.reserve(run_lines.size());
  for (const std::string& line : run_lines) {
    nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
    if (!j.is_object() || !j.contains("index") || !j.contains("collided") ||
        !j.contains("goal_reached")) {
      throw std::runtime_error("not a run summary: " + line.substr(0, 80));
    }
    runs.push_back(std::move(j));
  }
  std::sort(runs.begin(), runs.end(), [](const nlohmann::json& a, const nlohmann::json& b) {
    return a["index"].get<long>() < b["index"].get<long>();
  });
  std::vector<const nlohmann::json*> all;
  std::map<std::string, std::vector<const nlohmann::json*>> by_mode;
  nlohmann::json collided = nlohmann::json::array(), failed = nlohmann::json::array();
  for (const nlohmann::json& r : runs) {
    all.push_back(&r);
    by_mode[r.value("perception_mode", "unknown")].push_back(&r);
    const long index = r["index"].get<long>();
    const std::string replay = "hoverguard " + ReplayArguments(mission, seed, index);
    if (r["collided"].get<bool>()) {
      collided.push_back({{"index", index}, {"seed", r["seed"]}, {"collision", r["collision"]},
                          {"replay", replay}});
    }
    if (Failed(r)) {
      failed.push_back({{"index", index}, {"seed", r["seed"]},
                        {"failure", r.value("failure", nlohmann::json(nullptr))},
                        {"replay", replay}});
    }
  }
  nlohmann::json s;
  s["mission"] = mission;
  s["seed"] = seed;
  s["runs_expected"] = runs_expected;
  s["complete"] = static_cast<long>(runs.size()) == runs_expected;
  s["all"] = Group(all);
  nlohmann::json modes = nlohmann::json::object();
  for (const auto& [mode, group] : by_mode) modes[mode] = Group(group);
  s["by_perception_mode"] = modes;
  s["collided_runs"] = collided;
  s["failed_runs"] = failed;
  s["timing"] = {{"wall_s", Number(timing.wall_s)},
                 {"cpu_s", Number(timing.cpu_s)},
                 {"runs_run", timing.runs_run},
                 {"runs_per_s", Number(timing.wall_s > 0 ? timing.runs_run / timing.wall_s : NAN)},
                 {"peak_rss_mb", Number(timing.peak_rss_mb)}};
  return s.dump(2);
}

}  // namespace hoverguard
