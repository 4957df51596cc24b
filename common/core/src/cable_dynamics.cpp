/// @file cable_dynamics.cpp
/// Dynamics of the lumped-mass cable: LumpedMassCableT, its RK4 sub-stepping and their stability bound.
/// One template for the planar (Vec2) and the 3-D (Vec3) chain. Every vector operation is written
/// component-wise alike for both, so that a 3-D chain with zero y components performs, component by
/// component, exactly the planar operations: x*x + 0*0 + z*z is x*x + z*z to the last bit.
#include "tandem/core/cable.hpp"

#include "cable_internal.hpp"
#include "validate_util.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace tandem::core {

namespace {

using cable_detail::finite;

// Explicit RK4 is stable for h |lambda| up to ~2.62 anywhere in the left half plane (2.83 on the
// imaginary axis, 2.79 on the negative real axis); 0.8 * 2.8 keeps a margin over the worst direction.
constexpr double kRk4StableHOmega = 0.8 * 2.8;

// Gravity (or one half-node's weight) as a vector along the up component.
template <class V>
V up_vector(double value) {
  V g = V::Zero();
  g[V::RowsAtCompileTime - 1] = value;
  return g;
}

}  // namespace

double cable_rk4_max_substep_s(const CableParams& p) {
  // The same arithmetic as the constructor's link constants, so that validation predicts the sub-steps
  // the cable will take exactly.
  const double rest_len_m = p.length_m / p.segments;
  const double node_mass_kg = p.lambda_kgpm * rest_len_m;
  const double k_npm = p.axial_stiffness_n / rest_len_m;
  const double omega_max = 2.0 * std::sqrt(k_npm / node_mass_kg);
  // Highest axial mode has damping ratio 2 zeta (stiffness-proportional damping); overdamped, its
  // fast real eigenvalue grows as omega (2 zeta + sqrt(4 zeta^2 - 1)).
  const double z2 = 2.0 * p.damping_ratio;
  const double lam = omega_max * (z2 > 1.0 ? z2 + std::sqrt(z2 * z2 - 1.0) : 1.0);
  return kRk4StableHOmega / lam;
}

template <class V>
LumpedMassCableT<V>::LumpedMassCableT(const CableParams& params) : p_(params) {
  validate(p_);
  if (!std::isfinite(p_.axial_stiffness_n)) {
    detail::fail("cable.axial_stiffness_n", p_.axial_stiffness_n,
                 "must be finite for the dynamics (inextensible links are statics-only)");
  }
  const int n = p_.segments;
  rest_len_m_ = p_.length_m / n;
  node_mass_kg_ = p_.lambda_kgpm * rest_len_m_;
  k_npm_ = p_.axial_stiffness_n / rest_len_m_;
  c_nspm_ = 2.0 * p_.damping_ratio * std::sqrt(k_npm_ * node_mass_kg_);
  h_max_s_ = cable_rk4_max_substep_s(p_);

  pos_.assign(n + 1, V::Zero());
  vel_.assign(n + 1, V::Zero());
  // Until init_static: hanging straight down from the origin, at rest length.
  for (int i = 0; i <= n; ++i) pos_[i] = up_vector<V>(-rest_len_m_ * i);
  x_work_.assign(n + 1, V::Zero());
  v_work_.assign(n + 1, V::Zero());
  x_stage_.assign(n + 1, V::Zero());
  v_stage_.assign(n + 1, V::Zero());
  acc_.assign(n + 1, V::Zero());
  sum_x_.assign(n + 1, V::Zero());
  sum_v_.assign(n + 1, V::Zero());
}

template <class V>
CableStatus LumpedMassCableT<V>::init_static(const V& p_base_m, const V& p_tool_m) {
  const CableStaticsT<V> st = solve_cable_statics(p_, p_base_m, p_tool_m);
  if (st.status == CableStatus::kInvalidInput) return st.status;
  for (std::size_t i = 0; i < pos_.size(); ++i) {
    pos_[i] = st.nodes_m[i];
    vel_[i].setZero();
  }
  return st.status;
}

// Force of link (a -> b) on node a (node b gets the opposite): tension-only spring-damper.
template <class V>
inline V LumpedMassCableT<V>::link_force(const V& xa, const V& xb, const V& va, const V& vb) const {
  const V d = xb - xa;
  const double l2 = d.squaredNorm();
  if (!(l2 > rest_len_m_ * rest_len_m_)) return V::Zero();
  const double inv_l = 1.0 / std::sqrt(l2);
  // T / l = k (1 - l0/l) + c (d . dv) / l^2
  const double t_over_l = k_npm_ * (1.0 - rest_len_m_ * inv_l) + c_nspm_ * d.dot(vb - va) * inv_l * inv_l;
  if (!(t_over_l > 0.0)) return V::Zero();
  return t_over_l * d;
}

template <class V>
CableOutputT<V> LumpedMassCableT<V>::forces(const Ends& ends) const {
  Output out;
  if (!finite(ends.p_base_m) || !finite(ends.v_base_mps) || !finite(ends.p_tool_m) ||
      !finite(ends.v_tool_mps)) {
    out.status = CableStatus::kInvalidInput;
    return out;
  }
  const int n = p_.segments;
  const V half_weight = up_vector<V>(-0.5 * node_mass_kg_ * p_.g_mps2);
  if (n == 1) {
    const V f = link_force(ends.p_base_m, ends.p_tool_m, ends.v_base_mps, ends.v_tool_mps);
    out.force_on_base_n = f + half_weight;
    out.force_on_tool_n = -f + half_weight;
    return out;
  }
  out.force_on_base_n = link_force(ends.p_base_m, pos_[1], ends.v_base_mps, vel_[1]) + half_weight;
  out.force_on_tool_n = -link_force(pos_[n - 1], ends.p_tool_m, vel_[n - 1], ends.v_tool_mps) + half_weight;
  return out;
}

template <class V>
void LumpedMassCableT<V>::accelerations(const V* x, const V* v, V* a) const {
  const int n = p_.segments;
  const double inv_m = 1.0 / node_mass_kg_;
  const V gvec = up_vector<V>(-p_.g_mps2);
  V f_prev = link_force(x[0], x[1], v[0], v[1]);
  for (int j = 1; j < n; ++j) {
    const V f = link_force(x[j], x[j + 1], v[j], v[j + 1]);
    a[j] = (f - f_prev) * inv_m + gvec;
    f_prev = f;
  }
}

template <class V>
int LumpedMassCableT<V>::substeps(double dt_s) const {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) return 1;
  const double m = std::ceil(dt_s / h_max_s_);
  if (!(m < static_cast<double>(std::numeric_limits<int>::max()))) return std::numeric_limits<int>::max();
  return std::max(1, static_cast<int>(m));
}

template <class V>
CableOutputT<V> LumpedMassCableT<V>::step(const Ends& ends, double dt_s) {
  Output out = forces(ends);
  if (out.status != CableStatus::kOk) return out;
  if (!(dt_s >= 0.0) || !std::isfinite(dt_s)) {
    out.status = CableStatus::kInvalidInput;
    out.force_on_base_n.setZero();
    out.force_on_tool_n.setZero();
    return out;
  }
  const int n = p_.segments;
  if (dt_s == 0.0) return out;

  const int m = substeps(dt_s);
  const double h = dt_s / m;
  const double h2 = 0.5 * h;
  const double h6 = h / 6.0;
  V* x = x_work_.data();
  V* v = v_work_.data();
  V* xs = x_stage_.data();
  V* vs = v_stage_.data();
  V* a = acc_.data();
  V* sx = sum_x_.data();
  V* sv = sum_v_.data();
  for (int j = 0; j <= n; ++j) {
    x[j] = pos_[j];
    v[j] = vel_[j];
  }
  // End velocities are constant over the step; positions follow p + v t.
  v[0] = vs[0] = ends.v_base_mps;
  v[n] = vs[n] = ends.v_tool_mps;

  for (int s = 0; s < m; ++s) {
    const double t = s * h;
    const V pb0 = ends.p_base_m + ends.v_base_mps * t;
    const V pt0 = ends.p_tool_m + ends.v_tool_mps * t;
    const V pbm = ends.p_base_m + ends.v_base_mps * (t + h2);
    const V ptm = ends.p_tool_m + ends.v_tool_mps * (t + h2);
    const V pb1 = ends.p_base_m + ends.v_base_mps * (t + h);
    const V pt1 = ends.p_tool_m + ends.v_tool_mps * (t + h);

    // Stage 1
    x[0] = pb0;
    x[n] = pt0;
    accelerations(x, v, a);
    for (int j = 1; j < n; ++j) {
      sx[j] = v[j];
      sv[j] = a[j];
      xs[j] = x[j] + h2 * v[j];
      vs[j] = v[j] + h2 * a[j];
    }
    // Stage 2
    xs[0] = pbm;
    xs[n] = ptm;
    accelerations(xs, vs, a);
    for (int j = 1; j < n; ++j) {
      sx[j] += 2.0 * vs[j];
      sv[j] += 2.0 * a[j];
      const V vk = vs[j];
      xs[j] = x[j] + h2 * vk;
      vs[j] = v[j] + h2 * a[j];
    }
    // Stage 3
    accelerations(xs, vs, a);
    for (int j = 1; j < n; ++j) {
      sx[j] += 2.0 * vs[j];
      sv[j] += 2.0 * a[j];
      const V vk = vs[j];
      xs[j] = x[j] + h * vk;
      vs[j] = v[j] + h * a[j];
    }
    // Stage 4
    xs[0] = pb1;
    xs[n] = pt1;
    accelerations(xs, vs, a);
    for (int j = 1; j < n; ++j) {
      x[j] += h6 * (sx[j] + vs[j]);
      v[j] += h6 * (sv[j] + a[j]);
    }
  }
  x[0] = ends.p_base_m + ends.v_base_mps * dt_s;
  x[n] = ends.p_tool_m + ends.v_tool_mps * dt_s;

  bool ok = true;
  for (int j = 1; j < n; ++j) ok = ok && finite(x[j]) && finite(v[j]);
  if (!ok || !finite(x[0]) || !finite(x[n])) {
    out.status = CableStatus::kNonFinite;  // keep the last finite state
    return out;
  }
  std::swap(pos_, x_work_);
  std::swap(vel_, v_work_);
  return out;
}

template <class V>
double LumpedMassCableT<V>::energy_j() const {
  const int n = p_.segments;
  double e = 0.0;
  for (int j = 1; j < n; ++j) {
    e += 0.5 * node_mass_kg_ * vel_[j].squaredNorm() + node_mass_kg_ * p_.g_mps2 * pos_[j][kUp];
  }
  for (int i = 0; i < n; ++i) {
    const double ext = (pos_[i + 1] - pos_[i]).norm() - rest_len_m_;
    if (ext > 0.0) e += 0.5 * k_npm_ * ext * ext;
  }
  return e;
}

template class LumpedMassCableT<Vec2>;
template class LumpedMassCableT<Vec3>;

}  // namespace tandem::core
