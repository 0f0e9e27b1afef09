#include "src/validation/ground_truth.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <mutex>
#include <numeric>
#include <set>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <utility>

#include <fcl/fcl.h>
#include <spdlog/spdlog.h>

#include "control/parameter_checks.h"
#include "src/validation/point_triangle.h"

namespace hoverguard {

namespace {

using Bvh = fcl::BVHModel<fcl::OBBRSSd>;
constexpr double kInf = std::numeric_limits<double>::infinity();
// Closer than this to the surface, p - c is rounding noise: report the surface's normal.
constexpr double kOnSurface = 1e-9;  // [m]
// Broadphase boxes are grown by this, so that rounding in FCL's AABB arithmetic never drops
// a component whose surface is exactly at the query's reach. Costs nothing measurable.
constexpr double kBroadphasePad = 1e-6;  // [m]
// A closed, consistently wound component encloses a solid only if |volume| exceeds this times
// its bounding box's diagonal cubed (a double-sided sheet is closed and consistent, volume 0).
constexpr double kMinRelativeVolume = 1e-9;
// [m] how deep below a sheet (kGroundPlane, kHeightfield) its solid reaches: its broadphase
// box's depth. Anything at all below the terrain is inside.
constexpr double kSheetDepth = 1e6;

std::string FormatVector(const Eigen::Vector3d& v) {
  return "(" + FormatValue(v.x()) + ", " + FormatValue(v.y()) + ", " + FormatValue(v.z()) + ")";
}

void RequireFinitePoint(const std::string& path, const Eigen::Vector3d& v) {
  if (!v.allFinite()) throw std::invalid_argument(path + " = " + FormatVector(v) + ": must be finite");
}

// Welds vertices closer than tol: per listed vertex, the index (into `used`) of its
// representative, the first vertex within tol of it (no chains: a vertex only joins a
// representative, so welded vertices are within tol of it).
std::vector<int> WeldVertices(const std::vector<Eigen::Vector3d>& vertices, const std::vector<int>& used,
                              double tol) {
  struct KeyHash {
    std::size_t operator()(const std::array<std::int64_t, 3>& k) const {
      const auto u = [](std::int64_t x) { return static_cast<std::uint64_t>(x); };  // wraps, no UB
      return static_cast<std::size_t>(u(k[0]) * 73856093u ^ u(k[1]) * 19349663u ^ u(k[2]) * 83492791u);
    }
  };
  std::unordered_map<std::array<std::int64_t, 3>, std::vector<int>, KeyHash> cells;
  cells.reserve(used.size());
  std::vector<int> representative(used.size());
  for (std::size_t i = 0; i < used.size(); ++i) {
    const Eigen::Vector3d& v = vertices[used[i]];
    std::array<std::int64_t, 3> key;
    for (int k = 0; k < 3; ++k) key[k] = static_cast<std::int64_t>(std::floor(v[k] / tol));
    int found = -1;
    for (int dx = -1; dx <= 1 && found < 0; ++dx) {
      for (int dy = -1; dy <= 1 && found < 0; ++dy) {
        for (int dz = -1; dz <= 1 && found < 0; ++dz) {
          const auto it = cells.find({key[0] + dx, key[1] + dy, key[2] + dz});
          if (it == cells.end()) continue;
          for (int j : it->second) {
            if ((vertices[used[j]] - v).norm() <= tol) {
              found = j;
              break;
            }
          }
        }
      }
    }
    representative[i] = found >= 0 ? found : static_cast<int>(i);
    if (found < 0) cells[key].push_back(static_cast<int>(i));
  }
  return representative;
}

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(int n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int Find(int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  }
  void Unite(int a, int b) {
    a = Find(a), b = Find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

Eigen::Vector3d NormalizedOr(const Eigen::Vector3d& v, const Eigen::Vector3d& fallback) {
  const double n = v.norm();
  return n > 1e-300 ? Eigen::Vector3d(v / n) : fallback;
}

// One edge-connected piece of an object, with its own BVH.
struct Component {
  int object = -1;  // index into Impl::objects
  std::shared_ptr<Bvh> bvh;
  std::vector<int> source_triangle;  // BVH triangle -> index in WorldObject::mesh.triangles
  Eigen::AlignedBox3d bounds;        // of its triangles
  bool trusted = false;              // closed, consistently wound, non-zero volume
  // Trusted only, per BVH triangle: its welded vertices (indices into welded_position), and the
  // outward unit pseudonormals (flipped for a component wound inside out) of the face, of edge
  // k (vertex k to k + 1) and, per welded vertex, the angle-weighted one.
  std::vector<std::array<int, 3>> welded;
  std::vector<Eigen::Vector3d> welded_position;
  std::vector<Eigen::Vector3d> face_normal;
  std::vector<std::array<Eigen::Vector3d, 3>> edge_normal;
  std::vector<Eigen::Vector3d> vertex_normal;
  std::unique_ptr<fcl::CollisionObjectd> proxy;  // broadphase box

  // The outward pseudonormal at c, a closest point on BVH triangle t: c's feature is found on
  // the welded triangle (within 2 kWeldTolerance of a vertex or an edge), not on the original
  // one, whose vertices may sit 1e-7 m off their neighbours'.
  Eigen::Vector3d Pseudonormal(int t, const Eigen::Vector3d& c) const {
    constexpr double snap = 2 * GroundTruth::kWeldTolerance;
    const std::array<int, 3>& w = welded[t];
    for (int k = 0; k < 3; ++k) {
      if ((c - welded_position[w[k]]).norm() <= snap) {
        const Eigen::Vector3d& n = vertex_normal[w[k]];
        return n.isZero() ? face_normal[t] : n;
      }
    }
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d& a = welded_position[w[k]];
      const Eigen::Vector3d ab = welded_position[w[(k + 1) % 3]] - a;
      const double s = std::clamp((c - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
      if ((c - a - s * ab).norm() <= snap) return edge_normal[t][k];
    }
    return face_normal[t];
  }
  Eigen::Vector3d FaceNormal(int t) const {  // of the original triangle, as wound
    const fcl::Triangle& tri = bvh->tri_indices[t];
    const Eigen::Vector3d& a = bvh->vertices[tri[0]];
    return NormalizedOr((bvh->vertices[tri[1]] - a).cross(bvh->vertices[tri[2]] - a), Eigen::Vector3d::UnitZ());
  }
};

// A sheet z(x, y) (kGroundPlane, kHeightfield): its triangles binned by their projection on
// the xy plane (about one triangle per cell, at most 2048 cells a side; compressed rows), for
// the "below the sheet" test.
struct SheetIndex {
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();
  double cell = 1.0;
  int nx = 0, ny = 0;
  std::vector<std::array<Eigen::Vector3d, 3>> triangles;  // relative to (origin, 0)
  std::vector<int> cell_start;  // cell c holds cell_items[cell_start[c] .. cell_start[c + 1])
  std::vector<int> cell_items;

  void Build(const std::vector<std::array<Eigen::Vector3d, 3>>& world_triangles, const Eigen::AlignedBox3d& bounds) {
    origin = bounds.min().head<2>();
    const Eigen::Vector2d size = bounds.sizes().head<2>();
    const double n = static_cast<double>(std::max<std::size_t>(1, world_triangles.size()));
    cell = std::max({std::sqrt(std::max(size.x() * size.y(), 0.0) / n), size.maxCoeff() / 2048.0, 1e-3});
    nx = std::max(1, static_cast<int>(std::ceil(size.x() / cell)));
    ny = std::max(1, static_cast<int>(std::ceil(size.y() / cell)));
    std::vector<std::array<int, 4>> spans;  // per kept triangle: cells i0, j0, i1, j1
    for (const auto& t : world_triangles) {
      std::array<Eigen::Vector3d, 3> local;
      for (int k = 0; k < 3; ++k) local[k] = t[k] - Eigen::Vector3d(origin.x(), origin.y(), 0.0);
      const Eigen::Vector2d e1 = (local[1] - local[0]).head<2>(), e2 = (local[2] - local[0]).head<2>();
      const double area2 = e1.x() * e2.y() - e1.y() * e2.x();
      // A (near-)vertical triangle covers no area of the plane: the faces around it decide.
      if (!(std::abs(area2) > 1e-12 * std::max(e1.squaredNorm(), e2.squaredNorm()))) continue;
      triangles.push_back(local);
      Eigen::AlignedBox2d box;
      for (int k = 0; k < 3; ++k) box.extend(local[k].head<2>());
      const auto [i0, j0] = Cell(box.min());
      const auto [i1, j1] = Cell(box.max());
      spans.push_back({i0, j0, i1, j1});
    }
    cell_start.assign(static_cast<std::size_t>(nx) * ny + 1, 0);
    for (const auto& sp : spans) {
      for (int j = sp[1]; j <= sp[3]; ++j) {
        for (int i = sp[0]; i <= sp[2]; ++i) ++cell_start[static_cast<std::size_t>(j) * nx + i + 1];
      }
    }
    for (std::size_t c = 1; c < cell_start.size(); ++c) cell_start[c] += cell_start[c - 1];
    cell_items.resize(static_cast<std::size_t>(cell_start.back()));
    std::vector<int> fill(cell_start.begin(), cell_start.end() - 1);
    for (std::size_t id = 0; id < spans.size(); ++id) {
      const auto& sp = spans[id];
      for (int j = sp[1]; j <= sp[3]; ++j) {
        for (int i = sp[0]; i <= sp[2]; ++i) cell_items[fill[static_cast<std::size_t>(j) * nx + i]++] = static_cast<int>(id);
      }
    }
  }
  std::pair<int, int> Cell(const Eigen::Vector2d& local) const {
    return {std::clamp(static_cast<int>(std::floor(local.x() / cell)), 0, nx - 1),
            std::clamp(static_cast<int>(std::floor(local.y() / cell)), 0, ny - 1)};
  }
  // Whether p is below (NED: larger z than) every layer of the sheet over its (x, y), and the
  // sheet covers (x, y).
  bool Below(const Eigen::Vector3d& p) const {
    if (nx == 0) return false;
    const Eigen::Vector2d q = p.head<2>() - origin;
    if (q.x() < -cell || q.y() < -cell || q.x() > (nx + 1) * cell || q.y() > (ny + 1) * cell) return false;
    const auto [i, j] = Cell(q);
    const std::size_t c = static_cast<std::size_t>(j) * nx + i;
    bool covered = false;
    for (int k = cell_start[c]; k < cell_start[c + 1]; ++k) {
      const std::array<Eigen::Vector3d, 3>& t = triangles[cell_items[k]];
      const auto edge = [&](int k) {
        const Eigen::Vector2d a = t[k].head<2>(), b = t[(k + 1) % 3].head<2>();
        return (b.x() - a.x()) * (q.y() - a.y()) - (b.y() - a.y()) * (q.x() - a.x());
      };
      const double w0 = edge(1), w1 = edge(2), w2 = edge(0);  // opposite vertex 0, 1, 2
      const double sum = w0 + w1 + w2;
      const double slack = 1e-12 * std::abs(sum);
      const bool in = sum > 0 ? (w0 >= -slack && w1 >= -slack && w2 >= -slack)
                              : (w0 <= slack && w1 <= slack && w2 <= slack);
      if (!in) continue;
      const double z = (w0 * t[0].z() + w1 * t[1].z() + w2 * t[2].z()) / sum;
      if (!(p.z() > z)) return false;  // on or above this layer
      covered = true;
    }
    return covered;
  }
};

struct ObjectData {
  int id = -1;
  std::vector<int> components;  // indices into Impl::components, ascending
  bool sheet = false;           // kGroundPlane, kHeightfield: inside iff below the sheet
  SheetIndex sheet_index;
};

struct Nearest {
  int component = -1;  // index into Impl::components
  int triangle = -1;   // BVH triangle of that component
  Eigen::Vector3d point = Eigen::Vector3d::Zero();       // on the surface
  Eigen::Vector3d core_point = Eigen::Vector3d::Zero();  // on the query point or segment
  double distance = kInf;
};

// A lower bound of the distance from p to anything inside the volume: the larger of the
// distances to its RSS (a rectangle from the corner To, sides l, swept by a sphere of radius
// r) and to its OBB (centre To, half extents).
double LowerBound(const fcl::OBBRSSd& bv, const Eigen::Vector3d& p) {
  const Eigen::Vector3d x = bv.rss.axis.transpose() * (p - bv.rss.To);
  const Eigen::Vector3d off(x.x() - std::clamp(x.x(), 0.0, bv.rss.l[0]),
                            x.y() - std::clamp(x.y(), 0.0, bv.rss.l[1]), x.z());
  const double to_rss = off.norm() - bv.rss.r;
  const Eigen::Vector3d y = bv.obb.axis.transpose() * (p - bv.obb.To);
  const double to_obb = (y.cwiseAbs() - bv.obb.extent).cwiseMax(0.0).norm();
  return std::max(to_rss, to_obb);
}

// Depth-first walk of a component's OBBRSS tree for the triangle nearest a point (s0 = s1) or
// a segment, nearer child first, pruning every node farther than the best triangle so far. A
// segment's lower bound is its midpoint's minus half its length.
struct NearestWalk {
  const Bvh& bvh;
  Eigen::Vector3d s0, s1, mid;
  double half_length;
  bool is_point;
  double best;  // distance of the best triangle so far, or the bound
  Nearest* out;
  bool found = false;

  double Bound(int node) const { return LowerBound(bvh.getBV(node).bv, mid) - half_length; }
  void Visit(int id) {
    const fcl::BVNode<fcl::OBBRSSd>& node = bvh.getBV(id);
    if (node.isLeaf()) {
      const int t = node.primitiveId();
      const fcl::Triangle& tri = bvh.tri_indices[t];
      const Eigen::Vector3d& a = bvh.vertices[tri[0]];
      const Eigen::Vector3d& b = bvh.vertices[tri[1]];
      const Eigen::Vector3d& c = bvh.vertices[tri[2]];
      if (is_point) {
        const TriangleClosestPoint cp = ClosestPointOnTriangle(s0, a, b, c);
        const double d = std::sqrt(cp.squared_distance);
        if (d < best) Keep(d, t, cp.point, s0);
      } else {
        const SegmentTriangleClosestPoints cp = ClosestPointsSegmentTriangle(s0, s1, a, b, c);
        const double d = std::sqrt(cp.squared_distance);
        if (d < best) Keep(d, t, cp.on_triangle, cp.on_segment);
      }
      return;
    }
    int first = node.leftChild(), second = node.rightChild();
    double d_first = Bound(first), d_second = Bound(second);
    if (d_second < d_first) {
      std::swap(first, second);
      std::swap(d_first, d_second);
    }
    if (d_first < best) Visit(first);
    if (d_second < best) Visit(second);
  }
  void Keep(double d, int t, const Eigen::Vector3d& point, const Eigen::Vector3d& core) {
    best = d;
    found = true;
    out->triangle = t;
    out->point = point;
    out->core_point = core;
    out->distance = d;
  }
};

}  // namespace

const char* InsideTestName(InsideTest test) {
  switch (test) {
    case InsideTest::kNone: return "none";
    case InsideTest::kSomeComponents: return "partial";
    case InsideTest::kEveryComponent: return "closed";
    case InsideTest::kBelowSheet: return "below-sheet";
  }
  return "unknown";
}

int ObjectTopology::ClosedComponents() const {
  return static_cast<int>(std::count_if(components.begin(), components.end(),
                                        [](const ComponentTopology& c) { return c.closed; }));
}
int ObjectTopology::TrustedComponents() const {
  return static_cast<int>(std::count_if(components.begin(), components.end(),
                                        [](const ComponentTopology& c) { return c.inside_trusted; }));
}
int ObjectTopology::FlippedComponents() const {
  return static_cast<int>(std::count_if(components.begin(), components.end(),
                                        [](const ComponentTopology& c) { return c.flipped; }));
}

struct GroundTruth::Impl {
  std::vector<ObjectData> objects;
  std::vector<Component> components;
  std::vector<ObjectTopology> topology;
  fcl::DynamicAABBTreeCollisionManagerd broadphase;
  std::size_t triangle_count = 0;

  void AddObject(const WorldObject& object, std::size_t index);

  // Indices of the components whose broadphase box overlaps the box center +- half_extent,
  // ascending (so grouped by object, objects ascending). A walk of the broadphase's tree with
  // its own overlap test: the set FCL's collide() with a Box query object gives (its AABB is
  // exactly center +- half_extent), without building that object per query.
  std::vector<int> CandidatesNear(const Eigen::Vector3d& center, const Eigen::Vector3d& half_extent) const {
    std::vector<int> indices;
    indices.reserve(32);  // one allocation for a query near a few dozen objects
    const auto* root = broadphase.getTree().getRoot();
    if (root == nullptr || broadphase.size() == 0) return indices;
    CollectOverlapping(root, fcl::AABBd(center - half_extent, center + half_extent), &indices);
    std::sort(indices.begin(), indices.end());
    return indices;
  }
  static void CollectOverlapping(const fcl::DynamicAABBTreeCollisionManagerd::DynamicAABBNode* node,
                                 const fcl::AABBd& query, std::vector<int>* indices) {
    if (!node->bv.overlap(query)) return;
    if (node->isLeaf()) {
      const auto* proxy = static_cast<const fcl::CollisionObjectd*>(node->data);
      indices->push_back(static_cast<int>(reinterpret_cast<std::intptr_t>(proxy->getUserData())));
      return;
    }
    CollectOverlapping(node->children[0], query, indices);
    CollectOverlapping(node->children[1], query, indices);
  }
  // Clearance's and NearestClearance's arguments checked, and the components their query
  // searches: the broadphase's within `radius` of p, or every component for an infinite radius.
  std::vector<int> ClearanceCandidates(const Eigen::Vector3d& p_I, double radius) const {
    RequireFinitePoint("p_I", p_I);
    if (!(radius > 0.0)) {
      throw std::invalid_argument("radius = " + FormatValue(radius) + ": must be > 0");
    }
    return std::isinf(radius) ? AllComponents() : CandidatesNear(p_I, Eigen::Vector3d::Constant(radius));
  }

  std::vector<int> AllComponents() const {
    std::vector<int> all(components.size());
    std::iota(all.begin(), all.end(), 0);
    return all;
  }

  // Calls f(object, first, last) for each object's run [first, last) of candidates.
  template <typename F>
  static void ForEachObject(const std::vector<int>& candidates, const std::vector<Component>& comps, F f) {
    for (std::size_t i = 0; i < candidates.size();) {
      std::size_t j = i + 1;
      while (j < candidates.size() && comps[candidates[j]].object == comps[candidates[i]].object) ++j;
      f(comps[candidates[i]].object, i, j);
      i = j;
    }
  }

  // The nearest triangle to the point (s0 = s1) or segment among components [first, last) of
  // `list`, if closer than bound (may be +inf).
  bool NearestAmong(const std::vector<int>& list, std::size_t first, std::size_t last,
                    const Eigen::Vector3d& s0, const Eigen::Vector3d& s1, double bound, Nearest* out) const {
    const bool is_point = s0 == s1;
    const Eigen::Vector3d mid = 0.5 * (s0 + s1);
    const double half_length = 0.5 * (s1 - s0).norm();
    double best = bound;
    bool found = false;
    for (std::size_t i = first; i < last; ++i) {
      NearestWalk walk{*components[list[i]].bvh, s0, s1, mid, half_length, is_point, best, out};
      if (walk.Bound(0) < best) walk.Visit(0);
      if (walk.found) {
        found = true;
        best = walk.best;
        out->component = list[i];
      }
    }
    return found;
  }

  // Whether p is inside trusted component `index` (known: its nearest triangle to p, if any).
  bool InsideComponent(int index, const Eigen::Vector3d& p, const Nearest* known) const {
    const Component& c = components[index];
    if (!c.trusted || !c.bounds.contains(p)) return false;
    Nearest nearest;
    if (known != nullptr && known->component == index) {
      nearest = *known;
    } else {
      const std::vector<int> one{index};
      if (!NearestAmong(one, 0, 1, p, p, kInf, &nearest)) return false;
    }
    return (p - nearest.point).dot(c.Pseudonormal(nearest.triangle, nearest.point)) < 0.0;
  }

  // Whether p is inside object `object`, testing its components [first, last) of `list` (every
  // component that can contain p must be among them). known: the object's nearest triangle.
  bool InsideObject(int object, const Eigen::Vector3d& p, const std::vector<int>& list, std::size_t first,
                    std::size_t last, const Nearest* known) const {
    const ObjectData& o = objects[object];
    if (o.sheet) return o.sheet_index.Below(p);
    for (std::size_t i = first; i < last; ++i) {
      if (InsideComponent(list[i], p, known)) return true;
    }
    return false;
  }

  ObstacleClearance Describe(int object, const Eigen::Vector3d& p, const Nearest& nearest, bool inside) const {
    const Component& c = components[nearest.component];
    ObstacleClearance out;
    out.object_id = objects[object].id;
    out.triangle = c.source_triangle[nearest.triangle];
    out.closest_point_I = nearest.point;
    out.distance = nearest.distance;
    out.inside = inside;
    out.signed_distance = inside ? -out.distance : out.distance;
    const Eigen::Vector3d away = p - nearest.point;
    if (out.distance > kOnSurface) {
      out.normal_I = (inside ? -away : away) / out.distance;
    } else {
      out.normal_I = c.trusted ? c.Pseudonormal(nearest.triangle, nearest.point) : c.FaceNormal(nearest.triangle);
    }
    return out;
  }

  // Contacts of a core (point s0 = s1, or segment) of the given radius with every candidate
  // object: a triangle within the radius, else the core's centre inside the object.
  CollisionCheck CollideCore(const Eigen::Vector3d& s0, const Eigen::Vector3d& s1, double radius) const {
    const Eigen::Vector3d center = 0.5 * (s0 + s1);
    const Eigen::Vector3d half = 0.5 * (s1 - s0).cwiseAbs() + Eigen::Vector3d::Constant(radius);
    const std::vector<int> candidates = CandidatesNear(center, half);
    CollisionCheck check;
    const double bound = std::nextafter(radius, kInf);  // touching counts
    ForEachObject(candidates, components, [&](int object, std::size_t first, std::size_t last) {
      ++check.candidates_tested;
      ContactInfo contact;
      contact.object_id = objects[object].id;
      Nearest nearest;
      if (NearestAmong(candidates, first, last, s0, s1, bound, &nearest)) {
        contact.point_I = nearest.point;
        contact.core_point_I = nearest.core_point;
        contact.distance = nearest.distance;
      } else if (InsideObject(object, center, candidates, first, last, nullptr)) {
        // No surface within the radius: the shape is connected, so entirely inside.
        contact.point_I = contact.core_point_I = center;
        contact.shape_inside = true;
      } else {
        return;
      }
      check.contacts.push_back(contact);
    });
    check.collides = !check.contacts.empty();  // objects ascend, so contacts do too
    check.radius = radius;
    return check;
  }
};

void GroundTruth::Impl::AddObject(const WorldObject& object, std::size_t index) {
  const std::string path = "world.objects[" + std::to_string(index) + "].mesh";
  const TriangleMesh& mesh = object.mesh;
  const int n = static_cast<int>(mesh.vertices_I.size());
  for (int i = 0; i < n; ++i) {  // the message (a string per vertex) built only on failure
    if (!mesh.vertices_I[i].allFinite()) {
      RequireFinitePoint(path + ".vertices_I[" + std::to_string(i) + "]", mesh.vertices_I[i]);
    }
  }
  const std::vector<Eigen::Vector3d>& vertices = mesh.vertices_I;
  std::vector<int> kept;  // non-degenerate triangles (indices into mesh.triangles)
  kept.reserve(mesh.triangles.size());
  for (std::size_t j = 0; j < mesh.triangles.size(); ++j) {
    const Eigen::Vector3i& t = mesh.triangles[j];
    if (t.minCoeff() < 0 || t.maxCoeff() >= n) {
      throw std::invalid_argument(path + ".triangles[" + std::to_string(j) + "] = (" +
                                  std::to_string(t[0]) + ", " + std::to_string(t[1]) + ", " +
                                  std::to_string(t[2]) + "): vertex index out of range [0, " +
                                  std::to_string(n) + ")");
    }
    const Eigen::Vector3d& a = vertices[t[0]];
    const Eigen::Vector3d ab = vertices[t[1]] - a;
    const Eigen::Vector3d ac = vertices[t[2]] - a;
    const double longest2 = std::max({ab.squaredNorm(), ac.squaredNorm(), (vertices[t[2]] - vertices[t[1]]).squaredNorm()});
    // Degenerate: zero area, or a sliver whose area is below 1e-12 of its longest edge squared.
    if (!(ab.cross(ac).norm() > 1e-12 * longest2)) continue;
    kept.push_back(static_cast<int>(j));
  }

  ObjectData data;
  data.id = static_cast<int>(index);
  data.sheet = object.kind == ObjectKind::kGroundPlane || object.kind == ObjectKind::kHeightfield;
  ObjectTopology topo;
  topo.object_id = data.id;
  topo.kind = object.kind;
  topo.triangles = static_cast<int>(kept.size());
  topo.inside_test = data.sheet ? InsideTest::kBelowSheet : InsideTest::kNone;
  const int object_index = static_cast<int>(objects.size());
  if (kept.empty()) {
    objects.push_back(std::move(data));
    topology.push_back(std::move(topo));
    return;
  }

  // Weld the referenced vertices: welded[v] is the welded id of mesh vertex v.
  std::vector<int> used;
  {
    std::vector<char> referenced(n, 0);
    for (int j : kept) {
      for (int k = 0; k < 3; ++k) referenced[mesh.triangles[j][k]] = 1;
    }
    for (int v = 0; v < n; ++v) {
      if (referenced[v]) used.push_back(v);
    }
  }
  const std::vector<int> representative = WeldVertices(vertices, used, kWeldTolerance);
  std::vector<int> welded(n, -1), welded_of_used(used.size(), -1);
  std::vector<int> welded_source;  // welded id -> the mesh vertex that represents it
  for (std::size_t i = 0; i < used.size(); ++i) {
    if (representative[i] == static_cast<int>(i)) {
      welded_of_used[i] = static_cast<int>(welded_source.size());
      welded_source.push_back(used[i]);
    }
    welded[used[i]] = welded_of_used[representative[i]];
  }
  topo.welded_vertices = static_cast<int>(welded_source.size());

  // Edges of the welded triangles; components by shared edges.
  const int m = static_cast<int>(kept.size());
  std::vector<std::array<int, 3>> w(m);
  std::vector<char> collapsed(m, 0);
  for (int i = 0; i < m; ++i) {
    for (int k = 0; k < 3; ++k) w[i][k] = welded[mesh.triangles[kept[i]][k]];
    collapsed[i] = w[i][0] == w[i][1] || w[i][1] == w[i][2] || w[i][0] == w[i][2];
  }
  struct EdgeUse {
    int count = 0, forward = 0, triangle = -1;
  };
  std::unordered_map<std::uint64_t, EdgeUse> edges;
  edges.reserve(static_cast<std::size_t>(m) * 3 / 2 + 1);
  UnionFind sets(m);
  for (int i = 0; i < m; ++i) {
    if (collapsed[i]) continue;
    for (int k = 0; k < 3; ++k) {
      const int u = w[i][k], v = w[i][(k + 1) % 3];
      const std::uint64_t key = (static_cast<std::uint64_t>(std::min(u, v)) << 32) | static_cast<std::uint32_t>(std::max(u, v));
      EdgeUse& e = edges[key];
      ++e.count;
      e.forward += u < v;
      if (e.triangle < 0) {
        e.triangle = i;
      } else {
        sets.Unite(i, e.triangle);
      }
    }
  }
  // Component of each triangle: in order of first triangle; collapsed ones last, together;
  // a sheet's all in one.
  std::vector<int> component_of(m, -1);
  int count = 0;
  {
    std::unordered_map<int, int> root_to_component;
    for (int i = 0; i < m; ++i) {
      if (collapsed[i]) continue;
      const int root = data.sheet ? 0 : sets.Find(i);
      const auto [it, inserted] = root_to_component.try_emplace(root, count);
      if (inserted) ++count;
      component_of[i] = it->second;
    }
    const bool any_collapsed = std::find(collapsed.begin(), collapsed.end(), 1) != collapsed.end();
    const int loose = data.sheet && count > 0 ? 0 : count;
    if (any_collapsed && loose == count) ++count;
    for (int i = 0; i < m; ++i) {
      if (collapsed[i]) component_of[i] = loose;
    }
  }
  std::vector<ComponentTopology> comp_topo(count);
  std::vector<char> loose_or_bad(count, 0);
  for (int i = 0; i < m; ++i) {
    ++comp_topo[component_of[i]].triangles;
    if (collapsed[i]) loose_or_bad[component_of[i]] = 1;
  }
  std::vector<char> closed(count, 1), consistent(count, 1);
  for (const auto& [key, e] : edges) {
    const int c = component_of[e.triangle];
    if (e.count != 2) closed[c] = 0;
    if (e.count > 2 || (e.count == 2 && e.forward != 1)) consistent[c] = 0;
  }
  // Signed volumes (divergence theorem), relative to each component's box centre.
  std::vector<Eigen::AlignedBox3d> comp_bounds(count);
  for (int i = 0; i < m; ++i) {
    for (int k = 0; k < 3; ++k) comp_bounds[component_of[i]].extend(vertices[mesh.triangles[kept[i]][k]]);
  }
  std::vector<double> volume(count, 0.0);
  for (int i = 0; i < m; ++i) {
    if (collapsed[i]) continue;
    const Eigen::Vector3d o = comp_bounds[component_of[i]].center();
    const Eigen::Vector3d a = vertices[welded_source[w[i][0]]] - o;
    const Eigen::Vector3d b = vertices[welded_source[w[i][1]]] - o;
    const Eigen::Vector3d c = vertices[welded_source[w[i][2]]] - o;
    volume[component_of[i]] += a.dot(b.cross(c)) / 6.0;
  }
  for (int c = 0; c < count; ++c) {
    ComponentTopology& t = comp_topo[c];
    t.closed = closed[c] && !loose_or_bad[c];
    t.consistently_wound = consistent[c] && !loose_or_bad[c];
    const double diagonal = comp_bounds[c].diagonal().norm();
    t.inside_trusted = !data.sheet && t.closed && t.consistently_wound &&
                       std::abs(volume[c]) > kMinRelativeVolume * diagonal * diagonal * diagonal;
    t.flipped = t.inside_trusted && volume[c] < 0.0;
  }

  // Per component: its BVH over the original vertices, and a trusted one's pseudonormals.
  std::vector<std::vector<int>> members(count);
  for (int i = 0; i < m; ++i) members[component_of[i]].push_back(i);
  for (int c = 0; c < count; ++c) {
    Component comp;
    comp.object = object_index;
    comp.bounds = comp_bounds[c];
    comp.trusted = comp_topo[c].inside_trusted;
    std::unordered_map<int, int> local;  // mesh vertex -> BVH vertex
    std::vector<fcl::Vector3d> bvh_vertices;
    std::vector<fcl::Triangle> bvh_triangles;
    for (int i : members[c]) {
      int ids[3];
      for (int k = 0; k < 3; ++k) {
        const int v = mesh.triangles[kept[i]][k];
        const auto [it, inserted] = local.try_emplace(v, static_cast<int>(bvh_vertices.size()));
        if (inserted) bvh_vertices.push_back(vertices[v]);
        ids[k] = it->second;
      }
      bvh_triangles.emplace_back(ids[0], ids[1], ids[2]);
      comp.source_triangle.push_back(kept[i]);
    }
    if (comp.trusted) {
      const double sign = comp_topo[c].flipped ? -1.0 : 1.0;
      std::unordered_map<int, int> local_welded;  // welded id -> index into welded_position
      for (int i : members[c]) {
        std::array<int, 3> lw;
        for (int k = 0; k < 3; ++k) {
          const auto [it, inserted] = local_welded.try_emplace(w[i][k], static_cast<int>(comp.welded_position.size()));
          if (inserted) comp.welded_position.push_back(vertices[welded_source[w[i][k]]]);
          lw[k] = it->second;
        }
        comp.welded.push_back(lw);
      }
      const std::size_t tm = comp.welded.size();
      comp.face_normal.resize(tm);
      comp.edge_normal.resize(tm);
      comp.vertex_normal.assign(comp.welded_position.size(), Eigen::Vector3d::Zero());
      std::unordered_map<std::uint64_t, Eigen::Vector3d> edge_sum;
      const auto edge_key = [](int a, int b) {
        return (static_cast<std::uint64_t>(std::min(a, b)) << 32) | static_cast<std::uint32_t>(std::max(a, b));
      };
      for (std::size_t t = 0; t < tm; ++t) {
        const std::array<int, 3>& lw = comp.welded[t];
        const Eigen::Vector3d x[3] = {comp.welded_position[lw[0]], comp.welded_position[lw[1]], comp.welded_position[lw[2]]};
        const Eigen::Vector3d normal = sign * NormalizedOr((x[1] - x[0]).cross(x[2] - x[0]), Eigen::Vector3d::UnitZ());
        comp.face_normal[t] = normal;
        for (int k = 0; k < 3; ++k) {
          const Eigen::Vector3d e1 = (x[(k + 1) % 3] - x[k]).normalized();
          const Eigen::Vector3d e2 = (x[(k + 2) % 3] - x[k]).normalized();
          comp.vertex_normal[lw[k]] += std::acos(std::clamp(e1.dot(e2), -1.0, 1.0)) * normal;
          // try_emplace with an explicit zero: Eigen's default constructor leaves it uninitialised.
          edge_sum.try_emplace(edge_key(lw[k], lw[(k + 1) % 3]), Eigen::Vector3d::Zero()).first->second += normal;
        }
      }
      for (std::size_t t = 0; t < tm; ++t) {
        for (int k = 0; k < 3; ++k) {
          const Eigen::Vector3d& sum = edge_sum.at(edge_key(comp.welded[t][k], comp.welded[t][(k + 1) % 3]));
          comp.edge_normal[t][k] = NormalizedOr(sum, comp.face_normal[t]);
        }
      }
      for (Eigen::Vector3d& vn : comp.vertex_normal) vn = NormalizedOr(vn, Eigen::Vector3d::Zero());
    }
    comp.bvh = std::make_shared<Bvh>();
    comp.bvh->beginModel(static_cast<int>(bvh_triangles.size()), static_cast<int>(bvh_vertices.size()));
    comp.bvh->addSubModel(bvh_vertices, bvh_triangles);
    comp.bvh->endModel();

    Eigen::AlignedBox3d box = comp.bounds;
    if (data.sheet) {
      // The sheet's solid: below it (NED: +z), kSheetDepth deep.
      box.max().z() += kSheetDepth;
    }
    const Eigen::Vector3d extent = box.sizes() + Eigen::Vector3d::Constant(2 * kBroadphasePad);
    fcl::Transform3d X_I_box = fcl::Transform3d::Identity();
    X_I_box.translation() = box.center();
    comp.proxy = std::make_unique<fcl::CollisionObjectd>(
        std::make_shared<fcl::Boxd>(extent.x(), extent.y(), extent.z()), X_I_box);
    comp.proxy->setUserData(reinterpret_cast<void*>(static_cast<std::intptr_t>(components.size())));
    data.components.push_back(static_cast<int>(components.size()));
    components.push_back(std::move(comp));
  }
  if (data.sheet) {
    std::vector<std::array<Eigen::Vector3d, 3>> sheet_triangles;
    Eigen::AlignedBox3d bounds;
    for (int j : kept) {
      const Eigen::Vector3i& t = mesh.triangles[j];
      sheet_triangles.push_back({vertices[t[0]], vertices[t[1]], vertices[t[2]]});
      for (int k = 0; k < 3; ++k) bounds.extend(vertices[t[k]]);
    }
    data.sheet_index.Build(sheet_triangles, bounds);
  } else {
    const int trusted = static_cast<int>(std::count_if(comp_topo.begin(), comp_topo.end(),
                                                       [](const ComponentTopology& t) { return t.inside_trusted; }));
    topo.inside_test = trusted == 0 ? InsideTest::kNone
                       : trusted == count ? InsideTest::kEveryComponent
                                          : InsideTest::kSomeComponents;
  }
  topo.components = std::move(comp_topo);
  triangle_count += kept.size();
  objects.push_back(std::move(data));
  topology.push_back(std::move(topo));
}

GroundTruth::GroundTruth(const WorldModel& world) : impl_(std::make_unique<Impl>()) {
  impl_->objects.reserve(world.objects.size());
  for (std::size_t i = 0; i < world.objects.size(); ++i) impl_->AddObject(world.objects[i], i);
  std::vector<fcl::CollisionObjectd*> proxies;
  for (Component& c : impl_->components) proxies.push_back(c.proxy.get());
  impl_->broadphase.registerObjects(proxies);
  impl_->broadphase.setup();

  // One line per world (once per process: batches build a GroundTruth per run).
  std::vector<std::string> untrusted;
  int mesh_objects = 0;
  for (std::size_t i = 0; i < impl_->topology.size(); ++i) {
    const ObjectTopology& t = impl_->topology[i];
    if (t.inside_test == InsideTest::kBelowSheet || t.triangles == 0) continue;
    ++mesh_objects;
    if (t.inside_test != InsideTest::kEveryComponent) untrusted.push_back(world.objects[i].name);
  }
  if (!untrusted.empty()) {
    static std::mutex mutex;
    static std::set<std::string> warned;
    const std::string key = world.source + "#" + std::to_string(untrusted.size()) + "/" + std::to_string(mesh_objects);
    const std::lock_guard<std::mutex> lock(mutex);
    if (warned.insert(key).second) {
      std::string names;
      for (std::size_t i = 0; i < untrusted.size() && i < 3; ++i) names += (i ? ", '" : "'") + untrusted[i] + "'";
      if (untrusted.size() > 3) names += ", ... (" + std::to_string(untrusted.size() - 3) + " more)";
      spdlog::warn("{}: {} of {} objects have open, non-manifold or inconsistently wound parts ({}): the "
                   "judge uses their unsigned distance there and never calls a point inside them "
                   "(per object and component: hoverguard world)",
                   world.source, untrusted.size(), mesh_objects, names);
    }
  }
}

GroundTruth::~GroundTruth() = default;
GroundTruth::GroundTruth(GroundTruth&&) noexcept = default;
GroundTruth& GroundTruth::operator=(GroundTruth&&) noexcept = default;

int GroundTruth::ObjectCount() const { return static_cast<int>(impl_->objects.size()); }
std::size_t GroundTruth::TriangleCount() const { return impl_->triangle_count; }
const std::vector<ObjectTopology>& GroundTruth::Topology() const { return impl_->topology; }

ClearanceResult GroundTruth::Clearance(const Eigen::Vector3d& p_I, double radius) const {
  const Impl& impl = *impl_;
  ClearanceResult out;
  const std::vector<int> candidates = impl.ClearanceCandidates(p_I, radius);
  Impl::ForEachObject(candidates, impl.components, [&](int object, std::size_t first, std::size_t last) {
    ++out.candidates_tested;
    Nearest nearest;
    if (impl.NearestAmong(candidates, first, last, p_I, p_I, radius, &nearest)) {
      const bool inside = nearest.distance > 0.0 &&
                          impl.InsideObject(object, p_I, candidates, first, last, &nearest);
      out.obstacles.push_back(impl.Describe(object, p_I, nearest, inside));
    } else if (impl.InsideObject(object, p_I, candidates, first, last, nullptr)) {
      // Nothing of the surface within the radius, but p is deep inside: its distance to every
      // component of the object (not only the candidates).
      const std::vector<int>& all = impl.objects[object].components;
      impl.NearestAmong(all, 0, all.size(), p_I, p_I, kInf, &nearest);
      out.obstacles.push_back(impl.Describe(object, p_I, nearest, true));
    }
  });
  std::sort(out.obstacles.begin(), out.obstacles.end(),
            [](const ObstacleClearance& a, const ObstacleClearance& b) {
              if (a.signed_distance != b.signed_distance) return a.signed_distance < b.signed_distance;
              return a.object_id < b.object_id;
            });
  out.min_clearance = out.obstacles.empty() ? kInf : out.obstacles.front().signed_distance;
  out.nearest_object_id = out.obstacles.empty() ? -1 : out.obstacles.front().object_id;
  out.clearance_bound = std::min(out.min_clearance, radius);
  return out;
}

ClearanceResult GroundTruth::NearestClearance(const Eigen::Vector3d& p_I, double radius,
                                              const std::vector<char>* object_class) const {
  const Impl& impl = *impl_;
  ClearanceResult out;
  const std::vector<int> candidates = impl.ClearanceCandidates(p_I, radius);
  struct Run {
    double bound;  // [m] lower bound of the distance to the object's candidate components
    int object;
    std::size_t first, last;
  };
  std::vector<Run> runs;
  runs.reserve(candidates.size());
  Impl::ForEachObject(candidates, impl.components, [&](int object, std::size_t first, std::size_t last) {
    double bound = kInf;
    for (std::size_t i = first; i < last; ++i) {
      bound = std::min(bound, LowerBound(impl.components[candidates[i]].bvh->getBV(0).bv, p_I));
    }
    runs.push_back({bound, object, first, last});
  });
  std::sort(runs.begin(), runs.end(), [](const Run& a, const Run& b) {
    return a.bound != b.bound ? a.bound < b.bound : a.object < b.object;
  });
  // The bounding volumes and LowerBound carry rounding errors far below this; a skipped object
  // is strictly farther than the best, so it can neither win nor tie.
  const double margin = 1e-6 * (1.0 + p_I.cwiseAbs().maxCoeff() + (std::isinf(radius) ? 0.0 : radius));
  const auto class_of = [&](int object) {
    return object_class != nullptr && object_class->at(static_cast<std::size_t>(object)) != 0 ? 1 : 0;
  };
  bool have_class[2] = {false, false};
  ObstacleClearance best_class[2];
  for (const Run& run : runs) {
    ++out.candidates_tested;
    const int c = class_of(run.object);
    bool& have = have_class[c];
    ObstacleClearance& best = best_class[c];
    const bool farther = have && run.bound > best.signed_distance + margin;
    if (farther && !impl.InsideObject(run.object, p_I, candidates, run.first, run.last, nullptr)) continue;
    // Clearance's own steps for this object, so its description is the same to the bit.
    Nearest nearest;
    ObstacleClearance found;
    if (impl.NearestAmong(candidates, run.first, run.last, p_I, p_I, radius, &nearest)) {
      const bool inside = nearest.distance > 0.0 &&
                          impl.InsideObject(run.object, p_I, candidates, run.first, run.last, &nearest);
      found = impl.Describe(run.object, p_I, nearest, inside);
    } else if (impl.InsideObject(run.object, p_I, candidates, run.first, run.last, nullptr)) {
      const std::vector<int>& all = impl.objects[run.object].components;
      impl.NearestAmong(all, 0, all.size(), p_I, p_I, kInf, &nearest);
      found = impl.Describe(run.object, p_I, nearest, true);
    } else {
      continue;
    }
    if (!have || found.signed_distance < best.signed_distance ||
        (found.signed_distance == best.signed_distance && found.object_id < best.object_id)) {
      best = found;
      have = true;
    }
  }
  for (int c = 0; c < 2; ++c) {
    if (have_class[c]) out.obstacles.push_back(best_class[c]);
  }
  std::sort(out.obstacles.begin(), out.obstacles.end(),
            [](const ObstacleClearance& a, const ObstacleClearance& b) {
              return a.signed_distance != b.signed_distance ? a.signed_distance < b.signed_distance
                                                            : a.object_id < b.object_id;
            });
  const bool have = !out.obstacles.empty();
  out.min_clearance = have ? out.obstacles.front().signed_distance : kInf;
  out.nearest_object_id = have ? out.obstacles.front().object_id : -1;
  out.clearance_bound = std::min(out.min_clearance, radius);
  return out;
}

namespace {

void RequireValidAttitude(const Eigen::Quaterniond& q_IB) {
  if (!q_IB.coeffs().allFinite() || !(q_IB.norm() > 0.0)) {
    throw std::invalid_argument("q_IB = (" + FormatValue(q_IB.w()) + ", " + FormatValue(q_IB.x()) +
                                ", " + FormatValue(q_IB.y()) + ", " + FormatValue(q_IB.z()) +
                                "): must be finite and non-zero");
  }
}

// The capsule's segment in the world frame (a sphere's is its centre).
std::pair<Eigen::Vector3d, Eigen::Vector3d> Core(const VehicleShape& shape, const Eigen::Vector3d& p_I,
                                                 const Eigen::Quaterniond& q_IB) {
  if (shape.kind != VehicleShapeKind::kCapsule || shape.length == 0.0) return {p_I, p_I};
  const Eigen::Vector3d axis_B = shape.axis == BodyAxis::kX ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d half = q_IB.normalized() * axis_B * (0.5 * shape.length);
  return {p_I - half, p_I + half};
}

}  // namespace

CollisionCheck GroundTruth::Collide(const VehicleShape& shape, const Eigen::Vector3d& p_I,
                                    const Eigen::Quaterniond& q_IB) const {
  shape.Validate();
  RequireFinitePoint("p_I", p_I);
  RequireValidAttitude(q_IB);
  const auto [s0, s1] = Core(shape, p_I, q_IB);
  return impl_->CollideCore(s0, s1, shape.radius);
}

CollisionCheck GroundTruth::SweptCollide(const VehicleShape& shape, const Eigen::Vector3d& p0_I,
                                         const Eigen::Vector3d& p1_I, double path_deviation) const {
  shape.Validate();
  RequireFinitePoint("p0_I", p0_I);
  RequireFinitePoint("p1_I", p1_I);
  RequireNonNegative("path_deviation", path_deviation);
  return impl_->CollideCore(p0_I, p1_I, shape.BoundingRadius() + path_deviation);
}

CollisionCheck GroundTruth::SweptCollide(const VehicleShape& shape, const Eigen::Vector3d& p0_I,
                                         const Eigen::Vector3d& p1_I, const Eigen::Quaterniond& q1_IB,
                                         double path_deviation, double rotation_bound) const {
  RequireValidAttitude(q1_IB);
  RequireNonNegative("rotation_bound", rotation_bound);
  const double bounding = shape.BoundingRadius() + path_deviation;
  if (shape.kind != VehicleShapeKind::kCapsule || shape.length == 0.0) {
    return SweptCollide(shape, p0_I, p1_I, path_deviation);
  }
  RequireFinitePoint("p0_I", p0_I);
  RequireFinitePoint("p1_I", p1_I);
  RequireNonNegative("path_deviation", path_deviation);
  constexpr double kMaxSpacing = 2e-3;  // [m] h
  constexpr int kMaxSegments = 64;      // N
  const Eigen::Vector3d chord = p1_I - p0_I;
  const int n = std::clamp(static_cast<int>(std::ceil(chord.norm() / kMaxSpacing)), 1, kMaxSegments);
  const double tilt = 0.5 * shape.length * std::min(rotation_bound, 2.0);  // |a(t) - a1| <= min(theta, 2)
  const double radius = shape.radius + path_deviation + tilt + 0.5 * chord.norm() / n;
  if (!(radius < bounding)) return SweptCollide(shape, p0_I, p1_I, path_deviation);
  const auto [e0, e1] = Core(shape, Eigen::Vector3d::Zero(), q1_IB);  // -+ a1 length / 2
  CollisionCheck merged;
  merged.radius = radius;
  for (int k = 0; k <= n; ++k) {
    const Eigen::Vector3d c = p0_I + (static_cast<double>(k) / n) * chord;
    CollisionCheck part = impl_->CollideCore(c + e0, c + e1, radius);
    merged.candidates_tested += part.candidates_tested;
    for (const ContactInfo& contact : part.contacts) {
      auto at = std::find_if(merged.contacts.begin(), merged.contacts.end(),
                             [&](const ContactInfo& m) { return m.object_id >= contact.object_id; });
      if (at == merged.contacts.end() || at->object_id != contact.object_id) {
        merged.contacts.insert(at, contact);
      } else if (!at->shape_inside && (contact.shape_inside || contact.distance < at->distance)) {
        *at = contact;  // the nearest contact of the object (inside is the deepest)
      }
    }
  }
  merged.collides = !merged.contacts.empty();
  return merged;
}

double GroundTruth::ShapeClearance(const VehicleShape& shape, const Eigen::Vector3d& p_I,
                                   const Eigen::Quaterniond& q_IB, double radius, int* object_id) const {
  shape.Validate();
  RequireFinitePoint("p_I", p_I);
  RequireValidAttitude(q_IB);
  if (!(radius > 0.0)) {
    throw std::invalid_argument("radius = " + FormatValue(radius) + ": must be > 0");
  }
  const Impl& impl = *impl_;
  const auto [s0, s1] = Core(shape, p_I, q_IB);
  const double reach = shape.radius + radius;
  const Eigen::Vector3d half = 0.5 * (s1 - s0).cwiseAbs() + Eigen::Vector3d::Constant(reach);
  const std::vector<int> candidates =
      std::isinf(radius) ? impl.AllComponents() : impl.CandidatesNear(p_I, half);
  double best = kInf;
  int best_object = -1;
  Impl::ForEachObject(candidates, impl.components, [&](int object, std::size_t first, std::size_t last) {
    Nearest nearest;
    const bool near = impl.NearestAmong(candidates, first, last, s0, s1, reach, &nearest);
    double clearance = near ? nearest.distance - shape.radius : kInf;
    if ((!near || nearest.distance > 0.0) && impl.InsideObject(object, p_I, candidates, first, last, nullptr)) {
      if (!near) {
        const std::vector<int>& all = impl.objects[object].components;
        impl.NearestAmong(all, 0, all.size(), s0, s1, kInf, &nearest);
      }
      clearance = -nearest.distance - shape.radius;
    }
    if (clearance < best || (clearance == best && best_object < 0)) {
      best = clearance;
      best_object = impl.objects[object].id;
    }
  });
  if (object_id != nullptr) *object_id = best < kInf ? best_object : -1;
  return best;
}

}  // namespace hoverguard
