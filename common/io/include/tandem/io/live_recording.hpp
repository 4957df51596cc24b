#pragma once
/// @file live_recording.hpp
/// run.mcap: every live channel (live_channels.hpp) at the full step rate, and the events, in an indexed MCAP
/// file (mcap_writer.hpp) that Foxglove opens and seeks in. The recorder (recorder.hpp) keeps one beside the CSV
/// files, in either dimension.
#include <filesystem>
#include <vector>

#include "tandem/io/live_channels.hpp"
#include "tandem/io/mcap_writer.hpp"

namespace tandem::io::live {

class McapRecording {
 public:
  /// Creates path (truncating it) with the schemas and channels of channels(). The scene draws desired_path.
  /// Throws std::runtime_error naming the file.
  McapRecording(const std::filesystem::path& path, Path desired_path);
  /// The same for a dimension: 3 run: the schemas and channels of space_channels(), record(StepRecord3).
  McapRecording(const std::filesystem::path& path, Path3 desired_path);

  /// The messages of one step (encode_step()). Throws std::runtime_error naming the file when a write fails.
  void record(const PartialRecord& r);
  void record(const core::StepRecord& r);
  void record(const core::StepRecord3& r);
  /// An event on "/events" (encode_event()); throws like record(), or std::invalid_argument for a bad kind.
  void record(const Event& e);
  /// The scene draws this path from the next step on (a waypoint command extended the plan).
  void set_desired_path(Path p) { path_ = std::move(p); }
  /// The same for a dimension: 3 run (its plan extended or replaced by a 3-D waypoint command).
  void set_desired_path(Path3 p) { path3_ = std::move(p); }
  /// Writes what is buffered, ending the current chunk; throws like record().
  void flush() { writer_.flush(); }
  /// Writes the index and the summary and closes the file, checked; idempotent. The destructor does it unchecked.
  void close() { writer_.close(); }

  const std::filesystem::path& path() const { return writer_.path(); }

 private:
  void add_channels(const std::vector<Channel>& cs);
  void write_pending();

  mcap::Writer writer_;
  Path path_;
  Path3 path3_;
  std::vector<Message> pending_;
};

/// The file a recording of dir goes to: dir/run.mcap for a new run; for a resumed one (an earlier process
/// wrote run.mcap and perhaps run.1.mcap, ...) the next segment dir/run.<N>.mcap, N = 1, 2, ... the first
/// that does not exist, so that no earlier segment is touched.
std::filesystem::path mcap_segment_path(const std::filesystem::path& dir, bool resumed);
/// Removes the segments run.<N>.mcap (N >= 1) of an earlier run in dir, for a new run written over it.
/// Throws std::runtime_error naming a file that cannot be removed.
void remove_mcap_segments(const std::filesystem::path& dir);

}  // namespace tandem::io::live
