#pragma once
// The attitude of a 3-D run as one quaternion, for every file that writes it (tool.csv and base.csv's qw..qz,
// run.mcap's messages): the same doubles everywhere.
#include <Eigen/Geometry>

#include "tandem/core/attitude.hpp"

namespace tandem::io::detail {

/// The unit quaternion of R_WB, the one of the two with w >= 0.
inline Eigen::Quaterniond unit_quaternion(const core::Mat3& r_wb) {
  Eigen::Quaterniond q(r_wb);
  q.normalize();
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  return q;
}

}  // namespace tandem::io::detail
