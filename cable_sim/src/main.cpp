// tandem-cable-sim: the cable simulator as a DDS participant (see docs/ARCHITECTURE.md).
#include "cable_node.hpp"
#include "tandem/app/process.hpp"

int main(int argc, char** argv) {
  namespace ta = tandem::app;
  namespace td = tandem::dds;
  const std::string usage = ta::stepping_usage(
      td::Role::kCable,
      {.about = "The lumped-mass cable of SCENARIO as a DDS participant, driven by both vehicles' VehicleState: in\n"
                "lockstep it answers CableState k (forces on both ends, node positions, status) once it holds both\n"
                "vehicles' states k; in real time it steps with the latest states.\n",
       .resent = "the latest CableState"});
  return ta::participant_main(argc, argv, td::Role::kCable, "tandem-cable-sim", usage,
                              [](const ta::NodeOptions& opts, const tandem::core::Scenario& scenario, td::NodeSync& sync,
                                 spdlog::logger& log) {
                                tandem::cable_sim::CableNode node(opts, scenario, sync, log);
                                return node.run();
                              });
}
