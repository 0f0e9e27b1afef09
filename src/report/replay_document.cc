#include "src/report/replay_document.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "src/mission/mission_report.h"
#include "src/report/base64.h"
#include "src/mission/goal_status.h"
#include "src/report/display_mesh.h"
#include "src/validation/ground_truth.h"
#include "src/validation/point_triangle.h"

namespace hoverguard {
namespace {

using nlohmann::json;

void Push3(std::vector<float>* out, const Eigen::Vector3d& v) {
  out->insert(out->end(), {static_cast<float>(v.x()), static_cast<float>(v.y()),
                           static_cast<float>(v.z())});
}

json Array3(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

struct Nearest {
  int object_id = -1;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  double distance = std::numeric_limits<double>::infinity();
};

// Brute force over every triangle: the object whose surface is nearest to p_I (the judge does
// not keep which object gave the minimum clearance).
Nearest NearestSurface(const WorldModel& world, const Eigen::Vector3d& p_I) {
  Nearest best;
  for (const WorldObject& object : world.objects) {
    const TriangleMesh& m = object.mesh;
    for (const Eigen::Vector3i& t : m.triangles) {
      const Eigen::Vector3d& a = m.vertices_I[t[0]];
      const Eigen::Vector3d& b = m.vertices_I[t[1]];
      const Eigen::Vector3d& c = m.vertices_I[t[2]];
      if ((b - a).cross(c - a).squaredNorm() == 0.0) continue;  // degenerate: the judge drops it
      const TriangleClosestPoint q = ClosestPointOnTriangle(p_I, a, b, c);
      const double d = std::sqrt(q.squared_distance);
      if (d < best.distance) {
        best = {object.id, q.point, d};
      }
    }
  }
  return best;
}

json Event(const MissionResult& result, const WorldModel& world, const Eigen::Vector3d& origin) {
  auto name_of = [&](int id) {
    return id >= 0 && id < static_cast<int>(world.objects.size()) ? world.objects[id].name
                                                                  : std::string();
  };
  if (result.collided) {
    return {{"kind", "collision"},
            {"t", result.collision.time},
            {"p", Array3(result.collision.contact_I - origin)},
            {"vehicle_p", Array3(result.collision.p_I - origin)},
            {"object_id", result.collision.object_id},
            {"object_name", name_of(result.collision.object_id)},
            {"clearance_m", result.min_clearance_m}};
  }
  if (!std::isfinite(result.min_clearance_m)) return {{"kind", "none"}};
  const Nearest nearest = NearestSurface(world, result.min_clearance_p_I);
  return {{"kind", "min_clearance"},
          {"t", result.min_clearance_time},
          {"p", Array3(nearest.point - origin)},
          {"vehicle_p", Array3(result.min_clearance_p_I - origin)},
          {"object_id", nearest.object_id},
          {"object_name", name_of(nearest.object_id)},
          {"clearance_m", result.min_clearance_m}};
}

// Why the run ended where it did: the summary's goal_status (src/mission/goal_status.h), with
// for a stuck run when, where and the obstacles in front, for a timeout the distance left.
json Outcome(const MissionResult& result, const MissionConfig& mission, const ReplayRecording& recording) {
  json out = {{"kind", GoalStatusName(result.goal_status)}};
  switch (result.goal_status) {
    case GoalStatus::kReached:
      out["t"] = result.time_to_goal_s;
      break;
    case GoalStatus::kStuck: {
      const StuckReport& stuck = result.stuck;
      out["t"] = stuck.time_s;
      out["position_m"] = Array3(stuck.p_I);  // absolute NED
      out["goal_distance_m"] = stuck.goal_distance_m;
      out["nearest_object_id"] = stuck.obstacles.empty() ? -1 : stuck.obstacles.front().object_id;
      std::string names;
      for (const ObstacleInFront& o : stuck.obstacles) names += (names.empty() ? "" : ", ") + o.name;
      out["nearest_object"] = names.empty() ? std::string("nothing within d*") : names;
      break;
    }
    case GoalStatus::kTimeout:
      out["t"] = result.duration;
      out["goal_distance_m"] = recording.frames.empty()
                                   ? json(nullptr)
                                   : json((recording.frames.back().p_I - mission.goal.p_I).norm());
      break;
    default:
      break;
  }
  return out;
}

}  // namespace

std::string ReplayDocumentJson(const MissionConfig& mission, const MissionResult& result,
                               const WorldModel& world, const ReplayRecording& recording,
                               const ReplayDocumentOptions& options) {
  // The display origin: the world's centre rounded to 1 m (the start without obstacles).
  Eigen::Vector3d origin = mission.start.p_I;
  if (!world.objects.empty()) origin = world.Bounds().center();
  origin = origin.array().round();

  json doc;
  doc["format"] = "hoverguard-replay";
  doc["version"] = 1;
  doc["run"] = json::parse(MissionSummaryJson(result, -1));
  doc["origin_m"] = Array3(origin);
  doc["vehicle"] = {{"radius_m", mission.validation.shape.BoundingRadius()}};
  doc["goal"] = mission.goal.enabled ? json{{"p", Array3(mission.goal.p_I - origin)},
                                            {"radius_m", mission.goal.radius}}
                                     : json(nullptr);
  doc["event"] = Event(result, world, origin);
  doc["outcome"] = Outcome(result, mission, recording);

  json obstacles = json::array();
  for (const DisplayMesh& m : MakeDisplayMeshes(world, origin, options.max_display_triangles)) {
    obstacles.push_back({{"id", m.id},
                         {"name", m.name},
                         {"kind", m.kind},
                         {"source_triangles", m.source_triangles},
                         {"vertices", Base64Array(m.vertices)},
                         {"indices", Base64Array(m.indices)}});
  }
  doc["obstacles"] = std::move(obstacles);

  const std::size_t n = recording.frames.size();
  std::vector<double> t;
  std::vector<float> p, v, q, stick, ref, clearance, thrust, tilt, sigma_sum, sigma;
  std::vector<std::uint8_t> intervening;
  std::vector<std::uint32_t> sigma_start{0};
  std::vector<std::int32_t> sigma_id, nearest_id;
  std::vector<float> ground_clearance, obstacle_clearance;
  for (const ReplayFrame& f : recording.frames) {
    nearest_id.push_back(f.nearest_id);
    ground_clearance.push_back(static_cast<float>(f.ground_clearance));
    obstacle_clearance.push_back(static_cast<float>(f.obstacle_clearance));
    t.push_back(f.t);
    Push3(&p, f.p_I - origin);
    Push3(&v, f.v_I);
    Push3(&stick, f.stick_I);
    Push3(&ref, f.xdot_r_I);
    for (int k = 0; k < 4; ++k) q.push_back(static_cast<float>(f.q_IB[k]));
    clearance.push_back(static_cast<float>(f.clearance));
    thrust.push_back(static_cast<float>(f.thrust));
    tilt.push_back(static_cast<float>(f.tilt_deg));
    sigma_sum.push_back(static_cast<float>(f.sigma_sum));
    intervening.push_back(f.intervening ? 1 : 0);
    for (const auto& [id, s] : f.sigma) {
      sigma_id.push_back(id);
      sigma.push_back(static_cast<float>(s));
    }
    sigma_start.push_back(static_cast<std::uint32_t>(sigma_id.size()));
  }
  doc["frames"] = {{"count", n},
                   {"t", Base64Array(t)},
                   {"p", Base64Array(p)},
                   {"v", Base64Array(v)},
                   {"q", Base64Array(q)},
                   {"stick", Base64Array(stick)},
                   {"ref", Base64Array(ref)},
                   {"clearance", Base64Array(clearance)},
                   {"thrust", Base64Array(thrust)},
                   {"tilt_deg", Base64Array(tilt)},
                   {"sigma_sum", Base64Array(sigma_sum)},
                   {"intervening", Base64Array(intervening)},
                   {"sigma_start", Base64Array(sigma_start)},
                   {"sigma_id", Base64Array(sigma_id)},
                   {"sigma", Base64Array(sigma)},
                   {"nearest_id", Base64Array(nearest_id)},
                   {"ground_clearance", Base64Array(ground_clearance)},
                   {"obstacle_clearance", Base64Array(obstacle_clearance)}};

  std::vector<double> scan_t;
  std::vector<float> scan_origin, plane_n, plane_contact;
  std::vector<std::uint32_t> point_start{0}, plane_start{0}, returns_total;
  std::vector<std::int16_t> points_cm;
  std::vector<std::int32_t> plane_id;
  constexpr double kMaxCm = 32767.0;
  for (const ReplayScan& s : recording.scans) {
    scan_t.push_back(s.t);
    Push3(&scan_origin, s.origin_I - origin);
    for (const Eigen::Vector3f& point : s.points_L) {
      // Returns beyond 327 m of the sensor (none with the bundled lidars) are not drawn.
      if (!(point.cast<double>().cwiseAbs().maxCoeff() * 100.0 <= kMaxCm)) continue;
      for (int a = 0; a < 3; ++a) {
        points_cm.push_back(static_cast<std::int16_t>(std::lround(point[a] * 100.0)));
      }
    }
    point_start.push_back(static_cast<std::uint32_t>(points_cm.size() / 3));
    returns_total.push_back(static_cast<std::uint32_t>(s.returns_total));
    for (const ReplayPlane& plane : s.planes) {
      plane_id.push_back(plane.id);
      Push3(&plane_n, plane.n_I);
      Push3(&plane_contact, plane.contact_I - origin);
    }
    plane_start.push_back(static_cast<std::uint32_t>(plane_id.size()));
  }
  doc["scans"] = {{"count", recording.scans.size()},
                  {"t", Base64Array(scan_t)},
                  {"origin", Base64Array(scan_origin)},
                  {"point_start", Base64Array(point_start)},
                  {"points_cm", Base64Array(points_cm)},
                  {"returns_total", Base64Array(returns_total)},
                  {"plane_start", Base64Array(plane_start)},
                  {"plane_id", Base64Array(plane_id)},
                  {"plane_n", Base64Array(plane_n)},
                  {"plane_contact", Base64Array(plane_contact)}};
  return doc.dump();
}

namespace {

const json& Field(const json& parent, const std::string& key, const std::string& path,
                  json::value_t type) {
  if (!parent.is_object() || !parent.contains(key)) {
    throw std::invalid_argument(path + key + ": missing");
  }
  const json& value = parent[key];
  const bool ok = type == json::value_t::number_unsigned
                      ? value.is_number_integer() && value.get<long long>() >= 0
                      : value.type() == type;
  if (!ok) throw std::invalid_argument(path + key + ": wrong type (" + value.type_name() + ")");
  return value;
}

// A typed array's bytes, checked to hold `count` elements of `size` bytes.
std::vector<std::uint8_t> Bytes(const json& parent, const std::string& key,
                                const std::string& path, std::size_t size, std::size_t count) {
  const std::string& text =
      Field(parent, key, path, json::value_t::string).get_ref<const std::string&>();
  std::vector<std::uint8_t> bytes = Base64Decode(text, path + key);
  if (bytes.size() != size * count) {
    throw std::invalid_argument(path + key + ": " + std::to_string(bytes.size()) +
                                " bytes, expected " + std::to_string(size * count));
  }
  return bytes;
}

std::vector<std::uint32_t> Offsets(const json& parent, const std::string& key,
                                   const std::string& path, std::size_t count) {
  const std::vector<std::uint8_t> bytes = Bytes(parent, key, path, 4, count + 1);
  std::vector<std::uint32_t> offsets(count + 1);
  std::memcpy(offsets.data(), bytes.data(), bytes.size());
  for (std::size_t i = 1; i < offsets.size(); ++i) {
    if (offsets[i] < offsets[i - 1]) {
      throw std::invalid_argument(path + key + ": decreasing at " + std::to_string(i));
    }
  }
  if (offsets[0] != 0) throw std::invalid_argument(path + key + ": does not start at 0");
  return offsets;
}

}  // namespace

ReplayCounts CheckReplayDocument(const std::string& json_text, const std::string& source) {
  json doc;
  try {
    doc = json::parse(json_text);
  } catch (const json::parse_error& e) {
    throw std::invalid_argument(source + ": not a replay document (JSON: " + e.what() + ")");
  }
  const std::string at = source + ": ";
  try {
    if (!doc.is_object() || doc.value("format", "") != "hoverguard-replay") {
      throw std::invalid_argument("format: not \"hoverguard-replay\"");
    }
    if (Field(doc, "version", "", json::value_t::number_unsigned).get<int>() != 1) {
      throw std::invalid_argument("version = " + doc["version"].dump() + ": only 1 is known");
    }
    Field(doc, "run", "", json::value_t::object);
    if (Field(doc, "origin_m", "", json::value_t::array).size() != 3) {
      throw std::invalid_argument("origin_m: needs 3 numbers");
    }
    Field(doc, "event", "", json::value_t::object);
    ReplayCounts counts;
    const json& obstacles = Field(doc, "obstacles", "", json::value_t::array);
    for (std::size_t i = 0; i < obstacles.size(); ++i) {
      const std::string path = "obstacles[" + std::to_string(i) + "].";
      const std::string& v = Field(obstacles[i], "vertices", path, json::value_t::string).get_ref<const std::string&>();
      const std::string& x = Field(obstacles[i], "indices", path, json::value_t::string).get_ref<const std::string&>();
      const std::size_t vertex_bytes = Base64Decode(v, path + "vertices").size();
      const std::vector<std::uint8_t> index_bytes = Base64Decode(x, path + "indices");
      if (vertex_bytes % 12 != 0 || index_bytes.size() % 12 != 0) {
        throw std::invalid_argument(path + "vertices/indices: not whole xyz / triangles");
      }
      std::vector<std::uint32_t> indices(index_bytes.size() / 4);
      std::memcpy(indices.data(), index_bytes.data(), index_bytes.size());
      for (std::uint32_t k : indices) {
        if (k >= vertex_bytes / 12) {
          throw std::invalid_argument(path + "indices: " + std::to_string(k) + " beyond " +
                                      std::to_string(vertex_bytes / 12) + " vertices");
        }
      }
      ++counts.obstacles;
      counts.triangles += static_cast<long>(indices.size() / 3);
    }
    const json& frames = Field(doc, "frames", "", json::value_t::object);
    const std::size_t n = Field(frames, "count", "frames.", json::value_t::number_unsigned).get<std::size_t>();
    Bytes(frames, "t", "frames.", 8, n);
    for (const char* key : {"p", "v", "stick", "ref"}) Bytes(frames, key, "frames.", 12, n);
    Bytes(frames, "q", "frames.", 16, n);
    for (const char* key : {"clearance", "thrust", "tilt_deg", "sigma_sum"}) {
      Bytes(frames, key, "frames.", 4, n);
    }
    Bytes(frames, "intervening", "frames.", 1, n);
    for (const char* key : {"nearest_id", "ground_clearance", "obstacle_clearance"}) {
      Bytes(frames, key, "frames.", 4, n);
    }
    const std::size_t sigmas = Offsets(frames, "sigma_start", "frames.", n).back();
    Bytes(frames, "sigma_id", "frames.", 4, sigmas);
    Bytes(frames, "sigma", "frames.", 4, sigmas);
    counts.frames = static_cast<long>(n);

    const json& scans = Field(doc, "scans", "", json::value_t::object);
    const std::size_t m = Field(scans, "count", "scans.", json::value_t::number_unsigned).get<std::size_t>();
    Bytes(scans, "t", "scans.", 8, m);
    Bytes(scans, "origin", "scans.", 12, m);
    Bytes(scans, "returns_total", "scans.", 4, m);
    const std::size_t points = Offsets(scans, "point_start", "scans.", m).back();
    Bytes(scans, "points_cm", "scans.", 6, points);
    const std::size_t planes = Offsets(scans, "plane_start", "scans.", m).back();
    Bytes(scans, "plane_id", "scans.", 4, planes);
    Bytes(scans, "plane_n", "scans.", 12, planes);
    Bytes(scans, "plane_contact", "scans.", 12, planes);
    counts.scans = static_cast<long>(m);
    counts.planes = static_cast<long>(planes);
    counts.points = static_cast<long>(points);
    return counts;
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(at + e.what());
  }
}

}  // namespace hoverguard
