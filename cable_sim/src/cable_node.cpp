#include "cable_node.hpp"

#include "tandem/dds/convert.hpp"

namespace tandem::cable_sim {

namespace td = tandem::dds;

namespace {

// Checked before the participant exists: a scenario that CableState cannot carry fails without joining the domain.
const core::Scenario& fits_cable_state(const core::Scenario& scenario) {
  if (static_cast<std::size_t>(scenario.cable.segments) + 1 > td::kMaxCableNodes) {
    throw std::invalid_argument("scenario.cable.segments = " + std::to_string(scenario.cable.segments) +
                                ": CableState carries at most " + std::to_string(td::kMaxCableNodes - 1) + " segments");
  }
  return scenario;
}

}  // namespace

CableNode::CableNode(const td::NodeConfig& opts, const core::Scenario& scenario, td::NodeSync& sync, spdlog::logger& log)
    : SteppingNode(td::Role::kCable, opts, fits_cable_state(scenario), sync, log), logic_(core::cable_sim_params(scenario)) {
  cable_writer_ = std::make_unique<td::Writer<msg::CableStatePubSubType>>(*participant_, td::kCableStateTopic,
                                                                          td::step_writer_qos());
  // One topic per vehicle (security grants are per topic); a sample whose id disagrees with its topic is dropped.
  vehicle_reader_ = std::make_unique<td::Reader<msg::VehicleStatePubSubType>>(
      *participant_, td::kVehicleStateBaseTopic, td::step_reader_qos(false),
      [this](const msg::VehicleState& m) { on_vehicle(m, core::VehicleId::kBase); });
  tool_vehicle_reader_ = std::make_unique<td::Reader<msg::VehicleStatePubSubType>>(
      *participant_, td::kVehicleStateToolTopic, td::step_reader_qos(false),
      [this](const msg::VehicleState& m) { on_vehicle(m, core::VehicleId::kTool); });
}

CableNode::~CableNode() {
  tool_vehicle_reader_.reset();
  vehicle_reader_.reset();
  cable_writer_.reset();
}

void CableNode::on_vehicle(const msg::VehicleState& m, core::VehicleId topic_vehicle) {
  const core::VehicleSample s = td::from_msg(m);
  // check() also drops a sample whose vehicle id is not its topic's (kBadId).
  const td::Verdict v = m.vehicle_id() != static_cast<std::uint8_t>(topic_vehicle) ? td::Verdict::kBadId
                                                                                 : td::check(s, topic_vehicle, limits_);
  const bool is_base = s.vehicle == core::VehicleId::kBase;
  accept(v, s, is_base ? latest_base_ : latest_tool_, is_base ? base_in_ : tool_in_);
}

void CableNode::step_locked(std::unique_lock<std::mutex>& lk) {
  const core::VehicleSample base = *base_in_.find(k_);
  const core::VehicleSample tool = *tool_in_.find(k_);
  const std::int64_t k = k_;
  const core::CableSample out = logic_.step(base, tool);
  out_.keep(out);
  k_ = k + 1;
  base_in_.set_floor(k_);
  tool_in_.set_floor(k_);
  stats_.steps = k_;
  if (out.status != core::CableStatus::kOk) {
    error_ = std::string("cable: ") + core::to_string(out.status) + " at step " + std::to_string(k);
  }
  if (!error_.empty() || k_ >= scenario_.steps()) gate_.close();
  lk.unlock();
  publish(out, out_msg_);
  lk.lock();
}

bool CableNode::endpoints_matched() const {
  return cable_writer_->matched() >= 3 && vehicle_reader_->matched() >= 1 && tool_vehicle_reader_->matched() >= 1;
}

void CableNode::publish(const core::CableSample& s, msg::CableState& m) {
  td::to_msg(s, m);
  if (!cable_writer_->write(m)) log_.warn("CableState {}: write timed out (recorder not keeping up?)", s.step);
}

void CableNode::resend_latest() {
  // The latest two (tandem/dds/lockstep.hpp): CableState k_ - 1 is the newest.
  for (const auto& s : resends(out_, {-2, -1})) publish(s, resend_msg_);
}

std::string CableNode::missing_inputs_locked() const {
  const bool b = !base_in_.has(k_), t = !tool_in_.has(k_);
  return std::string("VehicleState from ") +
         (b && t ? "tandem-base-uav nor tandem-tool-uav" : b ? "tandem-base-uav" : "tandem-tool-uav");
}

int CableNode::run() { return opts_.mode == td::Mode::kLockstep ? run_lockstep() : run_realtime(); }

int CableNode::run_lockstep() {
  std::unique_lock<std::mutex> lk(sync_.mu);
  if (const td::JoinResult join = join_locked(lk); !join.ok) return join.exit_status();
  const auto t0 = std::chrono::steady_clock::now();
  return end_run_locked(lk, t0, drive_locked(lk));
}

int CableNode::run_realtime() {
  std::unique_lock<std::mutex> lk(sync_.mu);
  const td::JoinResult join = join_locked(lk);
  if (!join.ok) return join.exit_status();
  const std::int64_t n = scenario_.steps();
  // Half a period after the vehicles: their state k has normally arrived when the cable steps k.
  const auto period = td::to_period(scenario_.control_period_s);
  td::Pacer pacer(join.t0 + period / 2, period);
  // A stopped vehicle stream does not end a real-time run: the cable keeps its end where it was last seen.
  td::StaleWatch base_watch(stale_steps(), "VehicleState from tandem-base-uav", ": its end stays where it was");
  td::StaleWatch tool_watch(stale_steps(), "VehicleState from tandem-tool-uav", ": its end stays where it was");
  std::string error;
  for (std::int64_t k = 0; k < n; ++k) {
    lk.unlock();
    pacer.wait(k);
    lk.lock();
    error = tick_abort_locked(lk, k, [this] { return latest_base_ && latest_tool_; });
    if (!error.empty()) break;
    if (!latest_base_ || !latest_tool_) {
      error = no_first_input_error(std::string("VehicleState from ") + (!latest_base_ ? "tandem-base-uav" : "tandem-tool-uav"));
      break;
    }
    base_watch.update(k, latest_base_->step, log_);
    tool_watch.update(k, latest_tool_->step, log_);
    count_sample_ages(k, {latest_base_->step, latest_tool_->step});
    const core::VehicleSample base = *latest_base_;
    const core::VehicleSample tool = *latest_tool_;
    lk.unlock();
    const core::CableSample out = logic_.step(base, tool);
    publish(out, out_msg_);
    lk.lock();
    pacer.count(k, stats_);
    if (out.status != core::CableStatus::kOk) {
      error = std::string("cable: ") + core::to_string(out.status) + " at step " + std::to_string(k);
      break;
    }
  }
  return end_run_locked(lk, pacer.t0(), std::move(error));
}

}  // namespace tandem::cable_sim
