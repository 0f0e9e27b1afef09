// The exact projection QP against brute force: every active set of at most n constraints whose
// KKT point (x = x0 + N^T lambda, N x = b_N) is primal and dual feasible; the projection is
// unique, so the solver must find that point, and report infeasible exactly when none exists.
#include "control/small_qp.h"

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <random>
#include <stdexcept>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

namespace hoverguard {
namespace {

struct BruteForce {
  bool feasible = false;
  Eigen::VectorXd x;
};

BruteForce Enumerate(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, const Eigen::VectorXd& x0) {
  const int m = static_cast<int>(A.rows()), n = static_cast<int>(A.cols());
  BruteForce best;
  double best_cost = std::numeric_limits<double>::infinity();
  std::vector<int> subset;
  // Recursive enumeration of subsets of size <= n in increasing index order.
  std::function<void(int)> visit = [&](int start) {
    const int k = static_cast<int>(subset.size());
    Eigen::MatrixXd N(k, n);
    Eigen::VectorXd bN(k);
    for (int i = 0; i < k; ++i) {
      N.row(i) = A.row(subset[i]);
      bN(i) = b(subset[i]);
    }
    bool independent = true;
    if (k > 0) {
      Eigen::FullPivLU<Eigen::MatrixXd> lu(N);
      lu.setThreshold(1e-9);
      independent = lu.rank() == k;
    }
    if (independent) {
      Eigen::VectorXd lambda = Eigen::VectorXd::Zero(k);
      if (k > 0) lambda = (N * N.transpose()).ldlt().solve(bN - N * x0);
      const Eigen::VectorXd x = x0 + N.transpose() * lambda;
      bool ok = (lambda.array() >= -1e-9).all();
      for (int j = 0; ok && j < m; ++j) {
        ok = A.row(j).dot(x) >= b(j) - 1e-9 * A.row(j).norm() * (1.0 + x.norm());
      }
      const double cost = 0.5 * (x - x0).squaredNorm();
      if (ok && cost < best_cost) {
        best_cost = cost;
        best.feasible = true;
        best.x = x;
      }
    }
    if (k == n) return;
    for (int j = start; j < m; ++j) {
      subset.push_back(j);
      visit(j + 1);
      subset.pop_back();
    }
  };
  visit(0);
  return best;
}

// The solver's own KKT certificate: stationarity with its multipliers, primal feasibility,
// complementarity.
void ExpectKkt(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, const Eigen::VectorXd& x0,
               const SmallQpResult& r) {
  Eigen::VectorXd g = r.x - x0;
  for (int k = 0; k < r.active_count; ++k) {
    EXPECT_GE(r.multiplier[k], 0.0);
    EXPECT_NEAR(A.row(r.active[k]).dot(r.x), b(r.active[k]), 1e-9 * (1.0 + r.x.norm()));
    g -= r.multiplier[k] * A.row(r.active[k]).transpose();
  }
  EXPECT_LT(g.norm(), 1e-9 * (1.0 + x0.norm() + r.x.norm()));
  for (int j = 0; j < A.rows(); ++j) {
    EXPECT_GE(A.row(j).dot(r.x), b(j) - 1e-9 * A.row(j).norm() * (1.0 + r.x.norm()));
  }
}

Eigen::VectorXd Normal(std::mt19937_64& rng, int n) {
  std::normal_distribution<double> g;
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v(i) = g(rng);
  return v.normalized();
}

struct Counts {
  int optimal = 0, infeasible = 0, active3 = 0;
};

void Check(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, const Eigen::VectorXd& x0,
           Counts& counts, const std::string& what) {
  SCOPED_TRACE(what);
  const SmallQpResult r = SolveProjectionQp(A, b, x0);
  const BruteForce bf = Enumerate(A, b, x0);
  ASSERT_NE(r.status, SmallQpStatus::kIterationLimit);
  ASSERT_EQ(r.status == SmallQpStatus::kOptimal, bf.feasible);
  if (!bf.feasible) {
    ++counts.infeasible;
    return;
  }
  ++counts.optimal;
  if (r.active_count == static_cast<int>(x0.size())) ++counts.active3;
  EXPECT_LT((r.x - bf.x).norm(), 1e-8 * (1.0 + bf.x.norm()));
  ExpectKkt(A, b, x0, r);
}

TEST(SmallQp, MatchesBruteForceOnRandomInstances) {
  std::mt19937_64 rng(16);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> rows(1, 14);
  Counts counts;
  for (int trial = 0; trial < 3000; ++trial) {
    const int n = trial % 4 == 3 ? 4 : 3;
    const int m = rows(rng);
    Eigen::MatrixXd A(m, n);
    Eigen::VectorXd b(m);
    for (int j = 0; j < m; ++j) {
      A.row(j) = Normal(rng, n).transpose() * (0.2 + 2.0 * std::abs(u(rng)));  // not unit
      b(j) = 1.5 * u(rng) - 0.3;
    }
    Eigen::VectorXd x0(n);
    for (int i = 0; i < n; ++i) x0(i) = 3.0 * u(rng);
    Check(A, b, x0, counts, "random trial " + std::to_string(trial));
  }
  // The instances exercise every outcome.
  EXPECT_GT(counts.optimal, 1500);
  EXPECT_GT(counts.infeasible, 100);
  EXPECT_GT(counts.active3, 200);
}

TEST(SmallQp, MatchesBruteForceOnDegenerateInstances) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Counts counts;
  for (int trial = 0; trial < 1500; ++trial) {
    const int kind = trial % 5;
    std::vector<Eigen::Vector3d> rows;
    std::vector<double> rhs;
    const Eigen::Vector3d x0(3.0 * u(rng), 3.0 * u(rng), 3.0 * u(rng));
    if (kind == 0) {  // many planes through one vertex (x0 outside), plus duplicates of some
      const Eigen::Vector3d vertex(u(rng), u(rng), u(rng));
      for (int j = 0; j < 8; ++j) {
        const Eigen::Vector3d a = Normal(rng, 3);
        rows.push_back(a);
        rhs.push_back(a.dot(vertex));
        if (j % 3 == 0) {
          rows.push_back(2.0 * a);
          rhs.push_back(2.0 * a.dot(vertex));
        }
      }
    } else if (kind == 1) {  // horizontal normals only (rank 2), as walls give
      for (int j = 0; j < 10; ++j) {
        const double th = M_PI * u(rng);
        rows.emplace_back(std::cos(th), std::sin(th), 0.0);
        rhs.push_back(u(rng) - 0.5);
      }
    } else if (kind == 2) {  // parallel planes with different offsets (the tightest binds)
      const Eigen::Vector3d a = Normal(rng, 3), c = Normal(rng, 3);
      for (int j = 0; j < 5; ++j) {
        rows.push_back(a);
        rhs.push_back(u(rng));
        rows.push_back(c * (1.0 + j));
        rhs.push_back(u(rng) * (1.0 + j));
      }
    } else if (kind == 3) {  // opposite parallel planes 0.1 m or more apart: infeasible
      const Eigen::Vector3d a = Normal(rng, 3);
      const double s = u(rng);
      rows.push_back(a);
      rhs.push_back(s + 0.1 + std::abs(u(rng)));
      rows.push_back(-a);
      rhs.push_back(-s);
      for (int j = 0; j < 4; ++j) {
        rows.push_back(Normal(rng, 3));
        rhs.push_back(-2.0);
      }
    } else {  // nearly parallel normals (1e-7 apart) and a CBF-like box
      const Eigen::Vector3d a = Normal(rng, 3);
      rows.push_back(a);
      rhs.push_back(0.5 * u(rng));
      rows.push_back((a + 1e-7 * Normal(rng, 3)).normalized());
      rhs.push_back(0.5 * u(rng));
      for (int j = 0; j < 3; ++j) {
        rows.push_back(Eigen::Vector3d::Unit(j));
        rhs.push_back(-2.0);
        rows.push_back(-Eigen::Vector3d::Unit(j));
        rhs.push_back(-2.0);
      }
    }
    Eigen::MatrixXd A(rows.size(), 3);
    Eigen::VectorXd b(rows.size());
    for (std::size_t j = 0; j < rows.size(); ++j) {
      A.row(j) = rows[j].transpose();
      b(j) = rhs[j];
    }
    if (kind == 4) {
      // Near-parallel rows make the brute force's rank test ambiguous; check the certificate.
      const SmallQpResult r = SolveProjectionQp(A, b, x0);
      ASSERT_EQ(r.status, SmallQpStatus::kOptimal);
      ExpectKkt(A, b, x0, r);
      continue;
    }
    Check(A, b, x0, counts, "degenerate kind " + std::to_string(kind) + " trial " +
                                std::to_string(trial));
  }
  EXPECT_GE(counts.infeasible, 300);  // every kind-3 instance at least
  EXPECT_GT(counts.optimal, 700);
}

TEST(SmallQp, ProjectionOntoAHalfSpaceIsClosedForm) {
  // min |x - x0|^2 / 2 s.t. a^T x >= b: x = x0 + max(0, b - a^T x0) a / |a|^2.
  Eigen::MatrixXd A(1, 3);
  A << 0.0, 2.0, 0.0;
  Eigen::VectorXd b(1);
  b << 1.0;
  const SmallQpResult r = SolveProjectionQp(A, b, Eigen::Vector3d(1.0, -1.0, 2.0));
  ASSERT_EQ(r.status, SmallQpStatus::kOptimal);
  EXPECT_NEAR((r.x - Eigen::Vector3d(1.0, 0.5, 2.0)).norm(), 0.0, 1e-15);
  ASSERT_EQ(r.active_count, 1);
  EXPECT_NEAR(r.multiplier[0], 0.75, 1e-15);  // x - x0 = lambda a = (0, 1.5, 0)
}

TEST(SmallQp, NoConstraintsGivesX0AndBadInputThrows) {
  const SmallQpResult r = SolveProjectionQp(Eigen::MatrixXd(0, 3), Eigen::VectorXd(0),
                                            Eigen::Vector3d(1.0, 2.0, 3.0));
  EXPECT_EQ(r.status, SmallQpStatus::kOptimal);
  EXPECT_EQ(r.x, Eigen::Vector3d(1.0, 2.0, 3.0));
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(1, 3);
  EXPECT_THROW(SolveProjectionQp(A, Eigen::VectorXd::Ones(1), Eigen::Vector3d::Zero()),
               std::invalid_argument);
  EXPECT_THROW(SolveProjectionQp(Eigen::MatrixXd::Ones(1, 5), Eigen::VectorXd::Ones(1),
                                 Eigen::VectorXd::Zero(5)),
               std::invalid_argument);
  A << 1.0, 0.0, std::nan("");
  EXPECT_THROW(SolveProjectionQp(A, Eigen::VectorXd::Ones(1), Eigen::Vector3d::Zero()),
               std::invalid_argument);
}

}  // namespace
}  // namespace hoverguard
