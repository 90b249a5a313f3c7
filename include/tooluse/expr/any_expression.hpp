#pragma once
// A type-erased constraint expression, for constraints chosen at run time (read from a config
// file, assembled by a tool). Compiled skills never go through it and lose nothing.
#include <memory>
#include <utility>

#include "tooluse/expr/core.hpp"

namespace tooluse::expr {

/// Any rows-expression (scalar, 3-vector, stacked rows) behind one virtual call per evaluation.
template <int N = Eigen::Dynamic>
class AnyExpression {
 public:
  using Workspace = expr::Workspace<double, N>;

  AnyExpression() = default;
  template <RowsExpression E>
  explicit AnyExpression(E expression) : model_(std::make_shared<Model<E>>(std::move(expression))) {}

  bool empty() const { return !model_; }
  int rows() const { return model_ ? model_->rows() : 0; }

  /// Writes rows() values and the rows() x dof Jacobian. No allocation; sizes must match.
  void evaluate(const Workspace& ws, Eigen::Ref<Eigen::VectorXd> value, Eigen::Ref<Eigen::MatrixXd> J_value_q) const {
    model_->evaluate(ws, value, J_value_q);
  }
  void check(const kinematics::Chain& chain, const Parameters* parameters) const {
    if (!model_) throw Error("an empty AnyExpression was used as a constraint");
    model_->check(chain, parameters);
  }

 private:
  struct Concept {
    virtual ~Concept() = default;
    virtual int rows() const = 0;
    virtual void evaluate(const Workspace&, Eigen::Ref<Eigen::VectorXd>, Eigen::Ref<Eigen::MatrixXd>) const = 0;
    virtual void check(const kinematics::Chain&, const Parameters*) const = 0;
  };
  template <class E>
  struct Model final : Concept {
    explicit Model(E e) : expression(std::move(e)) {}
    int rows() const override { return E::rows; }
    void evaluate(const Workspace& ws, Eigen::Ref<Eigen::VectorXd> value, Eigen::Ref<Eigen::MatrixXd> J) const override {
      const auto v = expression.eval(ws);
      value = v.value;
      J = v.J_value_q;
    }
    void check(const kinematics::Chain& c, const Parameters* p) const override { expression.check(c, p); }
    E expression;
  };
  std::shared_ptr<const Concept> model_;  // immutable, so copies may share it
};

}  // namespace tooluse::expr
