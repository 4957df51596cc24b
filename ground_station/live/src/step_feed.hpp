#pragma once
// The steps the recorder hands over to the live server's thread, for one dimension (internal): the hand-off ring,
// the newest step taken from it, and the desired path its scene draws with the plans of later steps. The server
// holds the one of its run's dimension D, FeedOf<D> (io::live::ChannelTable<D>: io::PartialRecord with the planar
// path, core::StepRecord3 with the 3-D one), made once at start-up, and streams it through Feed.
#include <cstdint>
#include <deque>
#include <utility>
#include <vector>

#include "hub.hpp"
#include "tandem/io/live_channels.hpp"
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

/// What the server's thread asks of the feed of its run, whatever the dimension.
struct Feed {
  virtual ~Feed() = default;
  /// The channels the run streams (advertised to every client).
  virtual const std::vector<io::live::Channel>& channels() const = 0;
  /// Server thread: takes the newest step handed over since the last call (the older ones are counted as
  /// decimated) and the newest plan that applies to it; false when no step came.
  virtual bool take_newest(Counters& c) = 0;
  /// The newest step's messages (io::live::encode_step), its scene drawing the path.
  virtual void encode(std::vector<io::live::Message>& out) const = 0;
  /// Takes a path update of the outbox for the steps from its from_step on; false when the item is not a path
  /// update. A path of the other dimension is not this run's: dropped.
  virtual bool take_path(Outbox::Item& item) = 0;
};

template <class Record, class Path, class Table>
struct StepFeed final : Feed {
  StepFeed(std::size_t capacity, Path planned) : ring(capacity), path(std::move(planned)) {}

  const std::vector<io::live::Channel>& channels() const override { return Table::channels(); }

  bool take_newest(Counters& c) override {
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
  void encode(std::vector<io::live::Message>& out) const override {
    io::live::encode_step(newest, out, path.empty() ? nullptr : &path);
  }

  bool take_path(Outbox::Item& item) override {
    if (auto* u = std::get_if<BasicPathUpdate<Path>>(&item)) {
      paths.push_back(std::move(*u));
      return true;
    }
    return std::holds_alternative<PathUpdate>(item) || std::holds_alternative<PathUpdate3>(item);
  }

  SpscRing<Record> ring;  // recorder thread → server thread
  // The server's thread only:
  Record scratch, newest;
  Path path;                                // drawn in the scene
  std::deque<BasicPathUpdate<Path>> paths;  // plans for steps not streamed yet, in step order
};

/// The feed of a run of dimension D.
template <class D>
using FeedOf = StepFeed<typename io::live::ChannelTable<D>::Record, typename io::live::ChannelTable<D>::Path,
                        io::live::ChannelTable<D>>;

}  // namespace tandem::live::detail
