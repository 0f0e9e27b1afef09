#include "src/batch/batch_summary.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "src/batch/batch_statistics.h"
#include "src/batch/runs_journal.h"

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
  long plane_samples = 0, false_planes = 0, stuck = 0, stuck_measured = 0;
  std::vector<double> clearance, intent, intervention, time_to_goal, tilt, sigma_max, xdot_r_max;
  std::vector<double> jerk;
  std::vector<double> angle_p95, distance_p95, false_plane_error;
  std::map<std::string, long> goal_status;  // every run with a goal_status (older lines have none)
  for (const char* kind : {"reached", "collided", "stuck", "timeout", "failed", "no_goal"}) {
    goal_status[kind] = 0;
  }
  for (const nlohmann::json* r : runs) {
    if (const auto it = r->find("goal_status"); it != r->end() && it->is_string()) {
      ++goal_status[it->get<std::string>()];
    }
    collisions += (*r)["collided"].get<bool>();
    goals += (*r)["goal_reached"].get<bool>();
    if (Failed(*r)) {
      ++failures;
      continue;  // counted; its metrics describe a diverged simulation
    }
    const double c = Get(*r, "min_clearance_m");
    if (std::isfinite(c)) clearance.push_back(c);
    if (const auto it = r->find("stuck"); it != r->end() && it->is_boolean()) {
      ++stuck_measured;  // null: the run had no goal (or no telemetry to judge)
      stuck += it->get<bool>();
    }
    for (auto [key, out] : {std::pair{"intent_rms_mps", &intent},
                            std::pair{"intervention_fraction", &intervention},
                            std::pair{"max_tilt_deg", &tilt},
                            std::pair{"rms_jerk_mps3", &jerk}}) {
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
  g["goal_status"] = goal_status;
  g["rms_jerk_mps3"] = Stats(jerk);
  g["stuck"] = {{"runs", stuck}, {"runs_measured", stuck_measured},
                {"rate", Rate(stuck, stuck_measured)}};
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

std::string ReplayArguments(const std::string& mission, std::uint64_t seed, long index,
                            const std::string& law) {
  return "run " + mission + " --law " + law + " --batch-seed " + std::to_string(seed) +
         " --run-index " + std::to_string(index);
}

namespace {

std::string LawOf(const nlohmann::json& run) {
  const auto it = run.find("law");
  return it != run.end() && it->is_string() ? it->get<std::string>() : kLawOfLinesWithoutLaw;
}

// The paired comparison of law `other` with the reference law over the indices flown with both.
nlohmann::json Paired(const std::string& reference, const std::map<long, bool>& reference_collided,
                      const std::map<long, bool>& other_collided) {
  long pairs = 0, both = 0, neither = 0, only_reference = 0, only_this = 0;
  for (const auto& [index, a] : reference_collided) {
    const auto it = other_collided.find(index);
    if (it == other_collided.end()) continue;
    const bool b = it->second;
    ++pairs;
    both += a && b;
    neither += !a && !b;
    only_reference += a && !b;
    only_this += !a && b;
  }
  return {{"reference", reference},
          {"pairs", pairs},
          {"both_collided", both},
          {"neither_collided", neither},
          {"only_reference_collided", only_reference},
          {"only_this_collided", only_this},
          {"collision_rate_difference",
           Number(pairs > 0 ? static_cast<double>(only_this - only_reference) / pairs : NAN)},
          {"mcnemar_exact_p", McNemarExactP(only_reference, only_this)}};
}

}  // namespace

std::string BatchSummaryJson(const std::vector<std::string>& run_lines, const std::string& mission,
                             std::uint64_t seed, long runs_expected,
                             const std::vector<std::string>& laws, const BatchTiming& timing) {
  if (laws.empty()) throw std::invalid_argument("BatchSummaryJson: no law");
  std::map<std::string, std::size_t> law_order;
  for (std::size_t k = 0; k < laws.size(); ++k) law_order.emplace(laws[k], k);
  std::vector<nlohmann::json> runs;
  runs.reserve(run_lines.size());
  for (const std::string& line : run_lines) {
    nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
    if (!j.is_object() || !j.contains("index") || !j.contains("collided") ||
        !j.contains("goal_reached")) {
      throw std::runtime_error("not a run summary: " + line.substr(0, 80));
    }
    if (!law_order.count(LawOf(j))) {
      throw std::runtime_error("run " + j["index"].dump() + " flew law \"" + LawOf(j) +
                               "\", which is not one of the batch's laws");
    }
    runs.push_back(std::move(j));
  }
  std::sort(runs.begin(), runs.end(), [&](const nlohmann::json& a, const nlohmann::json& b) {
    const long ia = a["index"].get<long>(), ib = b["index"].get<long>();
    if (ia != ib) return ia < ib;
    return law_order.at(LawOf(a)) < law_order.at(LawOf(b));
  });
  std::vector<const nlohmann::json*> all;
  std::map<std::string, std::vector<const nlohmann::json*>> by_mode, by_law;
  std::map<std::string, std::map<long, bool>> collided_by_law;
  nlohmann::json collided = nlohmann::json::array(), failed = nlohmann::json::array();
  for (const nlohmann::json& r : runs) {
    all.push_back(&r);
    by_mode[r.value("perception_mode", "unknown")].push_back(&r);
    const std::string law = LawOf(r);
    by_law[law].push_back(&r);
    const long index = r["index"].get<long>();
    collided_by_law[law][index] = r["collided"].get<bool>();
    const std::string replay = "hoverguard " + ReplayArguments(mission, seed, index, law);
    if (r["collided"].get<bool>()) {
      collided.push_back({{"index", index}, {"law", law}, {"seed", r["seed"]},
                          {"collision", r["collision"]}, {"replay", replay}});
    }
    if (Failed(r)) {
      failed.push_back({{"index", index}, {"law", law}, {"seed", r["seed"]},
                        {"failure", r.value("failure", nlohmann::json(nullptr))},
                        {"replay", replay}});
    }
  }
  nlohmann::json s;
  s["mission"] = mission;
  s["seed"] = seed;
  s["laws"] = laws;
  s["runs_expected"] = runs_expected;
  s["complete"] = static_cast<long>(runs.size()) == runs_expected;
  s["all"] = Group(all);
  nlohmann::json modes = nlohmann::json::object();
  for (const auto& [mode, group] : by_mode) modes[mode] = Group(group);
  s["by_perception_mode"] = modes;
  nlohmann::json law_table = nlohmann::json::object();
  for (const std::string& law : laws) {
    nlohmann::json g = Group(by_law[law]);
    g["paired"] = law == laws.front()
                      ? nlohmann::json(nullptr)
                      : Paired(laws.front(), collided_by_law[laws.front()], collided_by_law[law]);
    law_table[law] = std::move(g);
  }
  s["by_law"] = law_table;
  s["collided_runs"] = collided;
  s["failed_runs"] = failed;
  s["timing"] = {{"wall_s", Number(timing.wall_s)},
                 {"cpu_s", Number(timing.cpu_s)},
                 {"runs_run", timing.runs_run},
                 {"runs_per_s", Number(timing.wall_s > 0 ? timing.runs_run / timing.wall_s : NAN)},
                 {"peak_rss_mb", Number(timing.peak_rss_mb)}};
  return s.dump(2);
}

namespace {

// A JSON number with `decimals` decimals, "-" for null.
std::string Cell(const nlohmann::json& value, int decimals) {
  if (!value.is_number()) return "-";
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", decimals, value.get<double>());
  return text;
}

}  // namespace

std::string ByLawTable(const std::string& summary_json) {
  const nlohmann::json s = nlohmann::json::parse(summary_json);
  std::string out;
  char row[512];
  std::snprintf(row, sizeof row,
                "%-16s %6s %6s %-22s %6s %13s %6s %8s %7s %7s %8s %7s %7s  %s\n", "law", "runs",
                "coll", "collision rate [95%]", "fail", "clear p5/p50", "goal", "t_goal", "intent",
                "interv", "jerk", "tilt", "stuck", "vs first law: only it / only this, p");
  out += row;
  for (const std::string& law : s["laws"].get<std::vector<std::string>>()) {
    const nlohmann::json& g = s["by_law"][law];
    const nlohmann::json& rate = g["collision_rate"];
    const std::string interval = Cell(rate["estimate"], 3) + " [" + Cell(rate["ci95_lower"], 3) +
                                 ", " + Cell(rate["ci95_upper"], 3) + "]";
    const std::string clearance =
        Cell(g["min_clearance_m"]["p5"], 2) + "/" + Cell(g["min_clearance_m"]["p50"], 2);
    std::string paired = "(reference)";
    if (g["paired"].is_object()) {
      const nlohmann::json& p = g["paired"];
      paired = std::to_string(p["only_reference_collided"].get<long>()) + " / " +
               std::to_string(p["only_this_collided"].get<long>()) + ", p = " +
               Cell(p["mcnemar_exact_p"], 4);
    }
    std::snprintf(row, sizeof row,
                  "%-16s %6ld %6ld %-22s %6ld %13s %6s %8s %7s %7s %8s %7s %7s  %s\n", law.c_str(),
                  g["runs"].get<long>(), g["collisions"].get<long>(), interval.c_str(),
                  g["failures"].get<long>(), clearance.c_str(),
                  Cell(g["goal_rate"]["estimate"], 3).c_str(),
                  Cell(g["time_to_goal_s"]["p50"], 2).c_str(),
                  Cell(g["intent_rms_mps"]["mean"], 3).c_str(),
                  Cell(g["intervention_fraction"]["mean"], 3).c_str(),
                  Cell(g["rms_jerk_mps3"]["mean"], 2).c_str(), Cell(g["max_tilt_deg"]["max"], 1).c_str(),
                  Cell(g["stuck"]["rate"]["estimate"], 3).c_str(), paired.c_str());
    out += row;
  }
  return out;
}

void RequireRunRecord(const std::string& journal, long index, const std::string& law,
                      const std::string& line) {
  try {
    const nlohmann::json j = nlohmann::json::parse(line);
    (void)j.at("collided").get<bool>();
    (void)BatchSummaryJson({line}, "", 0, 1, {law}, BatchTiming{});
  } catch (const std::exception& e) {  // nlohmann's type errors, BatchSummaryJson's own
    throw std::runtime_error(journal + ": run " + std::to_string(index) + " (law " + law +
                             "): its line is not a complete run record: " + e.what());
  }
}

}  // namespace hoverguard
