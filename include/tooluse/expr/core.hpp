#pragma once
// The foundation of constraint expressions: values (value + Jacobian with respect to the chain's
// joints), run-time parameters, the workspace an expression is evaluated in, and the concepts
// that make wrong combinations fail to compile with a message that says what was expected.
//
// An expression is a small value type with
//   using kind = expr::kind::vector / rotation / frame;  static constexpr int rows;
//   template <class Context> Value eval(const Context&) const;   // value and J in one pass
//   void check(const kinematics::Chain&, const Parameters*) const; // setup-time validation
// and composes with others at compile time; nothing is virtual and nothing allocates.
#include <Eigen/Core>
#include <atomic>
#include <concepts>
#include <cstdint>
#include <string>
#include <type_traits>
#include <unordered_map>
#include <vector>

#include "tooluse/core/error.hpp"
#include "tooluse/kinematics/chain.hpp"

namespace tooluse::expr {

/// Largest chain a run-time-sized (Eigen::Dynamic) workspace takes without allocating.
inline constexpr int max_dynamic_dof = 32;

template <int N>
inline constexpr int max_dof = (N == Eigen::Dynamic ? max_dynamic_dof : N);

namespace kind {
struct vector {};    ///< `rows` numbers (1: a scalar, 3: a point or direction)
struct rotation {};  ///< a 3 x 3 rotation; its Jacobian is the angular velocity's
struct frame {};     ///< rotation + position; Jacobian 6 x N (linear rows first)
}  // namespace kind

/// Value and Jacobian of an M-row expression. J_value_q has the chain's N columns.
template <class Scalar, int M, int N>
struct Value {
  using Vector = Eigen::Matrix<Scalar, M, 1>;
  using Jacobian = Eigen::Matrix<Scalar, M, N, (M == 1 && N != 1 ? Eigen::RowMajor : Eigen::ColMajor), M, max_dof<N>>;
  Vector value;
  Jacobian J_value_q;
};

template <class Scalar, int N>
struct RotationValue {
  Eigen::Matrix<Scalar, 3, 3> value;
  Eigen::Matrix<Scalar, 3, N, 0, 3, max_dof<N>> J_omega_q;  ///< angular velocity, world frame
};

template <class Scalar, int N>
struct FrameValue {
  Eigen::Matrix<Scalar, 3, 3> world_R;
  Eigen::Matrix<Scalar, 3, 1> world_p;
  Eigen::Matrix<Scalar, 6, N, 0, 6, max_dof<N>> J_twist_q;  ///< rows 0-2 linear, 3-5 angular
};

/// Named run-time numbers an expression reads at evaluation: features from perception (an edge
/// point, a goal orientation), skill parameters. Slots are declared at setup, values set any time.
class Parameters {
 public:
  struct Slot {
    int offset = -1;
    int size = 0;
  };
  struct ScalarSlot : Slot {};
  struct VectorSlot : Slot {};
  struct RotationSlot : Slot {};  ///< stored as 9 numbers, column-major

  ScalarSlot scalar(const std::string& name, double initial = 0.0) {
    ScalarSlot s;
    static_cast<Slot&>(s) = declare(name, 1);
    values_[s.offset] = initial;
    return s;
  }
  VectorSlot vector(const std::string& name, const Eigen::Vector3d& initial = Eigen::Vector3d::Zero()) {
    VectorSlot s;
    static_cast<Slot&>(s) = declare(name, 3);
    set(s, initial);
    return s;
  }
  RotationSlot rotation(const std::string& name, const Eigen::Matrix3d& initial = Eigen::Matrix3d::Identity()) {
    RotationSlot s;
    static_cast<Slot&>(s) = declare(name, 9);
    set(s, initial);
    return s;
  }

  void set(const ScalarSlot& s, double v) { values_.at(s.offset) = v; }
  void set(const VectorSlot& s, const Eigen::Vector3d& v) { Eigen::Map<Eigen::Vector3d>(&values_.at(s.offset)) = v; }
  void set(const RotationSlot& s, const Eigen::Matrix3d& R) {
    if (!(R.transpose() * R).isIdentity(1e-6) || R.determinant() < 0)
      throw Error("parameter at slot " + std::to_string(s.offset) + " set to a matrix that is not a rotation");
    Eigen::Map<Eigen::Matrix3d>(&values_.at(s.offset)) = R;
  }
  const Slot& slot(const std::string& name) const {
    const auto it = slots_.find(name);
    if (it == slots_.end()) throw Error("no parameter named '" + name + "'");
    return it->second;
  }
  const double* data() const { return values_.data(); }
  int size() const { return static_cast<int>(values_.size()); }
  bool all_finite() const {
    for (double v : values_)
      if (!std::isfinite(v)) return false;
    return true;
  }

 private:
  Slot declare(const std::string& name, int size) {
    if (slots_.count(name)) throw Error("parameter '" + name + "' declared twice");
    Slot s{static_cast<int>(values_.size()), size};
    values_.resize(values_.size() + size, 0.0);
    slots_.emplace(name, s);
    return s;
  }
  std::vector<double> values_;
  std::unordered_map<std::string, Slot> slots_;
};

/// Where expressions are evaluated: the chain, its forward kinematics at the current q (computed
/// once per update and shared by every leaf), and the parameters. Allocated once, reused per tick.
template <class Scalar, int N = Eigen::Dynamic>
class Workspace {
 public:
  using scalar_type = Scalar;
  static constexpr int dof_at_compile_time = N;
  using Q = Eigen::Matrix<Scalar, N, 1, 0, max_dof<N>, 1>;

  explicit Workspace(const kinematics::Chain& chain, const Parameters* parameters = nullptr)
      : chain_(&chain), parameters_(parameters), fk_(chain) {
    if (chain.dof() > max_dof<N>)
      throw Error("chain from '" + chain.root_link() + "' to '" + chain.tip_link() + "' has " +
                  std::to_string(chain.dof()) + " variables; run-time workspaces take at most " +
                  std::to_string(max_dynamic_dof));
    q_.setZero(chain.dof());
    update(q_);
  }

  /// Forward kinematics at q, once for all expressions evaluated until the next update.
  template <class Derived>
  void update(const Eigen::MatrixBase<Derived>& q) {
    q_ = q.template cast<Scalar>();
    kinematics::forward_kinematics(*chain_, q_, fk_);
  }

  const kinematics::Chain& chain() const { return *chain_; }
  const kinematics::ChainData<Scalar, N>& fk() const { return fk_; }
  const Q& q() const { return q_; }
  int dof() const { return chain_->dof(); }
  const Parameters* parameters() const { return parameters_; }
  double parameter(int offset) const { return parameters_->data()[offset]; }
  const Workspace& workspace() const { return *this; }

 private:
  const kinematics::Chain* chain_;
  const Parameters* parameters_;
  kinematics::ChainData<Scalar, N> fk_;
  Q q_;
};

// ---------------------------------------------------------------------------------------------
// Concepts

template <class E>
concept Expression = requires(const E& e, const kinematics::Chain& c, const Parameters* p) {
  typename E::kind;
  { E::rows } -> std::convertible_to<int>;
  e.check(c, p);
};
template <class E>
concept RowsExpression = Expression<E> && std::same_as<typename E::kind, kind::vector>;
template <class E>
concept ScalarExpression = RowsExpression<E> && E::rows == 1;
template <class E>
concept VectorExpression = RowsExpression<E> && E::rows == 3;
template <class E>
concept RotationExpression = Expression<E> && std::same_as<typename E::kind, kind::rotation>;
template <class E>
concept FrameExpression = Expression<E> && std::same_as<typename E::kind, kind::frame>;

/// A context is a workspace, or a workspace with values bound by let().
template <class C>
concept Context = requires(const C& c) {
  typename C::scalar_type;
  { C::dof_at_compile_time } -> std::convertible_to<int>;
  c.workspace();
};

template <class Ctx>
using context_scalar = typename Ctx::scalar_type;
template <class Ctx>
inline constexpr int context_dof = Ctx::dof_at_compile_time;

template <class E, class Ctx>
using value_of_t = decltype(std::declval<const E&>().eval(std::declval<const Ctx&>()));

template <class>
inline constexpr bool always_false = false;

/// Value and J_value_q of an expression at the workspace's current q (call ws.update(q) first).
template <Expression E, Context Ctx>
auto evaluate(const E& expression, const Ctx& context) {
  return expression.eval(context);
}

/// Setup-time check that an expression fits a chain and a parameter set; throws naming the problem.
template <Expression E>
void check(const E& expression, const kinematics::Chain& chain, const Parameters* parameters = nullptr) {
  expression.check(chain, parameters);
}

}  // namespace tooluse::expr
