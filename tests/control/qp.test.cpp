#include "tooluse/control/qp.hpp"

#include <catch2/catch.hpp>

#include <cstdlib>
#include <fstream>
#include <string>

#include "qp_kkt.hpp"
#include "tooluse/core/random.hpp"

namespace ctl = tooluse::control;
using Problem = ctl::QpProblem<double>;
using Solution = ctl::QpSolution<double>;
using Solver = ctl::DenseQpSolver<double>;

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

/// A random problem that is feasible by construction (its bounds contain A x_f for some x_f),
/// with the degeneracies of real control problems mixed in: repeated rows, zero rows, equal
/// bounds, one-sided and free constraints, rows that are combinations of others.
Problem random_feasible_problem(tooluse::Rng& rng, int n, int m) {
  Problem p(n, m);
  Eigen::VectorXd x_f(n);
  for (int i = 0; i < n; ++i) {
    p.hessian_diagonal[i] = std::pow(10.0, rng.uniform(-3, 1));
    p.gradient[i] = rng.normal() * 3;
    x_f[i] = rng.normal();
  }
  for (int k = 0; k < m; ++k) {
    const double kind = rng.uniform();
    if (kind < 0.1 && k > 0) {
      p.A.row(k) = p.A.row(static_cast<int>(rng.index(k)));  // repeated row
    } else if (kind < 0.15) {
      p.A.row(k).setZero();
    } else if (kind < 0.25 && k > 1) {
      p.A.row(k) = p.A.row(0) * rng.normal() + p.A.row(1) * rng.normal();  // dependent row
    } else {
      for (int i = 0; i < n; ++i) p.A(k, i) = rng.uniform() < 0.7 ? rng.normal() : 0.0;
    }
    const double v = p.A.row(k).dot(x_f);
    const double shape = rng.uniform();
    if (shape < 0.15) {
      p.lower_A[k] = p.upper_A[k] = v;  // equality
    } else if (shape < 0.35) {
      p.lower_A[k] = v - rng.uniform(0, 0.5);
    } else if (shape < 0.55) {
      p.upper_A[k] = v + rng.uniform(0, 0.5);
    } else if (shape < 0.6) {
      // free row
    } else {
      p.lower_A[k] = v - rng.uniform(0, 0.3);
      p.upper_A[k] = v + rng.uniform(0, 0.3);
    }
  }
  for (int i = 0; i < n; ++i) {
    const double shape = rng.uniform();
    if (shape < 0.05) {
      p.lower[i] = p.upper[i] = x_f[i];
    } else if (shape < 0.7) {
      p.lower[i] = x_f[i] - rng.uniform(0, 1);
      p.upper[i] = x_f[i] + rng.uniform(0, 1);
    } else if (shape < 0.85) {
      p.lower[i] = x_f[i] - rng.uniform(0, 1);
    }
  }
  return p;
}

}  // namespace

TEST_CASE("solutions of random feasible problems satisfy the KKT conditions", "[control][qp]") {
  tooluse::Rng rng(1);
  int solved = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const int n = 1 + static_cast<int>(rng.index(25));
    const int m = static_cast<int>(rng.index(30));
    const Problem p = random_feasible_problem(rng, n, m);
    Solver solver(n, m);
    Solution s(n, m);
    const ctl::QpStatus status = solver.solve(p, s);
    INFO("trial " << trial << " n " << n << " m " << m << ": " << ctl::to_string(status));
    REQUIRE(status == ctl::QpStatus::optimal);
    const auto e = qp_check::kkt_error(p, s);
    const double scale = 1 + p.gradient.lpNorm<Eigen::Infinity>();
    CHECK(e.primal < 1e-7);
    CHECK(e.stationarity < 1e-7 * scale);
    CHECK(e.complementarity < 1e-7 * scale);
    CHECK(e.signs_ok);
    CHECK(s.x.allFinite());
    ++solved;
  }
  CHECK(solved == 3000);
}

TEST_CASE("a warm-started solve gives the cold solution", "[control][qp]") {
  tooluse::Rng rng(2);
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 21, m = 17;
    Problem p = random_feasible_problem(rng, n, m);
    Solver warm(n, m), cold(n, m);
    cold.options().warm_start = false;
    Solution sw(n, m), sc(n, m);
    REQUIRE(warm.solve(p, sw) == ctl::QpStatus::optimal);
    // a nearby problem, as from one control tick to the next
    p.gradient += 1e-3 * Eigen::VectorXd::Random(n);
    REQUIRE(warm.solve(p, sw) == ctl::QpStatus::optimal);
    REQUIRE(cold.solve(p, sc) == ctl::QpStatus::optimal);
    CHECK((sw.x - sc.x).lpNorm<Eigen::Infinity>() < 1e-8);
  }
}

TEST_CASE("a repeated problem is solved on the remembered active set without iterations", "[control][qp]") {
  tooluse::Rng rng(12);
  int hot = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Problem p = random_feasible_problem(rng, 21, 17);
    Solver warm(21, 17), cold(21, 17);
    cold.options().warm_start = false;
    Solution first(21, 17), again(21, 17), reference(21, 17);
    REQUIRE(warm.solve(p, first) == ctl::QpStatus::optimal);
    REQUIRE(warm.solve(p, again) == ctl::QpStatus::optimal);
    REQUIRE(cold.solve(p, reference) == ctl::QpStatus::optimal);
    hot += again.iterations == 0;
    CHECK((again.x - reference.x).lpNorm<Eigen::Infinity>() < 1e-8 * (1 + reference.x.lpNorm<Eigen::Infinity>()));
    const auto e = qp_check::kkt_error(p, again);
    CHECK(e.primal < 1e-7);
    CHECK(e.stationarity < 1e-7 * (1 + p.gradient.lpNorm<Eigen::Infinity>()));
    CHECK(e.signs_ok);
  }
  // a set may be refused as too close to singular; then the full method runs
  CHECK(hot > 180);
}

TEST_CASE("infeasible problems are reported as such", "[control][qp]") {
  SECTION("contradicting rows") {
    Problem p(2, 2);
    p.A << 1, 1, 1, 1;
    p.lower_A << 1, -inf;
    p.upper_A << inf, 0;
    Solver solver(2, 2);
    Solution s(2, 2);
    CHECK(solver.solve(p, s) == ctl::QpStatus::infeasible);
    CHECK(s.x.isZero());
  }
  SECTION("a row the bounds cannot reach") {
    Problem p(3, 1);
    p.A << 1, 1, 1;
    p.lower_A << 2;
    p.upper_A << 4;
    p.lower.setConstant(-0.5);
    p.upper.setConstant(0.5);
    Solver solver(3, 1);
    Solution s(3, 1);
    CHECK(solver.solve(p, s) == ctl::QpStatus::infeasible);
  }
  SECTION("inconsistent equalities") {
    Problem p(2, 2);
    p.A << 1, 2, 2, 4;
    p.lower_A << 1, 3;
    p.upper_A << 1, 3;
    Solver solver(2, 2);
    Solution s(2, 2);
    CHECK(solver.solve(p, s) == ctl::QpStatus::infeasible);
  }
  SECTION("a zero row asking for a positive value") {
    Problem p(2, 1);
    p.A.setZero();
    p.lower_A << 1;
    Solver solver(2, 1);
    Solution s(2, 1);
    CHECK(solver.solve(p, s) == ctl::QpStatus::infeasible);
  }
  SECTION("random problems made infeasible") {
    tooluse::Rng rng(3);
    for (int trial = 0; trial < 500; ++trial) {
      const int n = 2 + static_cast<int>(rng.index(15)), m = 2 + static_cast<int>(rng.index(15));
      Problem p = random_feasible_problem(rng, n, m);
      // a row and its negation that leave no room: aᵀx ≥ c + 1 and aᵀx ≤ c
      p.A.row(m - 1) = p.A.row(0) = Eigen::RowVectorXd::Random(n);
      p.lower_A[0] = 1.0;
      p.upper_A[0] = inf;
      p.lower_A[m - 1] = -inf;
      p.upper_A[m - 1] = 0.0;
      Solver solver(n, m);
      Solution s(n, m);
      CHECK(solver.solve(p, s) == ctl::QpStatus::infeasible);
    }
  }
}

TEST_CASE("bad input is refused, never solved into NaN", "[control][qp]") {
  Problem base(2, 1);
  base.A << 1, 1;
  base.lower_A << 0;
  Solver solver(2, 1);
  Solution s(2, 1);
  Problem p = base;
  p.gradient[0] = std::nan("");
  CHECK(solver.solve(p, s) == ctl::QpStatus::bad_input);
  p = base;
  p.hessian_diagonal[1] = 0;
  CHECK(solver.solve(p, s) == ctl::QpStatus::bad_input);
  p = base;
  p.lower[0] = 1;
  p.upper[0] = 0;
  CHECK(solver.solve(p, s) == ctl::QpStatus::bad_input);
  p = base;
  p.A(0, 1) = inf;
  CHECK(solver.solve(p, s) == ctl::QpStatus::bad_input);
  p = base;
  p.lower_A[0] = std::nan("");
  CHECK(solver.solve(p, s) == ctl::QpStatus::bad_input);
  CHECK(s.x.allFinite());
  Problem wrong_size(3, 1);
  CHECK(solver.solve(wrong_size, s) == ctl::QpStatus::bad_input);
  CHECK(solver.solve(base, s) == ctl::QpStatus::optimal);
}

TEST_CASE("the iteration limit ends a solve with its status", "[control][qp]") {
  tooluse::Rng rng(4);
  const Problem p = random_feasible_problem(rng, 20, 20);
  Solver solver(20, 20);
  Solution s(20, 20);
  REQUIRE(solver.solve(p, s) == ctl::QpStatus::optimal);
  REQUIRE(s.iterations > 1);  // so that a limit of one is really hit
  solver.reset_warm_start();
  solver.options().max_iterations = 1;
  CHECK(solver.solve(p, s) == ctl::QpStatus::iteration_limit);
  CHECK(s.x.isZero());
}

TEST_CASE("fixed-size and run-time-sized solvers agree", "[control][qp]") {
  tooluse::Rng rng(5);
  for (int trial = 0; trial < 100; ++trial) {
    const Problem p = random_feasible_problem(rng, 6, 5);
    const auto pf = qp_check::convert<ctl::QpProblem<double, 6, 5>>(p);
    Solver dynamic(6, 5);
    ctl::DenseQpSolver<double, 6, 5> fixed;
    Solution sd(6, 5);
    ctl::QpSolution<double, 6, 5> sf;
    REQUIRE(dynamic.solve(p, sd) == ctl::QpStatus::optimal);
    REQUIRE(fixed.solve(pf, sf) == ctl::QpStatus::optimal);
    CHECK((Eigen::VectorXd(sf.x) - sd.x).lpNorm<Eigen::Infinity>() <= 1e-12 * (1 + sd.x.lpNorm<Eigen::Infinity>()));
  }
}

TEST_CASE("solutions agree with cvxopt on a stored set of problems", "[control][qp][cvxopt]") {
  std::ifstream in(std::string(TOOLUSE_SOURCE_DIR) + "/tests/control/data/cvxopt_reference.txt");
  REQUIRE(in.good());
  std::string header;
  std::getline(in, header);
  auto read = [&](auto& v, int count) {
    for (int i = 0; i < count; ++i) {
      std::string token;
      in >> token;
      v[i] = std::strtod(token.c_str(), nullptr);  // strtod reads "inf" and "-inf"
    }
  };
  int problems = 0;
  double worst = 0;
  int n = 0, m = 0;
  while (in >> n >> m) {
    Problem p(n, m);
    read(p.hessian_diagonal, n);
    read(p.gradient, n);
    read(p.lower, n);
    read(p.upper, n);
    for (int k = 0; k < m; ++k) {
      Eigen::VectorXd row(n);
      read(row, n);
      p.A.row(k) = row.transpose();
    }
    read(p.lower_A, m);
    read(p.upper_A, m);
    Eigen::VectorXd x_cvxopt(n);
    read(x_cvxopt, n);
    Solver solver(n, m);
    Solution s(n, m);
    REQUIRE(solver.solve(p, s) == ctl::QpStatus::optimal);
    worst = std::max(worst, (s.x - x_cvxopt).lpNorm<Eigen::Infinity>() / (1 + x_cvxopt.lpNorm<Eigen::Infinity>()));
    ++problems;
  }
  CHECK(problems == 200);
  CHECK(worst < 1e-6);  // cvxopt's interior-point solutions are good to about 1e-8
}
