// The controller kinds' one list (controller_kind.hpp), walked: each kind's name round-trips through the one
// parser, each builds its own controllers in both dimensions (no kind silently becomes another), and an unknown
// name or value is refused with a message that names every allowed kind.
#include <gtest/gtest.h>

#include <set>
#include <stdexcept>
#include <string>

#include "scenario_text.hpp"
#include "tandem/core/controller.hpp"
#include "tandem/core/controller3d.hpp"
#include "tandem/core/controller_kind.hpp"

namespace {

using namespace tandem::core;

TEST(ControllerKinds, EachNameRoundTripsAndBuildsItsOwnControllersInBothDimensions) {
  ASSERT_GE(kControllerKinds.size(), 2u);
  std::set<std::string> names;
  for (std::size_t i = 0; i < kControllerKinds.size(); ++i) {
    const ControllerKindEntry& e = kControllerKinds[i];
    SCOPED_TRACE(e.name);
    EXPECT_EQ(static_cast<std::size_t>(e.kind), i);
    EXPECT_TRUE(names.insert(e.name).second) << "a second kind named " << e.name;
    EXPECT_STRNE(e.what, "");
    EXPECT_STREQ(to_string(e.kind), e.name);
    ASSERT_TRUE(parse_controller_kind(e.name).has_value());
    EXPECT_EQ(*parse_controller_kind(e.name), e.kind);
    EXPECT_EQ(make_controller(e.kind, ControllerParams{})->kind(), e.kind);
    EXPECT_EQ(make_controller3d(e.kind, Controller3dParams{})->kind(), e.kind);
  }
  // The two kinds the paper has, under the names the scenario files use.
  EXPECT_EQ(parse_controller_kind("sf"), ControllerKind::kStateFeedback);
  EXPECT_EQ(parse_controller_kind("ehgo"), ControllerKind::kEhgo);
}

TEST(ControllerKinds, AnyOtherNameIsRefusedNamingEveryAllowedKind) {
  for (const char* name : {"", "both", "EHGO", "sf ", " ehgo", "lqr", "unknown"})
    EXPECT_FALSE(parse_controller_kind(name).has_value()) << "'" << name << "'";
  // The allowed names, each once, in the list's order, joined as a sentence and as a usage text.
  std::string sentence, bars;
  for (std::size_t i = 0; i < kControllerKinds.size(); ++i) {
    const bool last = i + 1 == kControllerKinds.size();
    sentence += (i == 0 ? "" : last ? " or " : ", ") + std::string(kControllerKinds[i].name);
    bars += (i == 0 ? "" : "|") + std::string(kControllerKinds[i].name);
  }
  EXPECT_EQ(controller_names(), sentence);
  EXPECT_EQ(controller_names(), "sf or ehgo");
  EXPECT_EQ(controller_names("|", "|"), bars);
  // The scenario key's refusal names them all (tandem-sweep's controllers axis loads each value as this key).
  const std::string why = tandem::test::scenario_error(
      tandem::test::replace_first(tandem::test::scenario_text("paper.yaml"), "controller: ehgo", "controller: lqr"));
  EXPECT_EQ(why, "scenario.tool.controller = 'lqr': must be " + sentence);
}

TEST(ControllerKinds, AValueOutsideTheListIsRefusedNeverTakenForAnotherKind) {
  const auto outside = static_cast<ControllerKind>(kControllerKinds.size());
  EXPECT_STREQ(to_string(outside), "unknown");
  try {
    make_controller(outside, ControllerParams{});
    ADD_FAILURE() << "make_controller built a controller of an unknown kind";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "controller kind " + std::to_string(kControllerKinds.size()) + ": not one of " +
                                         controller_names());
  }
  EXPECT_THROW(make_controller3d(outside, Controller3dParams{}), std::invalid_argument);
}

}  // namespace
