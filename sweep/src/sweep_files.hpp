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

/// Refuses (io::RunFolderRefused) a folder that holds a sweep (results.csv or sweep.json) unless overwrite, in
/// which case the sweep's files are removed. Call with the folder locked.
void settle_fresh_folder(const std::filesystem::path& dir, bool overwrite);

/// --resume: the rows already in dir/results.csv of this sweep and shard (an incomplete last line dropped, said
/// in *note). A folder without results.csv starts afresh (empty table). Throws io::RunFolderRefused when
/// sweep.json names another sweep or shard, std::runtime_error when results.csv cannot be read.
ResultsTable read_for_resume(const std::filesystem::path& dir, const SweepPlan& plan, const Shard& shard,
                             std::string* note);

/// Counts of each status in the table.
nlohmann::json status_counts(const ResultsTable& t);

/// The figures of the sweep (plots.hpp) into dir, each with its .gp script; returns why any was not drawn.
std::vector<std::string> write_figures(const std::filesystem::path& dir, const nlohmann::json& identity,
                                       const ResultsTable& t);

/// tandem-sweep merge DIR... --out OUT [--overwrite]: returns the exit status.
int merge_main(const std::vector<std::string>& args);

}  // namespace tandem::sweep
