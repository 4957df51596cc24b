#include "tandem/core/uav.hpp"

#include <cmath>

#include "validate_util.hpp"

namespace tandem::core {

void validate(const PlanarUavParams& p, const char* prefix) {
  detail::require_positive(prefix, "mass_kg", p.mass_kg);
  detail::require_positive(prefix, "inertia_kgm2", p.inertia_kgm2);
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
  PlanarUavState r;
  r.p_m = s.p_m + h * d.p_m;
  r.v_mps = s.v_mps + h * d.v_mps;
  r.beta_rad = s.beta_rad + h * d.beta_rad;
  r.omega_radps = s.omega_radps + h * d.omega_radps;
  return r;
}
}  // namespace

PlanarUavState step_planar_uav(const PlanarUavParams& p, const PlanarUavState& s, const PlanarUavInput& u,
                               double dt_s) {
  const PlanarUavState k1 = planar_uav_derivative(p, s, u);
  const PlanarUavState k2 = planar_uav_derivative(p, axpy(s, 0.5 * dt_s, k1), u);
  const PlanarUavState k3 = planar_uav_derivative(p, axpy(s, 0.5 * dt_s, k2), u);
  const PlanarUavState k4 = planar_uav_derivative(p, axpy(s, dt_s, k3), u);
  PlanarUavState r;
  const double w = dt_s / 6.0;
  r.p_m = s.p_m + w * (k1.p_m + 2.0 * k2.p_m + 2.0 * k3.p_m + k4.p_m);
  r.v_mps = s.v_mps + w * (k1.v_mps + 2.0 * k2.v_mps + 2.0 * k3.v_mps + k4.v_mps);
  r.beta_rad = s.beta_rad + w * (k1.beta_rad + 2.0 * k2.beta_rad + 2.0 * k3.beta_rad + k4.beta_rad);
  r.omega_radps = s.omega_radps + w * (k1.omega_radps + 2.0 * k2.omega_radps + 2.0 * k3.omega_radps + k4.omega_radps);
  return r;
}

}  // namespace tandem::core
