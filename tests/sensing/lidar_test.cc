#include "sensing/lidar.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <new>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "src/world/primitives.h"
#include "tests/sensing/far_world.h"

// Every operator new in this executable is counted, to show that a scan in steady state does not
// allocate (Embree's own allocations go through its aligned allocator and are only made at build).
namespace {
std::atomic<long> g_allocations{0};
}  // namespace
void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t n, std::align_val_t a) {
  ++g_allocations;
  const std::size_t align = static_cast<std::size_t>(a);
  if (void* p = std::aligned_alloc(align, (std::max<std::size_t>(n, 1) + align - 1) / align * align)) return p;
  throw std::bad_alloc();
}
// GCC 12 takes operator new for its built-in one where it inlines these deletes, and warns that
// free() meets a new'd pointer; here every new is malloc or aligned_alloc, which free() matches.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace hoverguard {
namespace {

constexpr double kTol = 1e-4;  // [m]
constexpr double kDeg = M_PI / 180.0;

Eigen::Isometry3d Pose(const Eigen::Vector3d& p, const Eigen::Matrix3d& R = Eigen::Matrix3d::Identity()) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = R;
  T.translation() = p;
  return T;
}

Eigen::Quaterniond YawPitchRoll(double yaw, double pitch, double roll) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()));
}

// A closed room: an axis-aligned box seen from inside (Embree does not cull back faces).
const Eigen::Vector3d kRoomCentre(1.0, 2.0, -3.0), kRoomExtents(20.0, 14.0, 8.0);
WorldModel Room() {
  WorldModel world;
  world.objects.push_back(MakeBox("room", Pose(kRoomCentre), kRoomExtents));
  world.objects.back().id = 5;
  return world;
}

// Range from o (inside) along d to the room's walls.
double RoomExit(const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  double t = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {
    const double h = 0.5 * kRoomExtents[k];
    if (d[k] > 0) t = std::min(t, (kRoomCentre[k] + h - o[k]) / d[k]);
    if (d[k] < 0) t = std::min(t, (kRoomCentre[k] - h - o[k]) / d[k]);
  }
  return t;
}

const Eigen::Vector3d kInRoom(2.3, 1.1, -2.2);  // off-centre: no ray lands on a face diagonal
const Eigen::Quaterniond kTilted = YawPitchRoll(0.4, 0.15, -0.1);

TEST(Lidar, RoomRangesMatchAnalyticWallsForEveryRayAndBatching) {
  const WorldModel world = Room();
  const EmbreeScene scene(world);
  std::mt19937_64 rng(1);
  for (RayBatching batching : {RayBatching::kSingle, RayBatching::kPacket8, RayBatching::kPacket16}) {
    LidarConfig config = Spinning16Lidar();
    config.batching = batching;
    config.mount.p_BS = Eigen::Vector3d(0.1, 0.0, -0.2);
    const Lidar lidar(config);
    const LidarScan scan = lidar.Scan(scene, kInRoom, kTilted, 12.5, rng);
    ASSERT_EQ(scan.size(), 28800u);
    EXPECT_EQ(scan.beams, 16);
    EXPECT_EQ(scan.columns, 1800);
    EXPECT_EQ(scan.time, 12.5);
    EXPECT_EQ(scan.return_count, 28800u);
    const Eigen::Vector3d o = scan.T_IS.translation();
    EXPECT_TRUE(o.isApprox(kInRoom + kTilted * config.mount.p_BS, 1e-12));
    for (std::size_t i = 0; i < scan.size(); ++i) {
      const Eigen::Vector3d d_S = lidar.directions_S()[i].cast<double>();
      const Eigen::Vector3d d_I = scan.T_IS.linear() * d_S;
      const double expected = RoomExit(o, d_I);
      ASSERT_EQ(scan.status[i], ReturnStatus::kHit) << RayBatchingName(batching) << " ray " << i;
      ASSERT_NEAR(scan.range[i], expected, kTol) << RayBatchingName(batching) << " ray " << i;
      EXPECT_EQ(scan.range[i], scan.true_range[i]);  // noise-free
      EXPECT_EQ(scan.object_id[i], 5);
      EXPECT_LT((scan.PointI(i) - (o + expected * d_I)).norm(), kTol);
      EXPECT_LT((scan.points_S[i].cast<double>() - expected * d_S).norm(), kTol);
    }
  }
}

// Flat ground at z = 0 (NED: z down), the body 3 m above it.
WorldModel Ground() {
  WorldModel world;
  world.objects.push_back(MakeGroundPlane("ground", 0.0, 2000.0));
  return world;
}

TEST(Lidar, GyroStabilisedRingsHitLevelGroundAtHOverSinElevation) {
  const EmbreeScene scene(Ground());
  LidarConfig config = Spinning16Lidar();
  config.mount.mode = MountMode::kGyroStabilised;
  const Lidar lidar(config);
  std::mt19937_64 rng(2);
  const double yaw = 30 * kDeg, h = 3.0;
  const LidarScan scan = lidar.Scan(scene, {0, 0, -h}, YawPitchRoll(yaw, 10 * kDeg, 20 * kDeg), 0.0, rng);
  int hits = 0;
  for (int c = 0; c < scan.columns; ++c) {
    for (int b = 0; b < scan.beams; ++b) {
      const std::size_t i = scan.Index(b, c);
      const double el = config.pattern.elevations_deg[b] * kDeg;
      const double expected = el < 0 ? h / std::sin(-el) : std::numeric_limits<double>::infinity();
      if (expected <= config.max_range) {
        ASSERT_EQ(scan.status[i], ReturnStatus::kHit) << "beam " << b << " column " << c;
        ASSERT_NEAR(scan.range[i], expected, kTol) << "beam " << b << " column " << c;
        ++hits;
      } else {
        ASSERT_EQ(scan.status[i], ReturnStatus::kMiss) << "beam " << b << " column " << c;
        ASSERT_TRUE(std::isnan(scan.range[i]));
        ASSERT_TRUE(std::isnan(scan.points_L[i].x()));
      }
    }
  }
  EXPECT_EQ(hits, 1800 * 7);  // -15 ... -3 deg reach the ground within 100 m; -1 deg (172 m) not
  // Column 0 looks along the body's heading: its ground points lie at azimuth = yaw.
  const Eigen::Vector3f p = scan.points_L[scan.Index(0, 0)];  // from the sensor
  EXPECT_NEAR(std::atan2(p.y(), p.x()), yaw, 1e-5);
}

// The beams' elevation span (what a law's returns carry): the pattern's lowest and highest beam,
// within the float directions' rounding; an explicit pattern's from its directions.
TEST(Lidar, ElevationSpanIsThePatternsLowestAndHighestBeam) {
  const Lidar spinning(Spinning16Lidar());  // -15 ... +15 deg
  EXPECT_NEAR(spinning.min_elevation_rad(), -15 * kDeg, 1e-6);
  EXPECT_NEAR(spinning.max_elevation_rad(), 15 * kDeg, 1e-6);
  LidarConfig config = Spinning16Lidar();
  config.pattern = ExplicitPattern({{1, 0, 0}, {1, 0, -1}, {0, 1, 0.5}});  // z down: -z is up
  const Lidar explicit_lidar(config);
  EXPECT_NEAR(explicit_lidar.min_elevation_rad(), std::asin(-0.5 / std::sqrt(1.25)), 1e-6);
  EXPECT_NEAR(explicit_lidar.max_elevation_rad(), 45 * kDeg, 1e-6);
}

TEST(Lidar, BodyFixedMountFollowsTheBodyAttitudeAndTheMountRotation) {
  const EmbreeScene scene(Ground());
  LidarConfig config = Spinning16Lidar();
  config.mount.R_BS = Eigen::AngleAxisd(-25 * kDeg, Eigen::Vector3d::UnitY()).toRotationMatrix();
  config.mount.p_BS = Eigen::Vector3d(0.3, 0.1, 0.2);
  const Lidar lidar(config);
  std::mt19937_64 rng(3);
  const Eigen::Quaterniond q_IB = YawPitchRoll(30 * kDeg, 10 * kDeg, 20 * kDeg);
  const Eigen::Vector3d p_IB(4.0, -2.0, -3.0);
  const LidarScan scan = lidar.Scan(scene, p_IB, q_IB, 0.0, rng);
  const Eigen::Matrix3d R_IS = q_IB.toRotationMatrix() * config.mount.R_BS;
  const Eigen::Vector3d o = p_IB + q_IB * config.mount.p_BS;
  ASSERT_TRUE(scan.T_IS.linear().isApprox(R_IS, 1e-12));
  ASSERT_TRUE(scan.T_IB.linear().isApprox(q_IB.toRotationMatrix(), 1e-12));
  int hits = 0, misses = 0;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const Eigen::Vector3d d_I = R_IS * lidar.directions_S()[i].cast<double>();
    const double t = d_I.z() > 0 ? -o.z() / d_I.z() : std::numeric_limits<double>::infinity();
    if (std::abs(t - config.max_range) < 1e-2) continue;  // on the range limit: either is right
    if (t < config.max_range) {
      ASSERT_EQ(scan.status[i], ReturnStatus::kHit) << "ray " << i;
      // Embree's float direction (rounded to ~1e-7) moves a hit at grazing incidence by
      // t * 1e-7 / |d_z|: 2e-4 m at 88 m where d_z = 0.034.
      const double tol = kTol + t * 3e-7 / d_I.z();
      ASSERT_NEAR(scan.range[i], t, tol) << "ray " << i;
      EXPECT_NEAR(scan.PointI(i).z(), 0.0, tol);
      EXPECT_LT((scan.points_L[i] - scan.T_IS.linear().cast<float>() * scan.points_S[i]).norm(), 1e-4f);
      ++hits;
    } else {
      ASSERT_EQ(scan.status[i], ReturnStatus::kMiss) << "ray " << i;
      ++misses;
    }
  }
  // Tilted by body roll/pitch and the mount, rings reach the ground on one side only: ranges vary
  // with azimuth, unlike the stabilised sensor's.
  EXPECT_GT(hits, 5000);
  EXPECT_GT(misses, 5000);
}

TEST(Lidar, SurfacesCloserThanMinRangeBlockTheBeam) {
  WorldModel world = Room();
  const Eigen::Vector3d crate_centre = kInRoom + Eigen::Vector3d(0.05, -0.03, 0.02);
  world.objects.push_back(MakeBox("crate", Pose(crate_centre), {0.6, 0.6, 0.6}));
  world.objects.back().id = 8;
  const EmbreeScene scene(world);
  LidarConfig config = Spinning16Lidar();
  config.min_range = 0.6;  // beyond every point of the crate (its farthest corner: 0.58 m)
  std::mt19937_64 rng(4);
  LidarScan scan = Lidar(config).Scan(scene, kInRoom, Eigen::Quaterniond::Identity(), 0.0, rng);
  EXPECT_EQ(scan.return_count, 0u);
  for (std::size_t i = 0; i < scan.size(); ++i) {
    ASSERT_EQ(scan.status[i], ReturnStatus::kTooClose) << "ray " << i;
    ASSERT_EQ(scan.object_id[i], 8);  // the crate, not the room behind it
    ASSERT_GE(scan.true_range[i], 0.25f - 1e-5f);
    ASSERT_LE(scan.true_range[i], 0.58f);
    ASSERT_TRUE(std::isnan(scan.range[i]));
    ASSERT_TRUE(std::isnan(scan.points_S[i].x()));
  }
  config.min_range = 0.2;
  scan = Lidar(config).Scan(scene, kInRoom, Eigen::Quaterniond::Identity(), 0.0, rng);
  EXPECT_EQ(scan.return_count, scan.size());
  for (std::size_t i = 0; i < scan.size(); ++i) ASSERT_EQ(scan.object_id[i], 8);
}

TEST(Lidar, RobustSceneKeepsRaysAlongABoxEdgeFromSlippingThrough) {
  // The sensor at a box's centre: the columns at azimuth 45, 135, ... deg run exactly along its
  // vertical edges. Without RTC_SCENE_FLAG_ROBUST, 5 of those 64 rays slip between the two faces
  // and report the room behind (measured; sensing/README.md); with it, none does.
  WorldModel world = Room();
  world.objects.push_back(MakeBox("crate", Pose(kInRoom), {0.6, 0.6, 0.6}));
  world.objects.back().id = 8;
  EmbreeSceneConfig robust;
  robust.robust = true;
  const EmbreeScene scene(world, robust);
  LidarConfig config = Spinning16Lidar();
  config.min_range = 0.1;
  std::mt19937_64 rng(4);
  const LidarScan scan = Lidar(config).Scan(scene, kInRoom, Eigen::Quaterniond::Identity(), 0.0, rng);
  for (std::size_t i = 0; i < scan.size(); ++i) {
    ASSERT_EQ(scan.object_id[i], 8) << "ray " << i;
    ASSERT_LE(scan.range[i], 0.3f * std::sqrt(3.0f) + 1e-5f);
  }
}

TEST(Lidar, NothingWithinMaxRangeIsAMiss) {
  const EmbreeScene scene(Room());
  LidarConfig config = Spinning16Lidar();
  config.max_range = 7.5;  // the west wall (-y) is 6.1 m away, every other surface farther
  const Lidar lidar(config);
  std::mt19937_64 rng(5);
  const LidarScan scan = lidar.Scan(scene, kInRoom, Eigen::Quaterniond::Identity(), 0.0, rng);
  std::size_t hits = 0;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    const double t = RoomExit(scan.T_IS.translation(), lidar.directions_S()[i].cast<double>());
    if (std::abs(t - config.max_range) < 1e-3) continue;
    const ReturnStatus expected = t < config.max_range ? ReturnStatus::kHit : ReturnStatus::kMiss;
    ASSERT_EQ(scan.status[i], expected) << "ray " << i << " wall at " << t;
    if (expected == ReturnStatus::kMiss) {
      ASSERT_EQ(scan.object_id[i], -1);
      ASSERT_TRUE(std::isinf(scan.true_range[i]));
    }
    hits += expected == ReturnStatus::kHit;
  }
  EXPECT_GT(hits, 1000u);
  EXPECT_LT(hits, 10000u);

  const EmbreeScene empty(WorldModel{});
  const LidarScan none = lidar.Scan(empty, kInRoom, Eigen::Quaterniond::Identity(), 0.0, rng);
  EXPECT_EQ(none.return_count, 0u);
  EXPECT_EQ(std::count(none.status.begin(), none.status.end(), ReturnStatus::kMiss), 28800);
}

LidarConfig NoisyLidar() {
  LidarConfig config = Spinning16Lidar();
  config.noise.range_sigma = 0.05;
  config.noise.dropout_probability = 0.1;
  config.noise.spurious_probability = 0.05;
  config.noise.spurious_max_range = 2.0;
  return config;
}

bool SameBytes(const LidarScan& a, const LidarScan& b) {
  auto same = [](const auto& x, const auto& y) {
    return x.size() == y.size() && std::memcmp(x.data(), y.data(), x.size() * sizeof(x[0])) == 0;
  };
  return same(a.status, b.status) && same(a.range, b.range) && same(a.true_range, b.true_range) &&
         same(a.object_id, b.object_id) && same(a.points_S, b.points_S) && same(a.points_L, b.points_L);
}

TEST(Lidar, SameSeedGivesAnIdenticalScanAndNoiseFreeScansLeaveTheGeneratorAlone) {
  const EmbreeScene scene(Room());
  const Lidar lidar(NoisyLidar());
  std::mt19937_64 a(77), b(77), c(78);
  const LidarScan sa = lidar.Scan(scene, kInRoom, kTilted, 0.0, a);
  const LidarScan sb = lidar.Scan(scene, kInRoom, kTilted, 0.0, b);
  const LidarScan sc = lidar.Scan(scene, kInRoom, kTilted, 0.0, c);
  EXPECT_TRUE(SameBytes(sa, sb));
  EXPECT_FALSE(SameBytes(sa, sc));
  EXPECT_EQ(a, b);

  std::mt19937_64 d(9);
  const std::mt19937_64 before = d;
  Lidar(Spinning16Lidar()).Scan(scene, kInRoom, kTilted, 0.0, d);
  EXPECT_EQ(d, before);
}

TEST(Lidar, RangeNoiseHasTheConfiguredMeanAndSigma) {
  const EmbreeScene scene(Room());
  LidarConfig config = Spinning16Lidar();
  config.noise.range_sigma = 0.05;
  std::mt19937_64 rng(10);
  const LidarScan scan = Lidar(config).Scan(scene, kInRoom, kTilted, 0.0, rng);
  double sum = 0.0, sum2 = 0.0;
  const double n = static_cast<double>(scan.size());
  for (std::size_t i = 0; i < scan.size(); ++i) {
    ASSERT_EQ(scan.status[i], ReturnStatus::kHit);
    const double e = double(scan.range[i]) - double(scan.true_range[i]);
    sum += e;
    sum2 += e * e;
    // The noisy point lies along the beam at the noisy range.
    ASSERT_NEAR(scan.points_S[i].norm(), std::abs(scan.range[i]), 1e-5);
  }
  const double mean = sum / n, sigma = std::sqrt(sum2 / n - mean * mean);
  EXPECT_LT(std::abs(mean), 3.0 * 0.05 / std::sqrt(n));               // 8.8e-4 m
  EXPECT_LT(std::abs(sigma - 0.05), 3.0 * 0.05 / std::sqrt(2.0 * n));  // 6.3e-4 m
}

TEST(Lidar, DropoutAndSpuriousRatesAreWithinThreeSigma) {
  const EmbreeScene scene(Room());
  const LidarConfig config = NoisyLidar();
  std::mt19937_64 rng(11);
  const LidarScan scan = Lidar(config).Scan(scene, kInRoom, kTilted, 0.0, rng);
  const double n = static_cast<double>(scan.size());
  const double ps = config.noise.spurious_probability, pd = config.noise.dropout_probability;
  const double spurious = std::count(scan.status.begin(), scan.status.end(), ReturnStatus::kSpurious);
  const double dropout = std::count(scan.status.begin(), scan.status.end(), ReturnStatus::kDropout);
  EXPECT_LT(std::abs(spurious - n * ps), 3.0 * std::sqrt(n * ps * (1 - ps)));
  // Dropout applies to the beams that were not made spurious.
  const double eligible = n - spurious;
  EXPECT_LT(std::abs(dropout - eligible * pd), 3.0 * std::sqrt(eligible * pd * (1 - pd)));
  // Spurious ranges are uniform over [min_range, spurious_max_range] (every wall is > 2 m away).
  double sum = 0.0;
  for (std::size_t i = 0; i < scan.size(); ++i) {
    if (scan.status[i] != ReturnStatus::kSpurious) continue;
    ASSERT_GE(scan.range[i], config.min_range);
    ASSERT_LE(scan.range[i], config.noise.spurious_max_range);
    ASSERT_LT(scan.range[i], scan.true_range[i]);
    sum += scan.range[i];
  }
  const double width = config.noise.spurious_max_range - config.min_range;
  EXPECT_LT(std::abs(sum / spurious - (config.min_range + 0.5 * width)),
            3.0 * width / std::sqrt(12.0 * spurious));
  EXPECT_EQ(scan.return_count, static_cast<std::size_t>(n - dropout));

  std::vector<Eigen::Vector3f> dense;
  for (const bool sensor_frame : {false, true}) {
    scan.CopyReturnPoints(sensor_frame, &dense);
    ASSERT_EQ(dense.size(), scan.return_count);
    std::size_t k = 0;
    for (std::size_t i = 0; i < scan.size(); ++i) {
      if (HasReturn(scan.status[i])) {
        ASSERT_EQ(dense[k++], sensor_frame ? scan.points_S[i] : scan.points_L[i]);
      }
    }
    for (const Eigen::Vector3f& p : dense) ASSERT_TRUE(p.allFinite());
  }
}

TEST(Lidar, SteadyStateScansDoNotAllocate) {
  WorldModel world = Room();
  world.objects.push_back(MakeCylinder("post", Pose({5, 3, -3}), 0.3, 8.0));
  const EmbreeScene scene(world);
  for (RayBatching batching : {RayBatching::kSingle, RayBatching::kPacket8, RayBatching::kPacket16}) {
    LidarConfig config = NoisyLidar();
    config.batching = batching;
    const Lidar lidar(config);
    std::mt19937_64 rng(12);
    LidarScan scan;
    const long first = g_allocations.load();
    lidar.Scan(scene, kInRoom, kTilted, 0.0, rng, &scan);  // the first scan sizes the buffers
    EXPECT_GE(g_allocations.load() - first, 6);             // (and the counter does count)
    const float* range_data = scan.range.data();
    const Eigen::Vector3f* points_data = scan.points_L.data();
    const long before = g_allocations.load();
    for (int k = 1; k <= 3; ++k) {
      lidar.Scan(scene, kInRoom + Eigen::Vector3d(0.5 * k, 0, 0), kTilted, 0.1 * k, rng, &scan);
    }
    EXPECT_EQ(g_allocations.load() - before, 0) << RayBatchingName(batching);
    EXPECT_EQ(scan.range.data(), range_data);
    EXPECT_EQ(scan.points_L.data(), points_data);
    EXPECT_GT(scan.return_count, 20000u);
  }
}

TEST(Lidar, SixtyFourBeamPatternsScan) {
  const EmbreeScene scene(Room());
  std::mt19937_64 rng(13);
  for (int columns : {1024, 2048}) {
    const Lidar lidar(Spinning64Lidar(columns));
    const LidarScan scan = lidar.Scan(scene, kInRoom, kTilted, 0.0, rng);
    EXPECT_EQ(scan.beams, 64);
    EXPECT_EQ(scan.columns, columns);
    EXPECT_EQ(scan.return_count, scan.size());
    EXPECT_NEAR(lidar.ColumnTimeOffset(columns / 2), 0.05, 1e-12);  // half a turn at 10 Hz
  }
}

std::string ErrorOf(const LidarConfig& config) {
  try {
    config.Validate();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(Lidar, ValidateNamesTheField) {
  LidarConfig config;
  EXPECT_EQ(ErrorOf(config), "");
  config.max_range = -1.0;
  EXPECT_EQ(ErrorOf(config), "lidar.max_range = -1: must be finite and > 0");
  config.max_range = 2.0;
  config.min_range = 5.0;
  EXPECT_EQ(ErrorOf(config), "lidar.min_range = 5 must be < lidar.max_range = 2");
  config = LidarConfig{};
  config.rate_hz = 0.0;
  EXPECT_EQ(ErrorOf(config), "lidar.rate_hz = 0: must be finite and > 0");
  config = LidarConfig{};
  config.noise.dropout_probability = 1.5;
  EXPECT_EQ(ErrorOf(config), "lidar.noise.dropout_probability = 1.5: must be in [0, 1]");
  config = LidarConfig{};
  config.noise.range_sigma = -0.1;
  EXPECT_EQ(ErrorOf(config), "lidar.noise.range_sigma = -0.1: must be finite and >= 0");
  config = LidarConfig{};
  config.noise.spurious_probability = 0.1;
  config.noise.spurious_max_range = 0.4;
  EXPECT_EQ(ErrorOf(config), "lidar.min_range = 0.5 must be < lidar.noise.spurious_max_range = 0.4");
  config = LidarConfig{};
  config.pattern.columns = 0;
  EXPECT_EQ(ErrorOf(config), "lidar.pattern.columns = 0: must be >= 1");
  config = LidarConfig{};
  config.mount.p_BS.x() = std::numeric_limits<double>::infinity();
  EXPECT_EQ(ErrorOf(config), "lidar.mount.p_BS[0] = inf: must be finite");
  EXPECT_THROW(Lidar{config}, std::invalid_argument);
}

// The same scene translated by 1e4, 1e6 and 1e7 m: the same statuses, ids and ranges, and points
// relative to the sensor (world-frame floats at 1e7 m would round by 0.5 m).
TEST(Lidar, FarFromTheOriginScansAsAtTheOrigin) {
  const WorldModel near = testing::FarTestScene();
  const EmbreeScene at_origin(near);
  LidarConfig config = Spinning16Lidar();
  config.mount.mode = MountMode::kBodyFixed;
  const Lidar lidar(config);
  const Eigen::Vector3d p_IB(0.3, -0.2, -1.5);
  const Eigen::Quaterniond q_IB = YawPitchRoll(20 * kDeg, 5 * kDeg, -3 * kDeg);
  std::mt19937_64 rng(1);
  const LidarScan a = lidar.Scan(at_origin, p_IB, q_IB, 0.0, rng);
  ASSERT_GT(a.return_count, 20000u);
  for (const Eigen::Vector3d& offset : testing::FarOffsets()) {
    const EmbreeScene far(testing::Translated(near, offset));
    const LidarScan b = lidar.Scan(far, p_IB + offset, q_IB, 0.0, rng);
    ASSERT_EQ(b.return_count, a.return_count) << "offset " << offset.x();
    double worst_range = 0.0, worst_point = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      ASSERT_EQ(a.status[i], b.status[i]) << "offset " << offset.x() << " ray " << i;
      ASSERT_EQ(a.object_id[i], b.object_id[i]) << "offset " << offset.x() << " ray " << i;
      if (!HasReturn(a.status[i])) continue;
      worst_range = std::max(worst_range, double(std::abs(a.range[i] - b.range[i])));
      worst_point = std::max(worst_point, ((b.PointI(i) - offset) - a.PointI(i)).norm());
      ASSERT_LT((b.points_L[i] - a.points_L[i]).norm(), 1e-5);
    }
    EXPECT_LE(worst_range, 1e-5) << "offset " << offset.x();
    EXPECT_LE(worst_point, 1e-5) << "offset " << offset.x();
  }
}

}  // namespace
}  // namespace hoverguard
