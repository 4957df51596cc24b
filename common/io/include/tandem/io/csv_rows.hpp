#pragma once
/// @file csv_rows.hpp
/// The three run files' columns and rows (tool.csv, base.csv, cable.csv), written in shortest round-trip
/// form so that the recorded doubles read back exactly. The recorder and its resume share them, so that a
/// resumed folder holds the same bytes as an uninterrupted one.
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "tandem/core/samples.hpp"
#include "tandem/core/samples3d.hpp"

namespace tandem::io::csv {

/// Header lines, without the '\n'.
std::string tool_header();
std::string base_header();
std::string cable_header(int segments);

/// Rows, each ending in '\n', replacing the contents of b. The cable force is a pointer: null writes empty
/// fields (its sample is missing), so a complete partial record gives the same bytes as a whole one.
void tool_row(std::string& b, const core::VehicleSample& t, const core::ToolTelemetry& tl,
              const core::Vec2* force_on_tool_n);
void base_row(std::string& b, const core::VehicleSample& base, const core::Vec2* force_on_base_n);
/// Nodes beyond c.nodes_m are written as NaN; segments + 1 nodes in all.
void cable_row(std::string& b, const core::CableSample& c, int segments);

/// The fields of one line between its commas (no quoting: no field holds a comma).
/// dimension: 3 (x, y horizontal, z up): tool.csv, base.csv and cable.csv of a 3-D run, numbers as the planar
/// rows (shortest round-trip). The attitude: unit quaternion of R_WB (w >= 0) and its Z-Y-X roll, pitch, yaw.
std::string tool_header3();
/// base.csv: position, velocity and the cable's force; a dynamic base (base.mode: dynamic) adds, after the velocity,
/// its attitude quaternion, body rates, the thrust and three torques its hover law commanded, and the flags of
/// the bounds that acted (as tool.csv's).
std::string base_header3(bool dynamic);
std::string cable_header3(int segments);
void tool_row3(std::string& b, const core::StepRecord3& r);
void base_row3(std::string& b, const core::StepRecord3& r, bool dynamic);
/// The same rows of a real-time step whose cable or base sample did not arrive: a null pointer leaves its
/// columns empty (cable_f*_on_tool_n, base_*_m; cable_f*_on_base_n). With every pointer set, the rows above.
void tool_row3(std::string& b, const core::StepRecord3& r, const core::Vec3* force_on_tool_n, const core::Vec3* base_p_m);
void base_row3(std::string& b, const core::StepRecord3& r, bool dynamic, const core::Vec3* force_on_base_n);
void cable_row3(std::string& b, const core::StepRecord3& r, int segments);

std::vector<std::string_view> split(std::string_view line);
/// Index of the column `name` in a header line; throws std::logic_error when it has none.
std::size_t column_of(const std::string& header, std::string_view name);

}  // namespace tandem::io::csv
