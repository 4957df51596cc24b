#include "tandem/core/controller.hpp"
#include "tandem/core/controller_kind.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "feedback_force.hpp"
#include "validate_util.hpp"

// make_controller switches on every ControllerKind without a default: a kind listed in controller_kind.hpp
// without its planar controller is a compile error here.
#pragma GCC diagnostic error "-Wswitch"

namespace tandem::core {

const char* to_string(ControllerKind k) {
  const auto i = static_cast<std::size_t>(k);
  return i < kControllerKinds.size() ? kControllerKinds[i].name : "unknown";
}

std::optional<ControllerKind> parse_controller_kind(std::string_view name) {
  for (const ControllerKindEntry& e : kControllerKinds)
    if (name == e.name) return e.kind;
  return std::nullopt;
}

std::string controller_names(std::string_view separator, std::string_view last_separator) {
  std::string out;
  for (std::size_t i = 0; i < kControllerKinds.size(); ++i) {
    if (i > 0) out += i + 1 == kControllerKinds.size() ? last_separator : separator;
    out += kControllerKinds[i].name;
  }
  return out;
}

void validate(const TrackingGains& g, const char* prefix) {
  // Named as the scenario file writes them (the unit is part of the key).
  detail::require_positive(prefix, "k1_per_s2", g.k1);
  detail::require_positive(prefix, "k2_per_s", g.k2);
  detail::require_positive(prefix, "k3_per_s2", g.k3);
  detail::require_positive(prefix, "k4_per_s", g.k4);
}

Vec2 commanded_force(const ControllerParams& p, const ControlInput& in, const Vec2& e2, const Vec2& sigma) {
  const Vec2 e1 = in.desired.p_m - in.p_m;
  return detail::feedback_linearising_force(p.mass_kg, p.g_mps2, p.gains, in.desired.a_mps2, e1, e2,
                                            in.catenary_tension_n, sigma);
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
// EHGO (9, 10): the chains are in ehgo.cpp.

EhgoController::EhgoController(const ControllerParams& p)
    : p_(p), q_(p.ehgo, p.period_s), beta_(p.ehgo, p.period_s) {}

void EhgoController::reset(const ControlInput& in) {
  q_.reset(in.desired.p_m - in.p_m);
  ControlOutput tmp;
  thrust_and_tilt(p_, commanded_force(p_, in, Vec2::Zero(), Vec2::Zero()), tmp);
  beta_.reset(tmp.beta_c_rad - in.beta_rad);
}

ControlOutput EhgoController::update(const ControlInput& in) {
  const EhgoParams& e = p_.ehgo;
  ControlOutput out;
  // 1. beta^c from the current (saturated) estimates, (10a) and the beta^c law.
  out.velocity_error_hat_mps = q_.clamped(1, e.max_velocity_error_mps);
  out.sigma_hat_mps2 = q_.clamped(2, e.max_sigma_mps2);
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
  q_.propagate(e1, Vec2(ux, uy));
  beta_.propagate(bt1, -out.torque_nm / p_.inertia_kgm2);
  return out;
}

std::unique_ptr<Controller> make_controller(ControllerKind kind, const ControllerParams& p) {
  switch (kind) {
    case ControllerKind::kStateFeedback: return std::make_unique<StateFeedbackController>(p);
    case ControllerKind::kEhgo: return std::make_unique<EhgoController>(p);
  }
  throw std::invalid_argument("controller kind " + std::to_string(static_cast<int>(kind)) + ": not one of " +
                              controller_names());
}

}  // namespace tandem::core
