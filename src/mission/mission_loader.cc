#include "src/mission/mission_loader.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <system_error>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "sensing/beam_pattern.h"
#include "src/faults/fault_reader.h"
#include "src/mission/stick_profile_csv.h"
#include "src/world/frames.h"
#include "src/world/yaml_reader.h"

namespace hoverguard {
namespace {

namespace fs = std::filesystem;
using namespace strict_yaml;  // Context, MapReader and the scalar readers (yaml_reader.h)

constexpr std::uintmax_t kMaxMissionFileBytes = 1u << 20;
constexpr double kDefaultControlRateHz = 500.0;  // MissionConfig::MissionFlightStack(): 2 x 1 ms
constexpr double kPi = 3.14159265358979323846;

// ---- readers ----

// A rate or a ratio in a message: 6 significant digits ("333.333", not "333.3333333333333").
std::string Short(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.6g", value);
  return text;
}

// Reads the optional mapping `key` of `parent` with `body(reader)`; refuses unknown keys.
template <typename F>
void Section(MapReader& parent, const std::string& key, F&& body) {
  const auto node = parent.Take(key);
  if (!node) return;
  MapReader r(parent.ctx(), *node, parent.Field(key));
  body(r);
  r.Finish();
}

// A key this configuration does not use: refused with `reason` when present.
void Refuse(MapReader& r, const std::string& key, const std::string& reason) {
  if (const auto node = r.Take(key)) r.ctx().FailValue(*node, r.Field(key), reason);
}

// An enum through its Parse function (which throws std::invalid_argument naming the field).
template <typename Enum, typename Parse>
Enum ParseEnum(MapReader& r, const std::string& key, Enum fallback, Parse parse) {
  const auto node = r.Take(key);
  if (!node) return fallback;
  const std::string field = r.Field(key);
  const std::string text = String(r.ctx(), *node, field);
  return r.ctx().Checked(*node, [&] { return parse(field, text); });
}

int Count(MapReader& r, const std::string& key, int fallback, int lo, int hi) {
  return static_cast<int>(Integer(r, key, fallback, lo, hi));
}

// A file named relative to `base_dir`, which must be a readable regular file: its resolved path.
std::string ReadFilePath(const Context& ctx, const YAML::Node& node, const std::string& field,
                         const std::string& base_dir) {
  const std::string text = String(ctx, node, field);
  if (text.empty()) ctx.FailValue(node, field, "must not be empty");
  const fs::path file(text);
  const std::string resolved =
      (file.is_absolute() ? file : fs::path(base_dir) / file).lexically_normal().string();
  std::error_code error;
  const fs::file_status status = fs::status(resolved, error);
  if (!fs::exists(status)) ctx.FailValue(node, field, "no such file (" + resolved + ")");
  if (!fs::is_regular_file(status)) ctx.FailValue(node, field, "not a regular file (" + resolved + ")");
  std::ifstream in(resolved, std::ios::binary);
  if (!in) ctx.FailValue(node, field, "cannot be read (" + resolved + ")");
  return resolved;
}

std::optional<YAML::Node> ReadGoal(MapReader& top, GoalConfig& goal) {
  const auto node = top.Take("goal");
  if (!node) return node;
  if (node->IsScalar() && node->Scalar() == "none") {
    goal.enabled = false;
    return node;
  }
  if (!node->IsMap()) {
    top.ctx().FailValue(*node, "goal", "expected a mapping {position, radius, stop} or none");
  }
  MapReader r(top.ctx(), *node, "goal");
  goal.enabled = true;
  goal.p_I = Vector<3>(r, "position", goal.p_I);
  goal.radius = Number(r, "radius", goal.radius, Sign::kPositive);
  goal.stop_at_goal = Bool(r, "stop", goal.stop_at_goal);
  r.Finish();
  return node;
}

void ReadTiming(MapReader& top, FlightStackConfig& stack) {
  Section(top, "timing", [&](MapReader& r) {
    const Context& ctx = r.ctx();
    const auto dt_node = r.Take("dt");
    if (dt_node) {
      stack.dt = CheckSign(ctx, *dt_node, r.Field("dt"), ToNumber(ctx, *dt_node, r.Field("dt")),
                           Sign::kPositive);
    }
    const auto rate_node = r.Take("control_rate_hz");
    double rate = kDefaultControlRateHz;
    if (rate_node) {
      rate = CheckSign(ctx, *rate_node, r.Field("control_rate_hz"),
                       ToNumber(ctx, *rate_node, r.Field("control_rate_hz")), Sign::kPositive);
    }
    stack.log_interval = Number(r, "log_interval", stack.log_interval, Sign::kPositive);
    // The controller runs every `decimation` dynamics steps: 1/(dt rate) must be a whole number.
    const double steps = 1.0 / (stack.dt * rate);
    const double whole = std::round(steps);
    if (!(whole >= 1.0 && whole <= 1e6 && std::abs(steps - whole) <= 1e-9 * steps)) {
      const std::string dynamics = Short(1.0 / stack.dt) + " Hz";
      if (rate_node) {
        ctx.FailValue(*rate_node, r.Field("control_rate_hz"),
                      "must divide the dynamics rate 1/timing.dt = " + dynamics +
                          " exactly (the controller runs every whole number of dynamics steps; "
                          "here 1/(dt rate) = " + Short(steps) + ")");
      }
      if (!dt_node) ctx.Fail(r.node().Mark(), r.field(), r.field() + ": inconsistent timing");
      ctx.FailValue(*dt_node, r.Field("dt"),
                    "the default control rate " + Short(rate) + " Hz (timing.control_rate_hz) "
                    "must divide 1/dt = " + dynamics + " exactly: give timing.control_rate_hz");
    }
    stack.control_decimation = static_cast<int>(whole);
  });
}

void ReadShape(MapReader& r, VehicleShape& shape) {
  const std::string kind = Choice(r, "kind", "sphere", {"sphere", "capsule"});
  shape.radius = Number(r, "radius", shape.radius, Sign::kPositive);
  if (kind == "sphere") {
    shape.kind = VehicleShapeKind::kSphere;
    Refuse(r, "length", "only for kind: capsule");
    Refuse(r, "axis", "only for kind: capsule");
  } else {
    shape.kind = VehicleShapeKind::kCapsule;
    shape.length = Number(r, "length", shape.length, Sign::kNonNegative);
    shape.axis = Choice(r, "axis", "z", {"x", "z"}) == "x" ? BodyAxis::kX : BodyAxis::kZ;
  }
}

void ReadVehicle(MapReader& top, MissionConfig& m) {
  VehicleParams& v = m.stack.vehicle;
  bool mass_or_gravity_given = false;
  bool thrust_max_given = false;
  Section(top, "vehicle", [&](MapReader& r) {
    mass_or_gravity_given = r.Has("mass") || r.Has("gravity");
    v.mass = Number(r, "mass", v.mass, Sign::kPositive);
    v.inertia_diagonal = Vector<3>(r, "inertia", v.inertia_diagonal, Sign::kPositive);
    v.gravity = Number(r, "gravity", v.gravity, Sign::kPositive);
    v.aero.drag_area = Number(r, "drag_area", v.aero.drag_area, Sign::kNonNegative);
    v.aero.ram_drag = Number(r, "ram_drag", v.aero.ram_drag, Sign::kNonNegative);
    v.aero.air_density = Number(r, "air_density", v.aero.air_density, Sign::kNonNegative);
    Section(r, "limits", [&](MapReader& l) {
      thrust_max_given = l.Has("thrust_max");
      v.limits.enabled = Bool(l, "enabled", v.limits.enabled);
      v.limits.thrust_min = Number(l, "thrust_min", v.limits.thrust_min, Sign::kNonNegative);
      v.limits.thrust_max = Number(l, "thrust_max", v.limits.thrust_max, Sign::kPositive);
      v.limits.rate_max_roll_pitch =
          Number(l, "rate_max_roll_pitch", v.limits.rate_max_roll_pitch, Sign::kPositive);
      v.limits.rate_max_yaw = Number(l, "rate_max_yaw", v.limits.rate_max_yaw, Sign::kPositive);
    });
    Section(r, "shape", [&](MapReader& s) { ReadShape(s, m.validation.shape); });
  });
  // Thrust-to-weight 2 unless given.
  if (mass_or_gravity_given && !thrust_max_given) v.limits.thrust_max = 2.0 * v.mass * v.gravity;
  // The flight stack's models follow the vehicle unless `controller` says otherwise.
  m.stack.controller.mass = v.mass;
  m.stack.observer.mass = v.mass;
  m.stack.inner_loop.inertia_diagonal = v.inertia_diagonal;
}

void ReadController(MapReader& top, FlightStackConfig& stack) {
  Section(top, "controller", [&](MapReader& r) {
    VelocityControllerParams& c = stack.controller;
    c.k1 = Number(r, "k1", c.k1, Sign::kPositive);
    c.k2 = Number(r, "k2", c.k2, Sign::kPositive);
    c.k3 = Number(r, "k3", c.k3, Sign::kPositive);
    c.alpha = Number(r, "alpha", c.alpha, Sign::kPositive);
    c.beta = Number(r, "beta", c.beta, Sign::kPositive);
    c.omega_d3 = Number(r, "omega_d3", c.omega_d3);
    c.gamma_min = Number(r, "gamma_min", c.gamma_min, Sign::kPositive);
    c.attitude_floor = Number(r, "attitude_floor", c.attitude_floor, Sign::kPositive);
    c.mass = Number(r, "mass", c.mass, Sign::kPositive);
    stack.inner_loop.k_omega = NumberOrVector<3>(r, "k_omega", stack.inner_loop.k_omega, Sign::kPositive);
    stack.inner_loop.inertia_diagonal =
        Vector<3>(r, "inertia", stack.inner_loop.inertia_diagonal, Sign::kPositive);
    stack.observer.bandwidth = Number(r, "observer_bandwidth", stack.observer.bandwidth, Sign::kPositive);
    stack.observer.mass = Number(r, "observer_mass", stack.observer.mass, Sign::kPositive);
    stack.reference_filter.bandwidth =
        Number(r, "prefilter_bandwidth", stack.reference_filter.bandwidth, Sign::kPositive);
    stack.use_true_external_force = Bool(r, "true_external_force", stack.use_true_external_force);
  });
}

void ReadBraking(MapReader& b, AvoidanceConfig& a) {
  a.braking.enabled = Bool(b, "enabled", a.braking.enabled);
  a.derive_braking = Bool(b, "derive", a.derive_braking);
  a.clamp_stick_speed = Bool(b, "clamp_stick_speed", a.clamp_stick_speed);
  if (a.derive_braking) {
    for (const char* key : {"deceleration", "latency", "stop_distance"}) {
      Refuse(b, key, "derived from the vehicle and the perception when derive is true "
                     "(set derive: false to give it)");
    }
    a.braking_safety_factor = Number(b, "safety_factor", a.braking_safety_factor, Sign::kPositive);
    a.stop_margin = Number(b, "stop_margin", a.stop_margin, Sign::kNonNegative);
    a.velocity_loop_lag = Number(b, "velocity_loop_lag", a.velocity_loop_lag, Sign::kNonNegative);
  } else {
    a.braking.deceleration = Number(b, "deceleration", a.braking.deceleration, Sign::kPositive);
    a.braking.latency = Number(b, "latency", a.braking.latency, Sign::kNonNegative);
    a.braking.stop_distance = Number(b, "stop_distance", a.braking.stop_distance, Sign::kNonNegative);
    for (const char* key : {"safety_factor", "stop_margin", "velocity_loop_lag"}) {
      Refuse(b, key, "only used when derive is true");
    }
  }
}

// Law hua's parameters: the keys of `avoidance:` besides `law` (worlds/README.md), each with its
// reader. Read when hua is the law; refused, as "a parameter of law hua", under another law.
using HuaReader = void (*)(MapReader& r, const char* key, AvoidanceConfig& a);
const std::pair<const char*, HuaReader> kHuaFields[] = {
    {"mode", [](MapReader& r, const char* k, AvoidanceConfig& a) {
       a.sigma.mode = ParseEnum(r, k, a.sigma.mode, ParseSigmaMode); }},
    {"kappa", [](MapReader& r, const char* k, AvoidanceConfig& a) {
       a.sigma.kappa = Number(r, k, a.sigma.kappa, Sign::kPositive); }},
    {"xi", [](MapReader& r, const char* k, AvoidanceConfig& a) {
       a.sigma.xi = Number(r, k, a.sigma.xi, Sign::kPositive); }},
    {"omega0", [](MapReader& r, const char* k, AvoidanceConfig& a) {
       a.sigma.omega0 = Number(r, k, a.sigma.omega0, Sign::kPositive); }},
    {"d_floor", [](MapReader& r, const char* k, AvoidanceConfig& a) {
       a.sigma.d_floor = Number(r, k, a.sigma.d_floor, Sign::kPositive); }},
    {"kappa_star", [](MapReader& r, const char* k, AvoidanceConfig& a) {
       a.chi.kappa_star = Number(r, k, a.chi.kappa_star, Sign::kPositive); }},
    {"d_star", [](MapReader& r, const char* k, AvoidanceConfig& a) {
       a.chi.d_star = Number(r, k, a.chi.d_star, Sign::kPositive); }},
    {"measure_d_dot", [](MapReader& r, const char* k, AvoidanceConfig& a) {
       a.measure_d_dot = Bool(r, k, a.measure_d_dot); }},
    {"measure_d_ddot", [](MapReader& r, const char* k, AvoidanceConfig& a) {
       a.measure_d_ddot = Bool(r, k, a.measure_d_ddot); }},
    {"release_sigma", [](MapReader& r, const char* k, AvoidanceConfig& a) {
       a.release_sigma = Number(r, k, a.release_sigma, Sign::kPositive); }},
    {"merge", [](MapReader& r, const char* k, AvoidanceConfig& a) {
       Section(r, k, [&](MapReader& m) {
         a.merge.enabled = Bool(m, "enabled", a.merge.enabled);
         a.merge.angle_deg = Number(m, "angle_deg", a.merge.angle_deg, Sign::kNonNegative);
         a.merge.offset = Number(m, "offset", a.merge.offset, Sign::kNonNegative);
       }); }},
    {"bound_reference", [](MapReader& r, const char* k, AvoidanceConfig& a) {
       a.bound_reference = Bool(r, k, a.bound_reference); }},
    {"max_reference_speed_mps", [](MapReader& r, const char* k, AvoidanceConfig& a) {
       a.max_reference_speed_mps = Number(r, k, a.max_reference_speed_mps, Sign::kPositive); }},
    {"max_reference_accel_mps2", [](MapReader& r, const char* k, AvoidanceConfig& a) {
       a.max_reference_accel_mps2 = Number(r, k, a.max_reference_accel_mps2, Sign::kPositive); }},
    {"reference_bound_knee", [](MapReader& r, const char* k, AvoidanceConfig& a) {
       a.reference_bound_knee = Number(r, k, a.reference_bound_knee, Sign::kPositive); }},
    {"braking", [](MapReader& r, const char* k, AvoidanceConfig& a) {
       Section(r, k, [&](MapReader& b) { ReadBraking(b, a); }); }},
};

// `avoidance.<law>:`, the selected law's own parameters: a mapping of plain scalars, each kept as
// written (the law reads and checks them: LawParameters, control/avoidance_law.h).
std::map<std::string, std::string> ReadLawParameters(const Context& ctx, const YAML::Node& node,
                                                     const std::string& field) {
  MapReader section(ctx, node, field);  // a mapping, no duplicate keys
  std::map<std::string, std::string> values;
  for (const auto& entry : node) {
    const std::string key = entry.first.Scalar();
    const std::string key_field = section.Field(key);
    const YAML::Node value = *section.Take(key);
    if (!value.IsScalar() || IsStringScalar(value)) {
      ctx.FailValue(value, key_field, "expected a number or true/false (a law's parameters are "
                                      "plain scalars)");
    }
    values.emplace(key, value.Scalar());
  }
  section.Finish();
  return values;
}

// `avoidance:` — `law` selects the avoidance law (its name is checked by the run, not here);
// hua is configured by the other fields of `avoidance:`, any other law by `avoidance.<law>:`.
// A section for a law that is not the selected one, and hua's fields under another law, are
// refused.
void ReadAvoidance(MapReader& top, AvoidanceConfig& a) {
  Section(top, "avoidance", [&](MapReader& r) {
    const Context& ctx = r.ctx();
    if (const auto law = r.Take("law")) {
      a.law = String(ctx, *law, r.Field("law"));
      if (a.law.empty()) ctx.FailValue(*law, r.Field("law"), "must name a law (hua, none, ...)");
    }
    const std::string selected = "(avoidance.law is " + a.law + ")";
    if (a.law == "hua") {
      for (const auto& [key, read] : kHuaFields) read(r, key, a);
      Refuse(r, "hua", "law hua takes its parameters from the fields of avoidance itself, not "
                       "from a section");
    } else {
      if (const auto section = r.Take(a.law)) {
        a.law_parameters = ReadLawParameters(ctx, *section, r.Field(a.law));
      }
      for (const auto& [key, read] : kHuaFields) Refuse(r, key, "a parameter of law hua " + selected);
    }
    // What is left: unknown keys, and the sections of laws that are not selected.
    for (const auto& entry : r.node()) {
      const std::string key = entry.first.Scalar();
      if (entry.second.IsMap() && key != "merge" && key != "braking" && key != a.law) {
        ctx.FailValue(entry.second, r.Field(key),
                      "not a key of avoidance; a law's parameters are given only for the selected "
                      "law " + selected);
      }
    }
  });
}

void ReadLidar(MapReader& r, LidarConfig& lidar) {
  const Context& ctx = r.ctx();
  const auto beams = r.Take("beams");
  const auto elevations = r.Has("elevations_deg") ? r.Take("elevations_deg") : std::nullopt;
  const auto columns_node = r.Take("columns");
  std::optional<int> columns;
  if (columns_node) {
    columns = static_cast<int>(ToInteger(ctx, *columns_node, r.Field("columns"), 1, 100000));
  }
  if (beams && elevations) {
    ctx.FailValue(*elevations, r.Field("elevations_deg"),
                  "give either beams (a preset) or elevations_deg, not both");
  }
  if (beams) {
    const long long n = ToInteger(ctx, *beams, r.Field("beams"), 1, 100000);
    if (n == 16) {
      lidar.pattern = Spinning16Pattern();
    } else if (n == 64) {
      lidar.pattern = Spinning64Pattern(columns.value_or(1024));
    } else {
      ctx.FailValue(*beams, r.Field("beams"),
                    "must be 16 or 64 (the preset patterns); give elevations_deg for any other");
    }
  }
  lidar.pattern.elevations_deg =
      NumberList(r, "elevations_deg", lidar.pattern.elevations_deg, Sign::kAny, false);
  if (columns) lidar.pattern.columns = *columns;
  lidar.rate_hz = Number(r, "rate_hz", lidar.rate_hz, Sign::kPositive);
  lidar.min_range = Number(r, "min_range", lidar.min_range, Sign::kNonNegative);
  lidar.max_range = Number(r, "max_range", lidar.max_range, Sign::kPositive);
  Section(r, "mount", [&](MapReader& m) {
    const std::string mode = Choice(m, "mode", MountModeName(lidar.mount.mode),
                                    {"gyro_stabilised", "body_fixed"});
    lidar.mount.mode = mode == "body_fixed" ? MountMode::kBodyFixed : MountMode::kGyroStabilised;
    if (m.Has("rpy")) {
      const Eigen::Vector3d rpy_deg = Vector<3>(m, "rpy", Eigen::Vector3d::Zero());
      lidar.mount.R_BS = RotationFromRollPitchYaw(rpy_deg * (kPi / 180.0));
    } else {
      m.Take("rpy");
    }
    lidar.mount.p_BS = Vector<3>(m, "position", lidar.mount.p_BS);
  });
  Section(r, "noise", [&](MapReader& n) {
    LidarNoise& noise = lidar.noise;
    noise.range_sigma = Number(n, "range_sigma", noise.range_sigma, Sign::kNonNegative);
    noise.dropout_probability = Number(n, "dropout_probability", noise.dropout_probability, Sign::kNonNegative);
    noise.spurious_probability =
        Number(n, "spurious_probability", noise.spurious_probability, Sign::kNonNegative);
    noise.spurious_max_range = Number(n, "spurious_max_range", noise.spurious_max_range, Sign::kPositive);
  });
}

void ReadPlanes(MapReader& r, PlaneExtractionParams& p) {
  const std::string clustering =
      Choice(r, "clustering", p.clustering == ClusteringMethod::kPclEuclidean ? "pcl_euclidean" : "voxel_grid",
             {"voxel_grid", "pcl_euclidean"});
  p.clustering = clustering == "pcl_euclidean" ? ClusteringMethod::kPclEuclidean : ClusteringMethod::kVoxelGrid;
  p.range_margin = Number(r, "range_margin", p.range_margin, Sign::kNonNegative);
  p.cluster_cell = Number(r, "cluster_cell", p.cluster_cell, Sign::kPositive);
  p.min_cluster_points = Count(r, "min_cluster_points", p.min_cluster_points, 1, 1000000);
  p.facing_angle_deg = Number(r, "facing_angle_deg", p.facing_angle_deg, Sign::kNonNegative);
  p.foot_view_cone_deg = Number(r, "foot_view_cone_deg", p.foot_view_cone_deg, Sign::kPositive);
  p.unseen_extension_max_tilt_deg = Number(r, "unseen_extension_max_tilt_deg",
                                           p.unseen_extension_max_tilt_deg, Sign::kNonNegative);
  p.fit_radius_min = Number(r, "fit_radius_min", p.fit_radius_min, Sign::kPositive);
  p.fit_radius_per_m = Number(r, "fit_radius_per_m", p.fit_radius_per_m, Sign::kNonNegative);
  p.fit_radius_max = Number(r, "fit_radius_max", p.fit_radius_max, Sign::kPositive);
  p.min_fit_points = Count(r, "min_fit_points", p.min_fit_points, 3, 1000000);
  p.planar_rms_max = Number(r, "planar_rms_max", p.planar_rms_max, Sign::kPositive);
  p.min_planar_extent = Number(r, "min_planar_extent", p.min_planar_extent, Sign::kPositive);
  p.min_planar_points = Count(r, "min_planar_points", p.min_planar_points, 3, 1000000);
  p.grow_lateral_steps = NumberList(r, "grow_lateral_steps", p.grow_lateral_steps, Sign::kPositive, true);
  p.min_grown_extent = Number(r, "min_grown_extent", p.min_grown_extent, Sign::kNonNegative);
  p.core_depth = Number(r, "core_depth", p.core_depth, Sign::kPositive);
  p.axis_curvature_ratio = Number(r, "axis_curvature_ratio", p.axis_curvature_ratio, Sign::kNonNegative);
  p.min_axis_points = Count(r, "min_axis_points", p.min_axis_points, 6, 1000000);
  p.axis_refine_scale = Number(r, "axis_refine_scale", p.axis_refine_scale, Sign::kPositive);
  p.axis_refine_angle_deg = Number(r, "axis_refine_angle_deg", p.axis_refine_angle_deg, Sign::kNonNegative);
  p.core_bias = Number(r, "core_bias", p.core_bias);
  p.explain_offset = Number(r, "explain_offset", p.explain_offset, Sign::kNonNegative);
  p.explain_radius = Number(r, "explain_radius", p.explain_radius, Sign::kNonNegative);
  p.explain_angle_deg = Number(r, "explain_angle_deg", p.explain_angle_deg, Sign::kNonNegative);
  p.merge_angle_deg = Number(r, "merge_angle_deg", p.merge_angle_deg, Sign::kNonNegative);
  p.merge_offset = Number(r, "merge_offset", p.merge_offset, Sign::kNonNegative);
  p.merge_max_gap = Number(r, "merge_max_gap", p.merge_max_gap, Sign::kNonNegative);
  p.curved_on_planar_angle_deg =
      Number(r, "curved_on_planar_angle_deg", p.curved_on_planar_angle_deg, Sign::kNonNegative);
}

void ReadPerception(MapReader& top, PerceptionConfig& p) {
  Section(top, "perception", [&](MapReader& r) {
    p.mode = ParseEnum(r, "mode", p.mode, ParsePerceptionMode);
    p.latency = Number(r, "latency", p.latency, Sign::kNonNegative);
    p.flow = ParseEnum(r, "flow", p.flow, ParseFlowSource);
    if (p.flow == FlowSource::kOpticalFlow) {
      Section(r, "optical_flow", [&](MapReader& f) {
        OpticalFlowConfig& flow = p.optical_flow;
        flow.rate_hz = Number(f, "rate_hz", flow.rate_hz, Sign::kPositive);
        flow.flow_sigma = Number(f, "flow_sigma", flow.flow_sigma, Sign::kNonNegative);
        flow.min_range = Number(f, "min_range", flow.min_range, Sign::kNonNegative);
        flow.max_range = Number(f, "max_range", flow.max_range, Sign::kPositive);
        flow.mount.p_BS = Vector<3>(f, "position", flow.mount.p_BS);
      });
    } else {
      Refuse(r, "optical_flow", "only for perception.flow: optical_flow");
    }
    Section(r, "lidar", [&](MapReader& l) { ReadLidar(l, p.lidar); });
    Section(r, "map", [&](MapReader& m) {
      LocalMapParams& map = p.map;
      map.resolution = Number(m, "resolution", map.resolution, Sign::kPositive);
      map.max_range = Number(m, "max_range", map.max_range, Sign::kPositive);
      map.window_radius = Number(m, "window_radius", map.window_radius, Sign::kPositive);
      map.carve_margin = Number(m, "carve_margin", map.carve_margin, Sign::kNonNegative);
      map.azimuth_bin_deg = Number(m, "azimuth_bin_deg", map.azimuth_bin_deg, Sign::kPositive);
      map.elevation_bin_deg = Number(m, "elevation_bin_deg", map.elevation_bin_deg, Sign::kPositive);
    });
    Section(r, "planes", [&](MapReader& s) { ReadPlanes(s, p.planes); });
    Section(r, "oracle", [&](MapReader& o) {
      OracleParams& oracle = p.oracle;
      oracle.patch_angle_deg = Number(o, "patch_angle_deg", oracle.patch_angle_deg, Sign::kNonNegative);
      oracle.patch_offset = Number(o, "patch_offset", oracle.patch_offset, Sign::kNonNegative);
      oracle.cell_size = Number(o, "cell_size", oracle.cell_size, Sign::kPositive);
      oracle.neighbourhood = Number(o, "neighbourhood", oracle.neighbourhood, Sign::kPositive);
      oracle.visible_only = Bool(o, "visible_only", oracle.visible_only);
      oracle.merge_angle_deg = Number(o, "merge_angle_deg", oracle.merge_angle_deg, Sign::kNonNegative);
      oracle.merge_offset = Number(o, "merge_offset", oracle.merge_offset, Sign::kNonNegative);
      oracle.track_angle_deg = Number(o, "track_angle_deg", oracle.track_angle_deg, Sign::kNonNegative);
      oracle.track_offset = Number(o, "track_offset", oracle.track_offset, Sign::kNonNegative);
    });
    Section(r, "tracker", [&](MapReader& t) {
      PlaneTrackerParams& tracker = p.tracker;
      tracker.gate_angle_deg = Number(t, "gate_angle_deg", tracker.gate_angle_deg, Sign::kPositive);
      tracker.gate_offset = Number(t, "gate_offset", tracker.gate_offset, Sign::kPositive);
      tracker.gate_distance = Number(t, "gate_distance", tracker.gate_distance, Sign::kPositive);
      tracker.normal_smoothing = Number(t, "normal_smoothing", tracker.normal_smoothing, Sign::kNonNegative);
      tracker.max_missed_updates = Count(t, "max_missed_updates", tracker.max_missed_updates, 0, 1000);
    });
  });
}

void ReadPilot(MapReader& top, MissionConfig& m, const std::optional<YAML::Node>& goal_node,
               const std::string& base_dir) {
  PilotParams& p = m.pilot;
  const Context& ctx = top.ctx();
  bool goal_given = false;
  bool radius_given = false;
  const auto node = top.Take("pilot");
  if (node) {
    MapReader r(ctx, *node, "pilot");
    p.kind = ParseEnum(r, "kind", p.kind, ParsePilotKind);
    const std::string kind = PilotKindName(p.kind);
    const std::string not_this = "(this pilot is " + kind + ")";
    if (p.kind == PilotKind::kCareless) {
      Refuse(r, "frame", "not for kind: careless, which aims at its goal in the world frame");
      p.speed = Number(r, "speed", p.speed, Sign::kPositive);
      goal_given = r.Has("goal");
      radius_given = r.Has("goal_radius");
      p.goal_I = Vector<3>(r, "goal", p.goal_I);
      p.goal_radius = Number(r, "goal_radius", p.goal_radius, Sign::kNonNegative);
    } else {
      p.frame = ParseEnum(r, "frame", p.frame, ParseStickFrame);
      for (const char* key : {"speed", "goal", "goal_radius"}) {
        Refuse(r, key, "only for kind: careless " + not_this);
      }
    }
    if (p.kind == PilotKind::kRandom) {
      Section(r, "random", [&](MapReader& s) {
        p.random_mean = Vector<3>(s, "mean", p.random_mean);
        p.random_theta = Number(s, "theta", p.random_theta, Sign::kPositive);
        p.random_sigma = Number(s, "sigma", p.random_sigma, Sign::kNonNegative);
        p.random_vertical = Bool(s, "vertical", p.random_vertical);
        p.max_speed = Number(s, "max_speed", p.max_speed, Sign::kPositive);
      });
    } else {
      Refuse(r, "random", "only for kind: random " + not_this);
    }
    if (p.kind == PilotKind::kProfile) {
      const auto profile = r.Take("profile");
      if (!profile) {
        ctx.Fail(node->Mark(), "pilot.profile",
                 "pilot.profile: missing (the stick profile CSV file, required for kind: profile)");
      }
      const std::string resolved = ReadFilePath(ctx, *profile, "pilot.profile", base_dir);
      try {
        LoadStickProfileCsv(resolved, &p.profile_t, &p.profile_v);
      } catch (const StickProfileCsvError& e) {
        ctx.FailValue(*profile, "pilot.profile", e.what());
      }
    } else {
      Refuse(r, "profile", "only for kind: profile " + not_this);
    }
    r.Finish();
  }
  if (p.kind == PilotKind::kCareless) {
    if (!goal_given) {
      if (!m.goal.enabled) {
        const YAML::Mark mark = node ? node->Mark() : goal_node->Mark();
        ctx.Fail(mark, "pilot.goal",
                 "pilot.goal: missing: a careless pilot flies toward a goal, and the mission has "
                 "none (goal: none)");
      }
      p.goal_I = m.goal.p_I;
    }
    if (!radius_given && m.goal.enabled) p.goal_radius = m.goal.radius;
  }
}

// `batch:` — what a batch varies between runs (mission_variation.h); unknown fields refused.
void ReadBatch(MapReader& top, MissionVariation& v) {
  Section(top, "batch", [&](MapReader& r) {
    v.world_seed = Bool(r, "world_seed", v.world_seed);
    auto range = [&](const std::string& key, UniformRange& out, Sign sign) {
      Section(r, key, [&](MapReader& b) {
        out.enabled = true;
        out.min = Number(b, "min", out.min, sign);
        out.max = Number(b, "max", out.min, sign);
      });
    };
    auto box = [&](const std::string& key, UniformBox& out) {
      Section(r, key, [&](MapReader& b) {
        out.enabled = true;
        out.min = Vector<3>(b, "min", out.min);
        out.max = Vector<3>(b, "max", out.min);
      });
    };
    box("start_position", v.start_position);
    range("start_yaw", v.start_yaw_deg, Sign::kAny);
    box("goal_position", v.goal_position);
    range("pilot_speed", v.pilot_speed, Sign::kNonNegative);
    box("wind", v.wind);
    range("lidar_range_sigma", v.lidar_range_sigma, Sign::kNonNegative);
    range("lidar_dropout", v.lidar_dropout_probability, Sign::kNonNegative);
    if (const auto modes = r.Take("perception")) {
      const std::string field = r.Field("perception");
      if (!modes->IsSequence() || modes->size() == 0) {
        r.ctx().FailValue(*modes, field, "expected a non-empty sequence of lidar, oracle");
      }
      for (std::size_t i = 0; i < modes->size(); ++i) {
        const YAML::Node item = (*modes)[i];
        const std::string item_field = field + "[" + std::to_string(i) + "]";
        const std::string text = String(r.ctx(), item, item_field);
        v.perception_modes.push_back(
            r.ctx().Checked(item, [&] { return ParsePerceptionMode(item_field, text); }));
      }
    }
    // batch.laws: the paired comparison's laws (MissionVariation::laws), checked by Validate().
    if (const auto laws = r.Take("laws")) {
      const std::string field = r.Field("laws");
      if (!laws->IsSequence() || laws->size() == 0) {
        r.ctx().FailValue(*laws, field, "expected a non-empty sequence of law names (hua, none, ...)");
      }
      for (std::size_t i = 0; i < laws->size(); ++i) {
        const YAML::Node item = (*laws)[i];
        v.laws.push_back(String(r.ctx(), item, field + "[" + std::to_string(i) + "]"));
        MissionVariation names;  // the names so far alone: the item's own error, at its line
        names.laws = v.laws;
        r.ctx().Checked(item, [&] { names.Validate("batch"); return 0; });
      }
    }
    ReadFaultVariations(r, &v.faults);  // batch.faults (issue 14, src/faults/fault_reader.h)
  });
}

MissionConfig ReadMission(const Context& ctx, const YAML::Node& root, const std::string& source,
                          const std::string& base_dir) {
  MissionConfig m;
  m.source = source;
  MapReader top(ctx, root, "");
  m.name = String(top, "name", fs::path(source).stem().string());
  const auto world = top.Take("world");
  if (!world) {
    ctx.Fail(root.Mark(), "world",
             "world: missing (the world file, relative to the mission file's folder)");
  }
  m.world_file = ReadFilePath(ctx, *world, "world", base_dir);
  m.duration = Number(top, "duration", m.duration, Sign::kPositive);
  if (const auto seed = top.Take("seed")) m.seed = Seed(ctx, *seed, "seed");
  Section(top, "start", [&](MapReader& r) {
    m.start.p_I = Vector<3>(r, "position", m.start.p_I);
    m.start.yaw_deg = Number(r, "yaw", m.start.yaw_deg);
  });
  const std::optional<YAML::Node> goal_node = ReadGoal(top, m.goal);
  m.stack.wind_I = Vector<3>(top, "wind", m.stack.wind_I);
  ReadTiming(top, m.stack);
  ReadVehicle(top, m);
  ReadController(top, m.stack);
  ReadAvoidance(top, m.avoidance);
  ReadPerception(top, m.perception);
  ReadPilot(top, m, goal_node, base_dir);
  ReadBatch(top, m.batch);
  ReadFaults(top, &m.faults);  // faults (issue 14, src/faults/fault_reader.h)
  Section(top, "validation", [&](MapReader& r) {
    ValidationConfig& v = m.validation;
    v.swept = Bool(r, "swept", v.swept);
    v.skip_rule = Bool(r, "skip_rule", v.skip_rule);
    v.clearance_radius = Number(r, "clearance_radius", v.clearance_radius, Sign::kPositive);
    v.stop_on_collision = Bool(r, "stop_on_collision", v.stop_on_collision);
  });
  Section(top, "failure", [&](MapReader& r) {
    FailureConfig& f = m.failure;
    f.max_speed_mps = Number(r, "max_speed_mps", f.max_speed_mps, Sign::kNonNegative);
    f.max_distance_m = Number(r, "max_distance_m", f.max_distance_m, Sign::kPositive);
  });
  top.Finish();
  return m;
}

// MissionConfig::Validate() with the file's paths (its path ""), at the field it names.
void ValidateMission(const Context& ctx, const MissionConfig& m) {
  try {
    m.Validate("");
  } catch (const std::invalid_argument& e) {
    const std::string message = e.what();
    const std::string field = Context::LeadingFieldPath(message);
    ctx.Fail(ctx.MarkOf(field, YAML::Mark::null_mark()), field, message);
  }
}

}  // namespace


MissionConfig LoadMissionFromString(const std::string& yaml, const std::string& source,
                                    const std::string& base_dir) {
  try {
    Context ctx;
    ctx.file = source;
    const YAML::Node root = ParseDocument(
        ctx, yaml, "empty mission file: expected a mapping with at least `world: <world file>`");
    MissionConfig mission = ReadMission(ctx, root, source, base_dir);
    ValidateMission(ctx, mission);
    return mission;
  } catch (const ReadError& e) {
    throw MissionLoadError(e.file(), e.line(), e.column(), e.field(), e.message());
  }
}

MissionConfig LoadMission(const std::string& path) {
  std::string text;
  try {
    text = ReadFileText(path, kMaxMissionFileBytes, "mission");
  } catch (const ReadError& e) {
    throw MissionLoadError(e.file(), e.line(), e.column(), e.field(), e.message());
  }
  const fs::path base = fs::path(path).parent_path();
  return LoadMissionFromString(text, path, base.empty() ? "." : base.string());
}

}  // namespace hoverguard
