// tandem-base-uav: the base UAV as a DDS participant (see docs/ARCHITECTURE.md).
#include <iostream>

#include "base_node.hpp"

namespace {
constexpr const char* kUsage =
    "usage: tandem-base-uav --scenario FILE [options]\n"
    "\n"
    "The base UAV of SCENARIO as a DDS participant: publishes its VehicleState every step, reads the cable's\n"
    "CableState and the tool's VehicleState, applies DisturbanceCommands from the ground station (acked on\n"
    "CommandAck). Scheduled disturbances come from the scenario (simulation time).\n"
    "\n"
    "options:\n"
    "  --scenario FILE         scenario (YAML); all four participants must load the same one\n"
    "  --domain N              DDS domain id (default 17)\n"
    "  --mode lockstep|realtime  lockstep (default): step k+1 waits for the cable's forces of step k;\n"
    "                          realtime: paced at the control period, latest samples used\n"
    "  --log-dir DIR           also log to DIR/tandem-base-uav.log\n"
    "  --dds-profile FILE      Fast DDS XML profile for the participant (else $TANDEM_DDS_PROFILE, else\n"
    "                          shared memory only with a 1.5 s lease)\n"
    "  --peer-timeout-s S      a peer silent for S seconds stops the run with an error (default 2)\n"
    "  --join-timeout-s S      give up waiting for the peers / the start after S seconds (default 30)\n"
    "  --resend-interval-s S   lockstep: re-publish the latest state after S seconds without progress (0.002)\n"
    "  --stale-after-s S       real time: an input older than S s has stopped (logged; the latest is used) (0.05)\n"
    "  --rt-priority N         SCHED_FIFO priority of every thread of this process, 0 = normal scheduling\n"
    "                          (default 20; without the permission it runs normally and says so). Lockstep:\n"
    "                          a hand-off is not preempted half-way; real time: periods are kept under load\n"
    "  --help                  this text\n"
    "exit status: 0 run completed, 1 run failed, 2 bad command line or scenario\n";
}

int main(int argc, char** argv) {
  namespace td = tandem::dds;
  return td::participant_main(argc, argv, td::Role::kBase, "tandem-base-uav", kUsage,
                              [](const td::NodeOptions& opts, const tandem::core::Scenario& scenario, td::NodeSync& sync,
                                 spdlog::logger& log) {
                                tandem::base_uav::BaseNode node(opts, scenario, sync, log);
                                return node.run();
                              });
}
