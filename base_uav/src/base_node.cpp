#include "base_node.hpp"

#include "tandem/core/catenary.hpp"
#include "tandem/dds/convert.hpp"

namespace tandem::base_uav {

namespace td = tandem::dds;
using Clock = std::chrono::steady_clock;

BaseNode::BaseNode(const td::NodeConfig& opts, const core::Scenario& scenario, td::NodeSync& sync, spdlog::logger& log)
    : SteppingNode(td::Role::kBase, opts, scenario, sync, log), logic_(core::base_uav_params(scenario)),
      needs_tool_(scenario.base.mode == core::BaseMode::kDynamic) {
  state_writer_ = std::make_unique<td::Writer<msg::VehicleStatePubSubType>>(*participant_, td::kVehicleStateBaseTopic,
                                                                            td::step_writer_qos());
  acks_ = std::make_unique<td::CommandAcks>(*participant_, td::Role::kBase);
  // The kinematic (paper) base ignores the tool's state: it does not subscribe to it, which takes one
  // delivery per step off the lockstep exchange. The dynamic base needs it (catenary cancellation).
  if (needs_tool_) {
    vehicle_reader_ = std::make_unique<td::Reader<msg::VehicleStatePubSubType>>(
        *participant_, td::kVehicleStateToolTopic, td::step_reader_qos(false),
        [this](const msg::VehicleState& m) { on_vehicle(m); });
  }
  cable_reader_ = std::make_unique<td::Reader<msg::CableStatePubSubType>>(
      *participant_, td::kCableStateTopic, td::step_reader_qos(false), [this](const msg::CableState& m) { on_cable(m); });
  command_reader_ = std::make_unique<td::Reader<msg::DisturbanceCommandPubSubType>>(
      *participant_, td::kDisturbanceCommandTopic, td::command_reader_qos(),
      [this](const msg::DisturbanceCommand& m) { on_command(m); });
}

BaseNode::~BaseNode() {
  // Readers first: their callbacks use this object.
  command_reader_.reset();
  cable_reader_.reset();
  vehicle_reader_.reset();
  acks_.reset();
  state_writer_.reset();
}

// ---- DDS callbacks: convert, validate, file; in lockstep the one that completes a step runs it (StepGate) ----

void BaseNode::on_vehicle(const msg::VehicleState& m) {
  const core::VehicleSample s = td::from_msg(m);
  // tandem/vehicle_state/tool_uav carries vehicle id 1 only: anything else is dropped as a wrong id.
  const td::Verdict v = m.vehicle_id() != static_cast<std::uint8_t>(core::VehicleId::kTool)
                            ? td::Verdict::kBadId
                            : td::check(s, core::VehicleId::kTool, limits_);
  accept(v, s, latest_tool_, tool_in_, /*wake_on_new=*/false);  // real time: a new CableState wakes the loop
}

void BaseNode::on_cable(const msg::CableState& m) {
  core::CableSample s;
  td::from_msg(m, s);
  const td::Verdict v = td::check(s, limits_);
  accept(v, std::move(s), latest_cable_, cable_in_);
}

void BaseNode::on_command(const msg::DisturbanceCommand& m) {
  td::PendingCommand<core::DisturbanceCommand> p{m.command_id(), core::DisturbanceCommand{}, ""};
  if (!td::from_msg(m, *p.cmd, &p.reason)) p.cmd.reset();
  else if (std::string why = td::check(*p.cmd, limits_); !why.empty()) {
    p.reason = why;
    p.cmd.reset();
  }
  std::lock_guard<std::mutex> lk(sync_.mu);
  commands_.push_back(std::move(p));
}

bool BaseNode::ready_locked() const { return cable_in_.has(k_) && (!needs_tool_ || tool_in_.has(k_)); }

std::string BaseNode::missing_inputs_locked() const {
  const bool c = !cable_in_.has(k_), v = needs_tool_ && !tool_in_.has(k_);
  return c && v ? "CableState from tandem-cable-sim nor VehicleState from tandem-tool-uav"
         : c    ? "CableState from tandem-cable-sim"
                : "VehicleState from tandem-tool-uav";
}

void BaseNode::step_locked(std::unique_lock<std::mutex>& lk) {
  const core::CableSample& cable = *cable_in_.find(k_);
  const core::VehicleSample tool = tool_input_locked(k_);
  const std::int64_t k = k_;
  const std::int64_t n = scenario_.steps();
  apply_commands_locked(lk, k);  // a command takes effect at the next step this node processes
  logic_.advance(cable, tool);
  const core::VehicleSample next = logic_.sample();
  if (cable.status != core::CableStatus::kOk) {
    error_ = std::string("cable: ") + core::to_string(cable.status) + " at step " + std::to_string(k);
  } else if (k + 1 < n && (!next.p_m.allFinite() || !next.v_mps.allFinite())) {
    error_ = "non-finite base state at step " + std::to_string(k + 1);
  }
  k_ = k + 1;
  cable_in_.set_floor(k_);
  tool_in_.set_floor(k_);
  stats_.steps = k_;
  if (!error_.empty() || k_ >= n) {
    gate_.close();
    return;
  }
  out_.keep(next);
  lk.unlock();
  publish_state(next, out_msg_);
  lk.lock();
}

core::VehicleSample BaseNode::tool_input_locked(std::int64_t k) const {
  if (needs_tool_) return *tool_in_.find(k);
  core::VehicleSample unused;  // ignored by the kinematic base
  unused.step = k;
  return unused;
}

bool BaseNode::endpoints_matched() const {
  // Readers of our state (tandem/vehicle_state/base_uav): tool, cable, ground station; in dynamic mode we
  // also read the tool's topic (one writer).
  const bool vehicles = state_writer_->matched() >= 3 && (!needs_tool_ || vehicle_reader_->matched() >= 1);
  return vehicles && cable_reader_->matched() >= 1 && command_reader_->matched() >= 1 && acks_->matched() >= 1;
}

// ---- worker side ----

void BaseNode::publish_state(const core::VehicleSample& s, msg::VehicleState& m) {
  td::to_msg(s, m);
  if (!state_writer_->write(m)) log_.warn("VehicleState {}: write timed out (recorder not keeping up?)", s.step);
}

void BaseNode::resend_latest() {
  // The latest two (tandem/dds/lockstep.hpp): the kinematic base can be one step ahead of a tool that lost
  // our previous state.
  for (const auto& s : resends(out_, {-1, 0})) publish_state(s, resend_msg_);
}

void BaseNode::apply_commands(std::int64_t step) {
  std::unique_lock<std::mutex> lk(sync_.mu);
  apply_commands_locked(lk, step);
}

void BaseNode::apply_commands_locked(std::unique_lock<std::mutex>& lk, std::int64_t step) {
  apply_queued_locked(
      lk, commands_, step, *acks_, [this](const core::DisturbanceCommand& c) { return logic_.apply(c); },
      [](const core::DisturbanceCommand& c) { return "disturbance on axis " + std::to_string(c.axis); });
}

int BaseNode::run() {
  return opts_.mode == td::Mode::kLockstep ? run_lockstep() : run_realtime();
}

int BaseNode::run_lockstep() {
  std::unique_lock<std::mutex> lk(sync_.mu);
  if (const td::JoinResult join = join_locked(lk); !join.ok) return join.exit_status();
  const auto t0 = Clock::now();
  {
    const core::VehicleSample s0 = logic_.sample();
    out_.keep(s0);
    lk.unlock();
    publish_state(s0, out_msg_);
    lk.lock();
  }
  return end_run_locked(lk, t0, drive_locked(lk));
}

int BaseNode::run_realtime() {
  std::unique_lock<std::mutex> lk(sync_.mu);
  const td::JoinResult join = join_locked(lk);
  if (!join.ok) return join.exit_status();
  const std::int64_t n = scenario_.steps();
  // From the ground station's start time: the same instant for every participant.
  td::Pacer pacer(join.t0, td::to_period(scenario_.control_period_s));
  // A stopped stream does not end a real-time run (the vehicle keeps flying): the latest tool state is used,
  // and without CableState the dynamic base holds the quasi-static catenary force (the kinematic base
  // ignores the cable).
  td::StaleWatch cable_watch(stale_steps(), "CableState", needs_tool_ ? ": the plant holds the catenary estimate" : "");
  td::StaleWatch tool_watch(stale_steps(), "tool VehicleState");
  std::string error;
  for (std::int64_t k = 0; k < n; ++k) {
    lk.unlock();
    pacer.wait(k);
    const core::VehicleSample s = logic_.sample();
    publish_state(s, out_msg_);
    lk.lock();
    // The first cable sample needs our first state: tick 0 waits for it (bounded).
    error = tick_abort_locked(lk, k, [this] { return latest_cable_ && (latest_tool_ || !needs_tool_); });
    if (!error.empty()) break;
    if (!needs_tool_ && !latest_tool_) latest_tool_ = tool_input_locked(k);  // ignored by the kinematic base
    if (!latest_cable_ || !latest_tool_) {
      error = no_first_input_error(!latest_cable_ ? "CableState from tandem-cable-sim" : "VehicleState from tandem-tool-uav");
      break;
    }
    if (!needs_tool_) latest_tool_->step = k;
    const bool on_estimate = cable_watch.update(k, latest_cable_->step, log_);
    tool_watch.update(k, latest_tool_->step, log_);
    count_sample_ages(k, {latest_tool_->step});
    if (!on_estimate) count_sample_ages(k, {latest_cable_->step});
    core::CableSample cable = *latest_cable_;
    const core::VehicleSample tool = *latest_tool_;
    if (on_estimate) {
      const core::CatenaryResult2 cat = core::solve_catenary(logic_.sample().p_m, tool.p_m, scenario_.catenary());
      if (cat.status == core::CatenaryStatus::kOk) cable.force_on_base_n = cat.force_on_base_n;  // else: the last one
      cable.step = k;
    }
    lk.unlock();
    apply_commands(k);
    logic_.advance(cable, tool);
    lk.lock();
    pacer.count(k, stats_);
  }
  return end_run_locked(lk, pacer.t0(), std::move(error));
}

}  // namespace tandem::base_uav
