#include "src/report/batch_page.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <tuple>

#include <nlohmann/json.hpp>

#include "src/batch/batch_statistics.h"
#include "src/report/replay_page.h"
#include "src/report/report_assets.h"

namespace hoverguard {
namespace {

using nlohmann::json;

json ParseRun(const std::string& line, std::size_t k) {
  json run;
  try {
    run = json::parse(line);
  } catch (const json::parse_error& e) {
    throw std::invalid_argument("runs line " + std::to_string(k + 1) + ": not JSON (" + e.what() + ")");
  }
  if (!run.is_object() || !run.contains("index") || !run["index"].is_number_integer() ||
      !run.contains("law") || !run["law"].is_string()) {
    throw std::invalid_argument("runs line " + std::to_string(k + 1) +
                                ": not a run (needs an integer \"index\" and a string \"law\")");
  }
  return run;
}

bool Flag(const json& run, const char* key) {
  return run.contains(key) && run[key].is_boolean() && run[key].get<bool>();
}

double NumberOr(const json& run, const char* key, double otherwise) {
  return run.contains(key) && run[key].is_number() ? run[key].get<double>() : otherwise;
}

std::string PerceptionOf(const json& run) {
  return run.contains("perception_mode") && run["perception_mode"].is_string()
             ? run["perception_mode"].get<std::string>()
             : "?";
}

}  // namespace

std::vector<BatchReplayLink> SelectRunsToReplay(const std::vector<std::string>& lines,
                                                std::size_t lowest) {
  std::vector<BatchReplayLink> out;
  std::vector<std::tuple<double, long, std::string>> others;
  for (std::size_t k = 0; k < lines.size(); ++k) {
    const json run = ParseRun(lines[k], k);
    const long index = run["index"].get<long>();
    const std::string law = run["law"].get<std::string>();
    if (Flag(run, "collided")) {
      out.push_back({index, law, "collided", ""});
    } else if (Flag(run, "completed")) {
      const double clearance = NumberOr(run, "min_clearance_m", INFINITY);
      if (std::isfinite(clearance)) others.emplace_back(clearance, index, law);
    }
  }
  std::sort(others.begin(), others.end());
  for (std::size_t i = 0; i < others.size() && i < lowest; ++i) {
    out.push_back({std::get<1>(others[i]), std::get<2>(others[i]), "lowest clearance", ""});
  }
  return out;
}

std::vector<BatchGroup> GroupRuns(const std::vector<std::string>& lines) {
  std::map<std::pair<std::string, std::string>, BatchGroup> groups;
  for (std::size_t k = 0; k < lines.size(); ++k) {
    const json run = ParseRun(lines[k], k);
    BatchGroup& g = groups[{PerceptionOf(run), run["law"].get<std::string>()}];
    g.perception = PerceptionOf(run);
    g.law = run["law"].get<std::string>();
    ++g.runs;
    if (Flag(run, "collided")) ++g.collisions;
    if (!Flag(run, "completed")) ++g.failures;
  }
  std::vector<BatchGroup> out;
  for (auto& [key, g] : groups) {
    const ProportionInterval p = WilsonInterval(g.collisions, g.runs);
    g.rate = p.estimate;
    g.lower = p.lower;
    g.upper = p.upper;
    out.push_back(g);
  }
  return out;
}

std::string BatchPageHtml(const std::string& title, const std::vector<std::string>& lines,
                          const std::vector<BatchReplayLink>& replays) {
  json data;
  data["title"] = title;
  json runs = json::array();
  for (std::size_t k = 0; k < lines.size(); ++k) {
    const json run = ParseRun(lines[k], k);
    // The table's columns only (a run's line also holds its perception scores, timing, ...).
    json row;
    for (const char* key : {"index", "law", "perception_mode", "seed", "completed", "collided",
                            "min_clearance_m", "min_clearance_time_s", "max_speed_mps",
                            "goal_reached", "time_to_goal_s", "intervention_fraction",
                            "max_tilt_deg", "stuck", "goal_status"}) {
      row[key] = run.contains(key) ? run[key] : json(nullptr);
    }
    // 64-bit seeds as text: JavaScript's numbers are doubles.
    if (row["seed"].is_number_integer()) row["seed"] = row["seed"].dump();
    row["obstacle"] = run.contains("collision") && run["collision"].is_object()
                          ? run["collision"].value("obstacle", "")
                          : "";
    row["failure"] = run.contains("failure") && run["failure"].is_object()
                         ? run["failure"].value("kind", "")
                         : "";
    runs.push_back(std::move(row));
  }
  data["runs"] = std::move(runs);
  json groups = json::array();
  for (const BatchGroup& g : GroupRuns(lines)) {
    groups.push_back({{"perception", g.perception}, {"law", g.law}, {"runs", g.runs},
                      {"collisions", g.collisions}, {"failures", g.failures},
                      {"rate", g.rate}, {"lower", g.lower}, {"upper", g.upper}});
  }
  data["groups"] = std::move(groups);
  json links = json::array();
  for (const BatchReplayLink& r : replays) {
    links.push_back({{"index", r.index}, {"law", r.law}, {"reason", r.reason}, {"href", r.href}});
  }
  data["replays"] = std::move(links);
  using namespace report_assets;
  return FillTemplate(kReportHtml, {{"/*HG:DATA*/", ScriptSafe(data.dump())},
                                    {"/*HG:JS*/", ScriptSafe(kReportJs)}});
}

}  // namespace hoverguard
