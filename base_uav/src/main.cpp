// tandem-base-uav: the base UAV as a DDS participant (see docs/ARCHITECTURE.md).
#include "base_node.hpp"
#include "tandem/app/process.hpp"

int main(int argc, char** argv) {
  namespace ta = tandem::app;
  namespace td = tandem::dds;
  const std::string usage = ta::stepping_usage(
      td::Role::kBase,
      {.about = "The base UAV of SCENARIO as a DDS participant: publishes its VehicleState every step, reads the cable's\n"
                "CableState and the tool's VehicleState, applies DisturbanceCommands from the ground station (acked on\n"
                "CommandAck). Scheduled disturbances come from the scenario (simulation time).\n"});
  return ta::participant_main(argc, argv, td::Role::kBase, "tandem-base-uav", usage,
                              [](const ta::NodeOptions& opts, const tandem::core::Scenario& scenario, td::NodeSync& sync,
                                 spdlog::logger& log) {
                                tandem::base_uav::BaseNode node(opts, scenario, sync, log);
                                return node.run();
                              });
}
