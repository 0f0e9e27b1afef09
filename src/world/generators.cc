#include "src/world/generators.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "control/parameter_checks.h"
#include "src/world/primitives.h"

namespace hoverguard {
namespace {

constexpr double kDegree = M_PI / 180.0;
constexpr double kMaxExpectedTrunks = 1e5;
constexpr int kMaxCount = 100000;
constexpr int kAttemptsPerBox = 1000;
constexpr double kGeometryTolerance = 1e-9;  // [m]

void RequireFiniteVector2(const std::string& path, const Eigen::Vector2d& v) {
  RequireFinite(path + "[0]", v.x());
  RequireFinite(path + "[1]", v.y());
}

Eigen::Isometry3d YawPose(const Eigen::Vector3d& p_I, double yaw) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  pose.translation() = p_I;
  return pose;
}

std::string Indexed(const std::string& name, std::size_t k) { return name + "/" + std::to_string(k); }

// A straight wall in frame W (yawed, origin on the ground): s in [s0, s1] along W's x, centred
// on W's y with `thickness`, from the ground (W's z = 0) up to `height` (W's z = -height).
struct WallSpec {
  Eigen::Isometry3d pose_IW = Eigen::Isometry3d::Identity();
  double s0 = 0, s1 = 0;
  double clear_s0 = 0, clear_s1 = 0;  // where openings may go
  double thickness = 0, height = 0;
  std::vector<std::pair<const WallOpening*, std::string>> openings;  // with their field paths
};

void CheckWallOpenings(const WallSpec& wall) {
  std::vector<std::pair<const WallOpening*, std::string>> sorted = wall.openings;
  for (const auto& [opening, path] : sorted) {
    opening->Validate(path);
    const double lo = opening->at - 0.5 * opening->width, hi = opening->at + 0.5 * opening->width;
    if (lo < wall.clear_s0 - kGeometryTolerance || hi > wall.clear_s1 + kGeometryTolerance) {
      throw std::invalid_argument(path + ".at = " + FormatValue(opening->at) + ": the opening [" +
                                  FormatValue(lo) + ", " + FormatValue(hi) +
                                  "] m leaves its wall's clear part [" +
                                  FormatValue(wall.clear_s0) + ", " + FormatValue(wall.clear_s1) +
                                  "] m");
    }
    if (opening->bottom + opening->height > wall.height + kGeometryTolerance) {
      throw std::invalid_argument(path + ".height = " + FormatValue(opening->height) +
                                  ": bottom + height = " +
                                  FormatValue(opening->bottom + opening->height) +
                                  " m exceeds the wall's height " + FormatValue(wall.height) + " m");
    }
  }
  std::sort(sorted.begin(), sorted.end(),
            [](const auto& a, const auto& b) { return a.first->at < b.first->at; });
  for (std::size_t k = 1; k < sorted.size(); ++k) {
    const WallOpening& a = *sorted[k - 1].first;
    const WallOpening& b = *sorted[k].first;
    if (a.at + 0.5 * a.width > b.at - 0.5 * b.width + kGeometryTolerance) {
      throw std::invalid_argument(sorted[k].second + ".at = " + FormatValue(b.at) +
                                  ": overlaps " + sorted[k - 1].second);
    }
  }
}

// Boxes of the wall around its openings (already checked).
void AppendWall(const WallSpec& wall, const std::string& name, std::vector<WorldObject>& out) {
  std::vector<const WallOpening*> openings;
  for (const auto& entry : wall.openings) openings.push_back(entry.first);
  std::sort(openings.begin(), openings.end(),
            [](const WallOpening* a, const WallOpening* b) { return a->at < b->at; });
  const double eps = kGeometryTolerance;
  // A box over s in [a, b] and heights [h0, h1] above the ground.
  auto piece = [&](double a, double b, double h0, double h1) {
    if (b - a <= eps || h1 - h0 <= eps) return;
    const Eigen::Vector3d center_W(0.5 * (a + b), 0.0, -0.5 * (h0 + h1));
    Eigen::Isometry3d pose_IO = wall.pose_IW * Eigen::Translation3d(center_W);
    out.push_back(MakeBox(Indexed(name, out.size()), pose_IO,
                          Eigen::Vector3d(b - a, wall.thickness, h1 - h0)));
  };
  double cursor = wall.s0;
  for (const WallOpening* o : openings) {
    const double lo = o->at - 0.5 * o->width, hi = o->at + 0.5 * o->width;
    piece(cursor, lo, 0.0, wall.height);
    piece(lo, hi, 0.0, o->bottom);                       // sill
    piece(lo, hi, o->bottom + o->height, wall.height);   // lintel
    cursor = hi;
  }
  piece(cursor, wall.s1, 0.0, wall.height);
}

// A horizontal slab over a rectangle of W: s in [s0, s1], lateral [-half_width, half_width], with
// heights [h0, h1] above the ground (negative h0: below it).
void AppendSlab(const Eigen::Isometry3d& pose_IW, double s0, double s1, double half_width,
                double h0, double h1, const std::string& name, std::vector<WorldObject>& out) {
  const Eigen::Vector3d center_W(0.5 * (s0 + s1), 0.0, -0.5 * (h0 + h1));
  out.push_back(MakeBox(Indexed(name, out.size()), pose_IW * Eigen::Translation3d(center_W),
                        Eigen::Vector3d(s1 - s0, 2 * half_width, h1 - h0)));
}

// The corridor's walls: per leg, left then right.
struct CorridorLayout {
  std::vector<WallSpec> walls;           // 2 per leg
  std::vector<Eigen::Isometry3d> legs;   // leg frames: origin at the leg's start on the ground
  std::vector<std::pair<double, double>> leg_spans;  // s range covering both walls
};

CorridorLayout LayOutCorridor(const CorridorConfig& c, const std::string& path) {
  CorridorLayout layout;
  const std::size_t n = c.legs.size();
  std::vector<double> heading(n);
  heading[0] = c.heading_deg * kDegree;
  for (std::size_t k = 1; k < n; ++k) {
    heading[k] = heading[k - 1] + (c.turns[k - 1] == Turn::kRight ? 0.5 * M_PI : -0.5 * M_PI);
  }
  auto u = [&](std::size_t k) { return Eigen::Vector2d(std::cos(heading[k]), std::sin(heading[k])); };
  // Left normal: facing north (1, 0), left is west (0, -1).
  auto n_left = [&](std::size_t k) {
    return Eigen::Vector2d(std::sin(heading[k]), -std::cos(heading[k]));
  };
  const double t = c.wall_thickness;
  Eigen::Vector2d p = c.start;
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Isometry3d pose_IL = YawPose(Eigen::Vector3d(p.x(), p.y(), c.ground_z), heading[k]);
    layout.legs.push_back(pose_IL);
    double span_lo = 0, span_hi = c.legs[k];
    for (Side side : {Side::kLeft, Side::kRight}) {
      const double sign = side == Side::kLeft ? 1.0 : -1.0;
      const double offset = sign * (0.5 * c.width + 0.5 * t);  // wall centreline, along n_left
      WallSpec wall;
      wall.thickness = t;
      wall.height = c.height;
      // Leg coordinates: s along u_k from the leg's start; the wall's centreline corners are the
      // intersections of the offset lines, extended by t/2 so outer corners are filled.
      wall.s0 = k == 0 ? 0.0 : offset * n_left(k - 1).dot(u(k)) - 0.5 * t;
      wall.s1 = k + 1 == n ? c.legs[k] : c.legs[k] + offset * n_left(k + 1).dot(u(k)) + 0.5 * t;
      wall.clear_s0 = k == 0 ? wall.s0 : wall.s0 + t;
      wall.clear_s1 = k + 1 == n ? wall.s1 : wall.s1 - t;
      if (!(wall.s1 - wall.s0 > 0)) {
        throw std::invalid_argument(path + ".legs[" + std::to_string(k) + "] = " +
                                    FormatValue(c.legs[k]) + ": too short for its corners (width " +
                                    FormatValue(c.width) + " m)");
      }
      wall.pose_IW = pose_IL * Eigen::Translation3d(0.0, -offset, 0.0);  // W's y = L's y = -n_left
      for (std::size_t i = 0; i < c.openings.size(); ++i) {
        const CorridorOpening& o = c.openings[i];
        if (o.leg == static_cast<int>(k) && o.side == side) {
          wall.openings.emplace_back(&o, path + ".openings[" + std::to_string(i) + "]");
        }
      }
      span_lo = std::min(span_lo, wall.s0);
      span_hi = std::max(span_hi, wall.s1);
      layout.walls.push_back(std::move(wall));
    }
    layout.leg_spans.emplace_back(span_lo, span_hi);
    p += c.legs[k] * u(k);
  }
  return layout;
}

std::vector<WallSpec> LayOutRoom(const RoomConfig& c, const std::string& path) {
  const double t = c.wall_thickness;
  const double lx = c.size.x(), ly = c.size.y();
  const Eigen::Isometry3d pose_IR =
      YawPose(Eigen::Vector3d(c.center.x(), c.center.y(), c.ground_z), c.yaw_deg * kDegree);
  std::vector<WallSpec> walls(4);
  for (int w = 0; w < 4; ++w) {
    WallSpec& wall = walls[w];
    wall.thickness = t;
    wall.height = c.size.z();
    const bool across = w < 2;  // north, south: along the room's y
    const double half_inner = across ? 0.5 * ly : 0.5 * lx;
    wall.clear_s0 = -half_inner;
    wall.clear_s1 = half_inner;
    wall.s0 = across ? -half_inner - t : -half_inner;
    wall.s1 = -wall.s0;
    Eigen::Vector3d center_R;
    switch (static_cast<RoomWall>(w)) {
      case RoomWall::kNorth: center_R = {0.5 * lx + 0.5 * t, 0, 0}; break;
      case RoomWall::kSouth: center_R = {-0.5 * lx - 0.5 * t, 0, 0}; break;
      case RoomWall::kEast: center_R = {0, 0.5 * ly + 0.5 * t, 0}; break;
      case RoomWall::kWest: center_R = {0, -0.5 * ly - 0.5 * t, 0}; break;
    }
    wall.pose_IW = pose_IR * Eigen::Translation3d(center_R) *
                   Eigen::AngleAxisd(across ? 0.5 * M_PI : 0.0, Eigen::Vector3d::UnitZ());
    for (std::size_t i = 0; i < c.openings.size(); ++i) {
      if (static_cast<int>(c.openings[i].wall) == w) {
        wall.openings.emplace_back(&c.openings[i], path + ".openings[" + std::to_string(i) + "]");
      }
    }
  }
  return walls;
}

}  // namespace

std::uint64_t SplitMix64(std::uint64_t x) {
  std::uint64_t z = x + 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

std::uint64_t DeriveSeed(std::uint64_t world_seed, std::uint64_t index) {
  return SplitMix64(SplitMix64(world_seed) + index);
}

double UniformUnit(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

double Uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * UniformUnit(rng);
}

std::uint64_t PoissonCount(std::mt19937_64& rng, double mean) {
  if (!(mean > 0)) return 0;
  std::uint64_t count = 0;
  double arrival = -std::log1p(-UniformUnit(rng));
  while (arrival <= mean) {
    ++count;
    arrival += -std::log1p(-UniformUnit(rng));
  }
  return count;
}

void KeepOut::Validate(const std::string& path) const {
  RequireFiniteVector2(path + ".center", center);
  RequireNonNegative(path + ".radius", radius);
}

void Area::Validate(const std::string& path) const {
  RequireFiniteVector2(path + ".min", min);
  RequireFiniteVector2(path + ".max", max);
  RequireLess(path + ".min[0]", min.x(), path + ".max[0]", max.x());
  RequireLess(path + ".min[1]", min.y(), path + ".max[1]", max.y());
  RequireFinite(path + " size", Size());
}

void PoissonForestConfig::Validate(const std::string& path) const {
  RequireNonNegative(path + ".density", density);
  RequirePositive(path + ".radius[0]", radius_min);
  RequirePositive(path + ".radius[1]", radius_max);
  if (radius_max < radius_min) RequireLess(path + ".radius[0]", radius_min, path + ".radius[1]", radius_max);
  RequirePositive(path + ".height", height);
  area.Validate(path + ".area");
  keep_out.Validate(path + ".keep_out");
  RequireFinite(path + ".ground_z", ground_z);
  if (segments < 3 || segments > 256) {
    throw std::invalid_argument(path + ".segments = " + std::to_string(segments) +
                                ": must be in [3, 256]");
  }
  const double expected = density * area.Size();
  if (!(expected <= kMaxExpectedTrunks)) {
    throw std::invalid_argument(path + ".density = " + FormatValue(density) + ": expects " +
                                FormatValue(expected) + " trunks over the area, more than " +
                                FormatValue(kMaxExpectedTrunks));
  }
}

std::vector<WorldObject> GeneratePoissonForest(const PoissonForestConfig& config,
                                               const std::string& name, std::mt19937_64& rng) {
  config.Validate(name);
  const std::uint64_t count = PoissonCount(rng, config.density * config.area.Size());
  std::vector<WorldObject> trunks;
  for (std::uint64_t k = 0; k < count; ++k) {
    const double x = Uniform(rng, config.area.min.x(), config.area.max.x());
    const double y = Uniform(rng, config.area.min.y(), config.area.max.y());
    const double r = Uniform(rng, config.radius_min, config.radius_max);
    if (config.keep_out.radius > 0 &&
        (Eigen::Vector2d(x, y) - config.keep_out.center).norm() < config.keep_out.radius + r) {
      continue;
    }
    const Eigen::Isometry3d pose_IO(
        Eigen::Translation3d(x, y, config.ground_z - 0.5 * config.height));
    trunks.push_back(
        MakeCylinder(Indexed(name, trunks.size()), pose_IO, r, config.height, config.segments));
  }
  return trunks;
}

void RandomBoxesConfig::Validate(const std::string& path) const {
  if (count < 0 || count > kMaxCount) {
    throw std::invalid_argument(path + ".count = " + std::to_string(count) + ": must be in [0, " +
                                std::to_string(kMaxCount) + "]");
  }
  static const char* kAxis[3] = {"[0]", "[1]", "[2]"};
  for (int i = 0; i < 3; ++i) {
    RequirePositive(path + ".size_min" + kAxis[i], size_min[i]);
    RequirePositive(path + ".size_max" + kAxis[i], size_max[i]);
    if (size_max[i] < size_min[i]) {
      RequireLess(path + ".size_min" + kAxis[i], size_min[i], path + ".size_max" + kAxis[i], size_max[i]);
    }
  }
  RequireFiniteVector2(path + ".yaw", yaw_deg);
  if (yaw_deg[1] < yaw_deg[0]) RequireLess(path + ".yaw[0]", yaw_deg[0], path + ".yaw[1]", yaw_deg[1]);
  area.Validate(path + ".area");
  keep_out.Validate(path + ".keep_out");
  RequireFinite(path + ".ground_z", ground_z);
}

std::vector<WorldObject> GenerateRandomBoxes(const RandomBoxesConfig& config,
                                             const std::string& name, std::mt19937_64& rng) {
  config.Validate(name);
  std::vector<WorldObject> boxes;
  for (int k = 0; k < config.count; ++k) {
    bool placed = false;
    for (int attempt = 0; attempt < kAttemptsPerBox && !placed; ++attempt) {
      Eigen::Vector3d size;
      for (int i = 0; i < 3; ++i) size[i] = Uniform(rng, config.size_min[i], config.size_max[i]);
      const double x = Uniform(rng, config.area.min.x(), config.area.max.x());
      const double y = Uniform(rng, config.area.min.y(), config.area.max.y());
      const double yaw = Uniform(rng, config.yaw_deg[0], config.yaw_deg[1]) * kDegree;
      const double footprint = 0.5 * std::hypot(size.x(), size.y());
      if (config.keep_out.radius > 0 &&
          (Eigen::Vector2d(x, y) - config.keep_out.center).norm() <
              config.keep_out.radius + footprint) {
        continue;
      }
      boxes.push_back(MakeBox(Indexed(name, boxes.size()),
                              YawPose(Eigen::Vector3d(x, y, config.ground_z - 0.5 * size.z()), yaw),
                              size));
      placed = true;
    }
    if (!placed) {
      throw std::invalid_argument(name + ".keep_out.radius = " +
                                  FormatValue(config.keep_out.radius) + ": box " +
                                  std::to_string(k) + " found no place outside it in " +
                                  std::to_string(kAttemptsPerBox) + " draws");
    }
  }
  return boxes;
}

void WallOpening::Validate(const std::string& path) const {
  RequireFinite(path + ".at", at);
  RequirePositive(path + ".width", width);
  RequireNonNegative(path + ".bottom", bottom);
  RequirePositive(path + ".height", height);
}

void CorridorConfig::Validate(const std::string& path) const {
  RequireFiniteVector2(path + ".start", start);
  RequireFinite(path + ".heading", heading_deg);
  if (legs.empty() || legs.size() > 100) {
    throw std::invalid_argument(path + ".legs: " + std::to_string(legs.size()) +
                                " legs, must be 1 to 100");
  }
  for (std::size_t k = 0; k < legs.size(); ++k) {
    RequirePositive(path + ".legs[" + std::to_string(k) + "]", legs[k]);
  }
  if (turns.size() + 1 != legs.size()) {
    throw std::invalid_argument(path + ".turns: " + std::to_string(turns.size()) +
                                " turns for " + std::to_string(legs.size()) +
                                " legs, must be one fewer than the legs");
  }
  RequirePositive(path + ".width", width);
  RequirePositive(path + ".height", height);
  RequirePositive(path + ".wall_thickness", wall_thickness);
  RequireFinite(path + ".ground_z", ground_z);
  for (std::size_t i = 0; i < openings.size(); ++i) {
    const int leg = openings[i].leg;
    if (leg < 0 || leg >= static_cast<int>(legs.size())) {
      throw std::invalid_argument(path + ".openings[" + std::to_string(i) + "].leg = " +
                                  std::to_string(leg) + ": must be in [0, " +
                                  std::to_string(legs.size() - 1) + "]");
    }
  }
  for (const WallSpec& wall : LayOutCorridor(*this, path).walls) CheckWallOpenings(wall);
}

std::vector<WorldObject> GenerateCorridor(const CorridorConfig& config, const std::string& name) {
  config.Validate(name);
  const CorridorLayout layout = LayOutCorridor(config, name);
  std::vector<WorldObject> out;
  for (const WallSpec& wall : layout.walls) AppendWall(wall, name, out);
  const double half = 0.5 * config.width + config.wall_thickness;
  const double t = config.wall_thickness, h = config.height;
  for (std::size_t k = 0; k < layout.legs.size(); ++k) {
    const auto [s0, s1] = layout.leg_spans[k];
    if (config.floor) AppendSlab(layout.legs[k], s0, s1, half, -t, 0.0, name, out);
    if (config.ceiling) AppendSlab(layout.legs[k], s0, s1, half, h, h + t, name, out);
  }
  return out;
}

void RoomConfig::Validate(const std::string& path) const {
  RequireFiniteVector2(path + ".center", center);
  RequireFinite(path + ".yaw", yaw_deg);
  RequirePositive(path + ".size[0]", size.x());
  RequirePositive(path + ".size[1]", size.y());
  RequirePositive(path + ".size[2]", size.z());
  RequirePositive(path + ".wall_thickness", wall_thickness);
  RequireFinite(path + ".ground_z", ground_z);
  for (const WallSpec& wall : LayOutRoom(*this, path)) CheckWallOpenings(wall);
}

std::vector<WorldObject> GenerateRoom(const RoomConfig& config, const std::string& name) {
  config.Validate(name);
  std::vector<WorldObject> out;
  for (const WallSpec& wall : LayOutRoom(config, name)) AppendWall(wall, name, out);
  const double t = config.wall_thickness, h = config.size.z();
  const Eigen::Isometry3d pose_IR = YawPose(
      Eigen::Vector3d(config.center.x(), config.center.y(), config.ground_z), config.yaw_deg * kDegree);
  const double half_x = 0.5 * config.size.x() + t, half_y = 0.5 * config.size.y() + t;
  if (config.floor) AppendSlab(pose_IR, -half_x, half_x, half_y, -t, 0.0, name, out);
  if (config.ceiling) AppendSlab(pose_IR, -half_x, half_x, half_y, h, h + t, name, out);
  return out;
}

}  // namespace hoverguard
