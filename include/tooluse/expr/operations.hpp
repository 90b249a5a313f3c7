#pragma once
// Algebra and measures over expressions: + − × on scalars and 3-vectors, dot, cross, norm,
// components, distances, angles, projections, rotations and the rotation error between two
// frames; let() to evaluate a shared sub-expression once; rows() to stack a constraint set.
// Each node computes its value and its Jacobian from its children's in one pass.
#include <cmath>
#include <tuple>
#include <utility>

#include "tooluse/expr/leaves.hpp"

namespace tooluse::expr {

// ---------------------------------------------------------------------------------------------
// Plain numbers and Eigen 3-vectors stand for constants wherever an expression is expected.

template <class T>
concept Number = std::is_arithmetic_v<std::remove_cvref_t<T>>;
template <class T>
concept FixedVector3 = std::is_base_of_v<Eigen::MatrixBase<std::remove_cvref_t<T>>, std::remove_cvref_t<T>> &&
                       std::remove_cvref_t<T>::RowsAtCompileTime == 3 && std::remove_cvref_t<T>::ColsAtCompileTime == 1;

template <class T>
concept ScalarLike = ScalarExpression<T> || Number<T>;
template <class T>
concept VectorLike = VectorExpression<T> || FixedVector3<T>;

template <class T>
  requires(Expression<T> || Number<T> || FixedVector3<T>)
auto as_expression(const T& x) {
  if constexpr (Expression<T>)
    return x;
  else if constexpr (Number<T>)
    return constant(static_cast<double>(x));
  else
    return constant(Eigen::Vector3d(x.template cast<double>()));
}
template <class T>
using expression_t = decltype(as_expression(std::declval<const T&>()));

/// Children and the setup check shared by every node with one or two operands.
template <class A>
struct Unary {
  A a;
  void check(const kinematics::Chain& c, const Parameters* p) const { a.check(c, p); }
};
template <class A, class B>
struct Binary {
  A a;
  B b;
  void check(const kinematics::Chain& c, const Parameters* p) const {
    a.check(c, p);
    b.check(c, p);
  }
};

namespace detail {
template <class S>
Eigen::Matrix<S, 3, 3> skew(const Eigen::Matrix<S, 3, 1>& v) {
  Eigen::Matrix<S, 3, 3> m;
  m << S(0), -v[2], v[1], v[2], S(0), -v[0], -v[1], v[0], S(0);
  return m;
}
}  // namespace detail

// ---------------------------------------------------------------------------------------------
// Element-wise sums and differences, negation, scaling.

template <class A, class B, int Sign>
struct Sum : Binary<A, B> {
  using kind = expr::kind::vector;
  static constexpr int rows = A::rows;
  using Binary<A, B>::a;
  using Binary<A, B>::b;
  template <Context Ctx>
  auto eval(const Ctx& ctx) const {
    auto va = a.eval(ctx);
    const auto vb = b.eval(ctx);
    if constexpr (Sign > 0) {
      va.value += vb.value;
      va.J_value_q += vb.J_value_q;
    } else {
      va.value -= vb.value;
      va.J_value_q -= vb.J_value_q;
    }
    return va;
  }
};

template <class A, class B>
concept SameSizeRows = (RowsExpression<expression_t<A>> && RowsExpression<expression_t<B>> &&
                        expression_t<A>::rows == expression_t<B>::rows) &&
                       (Expression<A> || Expression<B>);

template <class A, class B>
  requires SameSizeRows<A, B>
auto operator+(const A& a, const B& b) {
  return Sum<expression_t<A>, expression_t<B>, 1>{as_expression(a), as_expression(b)};
}
template <class A, class B>
  requires SameSizeRows<A, B>
auto operator-(const A& a, const B& b) {
  return Sum<expression_t<A>, expression_t<B>, -1>{as_expression(a), as_expression(b)};
}

template <class A>
struct Negate : Unary<A> {
  using kind = expr::kind::vector;
  static constexpr int rows = A::rows;
  using Unary<A>::a;
  template <Context Ctx>
  auto eval(const Ctx& ctx) const {
    auto v = a.eval(ctx);
    v.value = -v.value;
    v.J_value_q = -v.J_value_q;
    return v;
  }
};
template <RowsExpression A>
auto operator-(const A& a) {
  return Negate<A>{a};
}

/// s · v for a scalar expression s and an M-row expression v (s · s is a product of scalars).
template <class S, class V>
struct Scale {
  using kind = expr::kind::vector;
  static constexpr int rows = V::rows;
  S s;
  V v;
  template <Context Ctx>
  auto eval(const Ctx& ctx) const {
    const auto vs = s.eval(ctx);
    auto vv = v.eval(ctx);
    // d(s v) = v ds + s dv
    vv.J_value_q = vs.value[0] * vv.J_value_q + vv.value * vs.J_value_q;
    vv.value *= vs.value[0];
    return vv;
  }
  void check(const kinematics::Chain& c, const Parameters* p) const {
    s.check(c, p);
    v.check(c, p);
  }
};
template <class A, class B>
  requires(ScalarLike<A> && (RowsExpression<B> || FixedVector3<B>) && (Expression<A> || Expression<B>))
auto operator*(const A& s, const B& v) {
  return Scale<expression_t<A>, expression_t<B>>{as_expression(s), as_expression(v)};
}
template <class A, class B>
  requires(RowsExpression<A> && !ScalarExpression<A> && ScalarLike<B>)
auto operator*(const A& v, const B& s) {
  return Scale<expression_t<B>, A>{as_expression(s), v};
}
template <class A, class B>
  requires(ScalarExpression<A> && Number<B>)
auto operator*(const A& a, const B& s) {
  return Scale<expression_t<B>, A>{as_expression(s), a};
}

/// a / b for scalar expressions (b away from zero).
template <class A, class B>
struct Quotient : Binary<A, B> {
  using kind = expr::kind::vector;
  static constexpr int rows = A::rows;
  using Binary<A, B>::a;
  using Binary<A, B>::b;
  template <Context Ctx>
  auto eval(const Ctx& ctx) const {
    auto va = a.eval(ctx);
    const auto vb = b.eval(ctx);
    const auto inv = context_scalar<Ctx>(1) / vb.value[0];
    va.value *= inv;
    va.J_value_q = (va.J_value_q - va.value * vb.J_value_q) * inv;
    return va;
  }
};
template <class A, class B>
  requires((RowsExpression<A> || ScalarLike<A>) && ScalarLike<B> && (Expression<A> || Expression<B>))
auto operator/(const A& a, const B& b) {
  return Quotient<expression_t<A>, expression_t<B>>{as_expression(a), as_expression(b)};
}

// ---------------------------------------------------------------------------------------------
// Vector products, norms, components.

template <class A, class B>
struct Dot : Binary<A, B> {
  using kind = expr::kind::vector;
  static constexpr int rows = 1;
  using Binary<A, B>::a;
  using Binary<A, B>::b;
  template <Context Ctx>
  auto eval(const Ctx& ctx) const {
    const auto va = a.eval(ctx);
    const auto vb = b.eval(ctx);
    Value<context_scalar<Ctx>, 1, context_dof<Ctx>> v;
    v.value[0] = va.value.dot(vb.value);
    v.J_value_q = vb.value.transpose() * va.J_value_q + va.value.transpose() * vb.J_value_q;
    return v;
  }
};
template <class A, class B>
  requires(VectorLike<A> && VectorLike<B> && (Expression<A> || Expression<B>))
auto dot(const A& a, const B& b) {
  return Dot<expression_t<A>, expression_t<B>>{as_expression(a), as_expression(b)};
}

template <class A, class B>
struct Cross : Binary<A, B> {
  using kind = expr::kind::vector;
  static constexpr int rows = 3;
  using Binary<A, B>::a;
  using Binary<A, B>::b;
  template <Context Ctx>
  auto eval(const Ctx& ctx) const {
    using S = context_scalar<Ctx>;
    const auto va = a.eval(ctx);
    const auto vb = b.eval(ctx);
    Value<S, 3, context_dof<Ctx>> v;
    v.value = va.value.cross(vb.value);
    // d(a × b) = −[b]× da + [a]× db
    v.J_value_q = detail::skew(va.value) * vb.J_value_q -
                  detail::skew(vb.value) * va.J_value_q;
    return v;
  }
};
template <class A, class B>
  requires(VectorLike<A> && VectorLike<B> && (Expression<A> || Expression<B>))
auto cross(const A& a, const B& b) {
  return Cross<expression_t<A>, expression_t<B>>{as_expression(a), as_expression(b)};
}

/// |a|. At a = 0 the value is 0 and the Jacobian is taken as 0 (the norm has no derivative there).
template <class A>
struct Norm : Unary<A> {
  using kind = expr::kind::vector;
  static constexpr int rows = 1;
  using Unary<A>::a;
  template <Context Ctx>
  auto eval(const Ctx& ctx) const {
    using std::sqrt;
    using S = context_scalar<Ctx>;
    const auto va = a.eval(ctx);
    Value<S, 1, context_dof<Ctx>> v;
    const S n2 = va.value.squaredNorm();
    if (n2 > S(0)) {
      v.value[0] = sqrt(n2);
      v.J_value_q = (va.value.transpose() / v.value[0]) * va.J_value_q;
    } else {
      v.value[0] = S(0);
      v.J_value_q.setZero(1, ctx.workspace().dof());
    }
    return v;
  }
};
template <RowsExpression A>
auto norm(const A& a) {
  return Norm<A>{a};
}
template <RowsExpression A>
auto squared_norm(const A& a) {
  return dot(a, a);
}

/// a / |a| (a away from zero; a zero vector gives a zero value and Jacobian).
template <class A>
struct Normalized : Unary<A> {
  using kind = expr::kind::vector;
  static constexpr int rows = 3;
  using Unary<A>::a;
  template <Context Ctx>
  auto eval(const Ctx& ctx) const {
    using std::sqrt;
    using S = context_scalar<Ctx>;
    auto va = a.eval(ctx);
    const S n2 = va.value.squaredNorm();
    if (!(n2 > S(0))) {
      va.value.setZero();
      va.J_value_q.setZero(3, ctx.workspace().dof());
      return va;
    }
    const S n = sqrt(n2);
    va.value /= n;
    // d(a/|a|) = (I − u uᵀ) da / |a|
    va.J_value_q = (va.J_value_q - va.value * (va.value.transpose() * va.J_value_q)) / n;
    return va;
  }
};
template <VectorExpression A>
auto normalized(const A& a) {
  return Normalized<A>{a};
}

template <class A>
struct Component {
  using kind = expr::kind::vector;
  static constexpr int rows = 1;
  A a;
  int index = 0;
  template <Context Ctx>
  auto eval(const Ctx& ctx) const {
    const auto va = a.eval(ctx);
    Value<context_scalar<Ctx>, 1, context_dof<Ctx>> v;
    v.value[0] = va.value[index];
    v.J_value_q = va.J_value_q.row(index);
    return v;
  }
  void check(const kinematics::Chain& c, const Parameters* p) const {
    if (index < 0 || index >= A::rows)
      throw Error("component(" + std::to_string(index) + ") of a " + std::to_string(A::rows) + "-row expression");
    a.check(c, p);
  }
};
template <RowsExpression A>
auto component(const A& a, int index) {
  return Component<A>{a, index};
}
template <RowsExpression A>
auto x(const A& a) {
  return component(a, 0);
}
template <RowsExpression A>
auto y(const A& a) {
  return component(a, 1);
}
template <RowsExpression A>
auto z(const A& a) {
  return component(a, 2);
}

// ---------------------------------------------------------------------------------------------
// Scalar functions.

template <class Y, class X>
struct Atan2 {
  using kind = expr::kind::vector;
  static constexpr int rows = 1;
  Y y;
  X x;
  template <Context Ctx>
  auto eval(const Ctx& ctx) const {
    using std::atan2;
    using S = context_scalar<Ctx>;
    const auto vy = y.eval(ctx);
    const auto vx = x.eval(ctx);
    Value<S, 1, context_dof<Ctx>> v;
    v.value[0] = atan2(vy.value[0], vx.value[0]);
    const S r2 = vx.value[0] * vx.value[0] + vy.value[0] * vy.value[0];
    if (r2 > S(0))
      v.J_value_q = (vx.value[0] * vy.J_value_q - vy.value[0] * vx.J_value_q) / r2;
    else
      v.J_value_q.setZero(1, ctx.workspace().dof());
    return v;
  }
  void check(const kinematics::Chain& c, const Parameters* p) const {
    y.check(c, p);
    x.check(c, p);
  }
};
template <class Y, class X>
  requires(ScalarLike<Y> && ScalarLike<X> && (Expression<Y> || Expression<X>))
auto atan2(const Y& y, const X& x) {
  return Atan2<expression_t<Y>, expression_t<X>>{as_expression(y), as_expression(x)};
}

/// sqrt(a) for a > 0 (0 and its Jacobian 0 at a ≤ 0).
template <class A>
struct Sqrt : Unary<A> {
  using kind = expr::kind::vector;
  static constexpr int rows = 1;
  using Unary<A>::a;
  template <Context Ctx>
  auto eval(const Ctx& ctx) const {
    using std::sqrt;
    using S = context_scalar<Ctx>;
    auto v = a.eval(ctx);
    if (v.value[0] > S(0)) {
      v.value[0] = sqrt(v.value[0]);
      v.J_value_q /= (S(2) * v.value[0]);
    } else {
      v.value[0] = S(0);
      v.J_value_q.setZero(1, ctx.workspace().dof());
    }
    return v;
  }
};
template <ScalarExpression A>
auto sqrt(const A& a) {
  return Sqrt<A>{a};
}

// ---------------------------------------------------------------------------------------------
// Measures.

/// |a − b|
template <class A, class B>
  requires(VectorLike<A> && VectorLike<B> && (Expression<A> || Expression<B>))
auto distance(const A& a, const B& b) {
  return norm(as_expression(a) - as_expression(b));
}

/// Signed distance of p to the plane through `plane_point` with normal `normal` (any length).
template <class P, class O, class Nrm>
  requires(VectorLike<P> && VectorLike<O> && VectorLike<Nrm>)
auto signed_distance_to_plane(const P& p, const O& plane_point, const Nrm& normal) {
  return dot(as_expression(p) - as_expression(plane_point), normalized(as_expression(normal)));
}

/// Position of p along an axis through `origin` (the axis need not be unit).
template <class P, class O, class Ax>
  requires(VectorLike<P> && VectorLike<O> && VectorLike<Ax>)
auto projection_onto_axis(const P& p, const O& origin, const Ax& axis) {
  return dot(as_expression(p) - as_expression(origin), normalized(as_expression(axis)));
}

/// Angle between two directions in [0, π], by atan2(|a × b|, a · b): accurate at every angle.
template <class A, class B>
  requires(VectorLike<A> && VectorLike<B> && (Expression<A> || Expression<B>))
auto angle_between(const A& a, const B& b) {
  return atan2(norm(cross(as_expression(a), as_expression(b))), dot(as_expression(a), as_expression(b)));
}

// ---------------------------------------------------------------------------------------------
// Rotations and frames.

/// The position part of a frame expression.
template <class F>
struct FramePosition {
  using kind = expr::kind::vector;
  static constexpr int rows = 3;
  F f;
  template <Context Ctx>
  auto eval(const Ctx& ctx) const {
    const auto vf = f.eval(ctx);
    Value<context_scalar<Ctx>, 3, context_dof<Ctx>> v;
    v.value = vf.world_p;
    v.J_value_q = vf.J_twist_q.template topRows<3>();
    return v;
  }
  void check(const kinematics::Chain& c, const Parameters* p) const { f.check(c, p); }
};
template <class F>
struct FrameRotation {
  using kind = expr::kind::rotation;
  static constexpr int rows = 3;
  F f;
  template <Context Ctx>
  auto eval(const Ctx& ctx) const {
    const auto vf = f.eval(ctx);
    RotationValue<context_scalar<Ctx>, context_dof<Ctx>> v;
    v.value = vf.world_R;
    v.J_omega_q = vf.J_twist_q.template bottomRows<3>();
    return v;
  }
  void check(const kinematics::Chain& c, const Parameters* p) const { f.check(c, p); }
};
template <FrameExpression F>
auto position(const F& f) {
  return FramePosition<F>{f};
}
template <FrameExpression F>
auto rotation(const F& f) {
  return FrameRotation<F>{f};
}

/// R v: a direction or offset given in a rotating frame, in world coordinates.
template <class R, class V>
struct Rotate {
  using kind = expr::kind::vector;
  static constexpr int rows = 3;
  R r;
  V v;
  template <Context Ctx>
  auto eval(const Ctx& ctx) const {
    using S = context_scalar<Ctx>;
    const auto vr = r.eval(ctx);
    const auto vv = v.eval(ctx);
    Value<S, 3, context_dof<Ctx>> out;
    out.value = vr.value * vv.value;
    // d(R v) = ω × (R v) + R dv
    out.J_value_q = vr.value * vv.J_value_q - detail::skew(out.value) * vr.J_omega_q;
    return out;
  }
  void check(const kinematics::Chain& c, const Parameters* p) const {
    r.check(c, p);
    v.check(c, p);
  }
};
template <class R, class V>
  requires(RotationExpression<R> && VectorLike<V>)
auto operator*(const R& r, const V& v) {
  return Rotate<R, expression_t<V>>{r, as_expression(v)};
}
/// Column k of a rotation: the frame's x, y or z axis in world coordinates.
template <RotationExpression R>
auto axis(const R& r, int k) {
  Eigen::Vector3d e = Eigen::Vector3d::Zero();
  e[k] = 1.0;
  return r * e;
}

/// The transform of a point by a frame: world_p = world_R · frame_p + world_t.
template <class F, class V>
  requires(FrameExpression<F> && VectorLike<V>)
auto operator*(const F& f, const V& frame_p) {
  return position(f) + rotation(f) * as_expression(frame_p);
}

namespace detail {
/// log(R) as a rotation vector, accurate near 0 and up to π.
template <class S>
Eigen::Matrix<S, 3, 1> rotation_log(const Eigen::Matrix<S, 3, 3>& R) {
  using std::atan2;
  using std::sqrt;
  const Eigen::Matrix<S, 3, 1> w(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1));
  const S s = S(0.5) * w.norm();  // sin θ
  const S c = S(0.5) * (R.trace() - S(1));
  const S theta = atan2(s, c);
  if (s > S(1e-6)) return w * (theta / (S(2) * s));
  if (c > S(0)) return w * S(0.5) * (S(1) + theta * theta / S(6));  // θ → 0
  // θ → π: the axis from the symmetric part, its sign from the skew part
  Eigen::Matrix<S, 3, 3> B = (R + R.transpose()) * S(0.5) - Eigen::Matrix<S, 3, 3>::Identity() * c;
  int k = 0;
  for (int i = 1; i < 3; ++i)
    if (B(i, i) > B(k, k)) k = i;
  Eigen::Matrix<S, 3, 1> axis = B.col(k) / sqrt(B(k, k) * (S(1) - c));
  if (axis.dot(w) < S(0)) axis = -axis;
  return axis * theta;
}
/// The inverse of SO(3)'s right Jacobian at rotation vector e.
template <class S>
Eigen::Matrix<S, 3, 3> right_jacobian_inverse(const Eigen::Matrix<S, 3, 1>& e) {
  using std::cos;
  using std::sin;
  const S t2 = e.squaredNorm();
  const Eigen::Matrix<S, 3, 3> E = skew(e);
  S coefficient;
  if (t2 < S(1e-8)) {
    coefficient = S(1) / S(12) + t2 / S(720);
  } else {
    using std::sqrt;
    const S t = sqrt(t2);
    coefficient = S(1) / t2 - (S(1) + cos(t)) / (S(2) * t * sin(t));
  }
  return Eigen::Matrix<S, 3, 3>::Identity() + S(0.5) * E + coefficient * E * E;
}
}  // namespace detail

/// Rotation vector from frame a to frame b, in a's coordinates: log(R_aᵀ R_b).
/// Its Jacobian is exact: J_r⁻¹(e) R_bᵀ (J_ω_b − J_ω_a); it is singular only at |e| = π.
template <class A, class B>
struct RotationError : Binary<A, B> {
  using kind = expr::kind::vector;
  static constexpr int rows = 3;
  using Binary<A, B>::a;
  using Binary<A, B>::b;
  template <Context Ctx>
  auto eval(const Ctx& ctx) const {
    using S = context_scalar<Ctx>;
    const auto va = a.eval(ctx);
    const auto vb = b.eval(ctx);
    Value<S, 3, context_dof<Ctx>> v;
    const Eigen::Matrix<S, 3, 3> R = va.value.transpose() * vb.value;
    v.value = detail::rotation_log<S>(R);
    v.J_value_q = detail::right_jacobian_inverse<S>(v.value) * vb.value.transpose() * (vb.J_omega_q - va.J_omega_q);
    return v;
  }
};
template <RotationExpression A, RotationExpression B>
auto rotation_error(const A& a, const B& b) {
  return RotationError<A, B>{a, b};
}

// ---------------------------------------------------------------------------------------------
// Stacking rows: the constraint set of a phase, evaluated in one call.

template <class... E>
struct Rows {
  using kind = expr::kind::vector;
  static constexpr int rows = (E::rows + ...);
  std::tuple<E...> parts;
  template <Context Ctx>
  auto eval(const Ctx& ctx) const {
    Value<context_scalar<Ctx>, rows, context_dof<Ctx>> v;
    v.J_value_q.resize(rows, ctx.workspace().dof());
    int row = 0;
    std::apply(
        [&](const auto&... part) {
          (
              [&] {
                const auto vp = part.eval(ctx);
                constexpr int m = std::remove_cvref_t<decltype(part)>::rows;
                v.value.template segment<m>(row) = vp.value;
                v.J_value_q.template middleRows<m>(row) = vp.J_value_q;
                row += m;
              }(),
              ...);
        },
        parts);
    return v;
  }
  void check(const kinematics::Chain& c, const Parameters* p) const {
    std::apply([&](const auto&... part) { (part.check(c, p), ...); }, parts);
  }
};
template <class... E>
  requires(sizeof...(E) > 0 && (RowsExpression<expression_t<E>> && ...))
auto rows(const E&... e) {
  return Rows<expression_t<E>...>{{as_expression(e)...}};
}

// ---------------------------------------------------------------------------------------------
// let(): a sub-expression used several times is evaluated once per evaluation.

template <class Tag, class Parent, class V>
struct LetContext {
  using scalar_type = typename Parent::scalar_type;
  static constexpr int dof_at_compile_time = Parent::dof_at_compile_time;
  const Parent& parent;
  const V& bound_value;
  const auto& workspace() const { return parent.workspace(); }
  template <class T>
  const auto& bound() const {
    if constexpr (std::is_same_v<T, Tag>)
      return bound_value;
    else
      return parent.template bound<T>();
  }
};

/// Stands for the value bound by the let() whose body received it.
template <class Tag, class Kind, int Rows>
struct Bound {
  using kind = Kind;
  static constexpr int rows = Rows;
  template <Context Ctx>
  const auto& eval(const Ctx& ctx) const {
    return ctx.template bound<Tag>();
  }
  void check(const kinematics::Chain&, const Parameters*) const {}
};

template <class E, class Body, class Tag>
struct Let {
  using kind = typename Body::kind;
  static constexpr int rows = Body::rows;
  E bound_expression;
  Body body;
  template <Context Ctx>
  auto eval(const Ctx& ctx) const {
    const auto value = bound_expression.eval(ctx);
    const LetContext<Tag, Ctx, std::remove_cvref_t<decltype(value)>> inner{ctx, value};
    return body.eval(inner);
  }
  void check(const kinematics::Chain& c, const Parameters* p) const {
    bound_expression.check(c, p);
    body.check(c, p);
  }
};

/// let(e, [](auto v) { return ... v ... v ...; }): the body sees `v`, a stand-in for e's value,
/// which is computed once however often the body uses it.
template <Expression E, class F>
auto let(const E& e, F&& make_body) {
  using Tag = std::remove_cvref_t<F>;
  using B = Bound<Tag, typename E::kind, E::rows>;
  auto body = make_body(B{});
  static_assert(Expression<decltype(body)>, "let(): the body must return an expression");
  return Let<E, decltype(body), Tag>{e, body};
}

// ---------------------------------------------------------------------------------------------
// Readable errors for combinations that make no sense.

template <class A, class B>
  requires((Expression<A> || Expression<B>) && !SameSizeRows<A, B>)
void operator+(const A&, const B&) {
  static_assert(always_false<A>, "tooluse::expr: '+' adds two expressions with the same number of rows (scalar + scalar, 3-vector + 3-vector)");
}
template <class A, class B>
  requires((Expression<A> || Expression<B>) && !SameSizeRows<A, B>)
void operator-(const A&, const B&) {
  static_assert(always_false<A>, "tooluse::expr: '-' subtracts two expressions with the same number of rows (scalar - scalar, 3-vector - 3-vector)");
}

}  // namespace tooluse::expr
