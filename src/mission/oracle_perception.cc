#include "src/mission/oracle_perception.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "control/parameter_checks.h"
#include "control/plane_merge.h"
#include "src/validation/point_triangle.h"

namespace hoverguard {

namespace {

constexpr double kDominanceTolerance = 1e-6;  // [m] a point closer by less is not closer
constexpr double kMinPlaneDistance = 1e-9;    // [m] nearer: no direction, no plane
constexpr int kLeafSize = 4;
constexpr double kLargeTriangle = 16.0;  // [m] at least this large: not in the hierarchy
constexpr int kNeighbourSteps = 8;
constexpr double kGatherSlack = 1.0;  // [m] the triangles near p are reused within this of p  // step 2 first tries this many triangles next to q's own

double AngleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::acos(std::clamp(a.dot(b), -1.0, 1.0)) * 180.0 / M_PI;
}

// Whether the segment from o along dir (t in [0, t_max]) crosses triangle (a, b, c)
// (Moller-Trumbore; a segment in the triangle's plane does not cross it).
bool SegmentCrosses(const Eigen::Vector3d& o, const Eigen::Vector3d& dir, double t_max,
                    const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d e1 = b - a, e2 = c - a;
  const Eigen::Vector3d h = dir.cross(e2);
  const double det = e1.dot(h);
  if (std::abs(det) < 1e-300) return false;
  const double inv = 1.0 / det;
  const Eigen::Vector3d s = o - a;
  const double u = inv * s.dot(h);
  if (u < 0.0 || u > 1.0) return false;
  const Eigen::Vector3d qv = s.cross(e1);
  const double v = inv * dir.dot(qv);
  if (v < 0.0 || u + v > 1.0) return false;
  const double t = inv * e2.dot(qv);
  return t > 0.0 && t < t_max;
}

}  // namespace

bool OraclePerception::Dominates(const Triangle& tri, const Eigen::Vector3d& tp, double ft,
                                 const Eigen::Vector3d& p, const Eigen::Vector3d& q, double fq) const {
  if (ft >= fq - kDominanceTolerance) return false;  // no point of it is closer than q
  const double r = params_.neighbourhood;
  if (tri.box.squaredExteriorDistance(q) > r * r) return false;
  if ((tp - q).squaredNorm() <= r * r) return true;
  // The distance to p is convex on the triangle and least at tp: along s -> tp (s its point
  // nearest q) it decreases, so its least value within the ball is where s -> tp leaves it.
  const Eigen::Vector3d s = ClosestPointOnTriangle(q, tri.a, tri.b, tri.c).point;
  const Eigen::Vector3d w = s - q, e = tp - s;
  if (w.squaredNorm() > r * r) return false;
  const double ee = e.squaredNorm();
  const double we = w.dot(e);
  const double lambda = (-we + std::sqrt(std::max(0.0, we * we - ee * (w.squaredNorm() - r * r)))) / ee;
  const Eigen::Vector3d u = s + std::clamp(lambda, 0.0, 1.0) * e;
  return (p - u).norm() < fq - kDominanceTolerance;
}

void OracleParams::Validate(const std::string& path) const {
  RequireInRange(path + ".patch_angle_deg", patch_angle_deg, 0.0, 89.0);
  RequireNonNegative(path + ".patch_offset", patch_offset);
  RequirePositive(path + ".cell_size", cell_size);
  RequirePositive(path + ".neighbourhood", neighbourhood);
  RequireInRange(path + ".merge_angle_deg", merge_angle_deg, 0.0, 90.0);
  RequireNonNegative(path + ".merge_offset", merge_offset);
  RequireInRange(path + ".track_angle_deg", track_angle_deg, 0.0, 90.0);
  RequireNonNegative(path + ".track_offset", track_offset);
}

OraclePerception::OraclePerception(const WorldModel& world, double range, const OracleParams& params)
    : range_(range), params_(params) {
  RequirePositive("oracle.range", range);
  params_.Validate("perception.oracle");
  triangle_of_.resize(world.objects.size());
  triangles_.reserve(world.TriangleCount());
  for (std::size_t o = 0; o < world.objects.size(); ++o) {
    const TriangleMesh& mesh = world.objects[o].mesh;
    const std::string object_path = "world.objects[" + std::to_string(o) + "].mesh";
    for (std::size_t v = 0; v < mesh.vertices_I.size(); ++v) {
      if (!mesh.vertices_I[v].allFinite()) {
        throw std::invalid_argument(object_path + ".vertices[" + std::to_string(v) + "] is not finite");
      }
    }
    triangle_of_[o].assign(mesh.triangles.size(), -1);
    for (std::size_t k = 0; k < mesh.triangles.size(); ++k) {
      const Eigen::Vector3i& tri = mesh.triangles[k];
      const int n = static_cast<int>(mesh.vertices_I.size());
      if (tri.minCoeff() < 0 || tri.maxCoeff() >= n) {
        throw std::invalid_argument(object_path + ".triangles[" + std::to_string(k) + "] = (" +
                                    std::to_string(tri[0]) + ", " + std::to_string(tri[1]) + ", " +
                                    std::to_string(tri[2]) + "): an index is out of range [0, " +
                                    std::to_string(n) + ")");
      }
      Triangle t;
      t.a = mesh.vertices_I[tri[0]];
      t.b = mesh.vertices_I[tri[1]];
      t.c = mesh.vertices_I[tri[2]];
      if (0.5 * (t.b - t.a).cross(t.c - t.a).norm() < 1e-12) continue;  // degenerate
      t.box.extend(t.a);
      t.box.extend(t.b);
      t.box.extend(t.c);
      t.object = static_cast<int>(o);
      triangle_of_[o][k] = static_cast<int>(triangles_.size());
      triangles_.push_back(t);
    }
  }
  BuildPatches();
  // Triangles much larger than the range (a ground plane's two) would widen every box above
  // them: they are tested one by one instead.
  const double large = std::max(kLargeTriangle, 2.0 * (range_ + params_.neighbourhood));
  for (int i = 0; i < static_cast<int>(triangles_.size()); ++i) {
    (triangles_[i].box.sizes().maxCoeff() > large ? large_ : order_).push_back(i);
  }
  if (!order_.empty()) {
    // Morton codes of the box centres, 21 bits per axis within the hierarchy's bounds.
    Eigen::AlignedBox3d bounds;
    for (int i : order_) bounds.extend(triangles_[i].box.center());
    const Eigen::Vector3d scale =
        (2097151.0 / bounds.sizes().array().max(1e-9)).matrix();
    const auto spread = [](std::uint64_t x) {  // bits b -> 3b
      x &= 0x1fffff;
      x = (x | x << 32) & 0x1f00000000ffffULL;
      x = (x | x << 16) & 0x1f0000ff0000ffULL;
      x = (x | x << 8) & 0x100f00f00f00f00fULL;
      x = (x | x << 4) & 0x10c30c30c30c30c3ULL;
      x = (x | x << 2) & 0x1249249249249249ULL;
      return x;
    };
    std::vector<std::pair<std::uint64_t, int>> keyed;
    keyed.reserve(order_.size());
    for (int i : order_) {
      const Eigen::Vector3d u = (triangles_[i].box.center() - bounds.min()).cwiseProduct(scale);
      keyed.emplace_back(spread(static_cast<std::uint64_t>(u.x())) |
                             spread(static_cast<std::uint64_t>(u.y())) << 1 |
                             spread(static_cast<std::uint64_t>(u.z())) << 2,
                         i);
    }
    std::sort(keyed.begin(), keyed.end());
    for (std::size_t k = 0; k < keyed.size(); ++k) order_[k] = keyed[k].second;
    nodes_.reserve(2 * order_.size() / 2 + 2);
    BuildNode(0, static_cast<int>(order_.size()));
  }
  best_slot_.assign(patch_object_.size(), -1);
}

void OraclePerception::BuildPatches() {
  if (triangles_.empty()) return;
  Eigen::AlignedBox3d bounds;
  for (const Triangle& t : triangles_) bounds.extend(t.box);
  const Eigen::Vector3d origin = bounds.min();  // cell keys relative to the world's corner
  // (cell, triangle) pairs in order: cells in key order, triangles in index order within each,
  // so that patch ids are deterministic.
  const double cells_per_axis = (bounds.sizes() / params_.cell_size).maxCoeff() + 1.0;
  if (!(cells_per_axis < 2097152.0)) {  // 21 bits per axis in one 64-bit key
    throw std::invalid_argument("perception.oracle.cell_size = " + FormatValue(params_.cell_size) +
                                ": too small for a world " + FormatValue(bounds.sizes().maxCoeff()) +
                                " m wide (at most 2^21 cells per axis)");
  }
  std::vector<std::pair<std::uint64_t, int>> keyed;
  keyed.reserve(triangles_.size());
  for (int i = 0; i < static_cast<int>(triangles_.size()); ++i) {
    const Triangle& t = triangles_[i];
    const Eigen::Vector3d centroid = (t.a - origin + t.b - origin + t.c - origin) / 3.0;
    std::uint64_t key = 0;
    for (int j = 0; j < 3; ++j) {
      const double cell = std::clamp(std::floor(centroid[j] / params_.cell_size), 0.0, 2097151.0);
      key = key << 21 | static_cast<std::uint64_t>(cell);
    }
    keyed.emplace_back(key, i);
  }
  std::sort(keyed.begin(), keyed.end());
  std::vector<std::vector<int>> cells;
  for (std::size_t k = 0; k < keyed.size(); ++k) {
    if (k == 0 || keyed[k].first != keyed[k - 1].first) cells.emplace_back();
    cells.back().push_back(keyed[k].second);
  }
  const double cos_min = std::cos(params_.patch_angle_deg * M_PI / 180.0);
  struct Seed {
    Eigen::Vector3d n, point;
    int patch;
  };
  for (const std::vector<int>& cell : cells) {
    std::vector<Seed> seeds;
    for (int i : cell) {
      Triangle& t = triangles_[i];
      const Eigen::Vector3d n = (t.b - t.a).cross(t.c - t.a).normalized();
      for (const Seed& s : seeds) {
        if (std::abs(n.dot(s.n)) < cos_min) continue;
        if (std::abs((t.a - s.point).dot(s.n)) > params_.patch_offset ||
            std::abs((t.b - s.point).dot(s.n)) > params_.patch_offset ||
            std::abs((t.c - s.point).dot(s.n)) > params_.patch_offset) {
          continue;
        }
        t.patch = s.patch;
        break;
      }
      if (t.patch < 0) {
        t.patch = static_cast<int>(patch_object_.size());
        patch_object_.push_back(t.object);
        seeds.push_back({n, t.a, t.patch});
      }
    }
  }
}

int OraclePerception::BuildNode(int begin, int end) {
  // order_ is sorted along a Morton curve, so halving a range splits it in space.
  const int index = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  if (end - begin <= kLeafSize) {
    Eigen::AlignedBox3d box;
    for (int k = begin; k < end; ++k) box.extend(triangles_[order_[k]].box);
    nodes_[index].box = box;
    nodes_[index].begin = begin;
    nodes_[index].end = end;
    return index;
  }
  const int mid = (begin + end) / 2;
  const int left = BuildNode(begin, mid);
  const int right = BuildNode(mid, end);
  nodes_[index].left = left;
  nodes_[index].right = right;
  nodes_[index].box = nodes_[left].box.merged(nodes_[right].box);
  return index;
}

void OraclePerception::Gather(const Eigen::Vector3d& p, double radius, std::vector<int>* out) const {
  out->clear();
  const double r2 = radius * radius;
  for (int i : large_) {
    if (triangles_[i].box.squaredExteriorDistance(p) <= r2) out->push_back(i);
  }
  if (nodes_.empty()) return;
  int stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    if (node.box.squaredExteriorDistance(p) > r2) continue;
    if (node.left < 0) {
      for (int k = node.begin; k < node.end; ++k) {
        if (triangles_[order_[k]].box.squaredExteriorDistance(p) <= r2) out->push_back(order_[k]);
      }
    } else if (top + 2 <= 128) {
      stack[top++] = node.left;
      stack[top++] = node.right;
    }
  }
}

int OraclePerception::PatchOf(int object, int triangle) const {
  const int i = triangle_of_.at(static_cast<std::size_t>(object)).at(static_cast<std::size_t>(triangle));
  return i < 0 ? -1 : triangles_[i].patch;
}

PerceptionUpdate OraclePerception::Update(double t, const Eigen::Vector3d& p_I) {
  PerceptionUpdate update;
  update.time = t;
  const double r = params_.neighbourhood;
  // The triangles within range + neighbourhood of p, gathered within kGatherSlack more and
  // reused while p stays within kGatherSlack of where they were gathered.
  if (!gathered_ || (p_I - gathered_at_).norm() > kGatherSlack) {
    Gather(p_I, range_ + r + kGatherSlack, &near_);
    std::sort(near_.begin(), near_.end());  // index order: a mesh's neighbours next to each other
    run_begin_.resize(near_.size());
    run_end_.resize(near_.size());
    for (std::size_t j = 0, start = 0; j < near_.size(); ++j) {  // each object's run in near_
      if (j > 0 && triangles_[near_[j]].object != triangles_[near_[j - 1]].object) start = j;
      run_begin_[j] = static_cast<int>(start);
    }
    for (std::size_t j = near_.size(), end = near_.size(); j-- > 0;) {
      run_end_[j] = static_cast<int>(end);
      if (j > 0 && triangles_[near_[j]].object != triangles_[near_[j - 1]].object) end = j;
    }
    gathered_ = true;
    gathered_at_ = p_I;
  }
  closest_.resize(near_.size());
  distance_.resize(near_.size());
  distance_.resize(near_.size());
  touched_.clear();
  // 1. Each patch's nearest point (on ties the first triangle found: the hierarchy is fixed, so
  // the order is too).
  for (std::size_t j = 0; j < near_.size(); ++j) {
    const Triangle& tri = triangles_[near_[j]];
    closest_[j] = ClosestPointOnTriangle(p_I, tri.a, tri.b, tri.c);
    distance_[j] = std::sqrt(closest_[j].squared_distance);
    int& slot = best_slot_[tri.patch];
    if (slot < 0) {
      slot = static_cast<int>(j);
      touched_.push_back(tri.patch);
    } else if (closest_[j].squared_distance < closest_[slot].squared_distance) {
      slot = static_cast<int>(j);
    }
  }
  struct Candidate {
    double f;
    int patch, slot;
  };
  std::vector<Candidate> candidates;
  for (int patch : touched_) {
    const int slot = best_slot_[patch];
    best_slot_[patch] = -1;
    const double f = distance_[slot];
    if (f <= range_ && f > kMinPlaneDistance) candidates.push_back({f, patch, slot});
  }
  // (Their order does not matter: GroupSurfaces below orders the planes by distance and patch.)

  std::vector<Plane> planes;
  std::vector<int> patches, objects;
  std::vector<Eigen::Vector3d> contacts;
  bool have_last = false, last_kept = false;  // the last full test of step 2 and its point
  Eigen::Vector3d last_q = Eigen::Vector3d::Zero();
  for (const Candidate& cand : candidates) {
    const Eigen::Vector3d& q = closest_[cand.slot].point;
    const double fq = cand.f;
    bool keep = true;
    // 2. A local minimum of the distance over the world's surface. First the triangles next to
    // q's own in its object's index order (cyclically), where a mesh keeps the neighbours that
    // usually dominate (a trunk's next facet), then all the triangles near p.
    if (closest_[cand.slot].feature != TriangleFeature::kFace) {
      const int begin = run_begin_[cand.slot];
      const int length = run_end_[cand.slot] - begin;
      for (int step = 1; step <= std::min(kNeighbourSteps, length - 1) && keep; ++step) {
        const int offset = step % 2 ? (step + 1) / 2 : -(step / 2);
        const int j = begin + ((cand.slot - begin + offset) % length + length) % length;
        keep = !Dominates(triangles_[near_[j]], closest_[j].point, distance_[j], p_I, q, fq);
      }
      if (keep && have_last && q == last_q) {
        keep = last_kept;  // an edge's two faces: the same point, the same answer
      } else if (keep) {
        const double closer = fq - kDominanceTolerance;
        for (std::size_t j = 0; j < near_.size() && keep; ++j) {
          if (distance_[j] >= closer) continue;  // Dominates' first test, inline
          keep = !Dominates(triangles_[near_[j]], closest_[j].point, distance_[j], p_I, q, fq);
        }
        have_last = true;
        last_q = q;
        last_kept = keep;
      }
    }
    // 3. Visible from p: the segment p -> q crosses no triangle nearer than q.
    if (keep && params_.visible_only) {
      const Eigen::Vector3d dir = q - p_I;
      const double t_max = 1.0 - kDominanceTolerance / fq;
      Eigen::AlignedBox3d segment(p_I);
      segment.extend(q);
      for (std::size_t j = 0; j < near_.size() && keep; ++j) {
        if (distance_[j] >= fq - kDominanceTolerance) continue;
        const Triangle& tri = triangles_[near_[j]];
        if (!tri.box.intersects(segment)) continue;
        if (SegmentCrosses(p_I, dir, t_max, tri.a, tri.b, tri.c)) keep = false;
      }
    }
    if (!keep) continue;
    // 4. The tangent plane at q.
    Plane plane;
    plane.id = cand.patch;  // for GroupSurfaces' ties only; step 5 gives the id
    plane.n_I = (p_I - q) / fq;
    plane.c = q.dot(plane.n_I);
    planes.push_back(plane);
    patches.push_back(cand.patch);
    objects.push_back(triangles_[near_[cand.slot]].object);
    contacts.push_back(q);
  }
  const PlaneMergeParams merge{true, params_.merge_angle_deg, params_.merge_offset};
  const std::vector<std::vector<int>> groups = GroupSurfaces(merge, planes, p_I);

  // 5. Ids continued from the previous update.
  std::vector<bool> claimed(previous_.size(), false);
  std::vector<Previous> next;
  last_patches_.clear();
  const double track_cos = std::cos(params_.track_angle_deg * M_PI / 180.0);
  for (const std::vector<int>& group : groups) {
    const int k = group.front();
    Plane plane = planes[k];
    int match = -1;
    for (std::size_t i = 0; i < previous_.size() && match < 0; ++i) {  // same patch
      if (claimed[i]) continue;
      for (int member : group) {
        if (previous_[i].patch == patches[member]) match = static_cast<int>(i);
      }
    }
    for (int pass = 0; pass < 2 && match < 0; ++pass) {  // same object, then any, within track_*
      double best_angle = 1e300;
      for (std::size_t i = 0; i < previous_.size(); ++i) {
        if (claimed[i] || (pass == 0 && previous_[i].object != objects[k])) continue;
        const Plane& old = previous_[i].plane;
        if (old.n_I.dot(plane.n_I) < track_cos) continue;
        if (std::abs(old.Distance(p_I) - plane.Distance(p_I)) > params_.track_offset) continue;
        const double angle = AngleBetween(old.n_I, plane.n_I);
        if (angle < best_angle) {
          best_angle = angle;
          match = static_cast<int>(i);
        }
      }
    }
    if (match >= 0) {
      claimed[match] = true;
      plane.id = previous_[match].plane.id;
    } else {
      plane.id = next_id_++;
    }
    update.planes.push_back(plane);
    update.contacts_I.push_back(contacts[k]);
    last_patches_.push_back(patches[k]);
    next.push_back({plane, patches[k], objects[k]});
  }
  previous_ = std::move(next);
  return update;
}

}  // namespace hoverguard
