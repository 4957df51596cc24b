#include "tandem/core/uav.hpp"

#include <cmath>

#include "state_arithmetic.hpp"
#include "tandem/core/inertia.hpp"
#include "validate_util.hpp"

namespace tandem::core {

void validate(const PlanarUavParams& p, const char* prefix) {
  detail::require_positive(prefix, "mass_kg", p.mass_kg);
  require_inertia(detail::join(prefix, "inertia_kgm2"), p.inertia_kgm2);
  detail::require_positive(prefix, "g_mps2", p.g_mps2);
}

PlanarUavState planar_uav_derivative(const PlanarUavParams& p, const PlanarUavState& s, const PlanarUavInput& u) {
  PlanarUavState d;
  d.p_m = s.v_mps;
  const double sb = std::sin(s.beta_rad);
  const double cb = std::cos(s.beta_rad);
  d.v_mps.x() = (-u.thrust_n * sb + u.external_force_n.x()) / p.mass_kg;
  d.v_mps.y() = (u.thrust_n * cb + u.external_force_n.y()) / p.mass_kg - p.g_mps2;
  d.beta_rad = s.omega_radps;
  d.omega_radps = u.torque_nm / p.inertia_kgm2;
  return d;
}

namespace {
PlanarUavState axpy(const PlanarUavState& s, double h, const PlanarUavState& d) {
  return detail::axpy_members<&PlanarUavState::p_m, &PlanarUavState::v_mps, &PlanarUavState::beta_rad,
                              &PlanarUavState::omega_radps>(s, h, d);
}
}  // namespace

PlanarUavState step_planar_uav(const PlanarUavParams& p, const PlanarUavState& s, const PlanarUavInput& u,
                               double dt_s) {
  const PlanarUavState k1 = planar_uav_derivative(p, s, u);
  const PlanarUavState k2 = planar_uav_derivative(p, axpy(s, 0.5 * dt_s, k1), u);
  const PlanarUavState k3 = planar_uav_derivative(p, axpy(s, 0.5 * dt_s, k2), u);
  const PlanarUavState k4 = planar_uav_derivative(p, axpy(s, dt_s, k3), u);
  return detail::rk4_combine_members<&PlanarUavState::p_m, &PlanarUavState::v_mps, &PlanarUavState::beta_rad,
                                     &PlanarUavState::omega_radps>(s, dt_s, k1, k2, k3, k4);
}

}  // namespace tandem::core
