#pragma once
// A dense, strictly convex QP solver for the control tick:
//
//   minimise ½ xᵀ H x + gᵀ x   subject to   lower ≤ x ≤ upper,   lower_A ≤ A x ≤ upper_A
//
// with H diagonal and positive. The method is the dual active-set method of Goldfarb and Idnani
// (1983): start from the unconstrained minimum, repeatedly add the most violated constraint,
// dropping active ones whose multiplier would turn negative, keeping J = L⁻ᵀ Q and the triangular
// R of the active normals up to date with Givens rotations. Simple bounds are constraints with a
// unit normal: adding one reads a row of J instead of multiplying by it, and they are never turned
// into rows of A. Two-sided rows are single constraints that act on whichever side is violated;
// rows (and bounds) with equal sides are equalities, added first and never dropped.
//
// Sizes are compile-time template parameters (Eigen::Dynamic for run-time sizes, allocated once
// at construction). solve() never allocates, never throws, and ends in a bounded number of
// iterations with a status; the solution is finite whenever the status is `optimal`.
// A solver remembers its last active set and tries those constraints first in the next solve
// (a warm start): along a trajectory the active set rarely changes between ticks.
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

namespace tooluse::control {

enum class QpStatus : std::uint8_t {
  optimal,          ///< x solves the problem; multipliers satisfy the KKT conditions
  infeasible,       ///< no x satisfies the constraints (proved by an unbounded dual ray)
  iteration_limit,  ///< stopped after QpOptions::max_iterations active-set changes
  bad_input,        ///< NaN or infinite data where numbers are needed, H not positive, lower > upper
};

inline const char* to_string(QpStatus s) {
  switch (s) {
    case QpStatus::optimal: return "optimal";
    case QpStatus::infeasible: return "infeasible";
    case QpStatus::iteration_limit: return "iteration limit";
    case QpStatus::bad_input: return "bad input";
  }
  return "unknown";
}

struct QpOptions {
  double feasibility_tolerance = 1e-9;  ///< allowed violation, relative to the row's norm
  int max_iterations = 0;               ///< active-set changes; 0: 10 · (variables + rows) + 10
  bool warm_start = true;               ///< try the previous solve's active set first
};

template <class Scalar = double, int NV = Eigen::Dynamic, int NC = Eigen::Dynamic>
struct QpProblem {
  using VectorV = Eigen::Matrix<Scalar, NV, 1>;
  using VectorC = Eigen::Matrix<Scalar, NC, 1>;
  using MatrixA = Eigen::Matrix<Scalar, NC, NV, (NV == 1 && NC != 1) ? Eigen::ColMajor : Eigen::RowMajor>;

  explicit QpProblem(int variables = NV, int rows = NC) { resize(variables, rows); }
  void resize(int variables, int rows) {
    const Scalar inf = std::numeric_limits<Scalar>::infinity();
    hessian_diagonal.setOnes(variables);
    gradient.setZero(variables);
    lower.setConstant(variables, -inf);
    upper.setConstant(variables, inf);
    A.setZero(rows, variables);
    lower_A.setConstant(rows, -inf);
    upper_A.setConstant(rows, inf);
  }
  int variables() const { return static_cast<int>(gradient.size()); }
  int rows() const { return static_cast<int>(lower_A.size()); }

  VectorV hessian_diagonal, gradient, lower, upper;
  MatrixA A;  ///< row-major: the solver reads it a row (a constraint normal) at a time
  VectorC lower_A, upper_A;
};

template <class Scalar = double, int NV = Eigen::Dynamic, int NC = Eigen::Dynamic>
struct QpSolution {
  using VectorV = Eigen::Matrix<Scalar, NV, 1>;
  using VectorC = Eigen::Matrix<Scalar, NC, 1>;
  explicit QpSolution(int variables = NV, int rows = NC) {
    x.setZero(variables);
    bound_multipliers.setZero(variables);
    row_multipliers.setZero(rows);
  }
  VectorV x;
  /// H x + g = bound_multipliers + Aᵀ row_multipliers; a positive multiplier means the lower side
  /// is active, a negative one the upper side, zero an inactive constraint.
  VectorV bound_multipliers;
  VectorC row_multipliers;
  Scalar objective = 0;
  int iterations = 0;
  int active_constraints = 0;
  QpStatus status = QpStatus::bad_input;
};

template <class Scalar = double, int NV = Eigen::Dynamic, int NC = Eigen::Dynamic>
class DenseQpSolver {
 public:
  using Problem = QpProblem<Scalar, NV, NC>;
  using Solution = QpSolution<Scalar, NV, NC>;
  static constexpr int max_constraints = (NV == Eigen::Dynamic || NC == Eigen::Dynamic) ? Eigen::Dynamic : NV + NC;

  explicit DenseQpSolver(int variables = NV, int rows = NC, QpOptions options = {}) : options_(options) {
    n_ = variables;
    m_ = rows;
    J_.setZero(n_, n_);
    R_.setZero(n_, n_);
    d_.setZero(n_);
    z_.setZero(n_);
    r_.setZero(n_);
    u_.setZero(n_);
    x_.setZero(n_);
    Ax_.setZero(m_);
    row_norm_.setZero(m_);
    active_.setConstant(n_, -1);
    state_.setZero(n_ + m_);
    previous_active_.setConstant(n_, -1);
    previous_count_ = 0;
    N_.setZero(n_, n_);
    Nh_.setZero(n_, n_);
    G_.setZero(n_, n_);
    b_.setZero(n_);
    h_inv_sqrt_.setZero(n_);
  }

  QpOptions& options() { return options_; }
  const QpOptions& options() const { return options_; }
  /// Forget the previous active set: the next solve starts cold.
  void reset_warm_start() { previous_count_ = 0; }
  int variables() const { return n_; }
  int rows() const { return m_; }

  QpStatus solve(const Problem& p, Solution& out) {
    out.iterations = 0;
    out.status = solve_impl(p, out.iterations);
    if (out.status == QpStatus::optimal) {
      out.x = x_;
      out.bound_multipliers.setZero(n_);
      out.row_multipliers.setZero(m_);
      for (int k = 0; k < q_; ++k) {
        const int id = active_[k] >> 1;
        const Scalar y = (active_[k] & 1) ? -u_[k] : u_[k];
        if (id < n_)
          out.bound_multipliers[id] = y;
        else
          out.row_multipliers[id - n_] = y;
      }
      out.objective = Scalar(0.5) * (x_.cwiseProduct(p.hessian_diagonal)).dot(x_) + p.gradient.dot(x_);
      out.active_constraints = q_;
      previous_count_ = q_;
      for (int k = 0; k < q_; ++k) previous_active_[k] = active_[k];
    } else {
      // Never hand out garbage: a failed solve leaves zeros, and no warm start from it.
      out.x.setZero(n_);
      out.bound_multipliers.setZero(n_);
      out.row_multipliers.setZero(m_);
      out.objective = 0;
      out.active_constraints = 0;
      previous_count_ = 0;
    }
    return out.status;
  }

 private:
  using VectorV = Eigen::Matrix<Scalar, NV, 1>;
  using VectorC = Eigen::Matrix<Scalar, NC, 1>;
  using MatrixVV = Eigen::Matrix<Scalar, NV, NV>;
  using IndexV = Eigen::Matrix<int, NV, 1>;
  using StateVector = Eigen::Matrix<std::int8_t, max_constraints, 1>;

  // Constraint codes: 2·id + side, id < n a bound, id ≥ n row id − n; side 0 lower (normal +a,
  // aᵀx ≥ lower), side 1 upper (normal −a, −aᵀx ≥ −upper).
  enum : std::int8_t { inactive = 0, active = 1, redundant = 2 };

  QpStatus check_input(const Problem& p) const {
    if (p.variables() != n_ || p.rows() != m_ || p.A.rows() != m_ || p.A.cols() != n_) return QpStatus::bad_input;
    for (int i = 0; i < n_; ++i) {
      const Scalar h = p.hessian_diagonal[i];
      if (!(h > Scalar(0)) || !std::isfinite(h) || !std::isfinite(p.gradient[i])) return QpStatus::bad_input;
      if (std::isnan(p.lower[i]) || std::isnan(p.upper[i]) || p.lower[i] > p.upper[i]) return QpStatus::bad_input;
      if (p.lower[i] == std::numeric_limits<Scalar>::infinity() || p.upper[i] == -std::numeric_limits<Scalar>::infinity())
        return QpStatus::bad_input;
    }
    for (int k = 0; k < m_; ++k) {
      if (std::isnan(p.lower_A[k]) || std::isnan(p.upper_A[k]) || p.lower_A[k] > p.upper_A[k]) return QpStatus::bad_input;
      if (p.lower_A[k] == std::numeric_limits<Scalar>::infinity() || p.upper_A[k] == -std::numeric_limits<Scalar>::infinity())
        return QpStatus::bad_input;
    }
    if (!p.A.allFinite()) return QpStatus::bad_input;
    return QpStatus::optimal;
  }

  Scalar lower_of(const Problem& p, int id) const { return id < n_ ? p.lower[id] : p.lower_A[id - n_]; }
  Scalar upper_of(const Problem& p, int id) const { return id < n_ ? p.upper[id] : p.upper_A[id - n_]; }
  Scalar value_of(int id) const { return id < n_ ? x_[id] : Ax_[id - n_]; }
  Scalar norm_of(int id) const { return id < n_ ? Scalar(1) : row_norm_[id - n_]; }
  bool is_equality(const Problem& p, int id) const { return lower_of(p, id) == upper_of(p, id); }

  /// Violation of constraint code c at the current x (> 0: violated), in the constraint's units.
  Scalar violation(const Problem& p, int code) const {
    const int id = code >> 1;
    return (code & 1) ? value_of(id) - upper_of(p, id) : lower_of(p, id) - value_of(id);
  }

  /// d = Jᵀ n for constraint code c: a row of J for a bound, Jᵀ a for a row.
  void compute_d(const Problem& p, int code) {
    const int id = code >> 1;
    if (id < n_)
      d_ = J_.row(id).transpose();
    else
      d_.noalias() = J_.transpose() * p.A.row(id - n_).transpose();
    if (code & 1) d_ = -d_;
  }

  void add_constraint(int code, Scalar multiplier) {
    using std::abs;
    using std::sqrt;
    // Rotate d[q+1:] into d[q] with Givens rotations applied to J's columns.
    for (int j = n_ - 1; j > q_; --j) {
      const Scalar a = d_[j - 1], b = d_[j];
      if (b == Scalar(0)) continue;
      const Scalar rho = (abs(a) > abs(b)) ? abs(a) * sqrt(Scalar(1) + (b / a) * (b / a))
                                           : abs(b) * sqrt(Scalar(1) + (a / b) * (a / b));
      const Scalar c = a / rho, s = b / rho;
      for (int i = 0; i < n_; ++i) {
        const Scalar x0 = J_(i, j - 1), x1 = J_(i, j);
        J_(i, j - 1) = c * x0 + s * x1;
        J_(i, j) = c * x1 - s * x0;
      }
      d_[j - 1] = rho;
      d_[j] = Scalar(0);
    }
    R_.col(q_).head(q_ + 1) = d_.head(q_ + 1);
    active_[q_] = code;
    u_[q_] = multiplier;
    state_[code >> 1] = active;
    ++q_;
  }

  void drop_constraint(int k) {
    using std::abs;
    using std::sqrt;
    state_[active_[k] >> 1] = inactive;
    for (int j = k; j < q_ - 1; ++j) {
      active_[j] = active_[j + 1];
      u_[j] = u_[j + 1];
      R_.col(j).head(j + 2) = R_.col(j + 1).head(j + 2);
    }
    --q_;
    // Columns k.. now have one entry below the diagonal; rotate it away.
    for (int j = k; j < q_; ++j) {
      const Scalar a = R_(j, j), b = R_(j + 1, j);
      if (b == Scalar(0)) continue;
      const Scalar rho = (abs(a) > abs(b)) ? abs(a) * sqrt(Scalar(1) + (b / a) * (b / a))
                                           : abs(b) * sqrt(Scalar(1) + (a / b) * (a / b));
      const Scalar c = a / rho, s = b / rho;
      R_(j, j) = rho;
      R_(j + 1, j) = Scalar(0);
      for (int col = j + 1; col < q_; ++col) {
        const Scalar r0 = R_(j, col), r1 = R_(j + 1, col);
        R_(j, col) = c * r0 + s * r1;
        R_(j + 1, col) = c * r1 - s * r0;
      }
      for (int i = 0; i < n_; ++i) {
        const Scalar x0 = J_(i, j), x1 = J_(i, j + 1);
        J_(i, j) = c * x0 + s * x1;
        J_(i, j + 1) = c * x1 - s * x0;
      }
    }
    R_.col(q_).setZero();
  }

  /// The next constraint to add, or -1 when x is feasible: unfinished equalities first, then a
  /// violated constraint of the previous active set, then the most violated one.
  int choose_constraint(const Problem& p) {
    const Scalar tol = Scalar(options_.feasibility_tolerance);
    for (int id = 0; id < n_ + m_; ++id) {
      if (state_[id] != inactive || !is_equality(p, id)) continue;
      return violation(p, 2 * id) >= Scalar(0) ? 2 * id : 2 * id + 1;  // the side x is beyond
    }
    if (options_.warm_start) {
      for (int k = 0; k < previous_count_; ++k) {
        const int code = previous_active_[k];
        const int id = code >> 1;
        if (id < n_ + m_ && state_[id] == inactive && violation(p, code) > tol * norm_of(id)) return code;
      }
    }
    int best = -1;
    Scalar worst = tol;
    for (int id = 0; id < n_ + m_; ++id) {
      if (state_[id] != inactive) continue;
      const Scalar scale = norm_of(id);
      if (!(scale > Scalar(0))) continue;  // a zero row: feasible or not, nothing to add
      const Scalar lo = violation(p, 2 * id) / scale, hi = violation(p, 2 * id + 1) / scale;
      if (lo > worst) {
        worst = lo;
        best = 2 * id;
      }
      if (hi > worst) {
        worst = hi;
        best = 2 * id + 1;
      }
    }
    return best;
  }

  /// The warm start: if the previous solve's active set is still the right one, the solution is
  /// the minimum on it, x = H⁻¹(N u − g) with (Nᵀ H⁻¹ N) u = b + Nᵀ H⁻¹ g. It is accepted only if
  /// it passes the optimality test itself (multipliers of inequalities ≥ 0, every constraint
  /// met), so a wrong guess costs one small factorisation and falls back to the full method.
  bool solve_on_previous_active_set(const Problem& p) {
    const int q = previous_count_;
    for (int k = 0; k < q; ++k) {
      const int code = previous_active_[k];
      const int id = code >> 1;
      const Scalar side = (code & 1) ? Scalar(-1) : Scalar(1);
      const Scalar bound = (code & 1) ? upper_of(p, id) : lower_of(p, id);
      if (!std::isfinite(bound)) return false;
      if (id < n_) {
        N_.col(k).setZero();
        N_(id, k) = side;
      } else {
        N_.col(k) = side * p.A.row(id - n_).transpose();
      }
      b_[k] = side * bound;
    }
    for (int i = 0; i < n_; ++i) {
      h_inv_sqrt_[i] = Scalar(1) / std::sqrt(p.hessian_diagonal[i]);
      x_[i] = -p.gradient[i] / p.hessian_diagonal[i];
    }
    auto N = N_.leftCols(q);
    auto Nh = Nh_.leftCols(q);
    Nh = h_inv_sqrt_.asDiagonal() * N;
    auto G = G_.topLeftCorner(q, q);
    G.noalias() = Nh.transpose() * Nh;
    auto rhs = u_.head(q);
    rhs = b_.head(q);
    rhs.noalias() -= N.transpose() * x_;
    // Cholesky G = L Lᵀ in place (lower triangle): no allocation at any size
    Scalar smallest = std::numeric_limits<Scalar>::infinity(), largest = 0;
    for (int j = 0; j < q; ++j) {
      const Scalar pivot = G(j, j) - G.row(j).head(j).squaredNorm();
      if (!(pivot > Scalar(0))) return false;
      const Scalar l = std::sqrt(pivot);
      G(j, j) = l;
      smallest = std::min(smallest, l);
      largest = std::max(largest, l);
      for (int i = j + 1; i < q; ++i) G(i, j) = (G(i, j) - G.row(i).head(j).dot(G.row(j).head(j))) / l;
    }
    // reject a nearly singular set: its multipliers would be noise
    if (!(smallest > Scalar(1e-7) * largest)) return false;
    for (int i = 0; i < q; ++i) rhs[i] = (rhs[i] - G.row(i).head(i).dot(rhs.head(i))) / G(i, i);
    for (int i = q - 1; i >= 0; --i) rhs[i] = (rhs[i] - G.col(i).segment(i + 1, q - i - 1).dot(rhs.segment(i + 1, q - i - 1))) / G(i, i);
    for (int k = 0; k < q; ++k) {
      const int id = previous_active_[k] >> 1;
      if (!is_equality(p, id) && u_[k] < Scalar(0)) return false;
    }
    z_.noalias() = Nh * u_.head(q);
    x_ += h_inv_sqrt_.cwiseProduct(z_);
    if (!x_.allFinite()) return false;
    Ax_.noalias() = p.A * x_;
    const Scalar tol = Scalar(options_.feasibility_tolerance);
    for (int i = 0; i < n_; ++i)
      if (p.lower[i] - x_[i] > tol || x_[i] - p.upper[i] > tol) return false;
    for (int k = 0; k < m_; ++k)
      if (p.lower_A[k] - Ax_[k] > tol * row_norm_[k] || Ax_[k] - p.upper_A[k] > tol * row_norm_[k]) return false;
    q_ = q;
    for (int k = 0; k < q; ++k) active_[k] = previous_active_[k];
    return true;
  }

  QpStatus solve_impl(const Problem& p, int& iterations) {
    const QpStatus input = check_input(p);
    if (input != QpStatus::optimal) return input;
    const Scalar inf = std::numeric_limits<Scalar>::infinity();
    const int max_iterations = options_.max_iterations > 0 ? options_.max_iterations : 10 * (n_ + m_) + 10;
    // The unconstrained minimum, J = L⁻ᵀ with H = L Lᵀ diagonal (after the warm attempt below).
    for (int k = 0; k < m_; ++k) row_norm_[k] = p.A.row(k).norm();
    if (options_.warm_start && previous_count_ > 0 && solve_on_previous_active_set(p)) return QpStatus::optimal;
    J_.setZero();
    for (int i = 0; i < n_; ++i) {
      J_(i, i) = Scalar(1) / std::sqrt(p.hessian_diagonal[i]);
      x_[i] = -p.gradient[i] / p.hessian_diagonal[i];
    }
    q_ = 0;
    state_.setZero(n_ + m_);
    for (int k = 0; k < m_; ++k) {
      if (row_norm_[k] == Scalar(0)) {  // a zero row constrains nothing, or cannot be met
        if (p.lower_A[k] > options_.feasibility_tolerance || p.upper_A[k] < -options_.feasibility_tolerance)
          return QpStatus::infeasible;
        state_[n_ + k] = redundant;
      }
    }
    for (int i = 0; i < n_; ++i)  // free variables and free rows never bind
      if (p.lower[i] == -inf && p.upper[i] == inf) state_[i] = redundant;
    for (int k = 0; k < m_; ++k)
      if (p.lower_A[k] == -inf && p.upper_A[k] == inf) state_[n_ + k] = redundant;

    while (true) {
      Ax_.noalias() = p.A * x_;
      const int code = choose_constraint(p);
      if (code < 0) return QpStatus::optimal;
      const int id = code >> 1;
      const bool equality = is_equality(p, id);
      Scalar u_plus = 0;
      while (true) {  // steps until the constraint is added
        if (++iterations > max_iterations) return QpStatus::iteration_limit;
        compute_d(p, code);
        // primal direction z = J₂ d₂, dual direction r = R⁻¹ d₁
        const Scalar d2_squared = d_.tail(n_ - q_).squaredNorm();
        const bool dependent = !(d2_squared > Scalar(1e-20) * d_.squaredNorm());
        if (!dependent) z_.noalias() = J_.rightCols(n_ - q_) * d_.tail(n_ - q_);
        for (int k = q_ - 1; k >= 0; --k) {
          Scalar s = d_[k];
          for (int j = k + 1; j < q_; ++j) s -= R_(k, j) * r_[j];
          r_[k] = s / R_(k, k);
        }
        Scalar t1 = inf;  // the longest dual step before an active multiplier reaches zero
        int blocking = -1;
        for (int k = 0; k < q_; ++k) {
          if (r_[k] > Scalar(0) && !is_equality(p, active_[k] >> 1)) {
            const Scalar t = u_[k] / r_[k];
            if (t < t1) {
              t1 = t;
              blocking = k;
            }
          }
        }
        const Scalar s = violation(p, code);  // > 0 while violated
        if (dependent && equality && std::abs(s) <= Scalar(options_.feasibility_tolerance) * norm_of(id)) {
          state_[id] = redundant;  // an equality implied by the active ones
          break;
        }
        const Scalar t2 = dependent ? inf : (s > Scalar(0) ? s / d2_squared : Scalar(0));
        const Scalar t = std::min(t1, t2);
        if (t == inf) return QpStatus::infeasible;
        if (!dependent) x_ += t * z_;
        for (int k = 0; k < q_; ++k) u_[k] -= t * r_[k];
        u_plus += t;
        if (t == t2) {
          add_constraint(code, u_plus);
          break;
        }
        drop_constraint(blocking);
        if (!dependent) Ax_.noalias() = p.A * x_;
      }
    }
  }

  QpOptions options_;
  int n_ = 0, m_ = 0, q_ = 0;
  MatrixVV J_, R_;
  VectorV d_, z_, r_, u_, x_;
  VectorC Ax_, row_norm_;
  IndexV active_;
  StateVector state_;
  IndexV previous_active_;
  int previous_count_ = 0;
  // warm start workspace
  MatrixVV N_, Nh_, G_;
  VectorV b_, h_inv_sqrt_;
};

}  // namespace tooluse::control
