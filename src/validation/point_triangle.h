#pragma once
// The exact closest point of a triangle to a point, and which feature of the triangle (its
// interior, an edge, a vertex) it lies on. The leaf test of the ground truth's BVH queries and
// the feature lookup of its inside/outside test (ground_truth.h).

#include <Eigen/Core>

namespace hoverguard {

// Where on triangle (a, b, c) the closest point lies. Edge k joins vertex k and vertex k+1 mod 3.
enum class TriangleFeature { kFace, kEdge01, kEdge12, kEdge20, kVertex0, kVertex1, kVertex2 };

struct TriangleClosestPoint {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();        // closest point of the triangle [m]
  Eigen::Vector3d barycentric = Eigen::Vector3d::Zero();  // its weights of a, b, c (sum 1)
  double squared_distance = 0.0;                           // |p - point|^2 [m^2]
  TriangleFeature feature = TriangleFeature::kFace;
};

// Voronoi-region walk of Ericson, "Real-Time Collision Detection" 5.1.5: exact up to rounding.
// Precondition: (a, b, c) is not degenerate (non-zero area); the ground truth drops those.
TriangleClosestPoint ClosestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                            const Eigen::Vector3d& b, const Eigen::Vector3d& c);

}  // namespace hoverguard
