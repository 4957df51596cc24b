#pragma once
// A sweep's folder: results.csv, sweep.json, the figures, runs/ (--keep-runs). Shared by a sweep and a merge.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tandem/sweep/plan.hpp"
#include "tandem/sweep/results.hpp"
#include "tandem/sweep/shard.hpp"

namespace tandem::sweep {

inline constexpr const char* kResultsFile = "results.csv";
inline constexpr const char* kSweepJsonFile = "sweep.json";

inline constexpr const char* kRunsFolder = "runs";
/// The files of a run folder runs/<id>/ (--keep-runs), as io::RunRecorder and io::write_summary write them
/// (recorder.hpp).
inline constexpr const char* kRunFiles[] = {"tool.csv", "base.csv", "cable.csv", "run.mcap", "summary.json"};

/// What a sweep wrote into its folder, as its sweep.json records it, so that --overwrite removes exactly that:
/// {"files": [names in the folder], "kept_runs": whether runs/<id>/ of its shard were written (--keep-runs)}.
/// From dir/sweep.json (a sweep.json without "files", of an older version: the files and run folders that
/// version wrote); empty lists when there is none. Throws io::RunFolderRefused when sweep.json is not a sweep's.
nlohmann::json written_in(const std::filesystem::path& dir);
/// Adds the names to sweep_json's "files" (once each).
void add_written(nlohmann::json& sweep_json, const std::vector<std::string>& files);

/// Refuses (io::RunFolderRefused) a folder that holds a sweep (results.csv or sweep.json) unless overwrite; the
/// message advises --resume when can_resume (a sweep, not a merge). With overwrite, removes what the sweep there
/// wrote (written_in: its files, and the files of its run folders, each folder then if empty) and nothing else;
/// refuses a folder that holds anything but holds no sweep.json. Call with the folder locked.
void settle_fresh_folder(const std::filesystem::path& dir, bool overwrite, bool can_resume);

/// --resume: the rows already in dir/results.csv of this sweep and shard (an incomplete last line dropped, said
/// in *note). A folder without results.csv starts afresh (empty table). Throws io::RunFolderRefused when
/// sweep.json names another sweep or shard, std::runtime_error when results.csv cannot be read.
ResultsTable read_for_resume(const std::filesystem::path& dir, const SweepPlan& plan, const Shard& shard,
                             std::string* note);

/// Counts of each status in the table.
nlohmann::json status_counts(const ResultsTable& t);

/// The figures of the sweep (plots.hpp) into dir, each with its .gp script; returns why any was not drawn. The
/// names of the files written (or attempted) are added to *written.
std::vector<std::string> write_figures(const std::filesystem::path& dir, const nlohmann::json& identity,
                                       const ResultsTable& t, std::vector<std::string>* written);
/// The last of a sweep's or a merge's files: the figures (write_figures) into dir, each note on stderr after
/// `who` ("tandem-sweep", "tandem-sweep merge"), their names added to sweep_json's "files", then dir/sweep.json.
void write_figures_into(const std::filesystem::path& dir, nlohmann::json& sweep_json, const ResultsTable& t,
                        const char* who);

/// tandem-sweep merge DIR... --out OUT [--overwrite]: returns the exit status.
int merge_main(const std::vector<std::string>& args);

}  // namespace tandem::sweep
