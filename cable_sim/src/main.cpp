// tandem-cable-sim: the cable simulator as a DDS participant (see docs/ARCHITECTURE.md).
#include "cable_node.hpp"
#include "tandem/app/process.hpp"

int main(int argc, char** argv) {
  return tandem::app::stepping_main<tandem::cable_sim::CableNode>(
      argc, argv, tandem::dds::Role::kCable,
      {.about = "The lumped-mass cable of SCENARIO as a DDS participant, driven by both vehicles' VehicleState: in\n"
                "lockstep it answers CableState k (forces on both ends, node positions, status) once it holds both\n"
                "vehicles' states k; in real time it steps with the latest states.\n"
                "A 3-D scenario (dimension: 3) runs the same way on the 3-D topics (VehicleState3, CableState3).\n",
       .resent = "the latest CableState"});
}
