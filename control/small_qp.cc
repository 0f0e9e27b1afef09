#include "control/small_qp.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "control/parameter_checks.h"

namespace hoverguard {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kMaxDim = SmallQpResult::kMaxDim;
using Vec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxDim, 1>;
using Mat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxDim, kMaxDim>;

void CheckInput(const Eigen::Ref<const Eigen::MatrixXd>& A, const Eigen::Ref<const Eigen::VectorXd>& b,
                const Eigen::Ref<const Eigen::VectorXd>& x0) {
  const long n = x0.size();
  if (n < 1 || n > kMaxDim) {
    throw std::invalid_argument("small_qp: dimension n = " + std::to_string(n) + ": must be 1..4");
  }
  if (A.cols() != n || A.rows() != b.size()) {
    throw std::invalid_argument("small_qp: A is " + std::to_string(A.rows()) + " x " +
                                std::to_string(A.cols()) + ", b has " + std::to_string(b.size()) +
                                ", x0 has " + std::to_string(n) + " entries: sizes must agree");
  }
  for (long j = 0; j < A.rows(); ++j) {
    if (!A.row(j).allFinite() || !std::isfinite(b(j)) || A.row(j).squaredNorm() == 0.0) {
      throw std::invalid_argument("small_qp: constraint " + std::to_string(j) + " (b = " +
                                  FormatValue(b(j)) + "): must be finite with a nonzero normal");
    }
  }
  if (!x0.allFinite()) throw std::invalid_argument("small_qp: x0 must be finite");
}

}  // namespace

SmallQpResult SolveProjectionQp(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                const Eigen::Ref<const Eigen::VectorXd>& b,
                                const Eigen::Ref<const Eigen::VectorXd>& x0, int max_iterations) {
  CheckInput(A, b, x0);
  const int n = static_cast<int>(x0.size());
  const int m = static_cast<int>(A.rows());

  // Tolerances relative to the problem's size: a constraint counts as violated beyond
  // 1e-12 of it (distance units); a normal within 1e-10 (relative) of the span of the active
  // ones counts as dependent.
  double scale = 1.0 + x0.norm();
  for (int j = 0; j < m; ++j) scale = std::max(scale, 1.0 + std::abs(b(j)) / A.row(j).norm());
  const double feasibility_tol = 1e-12 * scale;
  constexpr double kDependentTol = 1e-10;

  SmallQpResult result;
  Vec x = x0;
  int q = 0;  // active constraints: result.active[0..q), multipliers result.multiplier[0..q)
  auto& active = result.active;
  auto& lambda = result.multiplier;

  while (true) {
    // Step 1: the most violated constraint (in distance); none: x is optimal.
    int p = -1;
    double worst = feasibility_tol;
    for (int j = 0; j < m; ++j) {
      const double violation = (b(j) - A.row(j).dot(x)) / A.row(j).norm();
      if (violation > worst) {
        worst = violation;
        p = j;
      }
    }
    if (p < 0) break;
    const Vec a_p = A.row(p).transpose();
    const double a_p_norm = a_p.norm();
    double lambda_p = 0.0;

    // Step 2: move toward satisfying p, keeping the active constraints at equality.
    while (true) {
      if (++result.iterations > max_iterations) {
        result.status = SmallQpStatus::kIterationLimit;
        result.x = x;
        result.active_count = q;
        return result;
      }
      // Orthonormal basis Q of the active normals (modified Gram-Schmidt, N = Q R).
      Mat Q(n, q), R = Mat::Zero(q, q);
      for (int k = 0; k < q; ++k) {
        Vec v = A.row(active[k]).transpose();
        for (int i = 0; i < k; ++i) {
          R(i, k) = Q.col(i).dot(v);
          v -= R(i, k) * Q.col(i);
        }
        R(k, k) = v.norm();
        Q.col(k) = v / R(k, k);
      }
      // z: a_p's part in the null space of the active normals (primal direction);
      // r: N r = a_p - z (how the active multipliers must change).
      const Vec Qa = Q.transpose() * a_p;
      const Vec z = a_p - Q * Qa;
      Vec r(q);
      for (int k = q - 1; k >= 0; --k) {
        double s = Qa(k);
        for (int i = k + 1; i < q; ++i) s -= R(k, i) * r(i);
        r(k) = s / R(k, k);
      }
      // Partial step: the largest t keeping every active multiplier >= 0.
      double t1 = kInf;
      int drop = -1;
      for (int k = 0; k < q; ++k) {
        if (r(k) > 1e-12 && lambda[k] / r(k) < t1) {
          t1 = lambda[k] / r(k);
          drop = k;
        }
      }
      // Full step: the t that makes p active.
      const double zz = z.squaredNorm();
      const bool dependent = std::sqrt(zz) <= kDependentTol * a_p_norm;
      const double t2 = dependent ? kInf : std::max(0.0, (b(p) - a_p.dot(x)) / zz);
      if (dependent && drop < 0) {
        // a_p = N r with r <= 0 while a_p^T x < b_p: no point satisfies p and the active set.
        result.status = SmallQpStatus::kInfeasible;
        result.x = x;
        result.active_count = q;
        return result;
      }
      const double t = std::min(t1, t2);
      if (!dependent) x += t * z;
      for (int k = 0; k < q; ++k) lambda[k] -= t * r(k);
      lambda_p += t;
      if (!dependent && t2 <= t1) {  // p joins the active set
        active[q] = p;
        lambda[q] = lambda_p;
        ++q;
        break;
      }
      // The constraint `drop` leaves the active set (its multiplier reached 0).
      for (int k = drop; k + 1 < q; ++k) {
        active[k] = active[k + 1];
        lambda[k] = lambda[k + 1];
      }
      --q;
    }
  }
  result.status = SmallQpStatus::kOptimal;
  result.x = x;
  result.active_count = q;
  for (int k = 0; k < q; ++k) lambda[k] = std::max(0.0, lambda[k]);
  return result;
}

}  // namespace hoverguard
