#pragma once
// The steps the recorder hands over to the live server's thread, for one dimension (internal): the hand-off ring,
// the newest step taken from it, and the desired path its scene draws with the plans of later steps. The server
// holds one per dimension (io::PartialRecord with the planar path, core::StepRecord3 with the 3-D one) and
// streams the one of its run.
#include <cstdint>
#include <deque>
#include <utility>
#include <vector>

#include "hub.hpp"
#include "tandem/live/step_handoff.hpp"

namespace tandem::live::detail {

inline std::int64_t step_of(const io::PartialRecord& r) { return r.step(); }
inline std::int64_t step_of(const core::StepRecord3& r) { return r.step; }

/// Simulation time of a step: that of the first part present (a planar step may lack parts).
inline double time_of(const io::PartialRecord& r) {
  if (r.tool) return r.tool->t_s;
  if (r.base) return r.base->t_s;
  if (r.cable) return r.cable->t_s;
  return r.telemetry ? r.telemetry->t_s : 0.0;
}
inline double time_of(const core::StepRecord3& r) { return r.t_s; }

template <class Record, class Path>
struct StepFeed {
  StepFeed(std::size_t capacity, Path planned) : ring(capacity), path(std::move(planned)) {}

  /// Server thread: takes the newest step handed over since the last call (the older ones are counted as
  /// decimated) and the newest plan that applies to it; false when no step came.
  bool take_newest(Counters& c) {
    bool got = false;
    while (ring.try_pop(scratch)) {
      if (got) ++c.steps_decimated;
      std::swap(newest, scratch);
      got = true;
    }
    if (got) {
      while (!paths.empty() && paths.front().from_step <= step_of(newest)) {
        path = std::move(paths.front().path);
        paths.pop_front();
      }
    }
    return got;
  }
  /// The newest step's messages (io::live::encode_step), its scene drawing the path.
  void encode(std::vector<io::live::Message>& out) const {
    io::live::encode_step(newest, out, path.empty() ? nullptr : &path);
  }

  SpscRing<Record> ring;  // recorder thread → server thread
  // The server's thread only:
  Record scratch, newest;
  Path path;                                // drawn in the scene
  std::deque<BasicPathUpdate<Path>> paths;  // plans for steps not streamed yet, in step order
};

}  // namespace tandem::live::detail
