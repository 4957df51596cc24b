#pragma once
/// @file plots.hpp
/// The figures of a sweep, as gnuplot scripts with their data inline (drawn from results.csv, so a merge draws
/// the same figures as a single run):
/// - one numeric grid axis: metrics.png, each metric against the axis, one curve per series (log x for a log
///   axis, log y for the errors), and the time at which the diverged runs diverged;
/// - two numeric grid axes: heatmap.png, the RMS error over the two axes, one panel per series; cells of failed
///   runs are marked (D diverged, R refused, E error; s: saturated);
/// - monte_carlo: mc_rms.png, a histogram and the empirical CDF of the RMS error per series.
/// A series is one combination of the non-numeric axes (the controller above all). A grid axis with one value
/// is not an axis of a figure.
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tandem/sweep/results.hpp"

namespace tandem::sweep {

struct FigureScript {
  std::string png;     ///< file name, "metrics.png"
  std::string script;  ///< the whole gnuplot script
};

/// sweep: the sweep's canonical JSON (to_json(SweepSpec), sweep.json's "sweep"); control_period_s: the base
/// scenario's (the time of divergence when the period is not swept). quoted_output(png) gives the quoted
/// path gnuplot writes the figure to. *notes (if not null) receives why a figure was not drawn.
std::vector<FigureScript> figure_scripts(const nlohmann::json& sweep, const ResultsTable& results,
                                         double control_period_s,
                                         const std::function<std::string(const std::string&)>& quoted_output,
                                         std::vector<std::string>* notes);

}  // namespace tandem::sweep
