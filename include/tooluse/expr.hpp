#pragma once
// Constraint expressions: include this for the whole language (leaves, algebra, measures, let,
// rows, the type-erased AnyExpression).
#include "tooluse/expr/any_expression.hpp"
#include "tooluse/expr/core.hpp"
#include "tooluse/expr/leaves.hpp"
#include "tooluse/expr/operations.hpp"
