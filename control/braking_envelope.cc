#include "control/braking_envelope.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/SVD>

#include "control/parameter_checks.h"

namespace hoverguard {

void BrakingEnvelopeParams::Validate(const std::string& path) const {
  RequirePositive(path + ".deceleration", deceleration);
  RequireNonNegative(path + ".latency", latency);
  RequireNonNegative(path + ".stop_distance", stop_distance);
}

double AllowedApproachSpeed(const BrakingEnvelopeParams& p, double d) {
  if (!p.enabled) return std::numeric_limits<double>::infinity();
  const double a = p.deceleration, tau = p.latency;
  const double s = std::max(0.0, d - p.stop_distance);  // room left before d_stop
  // Positive root of v^2/(2a) + tau v - s = 0, written as 2 s / (tau + sqrt(tau^2 + 2 s/a)) so that
  // it has no cancellation at small s and equals a (-tau + sqrt(tau^2 + 2 s/a)).
  const double root = std::sqrt(tau * tau + 2.0 * s / a);
  return root > 0.0 ? 2.0 * s / (tau + root) : 0.0;
}

double AvailableDeceleration(double thrust_max, double mass, double gravity, double alpha,
                             double safety_factor) {
  RequirePositive("thrust_max", thrust_max);
  RequirePositive("mass", mass);
  RequirePositive("gravity", gravity);
  RequirePositive("alpha", alpha);
  if (!(safety_factor > 0.0 && safety_factor <= 1.0)) {
    throw std::invalid_argument("safety_factor = " + FormatValue(safety_factor) +
                                ": must be in (0, 1]");
  }
  const double thrust_acc = thrust_max / mass;
  if (!(thrust_acc > gravity)) {
    throw std::invalid_argument("thrust_max / mass = " + FormatValue(thrust_acc) +
                                " must be > gravity = " + FormatValue(gravity) +
                                ": the vehicle cannot hover");
  }
  // Holding altitude takes g of the thrust's vertical component; the rest is horizontal.
  const double horizontal = std::sqrt(thrust_acc * thrust_acc - gravity * gravity);
  return safety_factor * std::min(horizontal, alpha);
}

double MaxSafeStickSpeed(const BrakingEnvelopeParams& p, double sensing_range) {
  RequirePositive("sensing_range", sensing_range);
  return AllowedApproachSpeed(p, sensing_range);
}

StickLimit LimitStick(const BrakingEnvelopeParams& p, const Eigen::Vector3d& stick_I,
                      const std::vector<Plane>& planes, const Eigen::Vector3d& p_I) {
  StickLimit out;
  out.stick_I = stick_I;
  if (!p.enabled || planes.empty()) return out;
  // v(d_i) per plane, on the stack for up to kOnStack planes (no allocation per control tick).
  constexpr std::size_t kOnStack = 64;
  std::array<double, kOnStack> allowed_on_stack;
  std::vector<double> allowed_on_heap;
  double* allowed = allowed_on_stack.data();
  if (planes.size() > kOnStack) {
    allowed_on_heap.resize(planes.size());
    allowed = allowed_on_heap.data();
  }
  for (size_t i = 0; i < planes.size(); ++i) {
    allowed[i] = AllowedApproachSpeed(p, planes[i].Distance(p_I));
  }
  Eigen::Vector3d u = stick_I;
  for (int pass = 0; pass < kLimitPasses; ++pass) {
    bool changed = false;
    for (size_t i = 0; i < planes.size(); ++i) {
      const double excess = -u.dot(planes[i].n_I) - allowed[i];  // eta_i - v(d_i)
      if (excess > 0.0) {
        u += excess * planes[i].n_I;  // onto eta_i = v(d_i), along +n_i
        changed = true;
      }
    }
    if (!changed) break;
  }
  // What the passes left: scale the part of the stick in the span of the normals toward 0. The part
  // orthogonal to every normal (u_perp, e.g. the vertical for walls) approaches no plane, the passes
  // never changed it, and it is kept: u = u_perp + s (u - u_perp) has eta_i(u) scaled by s.
  double scale = 1.0;
  for (size_t i = 0; i < planes.size(); ++i) {
    const double eta = -u.dot(planes[i].n_I);
    if (eta > allowed[i]) scale = std::min(scale, allowed[i] / eta);
  }
  if (scale < 1.0) {
    Eigen::Matrix<double, Eigen::Dynamic, 3> normals(planes.size(), 3);
    for (size_t i = 0; i < planes.size(); ++i) normals.row(i) = planes[i].n_I.transpose();
    const Eigen::JacobiSVD<Eigen::Matrix<double, Eigen::Dynamic, 3>> svd(normals, Eigen::ComputeFullV);
    const Eigen::VectorXd singular = svd.singularValues();  // min(k, 3) values, decreasing
    Eigen::Vector3d u_perp = Eigen::Vector3d::Zero();
    for (int j = 0; j < 3; ++j) {
      if (j >= singular.size() || singular[j] <= 1e-9 * singular[0]) {
        u_perp += svd.matrixV().col(j).dot(u) * svd.matrixV().col(j);  // null space of the normals
      }
    }
    u = u_perp + scale * (u - u_perp);
  }
  out.limited = (u != stick_I);
  out.stick_I = u;
  return out;
}

}  // namespace hoverguard
