#pragma once
/// @file station_streams.hpp
/// The ground station's readers, written once over the dimension D (core::Planar, core::Spatial): D's step streams
/// as dds::Wire<D> names them (both vehicles' states, the cable's state, the tool's telemetry and, where D's wire
/// has it, the base's telemetry), each sample checked (tandem/dds/validate.hpp) and filed into D's step assembly,
/// and the plan the tool flies (D's ToolPlan, plan_wire.hpp). The station decides nothing here: a checked sample
/// goes to `take` with its verdict, a plan to `plan` with "" or why it is refused. The recorder reads the step
/// topics RELIABLE, so that every step reaches the CSV files; one topic per vehicle (security grants are per
/// topic), and a sample whose id disagrees with its topic is dropped (kBadId).
#include <cstddef>
#include <functional>
#include <memory>
#include <string>

#include "station_dimension.hpp"
#include "tandem/core/tool_plan.hpp"
#include "tandem/dds/convert.hpp"
#include "tandem/dds/participant.hpp"
#include "tandem/dds/plan_wire.hpp"
#include "tandem/dds/qos.hpp"
#include "tandem/dds/reader_checks.hpp"
#include "tandem/dds/validate.hpp"
#include "tandem/dds/wire.hpp"
#include "tandem/ground_station/step_assembly.hpp"

namespace tandem::ground_station {

/// The reader of the base's telemetry where D's wire has that stream (std::nullptr_t where it has none).
template <class W>
struct BaseTelemetryReaderOf {
  using type = std::nullptr_t;
};
template <class W>
  requires requires { typename W::BaseTelemetryMsg; }
struct BaseTelemetryReaderOf<W> {
  using type = std::unique_ptr<dds::Reader<typename W::BaseTelemetryMsg>>;
};

/// The tool's plan in D's space.
template <class D>
using PlanOf = core::ToolPlanT<typename D::Vec>;

template <class D>
class StationStreams {
 public:
  using Wire = dds::Wire<D>;
  using Assembler = typename StationDimension<D>::Assembler;
  using Plan = PlanOf<D>;
  /// Takes a sample's verdict and, when it is kOk, files it with `file` (under the station's lock).
  using Take = std::function<void(dds::Verdict, const std::function<Filed()>& file)>;
  /// Takes the tool's plan: `why` "" (checked) or why it is not drawn.
  using TakePlan = std::function<void(Plan&& plan, const std::string& why)>;

  /// Creates the readers on `p`; `assembly` is filed through `take` only (the station serialises the calls).
  StationStreams(dds::Participant& p, const dds::SampleLimits& limits, std::int64_t steps, Assembler& assembly,
                 Take take, TakePlan take_plan)
      : limits_(limits), steps_(steps), assembly_(assembly), take_(std::move(take)), take_plan_(std::move(take_plan)) {
    base_ = vehicle_reader(p, core::VehicleId::kBase);
    tool_ = vehicle_reader(p, core::VehicleId::kTool);
    cable_ = std::make_unique<dds::Reader<typename Wire::CableMsg>>(
        p, Wire::kCableTopic, dds::step_reader_qos(true), [this](const typename Wire::CableMsg::type& m) {
          typename D::CableSample s;
          dds::from_msg(m, s);
          take_(dds::check(s, limits_, nullptr), [&] { return assembly_.file_cable(s); });
        });
    telemetry_ = std::make_unique<dds::Reader<typename Wire::ToolTelemetryMsg>>(
        p, Wire::kToolTelemetry, dds::step_reader_qos(true), [this](const typename Wire::ToolTelemetryMsg::type& m) {
          const typename D::ToolTelemetry t = dds::from_msg(m);
          take_(dds::check(t, limits_), [&] { return assembly_.file_telemetry(t); });
        });
    if constexpr (kHasBaseTelemetry)
      base_telemetry_ = std::make_unique<dds::Reader<typename Wire::BaseTelemetryMsg>>(
          p, Wire::kBaseTelemetry, dds::step_reader_qos(true),
          [this](const typename Wire::BaseTelemetryMsg::type& m) {
            const auto t = dds::from_msg(m);
            take_(dds::check(t, limits_, nullptr), [&] { return assembly_.file_base_telemetry(t); });
          });
    plan_ = std::make_unique<dds::Reader<typename Wire::ToolPlanMsg>>(
        p, Wire::kToolPlan, dds::plan_reader_qos(),
        [this](const typename Wire::ToolPlanMsg::type& m) {
          Plan plan = dds::from_msg(m);
          const std::string why = dds::check(plan, steps_);
          take_plan_(std::move(plan), why);
        },
        dds::Samples::kAll);
  }
  ~StationStreams() {
    // Readers first: their callbacks use this object.
    plan_.reset();
    base_telemetry_ = {};
    telemetry_.reset();
    cable_.reset();
    tool_.reset();
    base_.reset();
  }
  StationStreams(const StationStreams&) = delete;
  StationStreams& operator=(const StationStreams&) = delete;

  /// Both vehicles' streams (their states, the tool's telemetry, the base's where D has it) have matched a writer.
  bool vehicle_streams_matched() const {
    bool base_telemetry = true;
    if constexpr (kHasBaseTelemetry) base_telemetry = base_telemetry_->matched() >= 1;
    return base_->matched() >= 1 && tool_->matched() >= 1 && telemetry_->matched() >= 1 && base_telemetry;
  }
  bool cable_stream_matched() const { return cable_->matched() >= 1; }
  bool plan_matched() const { return plan_->matched() >= 1; }

 private:
  static constexpr bool kHasBaseTelemetry = requires { typename Wire::BaseTelemetryMsg; };

  std::unique_ptr<dds::Reader<typename Wire::VehicleMsg>> vehicle_reader(dds::Participant& p, core::VehicleId vehicle) {
    return std::make_unique<dds::Reader<typename Wire::VehicleMsg>>(
        p, Wire::vehicle_topic(vehicle), dds::step_reader_qos(true),
        [this, vehicle](const typename Wire::VehicleMsg::type& m) {
          const typename D::VehicleSample s = dds::from_msg(m);
          take_(dds::check_received(m, s, vehicle, limits_, nullptr), [&] {
            return vehicle == core::VehicleId::kBase ? assembly_.file_base(s) : assembly_.file_tool(s);
          });
        });
  }

  const dds::SampleLimits& limits_;
  std::int64_t steps_;
  Assembler& assembly_;
  Take take_;
  TakePlan take_plan_;
  std::unique_ptr<dds::Reader<typename Wire::VehicleMsg>> base_, tool_;
  std::unique_ptr<dds::Reader<typename Wire::CableMsg>> cable_;
  std::unique_ptr<dds::Reader<typename Wire::ToolTelemetryMsg>> telemetry_;
  typename BaseTelemetryReaderOf<Wire>::type base_telemetry_{};
  std::unique_ptr<dds::Reader<typename Wire::ToolPlanMsg>> plan_;
};

}  // namespace tandem::ground_station
