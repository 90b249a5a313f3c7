#pragma once
// The constraint controller: each tick turns a phase's constraints into joint velocities.
//
// Variables are the chain's joint velocities plus one slack per soft row. With e(q) a block's
// expression, [lo, hi] the range its value should be in and k its gain (1/s):
//   hard rows   J_e q̇      ∈ [k (lo − e), k (hi − e)]
//   soft rows   J_e q̇ + s  ∈ [k (lo − e), k (hi − e)],   cost ½ w s²
// so a soft row inside its range asks for nothing (a dead band), and outside it asks to close the
// gap at rate k, at most `max_error` of it per second of gain (the norm over the block: for a
// rotation error this is a slerp step towards the goal). Joint velocity limits and the joint
// position limits (lower − q ≤ q̇ ≤ upper − q, gain 1/s) are simple bounds of the QP, not rows.
// The cost is ½ q̇ᵀ W q̇ + Σ ½ w s²: joint weights 0.001 (prismatic 0.01) as in the original.
//
// If the hard rows cannot all hold, the controller solves again with them as soft rows of weight
// `relaxed_hard_weight` and reports ControllerStatus::relaxed. The command is always finite and
// within the velocity limits; if nothing can be solved it is zero and the status says why.
// update() never throws and never allocates.
#include <chrono>
#include <cmath>
#include <limits>
#include <tuple>

#include "tooluse/control/qp.hpp"
#include "tooluse/expr/operations.hpp"

namespace tooluse::control {

/// A block of constraint rows: an expression and the range its value should be in.
template <expr::RowsExpression E>
struct Block {
  static constexpr int rows = E::rows;
  using Vector = Eigen::Matrix<double, rows, 1>;
  E expression;
  Vector lower = Vector::Zero();
  Vector upper = Vector::Zero();
  Vector weight = Vector::Ones();  ///< soft blocks only: the cost of each row's slack
  double gain = 1.0;               ///< 1/s
  double max_error = std::numeric_limits<double>::infinity();  ///< cap on |error| the gain acts on
};

/// e(q) ∈ [lower, upper] exactly (hard).
template <expr::RowsExpression E>
Block<E> hard(const E& e, const typename Block<E>::Vector& lower, const typename Block<E>::Vector& upper,
              double gain = 1.0) {
  Block<E> b{e, lower, upper};
  b.gain = gain;
  return b;
}
/// e(q) ∈ [lower, upper] as far as the weight says (soft).
template <expr::RowsExpression E>
Block<E> soft(const E& e, const typename Block<E>::Vector& lower, const typename Block<E>::Vector& upper,
              double weight, double gain = 1.0, double max_error = std::numeric_limits<double>::infinity()) {
  Block<E> b{e, lower, upper};
  b.weight.setConstant(weight);
  b.gain = gain;
  b.max_error = max_error;
  return b;
}

namespace detail {
template <class Tuple>
struct RowCount;
template <class... B>
struct RowCount<std::tuple<B...>> {
  static constexpr int value = (0 + ... + B::rows);
};
template <int A, int B>
inline constexpr int size_sum = (A == Eigen::Dynamic || B == Eigen::Dynamic) ? Eigen::Dynamic : A + B;
}  // namespace detail

enum class ControllerStatus : std::uint8_t {
  ok,
  relaxed,    ///< the hard rows could not all hold; they were solved as heavy soft rows
  failed,     ///< no solution at all: the command is zero
  bad_input,  ///< q of the wrong size or not finite: the command is zero
};

inline const char* to_string(ControllerStatus s) {
  switch (s) {
    case ControllerStatus::ok: return "ok";
    case ControllerStatus::relaxed: return "relaxed";
    case ControllerStatus::failed: return "failed";
    case ControllerStatus::bad_input: return "bad input";
  }
  return "unknown";
}

struct ControllerOptions {
  double revolute_weight = 0.001;
  double prismatic_weight = 0.01;
  double revolute_velocity_limit = 0.6;    ///< rad/s, capped by the robot's own limit
  double prismatic_velocity_limit = 0.02;  ///< m/s
  double position_limit_gain = 1.0;        ///< 1/s
  double relaxed_hard_weight = 1e4;
  QpOptions qp;
};

template <int N, class HardTuple, class SoftTuple>
class Controller {
 public:
  static constexpr int hard_rows = detail::RowCount<HardTuple>::value;
  static constexpr int soft_rows = detail::RowCount<SoftTuple>::value;
  static constexpr int variables = detail::size_sum<N, soft_rows>;
  static constexpr int qp_rows = hard_rows + soft_rows;
  static constexpr int relaxed_variables = detail::size_sum<variables, hard_rows>;
  using VectorN = Eigen::Matrix<double, N, 1, 0, expr::max_dof<N>, 1>;
  using Qp = DenseQpSolver<double, variables, qp_rows>;
  using RelaxedQp = DenseQpSolver<double, relaxed_variables, qp_rows>;

  struct Input {
    VectorN q;
  };
  struct Output {
    VectorN command;                                ///< joint velocities
    Eigen::Matrix<double, soft_rows, 1> soft_error;  ///< each soft row's distance outside its range
    Eigen::Matrix<double, hard_rows, 1> hard_error;
    ControllerStatus status = ControllerStatus::bad_input;
    QpStatus qp_status = QpStatus::bad_input;
    int qp_iterations = 0;
    double compute_seconds = 0;  ///< the whole update: expressions, filling, solving
  };

  Controller(const kinematics::Chain& chain, const expr::Parameters* parameters, HardTuple hard_blocks,
             SoftTuple soft_blocks, ControllerOptions options = {})
      : chain_(&chain),
        ws_(chain, parameters),
        hard_(std::move(hard_blocks)),
        soft_(std::move(soft_blocks)),
        options_(options),
        n_(chain.dof()),
        problem_(n_ + soft_rows, qp_rows),
        solution_(n_ + soft_rows, qp_rows),
        qp_(n_ + soft_rows, qp_rows, options.qp),
        relaxed_problem_(n_ + soft_rows + hard_rows, qp_rows),
        relaxed_solution_(n_ + soft_rows + hard_rows, qp_rows),
        relaxed_qp_(n_ + soft_rows + hard_rows, qp_rows, options.qp) {
    std::apply([&](const auto&... b) { (check_block(b, parameters), ...); }, hard_);
    std::apply([&](const auto&... b) { (check_block(b, parameters), ...); }, soft_);
    velocity_limit_.resize(n_);
    for (int i = 0; i < n_; ++i) {
      const bool prismatic = chain.variable_types()[i] == kinematics::JointType::prismatic;
      const double cap = prismatic ? options_.prismatic_velocity_limit : options_.revolute_velocity_limit;
      velocity_limit_[i] = std::min(cap, chain.variable_limits()[i].velocity);
      if (!(velocity_limit_[i] > 0)) throw Error("joint '" + chain.variable_names()[i] + "' has no positive velocity limit");
      problem_.hessian_diagonal[i] = prismatic ? options_.prismatic_weight : options_.revolute_weight;
    }
    int row = 0;
    std::apply([&](const auto&... b) { ((set_weights(b, row)), ...); }, soft_);
    relaxed_problem_.hessian_diagonal.head(n_ + soft_rows) = problem_.hessian_diagonal;
    relaxed_problem_.hessian_diagonal.tail(hard_rows).setConstant(options_.relaxed_hard_weight);
  }

  /// One tick. Never throws, never allocates, never emits NaN or a velocity beyond the limits.
  ControllerStatus update(const Input& in, Output& out) {
    const auto start = std::chrono::steady_clock::now();
    out.command.setZero(n_);
    out.qp_iterations = 0;
    if (in.q.size() != n_ || !in.q.allFinite()) {
      out.status = ControllerStatus::bad_input;
      out.compute_seconds = seconds_since(start);
      return out.status;
    }
    ws_.update(in.q);
    fill(in.q, out);
    out.qp_status = qp_.solve(problem_, solution_);
    out.qp_iterations = solution_.iterations;
    if (out.qp_status == QpStatus::optimal && solution_.x.allFinite()) {
      out.command = solution_.x.head(n_);
      out.status = ControllerStatus::ok;
    } else {
      // Relax: the hard rows get slacks of their own, weighted heavily.
      relaxed_problem_.A.leftCols(n_ + soft_rows) = problem_.A;
      relaxed_problem_.A.rightCols(hard_rows).setZero();
      for (int r = 0; r < hard_rows; ++r) relaxed_problem_.A(r, n_ + soft_rows + r) = 1.0;
      relaxed_problem_.lower_A = problem_.lower_A;
      relaxed_problem_.upper_A = problem_.upper_A;
      relaxed_problem_.lower.head(n_ + soft_rows) = problem_.lower;
      relaxed_problem_.upper.head(n_ + soft_rows) = problem_.upper;
      const QpStatus relaxed = relaxed_qp_.solve(relaxed_problem_, relaxed_solution_);
      out.qp_iterations += relaxed_solution_.iterations;
      if (relaxed == QpStatus::optimal && relaxed_solution_.x.allFinite()) {
        out.command = relaxed_solution_.x.head(n_);
        out.status = ControllerStatus::relaxed;
      } else {
        out.status = ControllerStatus::failed;
      }
    }
    // The QP honours the bounds to its tolerance; clamp the last rounding away.
    for (int i = 0; i < n_; ++i)
      out.command[i] = std::clamp(out.command[i], -velocity_limit_[i], velocity_limit_[i]);
    out.compute_seconds = seconds_since(start);
    return out.status;
  }

  const kinematics::Chain& chain() const { return *chain_; }
  const expr::Workspace<double, N>& workspace() const { return ws_; }
  const QpProblem<double, variables, qp_rows>& last_problem() const { return problem_; }
  const VectorN& velocity_limits() const { return velocity_limit_; }
  const HardTuple& hard_blocks() const { return hard_; }
  const SoftTuple& soft_blocks() const { return soft_; }

 private:
  static double seconds_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }

  template <class B>
  void check_block(const B& b, const expr::Parameters* parameters) const {
    expr::check(b.expression, *chain_, parameters);
    if (b.lower.hasNaN() || b.upper.hasNaN()) throw Error("a constraint block has a bound that is not a number");
    if ((b.lower.array() > b.upper.array()).any()) throw Error("a constraint block has lower > upper");
    if (!(b.gain > 0) || !std::isfinite(b.gain)) throw Error("a constraint block has a gain that is not positive");
    if (!(b.max_error > 0)) throw Error("a constraint block has a max_error that is not positive");
    if (!(b.weight.array() > 0).all() || !b.weight.allFinite()) throw Error("a constraint block has a weight that is not positive");
  }

  template <class B>
  void set_weights(const B& b, int& row) {
    for (int r = 0; r < B::rows; ++r) problem_.hessian_diagonal[n_ + row + r] = b.weight[r];
    row += B::rows;
  }

  /// Rows of one block: J in the joint columns, bounds from the value's distance to its range.
  template <class B, class ErrorVector>
  void fill_block(const B& b, int row, bool with_slack, ErrorVector& error) {
    const auto v = expr::evaluate(b.expression, ws_);
    problem_.A.block(row, 0, B::rows, n_) = v.J_value_q;
    Eigen::Matrix<double, B::rows, 1> to_lower = b.lower - v.value, to_upper = b.upper - v.value;
    // the error the gain acts on: the distance outside the range, capped in norm over the block
    Eigen::Matrix<double, B::rows, 1> outside;
    for (int r = 0; r < B::rows; ++r) outside[r] = std::max(to_lower[r], 0.0) + std::min(to_upper[r], 0.0);
    const double n = outside.norm();
    if (n > b.max_error) {
      const double scale = b.max_error / n;
      for (int r = 0; r < B::rows; ++r) {
        // move the range's edges so that the asked-for change is the capped one
        if (to_lower[r] > 0) to_lower[r] *= scale;
        if (to_upper[r] < 0) to_upper[r] *= scale;
        if (to_lower[r] > to_upper[r]) to_lower[r] = to_upper[r];
      }
    }
    problem_.lower_A.template segment<B::rows>(row) = b.gain * to_lower;
    problem_.upper_A.template segment<B::rows>(row) = b.gain * to_upper;
    for (int r = 0; r < B::rows; ++r) error[row - (with_slack ? hard_rows : 0) + r] = std::abs(outside[r]);
    if (with_slack) {
      problem_.A.block(row, n_, B::rows, soft_rows).setZero();
      for (int r = 0; r < B::rows; ++r) problem_.A(row + r, n_ + row - hard_rows + r) = 1.0;
    } else {
      problem_.A.block(row, n_, B::rows, soft_rows).setZero();
    }
  }

  void fill(const VectorN& q, Output& out) {
    for (int i = 0; i < n_; ++i) {
      const auto& l = chain_->variable_limits()[i];
      const double v = velocity_limit_[i];
      double lo = -v, hi = v;
      if (std::isfinite(l.soft_lower)) lo = std::max(lo, options_.position_limit_gain * (l.soft_lower - q[i]));
      if (std::isfinite(l.soft_upper)) hi = std::min(hi, options_.position_limit_gain * (l.soft_upper - q[i]));
      // beyond a limit by more than a tick can mend: back towards it at full speed
      if (lo > hi) lo = hi = (q[i] < l.soft_lower ? v : -v);
      problem_.lower[i] = lo;
      problem_.upper[i] = hi;
    }
    int row = 0;
    std::apply([&](const auto&... b) { ((fill_block(b, row, false, out.hard_error), row += b.rows), ...); }, hard_);
    std::apply([&](const auto&... b) { ((fill_block(b, row, true, out.soft_error), row += b.rows), ...); }, soft_);
  }

  const kinematics::Chain* chain_;
  expr::Workspace<double, N> ws_;
  HardTuple hard_;
  SoftTuple soft_;
  ControllerOptions options_;
  int n_;
  VectorN velocity_limit_;
  QpProblem<double, variables, qp_rows> problem_;
  QpSolution<double, variables, qp_rows> solution_;
  Qp qp_;
  QpProblem<double, relaxed_variables, qp_rows> relaxed_problem_;
  QpSolution<double, relaxed_variables, qp_rows> relaxed_solution_;
  RelaxedQp relaxed_qp_;
};

/// Deduces the controller's type from its blocks.
template <int N, class HardTuple, class SoftTuple>
auto make_controller(const kinematics::Chain& chain, const expr::Parameters* parameters, HardTuple hard_blocks,
                     SoftTuple soft_blocks, ControllerOptions options = {}) {
  return Controller<N, HardTuple, SoftTuple>(chain, parameters, std::move(hard_blocks), std::move(soft_blocks), options);
}

}  // namespace tooluse::control
