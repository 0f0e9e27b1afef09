#include "src/validation/point_triangle.h"

namespace hoverguard {

namespace {
TriangleClosestPoint Make(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                          const Eigen::Vector3d& c, double wa, double wb, double wc,
                          TriangleFeature feature) {
  TriangleClosestPoint out;
  out.barycentric = Eigen::Vector3d(wa, wb, wc);
  out.point = a + wb * (b - a) + wc * (c - a);  // less cancellation than wa a + wb b + wc c
  // Snap exactly onto vertices so that a vertex region returns the vertex bit for bit.
  if (feature == TriangleFeature::kVertex0) out.point = a;
  if (feature == TriangleFeature::kVertex1) out.point = b;
  if (feature == TriangleFeature::kVertex2) out.point = c;
  out.squared_distance = (p - out.point).squaredNorm();
  out.feature = feature;
  return out;
}
}  // namespace

TriangleClosestPoint ClosestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                            const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a;
  const Eigen::Vector3d ac = c - a;
  const Eigen::Vector3d ap = p - a;
  const double d1 = ab.dot(ap);
  const double d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return Make(p, a, b, c, 1, 0, 0, TriangleFeature::kVertex0);

  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp);
  const double d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return Make(p, a, b, c, 0, 1, 0, TriangleFeature::kVertex1);

  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    const double v = d1 / (d1 - d3);
    return Make(p, a, b, c, 1 - v, v, 0, TriangleFeature::kEdge01);
  }

  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp);
  const double d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return Make(p, a, b, c, 0, 0, 1, TriangleFeature::kVertex2);

  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    const double w = d2 / (d2 - d6);
    return Make(p, a, b, c, 1 - w, 0, w, TriangleFeature::kEdge20);
  }

  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return Make(p, a, b, c, 0, 1 - w, w, TriangleFeature::kEdge12);
  }

  const double denom = 1.0 / (va + vb + vc);
  const double v = vb * denom;
  const double w = vc * denom;
  return Make(p, a, b, c, 1 - v - w, v, w, TriangleFeature::kFace);
}

}  // namespace hoverguard
