#include "src/mission/mission_variation.h"

#include <random>
#include <stdexcept>

#include "control/parameter_checks.h"
#include "src/world/generators.h"

namespace hoverguard {
namespace {

void CheckRange(const std::string& path, const UniformRange& r, double lo, double hi) {
  if (!r.enabled) return;
  RequireInRange(path + ".min", r.min, lo, hi);
  RequireInRange(path + ".max", r.max, lo, hi);
  if (r.min > r.max) {
    throw std::invalid_argument(path + ".min = " + FormatValue(r.min) + ": must be <= " + path +
                                ".max = " + FormatValue(r.max));
  }
}

void CheckBox(const std::string& path, const UniformBox& b) {
  if (!b.enabled) return;
  for (int i = 0; i < 3; ++i) {
    const std::string axis = "[" + std::to_string(i) + "]";
    RequireFinite(path + ".min" + axis, b.min[i]);
    RequireFinite(path + ".max" + axis, b.max[i]);
    if (b.min[i] > b.max[i]) {
      throw std::invalid_argument(path + ".min" + axis + " = " + FormatValue(b.min[i]) +
                                  ": must be <= " + path + ".max" + axis + " = " +
                                  FormatValue(b.max[i]));
    }
  }
}

double Draw(std::mt19937_64& rng, const UniformRange& r, double current) {
  const double u = UniformUnit(rng);
  return r.enabled ? r.min + u * (r.max - r.min) : current;
}

Eigen::Vector3d Draw(std::mt19937_64& rng, const UniformBox& b, const Eigen::Vector3d& current) {
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) v[i] = b.min[i] + UniformUnit(rng) * (b.max[i] - b.min[i]);
  return b.enabled ? v : current;
}

}  // namespace

bool MissionVariation::Any() const {
  return world_seed || start_position.enabled || start_yaw_deg.enabled || goal_position.enabled ||
         pilot_speed.enabled || wind.enabled || lidar_range_sigma.enabled ||
         lidar_dropout_probability.enabled || !perception_modes.empty() || !faults.empty();
}

void MissionVariation::Validate(const std::string& path) const {
  CheckBox(path + ".start_position", start_position);
  CheckRange(path + ".start_yaw", start_yaw_deg, -1e6, 1e6);
  CheckBox(path + ".goal_position", goal_position);
  CheckRange(path + ".pilot_speed", pilot_speed, 0.0, 1e6);
  CheckBox(path + ".wind", wind);
  CheckRange(path + ".lidar_range_sigma", lidar_range_sigma, 0.0, 1e6);
  CheckRange(path + ".lidar_dropout", lidar_dropout_probability, 0.0, 1.0);
  for (std::size_t i = 0; i < laws.size(); ++i) {
    const std::string field = path + ".laws[" + std::to_string(i) + "]";
    if (laws[i].empty() || laws[i].find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_") !=
                               std::string::npos) {
      throw std::invalid_argument(field + " = \"" + laws[i] +
                                  "\": must be a law's name (lower-case letters, digits, _)");
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (laws[j] == laws[i]) {
        throw std::invalid_argument(field + " = \"" + laws[i] + "\": listed twice (also " + path +
                                    ".laws[" + std::to_string(j) + "])");
      }
    }
  }
}

std::uint64_t BatchRunSeed(std::uint64_t batch_seed, long index) {
  return DeriveSeed(batch_seed, static_cast<std::uint64_t>(index));
}

MissionConfig MissionForRun(const MissionConfig& base, std::uint64_t batch_seed, long index) {
  const MissionVariation& variation = base.batch;
  if (index < 0) {
    throw std::invalid_argument("run index = " + std::to_string(index) + ": must be >= 0");
  }
  variation.Validate();
  MissionConfig m = base;
  const std::uint64_t run_seed = BatchRunSeed(batch_seed, index);
  m.seed = run_seed;
  if (variation.world_seed) m.world_seed = DeriveSeed(run_seed, 10);
  std::mt19937_64 rng(DeriveSeed(run_seed, 3));
  m.start.p_I = Draw(rng, variation.start_position, m.start.p_I);
  m.start.yaw_deg = Draw(rng, variation.start_yaw_deg, m.start.yaw_deg);
  const Eigen::Vector3d goal = Draw(rng, variation.goal_position, m.goal.p_I);
  if (variation.goal_position.enabled && m.pilot.kind == PilotKind::kCareless &&
      m.pilot.goal_I == m.goal.p_I) {
    m.pilot.goal_I = goal;  // the careless pilot flew to the mission's goal: it still does
  }
  m.goal.p_I = goal;
  m.pilot.speed = Draw(rng, variation.pilot_speed, m.pilot.speed);
  m.stack.wind_I = Draw(rng, variation.wind, m.stack.wind_I);
  m.perception.lidar.noise.range_sigma =
      Draw(rng, variation.lidar_range_sigma, m.perception.lidar.noise.range_sigma);
  m.perception.lidar.noise.dropout_probability = Draw(
      rng, variation.lidar_dropout_probability, m.perception.lidar.noise.dropout_probability);
  // ---- faults (issue 14) ----
  // Each batch.faults[j] draws faults[fault].<field> from its own generator, after the rest.
  std::mt19937_64 fault_rng(DeriveSeed(run_seed, 4));
  for (std::size_t j = 0; j < variation.faults.size(); ++j) {
    const FaultVariation& v = variation.faults[j];
    const double value = v.min + UniformUnit(fault_rng) * (v.max - v.min);
    if (v.fault < 0 || static_cast<std::size_t>(v.fault) >= m.faults.size()) {
      throw std::invalid_argument("batch.faults[" + std::to_string(j) + "].fault = " +
                                  std::to_string(v.fault) + ": no such fault");
    }
    SetFaultField(&m.faults[static_cast<std::size_t>(v.fault)], v.field, value,
                  "batch.faults[" + std::to_string(j) + "].field");
  }
  // ---- end faults ----
  if (!variation.perception_modes.empty()) {
    m.perception.mode = variation.perception_modes[static_cast<std::size_t>(index) %
                                                   variation.perception_modes.size()];
  }
  m.Validate();
  return m;
}

}  // namespace hoverguard
