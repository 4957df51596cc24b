#pragma once
/// @file controller.hpp
/// Tool-UAV tracking controllers of the paper, Section III.
///
/// Both cancel the quasi-static catenary tension T^c (= -catenary force on the vehicle) in the
/// feedback-linearising law (3a, 3b) and track beta^c with (5) / (10b).
/// - StateFeedbackController: (3a), (3b), (5) with sigma = 0 and beta^c', beta^c'' from backward
///   differences at the control period (as in Section V). Uses the true velocity and rate.
/// - EhgoController: the output-feedback law (10) with the extended high-gain observer (9). It uses only
///   the measured position q1, the measured attitude beta and the catenary force (computed from the base
///   position). The observer is discretised exactly at the control period (zero-order hold on its inputs:
///   matrix exponential of its linear part), so it stays stable for any epsilon > 0; estimates used by the
///   control are saturated against peaking.
#include <memory>

#include <Eigen/Core>

#include "tandem/core/controller_kind.hpp"
#include "tandem/core/ehgo.hpp"
#include "tandem/core/trajectory.hpp"
#include "tandem/core/types.hpp"

namespace tandem::core {

struct TrackingGains {
  double k1{4.0};  ///< position stiffness [1/s^2]
  double k2{4.0};  ///< position damping [1/s]
  double k3{400.0};  ///< attitude stiffness [1/s^2]
  double k4{40.0};   ///< attitude damping [1/s]
};

struct ControllerParams {
  double mass_kg{1.5};
  double inertia_kgm2{0.03};
  double g_mps2{9.81};
  double period_s{0.001};
  double max_tilt_rad{1.4};  ///< |beta^c| is clamped below this (pi/2 - delta)
  TrackingGains gains{};
  EhgoParams ehgo{};
};

void validate(const TrackingGains& g, const char* prefix);

/// What one control sample sees. Fields marked (SF) are the true states, used only by state feedback.
struct ControlInput {
  double t_s{0.0};
  Vec2 p_m{Vec2::Zero()};          ///< measured position q1
  double beta_rad{0.0};            ///< measured attitude
  Vec2 v_mps{Vec2::Zero()};        ///< (SF) true velocity
  double omega_radps{0.0};         ///< (SF) true body rate
  Vec2 catenary_tension_n{Vec2::Zero()};  ///< T^c = -(catenary force on this vehicle), paper eq. (2)
  FlatOutput desired{};            ///< q1^d and derivatives at t_s
};

struct ControlOutput {
  double thrust_n{0.0};
  double torque_nm{0.0};
  double beta_c_rad{0.0};
  bool tilt_clamped{false};          ///< |beta^c| hit max_tilt_rad this sample
  Vec2 velocity_error_hat_mps{Vec2::Zero()};  ///< e2 used by the law (true for SF, estimate for EHGO)
  Vec2 sigma_hat_mps2{Vec2::Zero()};          ///< sigma_q used (0 for SF)
  double beta_rate_error_hat_radps{0.0};      ///< beta~2 used
  double sigma_beta_hat_radps2{0.0};          ///< sigma_beta used (beta^c'' for SF)
};

class Controller {
 public:
  virtual ~Controller() = default;
  /// Resets internal state to the first sample `in` (trim start: no transient of the observer).
  virtual void reset(const ControlInput& in) = 0;
  /// One control sample: returns f, tau, beta^c and the estimates it used. Call once per period.
  virtual ControlOutput update(const ControlInput& in) = 0;
  virtual ControllerKind kind() const = 0;
};

/// Commanded thrust vector of (3a)/(10a): M(q1d'' + K1 e1 + K2 e2) + [T^c_x + M s_x, T^c_y + M g + M s_y].
Vec2 commanded_force(const ControllerParams& p, const ControlInput& in, const Vec2& e2, const Vec2& sigma);

/// beta^c = atan2(-F_x, F_y) (ERRATA: atan2(sin, cos)).
double commanded_tilt(const Vec2& force);

class StateFeedbackController final : public Controller {
 public:
  explicit StateFeedbackController(const ControllerParams& p);
  void reset(const ControlInput& in) override;
  ControlOutput update(const ControlInput& in) override;
  ControllerKind kind() const override { return ControllerKind::kStateFeedback; }

 private:
  ControllerParams p_;
  double beta_c_prev_{0.0};
  double beta_c_prev2_{0.0};
};

class EhgoController final : public Controller {
 public:
  explicit EhgoController(const ControllerParams& p);
  void reset(const ControlInput& in) override;
  ControlOutput update(const ControlInput& in) override;
  ControllerKind kind() const override { return ControllerKind::kEhgo; }

 private:
  ControllerParams p_;
  EhgoBank<2> q_;  // x, y
  EhgoChannel beta_;
};

std::unique_ptr<Controller> make_controller(ControllerKind kind, const ControllerParams& p);

}  // namespace tandem::core
