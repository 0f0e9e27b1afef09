#include "src/mission/plane_scoring.h"

#include <algorithm>
#include <limits>

namespace hoverguard {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// The obstacle of `clearance` whose surface is nearest (unsigned distance), or null.
const ObstacleClearance* NearestSurface(const ClearanceResult& clearance) {
  const ObstacleClearance* nearest = nullptr;
  for (const ObstacleClearance& o : clearance.obstacles) {
    if (nearest == nullptr || o.distance < nearest->distance) nearest = &o;
  }
  return nearest;
}

// Nearest-rank 95th percentile; NaN for no samples.
double Percentile95(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(std::ceil(0.95 * static_cast<double>(v.size()))) - 1];
}

double Max(const std::vector<double>& v) {
  return v.empty() ? NAN : *std::max_element(v.begin(), v.end());
}

// The true plane nearest `point` among the oracle's (truth_planes: the true tangent plane of
// every surface patch within range), if its contact lies within kPlaneContactTolerance.
int NearestTruePlane(const PerceptionUpdate& truth_planes, const Eigen::Vector3d& point) {
  int best = -1;
  double best_gap = kPlaneContactTolerance;
  for (std::size_t j = 0; j < truth_planes.planes.size(); ++j) {
    const double gap = (truth_planes.contacts_I[j] - point).norm();
    if (gap <= best_gap) {
      best_gap = gap;
      best = static_cast<int>(j);
    }
  }
  return best;
}

}  // namespace

std::optional<SurfaceHit> TraceRay(const GroundTruth& truth, const Eigen::Vector3d& p,
                                   const Eigen::Vector3d& u, double t_max) {
  constexpr double kHit = 1e-4;  // [m]
  constexpr int kMaxSteps = 64;
  double t = 0.0;
  for (int step = 0; step < kMaxSteps && t <= t_max; ++step) {
    const ClearanceResult clearance = truth.Clearance(p + t * u, t_max - t + kHit);
    const ObstacleClearance* nearest = NearestSurface(clearance);
    if (nearest == nullptr) return std::nullopt;  // nothing within the rest of the ray
    if (nearest->distance < kHit) {
      return SurfaceHit{t + nearest->distance, nearest->normal_I, nearest->object_id};
    }
    t += nearest->distance;
  }
  return std::nullopt;
}

void PlaneScores::Add(const GroundTruth& truth, const PerceptionUpdate& truth_planes,
                      const PerceptionUpdate& update, const Eigen::Vector3d& p, double d_star,
                      double ray_reach) {
  std::optional<ClearanceResult> everything;  // the nearest point of any obstacle, when needed
  for (std::size_t i = 0; i < update.planes.size(); ++i) {
    const Plane& plane = update.planes[i];
    const double d = plane.Distance(p);
    if (!(d <= d_star)) continue;
    // Along the contact direction: toward where the plane says the surface is nearest (its
    // contact point), or along -n when the contact is unusable.
    const Eigen::Vector3d& contact = update.contacts_I[i];
    const Eigen::Vector3d to_contact = contact - p;
    const Eigen::Vector3d u = contact.allFinite() && to_contact.norm() > 1e-6
                                  ? Eigen::Vector3d(to_contact.normalized())
                                  : Eigen::Vector3d(-plane.n_I);
    double d_true = kInf;
    Eigen::Vector3d n_true = Eigen::Vector3d::Zero();
    Eigen::Vector3d met = contact;  // where the plane's surface was met
    const std::optional<SurfaceHit> hit = TraceRay(truth, p, u, ray_reach);
    // A ray aimed at a contact on an edge (an eave's, a wall's top) passes it by the contact's
    // few centimetres of voxel rounding and meets what lies behind, metres on, or nothing: then
    // the surface is where the plane says it is, the surface point nearest its contact (when one
    // lies within kPlaneContactTolerance of it; else the plane is false, below).
    std::optional<ObstacleClearance> at_contact;
    if (contact.allFinite() && (!hit || hit->t > to_contact.norm() + kPlaneContactTolerance)) {
      const ClearanceResult near_contact = truth.Clearance(contact, kPlaneContactTolerance);
      const ObstacleClearance* surface = NearestSurface(near_contact);
      if (surface != nullptr && surface->distance <= kPlaneContactTolerance &&
          (surface->closest_point_I - p).norm() > 1e-9) {
        at_contact = *surface;
      }
    }
    if (at_contact) {
      met = at_contact->closest_point_I;
      d_true = (met - p).norm();
      n_true = (p - met) / d_true;
      ++by_contact_;
    } else if (hit) {
      d_true = hit->t;
      n_true = hit->normal_I;
      met = p + hit->t * u;
      ++by_ray_;
    } else {
      if (!everything) everything = truth.Clearance(p, kInf);
      if (const ObstacleClearance* nearest = NearestSurface(*everything)) {
        d_true = nearest->distance;
        n_true = nearest->normal_I;
        met = nearest->closest_point_I;
      }
    }
    // The surface met has a true tangent plane (the oracle's) whose contact is near: that is
    // the plane this one should be.
    if (const int j = NearestTruePlane(truth_planes, met); j >= 0) {
      d_true = truth_planes.planes[j].Distance(p);
      n_true = truth_planes.planes[j].n_I;
      ++by_true_plane_;
    }
    const double error = std::abs(d - d_true);
    bool on_a_surface = false;
    if (contact.allFinite()) {
      const ClearanceResult near_contact = truth.Clearance(contact, kPlaneContactTolerance);
      const ObstacleClearance* surface = NearestSurface(near_contact);
      on_a_surface = surface != nullptr && surface->distance <= kPlaneContactTolerance;
    }
    if (!on_a_surface) {
      ++false_planes_;
      if (!(error <= false_max_)) false_max_ = error;  // the first, or a larger (inf) one
    }
    if (!std::isfinite(d_true)) continue;  // a world without obstacles: nothing to compare with
    const double cos_angle = std::clamp(plane.n_I.dot(n_true), -1.0, 1.0);
    angles_.push_back(std::acos(cos_angle) * 180.0 / M_PI);
    distances_.push_back(error);
  }
}

PerceptionErrors PlaneScores::Errors() const {
  PerceptionErrors e;
  e.samples = static_cast<long>(angles_.size());
  e.scored_by_ray = by_ray_;
  e.scored_by_true_plane = by_true_plane_;
  e.scored_by_contact = by_contact_;
  e.angle_p95_deg = Percentile95(angles_);
  e.angle_max_deg = Max(angles_);
  e.distance_p95_m = Percentile95(distances_);
  e.distance_max_m = Max(distances_);
  e.false_planes = false_planes_;
  e.false_plane_max_error_m = false_max_;
  return e;
}

}  // namespace hoverguard
