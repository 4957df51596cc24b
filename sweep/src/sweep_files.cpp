#include "sweep_files.hpp"

#include <algorithm>
#include <charconv>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "tandem/io/out_file.hpp"
#include "tandem/io/plot.hpp"
#include "tandem/io/run_folder.hpp"
#include "tandem/sweep/plots.hpp"

namespace tandem::sweep {

namespace fs = std::filesystem;

namespace {

const char* const kFigures[] = {"metrics", "heatmap", "mc_rms"};

nlohmann::json read_json(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open '" + p.string() + "'");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error("'" + p.string() + "' is not valid JSON: " + e.what());
  }
}

}  // namespace

nlohmann::json written_in(const fs::path& dir) {
  nlohmann::json w = {{"files", nlohmann::json::array()}, {"kept_runs", false}};
  if (!fs::exists(dir / kSweepJsonFile)) return w;
  nlohmann::json j;
  try {
    j = read_json(dir / kSweepJsonFile);
  } catch (const std::runtime_error& e) {
    throw io::RunFolderRefused("sweep folder '" + dir.string() + "': " + e.what());
  }
  if (!j.is_object() || j.value("tool", "") != "tandem-sweep")
    throw io::RunFolderRefused("sweep folder '" + dir.string() + "': '" + (dir / kSweepJsonFile).string() +
                               "' is not a tandem-sweep's sweep.json");
  if (!j.contains("files")) {  // an older version's: the files and the run folders it wrote
    add_written(w, {kResultsFile, kSweepJsonFile});
    for (const char* f : kFigures) add_written(w, {std::string(f) + ".png", std::string(f) + ".gp"});
    w["kept_runs"] = true;
    return w;
  }
  if (j["files"].is_array())
    for (const auto& f : j["files"])
      if (f.is_string()) add_written(w, {f.get<std::string>()});
  w["kept_runs"] = j.value("kept_runs", false);
  return w;
}

void add_written(nlohmann::json& sweep_json, const std::vector<std::string>& files) {
  nlohmann::json& list = sweep_json["files"];
  if (!list.is_array()) list = nlohmann::json::array();
  for (const auto& f : files)
    if (std::find(list.begin(), list.end(), f) == list.end()) list.push_back(f);
}

namespace {

// The run folders runs/<id>/ of the sweep whose sweep.json is j: ids of its shard below its runs_total, as the
// sweep names them (decimal, no leading zero). Their files the run wrote go, then each folder if it is empty.
void remove_run_folders(const fs::path& dir, const nlohmann::json& j) {
  std::error_code ec;
  const fs::path runs = dir / kRunsFolder;
  if (!fs::is_directory(runs, ec)) return;
  Shard shard;
  try {
    shard = parse_shard(j.value("shard", "1/1"));
  } catch (const std::invalid_argument&) {
    return;
  }
  const std::int64_t total = j.value("runs_total", std::int64_t{0});
  for (const auto& e : fs::directory_iterator(runs, ec)) {
    const std::string name = e.path().filename().string();
    std::int64_t id = -1;
    const auto r = std::from_chars(name.data(), name.data() + name.size(), id);
    if (r.ec != std::errc() || r.ptr != name.data() + name.size() || std::to_string(id) != name || id >= total ||
        !shard.owns(id) || !e.is_directory(ec))
      continue;
    for (const char* f : kRunFiles) fs::remove(e.path() / f, ec);
    fs::remove(e.path(), ec);  // only when empty: what a user put there stays
  }
  fs::remove(runs, ec);  // likewise
}

}  // namespace

void settle_fresh_folder(const fs::path& dir, bool overwrite, bool can_resume) {
  const bool has_json = fs::exists(dir / kSweepJsonFile), has_results = fs::exists(dir / kResultsFile);
  if (!overwrite) {
    if (has_results || has_json)
      throw io::RunFolderRefused("sweep folder '" + dir.string() + "' already holds a sweep (" +
                                 (has_results ? kResultsFile : kSweepJsonFile) + "); use " +
                                 (can_resume ? "--resume to continue it, --overwrite" : "--overwrite") +
                                 " or another --out");
    return;
  }
  if (!has_json) {
    // Nothing in dir is known to be a sweep's: --overwrite removes nothing, and refuses unless there is nothing.
    std::error_code ec;
    bool empty = true;
    for (const auto& e : fs::directory_iterator(dir, ec))
      if (e.path().filename() != io::kRunFolderLockName) empty = false;
    if (empty && !ec) return;
    throw io::RunFolderRefused("--overwrite: '" + dir.string() + "' holds no sweep (no " + kSweepJsonFile +
                               "): --overwrite removes only what a sweep wrote; " +
                               (has_results ? "" : "leave it out to write beside the folder's files, or ") +
                               "choose another --out");
  }
  const nlohmann::json w = written_in(dir);
  const nlohmann::json j = read_json(dir / kSweepJsonFile);
  std::error_code ec;
  if (w.value("kept_runs", false)) remove_run_folders(dir, j);
  // sweep.json last: a removal cut short leaves a folder --overwrite still knows.
  for (const auto& f : w["files"]) {
    const fs::path name(f.get<std::string>());
    if (name != name.filename() || name == "." || name == ".." || name == kSweepJsonFile) continue;  // a name in dir only
    if (!fs::is_directory(dir / name, ec)) fs::remove(dir / name, ec);
  }
  fs::remove(dir / kSweepJsonFile, ec);
}

ResultsTable read_for_resume(const fs::path& dir, const SweepPlan& plan, const Shard& shard, std::string* note) {
  const std::string header = results_header(plan.value_columns(), plan.window_column());
  ResultsTable t;
  t.header = header;
  if (!fs::exists(dir / kSweepJsonFile)) {
    if (fs::exists(dir / kResultsFile))
      throw io::RunFolderRefused("sweep folder '" + dir.string() + "' has results.csv but no sweep.json: cannot tell "
                                 "which sweep it belongs to; use --overwrite or another --out");
    if (note) *note = "nothing to resume in '" + dir.string() + "': starting the sweep";
    return t;
  }
  const nlohmann::json j = read_json(dir / kSweepJsonFile);
  if (j.value("sweep_hash", "") != plan.sweep_hash())
    throw io::RunFolderRefused("sweep folder '" + dir.string() + "' holds another sweep (hash " + j.value("sweep_hash", "?") +
                               ", this one " + plan.sweep_hash() + "): the sweep file, its base scenario or the "
                               "version changed; use another --out");
  if (j.value("shard", "") != shard.text())
    throw io::RunFolderRefused("sweep folder '" + dir.string() + "' holds shard " + j.value("shard", "?") +
                               ", not " + shard.text());
  if (!fs::exists(dir / kResultsFile)) return t;
  std::string dropped;
  t = read_results(dir / kResultsFile, header, true, &dropped);
  for (const auto& [id, row] : t.rows)
    if (id >= plan.total_runs() || !shard.owns(id))
      throw std::runtime_error((dir / kResultsFile).string() + ": run " + std::to_string(id) + " is not in shard " + shard.text());
  if (note && !dropped.empty()) *note = "dropped " + dropped + " of '" + (dir / kResultsFile).string() + "'";
  return t;
}

nlohmann::json status_counts(const ResultsTable& t) {
  nlohmann::json c = nlohmann::json::object();
  for (const RunStatus s : {RunStatus::kOk, RunStatus::kSaturated, RunStatus::kDiverged, RunStatus::kRefused, RunStatus::kError})
    c[to_string(s)] = 0;
  const std::size_t fields = split_csv(t.header).size();
  for (const auto& [id, row] : t.rows) {
    const auto f = split_csv(std::string_view(row).substr(0, row.size() - 1));
    c[f[fields - 11]] = c[f[fields - 11]].get<int>() + 1;
  }
  return c;
}

std::vector<std::string> write_figures(const fs::path& dir, const nlohmann::json& identity, const ResultsTable& t,
                                       std::vector<std::string>* written) {
  std::vector<std::string> notes;
  std::string why, probe;
  if (!io::gnuplot_quoted(dir / "x.png", &probe, &why)) return {"no figures: " + why};
  const auto quoted = [&](const std::string& png) {
    std::string q;
    io::gnuplot_quoted(dir / png, &q, nullptr);
    return q;
  };
  const double period = identity.at("base_parameters").at("control_period_s");
  for (const FigureScript& f : figure_scripts(identity.at("sweep"), t, period, quoted, &notes)) {
    const fs::path script = dir / (fs::path(f.png).stem().string() + ".gp");
    if (written) written->insert(written->end(), {script.filename().string(), f.png});
    io::write_file_atomically(script, f.script);
    if (!io::run_gnuplot(script, dir / f.png, &why)) notes.push_back("no figure " + f.png + ": " + why);
  }
  return notes;
}

void write_figures_into(const fs::path& dir, nlohmann::json& sweep_json, const ResultsTable& t, const char* who) {
  std::vector<std::string> figures;
  for (const auto& n : write_figures(dir, sweep_json.at("identity"), t, &figures)) std::cerr << who << ": " << n << "\n";
  add_written(sweep_json, figures);
  io::write_file_atomically(dir / kSweepJsonFile, sweep_json.dump(2) + "\n");
}

namespace {

constexpr const char* kMergeUsage =
    "usage: tandem-sweep merge DIR... --out OUT [--overwrite]\n"
    "\n"
    "Joins the folders of one sweep's shards (tandem-sweep --shard I/N) into OUT: results.csv (the same bytes a\n"
    "single run of the sweep writes), sweep.json (with each shard's timings) and the figures. Every run of the\n"
    "sweep must be in exactly one DIR, and every DIR must hold the same sweep (its hash in sweep.json).\n"
    "exit status: 0 merged, 1 a file could not be written, 2 bad command line or folders that do not join\n";

int merge_error(const std::string& msg, bool usage) {
  std::cerr << "tandem-sweep merge: " << msg << "\n" << (usage ? std::string("\n") + kMergeUsage : "");
  return 2;
}

}  // namespace

int merge_main(const std::vector<std::string>& args) {
  std::vector<fs::path> dirs;
  fs::path out;
  bool overwrite = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--help" || args[i] == "-h") {
      std::cout << kMergeUsage;
      return 0;
    } else if (args[i] == "--out") {
      if (i + 1 >= args.size()) return merge_error("--out needs a value", true);
      out = args[++i];
    } else if (args[i] == "--overwrite") {
      overwrite = true;
    } else if (!args[i].empty() && args[i][0] == '-') {
      return merge_error("unknown option '" + args[i] + "'", true);
    } else {
      dirs.emplace_back(args[i]);
    }
  }
  if (dirs.empty()) return merge_error("no shard folders given", true);
  if (out.empty()) return merge_error("--out OUT is required", true);

  std::vector<ResultsTable> parts;
  nlohmann::json first, shards = nlohmann::json::array();
  try {
    for (const auto& d : dirs) {
      const nlohmann::json j = read_json(d / kSweepJsonFile);
      if (first.is_null()) first = j;
      if (j.value("sweep_hash", "") != first.value("sweep_hash", ""))
        return merge_error("'" + d.string() + "' holds another sweep (hash " + j.value("sweep_hash", "?") + ", '" +
                           dirs.front().string() + "' has " + first.value("sweep_hash", "?") + ")", false);
      if (!j.value("complete", false))
        return merge_error("'" + d.string() + "' (shard " + j.value("shard", "?") + ") is not complete: " +
                           std::to_string(j.value("runs_recorded", 0)) + " of " + std::to_string(j.value("runs_in_shard", 0)) +
                           " runs; continue it with --resume", false);
      const std::string header = results_header(j.at("columns").get<std::vector<std::string>>(), j.at("window_column"));
      parts.push_back(read_results(d / kResultsFile, header, false));
      shards.push_back({{"folder", fs::absolute(d).string()}, {"shard", j.value("shard", "")}, {"timings", j.value("timings", nlohmann::json())}});
    }
  } catch (const std::exception& e) {
    return merge_error(e.what(), false);
  }
  ResultsTable merged;
  try {
    merged = merge_results(parts, first.at("runs_total").get<std::int64_t>());
  } catch (const std::invalid_argument& e) {
    return merge_error(e.what(), false);
  }
  io::RunFolderLock lock;
  try {
    lock = io::lock_run_folder(out);
    settle_fresh_folder(out, overwrite, false);
  } catch (const std::exception& e) {
    return merge_error(e.what(), false);
  }
  try {
    io::write_file_atomically(out / kResultsFile, results_text(merged));
    nlohmann::json j = first;
    j["shard"] = "1/1";
    j["runs_in_shard"] = j["runs_total"];
    j["runs_recorded"] = merged.rows.size();
    j["status_counts"] = status_counts(merged);
    j.erase("timings");
    j["merged_from"] = shards;
    // What the merge writes into OUT, not what the first shard wrote into its folder.
    j["files"] = nlohmann::json::array();
    j["kept_runs"] = false;
    add_written(j, {kSweepJsonFile, kResultsFile});
    io::write_file_atomically(out / kSweepJsonFile, j.dump(2) + "\n");
    write_figures_into(out, j, merged, "tandem-sweep merge");
  } catch (const std::exception& e) {
    std::cerr << "tandem-sweep merge: " << e.what() << "\n";
    return 1;
  }
  std::printf("merged %zu folders: %zu runs in %s\n", dirs.size(), merged.rows.size(),
              fs::absolute(out / kResultsFile).string().c_str());
  return 0;
}

}  // namespace tandem::sweep
