#pragma once
/// @file uav.hpp
/// Planar rigid-body UAV (paper eq. 2):
///   M x'' = -f sin(beta) + F_x,   M y'' = f cos(beta) + F_y - M g,   I beta'' = tau,
/// with F the external force on the body (cable force on this body plus any disturbance force), so that
/// with the paper's tension T = -F_cable this is exactly eq. (2).
#include "tandem/core/types.hpp"

namespace tandem::core {

struct PlanarUavParams {
  double mass_kg{1.5};
  double inertia_kgm2{0.03};
  double g_mps2{9.81};
};

/// Throws std::invalid_argument naming "<prefix>.<field> = <value>: ...".
void validate(const PlanarUavParams& p, const char* prefix);

struct PlanarUavState {
  Vec2 p_m{Vec2::Zero()};
  Vec2 v_mps{Vec2::Zero()};
  double beta_rad{0.0};
  double omega_radps{0.0};
};

/// Inputs held constant over one step.
struct PlanarUavInput {
  double thrust_n{0.0};
  double torque_nm{0.0};
  Vec2 external_force_n{Vec2::Zero()};  ///< world frame, on the body (cable + disturbance)
};

/// Right-hand side of eq. (2): returns (v, a, omega, alpha) packed as a state derivative.
PlanarUavState planar_uav_derivative(const PlanarUavParams& p, const PlanarUavState& s, const PlanarUavInput& u);

/// One classical RK4 step of length dt_s with the inputs held.
PlanarUavState step_planar_uav(const PlanarUavParams& p, const PlanarUavState& s, const PlanarUavInput& u,
                               double dt_s);

}  // namespace tandem::core
