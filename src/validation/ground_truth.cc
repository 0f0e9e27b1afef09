#include "src/validation/ground_truth.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <utility>

#include <fcl/fcl.h>

#include "control/parameter_checks.h"
#include "src/validation/point_triangle.h"

namespace hoverguard {

namespace {

using Bvh = fcl::BVHModel<fcl::OBBRSSd>;
constexpr double kInf = std::numeric_limits<double>::infinity();
// Closer than this to the surface, p - c is rounding noise: report the surface's normal.
constexpr double kOnSurface = 1e-9;  // [m]
// Broadphase boxes are grown by this, so that rounding in FCL's AABB arithmetic never drops
// an object whose surface is exactly at the query's reach. Costs nothing measurable.
constexpr double kBroadphasePad = 1e-6;  // [m]
// The narrow-phase solver of fcl::collide() for capsules (GJK/EPA): libccd's, FCL's default.
// FCL's own (GST_INDEP) puts capsule-triangle contact positions outside the overlap (0.14 m
// off for a capsule through a 5 cm wall; ground_truth_test catches it) and is no faster.
constexpr fcl::GJKSolverType kCollisionSolver = fcl::GST_LIBCCD;

std::string FormatVector(const Eigen::Vector3d& v) {
  return "(" + FormatValue(v.x()) + ", " + FormatValue(v.y()) + ", " + FormatValue(v.z()) + ")";
}

void RequireFinitePoint(const std::string& path, const Eigen::Vector3d& v) {
  if (!v.allFinite()) throw std::invalid_argument(path + " = " + FormatVector(v) + ": must be finite");
}

// Welds vertices closer than tol: returns, per vertex, the index of its representative.
std::vector<int> WeldVertices(const std::vector<fcl::Vector3d>& vertices, double tol) {
  struct KeyHash {
    std::size_t operator()(const std::array<std::int64_t, 3>& k) const {
      const auto u = [](std::int64_t x) { return static_cast<std::uint64_t>(x); };  // wraps, no UB
      return static_cast<std::size_t>(u(k[0]) * 73856093u ^ u(k[1]) * 19349663u ^ u(k[2]) * 83492791u);
    }
  };
  std::unordered_map<std::array<std::int64_t, 3>, std::vector<int>, KeyHash> cells;
  cells.reserve(vertices.size());
  std::vector<int> representative(vertices.size());
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    const fcl::Vector3d& v = vertices[i];
    std::array<std::int64_t, 3> key;
    for (int k = 0; k < 3; ++k) key[k] = static_cast<std::int64_t>(std::floor(v[k] / tol));
    int found = -1;
    for (int dx = -1; dx <= 1 && found < 0; ++dx) {
      for (int dy = -1; dy <= 1 && found < 0; ++dy) {
        for (int dz = -1; dz <= 1 && found < 0; ++dz) {
          const auto it = cells.find({key[0] + dx, key[1] + dy, key[2] + dz});
          if (it == cells.end()) continue;
          for (int j : it->second) {
            if ((vertices[j] - v).norm() <= tol) {
              found = j;
              break;
            }
          }
        }
      }
    }
    if (found >= 0) {
      representative[i] = found;
    } else {
      representative[i] = static_cast<int>(i);
      cells[key].push_back(static_cast<int>(i));
    }
  }
  return representative;
}

struct ObjectData {
  int id = -1;
  ObjectKind kind = ObjectKind::kMesh;
  std::shared_ptr<Bvh> bvh;          // null when the object has no non-degenerate triangle
  std::vector<int> source_triangle;  // BVH triangle -> index in WorldObject::mesh.triangles
  // Pseudonormals (unit, outward), per BVH triangle: the face's, and edge k's (vertex k to
  // k + 1); per welded vertex: the angle-weighted one.
  std::vector<std::array<int, 3>> welded;
  std::vector<Eigen::Vector3d> face_normal;
  std::vector<std::array<Eigen::Vector3d, 3>> edge_normal;
  std::vector<Eigen::Vector3d> vertex_normal;
  Eigen::AlignedBox3d solid_bounds;  // contains the object's solid (a ground's slab below it)
  std::unique_ptr<fcl::CollisionObjectd> proxy;  // broadphase box over solid_bounds

  Eigen::Vector3d Pseudonormal(int t, TriangleFeature feature) const {
    switch (feature) {
      case TriangleFeature::kFace: return face_normal[t];
      case TriangleFeature::kEdge01: return edge_normal[t][0];
      case TriangleFeature::kEdge12: return edge_normal[t][1];
      case TriangleFeature::kEdge20: return edge_normal[t][2];
      case TriangleFeature::kVertex0: return VertexNormal(t, 0);
      case TriangleFeature::kVertex1: return VertexNormal(t, 1);
      case TriangleFeature::kVertex2: return VertexNormal(t, 2);
    }
    return face_normal[t];
  }
  Eigen::Vector3d VertexNormal(int t, int k) const {
    const Eigen::Vector3d& vn = vertex_normal[welded[t][k]];
    return vn.isZero() ? face_normal[t] : vn;
  }
};

Eigen::Vector3d NormalizedOr(const Eigen::Vector3d& v, const Eigen::Vector3d& fallback) {
  const double n = v.norm();
  return n > 1e-12 ? Eigen::Vector3d(v / n) : fallback;
}

ObjectData BuildObject(const WorldObject& object, std::size_t index) {
  const std::string path = "world.objects[" + std::to_string(index) + "].mesh";
  const TriangleMesh& mesh = object.mesh;
  const int n = static_cast<int>(mesh.vertices_I.size());
  for (int i = 0; i < n; ++i) {
    RequireFinitePoint(path + ".vertices_I[" + std::to_string(i) + "]", mesh.vertices_I[i]);
  }

  ObjectData data;
  data.id = static_cast<int>(index);
  data.kind = object.kind;
  std::vector<fcl::Vector3d> vertices(mesh.vertices_I.begin(), mesh.vertices_I.end());
  std::vector<fcl::Triangle> triangles;
  triangles.reserve(mesh.triangles.size());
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
    const double longest2 =
        std::max({ab.squaredNorm(), ac.squaredNorm(), (vertices[t[2]] - vertices[t[1]]).squaredNorm()});
    // Degenerate: zero area, or a sliver whose area is below 1e-12 of its longest edge squared.
    if (!(ab.cross(ac).norm() > 1e-12 * longest2)) continue;
    triangles.emplace_back(t[0], t[1], t[2]);
    data.source_triangle.push_back(static_cast<int>(j));
  }

  Eigen::AlignedBox3d bounds;
  for (const fcl::Triangle& t : triangles) {
    for (int k = 0; k < 3; ++k) bounds.extend(vertices[t[k]]);
  }
  if (triangles.empty()) return data;

  // Topology for the pseudonormals, on welded vertices.
  const double tol = 1e-9 * std::max(1.0, bounds.diagonal().norm());
  const std::vector<int> weld = WeldVertices(vertices, tol);
  const std::size_t m = triangles.size();
  data.welded.resize(m);
  data.face_normal.resize(m);
  data.edge_normal.resize(m);
  data.vertex_normal.assign(vertices.size(), Eigen::Vector3d::Zero());
  std::unordered_map<std::uint64_t, Eigen::Vector3d> edge_sum;
  edge_sum.reserve(2 * m);
  auto edge_key = [](int u, int v) {
    if (u > v) std::swap(u, v);
    return (static_cast<std::uint64_t>(u) << 32) | static_cast<std::uint32_t>(v);
  };
  for (std::size_t t = 0; t < m; ++t) {
    std::array<int, 3> w;
    std::array<Eigen::Vector3d, 3> x;
    for (int k = 0; k < 3; ++k) {
      w[k] = weld[triangles[t][k]];
      x[k] = vertices[triangles[t][k]];
    }
    data.welded[t] = w;
    const Eigen::Vector3d normal = (x[1] - x[0]).cross(x[2] - x[0]).normalized();
    data.face_normal[t] = normal;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d e1 = (x[(k + 1) % 3] - x[k]).normalized();
      const Eigen::Vector3d e2 = (x[(k + 2) % 3] - x[k]).normalized();
      const double angle = std::acos(std::clamp(e1.dot(e2), -1.0, 1.0));
      data.vertex_normal[w[k]] += angle * normal;
      if (w[k] == w[(k + 1) % 3]) continue;
      // try_emplace with an explicit zero: Eigen's default constructor leaves it uninitialised.
      edge_sum.try_emplace(edge_key(w[k], w[(k + 1) % 3]), Eigen::Vector3d::Zero()).first->second += normal;
    }
  }
  for (std::size_t t = 0; t < m; ++t) {
    const std::array<int, 3>& w = data.welded[t];
    for (int k = 0; k < 3; ++k) {
      const auto it = edge_sum.find(edge_key(w[k], w[(k + 1) % 3]));
      // A vertex welded onto its neighbour (an edge shorter than the weld tolerance) or an edge
      // whose faces cancel (a double-sided sheet) falls back to the face's own normal.
      data.edge_normal[t][k] =
          it == edge_sum.end() ? data.face_normal[t] : NormalizedOr(it->second, data.face_normal[t]);
    }
  }
  // Zero where the faces cancel (or for unused vertices): Pseudonormal() then uses the face's.
  for (Eigen::Vector3d& vn : data.vertex_normal) vn = NormalizedOr(vn, Eigen::Vector3d::Zero());

  data.bvh = std::make_shared<Bvh>();
  data.bvh->beginModel(static_cast<int>(m), static_cast<int>(vertices.size()));
  data.bvh->addSubModel(vertices, triangles);
  data.bvh->endModel();

  data.solid_bounds = bounds;
  if (object.kind == ObjectKind::kGroundPlane) {
    // The ground's solid: the slab below its sheet (NED: +z), as deep as the sheet is wide.
    const double side = std::max(bounds.sizes().x(), bounds.sizes().y());
    data.solid_bounds.max().z() += side;
  }
  const Eigen::Vector3d extent = data.solid_bounds.sizes() + Eigen::Vector3d::Constant(2 * kBroadphasePad);
  fcl::Transform3d X_I_box = fcl::Transform3d::Identity();
  X_I_box.translation() = data.solid_bounds.center();
  data.proxy = std::make_unique<fcl::CollisionObjectd>(
      std::make_shared<fcl::Boxd>(extent.x(), extent.y(), extent.z()), X_I_box);
  return data;
}

struct Nearest {
  int triangle = -1;  // BVH triangle
  TriangleClosestPoint closest;
};

}  // namespace

struct GroundTruth::Impl {
  std::vector<ObjectData> objects;
  fcl::DynamicAABBTreeCollisionManagerd broadphase;
  std::size_t triangle_count = 0;

  // Indices (into objects) of the objects whose broadphase box overlaps the query's AABB,
  // ascending.
  std::vector<int> Candidates(fcl::CollisionObjectd* query) const {
    struct Data {
      const fcl::CollisionObjectd* query;
      std::vector<int> indices;
    } data{query, {}};
    auto callback = [](fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, void* cdata) {
      auto* d = static_cast<Data*>(cdata);
      const fcl::CollisionObjectd* proxy = o1 == d->query ? o2 : o1;
      d->indices.push_back(static_cast<int>(reinterpret_cast<std::intptr_t>(proxy->getUserData())));
      return false;  // never stop: every overlapping box is wanted
    };
    broadphase.collide(query, &data, callback);
    std::sort(data.indices.begin(), data.indices.end());
    return data.indices;
  }

  std::vector<int> AllObjects() const {
    std::vector<int> all;
    for (std::size_t i = 0; i < objects.size(); ++i) {
      if (objects[i].bvh) all.push_back(static_cast<int>(i));
    }
    return all;
  }

  // The closest triangle of the object to p, if closer than bound (may be +inf): a depth-first
  // walk of FCL's OBBRSS tree, nearer child first, pruning every node whose bounding volume is
  // already farther than the best triangle so far.
  static bool NearestTriangle(const ObjectData& object, const Eigen::Vector3d& p, double bound,
                              Nearest* out) {
    PointQuery query{*object.bvh, p, bound, -1, {}};
    if (LowerBound(object.bvh->getBV(0).bv, p) < bound) query.Visit(0);
    if (query.triangle < 0) return false;
    out->triangle = query.triangle;
    out->closest = query.closest;
    return true;
  }

  // A lower bound of the distance from p to anything inside the volume: the larger of the
  // distances to its RSS (a rectangle from the corner To, sides l, swept by a sphere of radius
  // r) and to its OBB (centre To, half extents).
  static double LowerBound(const fcl::OBBRSSd& bv, const Eigen::Vector3d& p) {
    const Eigen::Vector3d x = bv.rss.axis.transpose() * (p - bv.rss.To);
    const Eigen::Vector3d off(x.x() - std::clamp(x.x(), 0.0, bv.rss.l[0]),
                              x.y() - std::clamp(x.y(), 0.0, bv.rss.l[1]), x.z());
    const double to_rss = off.norm() - bv.rss.r;
    const Eigen::Vector3d y = bv.obb.axis.transpose() * (p - bv.obb.To);
    const double to_obb = (y.cwiseAbs() - bv.obb.extent).cwiseMax(0.0).norm();
    return std::max(to_rss, to_obb);
  }

  struct PointQuery {
    const Bvh& bvh;
    const Eigen::Vector3d& p;
    double best;  // distance of the best triangle so far, or the bound
    int triangle;
    TriangleClosestPoint closest;

    void Visit(int id) {
      const fcl::BVNode<fcl::OBBRSSd>& node = bvh.getBV(id);
      if (node.isLeaf()) {
        const int t = node.primitiveId();
        const fcl::Triangle& tri = bvh.tri_indices[t];
        const TriangleClosestPoint c =
            ClosestPointOnTriangle(p, bvh.vertices[tri[0]], bvh.vertices[tri[1]], bvh.vertices[tri[2]]);
        const double d = std::sqrt(c.squared_distance);
        if (d < best) {
          best = d;
          triangle = t;
          closest = c;
        }
        return;
      }
      int first = node.leftChild(), second = node.rightChild();
      double d_first = LowerBound(bvh.getBV(first).bv, p);
      double d_second = LowerBound(bvh.getBV(second).bv, p);
      if (d_second < d_first) {
        std::swap(first, second);
        std::swap(d_first, d_second);
      }
      if (d_first < best) Visit(first);
      if (d_second < best) Visit(second);
    }
  };

  static ObstacleClearance Describe(const ObjectData& object, const Eigen::Vector3d& p,
                                    const Nearest& nearest) {
    ObstacleClearance out;
    out.object_id = object.id;
    out.triangle = object.source_triangle[nearest.triangle];
    out.closest_point_I = nearest.closest.point;
    out.distance = std::sqrt(nearest.closest.squared_distance);
    const Eigen::Vector3d N = object.Pseudonormal(nearest.triangle, nearest.closest.feature);
    const Eigen::Vector3d away = p - nearest.closest.point;
    out.inside = away.dot(N) < 0.0;  // false on the surface (away = 0)
    out.signed_distance = out.inside ? -out.distance : out.distance;
    if (out.distance > kOnSurface) {
      out.normal_I = (out.inside ? -away : away) / out.distance;
    } else {
      out.normal_I = N;
    }
    return out;
  }

  // Whether p is inside the object's solid, for p whose surface test found nothing: only
  // possible within the object's solid bounds.
  static bool PointInside(const ObjectData& object, const Eigen::Vector3d& p) {
    if (!object.bvh || !object.solid_bounds.contains(p)) return false;
    Nearest nearest;
    if (!NearestTriangle(object, p, kInf, &nearest)) return false;
    return Describe(object, p, nearest).inside;
  }

  // Every object whose broadphase box overlaps the query's bounds: surface_test(object, &point)
  // says whether the shape crosses the object's surface (with a point of the overlap); if it
  // does not, the shape is entirely inside or entirely outside, as its centre is.
  template <typename SurfaceTest>
  CollisionCheck CollideWith(fcl::CollisionObjectd* query, const Eigen::Vector3d& center,
                             const SurfaceTest& surface_test) const {
    CollisionCheck check;
    const std::vector<int> candidates = Candidates(query);
    check.candidates_tested = static_cast<int>(candidates.size());
    for (int index : candidates) {
      const ObjectData& object = objects[index];
      if (!object.bvh) continue;
      ContactInfo contact;
      contact.object_id = object.id;
      if (!surface_test(object, &contact.point_I)) {
        if (!PointInside(object, center)) continue;
        contact.point_I = center;
        contact.shape_inside = true;
      }
      check.contacts.push_back(contact);
    }
    check.collides = !check.contacts.empty();  // candidates ascend, so contacts do too
    return check;
  }

  CollisionCheck CollideSphereOrCapsule(double radius, double length,
                                        const fcl::Transform3d& X_I_shape) const {
    const Eigen::Vector3d center = X_I_shape.translation();
    if (length > 0.0) {
      auto capsule = std::make_shared<fcl::Capsuled>(radius, length);
      fcl::CollisionObjectd query(capsule, X_I_shape);
      return CollideWith(&query, center, [&](const ObjectData& object, Eigen::Vector3d* point) {
        fcl::CollisionRequestd request(1, true);
        request.gjk_solver_type = kCollisionSolver;
        fcl::CollisionResultd result;
        fcl::collide(object.bvh.get(), fcl::Transform3d::Identity(), capsule.get(), X_I_shape,
                     request, result);
        if (!result.isCollision()) return false;
        *point = result.getContact(0).pos;  // world frame (the BVH's frame is I)
        return true;
      });
    }
    // A sphere crosses the surface exactly when a triangle is within its radius (touching
    // counts): the point walk with the radius as its bound decides it exactly, and faster than
    // fcl::collide, which bounds the sphere by its cube and tests every triangle in the cube.
    fcl::Transform3d X_I_box = fcl::Transform3d::Identity();
    X_I_box.translation() = center;
    fcl::CollisionObjectd query(std::make_shared<fcl::Boxd>(2 * radius, 2 * radius, 2 * radius), X_I_box);
    const double bound = std::nextafter(radius, kInf);
    return CollideWith(&query, center, [&](const ObjectData& object, Eigen::Vector3d* point) {
      Nearest nearest;
      if (!NearestTriangle(object, center, bound, &nearest)) return false;
      *point = nearest.closest.point;  // the surface point nearest the centre
      return true;
    });
  }
};

GroundTruth::GroundTruth(const WorldModel& world) : impl_(std::make_unique<Impl>()) {
  impl_->objects.reserve(world.objects.size());
  std::vector<fcl::CollisionObjectd*> proxies;
  for (std::size_t i = 0; i < world.objects.size(); ++i) {
    impl_->objects.push_back(BuildObject(world.objects[i], i));
    ObjectData& object = impl_->objects.back();
    if (!object.bvh) continue;
    impl_->triangle_count += object.source_triangle.size();
    object.proxy->setUserData(reinterpret_cast<void*>(static_cast<std::intptr_t>(i)));
    proxies.push_back(object.proxy.get());
  }
  impl_->broadphase.registerObjects(proxies);
  impl_->broadphase.setup();
}

GroundTruth::~GroundTruth() = default;
GroundTruth::GroundTruth(GroundTruth&&) noexcept = default;
GroundTruth& GroundTruth::operator=(GroundTruth&&) noexcept = default;

int GroundTruth::ObjectCount() const { return static_cast<int>(impl_->objects.size()); }
std::size_t GroundTruth::TriangleCount() const { return impl_->triangle_count; }

ClearanceResult GroundTruth::Clearance(const Eigen::Vector3d& p_I, double radius) const {
  RequireFinitePoint("p_I", p_I);
  if (!(radius > 0.0)) {
    throw std::invalid_argument("radius = " + FormatValue(radius) + ": must be > 0");
  }
  ClearanceResult out;
  std::vector<int> candidates;
  if (std::isinf(radius)) {
    candidates = impl_->AllObjects();
  } else {
    fcl::Transform3d X_I_query = fcl::Transform3d::Identity();
    X_I_query.translation() = p_I;
    fcl::CollisionObjectd query(std::make_shared<fcl::Boxd>(2 * radius, 2 * radius, 2 * radius),
                                X_I_query);
    candidates = impl_->Candidates(&query);
  }
  out.candidates_tested = static_cast<int>(candidates.size());
  for (int index : candidates) {
    const ObjectData& object = impl_->objects[index];
    Nearest nearest;
    if (Impl::NearestTriangle(object, p_I, radius, &nearest)) {
      out.obstacles.push_back(Impl::Describe(object, p_I, nearest));
    } else if (object.solid_bounds.contains(p_I) && Impl::NearestTriangle(object, p_I, kInf, &nearest)) {
      // Nothing of the surface within the radius, but p may be deep inside the object.
      const ObstacleClearance deep = Impl::Describe(object, p_I, nearest);
      if (deep.inside) out.obstacles.push_back(deep);
    }
  }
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

CollisionCheck GroundTruth::Collide(const VehicleShape& shape, const Eigen::Vector3d& p_I,
                                    const Eigen::Quaterniond& q_IB) const {
  shape.Validate();
  RequireFinitePoint("p_I", p_I);
  if (!q_IB.coeffs().allFinite() || !(q_IB.norm() > 0.0)) {
    throw std::invalid_argument("q_IB = (" + FormatValue(q_IB.w()) + ", " + FormatValue(q_IB.x()) +
                                ", " + FormatValue(q_IB.y()) + ", " + FormatValue(q_IB.z()) +
                                "): must be finite and non-zero");
  }
  fcl::Transform3d X_I_shape = fcl::Transform3d::Identity();
  X_I_shape.translation() = p_I;
  Eigen::Matrix3d R_IB = q_IB.normalized().toRotationMatrix();
  if (shape.kind == VehicleShapeKind::kCapsule && shape.axis == BodyAxis::kX) {
    // FCL's capsule lies along its frame's z: turn that z onto body x (a +90 deg turn about y).
    R_IB = R_IB * Eigen::AngleAxisd(0.5 * M_PI, Eigen::Vector3d::UnitY()).toRotationMatrix();
  }
  X_I_shape.linear() = R_IB;
  const double length = shape.kind == VehicleShapeKind::kCapsule ? shape.length : 0.0;
  return impl_->CollideSphereOrCapsule(shape.radius, length, X_I_shape);
}

CollisionCheck GroundTruth::SweptCollide(const VehicleShape& shape, const Eigen::Vector3d& p0_I,
                                         const Eigen::Vector3d& p1_I) const {
  shape.Validate();
  RequireFinitePoint("p0_I", p0_I);
  RequireFinitePoint("p1_I", p1_I);
  const Eigen::Vector3d step = p1_I - p0_I;
  const double length = step.norm();
  fcl::Transform3d X_I_capsule = fcl::Transform3d::Identity();
  X_I_capsule.translation() = 0.5 * (p0_I + p1_I);
  if (length > 0.0) {
    X_I_capsule.linear() =
        Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), step / length).toRotationMatrix();
  }
  return impl_->CollideSphereOrCapsule(shape.BoundingRadius(), length, X_I_capsule);
}

}  // namespace hoverguard
