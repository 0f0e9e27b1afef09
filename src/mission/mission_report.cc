#include "src/mission/mission_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <nlohmann/json.hpp>


namespace hoverguard {
namespace {

constexpr std::size_t kInterventionListed = 10;  // intervention_by_obstacle.largest

nlohmann::json Number(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

nlohmann::json Vector(const Eigen::Vector3d& v) { return {Number(v.x()), Number(v.y()), Number(v.z())}; }

void Commit(const std::string& tmp, const std::string& path) {
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error(path + ": cannot be written (rename from " + tmp + " failed)");
  }
}

nlohmann::json SummaryObject(const MissionResult& r) {
  nlohmann::json s;
  s["mission"] = r.mission;
  s["world"] = r.world;
  s["seed"] = r.seed;
  s["perception_mode"] = r.perception;
  s["law"] = r.law;
  s["duration_s"] = Number(r.duration);
  s["completed"] = r.completed;
  if (r.failure.kind == FailureKind::kNone) {
    s["failure"] = nullptr;
  } else {
    s["failure"] = {{"kind", FailureKindName(r.failure.kind)},
                    {"time_s", Number(r.failure.time)},
                    {"message", r.failure.message}};
  }
  s["collided"] = r.collided;
  if (r.collided) {
    s["collision"] = {{"time_s", Number(r.collision.time)},
                      {"position", Vector(r.collision.p_I)},
                      {"contact", Vector(r.collision.contact_I)},
                      {"obstacle_id", r.collision.object_id},
                      {"obstacle", r.collision_object},
                      {"swept_only", r.collision.swept_only},
                      {"inside", r.collision.inside}};
  } else {
    s["collision"] = nullptr;
  }
  s["collision_count"] = r.collision_count;  // contact episodes, also after the first
  s["collision_steps"] = r.collision_steps;
  s["contact_time_s"] = Number(r.contact_time_s);
  s["min_clearance_m"] = Number(r.min_clearance_m);
  s["min_clearance_time_s"] = Number(r.min_clearance_time);
  s["min_clearance_position"] =
      std::isfinite(r.min_clearance_m) ? Vector(r.min_clearance_p_I) : nlohmann::json(nullptr);
  s["goal_reached"] = r.goal_reached;
  s["time_to_goal_s"] = r.goal_reached ? Number(r.time_to_goal_s) : nlohmann::json(nullptr);
  s["intent_rms_mps"] = Number(r.intent_rms_mps);
  s["intervention_fraction"] = Number(r.intervention_fraction);
  s["max_tilt_deg"] = Number(r.max_tilt_deg);
  s["max_speed_mps"] = Number(r.max_speed_mps);
  s["thrust_saturated_fraction"] = Number(r.thrust_saturated_fraction);
  s["mean_planes"] = Number(r.mean_planes);
  s["braking"] = {{"deceleration_mps2", Number(r.braking.deceleration)},
                  {"latency_s", Number(r.braking.latency)},
                  {"stop_distance_m", Number(r.braking.stop_distance)},
                  {"sensing_range_m", Number(r.sensing_range_m)},
                  {"max_safe_stick_speed_mps", Number(r.max_safe_stick_speed_mps)}};
  const PerceptionErrors& p = r.perception_errors;
  s["perception"] = {{"samples", p.samples},
                     {"scored_by_ray", p.scored_by_ray},
                     {"scored_by_true_plane", p.scored_by_true_plane},
                     {"angle_p95_deg", Number(p.angle_p95_deg)},
                     {"angle_max_deg", Number(p.angle_max_deg)},
                     {"distance_p95_m", Number(p.distance_p95_m)},
                     {"distance_max_m", Number(p.distance_max_m)},
                     {"false_planes", p.false_planes},
                     {"false_plane_max_error_m", Number(p.false_plane_max_error_m)},
                     {"updates", r.perception_updates},
                     {"map_rejected_points", r.map_rejected_points}};
  const AvoidanceExtremes& e = r.extremes;
  const auto plane = [](int id) { return id >= 0 ? nlohmann::json(id) : nlohmann::json(nullptr); };
  s["avoidance"] = {{"sigma_max_mps",
                     {{"value", Number(e.sigma_max)},
                      {"time_s", Number(e.sigma_max_time)},
                      {"plane_id", plane(e.sigma_max_plane)}}},
                    {"xdot_r_max_mps",
                     {{"value", Number(e.xdot_r_max)},
                      {"time_s", Number(e.xdot_r_max_time)},
                      {"plane_id", plane(e.xdot_r_max_plane)}}}};
  const StageTiming& t = r.timing;
  s["timing"] = {{"real_time_factor", Number(t.real_time_factor)},
                 {"wall_ms", Number(t.total_ms)},
                 {"cpu_ms", Number(t.cpu_ms)},
                 {"stages_ms",
                  {{"dynamics", Number(t.dynamics_ms)},
                   {"control", Number(t.control_ms)},
                   {"lidar", Number(t.lidar_ms)},
                   {"map", Number(t.map_ms)},
                   {"planes", Number(t.planes_ms)},
                   {"validation", Number(t.validation_ms)}}}};
  s["validation"] = {{"steps", r.steps},
                     {"checked_steps", r.checked_steps},
                     {"skipped_steps", std::max(0L, r.steps - r.checked_steps)},
                     {"clearance_queries", r.clearance_queries}};
  const auto name_of = [&](int id) {
    return id >= 0 && id < static_cast<int>(r.object_names.size())
               ? nlohmann::json(r.object_names[static_cast<std::size_t>(id)])
               : nlohmann::json(nullptr);
  };
  const auto id_or_null = [](int id) { return id >= 0 ? nlohmann::json(id) : nlohmann::json(nullptr); };
  s["goal_status"] = GoalStatusName(r.goal_status);
  if (r.goal_status == GoalStatus::kStuck) {
    nlohmann::json in_front = nlohmann::json::array();
    for (const ObstacleInFront& o : r.stuck.obstacles) {
      in_front.push_back({{"obstacle_id", o.object_id}, {"obstacle", o.name},
                          {"clearance_m", Number(o.clearance_m)}});
    }
    s["stuck_at"] = {{"time_s", Number(r.stuck.time_s)},
                  {"position", Vector(r.stuck.p_I)},
                  {"goal_distance_m", Number(r.stuck.goal_distance_m)},
                  {"obstacles_in_front", in_front}};
  } else {
    s["stuck_at"] = nullptr;
  }
  const ClearanceApart& a = r.clearance_apart;
  s["clearance_apart"] = {
      {"ground_min_m", Number(a.ground_min_m)},
      {"ground_min_time_s", std::isfinite(a.ground_min_m) ? Number(a.ground_min_time_s) : nlohmann::json(nullptr)},
      {"obstacle_min_m", Number(a.obstacle_min_m)},
      {"obstacle_min_time_s", std::isfinite(a.obstacle_min_m) ? Number(a.obstacle_min_time_s) : nlohmann::json(nullptr)},
      {"obstacle_id", id_or_null(a.obstacle_min_id)},
      {"obstacle", name_of(a.obstacle_min_id)}};
  nlohmann::json listed = nlohmann::json::array();
  for (std::size_t i = 0; i < r.intervention_by_obstacle.size() && i < kInterventionListed; ++i) {
    const ObstacleIntervention& o = r.intervention_by_obstacle[i];
    listed.push_back({{"obstacle_id", o.object_id}, {"obstacle", o.name}, {"ground", o.ground},
                      {"fraction", Number(o.fraction)}});
  }
  s["intervention_by_obstacle"] = {
      {"ground_fraction", Number(r.intervention_ground_fraction)},
      {"obstacles_fraction", Number(r.intervention_obstacles_fraction)},
      {"limits_fraction", Number(r.intervention_limits_fraction)},
      {"unattributed_fraction", Number(r.intervention_unattributed_fraction)},
      {"obstacles_with_share", r.intervention_by_obstacle.size()},
      {"largest", listed}};
  // Injected faults (issue 14), only when the mission has any: a mission without faults writes
  // the summary it always did.
  if (!r.faults.empty()) s["faults"] = nlohmann::json::parse(FaultRecordsJson(r.faults));
  return s;
}

// A number as CsvWriter writes it (src/output/csv_writer.h).
std::string CsvNumber(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.10g", value);
  return buffer;
}

// A text cell, quoted (RFC 4180) when it holds a comma, a quote or a line break.
std::string CsvText(const std::string& text) {
  if (text.find_first_of(",\"\r\n") == std::string::npos) return text;
  std::string out = "\"";
  for (const char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

// One row, in kTelemetryColumns' order.
std::vector<std::string> TelemetryCells(const TelemetrySample& s,
                                        const std::vector<std::string>& names) {
  const auto name = [&](int id) {
    return id >= 0 && id < static_cast<int>(names.size()) ? CsvText(names[static_cast<std::size_t>(id)])
                                                          : std::string();
  };
  std::vector<std::string> cells;
  cells.reserve(kTelemetryColumnCount);
  for (const double v : {s.t, s.p_I.x(), s.p_I.y(), s.p_I.z(), s.v_I.x(), s.v_I.y(), s.v_I.z(),
                         s.rpy.x(), s.rpy.y(), s.rpy.z(), s.thrust, s.stick_I.x(), s.stick_I.y(),
                         s.stick_I.z(), s.limited_I.x(), s.limited_I.y(), s.limited_I.z(),
                         s.xdot_r_I.x(), s.xdot_r_I.y(), s.xdot_r_I.z(),
                         static_cast<double>(s.planes), s.sigma_sum, s.sigma_max, s.clearance}) {
    cells.push_back(CsvNumber(v));
  }
  cells.push_back(std::to_string(s.nearest_id));
  cells.push_back(name(s.nearest_id));
  cells.push_back(CsvNumber(s.ground_clearance));
  cells.push_back(CsvNumber(s.obstacle_clearance));
  cells.push_back(std::to_string(s.obstacle_id));
  cells.push_back(name(s.obstacle_id));
  return cells;
}

void WriteTelemetryCsv(const MissionResult& r, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  for (std::size_t i = 0; i < kTelemetryColumnCount; ++i) out << (i ? "," : "") << kTelemetryColumns[i];
  out << '\n';
  for (const TelemetrySample& s : r.telemetry) {
    const std::vector<std::string> cells = TelemetryCells(s, r.object_names);
    if (cells.size() != kTelemetryColumnCount) {
      throw std::logic_error(path + ": a row of " + std::to_string(cells.size()) + " cells for " +
                             std::to_string(kTelemetryColumnCount) + " columns");
    }
    for (std::size_t i = 0; i < cells.size(); ++i) out << (i ? "," : "") << cells[i];
    out << '\n';
  }
  out.flush();
  out.close();
  if (out.fail()) throw std::runtime_error(path + ": write failed");
}

}  // namespace

std::string MissionSummaryJson(const MissionResult& result, int indent) {
  return SummaryObject(result).dump(indent);
}

std::string MissionSummaryText(const MissionResult& r) {
  char line[512];
  std::ostringstream out;
  if (r.failure.kind != FailureKind::kNone) {
    std::snprintf(line, sizeof line, "FAILED (%s) at t = %.3f s: ", FailureKindName(r.failure.kind),
                  r.failure.time);
    out << line << r.failure.message << "\n";
  }
  if (r.collided) {
    std::snprintf(line, sizeof line,
                  "COLLISION at t = %.3f s with %s (object %d) at (%.2f, %.2f, %.2f)\n",
                  r.collision.time, r.collision_object.c_str(), r.collision.object_id,
                  r.collision.p_I.x(), r.collision.p_I.y(), r.collision.p_I.z());
    out << line;
    std::snprintf(line, sizeof line, "contacts: %ld episode(s), %ld step(s), %.3f s in contact\n",
                  r.collision_count, r.collision_steps, r.contact_time_s);
  } else {
    std::snprintf(line, sizeof line, "no collision in %.1f s (%s perception, seed %llu)\n",
                  r.duration, r.perception.c_str(), static_cast<unsigned long long>(r.seed));
  }
  out << line;
  std::snprintf(line, sizeof line, "min clearance %.3f m at t = %.2f s; max speed %.2f m/s, max tilt %.1f deg\n",
                r.min_clearance_m, r.min_clearance_time, r.max_speed_mps, r.max_tilt_deg);
  out << line;
  if (r.goal_enabled) {
    if (r.goal_reached) {
      std::snprintf(line, sizeof line, "goal reached at t = %.2f s\n", r.time_to_goal_s);
    } else if (r.goal_status == GoalStatus::kStuck) {
      std::snprintf(line, sizeof line,
                    "goal not reached: stuck at t = %.1f s at (%.2f, %.2f, %.2f), %.1f m from the "
                    "goal, before", r.stuck.time_s, r.stuck.p_I.x(), r.stuck.p_I.y(),
                    r.stuck.p_I.z(), r.stuck.goal_distance_m);
      out << line;
      if (r.stuck.obstacles.empty()) out << " nothing within d*";
      for (std::size_t i = 0; i < r.stuck.obstacles.size(); ++i) {
        std::snprintf(line, sizeof line, "%s %s (%.2f m)", i ? "," : "",
                      r.stuck.obstacles[i].name.c_str(), r.stuck.obstacles[i].clearance_m);
        out << line;
      }
      std::snprintf(line, sizeof line, "\n");
    } else {
      std::snprintf(line, sizeof line, "goal not reached (%s)\n", GoalStatusName(r.goal_status));
    }
    out << line;
  }
  std::snprintf(line, sizeof line,
                "intent RMS %.2f m/s, intervention %.0f%% of the time (for the ground %.0f%%, other "
                "obstacles %.0f%%, limits alone %.0f%%, unattributed %.0f%%), thrust saturated %.1f%%\n",
                r.intent_rms_mps, 100.0 * r.intervention_fraction,
                100.0 * r.intervention_ground_fraction, 100.0 * r.intervention_obstacles_fraction,
                100.0 * r.intervention_limits_fraction, 100.0 * r.intervention_unattributed_fraction,
                100.0 * r.thrust_saturated_fraction);
  out << line;
  const ClearanceApart& apart = r.clearance_apart;
  if (std::isfinite(apart.ground_min_m) || std::isfinite(apart.obstacle_min_m)) {
    const std::string obstacle =
        apart.obstacle_min_id >= 0 && apart.obstacle_min_id < static_cast<int>(r.object_names.size())
            ? " (" + r.object_names[static_cast<std::size_t>(apart.obstacle_min_id)] + ")"
            : "";
    std::snprintf(line, sizeof line,
                  "clearance apart (telemetry samples): ground %.2f m, other obstacles %.2f m%s\n",
                  apart.ground_min_m, apart.obstacle_min_m, obstacle.c_str());
    out << line;
  }
  if (r.perception == "lidar") {
    const PerceptionErrors& p = r.perception_errors;
    if (p.samples == 0) {
      out << "planes vs ground truth: no plane within d* (0 samples)\n";
    } else {
      std::snprintf(line, sizeof line,
                    "planes vs ground truth: p95 angle %.2f deg, p95 distance %.3f m (%ld samples, "
                    "%ld false planes)\n",
                    p.angle_p95_deg, p.distance_p95_m, p.samples, p.false_planes);
      out << line;
    }
  }
  if (r.map_rejected_points > 0) {
    std::snprintf(line, sizeof line,
                  "warning: the local map could not store %ld lidar returns (non-finite or out of "
                  "its key range)\n", r.map_rejected_points);
    out << line;
  }
  out << FaultRecordsText(r.faults);
  std::snprintf(line, sizeof line, "%.0fx real time (%.0f ms wall)\n", r.timing.real_time_factor,
                r.timing.total_ms);
  out << line;
  return out.str();
}

void WriteMissionOutputs(const MissionResult& r, const std::string& out_dir) {
  const std::string csv_path = out_dir + "/telemetry.csv";
  WriteTelemetryCsv(r, csv_path + ".tmp");
  const std::string json_path = out_dir + "/summary.json";
  {
    std::ofstream out(json_path + ".tmp");
    if (!out) throw std::runtime_error(json_path + ".tmp: cannot be opened for writing");
    out << MissionSummaryJson(r) << "\n";
    out.close();
    if (!out) throw std::runtime_error(json_path + ".tmp: write failed");
  }
  Commit(csv_path + ".tmp", csv_path);
  Commit(json_path + ".tmp", json_path);
}

}  // namespace hoverguard
