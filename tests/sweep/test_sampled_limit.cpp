// The epsilon studies' finding, against an independent model: the sampled closed loop of the EHGO linearised at
// hover. One translational chain (x'' = -g beta for small beta, thrust = M g, no cable) and the attitude chain
// (beta'' = tau / I); each EHGO chain z1' = z2, z2' = z3 + u, z3' = 0 with gains rho_i / eps^i (3, 3, 1),
// discretised exactly with its measurement and input held over the period; per sample, as docs/MODEL.md says:
// beta^c from the current estimates, tau with the measured beta~1, then both observers propagate. This is a
// 10-state linear map built here from the paper's equations (9), (10), not from the controller's code; its
// spectral radius crosses 1 at the epsilon below which the sampled loop is unstable. The nonlinear runs
// (paper.yaml with its cable, 30 s) must diverge a little below that epsilon and stay within the bound above it.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <unsupported/Eigen/MatrixFunctions>

#include "sweep_test_util.hpp"
#include "tandem/io/scenario_yaml.hpp"
#include "tandem/sweep/evaluate.hpp"

using namespace tandem;
using tandem::sweep_test::SweepDir;

namespace {

constexpr double kG = 9.81, kI = 0.03, kK1 = 4, kK2 = 4, kK3 = 400, kK4 = 40;  // paper.yaml

double spectral_radius(double eps, double T) {
  // One EHGO chain over a period: [z; y; u]' = [[A - h c^T, h, b]; 0], exact.
  Eigen::Matrix<double, 5, 5> m = Eigen::Matrix<double, 5, 5>::Zero();
  const Eigen::Vector3d h(3 / eps, 3 / (eps * eps), 1 / (eps * eps * eps));
  m(0, 1) = m(1, 2) = 1;
  m.block<3, 1>(0, 0) -= h;
  m.block<3, 1>(0, 3) = h;
  m(1, 4) = 1;
  const Eigen::Matrix<double, 5, 5> o = (m * T).exp();
  // The plant [x v beta omega] over a period with tau held.
  Eigen::Matrix<double, 5, 5> p = Eigen::Matrix<double, 5, 5>::Zero();
  p(0, 1) = 1, p(1, 2) = -kG, p(2, 3) = 1, p(3, 4) = 1 / kI;
  const Eigen::Matrix<double, 5, 5> pd = (p * T).exp();
  // State [x v beta omega | zx1 zx2 zx3 | zb1 zb2 zb3]; the sample's quantities as rows over it.
  using Row = Eigen::Matrix<double, 1, 10>;
  Row e1 = Row::Zero(), beta_c = Row::Zero(), tau, ux = Row::Zero();
  e1(0) = -1;                                          // e1 = x^d - x, regulation to 0
  beta_c = -kK1 / kG * e1;                             // beta^c = -(k1 e1 + k2 e2^ + sigma^) / g
  beta_c(5) -= kK2 / kG;
  beta_c(6) -= 1 / kG;
  Row bt1 = beta_c;
  bt1(2) -= 1;                                         // beta~1 = beta^c - beta, measured
  tau = kI * kK3 * bt1;                                // tau = I (k3 beta~1 + k4 beta~2^ + sigma_beta^)
  tau(8) += kI * kK4;
  tau(9) += kI;
  ux(2) = kG;                                          // the x chain's known input g beta (e1'' = g beta)
  Eigen::Matrix<double, 10, 10> A = Eigen::Matrix<double, 10, 10>::Zero();
  for (int i = 0; i < 4; ++i) {
    A.block<1, 4>(i, 0) = pd.block<1, 4>(i, 0);
    A.row(i) += pd(i, 4) * tau;
  }
  for (int i = 0; i < 3; ++i) {
    A.block<1, 3>(4 + i, 4) = o.block<1, 3>(i, 0);
    A.row(4 + i) += o(i, 3) * e1 + o(i, 4) * ux;
    A.block<1, 3>(7 + i, 7) = o.block<1, 3>(i, 0);
    A.row(7 + i) += o(i, 3) * bt1 - o(i, 4) / kI * tau;
  }
  return A.eigenvalues().cwiseAbs().maxCoeff();
}

// The smallest epsilon (to 0.1 %) above which the model's loop is stable, by bisection.
double model_limit(double T) {
  double stable = 0.02, unstable = 0.0002;
  EXPECT_LT(spectral_radius(stable, T), 1.0);
  EXPECT_GT(spectral_radius(unstable, T), 1.0);
  while (stable / unstable > 1.001) {
    const double mid = std::sqrt(stable * unstable);
    (spectral_radius(mid, T) < 1.0 ? stable : unstable) = mid;
  }
  return stable;
}

sweep::RunStatus run(const SweepDir& d, double T, double eps) {
  core::Scenario s = io::load_scenario(d.path() / "paper.yaml");
  s.control_period_s = T;
  s.tool.ehgo.epsilon_s = eps;
  const sweep::RunOutcome r = sweep::execute_run_of<core::Planar>(s, sweep::Limits{1.0}, nullptr, {});
  return r.status;
}

}  // namespace

TEST(SampledLimit, RunsDivergeJustBelowTheModelsLimitAndNotAboveIt) {
  SweepDir d(30.0);
  for (const double T : {0.002, 0.001}) {
    const double limit = model_limit(T);
    // Far above forward Euler's eps > T / 2 (the observer alone, exactly discretised, is stable for any eps), and
    // not a fixed multiple of T: 2.2 T at 2 ms, 2.8 T at 1 ms.
    EXPECT_GT(limit, 2.0 * T);
    EXPECT_LT(limit, 3.0 * T);
    EXPECT_EQ(run(d, T, 0.92 * limit), sweep::RunStatus::kDiverged) << "T = " << T << ", model limit " << limit;
    EXPECT_EQ(run(d, T, 1.08 * limit), sweep::RunStatus::kOk) << "T = " << T << ", model limit " << limit;
  }
}
