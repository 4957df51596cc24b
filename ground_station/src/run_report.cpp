#include "tandem/ground_station/run_report.hpp"

#include <cstdarg>
#include <cstdio>

namespace tandem::ground_station {

namespace {

__attribute__((format(printf, 2, 3))) void append(std::string& out, const char* fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  va_list again;
  va_copy(again, ap);
  const int n = std::vsnprintf(nullptr, 0, fmt, ap);
  va_end(ap);
  if (n > 0) {
    const std::size_t at = out.size();
    out.resize(at + static_cast<std::size_t>(n) + 1);
    std::vsnprintf(out.data() + at, static_cast<std::size_t>(n) + 1, fmt, again);
    out.resize(at + static_cast<std::size_t>(n));
  }
  va_end(again);
}

nlohmann::json peer_json(const PeerReport& p) {
  nlohmann::json j = {{"reported", p.reported}};
  if (p.counters) {
    const PeerCounters& c = *p.counters;
    j.update({{"ok", c.ok},
              {"message", c.message},
              {"steps", c.steps},
              {"dropped_samples", c.dropped_samples},
              {"duplicate_samples", c.duplicate_samples},
              {"stale_samples", c.stale_samples},
              {"resends", c.resends},
              {"deadline_misses", c.deadline_misses},
              {"ticks", c.ticks},
              {"deadline_miss_ratio",
               c.ticks ? static_cast<double>(c.deadline_misses) / static_cast<double>(c.ticks) : 0.0},
              {"max_overrun_s", c.max_overrun_s},
              {"max_sample_age_s", c.max_sample_age_s},
              {"mean_sample_age_s", c.mean_sample_age_s},
              {"wall_time_s", c.wall_time_s}});
  }
  if (p.lost) j["lost"] = *p.lost;
  return j;
}

}  // namespace

nlohmann::json report_extras(const ReportInputs& in, const StreamAlarms& alarms, const CommandLog& commands) {
  nlohmann::json parts = nlohmann::json::object();
  for (const auto& p : in.peers) parts[p.name] = peer_json(p);
  // Released steps are recorded or skipped (nothing of them arrived: steps_missing, the gap a rejoin leaves
  // included); only the recorded ones are steps_recorded.
  const std::int64_t recorded = in.steps_recorded - in.steps_missing;
  const double sps = in.wall_time_s > 0 ? static_cast<double>(in.steps_recorded) / in.wall_time_s : 0.0;
  const StationDrops& d = in.drops;
  return {{"runner", "tandem-ground-station"},
          {"mode", in.mode},
          {"run_id", in.run_id},
          {"domain", in.domain},
          {"controller", in.controller},
          {"ok", in.ok},
          {"error", in.error},
          {"completed", in.steps_recorded == in.steps},
          {"stopped_by_operator", in.operator_stop},
          {"steps_recorded", recorded},
          {"steps_released", in.steps_recorded},
          {"wall_time_s", in.wall_time_s},
          {"steps_per_s", sps},
          {"real_time_factor", sps * in.control_period_s},
          {"ground_station",
           {{"dropped_samples", d.dropped},
            {"duplicate_samples", d.duplicate},
            {"non_finite", d.non_finite},
            {"out_of_range", d.out_of_range},
            {"bad_time", d.bad_time},
            {"bad_id", d.bad_id}}},
          {"participants", parts},
          {"commands", commands.to_json()},
          {"alarms", alarms.to_json(in.control_period_s)},
          {"steps_missing", in.steps_missing},
          {"row_gaps", {{"tool", in.row_gaps.tool}, {"base", in.row_gaps.base}, {"cable", in.row_gaps.cable}}},
          {"tool_on_catenary_estimate_steps", in.estimated_steps},
          {"rejoined", in.rejoined_at_step ? nlohmann::json{{"at_step", *in.rejoined_at_step},
                                                            {"rows_on_disk_before", in.rows_on_disk_before}}
                                           : nlohmann::json(nullptr)}};
}

std::string console_summary(const ConsoleInputs& in, const nlohmann::json& extras) {
  std::string out;
  const io::TrackingMetrics& m = in.metrics;
  append(out, "scenario %s (%s), %s, %lld of %lld steps in %.3f s (%.0f steps/s, %.1fx real time)\n",
         in.scenario.c_str(), in.scenario_hash.c_str(), extras["mode"].get<std::string>().c_str(),
         static_cast<long long>(extras["steps_recorded"].get<std::int64_t>()), static_cast<long long>(in.steps),
         extras["wall_time_s"].get<double>(), extras["steps_per_s"].get<double>(),
         extras["real_time_factor"].get<double>());
  // The window RMS is labelled with the scenario's window (metrics.window_s), the paper's "rms(5-10 s)" by default.
  out += io::metrics_line(in.controller, m);
  for (const auto& [name, p] : extras["participants"].items()) {
    if (!p.contains("steps")) {  // never heard from: no counters to show (0/0 would read as a perfect run)
      const std::string lost = p.contains("lost") ? " (lost: " + p["lost"].get<std::string>() + ")" : "";
      append(out, "  %-22s no report%s\n", name.c_str(), lost.c_str());
      continue;
    }
    append(out,
           "  %-22s dropped %llu  duplicates %llu  stale %llu  resends %llu  deadline misses %llu/%llu (worst %.4f s "
           "late)  max age %.4f s\n",
           name.c_str(), p.value("dropped_samples", 0ULL), p.value("duplicate_samples", 0ULL),
           p.value("stale_samples", 0ULL), p.value("resends", 0ULL),
           p.value("deadline_misses", 0ULL), p.value("ticks", 0ULL), p.value("max_overrun_s", 0.0),
           p.value("max_sample_age_s", 0.0));
  }
  append(out, "  ground station: dropped %llu, duplicates %llu\n",
         static_cast<unsigned long long>(extras["ground_station"]["dropped_samples"].get<std::uint64_t>()),
         static_cast<unsigned long long>(extras["ground_station"]["duplicate_samples"].get<std::uint64_t>()));
  if (in.failure.empty())
    append(out, "%s; results in %s\n", extras["stopped_by_operator"].get<bool>() ? "stopped by the operator" : "run complete",
           in.results_dir.c_str());
  else
    append(out, "RUN FAILED: %s (partial results in %s)\n", in.failure.c_str(), in.results_dir.c_str());
  return out;
}

}  // namespace tandem::ground_station
