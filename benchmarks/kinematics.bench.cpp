// Forward kinematics + Jacobian of the PR2 torso + right arm (8 joints) to the tool frame, beside
// KDL in the same binary; and a scrape phase's whole constraint set (value + Jacobian).
#include <benchmark/benchmark.h>

#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>

#include "kinematics/kdl_tree.hpp"  // the peer, built from the same URDF text
#include "robot_fixtures.hpp"
#include "tooluse/expr.hpp"

namespace {
using tooluse::bench::arm_configurations;
using tooluse::bench::pr2_right_arm;
namespace kin = tooluse::kinematics;
namespace ex = tooluse::expr;

KDL::Chain kdl_right_arm() {
  return oracle::chain_from_urdf(std::string(tooluse::robots::pr2_urdf), "base_link", "r_gripper_tool_frame");
}

void BM_FK_Tooluse(benchmark::State& state) {
  const auto& chain = pr2_right_arm();
  kin::ChainData<double, 8> data(chain);
  const auto qs = arm_configurations();
  std::size_t i = 0;
  for (auto _ : state) {
    kin::forward_kinematics(chain, qs[i++ % qs.size()], data);
    benchmark::DoNotOptimize(data.tip.world_p.data());
  }
}
BENCHMARK(BM_FK_Tooluse);

void BM_FK_KDL(benchmark::State& state) {
  const KDL::Chain chain = kdl_right_arm();
  KDL::ChainFkSolverPos_recursive fk(chain);
  const auto qs = arm_configurations();
  std::vector<KDL::JntArray> jqs(qs.size(), KDL::JntArray(8));
  for (std::size_t k = 0; k < qs.size(); ++k) jqs[k].data = qs[k];
  KDL::Frame F;
  std::size_t i = 0;
  for (auto _ : state) {
    fk.JntToCart(jqs[i++ % jqs.size()], F);
    benchmark::DoNotOptimize(F.p.data);
  }
}
BENCHMARK(BM_FK_KDL);

void BM_FK_Jacobian_Tooluse(benchmark::State& state) {
  const auto& chain = pr2_right_arm();
  kin::ChainData<double, 8> data(chain);
  const auto qs = arm_configurations();
  std::size_t i = 0;
  for (auto _ : state) {
    kin::forward_kinematics_and_jacobian(chain, qs[i++ % qs.size()], data);
    benchmark::DoNotOptimize(data.J_tip.data());
  }
}
BENCHMARK(BM_FK_Jacobian_Tooluse);

void BM_FK_Jacobian_Tooluse_Dynamic(benchmark::State& state) {
  const auto& chain = pr2_right_arm();
  kin::ChainData<double> data(chain);
  const auto qs = arm_configurations();
  std::size_t i = 0;
  for (auto _ : state) {
    kin::forward_kinematics_and_jacobian(chain, qs[i++ % qs.size()], data);
    benchmark::DoNotOptimize(data.J_tip.data());
  }
}
BENCHMARK(BM_FK_Jacobian_Tooluse_Dynamic);

void BM_FK_Jacobian_KDL(benchmark::State& state) {
  const KDL::Chain chain = kdl_right_arm();
  KDL::ChainFkSolverPos_recursive fk(chain);
  KDL::ChainJntToJacSolver jac(chain);
  const auto qs = arm_configurations();
  std::vector<KDL::JntArray> jqs(qs.size(), KDL::JntArray(8));
  for (std::size_t k = 0; k < qs.size(); ++k) jqs[k].data = qs[k];
  KDL::Frame F;
  KDL::Jacobian J(8);
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& q = jqs[i++ % jqs.size()];
    fk.JntToCart(q, F);
    jac.JntToJac(q, J);
    benchmark::DoNotOptimize(J.data.data());
  }
}
BENCHMARK(BM_FK_Jacobian_KDL);

/// The scrape phase's constraint set: the position band's three rows (goal − heel point) and the
/// three orientation rows (rotation error to the goal), with FK, in one evaluation.
void BM_ScrapePhaseConstraints(benchmark::State& state) {
  const auto& chain = pr2_right_arm();
  ex::Parameters params;
  const auto edge = params.vector("edge_point", Eigen::Vector3d(0.65, -0.2, 0.8));
  const auto goal = params.rotation("goal_R", Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix());
  ex::Workspace<double, 8> ws(chain, &params);
  const auto heel = ex::world_p(chain, "r_gripper_tool_frame", Eigen::Vector3d(0.12, 0.0, -0.02));
  const auto constraints = ex::rows(ex::parameter(edge) + Eigen::Vector3d(0, 0, 0.2) - heel,
                                    ex::rotation_error(ex::world_R_link(chain, "r_gripper_tool_frame"), ex::parameter(goal)));
  ex::check(constraints, chain, &params);
  const auto qs = arm_configurations();
  std::size_t i = 0;
  for (auto _ : state) {
    ws.update(qs[i++ % qs.size()]);
    const auto v = ex::evaluate(constraints, ws);
    benchmark::DoNotOptimize(v.J_value_q.data());
  }
}
BENCHMARK(BM_ScrapePhaseConstraints);

}  // namespace

BENCHMARK_MAIN();
