#include "src/batch/sweep_grid.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "control/parameter_checks.h"

namespace hoverguard {
namespace {

// Bounds of a numeric field's values (inclusive unless `positive`).
struct NumericRule {
  bool positive;  // > 0 (else >= lo)
  double lo;
  bool integer;
};

const std::map<std::string, NumericRule>& NumericRules() {
  static const std::map<std::string, NumericRule> rules = {
      {"speed", {true, 0.0, false}},          {"density", {false, 0.0, false}},
      {"count", {false, 0.0, true}},          {"d_star", {true, 0.0, false}},
      {"kappa_star", {true, 0.0, false}},     {"lidar_range_sigma", {false, 0.0, false}},
      {"lidar_max_range", {true, 0.0, false}}, {"wind_north", {false, -1e300, false}},
      {"wind_east", {false, -1e300, false}},
  };
  return rules;
}

std::string Short(double value) {
  char text[40];
  std::snprintf(text, sizeof text, "%.12g", value);
  return text;
}

std::string Trim(const std::string& s) {
  const std::size_t a = s.find_first_not_of(" \t");
  if (a == std::string::npos) return "";
  const std::size_t b = s.find_last_not_of(" \t");
  return s.substr(a, b - a + 1);
}

[[noreturn]] void Fail(const std::string& origin, const std::string& what) {
  throw SweepInputError(origin + ": " + what);
}

double ParseNumber(const std::string& text, const std::string& origin, const std::string& field) {
  std::size_t used = 0;
  double value = NAN;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || !std::isfinite(value)) {
    Fail(origin, field + " = \"" + text + "\": not a finite number");
  }
  return value;
}

std::vector<std::string> SplitList(const std::string& text) {
  std::vector<std::string> items;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) items.push_back(Trim(item));
  if (!text.empty() && text.back() == ',') items.push_back("");
  return items;
}

// The sweep section's line range [begin, end) of top-level lines, by text.
bool FindSection(const std::vector<std::string>& lines, std::size_t* begin, std::size_t* end) {
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string& l = lines[i];
    if (l.rfind("sweep", 0) == 0 && Trim(l.substr(5)).rfind(':', 0) == 0) {
      *begin = i;
      std::size_t j = i + 1;
      while (j < lines.size() && (lines[j].empty() || lines[j][0] == ' ' || lines[j][0] == '\t' ||
                                  lines[j][0] == '#' || lines[j][0] == '\r')) {
        ++j;
      }
      *end = j;
      return true;
    }
  }
  return false;
}

}  // namespace

const std::vector<std::string>& SweepFieldNames() {
  static const std::vector<std::string> names = {
      "speed",      "density",   "count",      "d_star", "kappa_star", "lidar_range_sigma",
      "lidar_max_range", "wind_north", "wind_east", "perception", "law"};
  return names;
}

bool SweepFieldIsNumeric(const std::string& field) { return NumericRules().count(field) > 0; }

SweepAxis ParseAxisValues(const std::string& field, const std::vector<std::string>& items,
                          const std::string& origin) {
  const auto& names = SweepFieldNames();
  if (std::find(names.begin(), names.end(), field) == names.end()) {
    std::string known;
    for (const std::string& n : names) known += (known.empty() ? "" : ", ") + n;
    Fail(origin, "unknown sweep field \"" + field + "\" (known: " + known + ")");
  }
  SweepAxis axis;
  axis.field = field;
  axis.origin = origin;
  if (items.empty()) Fail(origin, field + ": empty list of values");
  const auto rule = NumericRules().find(field);
  for (const std::string& raw : items) {
    const std::string item = Trim(raw);
    if (item.empty()) Fail(origin, field + ": empty value in the list");
    if (rule == NumericRules().end()) {
      if (field == "perception" && item != "lidar" && item != "oracle") {
        Fail(origin, field + " = \"" + item + "\": must be lidar or oracle");
      }
      if (item.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_") != std::string::npos) {
        Fail(origin, field + " = \"" + item + "\": must be a name (lower-case letters, digits, _)");
      }
      axis.values.push_back(item);
      continue;
    }
    std::vector<double> values;
    const std::size_t colon = item.find(':');
    if (colon != std::string::npos) {  // START:STOP:STEP
      const std::size_t colon2 = item.find(':', colon + 1);
      if (colon2 == std::string::npos || item.find(':', colon2 + 1) != std::string::npos) {
        Fail(origin, field + " = \"" + item + "\": a range is START:STOP:STEP");
      }
      const double start = ParseNumber(Trim(item.substr(0, colon)), origin, field);
      const double stop = ParseNumber(Trim(item.substr(colon + 1, colon2 - colon - 1)), origin, field);
      const double step = ParseNumber(Trim(item.substr(colon2 + 1)), origin, field);
      if (!(step > 0)) Fail(origin, field + " = \"" + item + "\": STEP = " + Short(step) + ": must be > 0");
      if (start > stop) {
        Fail(origin, field + " = \"" + item + "\": reversed range (START " + Short(start) +
                         " > STOP " + Short(stop) + ")");
      }
      const double steps = (stop - start) / step;
      if (steps > 1e5) Fail(origin, field + " = \"" + item + "\": more than 100000 values");
      const long n = static_cast<long>(std::floor(steps + 1e-9)) + 1;
      for (long k = 0; k < n; ++k) values.push_back(std::stod(Short(start + k * step)));
    } else {
      values.push_back(ParseNumber(item, origin, field));
    }
    for (double v : values) {
      const NumericRule& r = rule->second;
      if (r.positive ? !(v > 0) : !(v >= r.lo)) {
        Fail(origin, field + " = " + Short(v) + ": must be " + (r.positive ? "> 0" : ">= 0"));
      }
      if (r.integer && v != std::floor(v)) Fail(origin, field + " = " + Short(v) + ": must be an integer");
      axis.numbers.push_back(v);
      axis.values.push_back(Short(v));
    }
  }
  std::set<std::string> seen;
  for (const std::string& v : axis.values) {
    if (!seen.insert(v).second) Fail(origin, field + " = " + v + ": listed twice");
  }
  return axis;
}

SweepAxis ParseVary(const std::string& text) {
  const std::string origin = "--vary " + text;
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0) Fail(origin, "expected FIELD=LIST or FIELD=START:STOP:STEP");
  const std::string field = Trim(text.substr(0, eq));
  const std::string values = Trim(text.substr(eq + 1));
  if (values.empty()) Fail(origin, field + ": empty list of values");
  return ParseAxisValues(field, SplitList(values), origin);
}

SweepMissionText SplitSweepSection(const std::string& text, const std::string& path) {
  SweepMissionText out;
  out.mission_yaml = text;
  std::vector<std::string> lines;
  {
    std::stringstream in(text);
    std::string line;
    while (std::getline(in, line)) lines.push_back(line);
  }
  std::size_t begin = 0, end = 0;
  if (!FindSection(lines, &begin, &end)) return out;
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception&) {
    return out;  // the mission loader reports the syntax error with its position
  }
  const YAML::Node section = root.IsMap() ? root["sweep"] : YAML::Node();
  if (!section || !section.IsMap()) {
    Fail(path + ":" + std::to_string(begin + 1), "sweep: expected a mapping of FIELD: values");
  }
  std::string blanked;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (i < begin || i >= end) blanked += lines[i];
    blanked += '\n';
  }
  out.mission_yaml = blanked;
  for (auto it = section.begin(); it != section.end(); ++it) {
    const std::string field = it->first.as<std::string>();
    const YAML::Node v = it->second;  // a copy: it->second lives in a temporary
    const std::string origin = path + ":" + std::to_string(v.Mark().line + 1) + ": sweep." + field;
    std::vector<std::string> items;
    if (v.IsSequence()) {
      for (const YAML::Node& item : v) {
        if (!item.IsScalar()) Fail(origin, field + ": expected scalar values");
        items.push_back(item.Scalar());
      }
    } else if (v.IsScalar()) {
      items = SplitList(v.Scalar());
    } else {
      Fail(origin, field + ": expected a list of values or START:STOP:STEP");
    }
    for (const SweepAxis& a : out.axes) {
      if (a.field == field) Fail(origin, field + ": given twice");
    }
    out.axes.push_back(ParseAxisValues(field, items, origin));
  }
  return out;
}

long SweepGrid::CellCount() const {
  long n = 1;
  for (const SweepAxis& a : axes) n *= static_cast<long>(a.values.size());
  return n;
}

std::size_t SweepGrid::ValueIndex(long cell, std::size_t a) const {
  long stride = 1;
  for (std::size_t b = axes.size(); b-- > a + 1;) stride *= static_cast<long>(axes[b].values.size());
  return static_cast<std::size_t>((cell / stride) % static_cast<long>(axes[a].values.size()));
}

std::vector<std::pair<std::string, std::string>> SweepGrid::CellValues(long cell) const {
  std::vector<std::pair<std::string, std::string>> values;
  for (std::size_t a = 0; a < axes.size(); ++a) {
    values.emplace_back(axes[a].field, axes[a].values[ValueIndex(cell, a)]);
  }
  return values;
}

const SweepAxis* SweepGrid::Axis(const std::string& field) const {
  for (const SweepAxis& a : axes) {
    if (a.field == field) return &a;
  }
  return nullptr;
}

namespace {

// Whether the world file holds an object of `type` (forest, random_boxes).
bool WorldHasType(const std::string& world_file, const std::string& type) {
  try {
    const YAML::Node root = YAML::LoadFile(world_file);
    if (!root["objects"] || !root["objects"].IsSequence()) return false;
    for (const YAML::Node& o : root["objects"]) {
      if (o.IsMap() && o["type"] && o["type"].Scalar() == type) return true;
    }
  } catch (const YAML::Exception&) {
    return false;
  }
  return false;
}

const char* WorldTypeOf(const std::string& field) {
  return field == "density" ? "forest" : field == "count" ? "random_boxes" : nullptr;
}

}  // namespace

SweepGrid MakeSweepGrid(const MissionConfig& base, const std::vector<SweepAxis>& file_axes,
                        const std::vector<SweepAxis>& vary_axes) {
  std::vector<SweepAxis> axes = file_axes;
  std::set<std::string> varied;
  for (const SweepAxis& v : vary_axes) {
    if (!varied.insert(v.field).second) Fail(v.origin, v.field + ": given twice (--vary)");
    bool replaced = false;
    for (SweepAxis& a : axes) {
      if (a.field == v.field) {
        a = v;
        replaced = true;
      }
    }
    if (!replaced) axes.push_back(v);
  }
  SweepGrid grid;
  grid.laws = base.batch.laws.empty() ? std::vector<std::string>{base.avoidance.law} : base.batch.laws;
  bool any_lidar = base.perception.mode == PerceptionMode::kLidar;
  for (const SweepAxis& a : axes) {
    if (a.field == "law") {
      grid.laws = a.values;
    } else {
      grid.axes.push_back(a);
    }
    if (a.field == "perception") {
      any_lidar = std::find(a.values.begin(), a.values.end(), "lidar") != a.values.end();
    }
  }
  if (axes.empty()) {
    throw SweepInputError(base.source +
                          ": nothing to sweep: give a `sweep:` section or --vary FIELD=VALUES");
  }
  for (const SweepAxis& a : grid.axes) {
    const std::string first = a.field + " = " + a.values.front();
    if (a.field == "speed" && base.pilot.kind != PilotKind::kCareless) {
      Fail(a.origin, first + ": the mission's pilot is " + PilotKindName(base.pilot.kind) +
                         "; the stick speed is swept for a careless pilot only");
    }
    if (const char* type = WorldTypeOf(a.field); type && !WorldHasType(base.world_file, type)) {
      Fail(a.origin, first + ": the world file " + base.world_file + " has no `" + type +
                         "` object to set it on");
    }
    if ((a.field == "wind_north" || a.field == "wind_east") && base.batch.wind.enabled) {
      Fail(a.origin, first + ": the mission's batch.wind varies the wind; remove it to sweep it");
    }
    if (a.field == "lidar_range_sigma" && !any_lidar) {
      Fail(a.origin, first + ": no cell flies lidar perception (oracle planes read no range noise)");
    }
    if (a.field == "d_star" || a.field == "kappa_star") {
      for (const std::string& law : grid.laws) {
        if (law != "hua") {
          Fail(a.origin, first + ": law " + law + " does not read " + a.field +
                             " (only hua does; sweep it with law: [hua])");
        }
      }
    }
  }
  return grid;
}

MissionConfig CellMission(const MissionConfig& base, const SweepGrid& grid, long cell) {
  MissionConfig m = base;
  m.batch.laws = grid.laws;
  std::string described;
  for (std::size_t a = 0; a < grid.axes.size(); ++a) {
    const SweepAxis& axis = grid.axes[a];
    const std::size_t k = grid.ValueIndex(cell, a);
    const std::string& text = axis.values[k];
    described += (described.empty() ? "" : ", ") + axis.field + " = " + text;
    const double v = axis.numbers.empty() ? NAN : axis.numbers[k];
    if (axis.field == "speed") {
      m.pilot.speed = v;
      m.batch.pilot_speed.enabled = false;  // drawn still (mission_variation.h), not used
    } else if (axis.field == "d_star") {
      m.avoidance.chi.d_star = v;
    } else if (axis.field == "kappa_star") {
      m.avoidance.chi.kappa_star = v;
    } else if (axis.field == "lidar_range_sigma") {
      m.perception.lidar.noise.range_sigma = v;
      m.batch.lidar_range_sigma.enabled = false;
    } else if (axis.field == "lidar_max_range") {
      m.perception.lidar.max_range = v;
    } else if (axis.field == "wind_north") {
      m.stack.wind_I.x() = v;
    } else if (axis.field == "wind_east") {
      m.stack.wind_I.y() = v;
    } else if (axis.field == "perception") {
      m.perception.mode = ParsePerceptionMode("sweep.perception", text);
      m.batch.perception_modes.clear();
    }
    // density, count: the world (CellWorldYaml)
  }
  try {
    m.Validate();
  } catch (const std::invalid_argument& e) {
    throw SweepInputError(base.source + ": sweep cell " + std::to_string(cell) + " (" + described +
                          "): " + e.what());
  }
  return m;
}

std::optional<std::string> CellWorldYaml(const MissionConfig& base, const SweepGrid& grid,
                                         long cell) {
  bool any = false;
  for (const SweepAxis& a : grid.axes) any = any || WorldTypeOf(a.field) != nullptr;
  if (!any) return std::nullopt;
  YAML::Node root;
  try {
    root = YAML::LoadFile(base.world_file);
  } catch (const YAML::Exception& e) {
    throw SweepInputError(base.world_file + ": cannot be read for the sweep: " + e.what());
  }
  for (std::size_t a = 0; a < grid.axes.size(); ++a) {
    const char* type = WorldTypeOf(grid.axes[a].field);
    if (type == nullptr) continue;
    const std::string& value = grid.axes[a].values[grid.ValueIndex(cell, a)];
    bool set = false;
    for (YAML::Node o : root["objects"]) {
      if (o.IsMap() && o["type"] && o["type"].Scalar() == type) {
        o[grid.axes[a].field] = value;
        set = true;
      }
    }
    if (!set) {
      throw SweepInputError(base.world_file + ": no `" + type + "` object to set " +
                            grid.axes[a].field + " = " + value + " on");
    }
  }
  YAML::Emitter out;
  out << root;
  return std::string(out.c_str()) + "\n";
}

}  // namespace hoverguard
