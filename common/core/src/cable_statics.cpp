/// @file cable_statics.cpp
/// Discrete statics of the lumped-mass chain: complementary-energy Newton (solve_cable_statics).
#include "tandem/core/cable.hpp"

#include "cable_internal.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tandem::core {

namespace {

using cable_detail::finite;
using cable_detail::kMaxSegments;

bool params_ok(const CableParams& p) {
  const auto pos = [](double v) { return v > 0.0 && std::isfinite(v); };
  return pos(p.length_m) && pos(p.lambda_kgpm) && pos(p.g_mps2) && p.segments >= 1 &&
         p.segments <= kMaxSegments && p.axial_stiffness_n > 0.0 && p.damping_ratio >= 0.0 &&
         std::isfinite(p.damping_ratio);
}

// ---------------------------------------------------------------------------------------------
// Statics.
//
// Unknown: t0 = (H, V0), the tension vector of link 0 (force of link 0 on node 0). Interior node
// balance gives t_i = t0 + (0, i m g): H is the same in every link and the vertical component
// grows by one node weight per node. Link i's vector is d_i = l0 (1 + |t_i|/EA) t_i/|t_i|, and
// closure requires sum d_i = P_tool - P_base =: D.
//
// sum d_i - D is the gradient of the convex complementary energy
//   Phi(t0) = sum_i l0 (|t_i| + |t_i|^2 / (2 EA)) - D . t0,
// whose Hessian sum_i l0 [(I - u_i u_i^T)/|t_i| + I/EA] is positive semi-definite. The equilibrium
// is the minimiser of Phi, found by Newton with an Armijo line search on Phi (a descent method on a
// convex function). Phi is non-smooth only where a link tension vanishes (H = 0, V0 = -k m g):
// those kinks are the folded, slack-link equilibria and are found in closed form first; a minimiser
// just off a kink gets an initial guess from the problem linearised about that kink, because Newton
// steps from afar bounce across the cone point.
// ---------------------------------------------------------------------------------------------

struct ChainModel {
  int n{0};
  double l0{0.0};       // rest length of a link
  double mg{0.0};       // weight of one interior node
  double inv_ea{0.0};   // 1/EA (0 for inextensible)
  Vec2 d{Vec2::Zero()}; // P_tool - P_base
};

struct Eval {
  double phi{0.0};
  double phi_noise{0.0};  // rounding level of phi (its terms are much larger than phi itself)
  double length{0.0};     // stretched chain length sum |d_i|: the scale of the closure residual
  Vec2 grad{Vec2::Zero()};
  Eigen::Matrix2d hess{Eigen::Matrix2d::Zero()};
};

// Phi, its gradient (closure residual) and, if wanted, its Hessian at t0 = (h, v0).
Eval evaluate(const ChainModel& c, double h, double v0, bool want_hess) {
  Eval e;
  double sx = 0.0, sy = 0.0, sphi = 0.0, st = 0.0;
  double hxx = 0.0, hxy = 0.0, hyy = 0.0;
  const double h2 = h * h;
  // Tiny floor so an exactly vanishing tension never divides by zero (only reachable off the kinks
  // by an exact hit, where the floor changes nothing measurable).
  const double t_floor = 1e-300;
  for (int i = 0; i < c.n; ++i) {
    const double v = v0 + i * c.mg;
    const double t = std::max(std::sqrt(h2 + v * v), t_floor);
    const double inv_t = 1.0 / t;
    sphi += t + 0.5 * t * t * c.inv_ea;
    st += t;
    sx += h * inv_t;
    sy += v * inv_t;
    if (want_hess) {
      const double inv_t3 = inv_t * inv_t * inv_t;
      hxx += v * v * inv_t3;
      hxy -= h * v * inv_t3;
      hyy += h2 * inv_t3;
    }
  }
  // sum_i t_i = (n h, n v0 + mg n (n-1)/2)
  const double sum_v = c.n * v0 + c.mg * 0.5 * c.n * (c.n - 1.0);
  e.phi = c.l0 * sphi - (c.d.x() * h + c.d.y() * v0);
  e.phi_noise = 1e-14 * (c.l0 * sphi + std::abs(c.d.x() * h) + std::abs(c.d.y() * v0));
  e.length = c.l0 * (c.n + st * c.inv_ea);
  e.grad = Vec2(c.l0 * (sx + c.n * h * c.inv_ea) - c.d.x(), c.l0 * (sy + sum_v * c.inv_ea) - c.d.y());
  if (want_hess) {
    const double diag = c.n * c.inv_ea;
    e.hess << c.l0 * (hxx + diag), c.l0 * hxy, c.l0 * hxy, c.l0 * (hyy + diag);
  }
  return e;
}

// Closure gap left to link k when H = 0 and V0 = -k m g (links below k point down, above k up,
// each stretched by its own tension): gap = D - sum_{i != k} d_i.
Vec2 kink_gap(const ChainModel& c, int k) {
  const double n = c.n;
  const double signs = n - 1.0 - 2.0 * k;                              // sum_{i != k} sign(i - k)
  const double stretch = c.mg * c.inv_ea * (0.5 * n * (n - 1.0) - n * k);  // sum (i-k) mg / EA
  return Vec2(c.d.x(), c.d.y() - c.l0 * (signs + stretch));
}

// log(sinh(x)/x) for x > 0 without overflow.
double log_sinhc(double x) {
  if (x < 1e-4) return x * x / 6.0 - x * x * x * x / 180.0;
  if (x > 20.0) return x - std::log(2.0 * x) + std::log1p(-std::exp(-2.0 * x));
  return std::log(std::sinh(x) / x);
}

// Continuous inextensible catenary estimate of t0 (ERRATA.md II-A, overflow-free forms).
// Returns false when no catenary exists (distance >= L) or the span is vertical.
bool catenary_guess(const ChainModel& c, double length, double w, Vec2* t0) {
  const double adx = std::abs(c.d.x());
  const double h = c.d.y();
  const double dist = c.d.norm();
  if (adx <= 0.0 || dist >= length) return false;
  const double root = std::sqrt((length - h) * (length + h));
  const double rm1 = (length - dist) * (length + dist) / (adx * (root + adx));
  const double log_r = std::log1p(rm1);
  // f(x) = log(sinh x / x) - log r is increasing and convex: Newton lands right of the root after at
  // most one step and then decreases monotonically.
  double x = rm1 < 1.0 ? std::sqrt(6.0 * rm1) : std::log(2.0 * (1.0 + rm1)) + 1.0;
  for (int it = 0; it < 100; ++it) {
    const double f = log_sinhc(x) - log_r;
    const double fp = (x < 1e-4) ? x / 3.0 : 1.0 / std::tanh(x) - 1.0 / x;
    if (!(fp > 0.0)) break;
    const double step = f / fp;
    double xn = x - step;
    if (!(xn > 0.0)) xn = 0.5 * x;
    if (std::abs(xn - x) <= 1e-15 * x) {
      x = xn;
      break;
    }
    x = xn;
  }
  if (!(x > 0.0) || !std::isfinite(x)) return false;
  const double a = adx / (2.0 * x);
  const double s = c.d.x() > 0.0 ? 1.0 : -1.0;
  const double v_support_base = 0.5 * w * (length - h / std::tanh(x));
  // force_on_base = (s H, -V0_support); the discrete t0 carries the base half-mass on top of it.
  *t0 = Vec2(s * w * a, -v_support_base + 0.5 * c.mg);
  return std::isfinite(t0->x()) && std::isfinite(t0->y());
}

// Nodes for a straight line between the ends (taut report and fallback layout).
void straight_nodes(const Vec2& pb, const Vec2& pt, int n, std::vector<Vec2>* nodes) {
  nodes->resize(n + 1);
  for (int i = 0; i <= n; ++i) (*nodes)[i] = pb + (pt - pb) * (static_cast<double>(i) / n);
}

// Builds nodes and end forces from a converged t0; the tool node is set exactly (the rounding-level
// closure residual is absorbed by the last link).
void finish_statics(const ChainModel& c, const Vec2& pb, const Vec2& pt, const Vec2& t0, int slack_k,
                    const Vec2& slack_gap, CableStatics* out) {
  out->nodes_m.resize(c.n + 1);
  out->nodes_m[0] = pb;
  for (int i = 0; i < c.n; ++i) {
    Vec2 di;
    if (i == slack_k) {
      di = slack_gap;
    } else {
      const Vec2 ti(t0.x(), t0.y() + i * c.mg);
      const double t = ti.norm();
      di = ti * (c.l0 * (1.0 / t + c.inv_ea));
    }
    out->nodes_m[i + 1] = out->nodes_m[i] + di;
  }
  out->nodes_m[c.n] = pt;
  const Vec2 half_weight(0.0, -0.5 * c.mg);
  const Vec2 t_last(t0.x(), t0.y() + (c.n - 1) * c.mg);
  out->force_on_base_n = t0 + half_weight;
  out->force_on_tool_n = -t_last + half_weight;
}

}  // namespace

CableStatics solve_cable_statics(const CableParams& p, const Vec2& p_base_m, const Vec2& p_tool_m) {
  CableStatics out;
  if (!params_ok(p) || !finite(p_base_m) || !finite(p_tool_m)) {
    out.status = CableStatus::kInvalidInput;
    return out;
  }
  ChainModel c;
  c.n = p.segments;
  c.l0 = p.length_m / c.n;
  c.mg = p.lambda_kgpm * c.l0 * p.g_mps2;
  c.inv_ea = 1.0 / p.axial_stiffness_n;  // exactly 0 for +inf
  c.d = p_tool_m - p_base_m;
  const double w = p.lambda_kgpm * p.g_mps2;
  const double dist = c.d.norm();

  if (c.inv_ea == 0.0 && dist >= p.length_m) {
    out.status = CableStatus::kTaut;
    straight_nodes(p_base_m, p_tool_m, c.n, &out.nodes_m);
    return out;
  }

  // 1. Folded equilibria with one slack link k (H = 0, V0 = -k m g): the subdifferential of Phi at
  //    the kink contains 0 iff the gap left to link k fits in its rest length.
  {
    int best_k = -1;
    double best = std::numeric_limits<double>::infinity();
    for (int k = 0; k < c.n; ++k) {
      const double g = kink_gap(c, k).norm();
      if (g < best) {
        best = g;
        best_k = k;
      }
    }
    if (best <= c.l0 * (1.0 + 1e-14)) {
      if (c.inv_ea == 0.0 && c.d.x() == 0.0 && best >= c.l0 * (1.0 - 1e-14)) {
        // Inextensible, vertical, and the slack link exactly spans l0: every V0 between this kink
        // and its neighbour is an equilibrium (all links taut). Take the middle, the symmetric one.
        const double side = kink_gap(c, best_k).y() > 0.0 ? -0.5 : 0.5;
        const Vec2 t0(0.0, -(best_k + side) * c.mg);
        finish_statics(c, p_base_m, p_tool_m, t0, -1, Vec2::Zero(), &out);
        out.status = CableStatus::kOk;
        return out;
      }
      const Vec2 t0(0.0, -best_k * c.mg);
      finish_statics(c, p_base_m, p_tool_m, t0, best_k, kink_gap(c, best_k), &out);
      out.status = CableStatus::kOk;
      out.iterations = 0;
      return out;
    }
  }

  // 2. Smooth equilibrium: Newton on Phi from the best of a few initial guesses.
  Vec2 t0;
  double phi0 = std::numeric_limits<double>::infinity();
  const auto consider = [&](const Vec2& cand) {
    if (!finite(cand)) return;
    const double ph = evaluate(c, cand.x(), cand.y(), false).phi;
    if (ph < phi0) {
      phi0 = ph;
      t0 = cand;
    }
  };
  Vec2 cand;
  if (catenary_guess(c, p.length_m, w, &cand)) consider(cand);
  {
    // Straight elastic line: tension from the stretch needed to span the distance, plus weight.
    const double t_line = std::max(0.0, dist / p.length_m - 1.0) * p.axial_stiffness_n + w * p.length_m;
    const Vec2 u = dist > 0.0 ? Vec2(c.d / dist) : Vec2(0.0, 1.0);
    if (std::isfinite(t_line)) consider(Vec2(t_line * u.x(), t_line * u.y() - 0.5 * (w * p.length_m - c.mg)));
  }
  {
    // Near a fold the minimiser sits close to a kink, where Newton steps from afar bounce across the
    // cone point. Solve the problem linearised about the kink exactly instead: the other links act
    // as a diagonal compliance A = diag(Cx, Cy) (vertical links: lateral l0/|V_i|, axial l0/EA), the
    // near-slack link k as l0 (1 + T/EA) u, so t_k = T (g_x/(Cx T + l0), g_y/(Cy T + l0)) with
    // sum_j g_j^2/(C_j T + l0)^2 = 1 (convex, decreasing in T: Newton from T = 0 is monotone).
    int k_gap = 0, k_gy = 0;
    double best_gap = std::numeric_limits<double>::infinity(), best_gy = best_gap;
    for (int k = 0; k < c.n; ++k) {
      const Vec2 g = kink_gap(c, k);
      if (g.norm() < best_gap) {
        best_gap = g.norm();
        k_gap = k;
      }
      if (std::abs(g.y()) < best_gy) {
        best_gy = std::abs(g.y());
        k_gy = k;
      }
    }
    for (const int k : {k_gap, k_gy}) {
      double cx = c.n * c.l0 * c.inv_ea;
      const double cy = cx;
      for (int i = 0; i < c.n; ++i)
        if (i != k) cx += c.l0 / (std::abs(i - k) * c.mg);
      const Vec2 g = kink_gap(c, k);
      if (cy == 0.0 && std::abs(g.y()) >= c.l0) continue;
      double t = 0.0;
      for (int iter = 0; iter < 100; ++iter) {
        const double ax = cx * t + c.l0, ay = cy * t + c.l0;
        const double q = g.x() * g.x() / (ax * ax) + g.y() * g.y() / (ay * ay) - 1.0;
        const double dq = -2.0 * (g.x() * g.x() * cx / (ax * ax * ax) + g.y() * g.y() * cy / (ay * ay * ay));
        if (!(dq < 0.0)) break;
        const double tn = t - q / dq;
        if (!(tn > t)) break;
        const bool done = tn - t <= 1e-15 * tn;
        t = tn;
        if (done) break;
      }
      if (t > 0.0) {
        const Vec2 tk(t * g.x() / (cx * t + c.l0), t * g.y() / (cy * t + c.l0));
        consider(Vec2(tk.x(), tk.y() - k * c.mg));
      }
    }
  }
  if (!std::isfinite(phi0)) {
    consider(Vec2(c.d.x() != 0.0 ? std::copysign(w * p.length_m, c.d.x()) : 0.0, -0.5 * w * p.length_m));
  }

  const double scale = c.mg * c.n;  // total weight: natural tension scale
  Eval e = evaluate(c, t0.x(), t0.y(), true);
  int it = 0;
  bool converged = false;
  constexpr int kMaxIter = 200;
  for (; it < kMaxIter; ++it) {
    const double det = e.hess(0, 0) * e.hess(1, 1) - e.hess(0, 1) * e.hess(1, 0);
    Vec2 delta;
    if (det > 0.0 && std::isfinite(det)) {
      const Eigen::Matrix2d& hm = e.hess;
      delta = Vec2(hm(1, 1) * e.grad.x() - hm(0, 1) * e.grad.y(),
                   hm(0, 0) * e.grad.y() - hm(1, 0) * e.grad.x()) * (-1.0 / det);
    } else {
      // Singular Hessian (all links collinear): fall back to a scaled gradient step.
      delta = -e.grad * (scale / c.l0 / c.n);
    }
    if (!finite(delta)) break;
    const double step_norm = delta.norm();
    const double t_norm = t0.norm() + scale;
    const double slope = e.grad.dot(delta);
    double alpha = 1.0;
    Eval en;
    Vec2 tn;
    bool accepted = false;
    for (int ls = 0; ls < 60; ++ls) {
      tn = t0 + alpha * delta;
      en = evaluate(c, tn.x(), tn.y(), true);
      // Armijo on Phi; once the decrease drops below Phi's rounding level, a drop in the closure
      // residual decides instead.
      if (en.phi <= e.phi + 1e-4 * alpha * slope ||
          (en.grad.squaredNorm() < e.grad.squaredNorm() && en.phi <= e.phi + e.phi_noise)) {
        accepted = true;
        break;
      }
      alpha *= 0.5;
    }
    if (!accepted) {
      // No decrease is representable any more: at the rounding floor of Phi.
      converged = e.grad.norm() <= 1e-12 * e.length;
      break;
    }
    const bool stalled = !(en.grad.squaredNorm() < e.grad.squaredNorm());
    t0 = tn;
    e = en;
    if (alpha == 1.0 && step_norm <= 1e-13 * t_norm) {
      converged = true;
      ++it;
      break;
    }
    if (stalled && e.grad.norm() <= 1e-12 * e.length) {
      // The closure residual sits at its rounding floor (~eps L); near taut the Newton step then
      // only reflects that floor amplified by the conditioning (dH/H ~ -dslack/(2 slack)).
      converged = true;
      ++it;
      break;
    }
  }
  out.iterations = it;
  finish_statics(c, p_base_m, p_tool_m, t0, -1, Vec2::Zero(), &out);
  out.status = converged ? CableStatus::kOk : CableStatus::kNotConverged;
  return out;
}

}  // namespace tandem::core
