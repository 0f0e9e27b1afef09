#include "src/validation/point_triangle.h"

#include <algorithm>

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

namespace {

// Closest points of segments p + s d and q + t e (s, t in [0, 1]): Ericson 5.1.9.
void ClosestSegmentSegment(const Eigen::Vector3d& p, const Eigen::Vector3d& d, const Eigen::Vector3d& q,
                           const Eigen::Vector3d& e, double* s, double* t) {
  const Eigen::Vector3d r = p - q;
  const double a = d.squaredNorm(), f = e.dot(r), g = e.squaredNorm();
  constexpr double kTiny = 1e-300;
  if (a <= kTiny && g <= kTiny) {
    *s = *t = 0.0;
    return;
  }
  if (a <= kTiny) {
    *s = 0.0;
    *t = std::clamp(f / g, 0.0, 1.0);
    return;
  }
  const double c = d.dot(r);
  if (g <= kTiny) {
    *t = 0.0;
    *s = std::clamp(-c / a, 0.0, 1.0);
    return;
  }
  const double b = d.dot(e);
  const double denom = a * g - b * b;
  *s = denom > 0.0 ? std::clamp((b * f - c * g) / denom, 0.0, 1.0) : 0.0;
  *t = (b * *s + f) / g;
  if (*t < 0.0) {
    *t = 0.0;
    *s = std::clamp(-c / a, 0.0, 1.0);
  } else if (*t > 1.0) {
    *t = 1.0;
    *s = std::clamp((b - c) / a, 0.0, 1.0);
  }
}

}  // namespace

SegmentTriangleClosestPoints ClosestPointsSegmentTriangle(const Eigen::Vector3d& s0,
                                                          const Eigen::Vector3d& s1,
                                                          const Eigen::Vector3d& a,
                                                          const Eigen::Vector3d& b,
                                                          const Eigen::Vector3d& c) {
  // Everything relative to a: differences of nearby large coordinates are exact.
  const Eigen::Vector3d p0 = s0 - a, p1 = s1 - a, B = b - a, C = c - a;
  const Eigen::Vector3d d = p1 - p0;
  SegmentTriangleClosestPoints best;
  const auto consider = [&](double s, const Eigen::Vector3d& on_segment, const Eigen::Vector3d& on_triangle) {
    const double d2 = (on_segment - on_triangle).squaredNorm();
    if (best.segment_parameter < 0.0 || d2 < best.squared_distance) {
      best.segment_parameter = s;
      best.on_segment = on_segment;
      best.on_triangle = on_triangle;
      best.squared_distance = d2;
    }
  };
  best.segment_parameter = -1.0;  // nothing yet

  // A crossing of the triangle's interior (or boundary) by the segment: distance zero.
  const Eigen::Vector3d n = B.cross(C);
  const double h0 = n.dot(p0), h1 = n.dot(p1);
  if (((h0 <= 0.0 && h1 >= 0.0) || (h0 >= 0.0 && h1 <= 0.0)) && h0 != h1) {
    const double s = h0 / (h0 - h1);
    const Eigen::Vector3d x = p0 + s * d;
    if (B.cross(x).dot(n) >= 0.0 && (C - B).cross(x - B).dot(n) >= 0.0 && (-C).cross(x - C).dot(n) >= 0.0) {
      best.segment_parameter = s;
      best.on_segment = best.on_triangle = x + a;
      best.squared_distance = 0.0;
      return best;
    }
  }
  const Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  const TriangleClosestPoint c0 = ClosestPointOnTriangle(p0, origin, B, C);
  consider(0.0, p0, c0.point);
  const TriangleClosestPoint c1 = ClosestPointOnTriangle(p1, origin, B, C);
  consider(1.0, p1, c1.point);
  const Eigen::Vector3d corners[3] = {origin, B, C};
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d& q = corners[k];
    const Eigen::Vector3d e = corners[(k + 1) % 3] - q;
    double s = 0.0, t = 0.0;
    ClosestSegmentSegment(p0, d, q, e, &s, &t);
    consider(s, p0 + s * d, q + t * e);
  }
  best.on_segment += a;
  best.on_triangle += a;
  return best;
}

}  // namespace hoverguard
