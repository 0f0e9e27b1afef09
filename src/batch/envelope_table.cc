#include "src/batch/envelope_table.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <set>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "src/batch/batch_summary.h"
#include "src/batch/critical_speed.h"
#include "src/output/atomic_file.h"
#include "src/output/figure_writer.h"
#include "src/world/generators.h"

namespace hoverguard {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const std::vector<double> kLevels = {0.01, 0.5};

nlohmann::json Number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

double Get(const nlohmann::json& j, std::initializer_list<const char*> path) {
  const nlohmann::json* at = &j;
  for (const char* key : path) {
    if (!at->is_object() || !at->contains(key)) return kNaN;
    at = &(*at)[key];
  }
  return at->is_number() ? at->get<double>() : kNaN;
}

std::string Csv(double v) {
  if (!std::isfinite(v)) return "";
  char text[40];
  std::snprintf(text, sizeof text, "%.10g", v);
  return text;
}

// A swept value as JSON: the number for numeric fields, else the name.
nlohmann::json SweptValue(const SweepAxis& axis, std::size_t k) {
  return axis.numbers.empty() ? nlohmann::json(axis.values[k]) : nlohmann::json(axis.numbers[k]);
}

// The axis the envelope is plotted and the critical speed estimated against.
int SpeedAxis(const SweepGrid& grid) {
  for (std::size_t a = 0; a < grid.axes.size(); ++a) {
    if (grid.axes[a].field == "speed") return static_cast<int>(a);
  }
  return -1;
}

// "density = 0.02, perception = oracle": the values of the axes other than `skip`.
std::string Setting(const SweepGrid& grid, long cell, int skip) {
  std::string s;
  for (std::size_t a = 0; a < grid.axes.size(); ++a) {
    if (static_cast<int>(a) == skip) continue;
    s += (s.empty() ? "" : ", ") + grid.axes[a].field + " = " + grid.axes[a].values[grid.ValueIndex(cell, a)];
  }
  return s;
}

nlohmann::json Bound(double v) {
  if (std::isfinite(v)) return v;
  return v > 0 ? "above_swept_speeds" : "below_swept_speeds";
}

}  // namespace

Envelope BuildEnvelope(const EnvelopeInput& input, const std::map<RunKey, std::string>& lines) {
  const SweepGrid& grid = *input.grid;
  const long cells = grid.CellCount();
  std::map<std::pair<long, std::string>, std::vector<std::string>> groups;
  for (const auto& [key, line] : lines) groups[{key.cell, key.law}].push_back(line);

  nlohmann::json rows = nlohmann::json::array();
  std::string csv = "cell,law";
  for (const SweepAxis& a : grid.axes) csv += "," + a.field;
  csv += ",v_lim_mps,runs,collisions,collision_rate,collision_rate_ci95_lower,"
         "collision_rate_ci95_upper,failures,diverged,min_clearance_min_m,min_clearance_p1_m,"
         "min_clearance_p5_m,min_clearance_p50_m,goal_rate,time_to_goal_p50_s,"
         "intervention_fraction_mean,collisions_perception_failed,collisions_control_failed\n";
  // (cell, law) -> runs, collisions for the critical speeds
  std::map<std::pair<long, std::string>, std::pair<long, long>> counts;
  for (long c = 0; c < cells; ++c) {
    for (const std::string& law : grid.laws) {
      const auto it = groups.find({c, law});
      const std::vector<std::string> empty;
      const std::vector<std::string>& group = it == groups.end() ? empty : it->second;
      const nlohmann::json summary = nlohmann::json::parse(
          BatchSummaryJson(group, input.mission_path, input.seed, input.runs_per_cell, {law}, {}));
      const nlohmann::json& g = summary["by_law"][law];
      long diverged = 0, perception = 0, control = 0;
      for (const std::string& line : group) {
        const nlohmann::json j = nlohmann::json::parse(line);
        if (j.contains("failure") && j["failure"].is_object()) {
          const std::string kind = j["failure"].value("kind", "");
          diverged += kind == "diverged" || kind == "bound_violated";
        }
        if (j.contains("attribution") && j["attribution"].is_object()) {
          const std::string failed = j["attribution"].value("failed", "");
          perception += failed == "perception";
          control += failed == "control";
        }
      }
      nlohmann::json row;
      row["cell"] = c;
      row["law"] = law;
      nlohmann::json swept = nlohmann::json::object();
      for (std::size_t a = 0; a < grid.axes.size(); ++a) {
        swept[grid.axes[a].field] = SweptValue(grid.axes[a], grid.ValueIndex(c, a));
      }
      row["swept"] = swept;
      const double v_lim = input.v_lim_mps.at(static_cast<std::size_t>(c));
      row["v_lim_mps"] = Number(v_lim);
      row["runs"] = g["runs"];
      row["runs_expected"] = input.runs_per_cell;
      row["collisions"] = g["collisions"];
      row["collision_rate"] = g["collision_rate"];
      row["failures"] = g["failures"];
      row["diverged"] = diverged;
      row["min_clearance_m"] = g["min_clearance_m"];
      row["goal_rate"] = g["goal_rate"];
      row["time_to_goal_s"] = g["time_to_goal_s"];
      row["intervention_fraction"] = g["intervention_fraction"];
      row["collisions_attributed"] = {{"perception_failed", perception}, {"control_failed", control}};
      counts[{c, law}] = {g["runs"].get<long>(), g["collisions"].get<long>()};
      csv += std::to_string(c) + "," + law;
      for (std::size_t a = 0; a < grid.axes.size(); ++a) {
        csv += "," + grid.axes[a].values[grid.ValueIndex(c, a)];
      }
      for (double v : {v_lim, Get(g, {"runs"}), Get(g, {"collisions"}),
                       Get(g, {"collision_rate", "estimate"}), Get(g, {"collision_rate", "ci95_lower"}),
                       Get(g, {"collision_rate", "ci95_upper"}), Get(g, {"failures"}),
                       static_cast<double>(diverged), Get(g, {"min_clearance_m", "min"}),
                       Get(g, {"min_clearance_m", "p1"}), Get(g, {"min_clearance_m", "p5"}),
                       Get(g, {"min_clearance_m", "p50"}), Get(g, {"goal_rate", "estimate"}),
                       Get(g, {"time_to_goal_s", "p50"}), Get(g, {"intervention_fraction", "mean"}),
                       static_cast<double>(perception), static_cast<double>(control)}) {
        csv += "," + Csv(v);
      }
      csv += "\n";
      rows.push_back(std::move(row));
    }
  }

  // Critical speeds: per law and setting of the other axes, over the speed axis.
  nlohmann::json critical = nlohmann::json::array();
  std::string text;
  const int speed = SpeedAxis(grid);
  if (speed >= 0 && grid.axes[speed].values.size() >= 2) {
    std::map<std::string, std::vector<long>> settings;  // setting -> its cells, by speed
    std::vector<std::string> order;
    for (long c = 0; c < cells; ++c) {
      const std::string s = Setting(grid, c, speed);
      if (!settings.count(s)) order.push_back(s);
      settings[s].push_back(c);
    }
    std::uint64_t group = 0;
    for (const std::string& law : grid.laws) {
      for (const std::string& setting : order) {
        ++group;
        std::vector<SpeedCount> speeds;
        std::set<double> v_lims;
        for (long c : settings[setting]) {
          const auto [runs, collisions] = counts[{c, law}];
          if (runs > 0) {
            speeds.push_back({grid.axes[speed].numbers[grid.ValueIndex(c, speed)], runs, collisions});
          }
          v_lims.insert(input.v_lim_mps.at(static_cast<std::size_t>(c)));
        }
        nlohmann::json entry;
        entry["law"] = law;
        entry["setting"] = setting;
        const double v_lim = v_lims.empty() ? kNaN : *v_lims.begin();
        entry["v_lim_mps"] = Number(v_lim);
        if (speeds.size() < 2) {
          entry["fit"] = nullptr;
          entry["note"] = "fewer than two speeds with runs";
          critical.push_back(entry);
          continue;
        }
        const CriticalSpeeds cs =
            EstimateCriticalSpeeds(speeds, kLevels, input.bootstrap, DeriveSeed(input.seed, 1000 + group));
        entry["fit"] = {{"model", "logistic: rate = 1 / (1 + exp(-(a + b v)))"},
                        {"a", cs.fit.a}, {"b_per_mps", cs.fit.b}, {"converged", cs.fit.converged},
                        {"bootstrap", cs.bootstrap}, {"v_min_mps", cs.v_min}, {"v_max_mps", cs.v_max},
                        {"deviance", cs.quality.deviance}, {"dof", cs.quality.dof},
                        {"p_value", Number(cs.quality.p_value)},
                        {"rejected", cs.quality.Rejected()}};
        char line[512];
        std::snprintf(line, sizeof line, "  %-14s %-34s v_lim %5.2f m/s:", law.c_str(),
                      setting.c_str(), v_lim);
        text += line;
        for (const CrossingEstimate& e : cs.crossings) {
          const std::string name = e.level == 0.01 ? "rate_1pct" : "rate_50pct";
          entry[name] = {{"level", e.level},
                         {"speed_mps", Bound(e.estimate)},
                         {"ci95_lower_mps", Bound(e.lower)},
                         {"ci95_upper_mps", Bound(e.upper)},
                         {"status", e.status},
                         {"ratio_to_v_lim", Number(e.estimate / v_lim)},
                         {"cells_below_mps", Bound(e.cells.below)},
                         {"cells_reached_mps", Bound(e.cells.above)}};
          const auto show = [](double v) {
            if (!std::isfinite(v)) return std::string(v > 0 ? ">max" : "<min");
            char t[32];
            std::snprintf(t, sizeof t, "%.2f", v);
            return std::string(t);
          };
          text += "  " + std::string(e.level == 0.01 ? "1%" : "50%") + " at " + show(e.estimate) +
                  " [" + show(e.lower) + ", " + show(e.upper) + "] (cells " + show(e.cells.below) +
                  " - " + show(e.cells.above) + ")";
        }
        if (cs.quality.Rejected()) {
          char fit[96];
          std::snprintf(fit, sizeof fit, "  logistic fit rejected (p = %.2g): read the cells", cs.quality.p_value);
          text += fit;
        }
        text += "\n";
        critical.push_back(entry);
      }
    }
  }
  nlohmann::json j;
  j["mission"] = input.mission_path;
  j["seed"] = input.seed;
  j["runs_per_cell"] = input.runs_per_cell;
  j["laws"] = grid.laws;
  nlohmann::json axes = nlohmann::json::array();
  for (const SweepAxis& a : grid.axes) axes.push_back({{"field", a.field}, {"values", a.values}});
  j["axes"] = axes;
  j["cells"] = rows;
  j["critical_speeds"] = critical;
  j["critical_speed_method"] =
      "logistic fit of the collision rate against the stick speed (ridge 0.01 on the standardised "
      "speed), 95% percentile interval of a parametric bootstrap within each cell (src/batch/"
      "critical_speed.h)";
  Envelope out;
  out.csv = csv;
  out.json = j.dump(2) + "\n";
  out.text = text;
  return out;
}

void WriteEnvelope(const std::string& dir, const EnvelopeInput& input, const Envelope& envelope) {
  namespace fs = std::filesystem;
  WriteFileAtomically((fs::path(dir) / "envelope.csv").string(), envelope.csv);
  WriteFileAtomically((fs::path(dir) / "envelope.json").string(), envelope.json);
  const SweepGrid& grid = *input.grid;
  const nlohmann::json j = nlohmann::json::parse(envelope.json);
  int x_axis = SpeedAxis(grid);
  for (std::size_t a = 0; x_axis < 0 && a < grid.axes.size(); ++a) {
    if (!grid.axes[a].numbers.empty()) x_axis = static_cast<int>(a);
  }
  // Panels: the values of the first axis other than x; curves: law x the remaining setting.
  int panel_axis = -1;
  for (std::size_t a = 0; a < grid.axes.size(); ++a) {
    if (static_cast<int>(a) != x_axis) {
      panel_axis = static_cast<int>(a);
      break;
    }
  }
  const std::size_t panels = panel_axis < 0 ? 1 : grid.axes[panel_axis].values.size();
  Figure figure;
  figure.title = "Collision rate with Wilson 95% bars";
  figure.x_label = x_axis < 0 ? "cell" : grid.axes[x_axis].field + (grid.axes[x_axis].field == "speed" ? " [m/s]" : "");
  figure.width_px = 1100;
  figure.height_px = std::min<int>(4000, 150 + 330 * static_cast<int>(panels));
  for (std::size_t p = 0; p < panels; ++p) {
    PlotPanel panel;
    panel.y_label = panel_axis < 0 ? "collision rate"
                                   : "rate, " + grid.axes[panel_axis].field + " = " +
                                         grid.axes[panel_axis].values[p];
    panel.reference_levels = {0.01, 0.5};
    std::map<std::string, PlotSeries> curves;
    std::vector<std::string> order;
    std::set<double> v_lims;
    for (const nlohmann::json& row : j["cells"]) {
      const long c = row["cell"].get<long>();
      if (panel_axis >= 0 && grid.ValueIndex(c, panel_axis) != p) continue;
      std::string rest;
      for (std::size_t a = 0; a < grid.axes.size(); ++a) {
        if (static_cast<int>(a) == x_axis || static_cast<int>(a) == panel_axis) continue;
        rest += ", " + grid.axes[a].field + " " + grid.axes[a].values[grid.ValueIndex(c, a)];
      }
      const std::string label = row["law"].get<std::string>() + rest;
      if (!curves.count(label)) order.push_back(label);
      PlotSeries& s = curves[label];
      s.label = label;
      const double x = x_axis < 0 ? static_cast<double>(c)
                                  : grid.axes[x_axis].numbers[grid.ValueIndex(c, x_axis)];
      s.x.push_back(x);
      s.y.push_back(Get(row, {"collision_rate", "estimate"}));
      const double v = Get(row, {"v_lim_mps"});
      if (std::isfinite(v)) v_lims.insert(v);
    }
    // Each curve's bars shifted a little (by its order) so that bars at one x stay apart.
    double step = INFINITY;
    if (x_axis >= 0) {
      const std::vector<double>& xs = grid.axes[x_axis].numbers;
      for (std::size_t k = 1; k < xs.size(); ++k) step = std::min(step, std::abs(xs[k] - xs[k - 1]));
    }
    if (!std::isfinite(step)) step = 1.0;
    for (std::size_t curve = 0; curve < order.size(); ++curve) {
      const std::string& label = order[curve];
      PlotSeries& s = curves[label];
      const double shift =
          0.06 * step * (static_cast<double>(curve) - 0.5 * static_cast<double>(order.size() - 1));
      // The intervals: vertical segments in the curve's colour, after a break (NaN).
      const nlohmann::json* rows = &j["cells"];
      for (const nlohmann::json& row : *rows) {
        const long c = row["cell"].get<long>();
        if (panel_axis >= 0 && grid.ValueIndex(c, panel_axis) != p) continue;
        std::string rest;
        for (std::size_t a = 0; a < grid.axes.size(); ++a) {
          if (static_cast<int>(a) == x_axis || static_cast<int>(a) == panel_axis) continue;
          rest += ", " + grid.axes[a].field + " " + grid.axes[a].values[grid.ValueIndex(c, a)];
        }
        if (row["law"].get<std::string>() + rest != label) continue;
        const double x = x_axis < 0 ? static_cast<double>(c)
                                    : grid.axes[x_axis].numbers[grid.ValueIndex(c, x_axis)];
        s.x.insert(s.x.end(), {kNaN, x + shift, x + shift});
        s.y.insert(s.y.end(), {kNaN, Get(row, {"collision_rate", "ci95_lower"}),
                               Get(row, {"collision_rate", "ci95_upper"})});
      }
      if (p > 0) s.label.clear();  // one legend, in the top panel (colours follow the order)
      panel.series.push_back(s);
    }
    for (double v : v_lims) {
      char label[64];
      std::snprintf(label, sizeof label, "v_lim = %.2f m/s", v);
      panel.series.push_back({p > 0 && v_lims.size() == 1 ? "" : label, {v, v}, {0.0, 1.0}});
    }
    figure.panels.push_back(panel);
  }
  WriteFigurePng(figure, (fs::path(dir) / "envelope.png").string());
}

}  // namespace hoverguard
