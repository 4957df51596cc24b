// core::non_finite_successor: the one rule by which the base's and the tool's steps end a run on their own state.
#include <cstdint>
#include <limits>

#include <gtest/gtest.h>

#include "tandem/core/samples.hpp"
#include "tandem/core/samples3d.hpp"
#include "tandem/core/step_end.hpp"

namespace tandem::core {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(StepEnd, AFiniteSuccessorGoesOnInBothDimensions) {
  EXPECT_EQ(non_finite_successor(VehicleSample{}, 3, 10, "base"), "");
  EXPECT_EQ(non_finite_successor(VehicleSample3{}, 3, 10, "tool"), "");
}

TEST(StepEnd, ANonFinitePositionOrVelocityEndsTheRunNamingTheVehicleAndStepKPlusOne) {
  VehicleSample planar{};
  planar.p_m.y() = kNan;
  EXPECT_EQ(non_finite_successor(planar, 3, 10, "base"), "non-finite base state at step 4");
  VehicleSample3 spatial{};
  spatial.v_mps.z() = -kInf;
  EXPECT_EQ(non_finite_successor(spatial, 7, 10, "tool"), "non-finite tool state at step 8");
}

TEST(StepEnd, TheRunsLastSuccessorIsNotChecked) {
  VehicleSample3 s{};
  s.p_m.x() = kInf;
  EXPECT_EQ(non_finite_successor(s, 9, 10, "tool"), "");  // state 10 of a 10-step run is never published
  EXPECT_EQ(non_finite_successor(s, 8, 10, "tool"), "non-finite tool state at step 9");
}

}  // namespace
}  // namespace tandem::core
