#include "tooluse/expr.hpp"

#include <ceres/jet.h>
#undef CHECK
#include <catch2/catch.hpp>

#include "kinematics/test_support.hpp"

namespace ex = tooluse::expr;
namespace kin = tooluse::kinematics;
using Eigen::Vector3d;
using test_support::pr2;
using test_support::random_q;

namespace {

const kin::Chain& right_arm() {
  static const kin::Chain chain = kin::Chain::build(pr2(), "base_link", "r_gripper_tool_frame");
  return chain;
}

/// Central differences of an expression's value (or, for rotations, of its angular velocity).
template <class E>
double jacobian_error(const E& e, const Eigen::VectorXd& q, const ex::Parameters* params = nullptr) {
  const kin::Chain& chain = right_arm();
  ex::Workspace<double> ws(chain, params), wp(chain, params), wm(chain, params);
  ws.update(q);
  const auto v = ex::evaluate(e, ws);
  const double h = 1e-6;
  double worst = 0;
  for (int i = 0; i < chain.dof(); ++i) {
    Eigen::VectorXd qp = q, qm = q;
    qp[i] += h;
    qm[i] -= h;
    wp.update(qp);
    wm.update(qm);
    const auto vp = ex::evaluate(e, wp);
    const auto vm = ex::evaluate(e, wm);
    if constexpr (ex::RotationExpression<E>) {
      const Eigen::Matrix3d W = (vp.value - vm.value) / (2 * h) * v.value.transpose();
      const Vector3d w(W(2, 1), W(0, 2), W(1, 0));
      worst = std::max(worst, (v.J_omega_q.col(i) - w).norm());
    } else {
      const Eigen::VectorXd fd = (vp.value - vm.value) / (2 * h);
      worst = std::max(worst, (v.J_value_q.col(i) - fd).norm());
    }
  }
  return worst;
}

struct Fixture {
  ex::Parameters params;
  ex::Parameters::VectorSlot edge = params.vector("edge_point", Vector3d(0.7, -0.25, 0.75));
  ex::Parameters::ScalarSlot gain = params.scalar("gain", 0.5);
  ex::Parameters::RotationSlot goal =
      params.rotation("goal", Eigen::AngleAxisd(2.0, Vector3d(1, -2, 0.5).normalized()).toRotationMatrix());
  const kin::Chain& chain = right_arm();
  ex::LinkPoint tool = ex::world_p(chain, "r_gripper_tool_frame", Vector3d(0.05, 0.01, -0.02));
  ex::LinkPoint elbow = ex::world_p(chain, "r_elbow_flex_link");
  ex::LinkDirection tool_axis = ex::world_direction(chain, "r_gripper_tool_frame", Vector3d(1, 0.2, 0));
  ex::LinkRotation tool_R = ex::world_R_link(chain, "r_gripper_tool_frame");
  ex::LinkFrame wrist = ex::world_T_link(chain, "r_wrist_roll_link");
};

struct Counted {  // a leaf that counts its evaluations
  using kind = ex::kind::vector;
  static constexpr int rows = 3;
  ex::LinkPoint point;
  int* count;
  template <ex::Context Ctx>
  auto eval(const Ctx& ctx) const {
    ++*count;
    return point.eval(ctx);
  }
  void check(const kin::Chain& c, const ex::Parameters* p) const { point.check(c, p); }
};

}  // namespace

TEST_CASE("every expression's Jacobian matches central differences", "[expr]") {
  Fixture f;
  tooluse::Rng rng(21);
  using ex::parameter;
  const auto edge = parameter(f.edge);
  for (int t = 0; t < 25; ++t) {
    const Eigen::VectorXd q = random_q(f.chain, rng);
    const double tol = 1e-7;
    CHECK(jacobian_error(f.tool, q) < tol);
    CHECK(jacobian_error(f.tool_axis, q) < tol);
    CHECK(jacobian_error(f.tool_R, q) < tol);
    CHECK(jacobian_error(ex::position(f.wrist), q) < tol);
    CHECK(jacobian_error(ex::rotation(f.wrist), q) < tol);
    CHECK(jacobian_error(f.wrist * Vector3d(0.1, 0.0, 0.03), q) < tol);
    CHECK(jacobian_error(ex::joint_value(f.chain, "r_elbow_flex_joint"), q) < tol);
    CHECK(jacobian_error(f.tool - f.elbow, q) < tol);
    CHECK(jacobian_error(f.tool + Vector3d(0, 0, 0.2), q) < tol);
    CHECK(jacobian_error(-f.tool, q) < tol);
    CHECK(jacobian_error(ex::dot(f.tool, f.tool_axis), q) < tol);
    CHECK(jacobian_error(ex::cross(f.tool - f.elbow, f.tool_axis), q) < tol);
    CHECK(jacobian_error(ex::norm(f.tool - f.elbow), q) < tol);
    CHECK(jacobian_error(ex::squared_norm(f.tool), q) < tol);
    CHECK(jacobian_error(ex::normalized(f.tool - f.elbow), q) < tol);
    CHECK(jacobian_error(ex::z(f.tool), q) < tol);
    CHECK(jacobian_error(ex::norm(f.tool) * f.tool_axis, q) < tol);
    CHECK(jacobian_error(f.tool_axis * 3.0, q) < tol);
    CHECK(jacobian_error(ex::x(f.tool) * ex::y(f.elbow), q) < tol);
    CHECK(jacobian_error(ex::x(f.tool) / ex::norm(f.elbow), q) < tol);
    CHECK(jacobian_error(ex::sqrt(ex::squared_norm(f.tool)), q) < tol);
    CHECK(jacobian_error(ex::atan2(ex::y(f.tool), ex::x(f.tool)), q) < tol);
    CHECK(jacobian_error(ex::distance(f.tool, edge), q, &f.params) < tol);
    CHECK(jacobian_error(ex::signed_distance_to_plane(f.tool, edge, f.tool_axis), q, &f.params) < tol);
    CHECK(jacobian_error(ex::projection_onto_axis(f.tool, f.elbow, f.tool_axis), q) < tol);
    CHECK(jacobian_error(ex::angle_between(f.tool_axis, Vector3d(0, 0, -1)), q) < tol);
    CHECK(jacobian_error(ex::rotation_error(f.tool_R, parameter(f.goal)), q, &f.params) < 1e-6);
    CHECK(jacobian_error(ex::rotation_error(ex::rotation(f.wrist), f.tool_R), q) < 1e-6);
    CHECK(jacobian_error(f.tool_R * (f.tool - f.elbow), q) < tol);
    CHECK(jacobian_error(ex::axis(f.tool_R, 2), q) < tol);
    CHECK(jacobian_error(parameter(f.gain) * (edge - f.tool), q, &f.params) < tol);
    CHECK(jacobian_error(ex::rows(edge - f.tool, ex::rotation_error(f.tool_R, parameter(f.goal)), ex::norm(f.tool)), q,
                         &f.params) < 1e-6);
  }
}

TEST_CASE("measures give their geometric values", "[expr]") {
  Fixture f;
  ex::Workspace<double, 8> ws(f.chain, &f.params);
  tooluse::Rng rng(4);
  const Eigen::VectorXd q = random_q(f.chain, rng);
  ws.update(q);
  kin::ChainData<double, 8> fk(f.chain);
  kin::forward_kinematics(f.chain, q, fk);
  const Vector3d tool = fk.tip.world_p + fk.tip.world_R * Vector3d(0.05, 0.01, -0.02);
  const Vector3d axis = (fk.tip.world_R * Vector3d(1, 0.2, 0)).normalized();
  const Vector3d edge(0.7, -0.25, 0.75);
  CHECK(ex::evaluate(f.tool, ws).value.isApprox(tool, 1e-12));
  CHECK(ex::evaluate(f.tool_axis, ws).value.isApprox(axis, 1e-12));
  CHECK(ex::evaluate(ex::distance(f.tool, ex::parameter(f.edge)), ws).value[0] == Approx((tool - edge).norm()));
  CHECK(ex::evaluate(ex::signed_distance_to_plane(f.tool, Vector3d(0, 0, 0.7), Vector3d(0, 0, 2)), ws).value[0] ==
        Approx(tool.z() - 0.7));
  const double angle = std::acos(axis.dot(Vector3d(0, 0, -1)));
  CHECK(ex::evaluate(ex::angle_between(f.tool_axis, Vector3d(0, 0, -1)), ws).value[0] == Approx(angle).epsilon(1e-10));
  // rotation error: R_toolᵀ R_goal = exp(e)
  const Eigen::Matrix3d goal = Eigen::AngleAxisd(2.0, Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  const Vector3d e = ex::evaluate(ex::rotation_error(f.tool_R, ex::parameter(f.goal)), ws).value;
  CHECK((Eigen::AngleAxisd(e.norm(), e.normalized()).toRotationMatrix() - fk.tip.world_R.transpose() * goal).norm() < 1e-12);
  // parameters are read at evaluation, not at construction
  f.params.set(f.edge, Vector3d(1, 1, 1));
  CHECK(ex::evaluate(ex::distance(f.tool, ex::parameter(f.edge)), ws).value[0] == Approx((tool - Vector3d(1, 1, 1)).norm()));
}

TEST_CASE("rotation error is exact near zero and near a half turn", "[expr]") {
  Fixture f;
  ex::Workspace<double> ws(f.chain, &f.params);
  tooluse::Rng rng(8);
  const Eigen::VectorXd q = random_q(f.chain, rng);
  ws.update(q);
  const Eigen::Matrix3d R_tool = ex::evaluate(f.tool_R, ws).value;
  for (double angle : {0.0, 1e-9, 1e-5, 0.3, 3.0, M_PI - 1e-7, M_PI}) {
    const Vector3d axis = Vector3d(0.3, -1, 2).normalized();
    f.params.set(f.goal, R_tool * Eigen::AngleAxisd(angle, axis).toRotationMatrix());
    const auto v = ex::evaluate(ex::rotation_error(f.tool_R, ex::parameter(f.goal)), ws);
    CHECK((v.value - angle * axis).norm() < 1e-9);
    CHECK(v.J_value_q.allFinite());
    if (angle < 3.1) CHECK(jacobian_error(ex::rotation_error(f.tool_R, ex::parameter(f.goal)), q, &f.params) < 1e-6);
  }
}

TEST_CASE("let() evaluates a shared sub-expression once and changes nothing else", "[expr]") {
  Fixture f;
  int count = 0;
  const Counted tip{f.tool, &count};
  const auto direct = ex::rows(ex::x(tip), ex::norm(tip - f.elbow), tip);
  const auto shared = ex::let(tip, [&](auto p) { return ex::rows(ex::x(p), ex::norm(p - f.elbow), p); });
  ex::Workspace<double, 8> ws(f.chain);
  tooluse::Rng rng(2);
  ws.update(random_q(f.chain, rng));
  const auto a = ex::evaluate(direct, ws);
  CHECK(count == 3);
  count = 0;
  const auto b = ex::evaluate(shared, ws);
  CHECK(count == 1);
  CHECK(a.value == b.value);
  CHECK(a.J_value_q == b.J_value_q);
  // nested lets see their own bindings
  const auto nested = ex::let(f.tool, [&](auto p) {
    return ex::let(f.elbow, [&](auto e) { return ex::rows(p - e, ex::norm(p)); });
  });
  const auto plain = ex::rows(f.tool - f.elbow, ex::norm(f.tool));
  CHECK(ex::evaluate(nested, ws).value == ex::evaluate(plain, ws).value);
}

TEST_CASE("expressions through ceres::Jet carry the analytic Jacobian as their derivative", "[expr][jet]") {
  using Jet = ceres::Jet<double, 8>;
  Fixture f;
  const auto e = ex::rows(ex::parameter(f.edge) - f.tool, ex::rotation_error(f.tool_R, ex::parameter(f.goal)),
                          ex::angle_between(f.tool_axis, Vector3d(0, 0, -1)), ex::norm(f.tool - f.elbow));
  ex::Workspace<double, 8> ws(f.chain, &f.params);
  ex::Workspace<Jet, 8> wj(f.chain, &f.params);
  tooluse::Rng rng(9);
  for (int t = 0; t < 10; ++t) {
    const Eigen::VectorXd q = random_q(f.chain, rng);
    Eigen::Matrix<Jet, 8, 1> qj;
    for (int i = 0; i < 8; ++i) qj[i] = Jet(q[i], i);
    ws.update(q);
    wj.update(qj);
    const auto v = ex::evaluate(e, ws);
    const auto vj = ex::evaluate(e, wj);
    for (int r = 0; r < decltype(e)::rows; ++r) {
      CHECK(std::abs(vj.value[r].a - v.value[r]) < 1e-12);
      CHECK((vj.value[r].v - v.J_value_q.row(r).transpose()).norm() < 1e-9);
    }
  }
}

TEST_CASE("fixed-size, run-time-sized and type-erased evaluation agree bit for bit", "[expr]") {
  Fixture f;
  const auto e = ex::rows(ex::parameter(f.edge) - f.tool, ex::rotation_error(f.tool_R, ex::parameter(f.goal)));
  ex::Workspace<double, 8> fixed(f.chain, &f.params);
  ex::Workspace<double> dynamic(f.chain, &f.params);
  const ex::AnyExpression<> any(e);
  CHECK(any.rows() == 6);
  Eigen::VectorXd value(6);
  Eigen::MatrixXd J(6, 8);
  tooluse::Rng rng(6);
  for (int t = 0; t < 10; ++t) {
    const Eigen::VectorXd q = random_q(f.chain, rng);
    fixed.update(q);
    dynamic.update(q);
    const auto a = ex::evaluate(e, fixed);
    const auto b = ex::evaluate(e, dynamic);
    any.evaluate(dynamic, value, J);
    CHECK(a.value == b.value);
    CHECK(Eigen::MatrixXd(a.J_value_q) == Eigen::MatrixXd(b.J_value_q));
    CHECK(value == b.value);
    CHECK(J == Eigen::MatrixXd(b.J_value_q));
  }
}

TEST_CASE("setup-time checks name what does not fit", "[expr]") {
  Fixture f;
  const kin::Chain left = kin::Chain::build(pr2(), "base_link", "l_gripper_tool_frame");
  CHECK_THROWS_WITH(ex::world_p(f.chain, "l_gripper_tool_frame"), Catch::Contains("not on the chain"));
  CHECK_THROWS_WITH(ex::check(f.tool, left), Catch::Contains("another chain"));
  CHECK_THROWS_WITH(ex::check(ex::distance(f.tool, ex::parameter(f.edge)), f.chain, nullptr),
                    Catch::Contains("no parameters"));
  CHECK_NOTHROW(ex::check(ex::distance(f.tool, ex::parameter(f.edge)), f.chain, &f.params));
  CHECK_THROWS_WITH(f.params.vector("edge_point"), Catch::Contains("declared twice"));
  CHECK_THROWS_WITH(f.params.set(f.goal, Eigen::Matrix3d::Constant(1.0)), Catch::Contains("not a rotation"));
  CHECK_THROWS_WITH(ex::world_direction(f.chain, "r_gripper_tool_frame", Vector3d::Zero()), Catch::Contains("zero"));
  CHECK_THROWS_WITH(ex::check(ex::component(f.tool, 3), f.chain), Catch::Contains("component(3)"));
  CHECK_THROWS_WITH(ex::AnyExpression<>().check(f.chain, nullptr), Catch::Contains("empty"));
}
