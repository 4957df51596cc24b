#pragma once
/// @file ehgo.hpp
/// The extended high-gain observer of the paper (Section III-B, eq. 9) as independent three-state chains,
/// shared by the planar controller (x, y, beta) and the 3-D one (x, y, z and three body axes).
///
/// One chain: z1' = z2, z2' = z3 + u, z3' = phi (unknown), measured z1, gains rho_i / eps^i. It is
/// discretised exactly at the control period (zero-order hold on u and the measurement: the matrix
/// exponential of its linear part), so it stays stable for any epsilon > 0.
#include <algorithm>
#include <array>

#include <Eigen/Core>

namespace tandem::core {

struct EhgoParams {
  double epsilon_s{0.01};
  double rho1{3.0};
  double rho2{3.0};
  double rho3{1.0};
  // Saturation of the estimates used by the control law (against peaking). In 3-D the "beta" limits
  // bound the rotational chains of each body axis.
  double max_velocity_error_mps{10.0};
  double max_sigma_mps2{30.0};
  double max_beta_rate_error_radps{20.0};
  double max_sigma_beta_radps2{2000.0};
};

void validate(const EhgoParams& e, const char* prefix);

/// One chain, discretised exactly at the period with u and the measurement held.
class EhgoChannel {
 public:
  EhgoChannel() = default;
  EhgoChannel(const EhgoParams& e, double period_s);
  void reset(double z1, double z2 = 0.0, double z3 = 0.0);
  /// Propagates one period with measurement y and known input u (both held over the period).
  void propagate(double y, double u);
  const Eigen::Vector3d& estimate() const { return z_; }
  const Eigen::Matrix3d& phi() const { return phi_; }

 private:
  Eigen::Matrix3d phi_{Eigen::Matrix3d::Identity()};
  Eigen::Vector3d gamma_y_{Eigen::Vector3d::Zero()};
  Eigen::Vector3d gamma_u_{Eigen::Vector3d::Zero()};
  Eigen::Vector3d z_{Eigen::Vector3d::Zero()};
};

/// N independent chains, one per component of a vector measurement.
template <int N>
class EhgoBank {
 public:
  using Vec = Eigen::Matrix<double, N, 1>;

  EhgoBank() = default;
  EhgoBank(const EhgoParams& e, double period_s) {
    for (EhgoChannel& c : ch_) c = EhgoChannel(e, period_s);
  }
  /// Starts every chain at z1 with z2 = z3 = 0.
  void reset(const Vec& z1) {
    for (int i = 0; i < N; ++i) ch_[i].reset(z1[i]);
  }
  /// Propagates chain i with the measurement y[i] and the known input u[i].
  void propagate(const Vec& y, const Vec& u) {
    for (int i = 0; i < N; ++i) ch_[i].propagate(y[i], u[i]);
  }
  /// Estimate of state `index` (0: z1, 1: z2, 2: z3) of every chain, each clamped to [-limit, limit].
  Vec clamped(int index, double limit) const {
    Vec v;
    for (int i = 0; i < N; ++i) v[i] = std::clamp(ch_[i].estimate()(index), -limit, limit);
    return v;
  }

 private:
  std::array<EhgoChannel, N> ch_{};
};

}  // namespace tandem::core
