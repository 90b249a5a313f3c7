// The control tick's QP in the shape the original PR2 controller solved (15 joint velocities +
// 6 slacks = 21 variables; 11 joint-limit rows + 6 goal rows = 17 two-sided rows; 21 bounds),
// recorded along a reaching trajectory and solved in sequence with warm starts, beside ALGLIB's
// dense interior-point QP on the same problems; and whole controller ticks of the scrape phases.
#include <benchmark/benchmark.h>
#include <libalglib/optimization.h>

#include "robot_fixtures.hpp"
#include "tooluse/control/controller.hpp"
#include "tooluse/expr.hpp"

namespace {
namespace ctl = tooluse::control;
namespace ex = tooluse::expr;
namespace kin = tooluse::kinematics;
using tooluse::bench::pr2;
using tooluse::bench::pr2_right_arm;
using Vector8 = Eigen::Matrix<double, 8, 1>;
using GiskardProblem = ctl::QpProblem<double, 21, 17>;

/// The original layout at configuration q of the torso + right arm (the left arm's seven joints
/// are controllables too, held by their limits and weights): hard rows are the joint position
/// limits of the 11 joints that have them; soft rows are the tool's position and orientation.
GiskardProblem giskard_problem(const Vector8& q, const Eigen::Vector3d& goal_p, const Eigen::Matrix3d& goal_R) {
  static const kin::Chain left = kin::Chain::build(pr2(), "base_link", "l_gripper_tool_frame");
  const kin::Chain& right = pr2_right_arm();
  kin::ChainData<double, 8> fk(right);
  kin::forward_kinematics_and_jacobian(right, q, fk);
  GiskardProblem p;
  // variables: torso, right arm 1-7, left arm 1-7, slacks 0-5
  Eigen::Matrix<double, 15, 1> q_all = Eigen::Matrix<double, 15, 1>::Zero();
  q_all.head<8>() = q;
  q_all.segment<7>(8) << 0.5, 0.2, 1.0, -1.0, 0.0, -0.5, 0.0;  // a resting left arm
  for (int i = 0; i < 15; ++i) {
    const bool torso = i == 0;
    p.hessian_diagonal[i] = torso ? 0.01 : 0.001;
    p.lower[i] = torso ? -0.02 : -0.6;
    p.upper[i] = torso ? 0.02 : 0.6;
  }
  for (int i = 15; i < 21; ++i) {
    p.hessian_diagonal[i] = i < 18 ? 10.0 : 1.0;
    p.lower[i] = -1e3;
    p.upper[i] = 1e3;
  }
  p.A.setZero();
  int row = 0;
  for (int i = 0; i < 15; ++i) {
    const auto& limits = i < 8 ? right.variable_limits()[i] : left.variable_limits()[i - 7];
    if (!limits.has_position_limits()) continue;
    p.A(row, i) = 1.0;
    p.lower_A[row] = limits.soft_lower - q_all[i];
    p.upper_A[row] = limits.soft_upper - q_all[i];
    ++row;
  }
  // position: dead band of ±7 mm around the goal
  const Eigen::Vector3d d = goal_p - fk.tip.world_p;
  for (int c = 0; c < 3; ++c, ++row) {
    p.A.row(row).head<8>() = fk.J_tip.row(c);
    p.A(row, 15 + c) = 1.0;
    p.lower_A[row] = d[c] - 0.007;
    p.upper_A[row] = d[c] + 0.007;
  }
  // orientation: angular velocity 3 · (error capped at 0.1 rad), three equality rows
  Eigen::AngleAxisd error(goal_R * fk.tip.world_R.transpose());
  const Eigen::Vector3d w = 3.0 * std::min(error.angle(), 0.1) * error.axis();
  for (int c = 0; c < 3; ++c, ++row) {
    p.A.row(row).head<8>() = fk.J_tip.row(3 + c);
    p.A(row, 18 + c) = 1.0;
    p.lower_A[row] = p.upper_A[row] = w[c];
  }
  return p;
}

/// 200 consecutive ticks (10 ms) of the arm reaching for a goal, each tick's QP solved and
/// its joint velocities integrated.
const std::vector<GiskardProblem>& trajectory() {
  static const std::vector<GiskardProblem> problems = [] {
    std::vector<GiskardProblem> out;
    Vector8 q;
    q << 0.1, -0.6, 0.3, -1.2, -1.4, 0.3, -0.9, 0.2;
    kin::ChainData<double, 8> fk(pr2_right_arm());
    kin::forward_kinematics(pr2_right_arm(), q, fk);
    const Eigen::Vector3d goal_p = fk.tip.world_p + Eigen::Vector3d(0.15, 0.1, -0.2);
    const Eigen::Matrix3d goal_R = Eigen::AngleAxisd(0.6, Eigen::Vector3d(0.2, 1, 0).normalized()) * fk.tip.world_R;
    ctl::DenseQpSolver<double, 21, 17> solver;
    ctl::QpSolution<double, 21, 17> s;
    for (int t = 0; t < 200; ++t) {
      out.push_back(giskard_problem(q, goal_p, goal_R));
      if (solver.solve(out.back(), s) != ctl::QpStatus::optimal) throw std::runtime_error("trajectory QP failed");
      q += 0.01 * s.x.head<8>();
    }
    return out;
  }();
  return problems;
}

void BM_QP_Tooluse_Giskard21x17(benchmark::State& state) {
  const auto& problems = trajectory();
  ctl::DenseQpSolver<double, 21, 17> solver;
  ctl::QpSolution<double, 21, 17> s;
  std::size_t i = 0;
  int iterations = 0;
  for (auto _ : state) {
    solver.solve(problems[i++ % problems.size()], s);
    iterations += s.iterations;
    benchmark::DoNotOptimize(s.x.data());
  }
  state.counters["qp_iterations"] = benchmark::Counter(iterations, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_QP_Tooluse_Giskard21x17);

void BM_QP_Tooluse_Giskard21x17_Cold(benchmark::State& state) {
  const auto& problems = trajectory();
  ctl::DenseQpSolver<double, 21, 17> solver;
  solver.options().warm_start = false;
  ctl::QpSolution<double, 21, 17> s;
  std::size_t i = 0;
  for (auto _ : state) {
    solver.solve(problems[i++ % problems.size()], s);
    benchmark::DoNotOptimize(s.x.data());
  }
}
BENCHMARK(BM_QP_Tooluse_Giskard21x17_Cold);

void BM_QP_ALGLIB_Giskard21x17(benchmark::State& state) {
  const auto& problems = trajectory();
  const int n = 21, m = 17;
  alglib::real_2d_array H, C;
  alglib::real_1d_array g, bl, bu, cl, cu, x;
  H.setlength(n, n);
  C.setlength(m, n);
  g.setlength(n);
  bl.setlength(n);
  bu.setlength(n);
  cl.setlength(m);
  cu.setlength(m);
  alglib::minqpstate qp;
  alglib::minqpreport report;
  alglib::minqpcreate(n, qp);
  alglib::minqpsetalgodenseipm(qp, 1e-9);
  alglib::minqpsetscaleautodiag(qp);
  ctl::DenseQpSolver<double, 21, 17> reference;
  ctl::QpSolution<double, 21, 17> s;
  std::size_t i = 0;
  double worst = 0;
  for (auto _ : state) {
    const GiskardProblem& p = problems[i++ % problems.size()];
    // filling ALGLIB's arrays is part of its solve, as filling ours is part of ours
    for (int r = 0; r < n; ++r) {
      for (int c = 0; c < n; ++c) H(r, c) = r == c ? p.hessian_diagonal[r] : 0.0;
      g(r) = p.gradient[r];
      bl(r) = p.lower[r];
      bu(r) = p.upper[r];
    }
    for (int r = 0; r < m; ++r) {
      for (int c = 0; c < n; ++c) C(r, c) = p.A(r, c);
      cl(r) = p.lower_A[r];
      cu(r) = p.upper_A[r];
    }
    alglib::minqpsetquadraticterm(qp, H, true);
    alglib::minqpsetlinearterm(qp, g);
    alglib::minqpsetbc(qp, bl, bu);
    alglib::minqpsetlc2dense(qp, C, cl, cu, m);
    alglib::minqpoptimize(qp);
    alglib::minqpresults(qp, x, report);
    state.PauseTiming();
    if (report.terminationtype <= 0) state.SkipWithError("ALGLIB did not solve a trajectory QP");
    reference.solve(p, s);
    for (int c = 0; c < n; ++c) worst = std::max(worst, std::abs(x(c) - s.x[c]));
    state.ResumeTiming();
  }
  state.counters["max_abs_difference_to_tooluse"] = worst;
}
BENCHMARK(BM_QP_ALGLIB_Giskard21x17);

/// A whole control tick (FK, the phase's expressions, filling the QP, solving) for the scrape
/// skill's three phases, with the goal features at plausible places for a bowl on a table.
/// Along the motion (q integrated from each tick's command, restarting every 3 s) or, for the
/// worst case, at unrelated configurations every tick (no warm start can help).
template <int Phase, bool Along_motion = true>
void BM_Tick_Scrape(benchmark::State& state) {
  const kin::Chain& chain = pr2_right_arm();
  ex::Parameters params;
  const auto edge_point = params.vector("edge_point", Eigen::Vector3d(0.68, -0.25, 0.78));
  const auto goal_R = params.rotation("goal_R", Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix());
  const auto heel = ex::world_p(chain, "r_gripper_tool_frame", Eigen::Vector3d(0.14, 0.0, -0.01));
  const Eigen::Vector3d offset = Phase == 0 ? Eigen::Vector3d(0, 0, 0.2) : Phase == 1 ? Eigen::Vector3d::Zero()
                                                                                     : Eigen::Vector3d(0, 0.3, 0);
  const double tol = 0.007;
  auto soft = std::make_tuple(
      ctl::soft(ex::parameter(edge_point) + offset - heel, Eigen::Vector3d::Constant(-tol), Eigen::Vector3d::Constant(tol), 10.0),
      ctl::soft(ex::rotation_error(ex::world_R_link(chain, "r_gripper_tool_frame"), ex::parameter(goal_R)),
                Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 1.0, 3.0, 0.1));
  auto controller = ctl::make_controller<8>(chain, &params, std::tuple<>{}, soft);
  decltype(controller)::Input in;
  decltype(controller)::Output out;
  const auto qs = tooluse::bench::arm_configurations();
  std::size_t i = 0;
  int iterations = 0;
  in.q = qs[0];
  for (auto _ : state) {
    if (Along_motion) {
      if (++i % 300 == 0) in.q = qs[(i / 300) % qs.size()];
    } else {
      in.q = qs[i++ % qs.size()];
    }
    controller.update(in, out);
    if (Along_motion) in.q += 0.01 * out.command;
    iterations += out.qp_iterations;
    benchmark::DoNotOptimize(out.command.data());
  }
  state.counters["qp_iterations"] = benchmark::Counter(iterations, benchmark::Counter::kAvgIterations);
}
void BM_Tick_Scrape_Above(benchmark::State& s) { BM_Tick_Scrape<0>(s); }
void BM_Tick_Scrape_EdgeContact(benchmark::State& s) { BM_Tick_Scrape<1>(s); }
void BM_Tick_Scrape_ScrapeOff(benchmark::State& s) { BM_Tick_Scrape<2>(s); }
BENCHMARK(BM_Tick_Scrape_Above);
BENCHMARK(BM_Tick_Scrape_EdgeContact);
BENCHMARK(BM_Tick_Scrape_ScrapeOff);
void BM_Tick_Scrape_Above_UnrelatedQ(benchmark::State& s) { BM_Tick_Scrape<0, false>(s); }
BENCHMARK(BM_Tick_Scrape_Above_UnrelatedQ);

}  // namespace

BENCHMARK_MAIN();
