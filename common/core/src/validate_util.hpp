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
// Each of the n components of a vector field, named "<prefix>.<field>[i]" (n <= 3).
inline void require_positive_components(const char* prefix, const char* field, const double* v, int n) {
  static const char* const kIndex[] = {"[0]", "[1]", "[2]"};
  for (int i = 0; i < n && i < 3; ++i)
    if (!std::isfinite(v[i]) || !(v[i] > 0.0)) fail(join(prefix, field) + kIndex[i], v[i], "must be > 0 and finite");
}

}  // namespace tandem::core::detail
