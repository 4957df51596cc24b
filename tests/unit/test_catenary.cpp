// Catenary solver (paper Section II-A, ERRATA-corrected) against an independent long-double solver.
//
// The reference below shares no code and no closed form with the library: it bisects the original
// transcendental equation sqrt(L^2 - h^2) = 2 a sinh(|dx| / (2a)) for a, bisects the two endpoint
// conditions Y(x0) = y0, Y(x) = y of Y = y_c + a cosh((X - x_c)/a) for x_c, and takes each end force as the
// tension w a cosh((X_end - x_c)/a) along the curve's tangent, pointing into the cable.
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tandem/core/catenary.hpp"

namespace {

using tandem::core::CatenaryParams;
using tandem::core::CatenaryResult2;
using tandem::core::CatenaryResult3;
using tandem::core::CatenaryStatus;
using tandem::core::solve_catenary;
using tandem::core::Vec2;
using tandem::core::Vec3;
using ld = long double;

// Named tolerances.
constexpr double kRelTol = 1e-9;         // forces and a vs. the independent solver
constexpr double kIdentityTol = 1e-12;   // identities that hold up to a few roundings
constexpr double kPrecisionUlps = 64.0;  // achieved accuracy: kPrecisionUlps eps (1 + L/slack)
constexpr double kPaperL = 10.0;
constexpr double kPaperLambda = 0.5;
constexpr double kPaperG = 9.81;

CatenaryParams paper_params() { return CatenaryParams{kPaperL, kPaperLambda, kPaperG}; }

// ------------------------------------------------------------------------------------------------
// Independent reference (long double).
// ------------------------------------------------------------------------------------------------
struct Reference {
  bool vertical{false};
  ld a{0}, xc{0}, yc{0};
  ld ft[2]{0, 0};  // force on tool
  ld fb[2]{0, 0};  // force on base
};

// sinh(z)/z - 1 without cancellation for small z.
ld sinhc_minus_1(ld z) {
  if (z < 0.5L) {
    const ld u = z * z;
    ld term = u / 6.0L, sum = 0.0L;
    for (int n = 1; n < 40 && term > 0.0L; ++n) {
      sum += term;
      term *= u / ((2.0L * n + 2.0L) * (2.0L * n + 3.0L));
    }
    return sum;
  }
  return std::sinh(z) / z - 1.0L;
}

template <class F>
ld bisect(F f, ld lo, ld hi) {  // f(lo) and f(hi) have opposite signs
  const bool lo_positive = f(lo) > 0;
  for (int i = 0; i < 400; ++i) {
    const ld mid = 0.5L * (lo + hi);
    if (mid == lo || mid == hi) break;
    if ((f(mid) > 0) == lo_positive) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return 0.5L * (lo + hi);
}

Reference reference(const Vec2& pb, const Vec2& pt, const CatenaryParams& prm) {
  Reference r;
  // Work relative to the base (exact in long double for our inputs) so that large coordinates do not
  // cost the reference digits when a is small; the vertex is translated back at the end.
  const ld X0 = pb.x(), Y0 = pb.y();
  const ld x0 = 0, y0 = 0, x = static_cast<ld>(pt.x()) - X0, y = static_cast<ld>(pt.y()) - Y0;
  const ld L = prm.length_m, w = static_cast<ld>(prm.lambda_kgpm) * static_cast<ld>(prm.g_mps2);
  const ld dx = x - x0, h = y - y0, X = std::fabs(dx), s = dx < 0 ? -1.0L : 1.0L;
  if (X == 0) {
    // The cable hangs folded; each side of the fold carries its own weight.
    r.vertical = true;
    r.ft[1] = -w * (L + h) / 2;
    r.fb[1] = -w * (L - h) / 2;
    return r;
  }
  // Original equation 2 a sinh(X/(2a)) = c, with X subtracted from both sides exactly so that the
  // near-taut residual is not lost to cancellation: X (sinh z / z - 1) = c - X = (L^2 - D^2)/(c + X).
  const ld c = std::sqrt((L - h) * (L + h));
  const ld D = std::sqrt(X * X + h * h);
  const ld c_minus_x = (L - D) * (L + D) / (c + X);
  const auto residual = [&](ld a) { return X * sinhc_minus_1(X / (2 * a)) - c_minus_x; };  // decreasing
  ld a_hi = X;
  while (residual(a_hi) > 0) a_hi *= 2;
  ld a_lo = a_hi;
  while (residual(a_lo) <= 0) a_lo /= 2;
  r.a = bisect(residual, a_lo, a_hi);

  // Endpoint conditions: y - y0 = a [cosh((x - xc)/a) - cosh((x0 - xc)/a)], monotone in xc.
  const ld xm = 0.5L * (x0 + x);
  const auto g = [&](ld xc) { return r.a * (std::cosh((x - xc) / r.a) - std::cosh((x0 - xc) / r.a)) - h; };
  ld span = r.a;
  while ((g(xm - span) > 0) == (g(xm + span) > 0) && span < 1e4L * (r.a + X)) span *= 2;
  r.xc = bisect(g, xm - span, xm + span);
  r.yc = y0 - r.a * std::cosh((x0 - r.xc) / r.a);

  // Tension T = w a cosh(.) along the unit tangent (1, sinh(.))/cosh(.), pointing into the cable.
  r.ft[0] = -s * w * r.a;
  r.ft[1] = -s * w * r.a * std::sinh((x - r.xc) / r.a);
  r.fb[0] = s * w * r.a;
  r.fb[1] = s * w * r.a * std::sinh((x0 - r.xc) / r.a);
  r.xc += X0;
  r.yc += Y0;
  return r;
}

ld norm2(ld a, ld b) { return std::sqrt(a * a + b * b); }

struct Deviation {
  double force{0};  // max over both ends of |F - F_ref| / |F_ref|
  double a{0};      // |a - a_ref| / a_ref
  double worst() const { return std::fmax(force, a); }
};

Deviation deviation(const CatenaryResult2& got, const Reference& ref) {
  Deviation d;
  const ld et = norm2(got.force_on_tool_n.x() - ref.ft[0], got.force_on_tool_n.y() - ref.ft[1]);
  const ld eb = norm2(got.force_on_base_n.x() - ref.fb[0], got.force_on_base_n.y() - ref.fb[1]);
  d.force = static_cast<double>(std::fmax(et / norm2(ref.ft[0], ref.ft[1]), eb / norm2(ref.fb[0], ref.fb[1])));
  d.a = ref.vertical ? std::fabs(got.a_m) : static_cast<double>(std::fabs(got.a_m - ref.a) / ref.a);
  return d;
}

struct Case {
  Vec2 base;
  Vec2 tool;
  CatenaryParams prm;
  double tol{kRelTol};
};

// Checks every case against the reference and prints the region's worst deviation.
double check_region(const char* region, const std::vector<Case>& cases) {
  Deviation worst;
  for (const Case& c : cases) {
    const CatenaryResult2 got = solve_catenary(c.base, c.tool, c.prm);
    EXPECT_EQ(got.status, CatenaryStatus::kOk) << region << " tool " << c.tool.transpose();
    if (got.status != CatenaryStatus::kOk) continue;
    const Reference ref = reference(c.base, c.tool, c.prm);
    const Deviation d = deviation(got, ref);
    EXPECT_LE(d.force, c.tol) << region << ": base " << c.base.transpose() << " tool " << c.tool.transpose()
                              << " L " << c.prm.length_m << " got tool force "
                              << got.force_on_tool_n.transpose() << " ref (" << static_cast<double>(ref.ft[0])
                              << ", " << static_cast<double>(ref.ft[1]) << ")";
    EXPECT_LE(d.a, c.tol) << region << ": tool " << c.tool.transpose() << " a " << got.a_m << " ref "
                          << static_cast<double>(ref.a);
    if (!ref.vertical) {
      const double scale = std::fabs(c.prm.length_m) + std::fabs(static_cast<double>(ref.xc));
      EXPECT_NEAR(got.vertex_m.x(), static_cast<double>(ref.xc), c.tol * scale) << region;
      EXPECT_NEAR(got.vertex_m.y(), static_cast<double>(ref.yc),
                  c.tol * (std::fabs(static_cast<double>(ref.yc)) + c.prm.length_m))
          << region;
    }
    // Beyond the 1e-9 requirement: the solver should be as accurate as the problem's conditioning
    // allows, i.e. a few tens of eps amplified by L/slack near taut (see NearTaut).
    const ld slack = c.prm.length_m - std::hypot(static_cast<ld>(c.tool.x()) - c.base.x(),
                                                 static_cast<ld>(c.tool.y()) - c.base.y());
    const double precision = kPrecisionUlps * DBL_EPSILON * static_cast<double>(1 + c.prm.length_m / slack);
    EXPECT_LE(d.worst(), precision) << region << ": tool " << c.tool.transpose() << " (precision)";
    worst.force = std::fmax(worst.force, d.force);
    worst.a = std::fmax(worst.a, d.a);
  }
  std::printf("[ region   ] %-28s max rel dev: force %.2e  a %.2e  (%zu cases)\n", region, worst.force, worst.a,
              cases.size());
  return worst.worst();
}

std::vector<Case> at_paper(const std::vector<Vec2>& tools) {
  std::vector<Case> v;
  for (const Vec2& t : tools) v.push_back({Vec2::Zero(), t, paper_params()});
  return v;
}

// ------------------------------------------------------------------------------------------------
// Regions.
// ------------------------------------------------------------------------------------------------
TEST(CatenaryReference, SelfCheckOfReference) {
  // The reference must itself satisfy the original equation and both endpoint conditions.
  const Vec2 tool(7, 2);
  const Reference r = reference(Vec2::Zero(), tool, paper_params());
  const ld lhs = std::sqrt(100.0L - 4.0L);
  const ld rhs = 2 * r.a * std::sinh(7.0L / (2 * r.a));
  EXPECT_LT(std::fabs(lhs - rhs) / lhs, 1e-15L);
  EXPECT_LT(std::fabs(r.yc + r.a * std::cosh((0 - r.xc) / r.a) - 0), 1e-15L);
  EXPECT_LT(std::fabs(r.yc + r.a * std::cosh((7 - r.xc) / r.a) - 2), 1e-15L);
}

TEST(CatenaryReference, PaperConfigurations) {
  check_region("paper (5,0) and (7,2)", at_paper({Vec2(5, 0), Vec2(7, 2)}));
  // The tension T^c = -force_on_tool (paper eq. 2) at the trajectory's end (7, 2), against the independent
  // long-double solution, and the statics identities: equal and opposite horizontal tensions, vertical supports
  // summing to the cable's weight.
  const auto r = solve_catenary(Vec2::Zero(), Vec2(7, 2), paper_params());
  const Reference ref = reference(Vec2::Zero(), Vec2(7, 2), paper_params());
  const double w = kPaperLambda * kPaperG;
  EXPECT_NEAR(r.a_m, static_cast<double>(ref.a), 1e-12 * r.a_m);
  EXPECT_NEAR(-r.force_on_tool_n.x(), static_cast<double>(-ref.ft[0]), 1e-12 * w * r.a_m);
  EXPECT_NEAR(-r.force_on_tool_n.y(), static_cast<double>(-ref.ft[1]), 1e-12 * w * kPaperL);
  EXPECT_GT(-r.force_on_tool_n.x(), 0.0);  // the cable pulls the tool back towards the base
  EXPECT_NEAR(r.force_on_tool_n.x(), -r.force_on_base_n.x(), 1e-12 * w * r.a_m);
  EXPECT_NEAR(r.force_on_tool_n.y() + r.force_on_base_n.y(), -w * kPaperL, 1e-12 * w * kPaperL);
  RecordProperty("paper_T_c_at_7_2_N", std::to_string(-r.force_on_tool_n.x()) + ", " +
                                           std::to_string(-r.force_on_tool_n.y()));
  // Symmetric span: both ends carry half the weight.
  const auto s = solve_catenary(Vec2::Zero(), Vec2(5, 0), paper_params());
  EXPECT_NEAR(s.force_on_tool_n.y(), -0.5 * kPaperLambda * kPaperG * kPaperL, 1e-12);
  EXPECT_NEAR(s.vertex_m.x(), 2.5, 1e-12);
}

TEST(CatenaryReference, PrintedVertexFormulaIsWrong) {
  // ERRATA item 2: y_c = y0 - a cosh((x - x_c)/a) (as printed) gives a wrong tension at (7, 2), off by
  // about 10 N. Check that our vertex reproduces the reference and that the printed form does not.
  const Vec2 tool(7, 2);
  const auto r = solve_catenary(Vec2::Zero(), tool, paper_params());
  const Reference ref = reference(Vec2::Zero(), tool, paper_params());
  const double w = kPaperLambda * kPaperG;
  const double yc_printed = 0.0 - r.a_m * std::cosh((tool.x() - r.vertex_m.x()) / r.a_m);
  const double ty_printed = w * std::sqrt(std::pow(tool.y() - yc_printed, 2) - r.a_m * r.a_m);
  const double ty_true = static_cast<double>(-ref.ft[1]);
  EXPECT_NEAR(-r.force_on_tool_n.y(), ty_true, 1e-9 * std::fabs(ty_true));
  EXPECT_GT(std::fabs(ty_printed - ty_true), 5.0);
}

TEST(CatenaryReference, ShallowSag) {
  auto cases = at_paper({Vec2(9.9, 0.5), Vec2(9.95, 0), Vec2(9.0, -3.0), Vec2(8.0, 5.5), Vec2(9.99, 0.1)});
  cases.push_back({Vec2(-3.5, 12.25), Vec2(96.5, 20.0), CatenaryParams{101.0, 0.02, 9.81}});
  cases.push_back({Vec2(1e5, -2e4), Vec2(1e5 + 999.0, -2e4 + 10.0), CatenaryParams{1000.0, 1.3, 9.81}});
  check_region("shallow sag", cases);
}

TEST(CatenaryReference, DeepSag) {
  auto cases = at_paper({Vec2(0.5, 1), Vec2(1e-3, 0), Vec2(0.2, -2), Vec2(2, 0), Vec2(0.05, 4.0)});
  cases.push_back({Vec2(1, 2), Vec2(1.3, 2.1), CatenaryParams{3.0, 0.1, 1.62}});
  check_region("deep sag (very slack)", cases);
}

TEST(CatenaryReference, NearVertical) {
  check_region("near vertical",
               at_paper({Vec2(1e-4, 3), Vec2(1e-6, -5), Vec2(1e-3, 9.9), Vec2(1e-9, 3), Vec2(2e-3, -9.99)}));
}

TEST(CatenaryReference, ExactlyVertical) {
  check_region("exactly vertical", at_paper({Vec2(0, 3), Vec2(0, -4), Vec2(0, 0), Vec2(0, 9.5)}));
  // Paper: T_x = 0, T_y = w (L + h)/2.
  const auto r = solve_catenary(Vec2(1, 1), Vec2(1, 4), paper_params());
  ASSERT_EQ(r.status, CatenaryStatus::kOk);
  const double w = kPaperLambda * kPaperG;
  EXPECT_EQ(r.force_on_tool_n.x(), 0.0);
  EXPECT_EQ(r.force_on_base_n.x(), 0.0);
  EXPECT_NEAR(r.force_on_tool_n.y(), -w * (kPaperL + 3.0) / 2, 1e-13);
  EXPECT_NEAR(r.force_on_base_n.y(), -w * (kPaperL - 3.0) / 2, 1e-13);
  EXPECT_EQ(r.a_m, 0.0);
}

TEST(CatenaryReference, NearTaut) {
  // Near taut the problem itself is ill-conditioned: a ~ 1/sqrt(slack), so dH/H ~ -1/2 dslack/slack.
  // The double inputs are exact for both solvers, but the library forms L - |P - P0| in double, which
  // carries about one ulp(L) of rounding; the expected deviation is thus ~ ulp(L) / (2 slack). The
  // tolerance stays kRelTol down to slack ~ 10 um and is widened to 8 eps L / slack below that.
  std::vector<Case> cases;
  const double slacks[] = {1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7};
  const double angles[] = {0.0, 0.3, -0.7, 1.2, -1.5, 2.5};
  for (double slack : slacks) {
    for (double th : angles) {
      const double dist = kPaperL - slack;
      const Vec2 tool(dist * std::cos(th), dist * std::sin(th));
      const double tol = std::fmax(kRelTol, 8.0 * DBL_EPSILON * kPaperL / slack);
      cases.push_back({Vec2::Zero(), tool, paper_params(), tol});
    }
  }
  check_region("near taut (slack 1cm..0.1um)", cases);
  std::vector<Case> mm;
  for (double th : angles) {
    const Vec2 tool((kPaperL - 1e-3) * std::cos(th), (kPaperL - 1e-3) * std::sin(th));
    mm.push_back({Vec2::Zero(), tool, paper_params()});
  }
  check_region("near taut, slack 1 mm", mm);
}

TEST(CatenaryReference, VertexOutsideSpanToolFarBelow) {
  // Tool well below the base and offset: the vertex lies beyond the tool and the cable pushes the
  // tool's end up (ERRATA item 3: T_y is negative, so the force on the tool is upward).
  const Vec2 tool(5, -8.4);
  check_region("vertex outside span", at_paper({tool, Vec2(3, -9.3), Vec2(-5, -8.4)}));
  const auto r = solve_catenary(Vec2::Zero(), tool, paper_params());
  ASSERT_EQ(r.status, CatenaryStatus::kOk);
  EXPECT_GT(r.force_on_tool_n.y(), 0.0);
  EXPECT_GT(r.vertex_m.x(), tool.x());
  EXPECT_LT(r.vertex_m.y(), tool.y());
  // Mirror: the base pushed up when it is far below the tool.
  const auto m = solve_catenary(Vec2::Zero(), Vec2(5, 8.4), paper_params());
  EXPECT_GT(m.force_on_base_n.y(), 0.0);
  EXPECT_LT(m.vertex_m.x(), 0.0);
}

TEST(CatenaryReference, ToolAboveBase) {
  check_region("tool above base", at_paper({Vec2(4, 6), Vec2(1, 9), Vec2(6, 7.5)}));
  const auto r = solve_catenary(Vec2::Zero(), Vec2(4, 6), paper_params());
  EXPECT_LT(r.force_on_tool_n.y(), r.force_on_base_n.y());  // the upper end carries more
}

TEST(CatenaryReference, NegativeDxAndMirrorSymmetry) {
  const std::vector<Vec2> tools = {Vec2(5, 0), Vec2(7, 2), Vec2(0.3, -4), Vec2(5, -8.4), Vec2(9.9, 0.5)};
  std::vector<Case> cases;
  for (const Vec2& t : tools) cases.push_back({Vec2(1, 2), Vec2(1 - t.x(), 2 + t.y()), paper_params()});
  check_region("negative dx", cases);
  for (const Vec2& t : tools) {
    const auto r = solve_catenary(Vec2::Zero(), t, paper_params());
    const auto m = solve_catenary(Vec2::Zero(), Vec2(-t.x(), t.y()), paper_params());
    EXPECT_DOUBLE_EQ(m.force_on_tool_n.x(), -r.force_on_tool_n.x());
    EXPECT_DOUBLE_EQ(m.force_on_tool_n.y(), r.force_on_tool_n.y());
    EXPECT_DOUBLE_EQ(m.force_on_base_n.x(), -r.force_on_base_n.x());
    EXPECT_DOUBLE_EQ(m.force_on_base_n.y(), r.force_on_base_n.y());
    EXPECT_DOUBLE_EQ(m.a_m, r.a_m);
    EXPECT_DOUBLE_EQ(m.vertex_m.x(), -r.vertex_m.x());
    EXPECT_DOUBLE_EQ(m.vertex_m.y(), r.vertex_m.y());
  }
}

TEST(CatenaryReference, RandomConfigurations) {
  std::mt19937_64 rng(20240611);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  std::vector<Case> cases;
  while (cases.size() < 400) {
    const double L = std::exp(4.0 * uni(rng));
    const Vec2 base(50.0 * uni(rng), 50.0 * uni(rng));
    const Vec2 off(L * uni(rng), L * uni(rng));
    if (off.norm() > L * (1.0 - 1e-4)) continue;
    cases.push_back({base, base + off, CatenaryParams{L, 0.1 + std::fabs(uni(rng)), 9.81}});
  }
  check_region("random (slack >= 1e-4 L)", cases);
}

// ------------------------------------------------------------------------------------------------
// Identities.
// ------------------------------------------------------------------------------------------------
std::vector<Vec2> identity_tools() {
  return {Vec2(5, 0),   Vec2(7, 2),    Vec2(9.9, 0.5),  Vec2(0.5, 1),   Vec2(1e-3, 0), Vec2(1e-4, 3),
          Vec2(5, -8.4), Vec2(-7, 2),  Vec2(4, 6),      Vec2(-0.2, -2), Vec2(9.999, 0), Vec2(3, -9.3)};
}

TEST(CatenaryIdentity, ForceBalance) {
  const double wl = kPaperLambda * kPaperG * kPaperL;
  for (const Vec2& t : identity_tools()) {
    const auto r = solve_catenary(Vec2(0.5, -1), Vec2(0.5, -1) + t, paper_params());
    ASSERT_EQ(r.status, CatenaryStatus::kOk);
    EXPECT_EQ(r.force_on_tool_n.x(), -r.force_on_base_n.x()) << t.transpose();  // equal and opposite
    const double scale = std::fmax(wl, std::fmax(std::fabs(r.force_on_tool_n.y()), std::fabs(r.force_on_base_n.y())));
    EXPECT_NEAR(r.force_on_tool_n.y() + r.force_on_base_n.y(), -wl, kIdentityTol * scale) << t.transpose();
    EXPECT_NEAR(r.horizontal_tension_n, kPaperLambda * kPaperG * r.a_m, kIdentityTol * r.horizontal_tension_n);
    EXPECT_NEAR(std::fabs(r.force_on_tool_n.x()), r.horizontal_tension_n, 0.0);
  }
}

TEST(CatenaryIdentity, CurveLengthAndEndpoints) {
  for (const Vec2& t : identity_tools()) {
    const Vec2 p0(2, 3);
    const Vec2 p1 = p0 + t;
    const auto r = solve_catenary(p0, p1, paper_params());
    ASSERT_EQ(r.status, CatenaryStatus::kOk);
    const ld a = r.a_m, xc = r.vertex_m.x(), yc = r.vertex_m.y();
    // Both endpoints on the curve Y = y_c + a cosh((X - x_c)/a).
    const ld y0c = yc + a * std::cosh((p0.x() - xc) / a);
    const ld y1c = yc + a * std::cosh((p1.x() - xc) / a);
    const double ytol = 1e-9 * static_cast<double>(std::fabs(yc) + kPaperL);
    EXPECT_NEAR(static_cast<double>(y0c), p0.y(), ytol) << t.transpose();
    EXPECT_NEAR(static_cast<double>(y1c), p1.y(), ytol) << t.transpose();
    // Arc length: sinh identity, and Simpson integration of sqrt(1 + Y'^2) = cosh((X - x_c)/a).
    const ld len = std::fabs(a * (std::sinh((p1.x() - xc) / a) - std::sinh((p0.x() - xc) / a)));
    EXPECT_NEAR(static_cast<double>(len), kPaperL, 1e-9 * kPaperL) << t.transpose();
    if (std::fabs(t.x()) > 0.1) {
      const int n = 20000;
      const ld hstep = (static_cast<ld>(p1.x()) - p0.x()) / n;
      ld sum = 0;
      for (int i = 0; i <= n; ++i) {
        const ld X = p0.x() + i * hstep;
        const ld slope = std::sinh((X - xc) / a);
        const ld wgt = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
        sum += wgt * std::sqrt(1 + slope * slope);
      }
      EXPECT_NEAR(static_cast<double>(std::fabs(sum * hstep / 3)), kPaperL, 1e-9 * kPaperL) << t.transpose();
    }
  }
}

TEST(CatenaryIdentity, ContinuityAsDxToZero) {
  const double w = kPaperLambda * kPaperG;
  for (double h : {3.0, -4.0, 0.0, 9.0}) {
    const auto v = solve_catenary(Vec2::Zero(), Vec2(0, h), paper_params());
    ASSERT_EQ(v.status, CatenaryStatus::kOk);
    EXPECT_NEAR(v.force_on_tool_n.y(), -w * (kPaperL + h) / 2, 1e-13);
    double prev = HUGE_VAL;
    for (double dx : {1e-2, 1e-4, 1e-6, 1e-9, 1e-12, 1e-15, 1e-100, 1e-300, 5e-324}) {
      const auto r = solve_catenary(Vec2::Zero(), Vec2(dx, h), paper_params());
      ASSERT_EQ(r.status, CatenaryStatus::kOk) << dx;
      const double dev = (r.force_on_tool_n - v.force_on_tool_n).norm() + (r.force_on_base_n - v.force_on_base_n).norm();
      EXPECT_LE(dev, prev * (1 + 1e-12) + 1e-300) << "dx " << dx << " h " << h;  // monotone approach
      prev = dev;
      if (dx <= 1e-9) {
        EXPECT_LT(dev, 1e-9 * w * kPaperL) << "dx " << dx;
      }
    }
  }
}

TEST(CatenaryIdentity, ScaleInvariance) {
  // Lengths x 2^k, lambda x 2^-k: identical forces, a x 2^k (the solver scales by exact powers of two).
  const Vec2 tool(7, 2);
  const auto r = solve_catenary(Vec2::Zero(), tool, paper_params());
  for (int k : {-900, -300, -20, 20, 300, 900}) {
    const double f = std::ldexp(1.0, k);
    const auto s = solve_catenary(Vec2::Zero(), Vec2(tool * f), CatenaryParams{kPaperL * f, kPaperLambda / f, kPaperG});
    ASSERT_EQ(s.status, CatenaryStatus::kOk) << k;
    EXPECT_NEAR(s.a_m / f, r.a_m, 1e-15 * r.a_m) << k;
    EXPECT_NEAR((s.force_on_tool_n - r.force_on_tool_n).norm(), 0.0, 1e-14 * r.force_on_tool_n.norm()) << k;
    EXPECT_NEAR((s.force_on_base_n - r.force_on_base_n).norm(), 0.0, 1e-14 * r.force_on_base_n.norm()) << k;
  }
}

TEST(CatenaryIdentity, TautAndStatusStrings) {
  const auto t = solve_catenary(Vec2::Zero(), Vec2(10, 0), paper_params());
  EXPECT_EQ(t.status, CatenaryStatus::kTaut);
  EXPECT_GT(std::string(t.error).size(), 0u);
  EXPECT_EQ(t.force_on_tool_n, Vec2::Zero());
  EXPECT_EQ(t.force_on_base_n, Vec2::Zero());
  EXPECT_EQ(solve_catenary(Vec2::Zero(), Vec2(6, 8), paper_params()).status, CatenaryStatus::kTaut);
  EXPECT_EQ(solve_catenary(Vec2::Zero(), Vec2(0, -10), paper_params()).status, CatenaryStatus::kTaut);
  EXPECT_EQ(solve_catenary(Vec2::Zero(), Vec2(20, 5), paper_params()).status, CatenaryStatus::kTaut);
  EXPECT_EQ(solve_catenary(Vec2::Zero(), Vec2(std::nextafter(10.0, 0.0), 0), paper_params()).status,
            CatenaryStatus::kOk);
  EXPECT_STREQ(tandem::core::to_string(CatenaryStatus::kOk), "ok");
  EXPECT_STREQ(tandem::core::to_string(CatenaryStatus::kTaut), "taut");
  EXPECT_STREQ(tandem::core::to_string(CatenaryStatus::kInvalidInput), "invalid");
  EXPECT_EQ(solve_catenary(Vec2::Zero(), Vec2(1, 0), CatenaryParams{-1, 0.5, 9.81}).status,
            CatenaryStatus::kInvalidInput);
  EXPECT_EQ(solve_catenary(Vec2::Zero(), Vec2(1, 0), CatenaryParams{10, 0, 9.81}).status,
            CatenaryStatus::kInvalidInput);
  EXPECT_EQ(solve_catenary(Vec2::Zero(), Vec2(1, 0), CatenaryParams{10, 0.5, -9.81}).status,
            CatenaryStatus::kInvalidInput);
  EXPECT_EQ(solve_catenary(Vec2(NAN, 0), Vec2(1, 0), paper_params()).status, CatenaryStatus::kInvalidInput);
}

// ------------------------------------------------------------------------------------------------
// 3-D.
// ------------------------------------------------------------------------------------------------
TEST(Catenary3d, ReducesTo2dInXzPlane) {
  for (const Vec2& t : identity_tools()) {
    const Vec2 b2(1, -2);
    const auto r2 = solve_catenary(b2, b2 + t, paper_params());
    const auto r3 = solve_catenary(Vec3(b2.x(), 4.5, b2.y()), Vec3(b2.x() + t.x(), 4.5, b2.y() + t.y()), paper_params());
    ASSERT_EQ(r3.status, r2.status);
    EXPECT_DOUBLE_EQ(r3.a_m, r2.a_m);
    EXPECT_DOUBLE_EQ(r3.force_on_tool_n.x(), r2.force_on_tool_n.x());
    EXPECT_EQ(r3.force_on_tool_n.y(), 0.0);
    EXPECT_DOUBLE_EQ(r3.force_on_tool_n.z(), r2.force_on_tool_n.y());
    EXPECT_DOUBLE_EQ(r3.force_on_base_n.x(), r2.force_on_base_n.x());
    EXPECT_DOUBLE_EQ(r3.force_on_base_n.z(), r2.force_on_base_n.y());
  }
}

TEST(Catenary3d, RotationInvarianceAboutZ) {
  const double wl = kPaperLambda * kPaperG * kPaperL;
  for (const Vec2& t : identity_tools()) {
    const double rho = std::fabs(t.x());
    const auto ref2 = solve_catenary(Vec2::Zero(), Vec2(rho, t.y()), paper_params());
    for (double phi : {0.0, 0.4, 1.0, 2.0, 3.0, -2.5, -0.9}) {
      const Vec3 base(3, -1, 2);
      const Vec3 u(std::cos(phi), std::sin(phi), 0.0);
      const Vec3 tool = base + rho * u + Vec3(0, 0, t.y());
      const auto r = solve_catenary(base, tool, paper_params());
      ASSERT_EQ(r.status, CatenaryStatus::kOk);
      // The rotated tool position is rounded to ~eps |base| absolute, i.e. eps |base| / rho relative to
      // the span: a near-vertical span inherits that input rounding.
      const double tol = 1e-12 + 4.0 * DBL_EPSILON * base.norm() / std::fmax(rho, 1e-300);
      EXPECT_NEAR(r.a_m, ref2.a_m, tol * ref2.a_m + 1e-300);
      EXPECT_NEAR(r.force_on_tool_n.z(), ref2.force_on_tool_n.y(), 1e-12 * wl);
      EXPECT_NEAR(r.force_on_base_n.z(), ref2.force_on_base_n.y(), 1e-12 * wl);
      const Vec3 ht(r.force_on_tool_n.x(), r.force_on_tool_n.y(), 0);
      EXPECT_NEAR((ht + ref2.horizontal_tension_n * u).norm(), 0.0, 1e-12 * wl);  // along -u at the tool
      const Vec3 sum = r.force_on_tool_n + r.force_on_base_n;
      EXPECT_NEAR(sum.x(), 0.0, 1e-14 * wl);
      EXPECT_NEAR(sum.y(), 0.0, 1e-14 * wl);
      EXPECT_NEAR(sum.z(), -wl, 1e-12 * std::fmax(wl, std::fabs(r.force_on_tool_n.z())));
    }
  }
}

TEST(Catenary3d, VerticalTautInvalid) {
  const double w = kPaperLambda * kPaperG;
  const auto v = solve_catenary(Vec3(1, 2, 3), Vec3(1, 2, 6), paper_params());
  ASSERT_EQ(v.status, CatenaryStatus::kOk);
  EXPECT_EQ(v.force_on_tool_n.x(), 0.0);
  EXPECT_EQ(v.force_on_tool_n.y(), 0.0);
  EXPECT_NEAR(v.force_on_tool_n.z(), -w * 13 / 2, 1e-13);
  EXPECT_NEAR(v.force_on_base_n.z(), -w * 7 / 2, 1e-13);
  EXPECT_EQ(solve_catenary(Vec3::Zero(), Vec3(6, 6, 6), paper_params()).status, CatenaryStatus::kTaut);
  EXPECT_EQ(solve_catenary(Vec3::Zero(), Vec3(INFINITY, 0, 0), paper_params()).status, CatenaryStatus::kInvalidInput);
  // Reference in the vertical plane.
  const Vec3 base(0.5, 0.5, 0.5), tool(3.5, -3.5, 1.5);
  const auto r = solve_catenary(base, tool, paper_params());
  const Reference ref = reference(Vec2::Zero(), Vec2(5, 1), paper_params());
  EXPECT_NEAR(r.a_m, static_cast<double>(ref.a), kRelTol * static_cast<double>(ref.a));
  EXPECT_NEAR(r.force_on_tool_n.z(), static_cast<double>(ref.ft[1]), kRelTol * std::fabs(static_cast<double>(ref.ft[1])));
  EXPECT_NEAR(r.force_on_tool_n.x(), static_cast<double>(ref.ft[0]) * 0.6, 1e-9);
  EXPECT_NEAR(r.force_on_tool_n.y(), -static_cast<double>(ref.ft[0]) * 0.8, 1e-9);
}

// ------------------------------------------------------------------------------------------------
// Robustness: garbage never yields NaN/Inf, and the status is right.
// ------------------------------------------------------------------------------------------------
bool finite2(const CatenaryResult2& r) {
  return std::isfinite(r.a_m) && std::isfinite(r.horizontal_tension_n) && r.vertex_m.allFinite() &&
         r.force_on_tool_n.allFinite() && r.force_on_base_n.allFinite();
}
bool finite3(const CatenaryResult3& r) {
  return std::isfinite(r.a_m) && std::isfinite(r.horizontal_tension_n) && r.force_on_tool_n.allFinite() &&
         r.force_on_base_n.allFinite();
}

TEST(CatenaryRobustness, GarbageNeverYieldsNaNOrInf) {
  const double inf = std::numeric_limits<double>::infinity();
  const double pool[] = {NAN,    inf,     -inf,    1e300,    -1e300,  1e-300, -1e-300, 0.0,    -0.0,
                         1.0,    -1.0,    10.0,    5e-324,   DBL_MAX, -DBL_MAX, 1e150,  1e-150, 0.5,
                         3.0,    7.0,     -7.0,    9.999999, 2.0,     1e-8,    1e8,    -1e-8,  DBL_MIN};
  constexpr int kPool = sizeof(pool) / sizeof(pool[0]);
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int> pick(0, kPool + 2);
  std::normal_distribution<double> gauss(0.0, 5.0);
  const auto draw = [&]() {
    const int i = pick(rng);
    if (i >= kPool) return gauss(rng);
    return pool[i];
  };
  int n_ok = 0, n_taut = 0, n_invalid = 0;
  for (int it = 0; it < 200000; ++it) {
    const Vec3 b(draw(), draw(), draw());
    const Vec3 t(draw(), draw(), draw());
    const CatenaryParams prm{draw(), (it % 3 == 0) ? draw() : 0.5, (it % 5 == 0) ? draw() : 9.81};
    const bool params_good = std::isfinite(prm.length_m) && prm.length_m > 0 && std::isfinite(prm.lambda_kgpm) &&
                             prm.lambda_kgpm > 0 && std::isfinite(prm.g_mps2) && prm.g_mps2 > 0;
    const auto r2 = solve_catenary(Vec2(b.x(), b.y()), Vec2(t.x(), t.y()), prm);
    const auto r3 = solve_catenary(b, t, prm);
    ASSERT_TRUE(finite2(r2)) << "2-D it " << it;
    ASSERT_TRUE(finite3(r3)) << "3-D it " << it;
    ASSERT_NE(r2.error, nullptr);
    const bool pos2_good = std::isfinite(b.x()) && std::isfinite(b.y()) && std::isfinite(t.x()) && std::isfinite(t.y());
    if (!params_good || !pos2_good) {
      ASSERT_EQ(r2.status, CatenaryStatus::kInvalidInput) << it;
    } else {
      const ld dist = std::hypot(static_cast<ld>(t.x()) - b.x(), static_cast<ld>(t.y()) - b.y());
      if (dist >= prm.length_m) {
        ASSERT_EQ(r2.status, CatenaryStatus::kTaut) << it;
      }
      if (dist < prm.length_m * (1 - 1e-12L)) {
        ASSERT_NE(r2.status, CatenaryStatus::kTaut) << it;
      }
    }
    if (r2.status == CatenaryStatus::kOk) {
      ++n_ok;
      const double wl = static_cast<double>(static_cast<ld>(prm.lambda_kgpm) * prm.g_mps2 * prm.length_m);
      const double scale = std::fmax(wl, std::fmax(std::fabs(r2.force_on_tool_n.y()), std::fabs(r2.force_on_base_n.y())));
      // Relative to the largest term, plus a few denormal steps for forces that underflow.
      const double tol = 1e-12 * scale + 8.0 * std::numeric_limits<double>::denorm_min();
      ASSERT_NEAR(r2.force_on_tool_n.y() + r2.force_on_base_n.y(), -wl, tol) << it;
      ASSERT_EQ(r2.force_on_tool_n.x(), -r2.force_on_base_n.x());
    } else if (r2.status == CatenaryStatus::kTaut) {
      ++n_taut;
      ASSERT_EQ(r2.force_on_tool_n, Vec2::Zero());
    } else {
      ++n_invalid;
      ASSERT_GT(std::string(r2.error).size(), 0u);
    }
    if (!params_good || !b.allFinite() || !t.allFinite()) {
      ASSERT_EQ(r3.status, CatenaryStatus::kInvalidInput);
    }
  }
  std::printf("[ garbage  ] ok %d, taut %d, invalid %d\n", n_ok, n_taut, n_invalid);
  EXPECT_GT(n_ok, 1000);
  EXPECT_GT(n_taut, 1000);
}

TEST(CatenaryRobustness, ExtremeButValid) {
  const double inf = std::numeric_limits<double>::infinity();
  (void)inf;
  struct X {
    Vec2 b, t;
    CatenaryParams p;
  };
  const X xs[] = {
      {Vec2::Zero(), Vec2(5e-324, 1), CatenaryParams{10, 0.5, 9.81}},           // denormal span
      {Vec2::Zero(), Vec2(1e-300, -9.999999999), CatenaryParams{10, 0.5, 9.81}},  // near-vertical, near taut
      {Vec2(1e300, 1e300), Vec2(1e300, 1e300) + Vec2(1e299, 0), CatenaryParams{1e300, 1e-300, 1}},
      {Vec2::Zero(), Vec2(1e-300, 0), CatenaryParams{1e-299, 1e300, 1}},
      {Vec2::Zero(), Vec2(5e-324, 0), CatenaryParams{DBL_MAX, 1e-300, 1e-8}},
      {Vec2::Zero(), Vec2(1, 0), CatenaryParams{1 + 1e-16 * 3, 0.5, 9.81}},  // within ulps of taut
      {Vec2::Zero(), Vec2(1e-200, 1e-200), CatenaryParams{5e-324 * 4, 1, 1}},
  };
  for (const X& x : xs) {
    const auto r = solve_catenary(x.b, x.t, x.p);
    EXPECT_TRUE(finite2(r)) << x.t.transpose();
    EXPECT_NE(r.status, CatenaryStatus::kInvalidInput) << x.t.transpose() << " " << r.error;
  }
  // Overflowing weight: reported, never Inf.
  const auto o = solve_catenary(Vec2::Zero(), Vec2(1e300, 0), CatenaryParams{DBL_MAX, DBL_MAX, 10});
  EXPECT_EQ(o.status, CatenaryStatus::kInvalidInput);
  EXPECT_TRUE(finite2(o));
}

}  // namespace
