#include "tool_node.hpp"

#include <spdlog/fmt/fmt.h>

#include "tandem/dds/convert.hpp"

namespace tandem::tool_uav {

namespace td = tandem::dds;
using Clock = std::chrono::steady_clock;

ToolNode::ToolNode(const td::NodeConfig& opts, const core::Scenario& scenario, core::ControllerKind kind,
                   td::NodeSync& sync, spdlog::logger& log)
    : SteppingNode(td::Role::kTool, opts, scenario, sync, log, core::to_string(kind)), logic_(core::tool_uav_params(scenario), kind) {
  state_writer_ = std::make_unique<td::Writer<msg::VehicleStatePubSubType>>(*participant_, td::kVehicleStateToolTopic,
                                                                            td::step_writer_qos());
  acks_ = std::make_unique<td::CommandAcks>(*participant_, td::Role::kTool);
  telemetry_writer_ = std::make_unique<td::Writer<msg::ToolTelemetryPubSubType>>(*participant_, td::kToolTelemetryTopic,
                                                                                td::step_writer_qos());
  vehicle_reader_ = std::make_unique<td::Reader<msg::VehicleStatePubSubType>>(
      *participant_, td::kVehicleStateBaseTopic, td::step_reader_qos(false), [this](const msg::VehicleState& m) { on_vehicle(m); });
  cable_reader_ = std::make_unique<td::Reader<msg::CableStatePubSubType>>(
      *participant_, td::kCableStateTopic, td::step_reader_qos(false), [this](const msg::CableState& m) { on_cable(m); });
  command_reader_ = std::make_unique<td::Reader<msg::TrajectoryCommandPubSubType>>(
      *participant_, td::kTrajectoryCommandTopic, td::command_reader_qos(),
      [this](const msg::TrajectoryCommand& m) { on_command(m); });
}

ToolNode::~ToolNode() {
  // Readers first: their callbacks use this object.
  command_reader_.reset();
  cable_reader_.reset();
  vehicle_reader_.reset();
  acks_.reset();
  telemetry_writer_.reset();
  state_writer_.reset();
}

// ---- DDS callbacks: convert, validate, file; in lockstep the one that completes a step runs it (StepGate) ----

void ToolNode::on_vehicle(const msg::VehicleState& m) {
  const core::VehicleSample s = td::from_msg(m);
  const td::Verdict v = td::check(s, core::VehicleId::kBase, limits_);
  accept(v, s, latest_base_, base_in_, /*wake_on_new=*/false);  // real time: a new CableState wakes the loop
}

void ToolNode::on_cable(const msg::CableState& m) {
  core::CableSample s;
  td::from_msg(m, s);
  const td::Verdict v = td::check(s, limits_);
  accept(v, std::move(s), latest_cable_, cable_in_);
}

void ToolNode::on_command(const msg::TrajectoryCommand& m) {
  td::PendingCommand<core::TrajectoryCommand> p{m.command_id(), td::from_msg(m), ""};
  if (std::string why = td::check(*p.cmd, limits_); !why.empty()) {
    p.reason = why;
    p.cmd.reset();
  }
  std::lock_guard<std::mutex> lk(sync_.mu);
  commands_.push_back(std::move(p));
}

bool ToolNode::ready_locked() const { return cable_in_.has(k_) && base_in_.has(k_); }

std::string ToolNode::missing_inputs_locked() const {
  const bool c = !cable_in_.has(k_), v = !base_in_.has(k_);
  return c && v ? "CableState from tandem-cable-sim nor VehicleState from tandem-base-uav"
         : c    ? "CableState from tandem-cable-sim"
                : "VehicleState from tandem-base-uav";
}

void ToolNode::step_locked(std::unique_lock<std::mutex>& lk) {
  const core::CableSample& cable = *cable_in_.find(k_);
  const core::VehicleSample base = *base_in_.find(k_);
  const std::int64_t k = k_;
  const std::int64_t n = scenario_.steps();
  // Stall detector: the longest time between two steps, logged at the end.
  const auto now = Clock::now();
  if (const double w = std::chrono::duration<double>(now - last_step_end_).count(); w > longest_wait_s_) {
    longest_wait_s_ = w;
    longest_wait_step_ = k;
  }
  apply_commands_locked(lk, k, base.p_m);  // a command takes effect at the next step this node processes
  const core::ToolTelemetry telemetry = logic_.advance(base, cable);
  const core::VehicleSample next = logic_.sample();
  if (cable.status != core::CableStatus::kOk) {
    error_ = std::string("cable: ") + core::to_string(cable.status) + " at step " + std::to_string(k);
  } else if (k + 1 < n && (!next.p_m.allFinite() || !next.v_mps.allFinite())) {
    error_ = "non-finite tool state at step " + std::to_string(k + 1);
  }
  k_ = k + 1;
  cable_in_.set_floor(k_);
  base_in_.set_floor(k_);
  stats_.steps = k_;
  const bool more = error_.empty() && k_ < n;
  if (more) out_.keep(next);
  else gate_.close();
  lk.unlock();
  if (more) publish_state(next, out_msg_);  // the exchange's critical path first, the recorder's telemetry after
  publish_telemetry(telemetry);
  lk.lock();
  last_step_end_ = Clock::now();
}

bool ToolNode::endpoints_matched() const {
  // Readers of our state (tandem/vehicle_state/tool_uav): cable, ground station (+ the base in dynamic mode).
  const int readers = scenario_.base.mode == core::BaseMode::kDynamic ? 3 : 2;
  return state_writer_->matched() >= readers && vehicle_reader_->matched() >= 1 && cable_reader_->matched() >= 1 &&
         command_reader_->matched() >= 1 && acks_->matched() >= 1 && telemetry_writer_->matched() >= 1;
}

// ---- worker side ----

void ToolNode::publish_state(const core::VehicleSample& s, msg::VehicleState& m) {
  td::to_msg(s, m);
  if (!state_writer_->write(m)) log_.warn("VehicleState {}: write timed out (recorder not keeping up?)", s.step);
}

void ToolNode::publish_telemetry(const core::ToolTelemetry& t) {
  td::to_msg(t, telemetry_msg_);
  if (!telemetry_writer_->write(telemetry_msg_)) log_.warn("ToolTelemetry {}: write timed out", t.step);
}

void ToolNode::resend_latest() {
  for (const auto& s : resends(out_, {-1, 0})) publish_state(s, resend_msg_);
}

void ToolNode::apply_commands(std::int64_t step, const core::Vec2& base_position_m) {
  std::unique_lock<std::mutex> lk(sync_.mu);
  apply_commands_locked(lk, step, base_position_m);
}

void ToolNode::apply_commands_locked(std::unique_lock<std::mutex>& lk, std::int64_t step, const core::Vec2& base_position_m) {
  apply_queued_locked(
      lk, commands_, step, *acks_,
      [&](const core::TrajectoryCommand& c) { return logic_.apply(c, base_position_m); },
      [](const core::TrajectoryCommand& c) {
        return c.hold ? std::string("hold") : std::to_string(c.waypoints.size()) + " waypoint(s)";
      });
}

int ToolNode::run() {
  return opts_.mode == td::Mode::kLockstep ? run_lockstep() : run_realtime();
}

int ToolNode::run_lockstep() {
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
  last_step_end_ = Clock::now();
  std::string error = drive_locked(lk);  // first: the note reads what the steps measured
  return end_run_locked(lk, t0, std::move(error),
                        fmt::format("; longest step wait {:.1f} ms (step {})", longest_wait_s_ * 1e3, longest_wait_step_));
}

int ToolNode::run_realtime() {
  std::unique_lock<std::mutex> lk(sync_.mu);
  const td::JoinResult join = join_locked(lk);
  if (!join.ok) return join.exit_status();
  const std::int64_t n = scenario_.steps();
  // From the ground station's start time: the same instant for every participant.
  td::Pacer pacer(join.t0, td::to_period(scenario_.control_period_s));
  // A stream whose newest sample is older than this has stopped. Without CableState the plant holds the
  // quasi-static catenary force (the model the controller cancels); without the base's state the controller
  // keeps the last base position it received. Neither ends the run: a vehicle in flight keeps flying.
  td::StaleWatch cable_watch(stale_steps(), "CableState", ": the plant holds the catenary estimate",
                             "; the plant uses the cable simulator again");
  td::StaleWatch base_watch(stale_steps(), "base VehicleState", ": the controller keeps the last base position");
  std::string error;
  std::int64_t estimated_steps = 0;
  for (std::int64_t k = 0; k < n; ++k) {
    lk.unlock();
    pacer.wait(k);
    const core::VehicleSample s = logic_.sample();
    publish_state(s, out_msg_);
    lk.lock();
    // The first cable sample needs our first state: tick 0 waits for it (bounded).
    error = tick_abort_locked(lk, k, [this] { return latest_cable_ && latest_base_; });
    if (!error.empty()) break;
    if (!latest_cable_ || !latest_base_) {
      error = no_first_input_error(!latest_cable_ ? "CableState from tandem-cable-sim" : "VehicleState from tandem-base-uav");
      break;
    }
    const bool on_estimate = cable_watch.update(k, latest_cable_->step, log_, [this] {
      const std::string lost = session_->lost_peer({td::Role::kCable});
      return lost.empty() ? std::string("stream stopped") : lost;
    });
    base_watch.update(k, latest_base_->step, log_);
    count_sample_ages(k, {latest_base_->step});
    if (!on_estimate) count_sample_ages(k, {latest_cable_->step});
    const std::optional<core::CableSample> cable = on_estimate ? std::nullopt : latest_cable_;
    const core::VehicleSample base = *latest_base_;
    lk.unlock();
    apply_commands(k, base.p_m);
    core::ToolTelemetry tel = logic_.advance(base, cable ? *cable : logic_.catenary_cable(base.p_m));
    tel.cable_estimated = on_estimate;
    publish_telemetry(tel);
    lk.lock();
    if (on_estimate) ++estimated_steps;
    pacer.count(k, stats_);
  }
  if (estimated_steps > 0)
    log_.warn("flew {} of {} steps on the catenary estimate (no CableState)", estimated_steps, stats_.steps);
  return end_run_locked(lk, pacer.t0(), std::move(error));
}

}  // namespace tandem::tool_uav
