#include "cable_node3d.hpp"

#include "tandem/dds/convert.hpp"
#include "tandem/dds/qos.hpp"

namespace tandem::cable_sim {

namespace td = tandem::dds;

CableNode3d::CableNode3d(const td::NodeConfig& opts, const core::Scenario& scenario, td::NodeSync& sync,
                         spdlog::logger& log)
    : td::StepNode(td::Role::kCable, opts, scenario, sync, log),
      step_(core::space_run_params(scenario)),
      base_in_(shell_.add_input<core::VehicleSample3>({"VehicleState3 from tandem-base-uav", td::Role::kBase})),
      tool_in_(shell_.add_input<core::VehicleSample3>({"VehicleState3 from tandem-tool-uav", td::Role::kTool})),
      out_(shell_, "CableState3", td::kCableResends) {
  td::Participant& p = open_link(opts, sync);
  out_.open(p, td::kCableState3Topic);
  // One topic per vehicle (security grants are per topic); a sample whose id disagrees with its topic is dropped.
  vehicle_reader_ = td::vehicle3_reader(p, td::kVehicleState3BaseTopic, core::VehicleId::kBase, limits_, shell_,
                                        base_in_, base_refusal_, log_);
  tool_vehicle_reader_ = td::vehicle3_reader(p, td::kVehicleState3ToolTopic, core::VehicleId::kTool, limits_, shell_,
                                             tool_in_, tool_refusal_, log_);
  // Readers of CableState3: tool, base, ground station.
  need_readers(out_, 3);
  need_writers(*vehicle_reader_, 1);
  need_writers(*tool_vehicle_reader_, 1);
  resend_while_waiting(out_);
  log_.info("3-D run: lockstep");
}

CableNode3d::~CableNode3d() {
  tool_vehicle_reader_.reset();
  vehicle_reader_.reset();
  out_.close();
  close_link();
}

std::string CableNode3d::step(std::int64_t k) {
  std::string error = step_.step(k, base_in_.sample(), tool_in_.sample());
  out_.keep(step_.result());
  return error;
}

void CableNode3d::close_step(std::int64_t) { out_.publish(step_.result(), log_); }

}  // namespace tandem::cable_sim
