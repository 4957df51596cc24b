#pragma once
/// @file controller_kind.hpp
/// The one parser of controller names, for the scenario key tool.controller and the --controller options of
/// tandem-sim and tandem-tool-uav.
#include <optional>
#include <string_view>

#include "tandem/core/controller.hpp"

namespace tandem::core {

/// "sf" or "ehgo" (the inverse of to_string(ControllerKind)); anything else gives std::nullopt, and the caller
/// names the allowed values (kControllerNames) in its own message.
std::optional<ControllerKind> parse_controller_kind(std::string_view name);
inline constexpr const char* kControllerNames = "sf or ehgo";

}  // namespace tandem::core
