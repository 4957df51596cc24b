#pragma once
/// @file station_node.hpp
/// tandem-ground-station's DDS node, once for both dimensions (D = core::Planar, core::Spatial; main.cpp's
/// core::with_dimension chooses D once): waits for the three other participants, checks they run the same scenario,
/// starts (or, in real time, rejoins) the run, files D's step streams into D's step assembly and records what it
/// releases into a run folder with D's io recorder (the files tandem-sim writes), raises the stream alarms,
/// draws the plan the tool publishes, takes operator commands and reports their acknowledgements, stops the run and
/// writes summary.json and tracking.png. It is composed of: StationStreams<D> (station_streams.hpp: the readers of
/// D's step streams and of the tool's plan), CommandDesk<D> (command_desk.hpp: commands, ids, replies,
/// acknowledgements, the command log), the recording loop (station_record.cpp) and the run's phases
/// (station_run.cpp). What it decides lives in tandem_station_logic (step_assembly.hpp, stream_alarms.hpp,
/// peer_watch.hpp, run_report.hpp, station_folder.hpp); what differs between the dimensions is
/// StationDimension<D> (station_dimension.hpp) and the few members specialised below.
#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>
#include <spdlog/logger.h>

#include "command_desk.hpp"
#include "station_dimension.hpp"
#include "station_streams.hpp"
#include "tandem/app/options.hpp"
#include "tandem/dds/node.hpp"
#include "tandem/dds/validate.hpp"
#include "tandem/ground_station/peer_watch.hpp"
#include "tandem/ground_station/run_report.hpp"
#include "tandem/ground_station/step_assembly.hpp"
#include "tandem/ground_station/stream_alarms.hpp"
#include "tandem/io/live_channels.hpp"
#include "tandem/io/recorder.hpp"
#include "tandem/io/run_folder.hpp"
#include "tandem/live/live_server.hpp"

namespace tandem::ground_station {

template <class D>
class StationNode {
 public:
  using Dim = StationDimension<D>;
  using Assembler = typename Dim::Assembler;
  using Record = typename Dim::Record;
  using Recorder = typename Dim::Recorder;
  using Vec = typename D::Vec;

  /// overwrite: a run folder that already holds a run's outputs is written over (else refused).
  StationNode(const app::NodeOptions& opts, const core::Scenario& scenario, dds::NodeSync& sync, spdlog::logger& log,
              bool overwrite = false);
  ~StationNode();
  StationNode(const StationNode&) = delete;
  StationNode& operator=(const StationNode&) = delete;

  /// The whole run; returns the exit status (0: completed, 1: failed, a failed write included, 2: run folder
  /// refused or a run in progress that is not this station's).
  int run();

  /// One operator line (any thread): parsed, published with a fresh command id; `reply` gets the immediate
  /// answer and, later, the acknowledgement (CommandDesk<D>::submit).
  void submit(const std::string& line, const Reply& reply) { desk_->submit(line, reply); }

  /// The live server that streams what is recorded, its alarms, commands and acknowledgements (nullptr: none).
  /// Set before run(); reset (nullptr) before the server goes.
  void set_live(live::LiveServer* server);

 private:
  /// A new desired path, drawn in the scene (run.mcap, live) from step from_step on.
  struct PlanChange {
    std::int64_t from_step;
    std::vector<Vec> path;
  };
  enum class Phase { kWaiting, kRunning, kOver };

  // station_node.cpp: the endpoints' callbacks (validate, file, notify).
  /// The plan the tool flies (its ToolPlan topic), checked (`why` "" or the reason it is not drawn).
  void on_plan(PlanOf<D>&& plan, const std::string& why);
  /// A validated sample (verdict v) filed by `file` under the lock: counts what is dropped or not kept, and
  /// wakes the run thread when the next step is complete.
  void take(dds::Verdict v, const std::function<Filed()>& file);
  bool endpoints_matched() const;
  /// The desk's view of the station (DeskHost): status, stop, the step a command is stamped with, events.
  DeskHost desk_host();

  // station_run.cpp: the run's phases, on the run thread; what they decide is peer_watch.hpp's.
  /// The three peers as the station logic reads them (under sync_.mu).
  Peers peers_locked() const;
  std::string wait_for_peers(std::unique_lock<std::mutex>& lk);
  /// Opens the run folder (new, or rejoining the one the previous ground station left); sets folder_refused_.
  std::string open_recorder();
  /// Closes the run folder's files (checked); throws the first error.
  void close_recorder();
  /// Submits each line of --commands FILE, its answers printed with FILE:LINE; false if it cannot be read.
  bool submit_commands_file();
  /// Records what the assembly releases (run thread; the lock released while it writes) until the last step, a
  /// stop or a failure: "" or the error that stops the run.
  std::string record(std::unique_lock<std::mutex>& lk, bool* operator_stop);
  /// Writes one released batch with the plan changes taken with it (run thread, without the lock): "" or the
  /// error. The dimension's (station_record.cpp).
  std::string write_batch(std::vector<Record>&& rows, std::vector<PlanChange>&& changes);
  /// Real time: raises or clears the stream alarms at step now_step (the newest step of any stream).
  void update_alarms_locked(std::int64_t now_step);
  /// Writes the events taken from events_ into run.mcap (run thread, without the lock); "" or the error.
  std::string write_events(std::vector<io::live::Event> events);
  /// Writes the rows with `write`, each batch's scene drawing the plan that holds at its step (run thread, without
  /// the lock): "" or the first error.
  std::string write_rows_planned(std::vector<Record>&& rows, std::vector<PlanChange>&& changes,
                                 const std::function<std::string(std::vector<Record>&&)>& write);
  void gather_reports(std::unique_lock<std::mutex>& lk);
  ReportInputs report_inputs_locked(bool ok, const std::string& error, bool operator_stop) const;
  /// tracking.png in D.
  bool draw_tracking(const std::string& name, std::string* why) const;
  /// Summary, figure and console report after the run; returns the exit status.
  int finish(bool ok, const std::string& error, const nlohmann::json& extra);
  /// An alarm, command or acknowledgement (under sync_.mu): to the live server at once, to run.mcap with the
  /// next rows.
  void note_event_locked(io::live::Event e);
  /// The plan the tool flies from plan.step on (under sync_.mu): its path to the live server at once, to run.mcap
  /// from that step on, to summary.json's "plans".
  void note_plan_locked(const PlanOf<D>& plan);

  app::NodeOptions opts_;
  core::Scenario scenario_;
  std::string hash_;
  dds::NodeSync& sync_;
  spdlog::logger& log_;
  dds::SampleLimits limits_;
  std::string run_id_;
  std::string controller_;
  std::filesystem::path dir_;
  bool overwrite_{false};
  io::RunFolderLock folder_lock_;  // held for the process's life
  bool folder_refused_{false};
  std::unique_ptr<Recorder> recorder_;
  std::vector<std::vector<core::Vec3>> cable_snapshots_;  // 3-D: tracking.png's cable (run thread only)
  double wall_time_s_{0.0};
  /// Rejoining a real-time run already in progress (a restarted ground station): a vehicle's RUN_RUNNING.
  std::optional<RunInProgress> rejoin_;
  bool foreign_run_{false};  // wait_for_peers found a run in progress that is not this station's (exit 2)
  std::int64_t resumed_rows_{0};  // steps already on disk in the continued run folder
  std::int64_t joined_at_step_{0};  // first step this ground station could see (rejoining: the clock's step then)
  std::int64_t start_ns_{0};  // when step 0 runs, system clock [ns] (real time: the run's start instant)

  // Guarded by sync_.mu:
  Phase phase_{Phase::kWaiting};
  Assembler assembly_;
  StreamAlarms alarms_;
  std::int64_t reported_{0};  // progress last published (run thread only)
  bool stop_requested_{false};
  dds::DropCounts drops_;
  live::LiveServer* live_{nullptr};  // offer() on the run thread only
  std::vector<io::live::Event> events_;  // alarms, commands, acknowledgements for run.mcap, written by the run thread
  /// The plans the tool published (its ToolPlan topic: the scenario's, then each accepted trajectory command's, from
  /// the step it applied it): the desired path the scene draws from that step on.
  std::vector<PlanChange> plan_changes_;  // for run.mcap, taken by the run thread with events_
  nlohmann::json plans_ = nlohmann::json::array();  // summary.json "plans": each plan taken, in arrival order
  std::int64_t plans_refused_{0};

  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::Session> session_;
  std::unique_ptr<CommandDesk<D>> desk_;
  std::unique_ptr<StationStreams<D>> streams_;
};

// The dimension's parts (station_record.cpp, station_run.cpp).
template <>
std::string StationNode<core::Planar>::write_batch(std::vector<io::PartialRecord>&& rows,
                                                   std::vector<PlanChange>&& changes);
template <>
std::string StationNode<core::Spatial>::write_batch(std::vector<io::PartialRecord3>&& rows,
                                                    std::vector<PlanChange>&& changes);
template <>
bool StationNode<core::Planar>::draw_tracking(const std::string& name, std::string* why) const;
template <>
bool StationNode<core::Spatial>::draw_tracking(const std::string& name, std::string* why) const;

extern template class StationNode<core::Planar>;
extern template class StationNode<core::Spatial>;

}  // namespace tandem::ground_station
