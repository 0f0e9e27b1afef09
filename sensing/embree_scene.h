#pragma once
// The world's triangles in an Embree BVH, built once and shared by every scan (lidar, optical flow).
// One Embree triangle geometry per WorldObject: Embree's geomID indexes a table that gives back the
// object's WorldObject::id. RAII: the device and the scene live and die with this object. Embree
// errors during setup (device, geometry, build) become exceptions; a ray that misses is a value.
//
// Embree is not included here: consumers see only the opaque RTCSceneTy (Embree's RTCScene is
// `RTCSceneTy*`), for the benchmarks and tests that call Embree directly.
//
// Coordinates and precision (georeferenced worlds sit 1e4..1e7 m from the origin, where a float
// step is 1 mm..1 m). Embree works in float, so the scene keeps its vertices in a frame W parallel
// to the world frame I, whose origin origin_I() is the centre of the world's bounding box, held in
// double: v_W = float(v_I - origin_I()). Callers give ray origins in the world frame in double;
// they are moved into W once per call (CastRay) or once per fan (CastFan), never per ray. So:
//  - Offset invariance: the same world translated by any offset (1e4, 1e6, 1e7 m tested) has the
//    same W-frame floats to one rounding of ~1e-16 x offset, so the same hits and ranges as at
//    the origin (tests: within 1e-5 m).
//  - Absolute precision: a coordinate x_W rounds by at most half a float ulp, <= 2^-24 |x_W|
//    (6e-8 |x_W|: 0.06 mm at 1 km, 0.2 mm at 3.3 km). Vertices: <= vertex_rounding(), half an
//    ulp of the extent E (the largest |v_W| coordinate, half the bounding box's longest side).
//    A ray leaves from RayOrigin(o_I), within 2^-24 |o_I - origin_I()| per axis of o_I; a ray
//    within a lidar's range r of a surface starts at most E + r from the centre. A range then errs
//    by at most about 2 (vertex_rounding() + 2^-24 (E + r)) sqrt(3) / |cos incidence| plus Embree's
//    own float error (~1e-7 t / |cos incidence|); tests/sensing/embree_scene_test.cc checks a wall
//    3.3 km from the centre of a world 1e6 m from the origin against the exact range.
//  - The constructor refuses (std::invalid_argument, with the extent and the limit) a world whose
//    vertex_rounding() exceeds config.max_vertex_rounding (1 mm: E < 32768 m, a world up to
//    65 km across); raise it knowingly for larger worlds, or split them.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "src/world/world_model.h"

struct RTCSceneTy;

namespace hoverguard {

// Embree's BVH build quality. Measured on a 2-core machine (tests/benchmarks/lidar_benchmark,
// BM_SceneBuild) for the 0.1 trees/m^2 forest of 128 k triangles: see sensing/README.md.
enum class BvhQuality { kLow, kMedium, kHigh };
const char* BvhQualityName(BvhQuality quality);  // "low", "medium", "high"

struct EmbreeSceneConfig {
  BvhQuality build_quality = BvhQuality::kMedium;
  // RTC_SCENE_FLAG_ROBUST: watertight traversal (no ray slips between two triangles sharing an
  // edge or vertex) at some speed cost. Off by default: random lidar rays almost never graze edges.
  bool robust = false;
  int threads = 0;  // >= 0: Embree/TBB worker threads for the build; 0 = Embree's default (all)
  // [m] > 0: the largest float rounding accepted for a vertex in the scene frame W (see
  // "Coordinates and precision" above): 1 mm admits worlds whose extent around their centre is
  // below 32768 m.
  double max_vertex_rounding = 1e-3;
  // Throws std::invalid_argument, e.g. "embree.threads = -1: must be >= 0".
  void Validate(const std::string& path = "embree") const;
};

// The outcome of one ray: a hit is not guaranteed, so a miss is a value, not an error.
struct RayHit {
  bool hit = false;
  float range = std::numeric_limits<float>::infinity();  // [m] along the unit direction; inf on a miss
  std::int32_t object_id = -1;                            // WorldObject::id; -1 on a miss
};

// How a batch of rays is handed to Embree. Results agree to float rounding (tests: 1e-4 m).
// kPacket16 (rtcIntersect16) and kPacket8 are the fastest for spinning-lidar columns here;
// rtcIntersect1M streams were slower (tests/benchmarks/lidar_benchmark.cc, sensing/README.md).
enum class RayBatching { kSingle, kPacket8, kPacket16 };
const char* RayBatchingName(RayBatching batching);  // "single", "packet8", "packet16"

// A fan of rays from one origin: direction i in the world is R_IS * directions_S[i]. Consecutive
// rays are packed together, so order them coherently (a spinning lidar: one column after another).
struct RayFan {
  Eigen::Vector3d origin_I = Eigen::Vector3d::Zero();         // [m] world frame (double)
  Eigen::Matrix3f R_IS = Eigen::Matrix3f::Identity();         // fan frame S to world
  const Eigen::Vector3f* directions_S = nullptr;              // unit vectors, `count` of them
  std::size_t count = 0;
  float t_far = std::numeric_limits<float>::infinity();      // [m] rays end here (a hit beyond is a miss)
};

class EmbreeScene {
 public:
  // Validates `config` (path "embree") and every object's mesh (indices in range, finite
  // vertices: std::invalid_argument naming "world.objects[k]..."), and the world's extent against
  // config.max_vertex_rounding (std::invalid_argument naming world.source, the extent, the centre
  // and the limit); Embree errors become std::runtime_error with Embree's error code and message.
  explicit EmbreeScene(const WorldModel& world, const EmbreeSceneConfig& config = {});
  ~EmbreeScene();
  EmbreeScene(EmbreeScene&&) noexcept;
  EmbreeScene& operator=(EmbreeScene&&) noexcept;
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  // The first surface along RayOrigin(origin_I) + t direction_I for t in [t_near, t_far]
  // (direction unit for a range in metres). Thread-safe, as are all const methods.
  RayHit CastRay(const Eigen::Vector3d& origin_I, const Eigen::Vector3f& direction_I,
                 float t_near = 0.0f,
                 float t_far = std::numeric_limits<float>::infinity()) const;

  // Casts fan.count rays from RayOrigin(fan.origin_I) over [0, fan.t_far]; writes range[i] (inf
  // on a miss) and object_id[i] (-1 on a miss). No allocation: packets live on the stack.
  void CastFan(const RayFan& fan, RayBatching batching, float* range,
               std::int32_t* object_id) const;

  // The scene frame W: its origin in the world (the centre of the world's bounding box; zero for
  // a world without vertices), a world point in W as Embree sees it, and the world point a ray
  // given origin p_I actually leaves from (p_I rounded to W's floats).
  const Eigen::Vector3d& origin_I() const;
  Eigen::Vector3f ToScene(const Eigen::Vector3d& p_I) const;
  Eigen::Vector3d RayOrigin(const Eigen::Vector3d& p_I) const;
  double extent() const;           // [m] E: the largest |v_W| coordinate of a vertex
  double vertex_rounding() const;  // [m] half a float ulp at E: the most a vertex rounds by

  // WorldObject::id of an Embree geomID, -1 for RTC_INVALID_GEOMETRY_ID or out of range.
  std::int32_t ObjectIdOfGeometry(unsigned int geom_id) const;

  std::size_t geometry_count() const;  // objects with at least one triangle
  std::size_t triangle_count() const;
  double build_seconds() const;  // wall time of geometry upload and BVH build (rtcCommitScene)
  const EmbreeSceneConfig& config() const;
  // Embree's RTCScene, for code that calls Embree directly: its coordinates are in W (ToScene).
  RTCSceneTy* native_scene() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hoverguard
