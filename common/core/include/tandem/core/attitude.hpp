#pragma once
/// @file attitude.hpp
/// Attitudes on SO(3) and the geometric attitude controller of Lee, Leok and McClamroch, "Geometric
/// tracking control of a quadrotor UAV on SE(3)", CDC 2010 (eqs. 10-11, 16 there).
///
/// Conventions: R = R_WB maps body to world coordinates; body rates Omega are in the body frame; the
/// thrust acts along the body's third axis b3 = R e3. The world's z is up here (Lee's e3 points down;
/// the attitude loop does not care which way gravity points).
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "tandem/core/types.hpp"

namespace tandem::core {

using Mat3 = Eigen::Matrix3d;

/// hat(a) b = a x b.
Mat3 hat(const Vec3& a);
/// Inverse of hat on skew-symmetric matrices: (m(2,1), m(0,2), m(1,0)).
Vec3 vee(const Mat3& m);

/// Rotation by |phi| about phi / |phi| (Rodrigues; series near 0).
Mat3 so3_exp(const Vec3& phi);
/// The rotation vector of R (angle in [0, pi]); accurate near 0 and near pi.
Vec3 so3_log(const Mat3& r);

/// One Newton-Schulz step towards the nearest rotation: R (3I - R^T R) / 2. Quadratically convergent
/// for R near SO(3); keeps structural zeros (a rotation about y stays one).
Mat3 orthonormalize_step(const Mat3& r);
/// The orthogonal polar factor of a near-rotation (Newton-Schulz to convergence). Precondition:
/// ||R^T R - I|| < 1 and det R > 0.
Mat3 project_to_so3(const Mat3& r);

/// Rotation about the world z axis by yaw_rad.
Mat3 rotation_z(double yaw_rad);

/// The unit quaternion of R_WB, the one of the two with w >= 0 (what the recorder writes and VehicleState3 carries).
Eigen::Quaterniond quaternion_of(const Mat3& r_wb);

/// Attitude error function Psi = 1/2 tr(I - R_d^T R) = 1/4 ||I - R_d^T R||_F^2 (Lee eq. 10), evaluated
/// in the Frobenius form, which keeps its digits when Psi is tiny. In [0, 2].
double attitude_error_psi(const Mat3& r_d, const Mat3& r);

/// The desired attitude of a thrust direction and a yaw reference (Lee, Section III-B): b3d = b3,
/// b2d = b3 x b1c / |b3 x b1c| with b1c = (cos yaw, sin yaw, 0), b1d = b2d x b3d.
/// Precondition: b3 unit and not horizontal along b1c (the tilt guard keeps it within pi/2 - delta).
Mat3 desired_attitude(const Vec3& b3, double yaw_rad);

/// Diagonal attitude gains [N m / rad], [N m s / rad] per body axis (Lee's scalar k_R, k_Omega when all
/// three are equal).
struct AttitudeGains {
  Vec3 k_r_nm{Vec3::Constant(8.81)};
  Vec3 k_omega_nms{Vec3::Constant(2.54)};
};
void validate(const AttitudeGains& g, const char* prefix);

/// What the attitude loop tracks: R_d and its body rates Omega_d (R_d' = R_d hat(Omega_d)) and Omega_d'.
struct AttitudeReference {
  Mat3 r_d{Mat3::Identity()};
  Vec3 omega_d_radps{Vec3::Zero()};
  Vec3 omega_dot_d_radps2{Vec3::Zero()};
};

struct AttitudeErrors {
  Vec3 e_r{Vec3::Zero()};      ///< 1/2 (R_d^T R - R^T R_d)^vee (Lee eq. 10)
  Vec3 e_omega{Vec3::Zero()};  ///< Omega - R^T R_d Omega_d [rad/s] (Lee eq. 11)
};
AttitudeErrors attitude_errors(const Mat3& r, const Vec3& omega_radps, const AttitudeReference& ref);

/// Lee eq. (16): M = -k_R e_R - k_Omega e_Omega + Omega x J Omega - J (hat(Omega) R^T R_d Omega_d
/// - R^T R_d Omega_d'), J = diag(inertia_kgm2). Body torque [N m].
Vec3 geometric_attitude_torque(const Vec3& inertia_kgm2, const AttitudeGains& g, const Mat3& r,
                               const Vec3& omega_radps, const AttitudeReference& ref);

/// Omega_d and Omega_d' of a sampled R_d by backward differences at the period T:
/// Omega_d,k = log(R_d,k-1^T R_d,k)^vee / T, Omega_d',k = (Omega_d,k - Omega_d,k-1) / T
/// (the 3-D form of the planar controller's beta^c', beta^c'').
class AttitudeReferenceDifferentiator {
 public:
  explicit AttitudeReferenceDifferentiator(double period_s = 0.001) : period_s_(period_s) {}
  /// Starts at rest at R_d (Omega_d = Omega_d' = 0: the trim start).
  void reset(const Mat3& r_d);
  /// The reference for the next sample R_d.
  AttitudeReference update(const Mat3& r_d);

 private:
  double period_s_;
  Mat3 r_prev_{Mat3::Identity()};
  Vec3 omega_prev_{Vec3::Zero()};
};

}  // namespace tandem::core
