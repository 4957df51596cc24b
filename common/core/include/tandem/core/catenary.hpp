#pragma once
/// @file catenary.hpp
/// Quasi-static catenary between two cable ends (paper Section II-A, corrected by ERRATA.md).
///
/// Curve: Y = y_c + a cosh((X - x_c)/a); horizontal tension H = w a with w = lambda g.
/// Forces returned are those the cable exerts on each end (world frame, y or z up). They satisfy
/// force_on_tool + force_on_base = (0, -w L) exactly up to rounding.
/// The paper's tension at the tool (eq. 2) is T^c = -force_on_tool = (s H, V1).
#include "tandem/core/types.hpp"

namespace tandem::core {

enum class CatenaryStatus {
  kOk,            ///< a catenary exists; forces are valid
  kTaut,          ///< end distance >= L: no catenary (forces are zero, never NaN)
  kInvalidInput,  ///< non-finite input or non-positive L, lambda or g
};

/// Short lower-case name: "ok", "taut", "invalid".
const char* to_string(CatenaryStatus s);

struct CatenaryParams {
  double length_m{10.0};     ///< unstretched cable length L, > 0
  double lambda_kgpm{0.5};   ///< mass per unit length, > 0
  double g_mps2{9.81};       ///< gravity, > 0
};

struct CatenaryResult2 {
  CatenaryStatus status{CatenaryStatus::kInvalidInput};
  double a_m{0.0};            ///< catenary parameter a = H / w (0 for a vertical cable)
  double horizontal_tension_n{0.0};  ///< H = w a
  Vec2 vertex_m{Vec2::Zero()};       ///< (x_c, y_c); may lie outside the span
  Vec2 force_on_tool_n{Vec2::Zero()};
  Vec2 force_on_base_n{Vec2::Zero()};
  const char* error{""};      ///< static message when status != kOk
};

struct CatenaryResult3 {
  CatenaryStatus status{CatenaryStatus::kInvalidInput};
  double a_m{0.0};
  double horizontal_tension_n{0.0};
  Vec3 force_on_tool_n{Vec3::Zero()};
  Vec3 force_on_base_n{Vec3::Zero()};
  const char* error{""};
};

/// Planar catenary: base P0 = p_base_m, tool P = p_tool_m, y up. Never returns NaN or Inf.
CatenaryResult2 solve_catenary(const Vec2& p_base_m, const Vec2& p_tool_m, const CatenaryParams& params);

/// 3-D catenary (z up): the cable lies in the vertical plane through both ends.
CatenaryResult3 solve_catenary(const Vec3& p_base_m, const Vec3& p_tool_m, const CatenaryParams& params);

}  // namespace tandem::core
