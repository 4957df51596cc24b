// Base disturbances: each kind against its definition, the rate against the derivative of the value, the
// start time, and the planar pair of axes.
#include <gtest/gtest.h>

#include <cmath>

#include "tandem/core/disturbance.hpp"

using namespace tandem::core;

TEST(Disturbance, OffIsZeroAlways) {
  const AxisDisturbance d{DisturbanceKind::kOff, 5.0, 3.0, 1.0, 0.0};
  for (double t : {0.0, 0.5, 100.0}) {
    EXPECT_EQ(evaluate(d, t).value, 0.0);
    EXPECT_EQ(evaluate(d, t).rate, 0.0);
  }
}

TEST(Disturbance, SinusoidIsItsDefinitionFromTheStart) {
  const AxisDisturbance d{DisturbanceKind::kSinusoid, 0.1, 2.0, 0.3, 1.5};
  EXPECT_EQ(evaluate(d, 1.4999).value, 0.0);
  EXPECT_EQ(evaluate(d, 1.4999).rate, 0.0);
  EXPECT_DOUBLE_EQ(evaluate(d, 1.5).value, 0.1 * std::sin(0.3));
  for (double t = 1.5; t < 6.0; t += 0.37) {
    EXPECT_DOUBLE_EQ(evaluate(d, t).value, 0.1 * std::sin(2.0 * (t - 1.5) + 0.3));
    EXPECT_DOUBLE_EQ(evaluate(d, t).rate, 0.1 * 2.0 * std::cos(2.0 * (t - 1.5) + 0.3));
  }
}

TEST(Disturbance, RateIsTheDerivativeOfTheValue) {
  const AxisDisturbance d{DisturbanceKind::kSinusoid, 0.25, 3.0, -0.7, 0.0};
  const double h = 1e-5;
  for (double t = 0.1; t < 5.0; t += 0.29) {
    const double central = (evaluate(d, t + h).value - evaluate(d, t - h).value) / (2 * h);
    // Central difference error: A w^3 h^2 / 6 ~ 1e-10, plus rounding ~ 1e-11.
    EXPECT_NEAR(evaluate(d, t).rate, central, 1e-9) << "t = " << t;
  }
}

TEST(Disturbance, StepHoldsItsAmplitudeFromTheStart) {
  const AxisDisturbance d{DisturbanceKind::kStep, -0.4, 0.0, 0.0, 2.0};
  EXPECT_EQ(evaluate(d, 1.999).value, 0.0);
  EXPECT_EQ(evaluate(d, 2.0).value, -0.4);
  EXPECT_EQ(evaluate(d, 50.0).value, -0.4);
  EXPECT_EQ(evaluate(d, 50.0).rate, 0.0);
}

TEST(Disturbance, PlanarPairKeepsItsAxesApart) {
  PlanarDisturbance p;
  p.axis[0] = {DisturbanceKind::kSinusoid, 0.1, 1.0, 0.0, 0.0};
  p.axis[1] = {DisturbanceKind::kStep, 0.2, 0.0, 0.0, 0.0};
  EXPECT_EQ(p.value(M_PI / 2).x(), 0.1 * std::sin(M_PI / 2));
  EXPECT_EQ(p.value(M_PI / 2).y(), 0.2);
  EXPECT_EQ(p.rate(0.0).x(), 0.1);
  EXPECT_EQ(p.rate(0.0).y(), 0.0);
}

TEST(Disturbance, ValidateRefusesNonFiniteAndNegative) {
  EXPECT_THROW(validate(AxisDisturbance{DisturbanceKind::kSinusoid, NAN, 1.0, 0.0, 0.0}, "d"), std::invalid_argument);
  EXPECT_THROW(validate(AxisDisturbance{DisturbanceKind::kSinusoid, 0.1, -1.0, 0.0, 0.0}, "d"), std::invalid_argument);
  EXPECT_THROW(validate(AxisDisturbance{DisturbanceKind::kStep, 0.1, 0.0, 0.0, -1.0}, "d"), std::invalid_argument);
  EXPECT_NO_THROW(validate(AxisDisturbance{DisturbanceKind::kSinusoid, 0.1, 1.0, 0.0, 0.0}, "d"));
}
