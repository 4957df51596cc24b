// run.mcap beside the CSV files: written by the recorder of either dimension with the live channels of each step and
// the events (and the desired path it is given),
// a resumed folder going on in run.<N>.mcap without touching the earlier segments, errors naming the file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <vector>

#include "tandem/io/live_channels.hpp"
#include "tandem/io/live_recording.hpp"
#include "tandem/io/mcap_writer.hpp"
#include "tandem/io/recorder.hpp"
#include "temp_dir.hpp"

namespace {

using namespace tandem;
using tandem::test_support::TempDir;
namespace fs = std::filesystem;
namespace live = tandem::io::live;

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}
std::uint64_t rd(const std::string& s, std::size_t at, int n) {
  std::uint64_t v = 0;
  for (int i = n - 1; i >= 0; --i) v = (v << 8) | static_cast<unsigned char>(s.at(at + static_cast<std::size_t>(i)));
  return v;
}

/// Messages per channel id, from the Statistics record the summary holds (the file must be complete).
std::map<int, std::uint64_t> message_counts(const fs::path& p) {
  const std::string f = slurp(p);
  EXPECT_EQ(f.substr(f.size() - 8), std::string(io::mcap::kMagic)) << p;
  const std::size_t footer = f.size() - 8 - 29;
  std::size_t at = rd(f, footer + 9, 8);
  std::map<int, std::uint64_t> out;
  while (at < footer) {
    const std::uint64_t len = rd(f, at + 1, 8);
    if (f[at] == 0x0B) {
      const std::size_t map_at = at + 9 + 42, n = rd(f, map_at, 4);
      for (std::size_t e = 0; e < n; e += 10) out[static_cast<int>(rd(f, map_at + 4 + e, 2))] = rd(f, map_at + 6 + e, 8);
    }
    at += 9 + len;
  }
  return out;
}

core::StepRecord step(std::int64_t k) {
  core::StepRecord r;
  r.tool.step = r.base.step = r.cable.step = r.telemetry.step = k;
  r.tool.t_s = r.base.t_s = r.cable.t_s = r.telemetry.t_s = 0.001 * static_cast<double>(k);
  r.tool.p_m = {5.0, 0.0};
  r.cable.nodes_m = {{0.0, 0.0}, {2.5, -1.0}, {5.0, 0.0}};
  return r;
}
core::Scenario scenario() {
  core::Scenario s;
  s.cable.segments = 2;
  return s;
}

TEST(LiveRecording, EveryRunRecorderWritesRunMcapWithEveryStepAndEvent) {
  TempDir tmp;
  {
    io::RunRecorder rec(tmp.path(), scenario());
    EXPECT_EQ(rec.mcap_path(), tmp.path() / "run.mcap");
    for (int k = 0; k < 5; ++k) rec.record(step(k));
    io::PartialRecord only_base;
    only_base.base = step(5).base;
    rec.record(only_base);
    rec.record_event({3, 0.003, "command", "waypoint 7 2 5", 1});
    rec.record_event({4, 0.004, "ack", "accepted", 1});
    EXPECT_THROW(rec.record_event({4, 0.004, "whatever", "", 0}), std::invalid_argument);
    rec.close();
  }
  const auto counts = message_counts(tmp.path() / "run.mcap");
  for (int ch : {live::kToolState, live::kToolTelemetry, live::kCable, live::kToolFrame}) EXPECT_EQ(counts.at(ch), 5u) << ch;
  for (int ch : {live::kBaseState, live::kScene, live::kBaseFrame}) EXPECT_EQ(counts.at(ch), 6u) << ch;
  EXPECT_EQ(counts.at(live::kEvents), 2u);
}

TEST(LiveRecording, ASpaceRunRecorderWritesRunMcapOnThe3dChannels) {
  TempDir tmp;
  core::Scenario s = scenario();
  s.dimension = 3;
  fs::create_directories(tmp.path());
  std::ofstream(tmp.path() / "run.1.mcap") << "a segment of an earlier run";
  {
    io::SpaceRunRecorder rec(tmp.path(), s);
    EXPECT_EQ(rec.mcap_path(), tmp.path() / "run.mcap");
    for (int k = 0; k < 4; ++k) {
      core::StepRecord3 r;
      r.step = k;
      r.t_s = 0.001 * k;
      r.cable.nodes_m = {{0.0, 0.0, 0.0}, {2.5, 0.5, -1.0}, {5.0, 1.0, 0.0}};
      rec.record(r);
    }
    rec.close();
  }
  EXPECT_FALSE(fs::exists(tmp.path() / "run.1.mcap"));
  const auto counts = message_counts(tmp.path() / "run.mcap");
  for (int ch = live::kToolState; ch <= live::kToolFrame; ++ch) EXPECT_EQ(counts.at(ch), 4u) << ch;
  const std::string f = slurp(tmp.path() / "run.mcap");
  for (const live::Channel& c : live::space_channels()) EXPECT_NE(f.find(c.schema), std::string::npos) << c.schema_name;
  EXPECT_EQ(f.find(live::channels()[live::kToolState - 1].schema), std::string::npos);
}

TEST(LiveRecording, ASpaceRunRecorderRecordsTheEventsAndTheDesiredPathItIsGiven) {
  TempDir tmp;
  core::Scenario s = scenario();
  s.dimension = 3;
  const auto step3 = [](std::int64_t k) {
    core::StepRecord3 r;
    r.step = r.tool.step = r.telemetry.step = k;
    r.t_s = r.tool.t_s = r.telemetry.t_s = 0.001 * static_cast<double>(k);
    r.telemetry.p_desired_m = {1.0, 2.0, 3.0};
    r.cable.nodes_m = {{0.0, 0.0, 0.0}, {2.5, 0.5, -1.0}, {5.0, 1.0, 0.0}};
    return r;
  };
  const live::Event command{1, 0.001, "command", "waypoint 7 2 5 3", 4}, ack{1, 0.001, "ack", "accepted", 4};
  const live::Path3 steered = {{0.0, 0.0, 0.0}, {7.0, 2.0, 5.0}};
  {
    io::SpaceRunRecorder rec(tmp.path(), s);
    rec.record(step3(0));
    rec.record_event(command);
    rec.record_event(ack);
    EXPECT_THROW(rec.record_event({1, 0.001, "whatever", "", 0}), std::invalid_argument);
    rec.set_desired_path(steered);
    rec.record(step3(1));
    rec.close();
  }
  const auto counts = message_counts(tmp.path() / "run.mcap");
  EXPECT_EQ(counts.at(live::kEvents), 2u);
  EXPECT_EQ(counts.at(live::kScene), 2u);
  // Each message is in the file as encode_event / encode_step write it: step 0's scene with the scenario's planned
  // path, step 1's with the path set before it.
  const std::string f = slurp(tmp.path() / "run.mcap");
  EXPECT_NE(f.find(live::encode_event(command).json), std::string::npos);
  EXPECT_NE(f.find(live::encode_event(ack).json), std::string::npos);
  std::vector<live::Message> first, second;
  const live::Path3 planned = live::planned_path3(s);
  live::encode_step(step3(0), first, &planned);
  live::encode_step(step3(1), second, &steered);
  ASSERT_EQ(first[live::kScene - 1].channel, live::kScene);
  EXPECT_NE(f.find(first[live::kScene - 1].json), std::string::npos);
  EXPECT_NE(f.find(second[live::kScene - 1].json), std::string::npos);
  std::vector<live::Message> unsteered;
  live::encode_step(step3(1), unsteered, &planned);
  EXPECT_NE(unsteered[live::kScene - 1].json, second[live::kScene - 1].json);  // the path is in the scene
  EXPECT_EQ(f.find(unsteered[live::kScene - 1].json), std::string::npos);
}

TEST(LiveRecording, ResumedFolderGoesOnInANewSegmentAndLeavesTheEarlierOnes) {
  TempDir tmp;
  {
    io::RunRecorder rec(tmp.path(), scenario());
    for (int k = 0; k < 3; ++k) rec.record(step(k));
  }  // the destructor completes run.mcap too
  const std::string first = slurp(tmp.path() / "run.mcap");
  for (int n = 1; n <= 2; ++n) {
    std::int64_t last = -1;
    auto rec = io::RunRecorder::resume(tmp.path(), scenario(), &last);
    EXPECT_EQ(rec->mcap_path(), tmp.path() / ("run." + std::to_string(n) + ".mcap"));
    rec->record(step(last + 1));
    rec->close();
  }
  EXPECT_EQ(slurp(tmp.path() / "run.mcap"), first);
  EXPECT_EQ(message_counts(tmp.path() / "run.mcap").at(live::kToolState), 3u);
  EXPECT_EQ(message_counts(tmp.path() / "run.1.mcap").at(live::kToolState), 1u);
  EXPECT_EQ(message_counts(tmp.path() / "run.2.mcap").at(live::kToolState), 1u);
  // A new run over the folder: one run.mcap, no segment of the earlier run.
  { io::RunRecorder rec(tmp.path(), scenario()); }
  EXPECT_TRUE(fs::exists(tmp.path() / "run.mcap"));
  EXPECT_FALSE(fs::exists(tmp.path() / "run.1.mcap"));
  EXPECT_FALSE(fs::exists(tmp.path() / "run.2.mcap"));
}

TEST(LiveRecording, IdenticalRunsGiveIdenticalFiles) {
  TempDir tmp;
  for (const char* d : {"a", "b"}) {
    io::RunRecorder rec(tmp.path() / d, scenario());
    for (int k = 0; k < 50; ++k) rec.record(step(k));
    rec.close();
  }
  EXPECT_EQ(slurp(tmp.path() / "a" / "run.mcap"), slurp(tmp.path() / "b" / "run.mcap"));
}

TEST(LiveRecording, AnMcapThatCannotBeCreatedIsAnErrorNamingIt) {
  TempDir tmp;
  fs::create_directories(tmp.path() / "run.mcap");  // a folder where the file must go
  std::string e;
  try {
    io::RunRecorder rec(tmp.path(), scenario());
  } catch (const std::runtime_error& x) {
    e = x.what();
  }
  EXPECT_EQ(e, "cannot create '" + (tmp.path() / "run.mcap").string() + "': Is a directory");
}

TEST(LiveRecording, SceneDrawsThePathGivenLast) {
  TempDir tmp;
  live::McapRecording rec(tmp.path() / "s.mcap", live::Path{{5.0, 0.0}, {7.0, 2.0}});
  rec.set_desired_path(live::Path{{5.0, 0.0}, {7.0, 2.0}, {6.0, 3.0}});
  rec.record(step(0));
  rec.close();
  // The scene message is in the file as written by encode_step with that path.
  std::vector<live::Message> want;
  const live::Path p = {{5.0, 0.0}, {7.0, 2.0}, {6.0, 3.0}};
  live::encode_step(step(0), want, &p);
  const std::string f = slurp(tmp.path() / "s.mcap");
  EXPECT_NE(f.find(want[4].json), std::string::npos);
}

}  // namespace
