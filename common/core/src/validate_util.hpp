#pragma once
// Helpers for the "<path> = <value>: must be ..." messages of every validate().
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace tandem::core::detail {

// At most 6 significant digits: a refused 1e300 is shown as 1e+300, never as 300 digits.
inline std::string fmt_value(double v) {
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

[[noreturn]] inline void fail(const std::string& path, double value, const std::string& rule) {
  throw std::invalid_argument(path + " = " + fmt_value(value) + ": " + rule);
}

inline std::string join(const char* prefix, const char* field) {
  return (prefix && *prefix) ? std::string(prefix) + "." + field : std::string(field);
}

inline void require_positive(const char* prefix, const char* field, double v) {
  if (!std::isfinite(v) || !(v > 0.0)) fail(join(prefix, field), v, "must be > 0 and finite");
}
inline void require_non_negative(const char* prefix, const char* field, double v) {
  if (!std::isfinite(v) || v < 0.0) fail(join(prefix, field), v, "must be >= 0 and finite");
}
inline void require_finite(const char* prefix, const char* field, double v) {
  if (!std::isfinite(v)) fail(join(prefix, field), v, "must be finite");
}

}  // namespace tandem::core::detail
