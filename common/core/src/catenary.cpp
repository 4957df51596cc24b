// Quasi-static catenary (paper Section II-A, corrected per shared/paper/ERRATA.md).
//
// Numerical plan (why it is written this way):
// - Every length is first scaled by an exact power of two so that L' lies in [1, 2). Scaling is exact, so
//   nothing is lost, and afterwards no square, product or quotient can overflow on a slack cable.
// - The transcendental equation sqrt(L^2 - h^2) = 2 a sinh(|dx| / (2a)) is solved for d = |dx| / (2a) as
//   sinh(d)/d = r with a safeguarded Newton (convex increasing residual: monotone from above, bracketed).
//   Above d = 1.5 it is solved in log form, ln(sinh d / d) = ln r = log1p(r - 1), because sinh overflows
//   long before the log form does (d reaches ~750 when |dx| is a denormal). Below d = 1.5 nothing can
//   overflow and the same root is found from sinh(d)/d - 1 = r - 1 by its (exact to rounding) series,
//   which costs no logarithm at all.
// - r - 1 is computed without cancellation from the factored form of the errata.
// - The initial guess is an explicit approximation of the inverse of sinh(d)/d (Chebyshev fits against a
//   40-digit reference: relative error <= 2e-12 up to ln r = 4, an asymptotic Lambert-W series beyond),
//   so one Newton step (two for very slack cables) reaches full precision.
// - Forces come from the overflow-free closed forms: H = w a, V1 = (w/2)(L + h coth d) at the tool,
//   V0 = (w/2)(L - h coth d) at the base; the vertex from x_c = x0 + s(|dx|/2 - a atanh(h/L)) and
//   y_c = y0 - sqrt(a^2 + (V0/w)^2) (= y0 - a cosh((x0 - x_c)/a), without the cosh).
#include "tandem/core/catenary.hpp"

#include <array>
#include <bit>
#include <cfloat>
#include <cmath>
#include <cstdint>

namespace tandem::core {

const char* to_string(CatenaryStatus s) {
  switch (s) {
    case CatenaryStatus::kOk:
      return "ok";
    case CatenaryStatus::kTaut:
      return "taut";
    case CatenaryStatus::kInvalidInput:
      return "invalid";
  }
  return "invalid";
}

namespace {

constexpr double kLn2 = 0.693147180559945309417232121458176568;

constexpr const char* kErrPosition = "non-finite end position";
constexpr const char* kErrLength = "length_m must be finite and > 0";
constexpr const char* kErrLambda = "lambda_kgpm must be finite and > 0";
constexpr const char* kErrGravity = "g_mps2 must be finite and > 0";
constexpr const char* kErrTaut = "taut: distance between the ends >= cable length, no catenary exists";
constexpr const char* kErrOverflow = "result not representable: forces or catenary parameter overflow double";

// Estrin evaluation of sum c[i] x^i (lowest degree first): shorter dependency chains than Horner, which
// matters because the whole solve is one long chain.
template <std::size_t N>
inline double poly(const std::array<double, N>& c, double x) {
  if constexpr (N == 1) {
    return c[0];
  } else {
    std::array<double, (N + 1) / 2> b{};
    for (std::size_t j = 0; j < N / 2; ++j) b[j] = c[2 * j] + c[2 * j + 1] * x;
    if constexpr (N % 2 == 1) b[N / 2] = c[N - 1];
    return poly(b, x * x);
  }
}

// Explicit approximations of the inverse of sinh(d)/d, fitted offline (Chebyshev, 40-digit reference).
// d / sqrt(6 e) as a polynomial in e = r - 1 on [0, 0.424] (max rel. error 2.0e-12).
constexpr std::array<double, 9> kGuessE = {
    0.9999999999980017,    -0.1499999992345922,   0.05732137995473266,
    -0.02854344392220352,  0.016132439221948246,  -0.009742587086670135,
    0.005854456451692454,  -0.0029723027977462753, 0.0008717333505237452};
// d / sqrt(6 q) as a polynomial in q = ln r on [0, 1] (max rel. error 2.6e-14).
constexpr std::array<double, 10> kGuessLow = {
    0.9999999999999735,     0.10000000000532462,     -0.003095238272355774,  -0.0006428548417134812,
    0.00022670340925879867, -2.2253140196534183e-05, -6.040275736285904e-06, 2.6521596852871975e-06,
    -4.1032058053232995e-07, 1.9965227915811047e-08};
// d / sqrt(6 q) as a polynomial in (q - 2.5) on [1, 4] (max rel. error 1.5e-12).
constexpr std::array<double, 12> kGuessMid = {
    1.2268915865764873,     0.0815800638851101,     -0.0033100287109914606, 0.00019612032616152255,
    8.81355845827167e-07,   -4.060307971611554e-06, 1.0399732592784785e-06, -1.7387371371545604e-07,
    1.9126046833074427e-08, -2.1099764305877727e-10, -6.554393732912345e-10, 1.5516595123784874e-10};

inline double guess_from_q(double q) {
  if (q <= 1.0) return std::sqrt(6.0 * q) * poly(kGuessLow, q);
  if (q <= 4.0) return std::sqrt(6.0 * q) * poly(kGuessMid, q - 2.5);
  // d - ln d = Q with Q = q + ln 2 (the e^{-2d} term is < 2e-6 here): asymptotic series of the
  // lower branch of Lambert W, five terms (relative error < 3e-5 for q > 4, shrinking with q).
  const double Q = q + kLn2;
  const double l2 = std::log(Q);
  const double iq = 1.0 / Q;
  return Q + l2 + l2 * iq * (1.0 + iq * (0.5 * (2.0 - l2) + iq * (6.0 - 9.0 * l2 + 2.0 * l2 * l2) / 6.0));
}

// S(u) = sinh(d)/d - 1 = u P(u) with P(u) = sum_{n>=1} u^{n-1}/(2n+1)!, u = d^2; dS/dd = 2 d Q(u) with
// Q(u) = sum n u^{n-1}/(2n+1)!. Eleven terms reach < 1e-18 relative for d <= 1.6.
constexpr std::array<double, 11> kSinhcP = {
    1.0 / 6.0,          1.0 / 120.0,           1.0 / 5040.0,           1.0 / 362880.0,
    1.0 / 39916800.0,   1.0 / 6227020800.0,    1.0 / 1307674368000.0,  1.0 / 355687428096000.0,
    1.0 / 121645100408832000.0, 1.0 / 51090942171709440000.0, 1.0 / 25852016738884976640000.0};
constexpr std::array<double, 11> kSinhcQ = {
    1.0 / 6.0,          2.0 / 120.0,           3.0 / 5040.0,           4.0 / 362880.0,
    5.0 / 39916800.0,   6.0 / 6227020800.0,    7.0 / 1307674368000.0,  8.0 / 355687428096000.0,
    9.0 / 121645100408832000.0, 10.0 / 51090942171709440000.0, 11.0 / 25852016738884976640000.0};

// Below d = 1.5 (r - 1 = e <= kSmallE) the series is exact to rounding and nothing can overflow.
constexpr double kSmallD = 1.5;
constexpr double kSmallE = 0.41951963672987833;  // sinh(1.5)/1.5 - 1

struct Eval {
  double res;   // residual of the equation at d
  double fp;    // its derivative (> 0)
  double coth;  // coth d, a by-product (needed for the forces)
};

struct SinhcSeries {
  double s, ds_dd, coth;
};
inline SinhcSeries sinhc_series(double d) {
  const double u = d * d;
  const double s = u * poly(kSinhcP, u);
  const double ds_dd = 2.0 * d * poly(kSinhcQ, u);
  // sinh d = d (1 + S), cosh d = d S' + 1 + S: coth without cancellation or another libm call.
  return {s, ds_dd, (d * ds_dd + 1.0 + s) / (d * (1.0 + s))};
}

// ln(sinh d / d) - q, its derivative coth d - 1/d, and coth d; no cancellation (small d) and no
// overflow (large d).
inline Eval log_sinhc_residual(double d, double q) {
  if (d <= kSmallD) {
    const SinhcSeries v = sinhc_series(d);
    return {std::log1p(v.s) - q, v.ds_dd / (1.0 + v.s), v.coth};
  }
  if (d <= 20.0) {
    const double ex = std::exp(d);
    const double ex2 = ex * ex;
    const double coth = (ex2 + 1.0) / (ex2 - 1.0);
    return {std::log(0.5 * (ex - 1.0 / ex) / d) - q, coth - 1.0 / d, coth};
  }
  // e^{-2d} < 5e-18: ln sinh d = d - ln 2 to double precision; coth d = 1.
  return {d - std::log(d) - kLn2 - q, 1.0 - 1.0 / d, 1.0};
}

struct Root {
  double d;
  double coth;
};

// Safeguarded Newton on a convex increasing residual: once an iterate lies above the root the
// iterates decrease monotonically; [lo, hi] brackets the root and catches anything rounding could
// throw outside it (then bisect).
template <class Residual>
inline Root newton(Residual&& residual, double d, double lo, double hi) {
  d = std::fmin(std::fmax(d, lo), hi);
  for (int it = 0; it < 100; ++it) {
    const Eval v = residual(d);
    if (v.res == 0.0) return {d, v.coth};
    if (v.res > 0.0) {
      hi = d;
    } else {
      lo = d;
    }
    double next = d - v.res / v.fp;
    if (next == d) return {d, v.coth};  // the correction is below one ulp
    const bool is_newton = next > lo && next < hi;
    if (!is_newton) next = 0.5 * (lo + hi);
    const double step = next - d;
    // Newton converges quadratically: after a step of relative size rho the error is about
    // kappa rho^2 with kappa = d f''/(2 f') <= 1/2, so rho <= 1e-8 leaves <= 5e-17 relative: the
    // next step would be below ~1e-16 relative (the "stop at relative step ~1e-15" criterion, without
    // paying for one more evaluation that would only confirm it). coth follows to first order
    // (d coth/dd = 1 - coth^2); the neglected term is O(step^2).
    const bool done = (is_newton && std::fabs(step) <= 1e-8 * next) || hi - lo <= 4.0 * DBL_EPSILON * hi;
    if (done) return {next, v.coth + (1.0 - v.coth * v.coth) * step};
    d = next;
  }
  return {d, 1.0 / std::tanh(d)};
}

// Root d of sinh(d)/d = r, e = r - 1 > 0 computed without cancellation, q = ln r = log1p(e) (q is only
// used, and only computed by the caller, when e > kSmallE; then e may be +inf if only q is known).
inline Root solve_d_small(double e) {
  // S(u) >= u/6 and, since consecutive series coefficients shrink by >= 20, S(u) <= (u/6)/(1 - u/20):
  // 6e/(1 + 0.3e) <= d^2 <= 6e. Widened by a few ulps against rounding.
  const double hi = std::sqrt(6.0 * e);
  const double lo = std::sqrt(6.0 * e / (1.0 + 0.3 * e)) * (1.0 - 8.0 * DBL_EPSILON);
  const auto residual = [e](double d) {
    const SinhcSeries v = sinhc_series(d);
    return Eval{v.s - e, v.ds_dd, v.coth};  // sinh(d)/d - r: same root, no log needed here
  };
  return newton(residual, hi * poly(kGuessE, e), lo, hi * (1.0 + 8.0 * DBL_EPSILON));
}

inline Root solve_d_log(double q, double e) {
  // ln(sinh d/d) <= d^2/6 and < d give lo; sinh d/d >= 1 + d^2/6 gives sqrt(6e); for d >= 1,
  // ln(sinh d/d) >= d - ln(2d) - 0.145 gives 2q + 2.
  const double lo = std::fmax(std::sqrt(6.0 * q), q) * (1.0 - 8.0 * DBL_EPSILON);
  double hi = 2.0 * q + 2.0;
  if (e < 1e300) hi = std::fmin(hi, std::sqrt(6.0 * e));
  const auto residual = [q](double d) { return log_sinhc_residual(d, q); };
  return newton(residual, guess_from_q(q), lo, hi * (1.0 + 8.0 * DBL_EPSILON));
}

// Product x*y*z of positive finite numbers without spurious intermediate overflow/underflow.
inline double product3(double x, double y, double z) {
  const double t = x * y;
  const double p = t * z;
  // Fast path unless an intermediate over- or underflowed (a denormal intermediate loses digits).
  if (t >= DBL_MIN && t <= DBL_MAX && p >= DBL_MIN && p <= DBL_MAX) return p;
  int ex = 0, ey = 0, ez = 0;
  const double mx = std::frexp(x, &ex), my = std::frexp(y, &ey), mz = std::frexp(z, &ez);
  return std::ldexp(mx * my * mz, ex + ey + ez);  // may still be +inf/0 if truly out of range
}

inline double clamp_finite(double v) { return std::isfinite(v) ? v : std::copysign(DBL_MAX, v); }

// Exact scaling by 2^-k, k the binary exponent of L (so L' = L 2^-k lies in [1, 2)). Multiplying by an
// exact power of two rounds exactly like scalbn; the libm call is only needed at the ends of the range.
struct Scaler {
  int k{0};
  double down_f{1.0};  // 2^-k
  double up_f{1.0};    // 2^k
  bool fast{true};
  explicit Scaler(double length) {
    const auto bits = std::bit_cast<std::uint64_t>(length);
    const int biased = static_cast<int>((bits >> 52) & 0x7ff);
    fast = biased >= 1 && biased <= 2045;  // normal L with 2^-k and 2^k both normal
    if (fast) {
      k = biased - 1023;
      down_f = std::bit_cast<double>(static_cast<std::uint64_t>(1023 - k) << 52);
      up_f = std::bit_cast<double>(static_cast<std::uint64_t>(1023 + k) << 52);
    } else {
      k = std::ilogb(length);
    }
  }
  double down(double v) const { return fast ? v * down_f : std::scalbn(v, -k); }
  double up(double v) const { return fast ? v * up_f : std::scalbn(v, k); }
};

// The planar problem in scaled units: horizontal span ax >= 0, height h (tool minus base), length ls.
struct Planar {
  CatenaryStatus status{CatenaryStatus::kInvalidInput};
  const char* error{""};
  bool vertical{false};
  double ax{0.0};      // horizontal span, scaled
  double a_s{0.0};     // a, scaled
  double hc{0.0};      // (h/L) coth d
  // Physical outputs.
  double a_m{0.0};
  double H{0.0};
  double V1{0.0};  // vertical support at the tool: force on tool is -V1
  double V0{0.0};  // vertical support at the base: force on base is -V0
};

inline Planar solve_planar(double ax, double h, double ls, double wl, const Scaler& sc) {
  Planar p;
  const double dist = std::sqrt(ax * ax + h * h);
  if (!(dist < ls)) {  // also catches +inf from huge separations
    p.status = CatenaryStatus::kTaut;
    p.error = kErrTaut;
    return p;
  }
  const double h_over_l = h / ls;
  p.status = CatenaryStatus::kOk;
  if (ax == 0.0) {  // vertical: the cable hangs folded; each end carries the weight on its side
    p.vertical = true;
    p.V1 = 0.5 * wl * (1.0 + h_over_l);
    p.V0 = 0.5 * wl * (1.0 - h_over_l);
    return p;
  }
  const double c = std::sqrt((ls - h) * (ls + h));  // sqrt(L^2 - h^2) > 0
  Root root;
  if (ax >= 1e-150) {
    const double e = (ls - dist) * (ls + dist) / (ax * (c + ax));  // r - 1, no cancellation
    root = (e <= kSmallE) ? solve_d_small(e) : solve_d_log(std::log1p(e), e);
  } else {
    // r = c/ax is astronomically large: ln r directly, no product that could underflow.
    root = solve_d_log(std::log(c) - std::log(ax), HUGE_VAL);
  }
  p.ax = ax;
  p.a_s = ax / (2.0 * root.d);
  p.hc = h_over_l * root.coth;
  p.H = wl * (p.a_s / ls);
  p.V1 = 0.5 * wl * (1.0 + p.hc);
  p.V0 = 0.5 * wl * (1.0 - p.hc);
  p.a_m = sc.up(p.a_s);
  return p;
}

struct Common {
  CatenaryStatus status{CatenaryStatus::kOk};
  const char* error{""};
  double wl{0.0};
};

/// The checks both solvers start with: the end positions (finite or not), then the parameters.
inline Common check_inputs(bool positions_finite, const CatenaryParams& prm) {
  Common c;
  if (!positions_finite) {
    c.status = CatenaryStatus::kInvalidInput;
    c.error = kErrPosition;
  } else if (!(std::isfinite(prm.length_m) && prm.length_m > 0.0)) {
    c.status = CatenaryStatus::kInvalidInput;
    c.error = kErrLength;
  } else if (!(std::isfinite(prm.lambda_kgpm) && prm.lambda_kgpm > 0.0)) {
    c.status = CatenaryStatus::kInvalidInput;
    c.error = kErrLambda;
  } else if (!(std::isfinite(prm.g_mps2) && prm.g_mps2 > 0.0)) {
    c.status = CatenaryStatus::kInvalidInput;
    c.error = kErrGravity;
  } else {
    c.wl = product3(prm.lambda_kgpm, prm.g_mps2, prm.length_m);
  }
  return c;
}

/// A result whose forces or catenary parameter overflowed double: reset to an invalid-input result.
template <class Result>
void reject_overflow(const Planar& p, Result* out) {
  if (!(std::isfinite(p.a_m) && std::isfinite(p.H) && std::isfinite(p.V0) && std::isfinite(p.V1))) {
    *out = Result{};
    out->status = CatenaryStatus::kInvalidInput;
    out->error = kErrOverflow;
  }
}

}  // namespace

CatenaryResult2 solve_catenary(const Vec2& p_base_m, const Vec2& p_tool_m, const CatenaryParams& params) {
  CatenaryResult2 out;
  const Common cm = check_inputs(std::isfinite(p_base_m.x()) && std::isfinite(p_base_m.y()) &&
                                     std::isfinite(p_tool_m.x()) && std::isfinite(p_tool_m.y()),
                                 params);
  if (cm.status != CatenaryStatus::kOk) {
    out.error = cm.error;
    return out;
  }
  const double x0 = p_base_m.x();
  const double y0 = p_base_m.y();
  const double dx = p_tool_m.x() - x0;  // may be +-inf for huge opposite coordinates: then taut
  const double h = p_tool_m.y() - y0;
  const double s = (dx < 0.0) ? -1.0 : 1.0;

  const Scaler sc(params.length_m);
  const double hs = sc.down(h);
  const double ls = sc.down(params.length_m);
  const Planar p = solve_planar(std::fabs(sc.down(dx)), hs, ls, cm.wl, sc);
  out.status = p.status;
  out.error = p.error;
  if (p.status != CatenaryStatus::kOk) return out;

  if (p.vertical) {
    // No vertex in the catenary sense; report the fold point (lowest point of the hanging cable).
    out.vertex_m = Vec2(x0, clamp_finite(y0 - 0.5 * (params.length_m - h)));
  } else {
    // x_c = x0 + s (|dx|/2 - a m), m = atanh(h/L) (ERRATA item 4).
    const double m = 0.5 * std::log((ls + hs) / (ls - hs));
    const double xc = x0 + s * sc.up(0.5 * p.ax - p.a_s * m);
    // y_c = y0 - a cosh((x0 - x_c)/a) (ERRATA item 2). With sinh((x0 - x_c)/a) = -s V0/H this is
    // y0 - sqrt(a^2 + (V0/w)^2): no cosh to overflow, every term bounded in scaled units.
    const double v0_over_w = 0.5 * ls * (1.0 - p.hc);
    const double yc = y0 - sc.up(std::sqrt(p.a_s * p.a_s + v0_over_w * v0_over_w));
    out.vertex_m = Vec2(clamp_finite(xc), clamp_finite(yc));
  }
  out.a_m = p.a_m;
  out.horizontal_tension_n = p.H;
  out.force_on_tool_n = Vec2(-s * p.H, -p.V1);
  out.force_on_base_n = Vec2(s * p.H, -p.V0);
  reject_overflow(p, &out);
  return out;
}

CatenaryResult3 solve_catenary(const Vec3& p_base_m, const Vec3& p_tool_m, const CatenaryParams& params) {
  CatenaryResult3 out;
  const Common cm = check_inputs(p_base_m.allFinite() && p_tool_m.allFinite(), params);
  if (cm.status != CatenaryStatus::kOk) {
    out.error = cm.error;
    return out;
  }
  const Scaler sc(params.length_m);
  const double ux = sc.down(p_tool_m.x() - p_base_m.x());
  const double uy = sc.down(p_tool_m.y() - p_base_m.y());
  const double h = sc.down(p_tool_m.z() - p_base_m.z());
  double rho = std::sqrt(ux * ux + uy * uy);
  if (rho < 1e-140 && (ux != 0.0 || uy != 0.0)) rho = std::hypot(ux, uy);  // squares underflowed
  const Planar p = solve_planar(rho, h, sc.down(params.length_m), cm.wl, sc);
  out.status = p.status;
  out.error = p.error;
  if (p.status != CatenaryStatus::kOk) return out;

  double hx = 0.0;
  double hy = 0.0;
  if (!p.vertical && std::isfinite(rho)) {
    hx = p.H * (ux / rho);
    hy = p.H * (uy / rho);
  }
  out.a_m = p.a_m;
  out.horizontal_tension_n = p.H;
  out.force_on_tool_n = Vec3(-hx, -hy, -p.V1);
  out.force_on_base_n = Vec3(hx, hy, -p.V0);
  reject_overflow(p, &out);
  return out;
}

}  // namespace tandem::core
