#pragma once
/// @file plot.hpp
/// The tracking figure of a run folder (gnuplot), and the two steps every figure of the project shares:
/// quoting a path into a gnuplot script and running a script that writes one PNG.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "tandem/core/types.hpp"

namespace tandem::io {

/// tracking.png like the paper's Fig. 2 (x and y tracking; error of each controller), drawn by gnuplot
/// from the runs' tool.csv files (controller name -> folder holding tool.csv). Returns false with a
/// reason in *why when gnuplot is unavailable or fails, or when a path cannot be written into a gnuplot script
/// (a newline in it); the CSV and JSON files are unaffected. gnuplot runs without a shell, its script
/// (tracking.gp, beside png) quotes every path. Throws std::runtime_error when tracking.gp cannot be written.
bool write_tracking_plot(const std::filesystem::path& png, const std::map<std::string, std::filesystem::path>& runs,
                         std::string* why);

/// The script write_tracking_plot writes, from the figure's path and each controller's tool.csv, all already
/// quoted for gnuplot (quoted_csv not empty). It names the columns it plots by their header ("t_s", "x_m", ...).
std::string tracking_plot_script(const std::string& quoted_png, const std::map<std::string, std::string>& quoted_csv);

/// dimension: 3: tracking.png of a 3-D run: x, y and z against the desired, the error norm, and the path seen
/// from above (x-y) and from the side (x-z) with the cable's nodes drawn at each of cable_snapshots' instants.
/// As write_tracking_plot otherwise (no shell, tracking.gp beside png, false with *why).
bool write_tracking_plot3(const std::filesystem::path& png, const std::map<std::string, std::filesystem::path>& runs,
                          const std::vector<std::vector<core::Vec3>>& cable_snapshots, std::string* why);
std::string tracking_plot_script3(const std::string& quoted_png, const std::map<std::string, std::string>& quoted_csv,
                                  const std::vector<std::vector<core::Vec3>>& cable_snapshots);
/// p as a gnuplot single-quoted string into *out: nothing is special inside one but the quote itself, written
/// twice (no backquote substitution, no macros). A line break would end the command: false, with *why.
bool gnuplot_quoted(const std::filesystem::path& p, std::string* out, std::string* why);

/// Runs gnuplot on script (no shell; stdin /dev/null) after removing png, then checks that png was written.
/// Returns false with a reason in *why when gnuplot cannot start, fails, or writes no png.
bool run_gnuplot(const std::filesystem::path& script, const std::filesystem::path& png, std::string* why);

}  // namespace tandem::io
