// The control loop never allocates: a global operator new that counts, switched on only around
// the calls under test (this binary's own; the other tests keep the ordinary one).
#include <catch2/catch.hpp>
#include <atomic>
#include <cstdlib>
#include <new>

#include "control/qp_kkt.hpp"
#include "kinematics/test_support.hpp"
#include "tooluse/control/phase.hpp"

namespace {
std::atomic<bool> counting{false};
std::atomic<long> allocations{0};
}  // namespace

#pragma GCC diagnostic ignored "-Wmismatched-new-delete"  // malloc/free behind new/delete, by design

// Every non-aligned form, so that no allocation meets a deallocation of another family.
namespace {
void* counted_malloc(std::size_t size) noexcept {
  if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(size == 0 ? 1 : size);
}
}  // namespace
void* operator new(std::size_t size) {
  if (void* p = counted_malloc(size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) {
  if (void* p = counted_malloc(size)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t size, const std::nothrow_t&) noexcept { return counted_malloc(size); }
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept { return counted_malloc(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }

namespace ctl = tooluse::control;
namespace ex = tooluse::expr;
using Eigen::Vector3d;

template <class F>
long allocations_in(F&& f) {
  allocations = 0;
  counting = true;
  f();
  counting = false;
  return allocations.load();
}

TEST_CASE("QP solves allocate nothing, fixed-size or run-time-sized", "[control][allocation]") {
  tooluse::Rng rng(1);
  ctl::QpProblem<double> p(21, 17);
  for (int i = 0; i < 21; ++i) {
    p.hessian_diagonal[i] = 0.01 + rng.uniform();
    p.gradient[i] = rng.normal();
    p.lower[i] = -1;
    p.upper[i] = 1;
  }
  for (int k = 0; k < 17; ++k) {
    for (int i = 0; i < 21; ++i) p.A(k, i) = rng.normal();
    p.lower_A[k] = -0.5;
    p.upper_A[k] = 0.5;
  }
  ctl::DenseQpSolver<double> dynamic(21, 17);
  ctl::QpSolution<double> s(21, 17);
  const auto pf = qp_check::convert<ctl::QpProblem<double, 21, 17>>(p);
  ctl::DenseQpSolver<double, 21, 17> fixed;
  ctl::QpSolution<double, 21, 17> sf;
  ctl::QpStatus a{}, b{}, c{}, d{};
  const long n = allocations_in([&] {
    a = dynamic.solve(p, s);  // cold
    b = dynamic.solve(p, s);  // warm, on the remembered active set
    c = fixed.solve(pf, sf);
    d = fixed.solve(pf, sf);
  });
  CHECK(a == ctl::QpStatus::optimal);
  CHECK(b == ctl::QpStatus::optimal);
  CHECK(c == ctl::QpStatus::optimal);
  CHECK(d == ctl::QpStatus::optimal);
  CHECK(s.active_constraints > 0);  // constraints were really added and the warm path taken
  CHECK(s.iterations == 0);
  CHECK(n == 0);
}

TEST_CASE("controller and phase-runner ticks allocate nothing", "[control][allocation]") {
  static const auto chain = tooluse::kinematics::Chain::build(test_support::pr2(), "base_link", "r_gripper_tool_frame");
  ex::Parameters params;
  const auto target = params.vector("target", Vector3d(0.6, -0.3, 0.7));
  const auto goal_R = params.rotation("goal_R");
  const auto tool = ex::world_p(chain, "r_gripper_tool_frame");
  auto soft = std::make_tuple(
      ctl::soft(ex::parameter(target) - tool, Vector3d::Constant(-0.005), Vector3d::Constant(0.005), 10.0),
      ctl::soft(ex::rotation_error(ex::world_R_link(chain, "r_gripper_tool_frame"), ex::parameter(goal_R)),
                Vector3d::Zero(), Vector3d::Zero(), 1.0, 3.0, 0.1));
  ctl::PhaseRunner<8> runner;
  runner.add(ctl::make_phase<8>("reach", ctl::make_controller<8>(chain, &params, std::tuple<>{}, soft),
                                ex::distance(tool, ex::parameter(target)), ex::world_T_link(chain, "r_gripper_tool_frame")));
  ctl::PhaseInput<8> in;
  ctl::PhaseOutput<8> out;
  in.q << 0.1, -0.6, 0.3, -1.2, -1.4, 0.3, -0.9, 0.2;
  in.q_dot_measured.setZero();
  int ticks = 0;
  const long n = allocations_in([&] {
    for (; ticks < 300 && runner.update(in, out) == ctl::RunnerStatus::running; ++ticks) {
      in.q += 0.01 * out.command;
      in.q_dot_measured = out.command;
      in.time += 0.01;
    }
  });
  CHECK(ticks == 300);
  CHECK(out.command.norm() > 0);
  CHECK(n == 0);
}
