#pragma once
/// @file ground_station.hpp
/// tandem-ground-station: waits for the three other participants, checks they run the same scenario,
/// starts the run, records every step topic into a run folder with io::RunRecorder (the same files as
/// tandem-sim), takes operator commands and reports their acknowledgements, stops the run and writes
/// summary.json and tracking.png.
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <spdlog/logger.h>

#include "command_log.hpp"
#include "commands.hpp"
#include "tandem/app/options.hpp"
#include "tandem/dds/node.hpp"
#include "tandem/dds/validate.hpp"
#include "tandem/io/recorder.hpp"
#include "tandem/io/run_folder.hpp"

namespace tandem::ground_station {

/// Where a command's answers go (stdout, a TCP connection). Called from any thread.
using Reply = std::function<void(const std::string&)>;

class GroundStation {
 public:
  /// overwrite: a run folder that already holds a run's outputs is written over (else refused).
  GroundStation(const app::NodeOptions& opts, const core::Scenario& scenario, dds::NodeSync& sync, spdlog::logger& log,
                bool overwrite = false);
  ~GroundStation();
  GroundStation(const GroundStation&) = delete;
  GroundStation& operator=(const GroundStation&) = delete;

  /// The whole run; returns the exit status (0: completed, 1: failed, a failed write included, 2: run folder
  /// refused).
  int run();

  /// One operator line (any thread): parsed, published with a fresh command id; `reply` gets the immediate
  /// answer and, later, the acknowledgement.
  void submit(const std::string& line, const Reply& reply);

 private:
  struct Partial {
    std::optional<core::VehicleSample> tool, base;
    std::optional<core::CableSample> cable;
    std::optional<core::ToolTelemetry> telemetry;
    bool complete() const { return tool && base && cable && telemetry; }
  };
  struct SentCommand {
    std::string text;
    std::string responder;
    Reply reply;
  };
  enum class Phase { kWaiting, kRunning, kOver };
  /// Real time: one input stream, for the alarms (a stream that stops) and for the partial records.
  enum Stream { kBaseState = 0, kToolState, kCableState, kTelemetry, kStreams };
  struct Alarm {
    Stream stream;
    std::int64_t raised_at_step;
    std::string detail;
    std::optional<std::int64_t> cleared_at_step;
  };

  void on_vehicle(const msg::VehicleState& m, core::VehicleId topic_vehicle);
  void on_cable(const msg::CableState& m);
  void on_telemetry(const msg::ToolTelemetry& m);
  void on_ack(const msg::CommandAck& m);
  /// Stores one part of step `step`'s record (lock held); returns true if the next record is now complete.
  template <class T>
  bool store_locked(Stream stream, std::int64_t step, std::optional<T> Partial::*field, const T& value);
  bool endpoints_matched() const;
  std::string wait_for_peers(std::unique_lock<std::mutex>& lk);
  std::string record(std::unique_lock<std::mutex>& lk, bool* operator_stop);
  /// Real time: raises or clears the alarm of each stream at step `now_step` (the wall clock's step).
  void update_alarms_locked(std::int64_t now_step);
  /// Locks the --out folder before the run starts, and refuses it when it holds a run that cannot be this
  /// ground station's own (sets folder_refused_).
  std::string claim_out_folder();
  /// Opens the run folder: a new one, or (rejoining) the one the previous ground station left, continued.
  /// A refused folder sets folder_refused_.
  std::string open_recorder();
  std::string missing_for_locked(std::int64_t step) const;
  void gather_reports(std::unique_lock<std::mutex>& lk);
  nlohmann::json extras_locked(bool ok, const std::string& error, bool operator_stop) const;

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
  std::unique_ptr<io::RunRecorder> recorder_;
  double wall_time_s_{0.0};
  /// Rejoining a real-time run already in progress (a restarted ground station): a vehicle's RUN_RUNNING.
  std::optional<msg::RunControl> rejoin_;
  bool foreign_run_{false};  // wait_for_peers found a run in progress that is not this station's (exit 2)
  std::int64_t resumed_rows_{0};  // steps already on disk in the continued run folder
  std::int64_t joined_at_step_{0};  // first step this ground station could see (rejoining: the clock's step then)
  std::chrono::steady_clock::time_point t0_{};
  std::int64_t start_ns_{0};  // the run's start time, system clock [ns]  // when step 0 ran (real time: the run's start time)

  // Guarded by sync_.mu:
  Phase phase_{Phase::kWaiting};
  std::map<std::int64_t, Partial> partial_;
  std::int64_t next_{0};  // next step to record (written by the run thread only)
  std::int64_t reported_{0};  // progress last published (run thread only)
  double latest_t_s_{0.0};
  bool stop_requested_{false};
  dds::DropCounts drops_;
  std::int64_t last_step_[kStreams]{-1, -1, -1, -1};  // newest step seen per stream
  std::vector<Alarm> alarms_;
  std::int64_t missing_steps_{0};     // real time: steps of which nothing arrived (e.g. while restarting)
  std::int64_t estimated_steps_{0};   // recorded steps the tool flew on the catenary estimate
  std::uint64_t next_command_id_{0};
  std::map<std::uint64_t, SentCommand> commands_;
  CommandLog command_log_;  // summary.json "commands"

  std::unique_ptr<dds::Participant> participant_;
  std::unique_ptr<dds::Session> session_;
  std::unique_ptr<dds::Writer<msg::TrajectoryCommandPubSubType>> trajectory_writer_;
  std::unique_ptr<dds::Writer<msg::DisturbanceCommandPubSubType>> disturbance_writer_;
  std::unique_ptr<dds::Reader<msg::VehicleStatePubSubType>> vehicle_reader_;       // tandem/vehicle_state/base_uav
  std::unique_ptr<dds::Reader<msg::VehicleStatePubSubType>> tool_vehicle_reader_;  // tandem/vehicle_state/tool_uav
  std::unique_ptr<dds::Reader<msg::CableStatePubSubType>> cable_reader_;
  std::unique_ptr<dds::Reader<msg::ToolTelemetryPubSubType>> telemetry_reader_;
  std::unique_ptr<dds::Reader<msg::CommandAckPubSubType>> ack_reader_;
};

}  // namespace tandem::ground_station
