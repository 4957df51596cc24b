#include "tandem/core/controller.hpp"
#include "tandem/core/controller_kind.hpp"

#include <algorithm>
#include <cmath>

#include <unsupported/Eigen/MatrixFunctions>

#include "validate_util.hpp"

namespace tandem::core {

const char* to_string(ControllerKind k) { return k == ControllerKind::kStateFeedback ? "sf" : "ehgo"; }

std::optional<ControllerKind> parse_controller_kind(std::string_view name) {
  for (const ControllerKind k : {ControllerKind::kStateFeedback, ControllerKind::kEhgo})
    if (name == to_string(k)) return k;
  return std::nullopt;
}

void validate(const TrackingGains& g, const char* prefix) {
  // Named as the scenario file writes them (the unit is part of the key).
  detail::require_positive(prefix, "k1_per_s2", g.k1);
  detail::require_positive(prefix, "k2_per_s", g.k2);
  detail::require_positive(prefix, "k3_per_s2", g.k3);
  detail::require_positive(prefix, "k4_per_s", g.k4);
}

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

Vec2 commanded_force(const ControllerParams& p, const ControlInput& in, const Vec2& e2, const Vec2& sigma) {
  const Vec2 e1 = in.desired.p_m - in.p_m;
  Vec2 f = p.mass_kg * (in.desired.a_mps2 + p.gains.k1 * e1 + p.gains.k2 * e2) + in.catenary_tension_n + p.mass_kg * sigma;
  f.y() += p.mass_kg * p.g_mps2;
  return f;
}

double commanded_tilt(const Vec2& force) { return std::atan2(-force.x(), force.y()); }

namespace {
double clamp_abs(double v, double limit) { return std::clamp(v, -limit, limit); }

// f = |F|, beta^c = atan2(-F_x, F_y), the tilt clamped to the admissible range.
void thrust_and_tilt(const ControllerParams& p, const Vec2& force, ControlOutput& out) {
  out.thrust_n = force.norm();
  const double beta_c = commanded_tilt(force);
  out.tilt_clamped = std::abs(beta_c) >= p.max_tilt_rad;
  out.beta_c_rad = clamp_abs(beta_c, p.max_tilt_rad);
}
}  // namespace

// ---------------------------------------------------------------------------------------------------------
// State feedback: (3a), (3b), (5), sigma = 0, beta^c rates by backward differences.

StateFeedbackController::StateFeedbackController(const ControllerParams& p) : p_(p) {}

void StateFeedbackController::reset(const ControlInput& in) {
  const Vec2 e2 = in.desired.v_mps - in.v_mps;
  const double beta_c = std::clamp(commanded_tilt(commanded_force(p_, in, e2, Vec2::Zero())), -p_.max_tilt_rad,
                                   p_.max_tilt_rad);
  beta_c_prev_ = beta_c;
  beta_c_prev2_ = beta_c;
}

ControlOutput StateFeedbackController::update(const ControlInput& in) {
  ControlOutput out;
  const Vec2 e2 = in.desired.v_mps - in.v_mps;
  thrust_and_tilt(p_, commanded_force(p_, in, e2, Vec2::Zero()), out);
  const double T = p_.period_s;
  const double beta_c_dot = (out.beta_c_rad - beta_c_prev_) / T;
  const double beta_c_ddot = (out.beta_c_rad - 2.0 * beta_c_prev_ + beta_c_prev2_) / (T * T);
  beta_c_prev2_ = beta_c_prev_;
  beta_c_prev_ = out.beta_c_rad;
  const double bt1 = out.beta_c_rad - in.beta_rad;
  const double bt2 = beta_c_dot - in.omega_radps;
  out.torque_nm = p_.inertia_kgm2 * (p_.gains.k3 * bt1 + p_.gains.k4 * bt2 + beta_c_ddot);
  out.velocity_error_hat_mps = e2;
  out.beta_rate_error_hat_radps = bt2;
  out.sigma_beta_hat_radps2 = beta_c_ddot;
  return out;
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

EhgoController::EhgoController(const ControllerParams& p)
    : p_(p), x_(p.ehgo, p.period_s), y_(p.ehgo, p.period_s), beta_(p.ehgo, p.period_s) {}

void EhgoController::reset(const ControlInput& in) {
  const Vec2 e1 = in.desired.p_m - in.p_m;
  x_.reset(e1.x());
  y_.reset(e1.y());
  ControlOutput tmp;
  thrust_and_tilt(p_, commanded_force(p_, in, Vec2::Zero(), Vec2::Zero()), tmp);
  beta_.reset(tmp.beta_c_rad - in.beta_rad);
}

ControlOutput EhgoController::update(const ControlInput& in) {
  const EhgoParams& e = p_.ehgo;
  ControlOutput out;
  // 1. beta^c from the current (saturated) estimates, (10a) and the beta^c law.
  out.velocity_error_hat_mps = Vec2(clamp_abs(x_.estimate()(1), e.max_velocity_error_mps),
                                    clamp_abs(y_.estimate()(1), e.max_velocity_error_mps));
  out.sigma_hat_mps2 =
      Vec2(clamp_abs(x_.estimate()(2), e.max_sigma_mps2), clamp_abs(y_.estimate()(2), e.max_sigma_mps2));
  thrust_and_tilt(p_, commanded_force(p_, in, out.velocity_error_hat_mps, out.sigma_hat_mps2), out);
  // 2. tau (10b) with the measured beta~1 and the estimated beta~2, sigma_beta.
  const double bt1 = out.beta_c_rad - in.beta_rad;
  out.beta_rate_error_hat_radps = clamp_abs(beta_.estimate()(1), e.max_beta_rate_error_radps);
  out.sigma_beta_hat_radps2 = clamp_abs(beta_.estimate()(2), e.max_sigma_beta_radps2);
  out.torque_nm =
      p_.inertia_kgm2 * (p_.gains.k3 * bt1 + p_.gains.k4 * out.beta_rate_error_hat_radps + out.sigma_beta_hat_radps2);
  // 3. Propagate the observer with the same inputs, held over the period: g of (8a).
  const Vec2 e1 = in.desired.p_m - in.p_m;
  const double m = p_.mass_kg;
  const double sb = std::sin(in.beta_rad), cb = std::cos(in.beta_rad);
  const double ux = in.desired.a_mps2.x() - (-out.thrust_n * sb - in.catenary_tension_n.x()) / m;
  const double uy = in.desired.a_mps2.y() - (out.thrust_n * cb - in.catenary_tension_n.y() - m * p_.g_mps2) / m;
  x_.propagate(e1.x(), ux);
  y_.propagate(e1.y(), uy);
  beta_.propagate(bt1, -out.torque_nm / p_.inertia_kgm2);
  return out;
}

std::unique_ptr<Controller> make_controller(ControllerKind kind, const ControllerParams& p) {
  if (kind == ControllerKind::kStateFeedback) return std::make_unique<StateFeedbackController>(p);
  return std::make_unique<EhgoController>(p);
}

}  // namespace tandem::core
