#pragma once
// Procedural worlds: a Poisson forest of cylinders, random boxes, a corridor with turns and a
// room, both with door and window openings. Random generators take the one generator type,
// std::mt19937_64, explicitly; the same seed gives the same objects, bit for bit, with any
// standard library (the draws below use only the engine's raw output, not std:: distributions).
//
// Heights: NED, z down. Everything stands on the ground at z_I = ground_z and rises toward -z;
// "height above the ground" h is the depth z_I = ground_z - h.

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "src/world/world_model.h"

namespace hoverguard {

// SplitMix64's output function (Steele, Lea, Flood 2014): a bijective 64-bit mixer.
std::uint64_t SplitMix64(std::uint64_t x);
// The seed of the generator at `index` (its position in a world file's `objects`) when it gives
// none: SplitMix64(SplitMix64(world_seed) + index). Distinct indices give unrelated streams.
std::uint64_t DeriveSeed(std::uint64_t world_seed, std::uint64_t index);
// Uniform in [0, 1) from the top 53 bits of one engine output.
double UniformUnit(std::mt19937_64& rng);
// lo + (hi - lo) UniformUnit(rng).
double Uniform(std::mt19937_64& rng, double lo, double hi);
// A Poisson(mean) count by summing Exp(1) inter-arrival times -log(1 - u) until they exceed
// `mean` (exact; O(mean) draws).
std::uint64_t PoissonCount(std::mt19937_64& rng, double mean);

// A horizontal disc kept free of obstacles (e.g. around the start point). radius 0: none.
struct KeepOut {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();  // (x, y) [m]
  double radius = 0.0;                               // [m], >= 0
  void Validate(const std::string& path) const;
};

// An axis-aligned rectangle of the horizontal plane.
struct Area {
  Eigen::Vector2d min = Eigen::Vector2d(-50, -50);  // (x, y) [m]
  Eigen::Vector2d max = Eigen::Vector2d(50, 50);    // (x, y) [m], > min
  double Size() const { return (max - min).prod(); }  // [m^2]
  void Validate(const std::string& path) const;
};

// Vertical cylinders ("trunks") whose axes form a homogeneous Poisson process of `density` on
// `area`: the count is Poisson(density * area), the positions independent and uniform. Trunks may
// overlap. A trunk of radius r at p is removed when |p - keep_out.center| < keep_out.radius + r,
// so no trunk surface enters the disc (a thinning: the remaining trunks are still Poisson).
// Draws, in order: the count, then per trunk x, y, r.
struct PoissonForestConfig {
  double density = 0.02;    // trunks per m^2, >= 0; density * area <= 100000
  double radius_min = 0.15; // [m], > 0
  double radius_max = 0.4;  // [m], >= radius_min
  double height = 12.0;     // [m], > 0
  Area area;
  KeepOut keep_out;
  double ground_z = 0.0;    // [m] NED depth of the trunks' feet
  int segments = 16;        // facets around each trunk, in [3, 256]
  void Validate(const std::string& path) const;
};
// One kCylinder object per trunk, named "<name>/<k>".
std::vector<WorldObject> GeneratePoissonForest(const PoissonForestConfig& config,
                                               const std::string& name, std::mt19937_64& rng);

// `count` boxes standing on the ground, extents uniform per axis in [size_min, size_max],
// centre (x, y) uniform on `area`, yaw uniform in [yaw_deg[0], yaw_deg[1]]. Boxes may overlap.
// A box whose footprint circle (radius hypot(sx, sy) / 2) enters the keep-out disc is drawn
// again, at most 1000 times per box. Draws per attempt: sx, sy, sz, x, y, yaw.
struct RandomBoxesConfig {
  int count = 10;                                            // in [0, 100000]
  Eigen::Vector3d size_min = Eigen::Vector3d(1, 1, 1);       // [m], > 0
  Eigen::Vector3d size_max = Eigen::Vector3d(4, 4, 6);       // [m], >= size_min
  Eigen::Vector2d yaw_deg = Eigen::Vector2d(0, 0);           // [deg], min <= max
  Area area;
  KeepOut keep_out;
  double ground_z = 0.0;
  void Validate(const std::string& path) const;
};
// One kBox object per box, "<name>/<k>". Throws std::invalid_argument if the keep-out leaves no room.
std::vector<WorldObject> GenerateRandomBoxes(const RandomBoxesConfig& config,
                                             const std::string& name, std::mt19937_64& rng);

// A rectangular hole through a wall: a door when bottom = 0, a window otherwise.
struct WallOpening {
  double at = 0.0;      // [m] centre of the opening along the wall (origin: see its owner)
  double width = 1.0;   // [m], > 0
  double bottom = 0.0;  // [m] above the ground, >= 0
  double height = 2.0;  // [m], > 0; bottom + height <= the wall's height
  void Validate(const std::string& path) const;
};

enum class Turn { kLeft, kRight };  // 90 degrees; right = clockwise seen from above
enum class Side { kLeft, kRight };  // seen walking along the corridor

struct CorridorOpening : WallOpening {
  int leg = 0;               // index into legs; `at` is measured from the leg's start point
                             // along its centreline
  Side side = Side::kLeft;
};

// A corridor of clear `width` along a centreline that starts at `start`, heads `heading_deg`
// (0 = north, 90 = east) and turns 90 degrees between legs. Each side of each leg is one wall,
// split into boxes around its openings; at a corner the outer walls meet in a filled square and
// the inner walls cross. Ends are open. An opening must lie on its wall's clear part (not where
// the other leg's wall crosses it).
struct CorridorConfig {
  Eigen::Vector2d start = Eigen::Vector2d::Zero();  // (x, y) [m] of the centreline's start
  double heading_deg = 0.0;
  std::vector<double> legs = {20.0, 15.0};  // [m] centreline length of each leg, > 0; 1 to 100 legs
  std::vector<Turn> turns = {Turn::kRight};  // legs.size() - 1 turns
  double width = 3.0;           // [m] clear width, > 0
  double height = 3.0;          // [m] wall height, > 0
  double wall_thickness = 0.2;  // [m], > 0
  double ground_z = 0.0;
  bool floor = false;    // a slab of wall_thickness under each leg, top at ground_z
  bool ceiling = false;  // a slab of wall_thickness on top of the walls
  std::vector<CorridorOpening> openings;
  void Validate(const std::string& path) const;
};
// kBox objects "<name>/<k>": per leg its left wall's pieces, its right wall's, then the slabs.
std::vector<WorldObject> GenerateCorridor(const CorridorConfig& config, const std::string& name);

// The room's walls, in the room frame (x along yaw_deg).
enum class RoomWall { kNorth, kSouth, kEast, kWest };  // at +x, -x, +y, -y

struct RoomOpening : WallOpening {
  RoomWall wall = RoomWall::kNorth;  // `at` from the wall's centre, along +y for north and
                                     // south, along +x for east and west
};

// A rectangular room of inner clear extents `size`; the north and south walls span the full outer
// width, the east and west walls fit between them.
struct RoomConfig {
  Eigen::Vector2d center = Eigen::Vector2d::Zero();  // (x, y) [m]
  double yaw_deg = 0.0;
  Eigen::Vector3d size = Eigen::Vector3d(6, 5, 3);  // inner length (x), width (y), height [m], > 0
  double wall_thickness = 0.2;                      // [m], > 0
  double ground_z = 0.0;
  bool floor = true;    // a slab of wall_thickness under the room, top at ground_z
  bool ceiling = true;  // a slab of wall_thickness on top of the walls
  std::vector<RoomOpening> openings;
  void Validate(const std::string& path) const;
};
// kBox objects "<name>/<k>": north, south, east, west wall pieces, then floor, ceiling.
std::vector<WorldObject> GenerateRoom(const RoomConfig& config, const std::string& name);

}  // namespace hoverguard
