// The 3-D lumped-mass cable: bit-for-bit the planar cable when its ends stay in the x-z plane, the statics
// in a turned vertical plane against the node balance and the 3-D catenary, and the 3-D dynamics against
// the conservation laws that only a spatial chain has (angular momentum about the vertical axis).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <vector>

#include <Eigen/Geometry>

#include "tandem/core/cable.hpp"
#include "tandem/core/catenary.hpp"
#include "tandem/core/trajectory.hpp"

namespace tandem::core {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

CableParams paper_cable(int segments = 10, double ea = 1e5, double zeta = 0.5) {
  CableParams p;
  p.segments = segments;
  p.axial_stiffness_n = ea;
  p.damping_ratio = zeta;
  return p;
}

Vec3 embed(const Vec2& q) { return Vec3(q.x(), 0.0, q.y()); }

Eigen::Matrix3d rot_z(double a) {
  Eigen::Matrix3d r;
  r << std::cos(a), -std::sin(a), 0.0, std::sin(a), std::cos(a), 0.0, 0.0, 0.0, 1.0;
  return r;
}

// Same bits (== would accept -0 for +0, which is the same number; memcmp would not: compare values).
bool same(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

struct EmbeddingCheck {
  long mismatches{0};
  long nonzero_y{0};
};

void compare(const std::vector<Vec2>& a, const std::vector<Vec3>& b, EmbeddingCheck* c) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!same(a[i].x(), b[i].x()) || !same(a[i].y(), b[i].z())) ++c->mismatches;
    if (b[i].y() != 0.0) ++c->nonzero_y;
  }
}

void compare(const Vec2& a, const Vec3& b, EmbeddingCheck* c) {
  if (!same(a.x(), b.x()) || !same(a.y(), b.z())) ++c->mismatches;
  if (b.y() != 0.0) ++c->nonzero_y;
}

// The two ends of the paper's run, in the plane: base 0.1 sin t in both axes, tool (5, 0) -> (7, 2) and a
// faster swing, so that the chain moves in earnest (links go slack and taut).
void ends_at(double t, Vec2* pb, Vec2* vb, Vec2* pt, Vec2* vt) {
  *pb = Vec2(0.1 * std::sin(t), 0.1 * std::sin(t));
  *vb = Vec2(0.1 * std::cos(t), 0.1 * std::cos(t));
  *pt = Vec2(5.0 + 2.0 * std::sin(2.0 * t), 2.0 * (1.0 - std::cos(2.0 * t)));
  *vt = Vec2(4.0 * std::cos(2.0 * t), 4.0 * std::sin(2.0 * t));
}

void run_embedding(const CableParams& p, const Vec2& tool0, int steps, EmbeddingCheck* c) {
  LumpedMassCable planar(p);
  LumpedMassCable3 spatial(p);
  ASSERT_EQ(planar.init_static(Vec2::Zero(), tool0), CableStatus::kOk);
  ASSERT_EQ(spatial.init_static(Vec3::Zero(), embed(tool0)), CableStatus::kOk);
  compare(planar.nodes_m(), spatial.nodes_m(), c);
  const double dt = 0.001;
  for (int k = 0; k < steps; ++k) {
    CableEnds e2;
    ends_at(k * dt, &e2.p_base_m, &e2.v_base_mps, &e2.p_tool_m, &e2.v_tool_mps);
    e2.p_tool_m += tool0 - Vec2(5.0, 0.0);
    CableEnds3 e3{embed(e2.p_base_m), embed(e2.v_base_mps), embed(e2.p_tool_m), embed(e2.v_tool_mps)};
    const CableOutput o2 = planar.step(e2, dt);
    const CableOutput3 o3 = spatial.step(e3, dt);
    ASSERT_EQ(o2.status, o3.status);
    compare(o2.force_on_base_n, o3.force_on_base_n, c);
    compare(o2.force_on_tool_n, o3.force_on_tool_n, c);
    compare(planar.nodes_m(), spatial.nodes_m(), c);
    compare(planar.velocities_mps(), spatial.velocities_mps(), c);
    if (!same(planar.energy_j(), spatial.energy_j())) ++c->mismatches;
  }
}

TEST(Cable3d, EndsInTheXzPlaneReproduceThePlanarCableBitForBit) {
  // The paper's cable, an undamped one, a single link and many segments (more RK4 sub-steps), and a tool
  // start close under the base (a folded chain: the statics' slack-link branch).
  struct Case {
    const char* name;
    CableParams p;
    Vec2 tool0;
  };
  const Case cases[] = {{"paper", paper_cable(), Vec2(5.0, 0.0)},
                        {"undamped", paper_cable(10, 1e5, 0.0), Vec2(5.0, 0.0)},
                        {"one link", paper_cable(1, 1e5, 0.5), Vec2(5.0, -9.0)},
                        {"40 segments", paper_cable(40, 1e5, 0.5), Vec2(5.0, 0.0)},
                        {"folded", paper_cable(10, 1e5, 0.5), Vec2(0.3, -2.0)}};
  for (const Case& cs : cases) {
    EmbeddingCheck c;
    run_embedding(cs.p, cs.tool0, 3000, &c);
    EXPECT_EQ(c.mismatches, 0) << cs.name;
    EXPECT_EQ(c.nonzero_y, 0) << cs.name;
  }
}

TEST(Cable3d, StaticsInTheXzPlaneIsThePlanarStaticsForEitherDirection) {
  for (const double ea : {1e5, kInf}) {
    for (const Vec2& tool : {Vec2(5.0, 0.0), Vec2(-6.0, 2.0), Vec2(0.0, -4.0), Vec2(7.0, 2.0)}) {
      const CableParams p = paper_cable(10, ea);
      const Vec2 base(0.3, -0.2);
      const CableStatics s2 = solve_cable_statics(p, base, tool);
      const CableStatics3 s3 = solve_cable_statics(p, embed(base), embed(tool));
      ASSERT_EQ(s2.status, s3.status);
      EmbeddingCheck c;
      compare(s2.nodes_m, s3.nodes_m, &c);
      compare(s2.force_on_base_n, s3.force_on_base_n, &c);
      compare(s2.force_on_tool_n, s3.force_on_tool_n, &c);
      EXPECT_EQ(c.mismatches, 0) << "tool (" << tool.x() << ", " << tool.y() << ") EA " << ea;
      EXPECT_EQ(c.nonzero_y, 0);
    }
  }
}

// Balance of every interior node of a 3-D chain from the node positions alone (Hooke's law per link and the
// node weight): an independent check of the statics' embedding in a turned plane.
double worst_node_residual(const CableParams& p, const std::vector<Vec3>& x) {
  const int n = p.segments;
  const double l0 = p.length_m / n;
  const double mg = p.lambda_kgpm * l0 * p.g_mps2;
  const auto tension = [&](int i) {  // force of link i on node i
    const Vec3 d = x[i + 1] - x[i];
    const double l = d.norm();
    return Vec3(d / l * std::max(0.0, p.axial_stiffness_n * (l - l0) / l0));
  };
  double worst = 0.0;
  for (int j = 1; j < n; ++j) worst = std::max(worst, (tension(j) - tension(j - 1) + Vec3(0, 0, -mg)).norm());
  return worst;
}

TEST(Cable3d, StaticsInATurnedVerticalPlaneBalancesEveryNodeAndTurnsWithTheEnds) {
  const CableParams p = paper_cable(10, 1e5);
  const Vec3 base(0.4, -0.3, 1.0);
  const Vec3 rel(6.0, 0.0, 1.5);  // tool relative to the base, before turning
  const CableStatics3 ref = solve_cable_statics(p, base, base + rel);
  ASSERT_EQ(ref.status, CableStatus::kOk);
  const double weight = p.lambda_kgpm * p.length_m * p.g_mps2;
  for (const double a : {0.3, 1.0, M_PI / 2.0, 2.5, M_PI, -2.0, -M_PI / 2.0}) {
    const Eigen::Matrix3d r = rot_z(a);
    const CableStatics3 s = solve_cable_statics(p, base, base + r * rel);
    ASSERT_EQ(s.status, CableStatus::kOk) << a;
    EXPECT_LT(worst_node_residual(p, s.nodes_m), 1e-6 * weight) << a;
    for (std::size_t i = 0; i < s.nodes_m.size(); ++i)
      EXPECT_LT((s.nodes_m[i] - (base + r * (ref.nodes_m[i] - base))).norm(), 1e-12) << a << " node " << i;
    EXPECT_LT((s.force_on_tool_n - r * ref.force_on_tool_n).norm(), 1e-10 * weight) << a;
    EXPECT_LT((s.force_on_base_n - r * ref.force_on_base_n).norm(), 1e-10 * weight) << a;
    // The cable's weight is carried by the two ends; the horizontal pulls cancel.
    EXPECT_LT((s.force_on_base_n + s.force_on_tool_n - Vec3(0, 0, -weight)).norm(), 1e-9 * weight) << a;
    EXPECT_EQ(s.nodes_m.front(), base);
    EXPECT_EQ(s.nodes_m.back(), base + r * rel);
  }
}

TEST(Cable3d, StaticsApproachesThe3dCatenaryAtSecondOrder) {
  // Inextensible chain, ends in a turned plane: the end forces converge to the 3-D catenary's as 1/N^2.
  const Vec3 base(1.0, 2.0, 0.5);
  const Vec3 tool = base + rot_z(0.7) * Vec3(6.0, 0.0, 1.5);
  CatenaryParams cp;
  const CatenaryResult3 cat = solve_catenary(base, tool, cp);
  ASSERT_EQ(cat.status, CatenaryStatus::kOk);
  double prev = 0.0;
  for (const int n : {10, 20, 40}) {
    const CableStatics3 s = solve_cable_statics(paper_cable(n, kInf), base, tool);
    ASSERT_EQ(s.status, CableStatus::kOk);
    const double e = (s.force_on_tool_n - cat.force_on_tool_n).norm() / cat.force_on_tool_n.norm();
    if (n == 10) {
      EXPECT_LT(e, 0.01);
    }
    if (prev > 0.0) {
      EXPECT_NEAR(std::log2(prev / e), 2.0, 0.2) << "N=" << n;
    }
    prev = e;
  }
}

TEST(Cable3d, VerticalSpanAndBadInput) {
  const CableParams p = paper_cable(10, 1e5);
  const CableStatics3 v = solve_cable_statics(p, Vec3(1.0, 2.0, 0.0), Vec3(1.0, 2.0, -6.0));
  ASSERT_EQ(v.status, CableStatus::kOk);
  for (const Vec3& q : v.nodes_m) {
    EXPECT_EQ(q.x(), 1.0);
    EXPECT_EQ(q.y(), 2.0);
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(solve_cable_statics(p, Vec3(nan, 0, 0), Vec3(5, 0, 0)).status, CableStatus::kInvalidInput);
  EXPECT_EQ(solve_cable_statics(paper_cable(10, kInf), Vec3::Zero(), Vec3(6, 8, 0.5)).status, CableStatus::kTaut);
  LumpedMassCable3 c(p);
  EXPECT_EQ(c.init_static(Vec3::Zero(), Vec3(5, 1, 0)), CableStatus::kOk);
  CableEnds3 bad;
  bad.p_tool_m = Vec3(5, nan, 0);
  EXPECT_EQ(c.step(bad, 0.001).status, CableStatus::kInvalidInput);
}

// Angular momentum of the interior nodes about the vertical axis through the origin.
double lz(const LumpedMassCable3& c) {
  const double m = c.params().lambda_kgpm * c.params().length_m / c.params().segments;
  double s = 0.0;
  for (std::size_t j = 1; j + 1 < c.nodes_m().size(); ++j) s += m * c.nodes_m()[j].cross(c.velocities_mps()[j]).z();
  return s;
}

TEST(Cable3d, SwirlingChainConservesAngularMomentumAboutTheVerticalAndEnergy) {
  // Undamped chain; the tool end circles about the vertical through the base, which sets the chain
  // swirling like a skipping rope, then spirals smoothly onto that vertical and stays there. From then on
  // gravity (parallel to the axis) and the end forces (through points of the axis) exert no torque about
  // it: L_z is constant, and with fixed ends and no damping so is the energy. Both drift only by the RK4
  // error. L_z's shrinks ~16x when the sub-step is halved (measured 18x); the energy's less (measured 2.8x),
  // because links go slack and taut in this motion, where the tension-only force has a kink that costs
  // RK4 its order.
  const auto run = [](int substep_factor, double* lz_drift, double* e_drift, double* lz0_out) {
    const CableParams p = paper_cable(10, 2e3, 0.0);
    LumpedMassCable3 c(p);
    const double w = 3.0, r0 = 2.0, depth = 7.0;
    c.init_static(Vec3::Zero(), Vec3(r0, 0.0, -depth));
    const double dt = 0.002 / substep_factor;
    const int per_second = static_cast<int>(std::lround(1.0 / dt));
    for (int k = 0; k < 2 * per_second; ++k) {
      // Circle for 1 s, then the radius shrinks to 0 by the rest-to-rest profile over 1 s.
      const double t = k * dt;
      double prof[5];
      rest_to_rest_profile(t - 1.0, prof);
      const double r = r0 * (1.0 - prof[0]), rd = -r0 * prof[1];
      CableEnds3 e;
      e.p_tool_m = Vec3(r * std::cos(w * t), r * std::sin(w * t), -depth);
      e.v_tool_mps = Vec3(rd * std::cos(w * t) - r * w * std::sin(w * t), rd * std::sin(w * t) + r * w * std::cos(w * t), 0.0);
      c.step(e, dt);
    }
    CableEnds3 fixed;
    fixed.p_tool_m = Vec3(0.0, 0.0, -depth);
    const double lz0 = lz(c), e0 = c.energy_j();
    double worst_l = 0.0, worst_e = 0.0;
    for (int k = 0; k < 2 * per_second; ++k) {
      ASSERT_EQ(c.step(fixed, dt).status, CableStatus::kOk);
      worst_l = std::max(worst_l, std::abs(lz(c) - lz0));
      worst_e = std::max(worst_e, std::abs(c.energy_j() - e0));
    }
    *lz_drift = worst_l / std::abs(lz0);
    *e_drift = worst_e / std::abs(e0);
    *lz0_out = lz0;
  };
  double l1, e1, l2, e2, lz0;
  run(1, &l1, &e1, &lz0);
  run(2, &l2, &e2, &lz0);
  std::printf("swirl: L_z = %.4f kg m^2/s; relative drift over 2 s: L_z %.2e -> %.2e, energy %.2e -> %.2e "
              "(halved sub-step)\n", lz0, l1, l2, e1, e2);
  EXPECT_GT(std::abs(lz0), 1.0);  // the chain really swirls
  EXPECT_LT(l1, 1e-7);  // measured 1.5e-8
  EXPECT_LT(l2, l1 / 8.0);
  EXPECT_LT(e1, 1e-4);  // measured 2.4e-5
  EXPECT_LT(e2, e1 / 2.0);
}

TEST(Cable3d, TurnedRunIsTheTurnedRun) {
  // The same end motion turned about z: every node turns with it (to rounding, amplified by nothing).
  const CableParams p = paper_cable();
  const double a = 0.9;
  const Eigen::Matrix3d r = rot_z(a);
  LumpedMassCable3 c0(p), c1(p);
  c0.init_static(Vec3::Zero(), Vec3(5.0, 0.0, 0.0));
  c1.init_static(Vec3::Zero(), r * Vec3(5.0, 0.0, 0.0));
  double worst = 0.0, worst_f = 0.0;
  for (int k = 0; k < 3000; ++k) {
    Vec2 pb, vb, pt, vt;
    ends_at(k * 0.001, &pb, &vb, &pt, &vt);
    // Out of the plane as well: the tool also moves in y.
    CableEnds3 e{embed(pb), embed(vb), embed(pt) + Vec3(0, std::sin(k * 0.001), 0), embed(vt) + Vec3(0, std::cos(k * 0.001), 0)};
    CableEnds3 er{r * e.p_base_m, r * e.v_base_mps, r * e.p_tool_m, r * e.v_tool_mps};
    const CableOutput3 o0 = c0.step(e, 0.001);
    const CableOutput3 o1 = c1.step(er, 0.001);
    worst_f = std::max(worst_f, (o1.force_on_tool_n - r * o0.force_on_tool_n).norm());
    worst_f = std::max(worst_f, (o1.force_on_base_n - r * o0.force_on_base_n).norm());
    for (std::size_t i = 0; i < c0.nodes_m().size(); ++i)
      worst = std::max(worst, (c1.nodes_m()[i] - r * c0.nodes_m()[i]).norm());
  }
  std::printf("turned cable: worst node difference %.2e m, end force difference %.2e N\n", worst, worst_f);
  EXPECT_LT(worst, 1e-9);
  EXPECT_LT(worst_f, 1e-6);  // the forces are ~50 N and come from ~1e5 N/m springs
}

}  // namespace
}  // namespace tandem::core
