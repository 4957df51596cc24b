// tandem-tool-uav: the tool UAV as a DDS participant (see docs/ARCHITECTURE.md).
#include <iostream>

#include "tool_node.hpp"

namespace {
constexpr const char* kUsage =
    "usage: tandem-tool-uav --scenario FILE [options]\n"
    "\n"
    "The tool UAV of SCENARIO (plant and controller) as a DDS participant: publishes its VehicleState and\n"
    "ToolTelemetry every step, reads the cable's CableState (plant) and the base's VehicleState (controller),\n"
    "applies TrajectoryCommands from the ground station through the domain guard (acked on CommandAck).\n"
    "The scenario's waypoints are loaded from the scenario itself.\n"
    "\n"
    "options:\n"
    "  --scenario FILE         scenario (YAML); all four participants must load the same one\n"
    "  --domain N              DDS domain id (default 17)\n"
    "  --mode lockstep|realtime  lockstep (default): step k+1 waits for the cable's forces of step k;\n"
    "                          realtime: paced at the control period, latest samples used\n"
    "  --controller sf|ehgo    tracking controller (default: the scenario's tool.controller)\n"
    "  --log-dir DIR           also log to DIR/tandem-tool-uav.log\n"
    "  --dds-profile FILE      Fast DDS XML profile for the participant (else $TANDEM_DDS_PROFILE, else\n"
    "                          shared memory only with a 1.5 s lease)\n"
    "  --peer-timeout-s S      a peer silent for S seconds stops the run with an error (default 2)\n"
    "  --join-timeout-s S      give up waiting for the peers / the start after S seconds (default 30)\n"
    "  --resend-interval-s S   lockstep: re-publish the latest state after S seconds without progress (0.002)\n"
    "  --stale-after-s S       real time: a stream older than S s has stopped; without CableState the plant\n"
    "                          holds the catenary force the controller cancels (0.05)\n"
    "  --rt-priority N         SCHED_FIFO priority of every thread of this process, 0 = normal scheduling\n"
    "                          (default 20; without the permission it runs normally and says so). Lockstep:\n"
    "                          a hand-off is not preempted half-way; real time: periods are kept under load\n"
    "  --help                  this text\n"
    "exit status: 0 run completed, 1 run failed, 2 bad command line or scenario\n";
}

int main(int argc, char** argv) {
  namespace td = tandem::dds;
  return td::participant_main(argc, argv, td::Role::kTool, "tandem-tool-uav", kUsage,
                              [](const td::NodeOptions& opts, const tandem::core::Scenario& scenario, td::NodeSync& sync,
                                 spdlog::logger& log) {
                                tandem::core::ControllerKind kind = scenario.tool.controller;
                                if (opts.controller == "sf") kind = tandem::core::ControllerKind::kStateFeedback;
                                if (opts.controller == "ehgo") kind = tandem::core::ControllerKind::kEhgo;
                                tandem::tool_uav::ToolNode node(opts, scenario, kind, sync, log);
                                return node.run();
                              });
}
