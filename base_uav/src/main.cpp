// tandem-base-uav: the base UAV as a DDS participant (see docs/ARCHITECTURE.md).
#include "base_node.hpp"
#include "tandem/app/process.hpp"

int main(int argc, char** argv) {
  return tandem::app::stepping_main<tandem::base_uav::BaseNode>(
      argc, argv, tandem::dds::Role::kBase,
      {.about = "The base UAV of SCENARIO as a DDS participant: publishes its VehicleState every step, reads the cable's\n"
                "CableState and the tool's VehicleState, applies DisturbanceCommands from the ground station (acked on\n"
                "CommandAck). Scheduled disturbances come from the scenario (simulation time).\n"
                "A 3-D scenario (dimension: 3) runs the same way on the 3-D topics (VehicleState3, CableState3, and\n"
                "BaseTelemetry3 every step) and applies DisturbanceCommands on x, y and z by the same rules.\n"});
}
