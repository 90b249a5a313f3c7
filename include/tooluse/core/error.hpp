#pragma once
// Errors of setup functions. Loop functions return a status enum instead and never throw.
#include <stdexcept>
#include <string>

namespace tooluse {

namespace detail {
/// The message on one line: control characters (a newline inside a quoted file name or value)
/// written as escapes, so that an error is always the one line a user reads.
inline std::string one_line(const std::string& text) {
  static constexpr char hex[] = "0123456789abcdef";
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\n') out += "\\n";
    else if (c == '\r') out += "\\r";
    else if (c == '\t') out += "\\t";
    else if (u < 0x20 || u == 0x7f) out += std::string("\\x") + hex[u >> 4] + hex[u & 15];
    else out += c;
  }
  return out;
}
}  // namespace detail

/// Thrown by setup functions (loading, fitting, building models) with a message that names the
/// bad input: which file, which field, which value. The message is one line.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what) : std::runtime_error("tooluse: " + detail::one_line(what)) {}
};

}  // namespace tooluse
