#include "tandem/sweep/draws.hpp"

#include <algorithm>
#include <cmath>

namespace tandem::sweep {

std::uint64_t mix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

std::uint64_t draw_seed(std::uint64_t seed, std::int64_t draw, const std::string& key) {
  std::uint64_t h = 1469598103934665603ULL;  // FNV-1a 64 of the key path
  for (const unsigned char c : key) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  return mix64(mix64(mix64(seed) ^ static_cast<std::uint64_t>(draw)) ^ h);
}

double unit_open(std::mt19937_64& engine) {
  return (static_cast<double>(engine() >> 11) + 0.5) * 0x1.0p-53;
}

double normal_cdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

double normal_quantile(double p) {
  // P. J. Acklam's algorithm (relative error < 1.15e-9), then one Halley step on Phi(x) - p.
  static constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02, -2.759285104469687e+02,
                                 1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                                 6.680131188771972e+01,  -1.328068155288572e+01};
  static constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                                 -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  static constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                                 3.754408661907416e+00};
  constexpr double p_low = 0.02425;
  double x;
  if (p < p_low) {
    const double q = std::sqrt(-2.0 * std::log(p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  } else if (p <= 1.0 - p_low) {
    const double q = p - 0.5, r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
  } else {
    const double q = std::sqrt(-2.0 * std::log1p(-p));
    x = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  }
  const double e = normal_cdf(x) - p;
  const double u = e * std::sqrt(2.0 * M_PI) * std::exp(0.5 * x * x);
  return x - u / (1.0 + 0.5 * x * u);
}

double truncated_normal_mass(double mean, double std, double lo, double hi) {
  double a = (lo - mean) / std, b = (hi - mean) / std;
  if (a > 0.0) {  // both bounds in the upper tail: the mirrored lower tail has the precision
    const double t = a;
    a = -b;
    b = -t;
  }
  return normal_cdf(b) - normal_cdf(a);
}

double truncated_normal(double mean, double std, double lo, double hi, double u) {
  double a = (lo - mean) / std, b = (hi - mean) / std;
  double sign = 1.0;
  if (a > 0.0) {
    const double t = a;
    a = -b;
    b = -t;
    sign = -1.0;
  }
  const double pa = normal_cdf(a), pb = normal_cdf(b);
  const double z = normal_quantile(pa + u * (pb - pa));
  return std::clamp(mean + sign * z * std, lo, hi);  // rounding at the bounds stays inside them
}

std::vector<double> scaled(const std::vector<double>& of, double factor) {
  std::vector<double> v(of.size());
  for (std::size_t i = 0; i < of.size(); ++i) v[i] = factor * of[i];
  // A positive factor keeps every triangle inequality of three positive elements, a <= b + c (an inertia's
  // principal moments, core::require_inertia), in exact arithmetic; the rounding of the products can break one
  // that `of` holds at equality (a flat body) by an ulp or two. Such an element is set to the sum, which is within two
  // ulps of its product, so that every draw of a valid inertia is valid.
  if (v.size() == 3 && of[0] > 0.0 && of[1] > 0.0 && of[2] > 0.0)
    for (std::size_t i = 0; i < 3; ++i) {
      const double a = of[i], b = of[(i + 1) % 3], c = of[(i + 2) % 3];
      const double rest = v[(i + 1) % 3] + v[(i + 2) % 3];
      if (a <= b + c && v[i] > rest) v[i] = rest;
    }
  return v;
}

Value distribution_value(const Distribution& d, double x) {
  if (d.of.empty()) return number_value(x);
  Value out;
  out.node = YAML::Node(YAML::NodeType::Sequence);
  out.node.SetStyle(YAML::EmitterStyle::Flow);
  std::string text;
  for (const double e : scaled(d.of, x)) {
    const Value n = number_value(e);
    out.node.push_back(n.node);
    text += (text.empty() ? "" : ", ") + n.text;
  }
  out.text = '[' + text + ']';
  return out;
}

Value draw_value(const Distribution& d, std::uint64_t seed, std::int64_t draw, const std::string& key) {
  std::mt19937_64 engine(draw_seed(seed, draw, key));
  const double u = unit_open(engine);
  switch (d.kind) {
    case Distribution::Kind::kUniform:
      return distribution_value(d, std::clamp(d.lo + (d.hi - d.lo) * u, d.lo, d.hi));
    case Distribution::Kind::kNormal:
      return distribution_value(d, truncated_normal(d.mean, d.std, d.lo, d.hi, u));
    case Distribution::Kind::kChoice:
      break;
  }
  const auto n = static_cast<double>(d.choices.size());
  const auto i = std::min(d.choices.size() - 1, static_cast<std::size_t>(u * n));
  return d.choices[i];
}

}  // namespace tandem::sweep
