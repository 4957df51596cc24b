// tandem-tool-uav: the tool UAV as a DDS participant (see docs/ARCHITECTURE.md).
#include "tool_node.hpp"
#include "tool_node3d.hpp"
#include "tandem/app/process.hpp"
#include "tandem/core/controller_kind.hpp"

int main(int argc, char** argv) {
  namespace ta = tandem::app;
  const ta::SteppingUsage usage{
      .about = "The tool UAV of SCENARIO (plant and controller) as a DDS participant: publishes its VehicleState and\n"
               "ToolTelemetry every step, reads the cable's CableState (plant) and the base's VehicleState (controller),\n"
               "applies TrajectoryCommands from the ground station through the domain guard (acked on CommandAck).\n"
               "The scenario's waypoints are loaded from the scenario itself.\n"
               "A 3-D scenario (dimension: 3) runs in lockstep on the 3-D topics (VehicleState3, CableState3,\n"
               "ToolTelemetry3), without TrajectoryCommands.\n",
      .stale_after = "a stream older than S s has stopped; without CableState the plant\n"
                     "                          holds the catenary force the controller cancels (0.05)\n"};
  return ta::stepping_main(argc, argv, tandem::dds::Role::kTool, usage,
                           [](const ta::NodeOptions& opts, const tandem::core::Scenario& scenario,
                              tandem::dds::NodeSync& sync, spdlog::logger& log) {
                             // --controller is checked by the parser; "" keeps the scenario's.
                             const auto kind =
                                 tandem::core::parse_controller_kind(opts.controller).value_or(scenario.tool.controller);
                             if (scenario.dimension == 3)
                               return ta::run_guarded<tandem::tool_uav::ToolNode3d>(log, opts, scenario, kind, sync,
                                                                                    log);
                             tandem::tool_uav::ToolNode node(opts, scenario, kind, sync, log);
                             return node.run();
                           });
}
