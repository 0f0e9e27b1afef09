#pragma once
// An exact solver for the small QPs of the CBF filters (control/cbf_law.h): the Euclidean
// projection of x0 onto a polyhedron,
//   minimize 1/2 |x - x0|^2   subject to   a_j^T x >= b_j  (j = 0..m-1),   x in R^n, 1 <= n <= 4,
// by Goldfarb & Idnani's dual active-set method (Math. Programming 27:1-33, 1983) with the
// identity Hessian: it starts at the unconstrained minimum x0, adds the most violated constraint
// (violation measured in distance, (b_j - a_j^T x) / |a_j|) and moves along its normal projected
// onto the null space of the active normals, dropping an active constraint whenever its multiplier
// would turn negative. Every iterate satisfies the KKT conditions of its active set,
//   x - x0 = sum_{k active} lambda_k a_k,  lambda_k >= 0,  a_k^T x = b_k,
// so the answer is exact up to rounding, for any number of constraints (a few dozen here; each
// iteration costs O(m n + n^3)). The active normals stay linearly independent (at most n);
// parallel, duplicated and degenerate constraints are handled by dual steps. Infeasibility is a
// status, not an exception: it is detected when a violated constraint's normal is a non-positive
// combination of the active ones (a Farkas certificate). Debian ships no OSQP / qpOASES /
// eiquadprog, and a projection in 3 unknowns needs nothing that large. Eigen only.

#include <array>

#include <Eigen/Core>

namespace hoverguard {

enum class SmallQpStatus {
  kOptimal,         // x is the unique minimiser
  kInfeasible,      // no x satisfies every constraint (x: the last iterate, not meaningful)
  kIterationLimit,  // max_iterations reached (x satisfies its active set only); not seen in tests
};

struct SmallQpResult {
  static constexpr int kMaxDim = 4;
  SmallQpStatus status = SmallQpStatus::kOptimal;
  Eigen::VectorXd x;                    // the solution
  int active_count = 0;                 // constraints active at x with a multiplier (<= n)
  std::array<int, kMaxDim> active{};    // their row indices in A
  std::array<double, kMaxDim> multiplier{};  // lambda_k >= 0: x - x0 = sum lambda_k a_k
  int iterations = 0;                   // constraints added or dropped
};

// A: m x n (rows a_j^T, nonzero), b: m, x0: n, n in [1, 4]. Throws std::invalid_argument for
// mismatched sizes, n outside [1, 4], a zero row or a non-finite entry (bad input, not a status).
SmallQpResult SolveProjectionQp(const Eigen::Ref<const Eigen::MatrixXd>& A,
                                const Eigen::Ref<const Eigen::VectorXd>& b,
                                const Eigen::Ref<const Eigen::VectorXd>& x0,
                                int max_iterations = 500);

}  // namespace hoverguard
