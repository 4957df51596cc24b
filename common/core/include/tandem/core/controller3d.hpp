#pragma once
/// @file controller3d.hpp
/// The tool's tracking controllers of the paper (Section III) carried to 3-D (z up).
///
/// Translation, per axis, as in the plane: the desired force is the feedback-linearising law (3a)/(10a)
///   F = M (q1d'' + K1 e1 + K2 e2) + T^c + M sigma + M g e3,
/// cancelling the 3-D catenary tension T^c (= -catenary force on the tool) and the residual sigma. The
/// thrust is f = |F| (3a); the thrust axis b3d = F/|F|, its tilt from the vertical clamped below
/// max_tilt_rad = pi/2 - delta (the 3-D form of |beta^c| < pi/2 - delta), and the yaw reference give the
/// commanded attitude R_d (desired_attitude, Lee et al. 2010).
///
/// Attitude on SO(3), with the paper's gains scaled by the inertia: k_R = K3 J, k_Omega = K4 J.
/// - StateFeedbackController3d: sigma = 0, true velocity and body rates; Lee's geometric law (attitude.hpp)
///   with Omega_d, Omega_d' of R_d from backward differences at the period (as the planar SF's beta^c',
///   beta^c'').
/// - EhgoController3d: measures position and attitude only. Six chains of the paper's observer (ehgo.hpp):
///   three for the position errors e1 (estimating e2 and sigma_x,y,z, input g of (8a)), three for the
///   attitude error z1 = -e_R per body axis (estimating z2 ~ -e_Omega and the rotational disturbance
///   sigma_R, input -J^-1 M), which is (7) with beta~1 -> -e_R. The law is (10b) per body axis:
///   M = J (K3 z1 + K4 z2^ + sigma_R^). The order per sample is the planar one: R_d from the current
///   (saturated) estimates, then M with the measured z1, then the observer with those same inputs.
#include <memory>

#include "tandem/core/attitude.hpp"
#include "tandem/core/controller.hpp"
#include "tandem/core/ehgo.hpp"
#include "tandem/core/trajectory.hpp"
#include "tandem/core/types.hpp"

namespace tandem::core {

struct Controller3dParams {
  double mass_kg{1.5};
  Vec3 inertia_kgm2{0.03, 0.03, 0.05};  ///< principal moments, body axes
  double g_mps2{9.81};
  double period_s{0.001};
  double max_tilt_rad{1.37};  ///< tilt of the thrust axis from the vertical is clamped below this
  TrackingGains gains{};      ///< K1, K2 (position, each axis); K3, K4 (attitude, scaled by J)
  EhgoParams ehgo{};
};

/// Throws std::invalid_argument naming "<prefix>.<field> = <value>: ...".
void validate(const Controller3dParams& p, const char* prefix);

/// k_R = K3 J, k_Omega = K4 J.
AttitudeGains attitude_gains(const Controller3dParams& p);

/// What one control sample sees. Fields marked (SF) are true states, used only by state feedback.
struct ControlInput3 {
  double t_s{0.0};
  Vec3 p_m{Vec3::Zero()};           ///< measured position
  Mat3 r_wb{Mat3::Identity()};      ///< measured attitude
  Vec3 v_mps{Vec3::Zero()};         ///< (SF) true velocity
  Vec3 omega_radps{Vec3::Zero()};   ///< (SF) true body rates
  Vec3 catenary_tension_n{Vec3::Zero()};  ///< T^c = -(catenary force on this vehicle)
  FlatOutput3 desired{};            ///< q1^d and derivatives at t_s
  double yaw_rad{0.0};              ///< yaw reference: b1c = (cos, sin, 0)
};

struct ControlOutput3 {
  double thrust_n{0.0};
  Vec3 torque_nm{Vec3::Zero()};
  Vec3 force_n{Vec3::Zero()};       ///< the desired force F (before the tilt clamp)
  AttitudeReference reference{};    ///< R_d and its backward-difference rates
  bool tilt_clamped{false};         ///< the tilt of F reached max_tilt_rad this sample
  Vec3 velocity_error_hat_mps{Vec3::Zero()};  ///< e2 used by the law (true for SF)
  Vec3 sigma_hat_mps2{Vec3::Zero()};          ///< sigma used (0 for SF)
  Vec3 attitude_error{Vec3::Zero()};          ///< e_R (measured)
  Vec3 rate_error_hat_radps{Vec3::Zero()};    ///< e_Omega used (SF: true; EHGO: -z2^)
  Vec3 sigma_rot_hat_radps2{Vec3::Zero()};    ///< EHGO: sigma_R^ used (SF: 0)
  Vec3 omega_hat_radps{Vec3::Zero()};         ///< body rates (SF: true; EHGO: R^T R_d Omega_d - z2^)
};

/// F of (3a)/(10a) in 3-D for the given e2 and sigma.
Vec3 commanded_force(const Controller3dParams& p, const ControlInput3& in, const Vec3& e2, const Vec3& sigma);

/// Tilt of a force from the vertical: atan2(|F_xy|, F_z), in [0, pi].
double tilt_from_vertical(const Vec3& force);

/// The thrust axis of F: F/|F| when its tilt is below max_tilt_rad, else the axis at max_tilt_rad in the
/// same vertical plane (F straight down: tilted towards +x). |F| = 0 gives e3.
struct ThrustAxis {
  Vec3 b3{Vec3::UnitZ()};
  bool clamped{false};
};
ThrustAxis thrust_axis(const Vec3& force, double max_tilt_rad);

class Controller3d {
 public:
  virtual ~Controller3d() = default;
  /// Resets to the first sample `in` (trim start: R_d at rest, observer without transient).
  virtual void reset(const ControlInput3& in) = 0;
  /// One control sample. Call once per period.
  virtual ControlOutput3 update(const ControlInput3& in) = 0;
  virtual ControllerKind kind() const = 0;
};

class StateFeedbackController3d final : public Controller3d {
 public:
  explicit StateFeedbackController3d(const Controller3dParams& p);
  void reset(const ControlInput3& in) override;
  ControlOutput3 update(const ControlInput3& in) override;
  ControllerKind kind() const override { return ControllerKind::kStateFeedback; }

 private:
  Controller3dParams p_;
  AttitudeGains gains_;
  AttitudeReferenceDifferentiator diff_;
};

class EhgoController3d final : public Controller3d {
 public:
  explicit EhgoController3d(const Controller3dParams& p);
  void reset(const ControlInput3& in) override;
  ControlOutput3 update(const ControlInput3& in) override;
  ControllerKind kind() const override { return ControllerKind::kEhgo; }

 private:
  Controller3dParams p_;
  AttitudeReferenceDifferentiator diff_;
  EhgoBank<3> q_;  // position errors x, y, z
  EhgoBank<3> r_;  // attitude errors, body axes
};

std::unique_ptr<Controller3d> make_controller3d(ControllerKind kind, const Controller3dParams& p);

/// The commanded attitude of a force and a yaw: desired_attitude(thrust_axis(F).b3, yaw).
Mat3 commanded_attitude(const Vec3& force, double yaw_rad, double max_tilt_rad, bool* clamped = nullptr);

}  // namespace tandem::core
