// tandem-tool-uav: the tool UAV as a DDS participant (see docs/ARCHITECTURE.md).
#include "tool_node.hpp"
#include "tandem/app/process.hpp"

int main(int argc, char** argv) {
  return tandem::app::stepping_main<tandem::tool_uav::ToolNode>(
      argc, argv, tandem::dds::Role::kTool,
      {.about = "The tool UAV of SCENARIO (plant and controller) as a DDS participant: publishes its VehicleState and\n"
                "ToolTelemetry every step, reads the cable's CableState (plant) and the base's VehicleState (controller),\n"
                "applies TrajectoryCommands from the ground station through the domain guard (acked on CommandAck).\n"
                "The scenario's waypoints are loaded from the scenario itself.\n"
                "A 3-D scenario (dimension: 3) runs in lockstep on the 3-D topics (VehicleState3, CableState3,\n"
                "ToolTelemetry3) and applies TrajectoryCommand3 (waypoints with an optional yaw, hold) through the\n"
                "3-D domain guard, acked on CommandAck.\n",
       .stale_after = "a stream older than S s has stopped; without CableState the plant\n"
                      "                          holds the catenary force the controller cancels (0.05)\n"});
}
