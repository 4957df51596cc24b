// Lumped-mass cable: discrete statics against the continuous catenary and against its own balance
// identities, dynamics against conservation laws and free fall, validation messages.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "tandem/core/cable.hpp"
#include "tandem/core/catenary.hpp"

namespace tandem::core {

// Test-only access to the node state (declared a friend in cable.hpp).
struct CableTestAccess {
  static std::vector<Vec2>& pos(LumpedMassCable& c) { return c.pos_; }
  static std::vector<Vec2>& vel(LumpedMassCable& c) { return c.vel_; }
};

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string sci(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.3e", v);
  return buf;
}

CableParams paper_params(int segments, double ea = kInf) {
  CableParams p;
  p.length_m = 10.0;
  p.lambda_kgpm = 0.5;
  p.segments = segments;
  p.axial_stiffness_n = ea;
  p.g_mps2 = 9.81;
  return p;
}

// ---------------------------------------------------------------------------------------------
// Independent continuous reference: the catenary from ERRATA.md's closed forms, root found by plain
// bisection in long double (deliberately a different method from both solvers under test).
struct RefForces {
  Vec2 on_base;
  Vec2 on_tool;
};

RefForces reference_catenary(const Vec2& d, double length, double w) {
  const long double dx = d.x(), h = d.y(), len = length, wl = w;
  if (dx == 0.0L) {
    return {Vec2(0.0, -static_cast<double>(wl * (len - h) / 2)),
            Vec2(0.0, -static_cast<double>(wl * (len + h) / 2))};
  }
  const long double r = std::sqrt(len * len - h * h) / std::fabs(dx);
  long double lo = 0.0L, hi = 1.0L;
  while (std::sinh(hi) / hi < r) hi *= 2.0L;
  for (int i = 0; i < 200; ++i) {
    const long double mid = 0.5L * (lo + hi);
    if (mid > 0.0L && std::sinh(mid) / mid < r) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  const long double x = 0.5L * (lo + hi);
  const long double a = std::fabs(dx) / (2.0L * x);
  const long double s = dx > 0.0L ? 1.0L : -1.0L;
  const long double coth = std::cosh(x) / std::sinh(x);
  const long double hh = wl * a;
  return {Vec2(static_cast<double>(s * hh), -static_cast<double>(wl / 2 * (len - h * coth))),
          Vec2(static_cast<double>(-s * hh), -static_cast<double>(wl / 2 * (len + h * coth)))};
}

// Error of both end forces, relative to the larger end force (the scale of the cable's weight).
double end_force_error(const CableStatics& s, const RefForces& ref) {
  const double scale = std::max(ref.on_base.norm(), ref.on_tool.norm());
  return std::max((s.force_on_base_n - ref.on_base).norm(), (s.force_on_tool_n - ref.on_tool).norm()) / scale;
}

// ---------------------------------------------------------------------------------------------
// Static balance from the solver's outputs only (nodes and end forces), not its internals: the
// tension vector of link i is t_i = force_on_base + (m/2 + i m) g y (interior node balance), so the
// identities below say each interior node is in equilibrium with tension-only, Hooke links.
struct BalanceReport {
  double max_node_residual_n{0.0};   // |T_j u_j - T_{j-1} u_{j-1} - m g| with scalar tensions T = t.u
  double max_direction_error{0.0};   // |t_i x u_i| / |t_i|: link tension along the link
  double max_length_error_m{0.0};    // | |d_i| - l0 (1 + T_i/EA) |
  double min_tension_n{kInf};
  Vec2 end_force_sum_n{Vec2::Zero()};
  Vec2 closure_m{Vec2::Zero()};       // sum of ideal link vectors l0 (1 + T/EA) t/|t| minus (P_tool - P_base)
};

BalanceReport balance(const CableParams& p, const CableStatics& s) {
  BalanceReport b;
  const int n = p.segments;
  const double l0 = p.length_m / n;
  const double mg = p.lambda_kgpm * l0 * p.g_mps2;
  Vec2 t = s.force_on_base_n + Vec2(0.0, 0.5 * mg);
  Vec2 prev_force = Vec2::Zero();
  for (int i = 0; i < n; ++i) {
    const Vec2 d = s.nodes_m[i + 1] - s.nodes_m[i];
    const Vec2 u = d.normalized();
    const double tn = t.norm();
    const double tension = t.dot(u);
    b.min_tension_n = std::min(b.min_tension_n, tn);
    const double weight = mg * n;
    if (tn > 1e-12 * weight) {
      b.max_direction_error = std::max(b.max_direction_error, std::abs(t.x() * u.y() - t.y() * u.x()) / tn);
      b.max_length_error_m = std::max(b.max_length_error_m, std::abs(d.norm() - l0 * (1.0 + tn / p.axial_stiffness_n)));
      b.closure_m += t * (l0 * (1.0 / tn + 1.0 / p.axial_stiffness_n));
    } else {
      b.closure_m += d;  // a slack link spans whatever is left, within its rest length
      b.max_length_error_m = std::max(b.max_length_error_m, std::max(0.0, d.norm() - l0));
    }
    if (i > 0) {
      const Vec2 net = tension * u - prev_force - Vec2(0.0, mg);
      b.max_node_residual_n = std::max(b.max_node_residual_n, net.norm());
    }
    prev_force = tension * u;
    if (i + 1 < n) t += Vec2(0.0, mg);
  }
  // The tool's force must be the last link's pull plus the tool half-mass weight.
  const Vec2 tool_expected = -t - Vec2(0.0, 0.5 * mg);
  b.max_node_residual_n = std::max(b.max_node_residual_n, (tool_expected - s.force_on_tool_n).norm());
  b.end_force_sum_n = s.force_on_base_n + s.force_on_tool_n;
  b.closure_m -= s.nodes_m[n] - s.nodes_m[0];
  return b;
}

void expect_balanced(const CableParams& p, const CableStatics& s, const Vec2& pb, const Vec2& pt,
                     const std::string& what) {
  SCOPED_TRACE(what);
  ASSERT_EQ(s.status, CableStatus::kOk) << to_string(s.status);
  ASSERT_EQ(s.nodes_m.size(), static_cast<std::size_t>(p.segments + 1));
  EXPECT_EQ(s.nodes_m.front(), pb);
  EXPECT_EQ(s.nodes_m.back(), pt);
  const BalanceReport b = balance(p, s);
  const double weight = p.lambda_kgpm * p.g_mps2 * p.length_m;
  const double force_tol = 1e-10 * (weight + s.force_on_base_n.norm());
  EXPECT_LT(b.max_node_residual_n, force_tol);
  EXPECT_LT(b.max_direction_error, 1e-9);
  EXPECT_LT(b.max_length_error_m, 1e-11 * p.length_m);
  EXPECT_NEAR(b.end_force_sum_n.x(), 0.0, 1e-12 * weight);
  EXPECT_NEAR(b.end_force_sum_n.y(), -weight, 1e-12 * weight);
  EXPECT_LT(b.closure_m.norm(), 1e-11 * p.length_m);
}

struct Config {
  const char* name;
  Vec2 tool;
};
// The paper's configurations (base at the origin) and a tool far below the base.
const std::vector<Config>& paper_configs() {
  static const std::vector<Config> c = {
      {"(5,0)", Vec2(5.0, 0.0)}, {"(7,2)", Vec2(7.0, 2.0)},   {"(6,1)", Vec2(6.0, 1.0)},
      {"(3,-4)", Vec2(3.0, -4.0)}, {"far below (2,-9)", Vec2(2.0, -9.0)}};
  return c;
}

// ---------------------------------------------------------------------------------------------
// Statics

TEST(CableStatics, ReferenceCatenaryAgreesWithProjectSolver) {
  const CatenaryParams cp{10.0, 0.5, 9.81};
  for (const auto& c : paper_configs()) {
    const CatenaryResult2 cat = solve_catenary(Vec2::Zero(), c.tool, cp);
    ASSERT_EQ(cat.status, CatenaryStatus::kOk) << c.name;
    const RefForces ref = reference_catenary(c.tool, 10.0, 0.5 * 9.81);
    EXPECT_LT((cat.force_on_base_n - ref.on_base).norm(), 1e-9 * ref.on_base.norm()) << c.name;
    EXPECT_LT((cat.force_on_tool_n - ref.on_tool).norm(), 1e-9 * ref.on_base.norm()) << c.name;
  }
}

TEST(CableStatics, EndForcesConvergeToCatenaryAtSecondOrder) {
  const double w = 0.5 * 9.81;
  const int ns[] = {10, 20, 40, 80};
  for (const auto& c : paper_configs()) {
    const RefForces ref = reference_catenary(c.tool, 10.0, w);
    double e[4];
    for (int k = 0; k < 4; ++k) {
      const CableStatics s = solve_cable_statics(paper_params(ns[k]), Vec2::Zero(), c.tool);
      ASSERT_EQ(s.status, CableStatus::kOk) << c.name << " N=" << ns[k];
      e[k] = end_force_error(s, ref);
    }
    const double order_10_20 = std::log2(e[0] / e[1]);
    const double order_20_40 = std::log2(e[1] / e[2]);
    const double order_40_80 = std::log2(e[2] / e[3]);
    RecordProperty(std::string("order ") + c.name, sci(order_40_80));
    // Asymptotic order: once the segment is short against the catenary's bottom radius a = H/w.
    EXPECT_GT(order_40_80, 1.8) << c.name << " errors " << e[0] << " " << e[1] << " " << e[2] << " " << e[3];
    EXPECT_LT(order_40_80, 2.2) << c.name;
    EXPECT_LT(e[1], e[0]) << c.name;
    EXPECT_LT(e[2], e[1]) << c.name;
    EXPECT_LT(e[3], e[2]) << c.name;
    // Gently sagging spans (a > 1.5 m >= l0 at N = 10) are asymptotic from N = 10 on. The deep
    // sags (5,0), (3,-4), (2,-9) have a = 1.15, 0.52, 0.43 m: a few segments span the bottom at
    // N = 10-20 and the error there is pre-asymptotic (orders 1.2 to 5.9 between 10 and 40).
    const double a = std::abs(ref.on_base.x()) / w;
    if (a > 1.5) {
      EXPECT_NEAR(order_10_20, 2.0, 0.2) << c.name;
      EXPECT_NEAR(order_20_40, 2.0, 0.2) << c.name;
    }
  }
}

TEST(CableStatics, PaperConfigurationsWithinOnePercentAtN10AndHalfPermilleAtN50) {
  const CatenaryParams cp{10.0, 0.5, 9.81};
  for (const auto& c : paper_configs()) {
    const CatenaryResult2 cat = solve_catenary(Vec2::Zero(), c.tool, cp);
    ASSERT_EQ(cat.status, CatenaryStatus::kOk) << c.name;
    const RefForces ref{cat.force_on_base_n, cat.force_on_tool_n};
    const CableStatics s10 = solve_cable_statics(paper_params(10), Vec2::Zero(), c.tool);
    const CableStatics s50 = solve_cable_statics(paper_params(50), Vec2::Zero(), c.tool);
    EXPECT_LT(end_force_error(s10, ref), 0.01) << c.name;
    EXPECT_LT(end_force_error(s50, ref), 5e-4) << c.name;
    // Signs agree with the catenary component by component (the cable pulls the tool toward the base).
    EXPECT_EQ(std::signbit(s10.force_on_tool_n.x()), std::signbit(ref.on_tool.x())) << c.name;
    EXPECT_EQ(std::signbit(s10.force_on_tool_n.y()), std::signbit(ref.on_tool.y())) << c.name;
  }
}

TEST(CableStatics, ToolBelowVertexIsPulledUp) {
  // Tool far below and offset, vertex beyond the tool: the catenary pushes the tool's end up
  // (ERRATA II-A.3). The discrete chain must agree in sign and converge at second order.
  const Vec2 tool(1.0, -9.9);
  const RefForces ref = reference_catenary(tool, 10.0, 0.5 * 9.81);
  ASSERT_GT(ref.on_tool.y(), 0.0);
  double prev = kInf;
  for (int n : {20, 40, 80}) {
    const CableStatics s = solve_cable_statics(paper_params(n), Vec2::Zero(), tool);
    ASSERT_EQ(s.status, CableStatus::kOk);
    EXPECT_GT(s.force_on_tool_n.y(), 0.0) << "N=" << n;
    const double e = end_force_error(s, ref);
    if (std::isfinite(prev)) {
      EXPECT_NEAR(std::log2(prev / e), 2.0, 0.2) << "N=" << n;
    }
    prev = e;
  }
}

TEST(CableStatics, BalanceIdentitiesInextensible) {
  for (int n : {1, 2, 3, 10, 50, 200}) {
    const CableParams p = paper_params(n);
    for (const auto& c : paper_configs()) {
      if (n == 1 && c.tool.norm() < 10.0) {
        // A single inextensible link shorter than its span is slack: only the half-masses weigh.
        const CableStatics s = solve_cable_statics(p, Vec2::Zero(), c.tool);
        ASSERT_EQ(s.status, CableStatus::kOk);
        EXPECT_NEAR(s.force_on_base_n.norm(), 0.5 * 49.05, 1e-12);
        EXPECT_NEAR(s.force_on_tool_n.y(), -0.5 * 49.05, 1e-12);
        continue;
      }
      const Vec2 pb(1.5, -2.0);
      const Vec2 pt = pb + c.tool;
      const CableStatics s = solve_cable_statics(p, pb, pt);
      expect_balanced(p, s, pb, pt, std::string(c.name) + " N=" + std::to_string(n));
      EXPECT_LT(s.iterations, 30);
    }
  }
}

TEST(CableStatics, StretchObeysHookePerLink) {
  for (double ea : {1e2, 1e3, 1e5}) {
    for (int n : {2, 10, 50}) {
      const CableParams p = paper_params(n, ea);
      for (const auto& c : paper_configs()) {
        const CableStatics s = solve_cable_statics(p, Vec2::Zero(), c.tool);
        expect_balanced(p, s, Vec2::Zero(), c.tool, std::string(c.name) + " EA=" + std::to_string(ea));
        // With every link taut, the stretched chain is longer than its rest length by sum T_i l0/EA.
        if (balance(p, s).min_tension_n > 1e-9) {
          double len = 0.0;
          for (int i = 0; i < n; ++i) len += (s.nodes_m[i + 1] - s.nodes_m[i]).norm();
          EXPECT_GT(len, p.length_m);
        }
      }
    }
  }
  // Tool hanging 10.5 m straight below the base (beyond L): every link points down, stretched by
  // its own tension, which grows by one node weight per node going up. Analytic.
  const double ea = 1e3;
  const int n = 10;
  const CableParams p = paper_params(n, ea);
  const double l0 = 1.0, mg = 0.5 * 9.81;
  const double drop = 10.5;
  // Tension of link i: T_i = T_tool_link + (N - 1 - i) m g, sum_i l0 (1 + T_i/EA) = drop.
  const double t_last = ((drop - n * l0) * ea / l0 - mg * n * (n - 1) / 2.0) / n;
  ASSERT_GT(t_last, 0.0);
  const CableStatics s = solve_cable_statics(p, Vec2::Zero(), Vec2(0.0, -drop));
  expect_balanced(p, s, Vec2::Zero(), Vec2(0.0, -drop), "vertical taut stretched");
  EXPECT_NEAR(s.force_on_tool_n.y(), t_last - 0.5 * mg, 1e-9);
  EXPECT_NEAR(s.force_on_base_n.y(), -(t_last + (n - 1) * mg) - 0.5 * mg, 1e-9);
  EXPECT_EQ(s.force_on_base_n.x(), 0.0);
}

TEST(CableStatics, VerticalFoldedChain) {
  const double w = 0.5 * 9.81;
  for (int n : {1, 2, 9, 10, 11, 50}) {
    for (double h : {-5.0, -9.5, 0.0, 3.0, 9.99, -0.4}) {
      const CableParams p = paper_params(n);
      const Vec2 tool(0.0, h);
      const CableStatics s = solve_cable_statics(p, Vec2::Zero(), tool);
      SCOPED_TRACE("N=" + std::to_string(n) + " h=" + std::to_string(h));
      ASSERT_EQ(s.status, CableStatus::kOk);
      EXPECT_EQ(s.force_on_base_n.x(), 0.0);
      EXPECT_EQ(s.force_on_tool_n.x(), 0.0);
      // Every node on the vertical, every link within its rest length.
      for (int i = 0; i <= n; ++i) EXPECT_EQ(s.nodes_m[i].x(), 0.0);
      for (int i = 0; i < n; ++i) EXPECT_LE((s.nodes_m[i + 1] - s.nodes_m[i]).norm(), p.length_m / n * (1 + 1e-12));
      EXPECT_NEAR(s.force_on_base_n.y() + s.force_on_tool_n.y(), -w * p.length_m, 1e-12);
      // The continuous fold T = w (L +- h)/2 is matched to within one node weight.
      EXPECT_NEAR(s.force_on_tool_n.y(), -w * (p.length_m + h) / 2.0, w * p.length_m / n * 0.5 + 1e-12);
    }
  }
  // With the fold on a node (h = -5 at N = 10) the discrete answer is the continuous one exactly.
  const CableStatics s = solve_cable_statics(paper_params(10), Vec2::Zero(), Vec2(0.0, -5.0));
  EXPECT_NEAR(s.force_on_base_n.y(), -w * 7.5, 1e-12);
  EXPECT_NEAR(s.force_on_tool_n.y(), -w * 2.5, 1e-12);
  // Both ends at one point: symmetric.
  const CableStatics z = solve_cable_statics(paper_params(10), Vec2::Zero(), Vec2::Zero());
  EXPECT_NEAR(z.force_on_base_n.y(), -w * 5.0, 1e-12);
  EXPECT_NEAR(z.force_on_tool_n.y(), -w * 5.0, 1e-12);
}

TEST(CableStatics, NearVerticalIsRobustAndContinuous) {
  for (int n : {3, 10, 50}) {
    for (double ea : {kInf, 1e5, 1e2}) {
      const CableParams p = paper_params(n, ea);
      // (h = l0 (N - 2k) exactly, e.g. h = 0 at even N, is degenerate for EA = inf: every V0 between two
      // kinks closes the vertical chain, and a tiny dx leaves V0 undetermined to rounding.)
      for (double h : {-9.0, -5.3, -0.7, 0.2, 4.2, 9.5}) {
        const CableStatics v = solve_cable_statics(p, Vec2::Zero(), Vec2(0.0, h));
        ASSERT_EQ(v.status, CableStatus::kOk);
        for (double dx : {1e-12, 1e-9, 1e-6, 1e-3, 1e-2, 0.1, 0.5}) {
          for (double sx : {1.0, -1.0}) {
            const Vec2 tool(sx * dx, h);
            const CableStatics s = solve_cable_statics(p, Vec2::Zero(), tool);
            const std::string what = "N=" + std::to_string(n) + " EA=" + std::to_string(ea) +
                                     " h=" + std::to_string(h) + " dx=" + std::to_string(sx * dx);
            ASSERT_EQ(s.status, CableStatus::kOk) << what;
            const BalanceReport b = balance(p, s);
            EXPECT_LT(b.max_node_residual_n, 1e-9) << what;
            EXPECT_LT(b.max_length_error_m, 1e-11) << what;
            EXPECT_LT(b.closure_m.norm(), 1e-11) << what;
            EXPECT_LE(s.iterations, 40) << what;
            if (dx <= 1e-9) {
              EXPECT_LT((s.force_on_base_n - v.force_on_base_n).norm(), 1e-6) << what;
            }
          }
        }
      }
    }
  }
}

TEST(CableStatics, NearTautConvergesTightly) {
  const double w = 0.5 * 9.81;
  for (double slack : {1e-2, 1e-4, 1e-6, 1e-8}) {
    for (double angle : {0.0, 0.4, -1.2}) {
      const double dist = 10.0 - slack;
      const Vec2 tool(dist * std::cos(angle), dist * std::sin(angle));
      const CableParams p = paper_params(80);
      const CableStatics s = solve_cable_statics(p, Vec2::Zero(), tool);
      const std::string what = "slack=" + std::to_string(slack) + " angle=" + std::to_string(angle);
      expect_balanced(p, s, Vec2::Zero(), tool, what);
      EXPECT_LT(s.iterations, 30) << what;
      // Close to taut the discrete chain approaches the continuous one: H ~ w L sqrt(L / (24 slack)).
      const RefForces ref = reference_catenary(tool, 10.0, w);
      EXPECT_LT(end_force_error(s, ref), 1e-2) << what;
    }
  }
}

TEST(CableStatics, TautAndInvalidInputs) {
  const CableParams p = paper_params(10);
  for (const Vec2& tool : {Vec2(10.0, 0.0), Vec2(6.0, 8.0), Vec2(0.0, -10.0), Vec2(30.0, 1.0)}) {
    const CableStatics s = solve_cable_statics(p, Vec2::Zero(), tool);
    EXPECT_EQ(s.status, CableStatus::kTaut);
    EXPECT_TRUE(s.force_on_base_n.allFinite());
    EXPECT_TRUE(s.force_on_tool_n.allFinite());
    for (const Vec2& q : s.nodes_m) EXPECT_TRUE(q.allFinite());
  }
  // Finite EA: an equilibrium exists beyond L. Shallow elastic catenary: the stretched length
  // L (1 + H/EA) equals the chord plus the parabolic sag excess w^2 D^3 / (24 H^2).
  const CableParams pe = paper_params(10, 1e5);
  const double dspan = 10.01, w = 0.5 * 9.81;
  const CableStatics s = solve_cable_statics(pe, Vec2::Zero(), Vec2(dspan, 0.0));
  expect_balanced(pe, s, Vec2::Zero(), Vec2(dspan, 0.0), "stretched beyond L");
  double lo = 1.0, hi = 1e4;
  for (int i = 0; i < 200; ++i) {
    const double hmid = 0.5 * (lo + hi);
    const double excess = 10.0 * (1.0 + hmid / 1e5) - dspan - w * w * dspan * dspan * dspan / (24.0 * hmid * hmid);
    (excess > 0.0 ? hi : lo) = hmid;
  }
  EXPECT_NEAR(s.force_on_base_n.x(), lo, 0.01 * lo);

  EXPECT_EQ(solve_cable_statics(p, Vec2(kNaN, 0.0), Vec2(5.0, 0.0)).status, CableStatus::kInvalidInput);
  EXPECT_EQ(solve_cable_statics(p, Vec2::Zero(), Vec2(kInf, 0.0)).status, CableStatus::kInvalidInput);
  CableParams bad = p;
  bad.length_m = -1.0;
  EXPECT_EQ(solve_cable_statics(bad, Vec2::Zero(), Vec2(5.0, 0.0)).status, CableStatus::kInvalidInput);
}

// ---------------------------------------------------------------------------------------------
// Dynamics

CableEnds fixed_ends(const Vec2& pb, const Vec2& pt) {
  CableEnds e;
  e.p_base_m = pb;
  e.p_tool_m = pt;
  return e;
}

TEST(CableDynamics, StaysAtRestInStaticEquilibrium) {
  for (const Vec2& tool : {Vec2(5.0, 0.0), Vec2(7.0, 2.0), Vec2(2.0, -9.0)}) {
    for (int n : {1, 10, 50}) {
      CableParams p = paper_params(n, 1e5);
      p.damping_ratio = 0.05;
      LumpedMassCable cable(p);
      ASSERT_EQ(cable.init_static(Vec2::Zero(), tool), CableStatus::kOk);
      const CableStatics st = solve_cable_statics(p, Vec2::Zero(), tool);
      const CableEnds ends = fixed_ends(Vec2::Zero(), tool);
      const double scale = st.force_on_base_n.norm();
      double worst_force = 0.0, worst_speed = 0.0;
      for (int k = 0; k < 2000; ++k) {
        const CableOutput out = cable.step(ends, 1e-3);
        ASSERT_EQ(out.status, CableStatus::kOk);
        worst_force = std::max({worst_force, (out.force_on_base_n - st.force_on_base_n).norm(),
                                (out.force_on_tool_n - st.force_on_tool_n).norm()});
        for (const Vec2& v : cable.velocities_mps()) worst_speed = std::max(worst_speed, v.norm());
      }
      EXPECT_LT(worst_force, 1e-9 * scale) << "N=" << n;
      EXPECT_LT(worst_speed, 1e-9) << "N=" << n;
    }
  }
}

// Energy after moving the tool smoothly from (5,0) to (5.5,0.5) over 1 s, then holding both ends
// fixed for `hold_s`; the step dt sets the RK4 sub-step (1 sub-step per step up to 2.5 ms at N = 10).
// The swing keeps every link taut: a link going slack and snapping back is a kink in the force law
// (C^1 potential only), where any one-step method loses its order.
struct EnergyRun {
  double e0{0.0}, e_eq{0.0};
  double min_extension_m{std::numeric_limits<double>::infinity()};
  std::vector<double> samples;  // every 10 ms during the hold
};

EnergyRun swing_run(double zeta, double dt, double hold_s) {
  CableParams p = paper_params(10, 1e5);
  p.damping_ratio = zeta;
  LumpedMassCable cable(p);
  const Vec2 start(5.0, 0.0), end(5.5, 0.5);
  EXPECT_EQ(cable.init_static(Vec2::Zero(), start), CableStatus::kOk);
  const double move_s = 1.0;
  const int move_steps = static_cast<int>(std::lround(move_s / dt));
  for (int k = 0; k < move_steps; ++k) {
    // Septic smoothstep (zero velocity, acceleration and jerk at both ends); constant velocity
    // within each step (the cable's end model).
    const auto s_of = [&](double t) {
      const double u = t / move_s;
      return u * u * u * u * (35.0 + u * (-84.0 + u * (70.0 - 20.0 * u)));
    };
    const double t0 = k * dt, t1 = (k + 1) * dt;
    CableEnds e;
    e.p_tool_m = start + (end - start) * s_of(t0);
    e.v_tool_mps = (end - start) * ((s_of(t1) - s_of(t0)) / dt);
    EXPECT_EQ(cable.step(e, dt).status, CableStatus::kOk);
  }
  EnergyRun r;
  LumpedMassCable rest(p);
  rest.init_static(Vec2::Zero(), end);
  r.e_eq = rest.energy_j();
  r.e0 = cable.energy_j();
  const CableEnds hold = fixed_ends(Vec2::Zero(), end);
  const int hold_steps = static_cast<int>(std::lround(hold_s / dt));
  const int every = static_cast<int>(std::lround(0.01 / dt));
  for (int k = 1; k <= hold_steps; ++k) {
    EXPECT_EQ(cable.step(hold, dt).status, CableStatus::kOk);
    if (k % every == 0) r.samples.push_back(cable.energy_j());
    const auto& q = cable.nodes_m();
    for (std::size_t i = 0; i + 1 < q.size(); ++i)
      r.min_extension_m = std::min(r.min_extension_m, (q[i + 1] - q[i]).norm() - p.length_m / p.segments);
  }
  return r;
}

double relative_drift(const EnergyRun& r) {
  double worst = 0.0;
  for (double e : r.samples) worst = std::max(worst, std::abs(e - r.e0));
  return worst / (r.e0 - r.e_eq);  // relative to the energy of the motion, not to the datum
}

TEST(CableDynamics, UndampedEnergyIsConservedAndDriftShrinksWithSubsteps) {
  const EnergyRun coarse = swing_run(0.0, 1e-3, 5.0);
  const EnergyRun fine = swing_run(0.0, 0.5e-3, 5.0);
  ASSERT_GT(coarse.e0 - coarse.e_eq, 0.5);  // a real swing (about 1 J), not rounding
  ASSERT_GT(coarse.min_extension_m, 0.0);   // stayed taut (see swing_run)
  const double d1 = relative_drift(coarse), d2 = relative_drift(fine);
  RecordProperty("drift_dt1ms", sci(d1));
  RecordProperty("drift_dt0.5ms", sci(d2));
  EXPECT_LT(d1, 1e-6);      // measured ~1e-9 of the swing energy over 5 s
  EXPECT_LT(d2, d1 / 8.0);  // halving the RK4 sub-step: measured ~16x (fourth order)
}

TEST(CableDynamics, DampedEnergyDecreasesMonotonically) {
  const EnergyRun r = swing_run(0.2, 1e-3, 3.0);
  double prev = r.e0;
  for (std::size_t i = 0; i < r.samples.size(); ++i) {
    EXPECT_LE(r.samples[i], prev + 1e-12 * std::abs(prev)) << "sample " << i;
    prev = r.samples[i];
  }
  EXPECT_LT(r.samples.back(), r.e0);
  EXPECT_GT(r.samples.back(), r.e_eq);
}

TEST(CableDynamics, SlackCableFallsAtG) {
  CableParams p = paper_params(10, 1e5);
  LumpedMassCable cable(p);
  // Nodes bunched at half the rest spacing on a horizontal line: every link slack.
  auto& pos = CableTestAccess::pos(cable);
  for (int i = 0; i <= 10; ++i) pos[i] = Vec2(0.5 * i, 0.0);
  const CableEnds ends = fixed_ends(pos[0], pos[10]);
  const double dt = 1e-3;
  const CableOutput out = cable.step(ends, dt);
  ASSERT_EQ(out.status, CableStatus::kOk);
  // No link pulls: each end feels only its half-mass weight.
  EXPECT_EQ(out.force_on_base_n, Vec2(0.0, -0.5 * 0.5 * 9.81));
  EXPECT_EQ(out.force_on_tool_n, Vec2(0.0, -0.5 * 0.5 * 9.81));
  for (int i = 1; i < 10; ++i) {
    EXPECT_NEAR(cable.velocities_mps()[i].y(), -9.81 * dt, 1e-15);
    EXPECT_NEAR(cable.velocities_mps()[i].x(), 0.0, 1e-15);
    EXPECT_NEAR(cable.nodes_m()[i].y(), -0.5 * 9.81 * dt * dt, 1e-15);
  }
}

TEST(CableDynamics, LinksAreTensionOnlySpringDampers) {
  CableParams p = paper_params(1, 1e3);
  p.damping_ratio = 0.1;
  LumpedMassCable cable(p);
  const double l0 = 10.0, k = 1e3 / l0, m = 0.5 * 10.0, half_w = 0.5 * m * 9.81;
  const double c = 2.0 * 0.1 * std::sqrt(k * m);
  // Compressed (ends closer than L), whatever the end velocities: no force but the half weights.
  CableEnds e = fixed_ends(Vec2::Zero(), Vec2(6.0, 8.0 - 1e-6));
  e.v_tool_mps = Vec2(3.0, 4.0);
  CableOutput out = cable.forces(e);
  EXPECT_EQ(out.force_on_base_n, Vec2(0.0, -half_w));
  EXPECT_EQ(out.force_on_tool_n, Vec2(0.0, -half_w));
  // Stretched by 1 cm and separating at 0.2 m/s along the link: T = k ext + c ldot.
  e = fixed_ends(Vec2::Zero(), Vec2(6.006, 8.008));
  e.v_tool_mps = Vec2(0.12, 0.16);
  out = cable.forces(e);
  const double tension = k * 0.01 + c * 0.2;
  EXPECT_NEAR(out.force_on_base_n.x(), tension * 0.6, 1e-9);
  EXPECT_NEAR(out.force_on_base_n.y(), tension * 0.8 - half_w, 1e-9);
  EXPECT_NEAR(out.force_on_tool_n.x(), -tension * 0.6, 1e-9);
  // Stretched but closing so fast that k ext + c ldot < 0: a cable cannot push.
  e.v_tool_mps = Vec2(-0.6, -0.8) * (2.0 * k * 0.01 / c);
  out = cable.forces(e);
  EXPECT_EQ(out.force_on_base_n, Vec2(0.0, -half_w));

  // Inside a chain: a compressed interior link exerts nothing on its nodes.
  LumpedMassCable chain(paper_params(2, 1e5));
  auto& pos = CableTestAccess::pos(chain);
  pos[0] = Vec2::Zero();
  pos[1] = Vec2(0.3, 0.0);  // link 0 compressed (0.3 < 5)
  pos[2] = Vec2(5.3 + 0.01, 0.0);  // link 1 stretched by 1 cm
  const CableOutput co = chain.forces(fixed_ends(pos[0], pos[2]));
  EXPECT_EQ(co.force_on_base_n, Vec2(0.0, -0.5 * 2.5 * 9.81));
  EXPECT_NEAR(co.force_on_tool_n.x(), -1e5 / 5.0 * 0.01, 1e-9);
}

TEST(CableDynamics, EndsMoveAtConstantVelocityAndForcesMatchForces) {
  CableParams p = paper_params(10, 1e5);
  LumpedMassCable a(p);
  ASSERT_EQ(a.init_static(Vec2::Zero(), Vec2(5.0, 0.0)), CableStatus::kOk);
  CableEnds e = fixed_ends(Vec2::Zero(), Vec2(5.0, 0.0));
  e.v_base_mps = Vec2(0.1, -0.2);
  e.v_tool_mps = Vec2(0.5, 0.3);
  const CableOutput f = a.forces(e);
  const CableOutput s = a.step(e, 2e-3);
  EXPECT_EQ(f.force_on_base_n, s.force_on_base_n);
  EXPECT_EQ(f.force_on_tool_n, s.force_on_tool_n);
  EXPECT_EQ(a.nodes_m().front(), e.p_base_m + e.v_base_mps * 2e-3);
  EXPECT_EQ(a.nodes_m().back(), e.p_tool_m + e.v_tool_mps * 2e-3);
  EXPECT_EQ(a.velocities_mps().back(), e.v_tool_mps);
}

TEST(CableDynamics, UniformTranslationIsGalileanInvariant) {
  // Static equilibrium carried along at constant velocity: both ends and every node moving at v.
  // Exact solution: the shape translates rigidly and the end forces stay the static ones. Checks
  // the end kinematics inside the RK4 stages (ends at p + v t for every stage time).
  for (int n : {10, 50}) {
    CableParams p = paper_params(n, 1e5);
    LumpedMassCable cable(p);
    const Vec2 tool(7.0, 2.0), v(3.0, -1.5);
    ASSERT_EQ(cable.init_static(Vec2::Zero(), tool), CableStatus::kOk);
    const std::vector<Vec2> start = cable.nodes_m();
    const CableStatics st = solve_cable_statics(p, Vec2::Zero(), tool);
    for (Vec2& q : CableTestAccess::vel(cable)) q = v;
    const double dt = 1e-3;
    double worst_force = 0.0;
    for (int k = 0; k < 1000; ++k) {
      CableEnds e;
      e.p_base_m = v * (k * dt);
      e.p_tool_m = tool + v * (k * dt);
      e.v_base_mps = v;
      e.v_tool_mps = v;
      const CableOutput out = cable.step(e, dt);
      ASSERT_EQ(out.status, CableStatus::kOk);
      worst_force = std::max({worst_force, (out.force_on_base_n - st.force_on_base_n).norm(),
                              (out.force_on_tool_n - st.force_on_tool_n).norm()});
    }
    EXPECT_LT(worst_force, 1e-8 * st.force_on_base_n.norm()) << "N=" << n;
    for (int i = 0; i <= n; ++i) {
      EXPECT_LT((cable.nodes_m()[i] - (start[i] + v * 1.0)).norm(), 1e-10) << "node " << i;
      EXPECT_LT((cable.velocities_mps()[i] - v).norm(), 1e-10) << "node " << i;
    }
  }
}

TEST(CableDynamics, DeterministicBitForBit) {
  CableParams p = paper_params(10, 1e5);
  LumpedMassCable a(p), b(p);
  a.init_static(Vec2::Zero(), Vec2(5.0, 0.0));
  b.init_static(Vec2::Zero(), Vec2(5.0, 0.0));
  for (int k = 0; k < 500; ++k) {
    CableEnds e;
    const double t = k * 1e-3;
    e.p_base_m = Vec2(0.1 * std::sin(t), 0.1 * std::sin(t));
    e.v_base_mps = Vec2(0.1 * std::cos(t), 0.1 * std::cos(t));
    e.p_tool_m = Vec2(5.0 + t, 0.0);
    e.v_tool_mps = Vec2(1.0, 0.0);
    const CableOutput oa = a.step(e, 1e-3), ob = b.step(e, 1e-3);
    ASSERT_EQ(oa.force_on_tool_n, ob.force_on_tool_n);
  }
  EXPECT_EQ(a.nodes_m(), b.nodes_m());
}

TEST(CableDynamics, NonFiniteStateIsReportedAndNotPropagated) {
  LumpedMassCable cable(paper_params(10, 1e5));
  ASSERT_EQ(cable.init_static(Vec2::Zero(), Vec2(5.0, 0.0)), CableStatus::kOk);
  CableTestAccess::vel(cable)[4] = Vec2(1e308, 0.0);  // the RK4 weighted sum overflows
  const std::vector<Vec2> before = cable.nodes_m();
  const CableOutput out = cable.step(fixed_ends(Vec2::Zero(), Vec2(5.0, 0.0)), 1e-3);
  EXPECT_EQ(out.status, CableStatus::kNonFinite);
  EXPECT_EQ(cable.nodes_m(), before);
  for (const Vec2& q : cable.nodes_m()) EXPECT_TRUE(q.allFinite());

  // Bad inputs: reported, state untouched.
  LumpedMassCable ok(paper_params(10, 1e5));
  ok.init_static(Vec2::Zero(), Vec2(5.0, 0.0));
  const std::vector<Vec2> nodes = ok.nodes_m();
  EXPECT_EQ(ok.step(fixed_ends(Vec2(kNaN, 0.0), Vec2(5.0, 0.0)), 1e-3).status, CableStatus::kInvalidInput);
  EXPECT_EQ(ok.step(fixed_ends(Vec2::Zero(), Vec2(5.0, 0.0)), -1e-3).status, CableStatus::kInvalidInput);
  EXPECT_EQ(ok.step(fixed_ends(Vec2::Zero(), Vec2(5.0, 0.0)), kNaN).status, CableStatus::kInvalidInput);
  EXPECT_EQ(ok.nodes_m(), nodes);
  EXPECT_EQ(ok.init_static(Vec2(kNaN, 0.0), Vec2(5.0, 0.0)), CableStatus::kInvalidInput);
  EXPECT_EQ(ok.nodes_m(), nodes);
}

TEST(CableDynamics, SubstepsScaleWithNAndSqrtStiffness) {
  const auto steps = [](int n, double ea, double zeta) {
    CableParams p = paper_params(n, ea);
    p.damping_ratio = zeta;
    return LumpedMassCable(p).substeps(1.0);
  };
  const int base = steps(10, 1e5, 0.0);
  EXPECT_GT(base, 100);
  EXPECT_NEAR(static_cast<double>(steps(20, 1e5, 0.0)) / base, 2.0, 0.01);
  EXPECT_NEAR(static_cast<double>(steps(40, 1e5, 0.0)) / base, 4.0, 0.02);
  EXPECT_NEAR(static_cast<double>(steps(10, 4e5, 0.0)) / base, 2.0, 0.01);
  EXPECT_NEAR(static_cast<double>(steps(10, 1e7, 0.0)) / base, 10.0, 0.05);
  // Over-damped axial modes need more sub-steps (fast real eigenvalue ~ 4 zeta omega_max).
  EXPECT_GT(steps(10, 1e5, 2.0), 5 * base);
  // The paper's plant at 1 kHz: one sub-step (omega_max h = 0.89).
  EXPECT_EQ(LumpedMassCable(paper_params(10, 1e5)).substeps(1e-3), 1);
  EXPECT_EQ(LumpedMassCable(paper_params(10, 1e5)).substeps(0.0), 1);
}

TEST(CableDynamics, HighestModeStaysStableAtTheSubstepBound) {
  // Alternate the interior nodes along a taut horizontal chain (the highest axial mode; links stay
  // taut) and run the undamped cable for 2 s: the explicit RK4 sub-steps (omega_max h up to 2.2 at
  // N = 50, EA = 1e6) must not blow up and the energy must not grow.
  for (int n : {10, 50}) {
    for (double ea : {1e4, 1e6}) {
      CableParams p = paper_params(n, ea);
      p.damping_ratio = 0.0;
      p.g_mps2 = 1e-9;
      LumpedMassCable cable(p);
      auto& pos = CableTestAccess::pos(cable);
      const double l = 10.05 / n;
      for (int i = 0; i <= n; ++i) pos[i] = Vec2(i * l + ((i % 2 && i < n) ? 0.002 * l : 0.0), 0.0);
      const double e0 = cable.energy_j();
      const CableEnds ends = fixed_ends(pos[0], pos[n]);
      for (int k = 0; k < 2000; ++k) ASSERT_EQ(cable.step(ends, 1e-3).status, CableStatus::kOk);
      EXPECT_LE(cable.energy_j(), e0 * (1.0 + 1e-9)) << "N=" << n << " EA=" << ea;
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Validation

void expect_rejected(const CableParams& p, const std::string& fragment) {
  try {
    validate(p);
    ADD_FAILURE() << "accepted, expected: " << fragment;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("must be"), std::string::npos) << e.what();
  }
}

TEST(CableValidate, AcceptsDefaultsAndInfiniteStiffness) {
  EXPECT_NO_THROW(validate(CableParams{}));
  EXPECT_NO_THROW(validate(paper_params(10, kInf)));
  EXPECT_NO_THROW(validate(paper_params(256)));
  CableParams p;
  p.damping_ratio = 0.0;
  EXPECT_NO_THROW(validate(p));
}

TEST(CableValidate, RejectsEachFieldByName) {
  const auto with = [](auto set) { CableParams p; set(p); return p; };
  expect_rejected(with([](CableParams& p) { p.length_m = -1.0; }), "cable.length_m = -1: must be > 0");
  expect_rejected(with([](CableParams& p) { p.length_m = 0.0; }), "cable.length_m = 0");
  expect_rejected(with([](CableParams& p) { p.length_m = kNaN; }), "cable.length_m = nan");
  expect_rejected(with([](CableParams& p) { p.length_m = kInf; }), "cable.length_m = inf");
  expect_rejected(with([](CableParams& p) { p.lambda_kgpm = -0.5; }), "cable.lambda_kgpm = -0.5");
  expect_rejected(with([](CableParams& p) { p.lambda_kgpm = kNaN; }), "cable.lambda_kgpm = nan");
  expect_rejected(with([](CableParams& p) { p.segments = 0; }), "cable.segments = 0");
  expect_rejected(with([](CableParams& p) { p.segments = -3; }), "cable.segments = -3");
  expect_rejected(with([](CableParams& p) { p.segments = 1001; }), "cable.segments = 1001");
  expect_rejected(with([](CableParams& p) { p.axial_stiffness_n = 0.0; }), "cable.axial_stiffness_n = 0");
  expect_rejected(with([](CableParams& p) { p.axial_stiffness_n = -kInf; }), "cable.axial_stiffness_n = -inf");
  expect_rejected(with([](CableParams& p) { p.axial_stiffness_n = kNaN; }), "cable.axial_stiffness_n = nan");
  expect_rejected(with([](CableParams& p) { p.damping_ratio = -0.1; }), "cable.damping_ratio = -0.1");
  expect_rejected(with([](CableParams& p) { p.damping_ratio = kNaN; }), "cable.damping_ratio = nan");
  expect_rejected(with([](CableParams& p) { p.damping_ratio = kInf; }), "cable.damping_ratio = inf");
  expect_rejected(with([](CableParams& p) { p.g_mps2 = 0.0; }), "cable.g_mps2 = 0");
  expect_rejected(with([](CableParams& p) { p.g_mps2 = kNaN; }), "cable.g_mps2 = nan");
  expect_rejected(with([](CableParams& p) { p.g_mps2 = kInf; }), "cable.g_mps2 = inf");
}

TEST(CableValidate, PrefixAndConstructor) {
  CableParams p;
  p.length_m = -1.0;
  try {
    validate(p, "scenario.cable");
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("scenario.cable.length_m = -1"), std::string::npos) << e.what();
  }
  EXPECT_THROW(LumpedMassCable{p}, std::invalid_argument);
  try {
    LumpedMassCable c(paper_params(10, kInf));
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("axial_stiffness_n = inf"), std::string::npos) << e.what();
  }
}

TEST(CableStatus, Names) {
  EXPECT_STREQ(to_string(CableStatus::kOk), "ok");
  EXPECT_STREQ(to_string(CableStatus::kTaut), "taut");
  EXPECT_STREQ(to_string(CableStatus::kNotConverged), "not_converged");
  EXPECT_STREQ(to_string(CableStatus::kInvalidInput), "invalid");
  EXPECT_STREQ(to_string(CableStatus::kNonFinite), "non_finite");
}

}  // namespace
}  // namespace tandem::core
