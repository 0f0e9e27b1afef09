#include "sensing/embree_scene.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>
#include <stdexcept>
#include <string>
#include <utility>

#include "control/parameter_checks.h"

namespace hoverguard {

const char* BvhQualityName(BvhQuality quality) {
  switch (quality) {
    case BvhQuality::kLow: return "low";
    case BvhQuality::kMedium: return "medium";
    case BvhQuality::kHigh: return "high";
  }
  return "unknown";
}

const char* RayBatchingName(RayBatching batching) {
  switch (batching) {
    case RayBatching::kSingle: return "single";
    case RayBatching::kPacket8: return "packet8";
    case RayBatching::kPacket16: return "packet16";
  }
  return "unknown";
}

void EmbreeSceneConfig::Validate(const std::string& path) const {
  if (threads < 0) {
    throw std::invalid_argument(path + ".threads = " + std::to_string(threads) + ": must be >= 0");
  }
  RequirePositive(path + ".max_vertex_rounding", max_vertex_rounding);
  switch (build_quality) {
    case BvhQuality::kLow:
    case BvhQuality::kMedium:
    case BvhQuality::kHigh: break;
    default:
      throw std::invalid_argument(path + ".build_quality = " +
                                  std::to_string(static_cast<int>(build_quality)) +
                                  ": must be low, medium or high");
  }
}

namespace {

const char* ErrorName(RTCError code) {
  switch (code) {
    case RTC_ERROR_NONE: return "RTC_ERROR_NONE";
    case RTC_ERROR_UNKNOWN: return "RTC_ERROR_UNKNOWN";
    case RTC_ERROR_INVALID_ARGUMENT: return "RTC_ERROR_INVALID_ARGUMENT";
    case RTC_ERROR_INVALID_OPERATION: return "RTC_ERROR_INVALID_OPERATION";
    case RTC_ERROR_OUT_OF_MEMORY: return "RTC_ERROR_OUT_OF_MEMORY";
    case RTC_ERROR_UNSUPPORTED_CPU: return "RTC_ERROR_UNSUPPORTED_CPU";
    case RTC_ERROR_CANCELLED: return "RTC_ERROR_CANCELLED";
  }
  return "RTC_ERROR_?";
}

RTCBuildQuality ToEmbree(BvhQuality quality) {
  switch (quality) {
    case BvhQuality::kLow: return RTC_BUILD_QUALITY_LOW;
    case BvhQuality::kMedium: return RTC_BUILD_QUALITY_MEDIUM;
    case BvhQuality::kHigh: return RTC_BUILD_QUALITY_HIGH;
  }
  return RTC_BUILD_QUALITY_MEDIUM;
}

// Refuses meshes Embree would accept silently and then misbehave on (Embree does not check
// indices): the path names the object and the offending triangle or vertex.
void ValidateMesh(const std::string& path, const TriangleMesh& mesh) {
  const int n = static_cast<int>(mesh.vertices_I.size());
  for (std::size_t k = 0; k < mesh.vertices_I.size(); ++k) {
    if (!mesh.vertices_I[k].allFinite()) {
      throw std::invalid_argument(path + ".vertices_I[" + std::to_string(k) + "]: must be finite");
    }
  }
  for (std::size_t k = 0; k < mesh.triangles.size(); ++k) {
    const Eigen::Vector3i& t = mesh.triangles[k];
    if (t.minCoeff() < 0 || t.maxCoeff() >= n) {
      throw std::invalid_argument(path + ".triangles[" + std::to_string(k) + "] = (" +
                                  std::to_string(t[0]) + ", " + std::to_string(t[1]) + ", " +
                                  std::to_string(t[2]) + "): vertex index out of [0, " +
                                  std::to_string(n) + ")");
    }
  }
}

// Half a float ulp at |x| = e: the most a coordinate of magnitude <= e rounds by.
double HalfUlp(double e) {
  const float f = static_cast<float>(e);
  return 0.5 * (static_cast<double>(std::nextafter(f, std::numeric_limits<float>::infinity())) - f);
}

inline void FillRay(RTCRayHit& rh, const Eigen::Vector3f& o, const Eigen::Vector3f& d, float t_near,
                    float t_far) {
  rh.ray.org_x = o.x();
  rh.ray.org_y = o.y();
  rh.ray.org_z = o.z();
  rh.ray.tnear = t_near;
  rh.ray.dir_x = d.x();
  rh.ray.dir_y = d.y();
  rh.ray.dir_z = d.z();
  rh.ray.time = 0.0f;
  rh.ray.tfar = t_far;
  rh.ray.mask = 0xFFFFFFFFu;
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
}

// rtcIntersect8 / rtcIntersect16 behind one template.
template <int N> struct Packet;
template <> struct Packet<8> {
  using Type = RTCRayHit8;
  static void Intersect(const int* valid, RTCScene scene, RTCIntersectContext* context, Type* rh) {
    rtcIntersect8(valid, scene, context, rh);
  }
};
template <> struct Packet<16> {
  using Type = RTCRayHit16;
  static void Intersect(const int* valid, RTCScene scene, RTCIntersectContext* context, Type* rh) {
    rtcIntersect16(valid, scene, context, rh);
  }
};

}  // namespace

struct EmbreeScene::Impl {
  EmbreeSceneConfig config;
  Eigen::Vector3d origin_I = Eigen::Vector3d::Zero();  // the scene frame W's origin
  double extent = 0.0;                                 // largest |v_W| coordinate
  Eigen::Vector3f ToScene(const Eigen::Vector3d& p_I) const { return (p_I - origin_I).cast<float>(); }
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::vector<std::int32_t> object_of_geometry;  // geomID -> WorldObject::id
  std::size_t triangle_count = 0;
  double build_seconds = 0.0;
  std::mutex error_mutex;
  std::string last_error;  // Embree's message, from the error callback

  ~Impl() {
    if (scene != nullptr) rtcReleaseScene(scene);
    if (device != nullptr) rtcReleaseDevice(device);
  }

  static void OnError(void* user, RTCError /*code*/, const char* message) {
    Impl* self = static_cast<Impl*>(user);
    std::lock_guard<std::mutex> lock(self->error_mutex);
    self->last_error = message != nullptr ? message : "";
  }

  // Throws if the device reports an error since the last check.
  void Check(const char* call) {
    const RTCError code = rtcGetDeviceError(device);
    if (code == RTC_ERROR_NONE) return;
    std::string message;
    {
      std::lock_guard<std::mutex> lock(error_mutex);
      message.swap(last_error);
    }
    throw std::runtime_error(std::string("Embree ") + call + " failed: " + ErrorName(code) +
                             (message.empty() ? "" : ": " + message));
  }

  template <int N>
  void CastPackets(const RayFan& fan, float* range, std::int32_t* object_id) const;
};

EmbreeScene::EmbreeScene(const WorldModel& world, const EmbreeSceneConfig& config)
    : impl_(std::make_unique<Impl>()) {
  config.Validate("embree");
  for (std::size_t k = 0; k < world.objects.size(); ++k) {
    ValidateMesh("world.objects[" + std::to_string(k) + "].mesh", world.objects[k].mesh);
  }
  Impl& s = *impl_;
  s.config = config;
  // The scene frame W: centred on the world's bounding box, so floats hold coordinates relative
  // to it, whatever the georeferenced offset (embree_scene.h, "Coordinates and precision").
  Eigen::AlignedBox3d bounds;
  for (const WorldObject& object : world.objects) {
    for (const Eigen::Vector3d& v : object.mesh.vertices_I) bounds.extend(v);
  }
  if (!bounds.isEmpty()) {
    s.origin_I = bounds.center();
    for (const WorldObject& object : world.objects) {
      for (const Eigen::Vector3d& v : object.mesh.vertices_I) {
        s.extent = std::max(s.extent, (v - s.origin_I).lpNorm<Eigen::Infinity>());
      }
    }
  }
  if (HalfUlp(s.extent) > config.max_vertex_rounding) {
    throw std::invalid_argument(
        (world.source.empty() ? std::string("world") : world.source) + ": vertices extend " +
        FormatValue(s.extent) + " m from the scene centre (" +
        FormatValue(s.origin_I.x()) + ", " + FormatValue(s.origin_I.y()) + ", " +
        FormatValue(s.origin_I.z()) + "); Embree's floats round them by up to " +
        FormatValue(HalfUlp(s.extent)) + " m > embree.max_vertex_rounding = " +
        FormatValue(config.max_vertex_rounding) + " m (1 mm holds for an extent below 32768 m)");
  }
  const std::string device_config =
      config.threads > 0 ? "threads=" + std::to_string(config.threads) : std::string();
  s.device = rtcNewDevice(device_config.empty() ? nullptr : device_config.c_str());
  if (s.device == nullptr) {
    throw std::runtime_error(std::string("Embree rtcNewDevice failed: ") +
                             ErrorName(rtcGetDeviceError(nullptr)));
  }
  rtcSetDeviceErrorFunction(s.device, &Impl::OnError, &s);

  const auto start = std::chrono::steady_clock::now();
  s.scene = rtcNewScene(s.device);
  s.Check("rtcNewScene");
  rtcSetSceneFlags(s.scene, config.robust ? RTC_SCENE_FLAG_ROBUST : RTC_SCENE_FLAG_NONE);
  rtcSetSceneBuildQuality(s.scene, ToEmbree(config.build_quality));
  s.Check("rtcSetSceneBuildQuality");
  for (const WorldObject& object : world.objects) {
    const TriangleMesh& mesh = object.mesh;
    if (mesh.triangles.empty()) continue;  // nothing to hit; Embree refuses empty buffers
    RTCGeometry geometry = rtcNewGeometry(s.device, RTC_GEOMETRY_TYPE_TRIANGLE);
    s.Check("rtcNewGeometry");
    rtcSetGeometryBuildQuality(geometry, ToEmbree(config.build_quality));
    float* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
        geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float),
        mesh.vertices_I.size()));
    unsigned int* indices = static_cast<unsigned int*>(rtcSetNewGeometryBuffer(
        geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned int),
        mesh.triangles.size()));
    if (vertices == nullptr || indices == nullptr) {
      rtcReleaseGeometry(geometry);
      s.Check("rtcSetNewGeometryBuffer");
      throw std::runtime_error("Embree rtcSetNewGeometryBuffer failed for " + object.name);
    }
    for (std::size_t k = 0; k < mesh.vertices_I.size(); ++k) {
      const Eigen::Vector3f v_W = s.ToScene(mesh.vertices_I[k]);
      for (int j = 0; j < 3; ++j) vertices[3 * k + j] = v_W[j];
    }
    for (std::size_t k = 0; k < mesh.triangles.size(); ++k) {
      for (int j = 0; j < 3; ++j) indices[3 * k + j] = static_cast<unsigned int>(mesh.triangles[k][j]);
    }
    rtcCommitGeometry(geometry);
    const unsigned int geom_id = rtcAttachGeometry(s.scene, geometry);
    rtcReleaseGeometry(geometry);  // the scene holds it now
    s.Check("rtcAttachGeometry");
    if (geom_id >= s.object_of_geometry.size()) s.object_of_geometry.resize(geom_id + 1, -1);
    s.object_of_geometry[geom_id] = object.id;
    s.triangle_count += mesh.triangles.size();
  }
  rtcCommitScene(s.scene);
  s.Check("rtcCommitScene");
  s.build_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

EmbreeScene::~EmbreeScene() = default;
EmbreeScene::EmbreeScene(EmbreeScene&&) noexcept = default;
EmbreeScene& EmbreeScene::operator=(EmbreeScene&&) noexcept = default;

std::int32_t EmbreeScene::ObjectIdOfGeometry(unsigned int geom_id) const {
  if (geom_id >= impl_->object_of_geometry.size()) return -1;  // also RTC_INVALID_GEOMETRY_ID
  return impl_->object_of_geometry[geom_id];
}

RayHit EmbreeScene::CastRay(const Eigen::Vector3d& origin_I, const Eigen::Vector3f& direction_I,
                            float t_near, float t_far) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh;
  FillRay(rh, impl_->ToScene(origin_I), direction_I, t_near, t_far);
  rtcIntersect1(impl_->scene, &context, &rh);
  RayHit out;
  if (rh.hit.geomID != RTC_INVALID_GEOMETRY_ID) {
    out.hit = true;
    out.range = rh.ray.tfar;
    out.object_id = ObjectIdOfGeometry(rh.hit.geomID);
  }
  return out;
}

template <int N>
void EmbreeScene::Impl::CastPackets(const RayFan& fan, float* range,
                                    std::int32_t* object_id) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;  // all rays of a fan share the origin
  alignas(64) int valid[N];
  typename Packet<N>::Type rh;
  const Eigen::Vector3f origin_W = ToScene(fan.origin_I);  // once per fan
  // Embree updates only tfar and the hit: the other inputs are set once for the whole fan.
  for (int k = 0; k < N; ++k) {
    rh.ray.org_x[k] = origin_W.x();
    rh.ray.org_y[k] = origin_W.y();
    rh.ray.org_z[k] = origin_W.z();
    rh.ray.tnear[k] = 0.0f;
    rh.ray.dir_x[k] = 1.0f;
    rh.ray.dir_y[k] = 0.0f;
    rh.ray.dir_z[k] = 0.0f;
    rh.ray.time[k] = 0.0f;
    rh.ray.mask[k] = 0xFFFFFFFFu;
    rh.ray.id[k] = static_cast<unsigned int>(k);
    rh.ray.flags[k] = 0;
    rh.hit.instID[0][k] = RTC_INVALID_GEOMETRY_ID;
  }
  const Eigen::Matrix3f& R = fan.R_IS;
  const float r00 = R(0, 0), r01 = R(0, 1), r02 = R(0, 2);
  const float r10 = R(1, 0), r11 = R(1, 1), r12 = R(1, 2);
  const float r20 = R(2, 0), r21 = R(2, 1), r22 = R(2, 2);
  const float inf = std::numeric_limits<float>::infinity();
  const std::size_t table = object_of_geometry.size();
  for (std::size_t first = 0; first < fan.count; first += N) {
    const int lanes = static_cast<int>(std::min<std::size_t>(N, fan.count - first));
    const Eigen::Vector3f* d = fan.directions_S + first;
    for (int k = 0; k < lanes; ++k) {
      valid[k] = -1;
      rh.ray.dir_x[k] = r00 * d[k].x() + r01 * d[k].y() + r02 * d[k].z();
      rh.ray.dir_y[k] = r10 * d[k].x() + r11 * d[k].y() + r12 * d[k].z();
      rh.ray.dir_z[k] = r20 * d[k].x() + r21 * d[k].y() + r22 * d[k].z();
      rh.ray.tfar[k] = fan.t_far;
      rh.hit.geomID[k] = RTC_INVALID_GEOMETRY_ID;
    }
    for (int k = lanes; k < N; ++k) valid[k] = 0;  // the last, partial packet
    Packet<N>::Intersect(valid, scene, &context, &rh);
    for (int k = 0; k < lanes; ++k) {
      const unsigned int geom = rh.hit.geomID[k];
      const bool hit = geom != RTC_INVALID_GEOMETRY_ID;
      range[first + k] = hit ? rh.ray.tfar[k] : inf;
      object_id[first + k] = hit && geom < table ? object_of_geometry[geom] : -1;
    }
  }
}

void EmbreeScene::CastFan(const RayFan& fan, RayBatching batching, float* range,
                          std::int32_t* object_id) const {
  if (fan.count == 0) return;
  if (fan.directions_S == nullptr || range == nullptr || object_id == nullptr) {
    throw std::invalid_argument("EmbreeScene::CastFan: null directions or output arrays");
  }
  switch (batching) {
    case RayBatching::kPacket16: impl_->CastPackets<16>(fan, range, object_id); return;
    case RayBatching::kPacket8: impl_->CastPackets<8>(fan, range, object_id); return;
    case RayBatching::kSingle: break;
  }
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  RTCRayHit rh;
  const Eigen::Vector3f origin_W = impl_->ToScene(fan.origin_I);
  for (std::size_t i = 0; i < fan.count; ++i) {
    FillRay(rh, origin_W, fan.R_IS * fan.directions_S[i], 0.0f, fan.t_far);
    rtcIntersect1(impl_->scene, &context, &rh);
    const bool hit = rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
    range[i] = hit ? rh.ray.tfar : std::numeric_limits<float>::infinity();
    object_id[i] = hit ? ObjectIdOfGeometry(rh.hit.geomID) : -1;
  }
}

const Eigen::Vector3d& EmbreeScene::origin_I() const { return impl_->origin_I; }
Eigen::Vector3f EmbreeScene::ToScene(const Eigen::Vector3d& p_I) const { return impl_->ToScene(p_I); }
Eigen::Vector3d EmbreeScene::RayOrigin(const Eigen::Vector3d& p_I) const {
  return impl_->origin_I + impl_->ToScene(p_I).cast<double>();
}
double EmbreeScene::extent() const { return impl_->extent; }
double EmbreeScene::vertex_rounding() const { return HalfUlp(impl_->extent); }
std::size_t EmbreeScene::geometry_count() const { return impl_->object_of_geometry.size(); }
std::size_t EmbreeScene::triangle_count() const { return impl_->triangle_count; }
double EmbreeScene::build_seconds() const { return impl_->build_seconds; }
const EmbreeSceneConfig& EmbreeScene::config() const { return impl_->config; }
RTCSceneTy* EmbreeScene::native_scene() const { return impl_->scene; }

}  // namespace hoverguard
