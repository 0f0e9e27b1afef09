#pragma once
// PX4 Collision Prevention's obstacle map (PX4-Autopilot main:
// src/lib/collision_prevention/CollisionPrevention.cpp and ObstacleMath.cpp): 72 bins of 5 deg in
// the body frame, bin i centred on i * 5 deg clockwise from the nose (NED: direction (cos(yaw + a),
// sin(yaw + a))), each with a horizontal distance, the time it was measured, the sensor's max range
// and whether it was ever in the sensor's field of view.
//
// Filling it from a lidar scan (PX4 takes distance_sensor and obstacle_distance messages; a 3D
// lidar reaches it through a companion computer, so this step is ours):
//   - the returns within Px4Params::band_half_height of the sensor's height count (the ground and
//     ceilings a constant-altitude vehicle cannot hit stay out);
//   - each is projected on the horizontal plane (PX4: project_distance_on_horizontal_plane) and
//     goes to the bin at its body-frame azimuth, rounded (ObstacleMath::get_bin_at_angle);
//   - a bin keeps the minimum of its returns; a bin with none is free to max range (PX4's
//     distance_sensor out-of-range reading), so a 360 deg lidar sees every bin in every scan;
//   - the scan overwrites every bin (PX4's _enterData with one sensor always accepts), stamped with
//     the time the scan was taken (age counts from there, as PX4's message timestamps do).
// Yaw: our returns are in world axes; a bin's body angle is the return's azimuth minus the
// vehicle's yaw at delivery, and a bin's direction is read with the yaw at the control tick, as
// PX4 does (between scans a yawing vehicle turns its map with it).
// Ageing (RANGE_STREAM_TIMEOUT_US, 0.5 s): a bin older than that is empty; with no bin holding
// data, or the newest scan older than that, there is no data.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <limits>
#include <string>

#include "control/perceived_obstacles.h"

namespace hoverguard {

constexpr int kPx4BinCount = 72;
constexpr double kPx4BinSizeDeg = 5.0;
constexpr double kPx4RangeStreamTimeout = 0.5;  // [s] RANGE_STREAM_TIMEOUT_US
constexpr double kPx4TimeoutHold = 5.0;         // [s] TIMEOUT_HOLD_US: no data this long -> Hold

struct Px4ObstacleMap {
  static constexpr double kEmpty = std::numeric_limits<double>::infinity();  // PX4's UINT16_MAX
  std::array<double, kPx4BinCount> distance;   // [m] horizontal; kEmpty: no data
  std::array<double, kPx4BinCount> timestamp;  // [s] when measured
  std::array<double, kPx4BinCount> max_range;  // [m] of the sensor that filled it
  std::array<bool, kPx4BinCount> fov;          // ever in the sensor's field of view (_data_fov)
  double newest = -std::numeric_limits<double>::infinity();  // [s] newest scan's time
  double min_distance = kEmpty;  // [m] the sensors' smallest min range (kEmpty before any data)
  Px4ObstacleMap() {
    distance.fill(kEmpty);
    timestamp.fill(-std::numeric_limits<double>::infinity());
    max_range.fill(0.0);
    fov.fill(false);
  }
};

// Enters one scan taken at `time` (returns.valid must be true) with the vehicle at `yaw` [rad].
// Non-finite points are skipped; ranges that are not 0 <= min_range < max_range < inf throw
// std::invalid_argument naming both.
void AddPx4Returns(const RangeReturns& returns, double time, double yaw, double band_half_height,
                   Px4ObstacleMap* map);

// The map as _updateObstacleData sees it at time t: stale bins emptied, whether data is
// present, and the closest bin (over all bins with data).
struct Px4MapView {
  std::array<double, kPx4BinCount> distance;  // [m] kEmpty when empty or stale
  bool data_present = false;
  double closest_distance = Px4ObstacleMap::kEmpty;  // [m]
  int closest_bin = -1;
};
Px4MapView ViewPx4Map(const Px4ObstacleMap& map, double t);

// The vehicle's yaw [rad] (NED, clockwise from north seen from above).
double Px4Yaw(const Eigen::Quaterniond& q_IB);
// Bin i's direction in the world (north, east) for the vehicle at `yaw`; the second form takes
// cos(yaw), sin(yaw) and a table of the bins' body directions (no trigonometry per bin).
Eigen::Vector2d Px4BinDirection(int bin, double yaw);
Eigen::Vector2d Px4BinDirection(int bin, double cos_yaw, double sin_yaw);
// ObstacleMath::wrap_bin.
int Px4WrapBin(int bin);
// The bin a world direction falls in: rounded (ObstacleMath::get_bin_at_angle, used for returns
// and _getObstacleDistance) or floored (_transformSetpoint's setpoint index, half a bin off the
// centred bins: PX4's own inconsistency, kept).
int Px4BinAtDirection(const Eigen::Vector2d& direction, double yaw);
int Px4SetpointIndex(const Eigen::Vector2d& direction, double yaw);

// _adaptSetpointDirection: among the bins with data within CP_GUIDE_ANG of `index`, the one
// minimising  cp_dist/2 |i - index| - mean(d[i-1..i+1]) - d[i]  (metres; PX4 writes it in cm with
// the same weights; an empty neighbour counts cp_dist). Returns the chosen bin (index itself
// when no other bin is better).
int Px4GuidedIndex(const Px4MapView& view, int index, double cp_dist, double cp_guide_ang_deg);

}  // namespace hoverguard
