#pragma once
// Errors of setup functions. Loop functions return a status enum instead and never throw.
#include <stdexcept>
#include <string>

namespace tooluse {

/// Thrown by setup functions (loading, fitting, building models) with a message that names the
/// bad input: which file, which field, which value.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what) : std::runtime_error("tooluse: " + what) {}
};

}  // namespace tooluse
