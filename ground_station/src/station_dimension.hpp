#pragma once
/// @file station_dimension.hpp
/// What the ground station's parts written once over D (StationNode<D>, StationStreams<D>, CommandDesk<D>) take
/// from the run's dimension: its step assembly (StepAssemblerT<D>), the record it releases and the recorder that
/// writes it (io::BasicRunRecorder<D>). The rest that
/// differs (how a released batch is written, what summary.json and tracking.png add in 3-D) is StationNode<D>'s
/// specialised members.
#include <memory>

#include "tandem/core/dimension.hpp"
#include "tandem/ground_station/station_folder.hpp"
#include "tandem/ground_station/step_assembly.hpp"
#include "tandem/io/recorder.hpp"

namespace tandem::ground_station {

template <class D>
struct StationDimension {
  using Assembler = StepAssemblerT<D>;
  using Record = io::BasicPartialRecord<D>;
  using Recorder = io::BasicRunRecorder<D>;
};

}  // namespace tandem::ground_station
