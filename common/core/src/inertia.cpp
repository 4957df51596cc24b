/// @file inertia.cpp
/// The one rule of an inertia (inertia.hpp).
#include "tandem/core/inertia.hpp"

#include "validate_util.hpp"

namespace tandem::core {

void require_inertia(const std::string& key, double inertia_kgm2) {
  detail::require_positive("", key.c_str(), inertia_kgm2);
}

void require_inertia(const std::string& key, const Vec3& inertia_kgm2) {
  detail::require_positive_components("", key.c_str(), inertia_kgm2.data(), 3);
  // Principal moments of a rigid body obey the triangle inequality (J_xx <= J_yy + J_zz, ...).
  static const char* const kIndex[] = {"[0]", "[1]", "[2]"};
  const Vec3& j = inertia_kgm2;
  for (int i = 0; i < 3; ++i)
    if (j[i] > j[(i + 1) % 3] + j[(i + 2) % 3])
      detail::fail(key + kIndex[i], j[i], "must not exceed the sum of the other two principal moments");
}

}  // namespace tandem::core
