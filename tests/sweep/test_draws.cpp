// Draws: deterministic in (seed, draw, key) only, and distributed as named (checked against closed forms).
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <set>

#include "tandem/sweep/draws.hpp"

using namespace tandem::sweep;

namespace {

Distribution uniform(double lo, double hi) {
  Distribution d;
  d.kind = Distribution::Kind::kUniform;
  d.lo = lo;
  d.hi = hi;
  return d;
}

Distribution normal(double mean, double std, double lo, double hi) {
  Distribution d;
  d.kind = Distribution::Kind::kNormal;
  d.mean = mean;
  d.std = std;
  d.lo = lo;
  d.hi = hi;
  return d;
}

double pdf(double x) { return std::exp(-0.5 * x * x) / std::sqrt(2.0 * M_PI); }

}  // namespace

TEST(Draws, TheEngineIsTheStandardOne) {
  // [rand.predef]: the 10000th output of a default-constructed mt19937_64 is 9981545732273789042.
  std::mt19937_64 e;
  e.discard(9999);
  EXPECT_EQ(e(), 9981545732273789042ULL);
}

TEST(Draws, UnitOpenNeverReachesZeroOrOne) {
  std::mt19937_64 e(1);
  for (int i = 0; i < 100000; ++i) {
    const double u = unit_open(e);
    ASSERT_GT(u, 0.0);
    ASSERT_LT(u, 1.0);
  }
}

TEST(Draws, NormalQuantileAgainstTabulatedValues) {
  // Phi^-1 at 0.975, 0.995, 0.8413447460685429 (= Phi(1)), 1e-10 (tables; Abramowitz & Stegun 26.2).
  EXPECT_NEAR(normal_quantile(0.975), 1.959963984540054, 1e-14);
  EXPECT_NEAR(normal_quantile(0.995), 2.5758293035489004, 1e-14);
  EXPECT_NEAR(normal_quantile(0.8413447460685429), 1.0, 1e-14);
  EXPECT_NEAR(normal_quantile(1e-10), -6.361340902404056, 1e-12);
  EXPECT_DOUBLE_EQ(normal_quantile(0.5), 0.0);
  for (double p = 1e-12; p < 1.0; p = p < 0.5 ? p * 3 : 1 - (1 - p) / 3) {
    EXPECT_NEAR(normal_cdf(normal_quantile(p)), p, 1e-15 + 1e-13 * std::min(p, 1 - p)) << p;
    if (1 - p < 1e-10) break;
  }
}

TEST(Draws, DependOnlyOnSeedDrawAndKey) {
  const Distribution d = uniform(1.2, 1.8);
  const Value a = draw_value(d, 7, 41, "tool.mass_kg");
  EXPECT_EQ(draw_value(d, 7, 41, "tool.mass_kg").text, a.text);      // again: the same
  EXPECT_NE(draw_value(d, 8, 41, "tool.mass_kg").text, a.text);      // another seed
  EXPECT_NE(draw_value(d, 7, 42, "tool.mass_kg").text, a.text);      // another draw
  EXPECT_NE(draw_value(d, 7, 41, "tool.inertia_kgm2").text, a.text); // another key: its own stream
  EXPECT_EQ(std::stod(a.text), *a.number);                           // the text reads back to the number
}

TEST(Draws, UniformMomentsAndBounds) {
  const Distribution d = uniform(1.2, 1.8);
  double sum = 0, sum2 = 0;
  constexpr int n = 20000;
  for (int j = 0; j < n; ++j) {
    const double v = *draw_value(d, 3, j, "k").number;
    ASSERT_GE(v, 1.2);
    ASSERT_LE(v, 1.8);
    sum += v;
    sum2 += v * v;
  }
  const double mean = sum / n, var = sum2 / n - mean * mean;
  // Closed form: mean 1.5, variance 0.36 / 12 = 0.03; 5 standard errors.
  EXPECT_NEAR(mean, 1.5, 5 * std::sqrt(0.03 / n));
  EXPECT_NEAR(var, 0.03, 5 * 0.03 * std::sqrt(0.8 / n));
}

TEST(Draws, TruncatedNormalMomentsAndBounds) {
  // N(10, 0.5^2) on [9.6, 12]: mean = mu + s (phi(a) - phi(b)) / Z, a = -0.8, b = 4, Z = Phi(b) - Phi(a).
  const double mu = 10, s = 0.5, lo = 9.6, hi = 12;
  const double a = (lo - mu) / s, b = (hi - mu) / s, z = normal_cdf(b) - normal_cdf(a);
  const double mean_exact = mu + s * (pdf(a) - pdf(b)) / z;
  const double var_exact = s * s * (1 + (a * pdf(a) - b * pdf(b)) / z - std::pow((pdf(a) - pdf(b)) / z, 2));
  const Distribution d = normal(mu, s, lo, hi);
  double sum = 0, sum2 = 0;
  constexpr int n = 20000;
  for (int j = 0; j < n; ++j) {
    const double v = *draw_value(d, 11, j, "cable.length_m").number;
    ASSERT_GE(v, lo);
    ASSERT_LE(v, hi);
    sum += v;
    sum2 += v * v;
  }
  const double mean = sum / n, var = sum2 / n - mean * mean;
  EXPECT_NEAR(mean, mean_exact, 5 * std::sqrt(var_exact / n));
  EXPECT_NEAR(var, var_exact, 5 * var_exact * std::sqrt(2.0 / n));
  EXPECT_NEAR(truncated_normal_mass(mu, s, lo, hi), z, 1e-15);
}

TEST(Draws, TruncatedNormalFarInTheUpperTail) {
  // [mu + 6 s, mu + 7 s]: Phi there is 1 - 1e-9; mirrored, the draws keep their spread inside the bounds.
  std::set<std::string> seen;
  for (int j = 0; j < 200; ++j) {
    const double v = truncated_normal(0.0, 1.0, 6.0, 7.0, (j + 0.5) / 200.0);
    ASSERT_GE(v, 6.0);
    ASSERT_LE(v, 7.0);
    seen.insert(std::to_string(v));
  }
  EXPECT_GT(seen.size(), 190u);
  // The median of the truncated tail: Q(x) = (Q(6) + Q(7)) / 2, with Q the upper tail (erfc).
  const double x = truncated_normal(0.0, 1.0, 6.0, 7.0, 0.5);
  const double q = [](double t) { return 0.5 * std::erfc(t / std::sqrt(2.0)); }(x);
  EXPECT_NEAR(q, 0.5 * (0.5 * std::erfc(6 / std::sqrt(2.0)) + 0.5 * std::erfc(7 / std::sqrt(2.0))), 1e-6 * q);
}

TEST(Draws, ChoiceIsUniformOverItsValues) {
  Distribution d;
  d.kind = Distribution::Kind::kChoice;
  for (const char* v : {"sf", "ehgo", "x"}) d.choices.push_back(value_of(YAML::Node(v)));
  std::map<std::string, int> count;
  constexpr int n = 30000;
  for (int j = 0; j < n; ++j) ++count[draw_value(d, 5, j, "tool.controller").text];
  ASSERT_EQ(count.size(), 3u);
  for (const auto& [v, c] : count) EXPECT_NEAR(c, n / 3.0, 5 * std::sqrt(n * (1 / 3.0) * (2 / 3.0))) << v;
}

// {scale: <factor>, of: [...]}: one drawn factor times the list, so an inertia's ratios are the plant's, and every
// draw of a valid inertia passes core::require_inertia (each moment at most the sum of the other two).
TEST(Draws, AScaledListIsTheListTimesOneDrawnFactor) {
  Distribution d = uniform(0.8, 1.2);
  d.of = {0.03, 0.03, 0.05};
  for (std::int64_t j = 0; j < 200; ++j) {
    const double f = draw_value(uniform(0.8, 1.2), 9, j, "k").number.value();  // the factor alone, same stream
    const Value v = draw_value(d, 9, j, "k");
    ASSERT_FALSE(v.number);
    ASSERT_TRUE(v.node.IsSequence());
    ASSERT_EQ(v.node.size(), 3u);
    for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(v.node[i].as<double>(), f * d.of[i]);
    const std::string a = number_value(f * 0.03).text, c = number_value(f * 0.05).text;
    EXPECT_EQ(v.text, std::string(1, '[') + a + ", " + a + ", " + c + ']');
  }
}

TEST(Draws, ScalingKeepsATriangleThatHoldsAtEquality) {
  // A flat body: Izz = Ixx + Iyy exactly. Over many factors, the rounded products would break the rule for some;
  // scaled() keeps it, and moves an element by at most two ulps of its product (the
  // sum of two rounded products, rounded).
  const std::vector<double> of = {0.1, 0.2, 0.1 + 0.2};
  int broken_by_rounding = 0;
  std::mt19937_64 engine(3);
  for (int n = 0; n < 20000; ++n) {
    const double f = 0.5 + unit_open(engine);
    const std::vector<double> v = scaled(of, f);
    if (f * of[2] > f * of[0] + f * of[1]) ++broken_by_rounding;
    EXPECT_LE(v[2], v[0] + v[1]) << f;
    EXPECT_LE(v[0], v[1] + v[2]) << f;
    EXPECT_LE(v[1], v[0] + v[2]) << f;
    EXPECT_LE(std::abs(v[2] - f * of[2]), 2 * (std::nextafter(f * of[2], 1e300) - f * of[2])) << f;
    EXPECT_EQ(v[0], f * of[0]);
  }
  EXPECT_GT(broken_by_rounding, 0);  // the case the rule is for occurs
  // A list that does not satisfy the rule (a position) is scaled as it is.
  EXPECT_EQ(scaled({5.0, 1.0, 1.0}, 2.0), (std::vector<double>{10.0, 2.0, 2.0}));
}
