// StationNode<D>'s construction and its endpoints' callbacks: the participant and session, D's streams and the
// command desk wired to the station's state (validate, file, notify; the plan the tool publishes).
#include "station_node.hpp"

#include "tandem/core/controller_kind.hpp"
#include "tandem/io/scenario_yaml.hpp"

namespace tandem::ground_station {

namespace td = tandem::dds;

template <class D>
StationNode<D>::StationNode(const app::NodeOptions& opts, const core::Scenario& scenario, td::NodeSync& sync,
                            spdlog::logger& log, bool overwrite)
    : opts_(opts),
      scenario_(scenario),
      hash_(io::scenario_hash(scenario)),
      sync_(sync),
      log_(log),
      overwrite_(overwrite),
      // Real time: a step is recorded once complete, or with what arrived once every stream is 2 x stale-after past it.
      assembly_({scenario.steps(), opts.mode == td::Mode::kRealtime, margin_steps(2.0 * opts.stale_after_s, scenario.control_period_s)}),
      alarms_(margin_steps(opts.stale_after_s, scenario.control_period_s), &StreamTable<D>::name) {
  limits_ = td::sample_limits(scenario);
  td::ParticipantConfig cfg;
  cfg.name = td::participant_name(td::Role::kGroundStation);
  cfg.domain = opts.domain;
  cfg.role_slot = static_cast<int>(td::Role::kGroundStation);
  cfg.profile_file = opts.dds_profile;
  cfg.lease_duration_s = opts.lease_s;
  cfg.announcement_period_s = opts.lease_s / 4.0;
  cfg.security_dir = opts.security_dir;
  cfg.security_role = td::security_role(td::Role::kGroundStation);
  participant_ = std::make_unique<td::Participant>(cfg);
  log_.info("DDS participant '{}' on domain {}; QoS: {}", cfg.name, cfg.domain, participant_->qos_origin());
  session_ = std::make_unique<td::Session>(*participant_, td::Role::kGroundStation, sync_.mu, sync_.cv, log_,
                                           opts.lease_s);
  // The run hash every peer compares (app::run_hash), and the run's controller, named when a peer's differs.
  session_->set_identity(opts.scenario_hash, opts.mode, core::to_string(scenario.tool.controller));
  desk_ = std::make_unique<CommandDesk<D>>(*participant_, limits_, log_, desk_host());
  streams_ = std::make_unique<StationStreams<D>>(
      *participant_, limits_, scenario.steps(), assembly_,
      [this](td::Verdict v, const std::function<Filed()>& file) { take(v, file); },
      [this](PlanOf<D>&& p, const std::string& why) { on_plan(std::move(p), why); });
}

template <class D>
StationNode<D>::~StationNode() {
  // The readers first: their callbacks use this object.
  streams_.reset();
  desk_.reset();
  session_.reset();
  participant_.reset();
}

template <class D>
DeskHost StationNode<D>::desk_host() {
  DeskHost h;
  h.mu = &sync_.mu;
  h.status = [this] {
    const char* ph = phase_ == Phase::kWaiting ? "waiting for the participants" : phase_ == Phase::kRunning ? "running" : "over";
    return std::string(ph) + ": " + std::to_string(assembly_.next()) + " of " + std::to_string(scenario_.steps()) +
           " steps recorded";
  };
  h.over = [this] { return phase_ == Phase::kOver; };
  h.stop = [this] {
    stop_requested_ = true;
    sync_.cv.notify_all();
  };
  h.step = [this] { return assembly_.next() > 0 ? assembly_.next() - 1 : std::int64_t{0}; };
  h.t_s = [this] { return assembly_.latest_t_s(); };
  h.event = [this](io::live::Event e) { note_event_locked(std::move(e)); };
  return h;
}

// ---- DDS callbacks: validate, store, notify ----

template <class D>
void StationNode<D>::take(td::Verdict v, const std::function<Filed()>& file) {
  bool wake = false;
  {
    std::lock_guard<std::mutex> lk(sync_.mu);
    if (v != td::Verdict::kOk) {
      drops_.count(v);
      return;
    }
    const Filed f = file();
    if (f == Filed::kDuplicate) ++drops_.duplicate;  // already recorded (a lockstep resend), or held
    if (f == Filed::kAhead) ++drops_.ahead;
    wake = f == Filed::kCompletesNext;
  }
  if (wake) sync_.cv.notify_all();  // the recorder's next step is complete
}

template <class D>
void StationNode<D>::on_plan(PlanOf<D>&& plan, const std::string& why) {
  std::lock_guard<std::mutex> lk(sync_.mu);
  if (!why.empty()) {
    // A plan the station cannot draw: counted, the first one logged; the scene keeps the plan before it.
    if (plans_refused_++ == 0) log_.warn("plan from {} not drawn: {}", td::participant_name(td::Role::kTool), why);
    return;
  }
  log_.info("plan from {}: from step {} (command {}), {} segment(s)", td::participant_name(td::Role::kTool), plan.step,
            plan.command_id, plan.segments.size());
  note_plan_locked(plan);
}

template <class D>
void StationNode<D>::set_live(live::LiveServer* server) {
  std::lock_guard<std::mutex> lk(sync_.mu);
  live_ = server;
}

template <class D>
void StationNode<D>::note_plan_locked(const PlanOf<D>& plan) {
  std::vector<Vec> path = plan.path_m();
  nlohmann::json points = nlohmann::json::array();
  for (const Vec& p : path) points.push_back(std::vector<double>(p.data(), p.data() + p.size()));
  plans_.push_back({{"step", plan.step}, {"t_s", plan.t_s}, {"command_id", plan.command_id}, {"path_m", points}});
  if (live_) live_->set_desired_path(path, plan.step);
  plan_changes_.push_back({plan.step, std::move(path)});
}

template <class D>
void StationNode<D>::note_event_locked(io::live::Event e) {
  if (live_) live_->event(e);
  events_.push_back(std::move(e));
}

template <class D>
bool StationNode<D>::endpoints_matched() const {
  // The run-control writer too: RUN_START must not go out before every peer's reader has matched it (under
  // loss, discovery of one endpoint can lag the others by a builtin heartbeat period, seconds).
  return session_->control_readers() >= 3 && streams_->vehicle_streams_matched() && streams_->cable_stream_matched() &&
         streams_->plan_matched() && desk_->matched();
}

template class StationNode<core::Planar>;
template class StationNode<core::Spatial>;

}  // namespace tandem::ground_station
