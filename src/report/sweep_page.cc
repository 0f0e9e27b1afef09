#include "src/report/sweep_page.h"

#include <algorithm>
#include <map>
#include <stdexcept>
#include <tuple>

#include <nlohmann/json.hpp>

#include "src/report/replay_page.h"
#include "src/report/report_assets.h"

namespace hoverguard {

using nlohmann::json;

std::vector<SweepReplayLink> SelectSweepRunsToReplay(const SweepGrid& grid,
                                                     const std::map<RunKey, std::string>& lines,
                                                     std::size_t limit) {
  const SweepAxis* speed_axis = grid.Axis("speed");
  const std::size_t speed =
      speed_axis ? static_cast<std::size_t>(speed_axis - grid.axes.data()) : grid.axes.size();
  // A curve: (law, the cell's values on every axis but speed). Its candidate: the collided run
  // of the slowest speed (by value: an axis may list its speeds in any order), then the smallest
  // index.
  struct Candidate {
    double speed = 0.0;
    std::size_t speed_index = 0;
    RunKey key;
  };
  std::map<std::pair<std::string, std::string>, Candidate> first;
  std::map<std::string, std::size_t> setting_order;  // setting -> its first cell
  for (const auto& [key, line] : lines) {
    json run;
    try {
      run = json::parse(line);
    } catch (const json::parse_error& e) {
      throw std::invalid_argument("sweep run (cell " + std::to_string(key.cell) + ", index " +
                                  std::to_string(key.index) + ", law " + key.law +
                                  "): not JSON (" + e.what() + ")");
    }
    std::string setting;
    for (std::size_t a = 0; a < grid.axes.size(); ++a) {
      if (a == speed) continue;
      setting += grid.axes[a].field + "=" + grid.axes[a].values[grid.ValueIndex(key.cell, a)] + " ";
    }
    if (!speed_axis) setting += "cell " + std::to_string(key.cell);
    setting_order.emplace(setting, static_cast<std::size_t>(key.cell));
    if (!run.is_object() || !run.value("collided", false)) continue;
    const std::size_t v = speed_axis ? grid.ValueIndex(key.cell, speed) : 0;
    const double value = speed_axis ? speed_axis->numbers.at(v) : 0.0;
    auto [it, inserted] = first.try_emplace({key.law, setting}, Candidate{value, v, key});
    if (!inserted && std::tie(value, key.index) < std::tie(it->second.speed, it->second.key.index)) {
      it->second = {value, v, key};
    }
  }
  std::vector<std::pair<std::size_t, std::string>> settings;
  for (const auto& [setting, cell] : setting_order) settings.emplace_back(cell, setting);
  std::sort(settings.begin(), settings.end());
  std::vector<SweepReplayLink> out;
  for (const std::string& law : grid.laws) {
    for (const auto& [cell, setting] : settings) {
      const auto it = first.find({law, setting});
      if (it == first.end() || out.size() >= limit) continue;
      const RunKey& key = it->second.key;
      std::string reason = "first collision";
      if (speed_axis) reason += " at " + speed_axis->values[it->second.speed_index] + " m/s";
      if (!setting.empty() && speed_axis) reason += ", " + setting.substr(0, setting.size() - 1);
      out.push_back({key.cell, key.index, law, reason, ""});
    }
  }
  return out;
}

std::string SweepPageHtml(const std::string& title, const std::string& envelope_json,
                          const std::vector<SweepReplayLink>& replays) {
  json data;
  data["title"] = title;
  try {
    data["envelope"] = json::parse(envelope_json);
  } catch (const json::parse_error& e) {
    throw std::invalid_argument(std::string("envelope.json: not JSON (") + e.what() + ")");
  }
  json links = json::array();
  for (const SweepReplayLink& r : replays) {
    links.push_back({{"cell", r.cell}, {"index", r.index}, {"law", r.law}, {"reason", r.reason},
                     {"href", r.href}});
  }
  data["replays"] = std::move(links);
  using namespace report_assets;
  return FillTemplate(kSweepHtml, {{"/*HG:DATA*/", ScriptSafe(data.dump())},
                                   {"/*HG:JS*/", ScriptSafe(kSweepJs)}});
}

}  // namespace hoverguard
