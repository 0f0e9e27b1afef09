#pragma once
// The world's triangles in an Embree BVH, built once and shared by every scan (lidar, optical flow).
// One Embree triangle geometry per WorldObject: Embree's geomID indexes a table that gives back the
// object's WorldObject::id. RAII: the device and the scene live and die with this object. Embree
// errors during setup (device, geometry, build) become exceptions; a ray that misses is a value.
//
// Embree is not included here: consumers see only the opaque RTCSceneTy (Embree's RTCScene is
// `RTCSceneTy*`), for the benchmarks and tests that call Embree directly.
//
// Coordinates: Embree works in float, so vertices, origins and ranges carry float rounding
// (about 1e-7 relative: 1e-5 m at 100 m from the origin).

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
  Eigen::Vector3f origin_I = Eigen::Vector3f::Zero();         // [m]
  Eigen::Matrix3f R_IS = Eigen::Matrix3f::Identity();         // fan frame S to world
  const Eigen::Vector3f* directions_S = nullptr;              // unit vectors, `count` of them
  std::size_t count = 0;
  float t_far = std::numeric_limits<float>::infinity();      // [m] rays end here (a hit beyond is a miss)
};

class EmbreeScene {
 public:
  // Validates `config` (path "embree") and every object's mesh (indices in range, finite
  // vertices: std::invalid_argument naming "world.objects[k]..."); Embree errors become
  // std::runtime_error with Embree's error code and message.
  explicit EmbreeScene(const WorldModel& world, const EmbreeSceneConfig& config = {});
  ~EmbreeScene();
  EmbreeScene(EmbreeScene&&) noexcept;
  EmbreeScene& operator=(EmbreeScene&&) noexcept;
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  // The first surface along origin_I + t direction_I for t in [t_near, t_far] (direction unit
  // for a range in metres). Thread-safe, as are all const methods.
  RayHit CastRay(const Eigen::Vector3f& origin_I, const Eigen::Vector3f& direction_I,
                 float t_near = 0.0f,
                 float t_far = std::numeric_limits<float>::infinity()) const;

  // Casts fan.count rays from fan.origin_I over [0, fan.t_far]; writes range[i] (inf on a miss)
  // and object_id[i] (-1 on a miss). No allocation: packets live on the stack.
  void CastFan(const RayFan& fan, RayBatching batching, float* range,
               std::int32_t* object_id) const;

  // WorldObject::id of an Embree geomID, -1 for RTC_INVALID_GEOMETRY_ID or out of range.
  std::int32_t ObjectIdOfGeometry(unsigned int geom_id) const;

  std::size_t geometry_count() const;  // objects with at least one triangle
  std::size_t triangle_count() const;
  double build_seconds() const;  // wall time of geometry upload and BVH build (rtcCommitScene)
  const EmbreeSceneConfig& config() const;
  RTCSceneTy* native_scene() const;  // Embree's RTCScene, for code that calls Embree directly

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hoverguard
