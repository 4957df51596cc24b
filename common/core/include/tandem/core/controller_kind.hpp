#pragma once
/// @file controller_kind.hpp
/// The tool's controller kinds, listed once (TANDEM_CONTROLLER_KINDS below). Everything that names a kind
/// follows from that list: the enum ControllerKind, to_string, the one parser of names (parse_controller_kind,
/// for the scenario key tool.controller, the --controller options of tandem-sim and the four participants, and
/// tandem-sweep's controllers axis, which loads each value as tool.controller), the allowed names a refusal
/// lists (controller_names) and tandem-sim's --controller both (every kind, kControllerKinds).
///
/// A kind is added in one place: one line of the list (enumerator, name, what it is). The factories
/// (make_controller in controller.cpp, make_controller3d in controller3d.cpp) switch on the kind without a
/// default, in files that make -Wswitch an error, so a kind listed here without its controllers does not
/// compile; a value outside the list (a cast) is refused by them with std::invalid_argument, never taken for
/// another kind.
#include <array>
#include <optional>
#include <string>
#include <string_view>

namespace tandem::core {

// X(enumerator, name, what): the one list of kinds, in enum order.
#define TANDEM_CONTROLLER_KINDS(X)                                                            \
  X(kStateFeedback, "sf", "state feedback (3a), (3b), (5): true velocity and rate")          \
  X(kEhgo, "ehgo", "output feedback (10) with the extended high-gain observer (9)")

enum class ControllerKind {
#define TANDEM_CONTROLLER_KIND_ENUMERATOR(kind, name, what) kind,
  TANDEM_CONTROLLER_KINDS(TANDEM_CONTROLLER_KIND_ENUMERATOR)
#undef TANDEM_CONTROLLER_KIND_ENUMERATOR
};

/// One row of the list.
struct ControllerKindEntry {
  ControllerKind kind;
  const char* name;  ///< as the scenario file and --controller write it
  const char* what;  ///< for usage texts
};

/// Every kind, in enum order (kControllerKinds[i].kind == ControllerKind(i)).
inline constexpr auto kControllerKinds = std::to_array<ControllerKindEntry>({
#define TANDEM_CONTROLLER_KIND_ENTRY(kind, name, what) {ControllerKind::kind, name, what},
    TANDEM_CONTROLLER_KINDS(TANDEM_CONTROLLER_KIND_ENTRY)
#undef TANDEM_CONTROLLER_KIND_ENTRY
});

namespace detail {
constexpr bool controller_kinds_in_enum_order() {
  for (std::size_t i = 0; i < kControllerKinds.size(); ++i)
    if (static_cast<std::size_t>(kControllerKinds[i].kind) != i) return false;
  return true;
}
constexpr bool controller_names_distinct() {
  for (std::size_t i = 0; i < kControllerKinds.size(); ++i)
    for (std::size_t j = i + 1; j < kControllerKinds.size(); ++j)
      if (std::string_view(kControllerKinds[i].name) == kControllerKinds[j].name) return false;
  return true;
}
}  // namespace detail
static_assert(detail::controller_kinds_in_enum_order(), "kControllerKinds lists each kind once, in enum order");
static_assert(detail::controller_names_distinct(), "two controller kinds of one name");

/// The kind's name ("sf", "ehgo"); "unknown" for a value outside the list (a cast).
const char* to_string(ControllerKind k);

/// The kind of that name (the inverse of to_string); anything else gives std::nullopt, and the caller names the
/// allowed values (controller_names()) in its own message.
std::optional<ControllerKind> parse_controller_kind(std::string_view name);

/// The allowed names for a message or a usage text: "sf or ehgo" (a third kind: "sf, ehgo or lqr");
/// controller_names("|", "|") gives "sf|ehgo".
std::string controller_names(std::string_view separator = ", ", std::string_view last_separator = " or ");

}  // namespace tandem::core
