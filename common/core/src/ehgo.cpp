/// @file ehgo.cpp
/// The observer's chains (eq. 9), shared by the planar and the 3-D controllers.
#include "tandem/core/ehgo.hpp"

#include <unsupported/Eigen/MatrixFunctions>

#include "validate_util.hpp"

namespace tandem::core {

void validate(const EhgoParams& e, const char* prefix) {
  detail::require_positive(prefix, "epsilon_s", e.epsilon_s);
  detail::require_positive(prefix, "rho1", e.rho1);
  detail::require_positive(prefix, "rho2", e.rho2);
  detail::require_positive(prefix, "rho3", e.rho3);
  // s^3 + rho1 s^2 + rho2 s + rho3 is Hurwitz iff all rho > 0 and rho1 rho2 > rho3 (Routh-Hurwitz).
  if (!(e.rho1 * e.rho2 > e.rho3)) {
    detail::fail(detail::join(prefix, "rho3"), e.rho3, "must be < rho1 * rho2 for a Hurwitz observer polynomial");
  }
  detail::require_positive(prefix, "max_velocity_error_mps", e.max_velocity_error_mps);
  detail::require_positive(prefix, "max_sigma_mps2", e.max_sigma_mps2);
  detail::require_positive(prefix, "max_beta_rate_error_radps", e.max_beta_rate_error_radps);
  detail::require_positive(prefix, "max_sigma_beta_radps2", e.max_sigma_beta_radps2);
}

// ---------------------------------------------------------------------------------------------------------
// EHGO (9): z' = A z + b u + h (y - z1) = F z + G [y; u], F = A - h c^T, G = [h b].
// Exact zero-order-hold discretisation: exp([[F G]; [0 0]] T) = [[Phi Gamma]; [0 I]].

EhgoChannel::EhgoChannel(const EhgoParams& e, double period_s) {
  Eigen::Matrix<double, 5, 5> m = Eigen::Matrix<double, 5, 5>::Zero();
  const double eps = e.epsilon_s;
  const Eigen::Vector3d h(e.rho1 / eps, e.rho2 / (eps * eps), e.rho3 / (eps * eps * eps));
  m(0, 1) = 1.0;
  m(1, 2) = 1.0;
  m.block<3, 1>(0, 0) -= h;
  m.block<3, 1>(0, 3) = h;
  m(1, 4) = 1.0;
  const Eigen::Matrix<double, 5, 5> ed = (m * period_s).exp();
  phi_ = ed.block<3, 3>(0, 0);
  gamma_y_ = ed.block<3, 1>(0, 3);
  gamma_u_ = ed.block<3, 1>(0, 4);
}

void EhgoChannel::reset(double z1, double z2, double z3) { z_ = Eigen::Vector3d(z1, z2, z3); }

void EhgoChannel::propagate(double y, double u) { z_ = phi_ * z_ + gamma_y_ * y + gamma_u_ * u; }

}  // namespace tandem::core
