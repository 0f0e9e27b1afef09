#pragma once
// A scanning lidar raycast against the world's Embree scene (embree_scene.h).
//
// One Scan() is one revolution taken at one instant: every ray leaves from the sensor pose of
// that instant (no motion distortion over the 1/rate sweep). The lidar is stateless: config and
// precomputed directions; the scene, pose, time and random generator are passed to each Scan(),
// which writes into a caller-owned LidarScan whose buffers are reused, so a scan in steady state
// allocates nothing (tests/sensing/lidar_test.cc counts operator new).
//
// Per ray, in this order:
//   1. the beam is cast over [0, max_range]; a surface at range < min_range blocks it: kTooClose;
//      nothing up to max_range: kMiss;
//   2. with probability noise.spurious_probability a spurious return (dust, rain, a bird) at a range
//      uniform in [min_range, min(noise.spurious_max_range, true range or max_range)]: kSpurious;
//   3. else a beam that hit is lost with probability noise.dropout_probability: kDropout;
//   4. else kHit at the true range + N(0, noise.range_sigma^2) (not clipped; Boost's ziggurat
//      normal_distribution on the generator).
// Random numbers are drawn only for the stages whose parameter is non-zero, ray after ray, so a
// noise-free lidar never touches the generator and the same seed gives an identical scan.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sensing/beam_pattern.h"
#include "sensing/embree_scene.h"
#include "sensing/sensor_mount.h"

namespace hoverguard {

struct LidarNoise {
  double range_sigma = 0.0;           // [m] >= 0, Gaussian range noise
  double dropout_probability = 0.0;   // in [0, 1], per beam that hit
  double spurious_probability = 0.0;  // in [0, 1], per beam
  double spurious_max_range = 2.0;    // [m] > min_range when spurious_probability > 0
  void Validate(const std::string& path) const;
};

struct LidarConfig {
  BeamPattern pattern = Spinning16Pattern();
  double rate_hz = 10.0;     // [Hz] > 0, revolutions (scans) per second
  double min_range = 0.5;    // [m] >= 0, < max_range
  double max_range = 100.0;  // [m] > 0
  SensorMount mount;
  LidarNoise noise;
  RayBatching batching = RayBatching::kPacket16;  // how rays go to Embree; same results
  // Throws std::invalid_argument, e.g. "lidar.max_range = -1: must be finite and > 0".
  void Validate(const std::string& path = "lidar") const;
};

// 16 x 1800 at 10 Hz, 0.5-100 m (VLP-16 class); 64 x columns at 10 Hz, 0.3-120 m (OS1-64 class).
LidarConfig Spinning16Lidar();
LidarConfig Spinning64Lidar(int columns = 1024);

enum class ReturnStatus : std::uint8_t {
  kHit,       // a return from the surface struck (range noisy)
  kMiss,      // nothing within max_range: no return
  kTooClose,  // a surface closer than min_range blocks the beam: no return
  kDropout,   // the beam struck a surface but the return was lost: no return
  kSpurious,  // a return from nothing in the world, at a short random range
};
const char* ReturnStatusName(ReturnStatus status);  // "hit", "miss", "too_close", ...
inline bool HasReturn(ReturnStatus s) { return s == ReturnStatus::kHit || s == ReturnStatus::kSpurious; }

// One revolution, organised: ray i = column * beams + beam (beam_pattern.h). Arrays are float and
// contiguous so later stages take them without conversion: points_L.data() is 3 * size() floats
// (Eigen::Map<Eigen::Matrix3Xf> over it, or octomap::point3d's layout, 3 floats).
//
// Frames: the returns are never held as world-frame floats (at 1e6 m from the origin a float step
// is 6 cm). points_S are in the sensor frame; points_L in the scan's local frame L: the world's
// axes, origin at the sensor position T_IS.translation() (double), so p_I = T_IS.translation() +
// points_L[i] (PointI). Rays leave from EmbreeScene::RayOrigin(T_IS.translation()), the sensor
// position rounded to the scene's floats (within 2^-24 x its distance from the scene's centre per
// axis: 0.2 mm at 3.3 km); points_L are range * R_IS d_S from the sensor position, so a point errs
// by at most that rounding (embree_scene.h, "Coordinates and precision").
struct LidarScan {
  double time = 0.0;                                          // [s] stamp given to Scan()
  Eigen::Isometry3d T_IS = Eigen::Isometry3d::Identity();     // sensor pose at `time`
  Eigen::Isometry3d T_IB = Eigen::Isometry3d::Identity();     // body pose at `time`
  int beams = 0;
  int columns = 0;
  std::vector<ReturnStatus> status;
  std::vector<float> range;       // [m] measured range; NaN without a return
  std::vector<float> true_range;  // [m] ground truth: first surface along the beam within
                                  // max_range (also for kTooClose, kDropout, kSpurious); inf if none
  std::vector<std::int32_t> object_id;  // WorldObject::id of that surface; -1 if none
  std::vector<Eigen::Vector3f> points_S;  // [m] range * d_S; NaN without a return
  std::vector<Eigen::Vector3f> points_L;  // [m] R_IS * points_S: world axes, from the sensor
                                          // position (frame L above); NaN without a return
  std::size_t return_count = 0;           // rays with HasReturn(status)

  std::size_t size() const { return status.size(); }
  std::size_t Index(int beam, int column) const {
    return static_cast<std::size_t>(column) * static_cast<std::size_t>(beams) +
           static_cast<std::size_t>(beam);
  }
  // Sizes every array for beams x columns; allocates only when the capacity is short.
  void Resize(int beams, int columns);
  // Ray i's point in the world frame, in double: T_IS.translation() + points_L[i].
  Eigen::Vector3d PointI(std::size_t i) const {
    return T_IS.translation() + points_L[i].cast<double>();
  }
  // The returns only (no NaN), in ray order, into *out (capacity reused): points_S when
  // sensor_frame, else points_L; for consumers that want a dense cloud, e.g. a local map's
  // InsertScan(T_IS, points_L).
  void CopyReturnPoints(bool sensor_frame, std::vector<Eigen::Vector3f>* out) const;
};

class Lidar {
 public:
  explicit Lidar(const LidarConfig& config);  // validates, path "lidar"

  // Scans `scene` from the body pose (p_IB, q_IB) at `time` into *scan (buffers reused). `rng`
  // is used only by the noise stages that are enabled.
  void Scan(const EmbreeScene& scene, const Eigen::Vector3d& p_IB, const Eigen::Quaterniond& q_IB,
            double time, std::mt19937_64& rng, LidarScan* scan) const;
  LidarScan Scan(const EmbreeScene& scene, const Eigen::Vector3d& p_IB,
                 const Eigen::Quaterniond& q_IB, double time, std::mt19937_64& rng) const;

  const LidarConfig& config() const { return config_; }
  const std::vector<Eigen::Vector3f>& directions_S() const { return directions_S_; }
  // The span of the beams' elevations in the sensor frame, asin(-z) of each direction [rad]
  // (computed once: an avoidance law's returns carry it every scan, src/mission/scan_returns.h).
  double min_elevation_rad() const { return min_elevation_rad_; }
  double max_elevation_rad() const { return max_elevation_rad_; }
  double period() const { return 1.0 / config_.rate_hz; }  // [s] between scans
  // [s] when `column` is fired, after the revolution starts (a real sensor's sweep).
  double ColumnTimeOffset(int column) const;

 private:
  LidarConfig config_;
  std::vector<Eigen::Vector3f> directions_S_;  // unit, ray order
  double min_elevation_rad_ = M_PI / 2.0, max_elevation_rad_ = -M_PI / 2.0;
};

}  // namespace hoverguard
