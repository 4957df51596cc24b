#pragma once
/// @file disturbance.hpp
/// Per-axis disturbance on the base UAV (planar: x, y; 3-D: x, y, z): off, a sinusoid A sin(w (t - t0) + phi) for t >= t0, or a step
/// A for t >= t0. The amplitude is a position [m] for the kinematic (paper) base and a force [N] for the
/// dynamic base.
#include <array>
#include <cstddef>
#include <limits>

#include "tandem/core/types.hpp"

namespace tandem::core {

enum class DisturbanceKind { kOff, kSinusoid, kStep };
const char* to_string(DisturbanceKind k);

struct AxisDisturbance {
  DisturbanceKind kind{DisturbanceKind::kOff};
  double amplitude{0.0};                ///< m (kinematic base) or N (dynamic base)
  double angular_frequency_radps{0.0};  ///< sinusoid only
  double phase_rad{0.0};                ///< sinusoid only
  double start_s{0.0};
};

/// Throws std::invalid_argument naming "<prefix>.<field> = <value>: ...". The context-free part only
/// (finite, non-negative frequency and start); scenarios and commands are checked against the physical
/// limits with check_disturbance (tandem/core/limits.hpp).
void validate(const AxisDisturbance& d, const char* prefix);

/// Value and time derivative of one axis at t_s.
struct DisturbanceValue {
  double value{0.0};
  double rate{0.0};
  double accel{0.0};  ///< second time derivative (used to blend a switch, SwitchedAxis)
};
DisturbanceValue evaluate(const AxisDisturbance& d, double t_s);

/// Independent disturbances of N axes: x (index 0), y (1) and, in 3-D, z (2).
template <int N>
struct AxisDisturbances {
  std::array<AxisDisturbance, N> axis{};
  Eigen::Matrix<double, N, 1> value(double t_s) const {
    Eigen::Matrix<double, N, 1> v;
    for (int i = 0; i < N; ++i) v[i] = evaluate(axis[i], t_s).value;
    return v;
  }
  Eigen::Matrix<double, N, 1> rate(double t_s) const {
    Eigen::Matrix<double, N, 1> v;
    for (int i = 0; i < N; ++i) v[i] = evaluate(axis[i], t_s).rate;
    return v;
  }
};
using PlanarDisturbance = AxisDisturbances<2>;   ///< x, y (y up)
using SpatialDisturbance = AxisDisturbances<3>;  ///< x, y, z (z up)

/// How long a kinematic base takes to go over from one disturbance to the next when the operator replaces
/// it during a run [s] (SwitchedAxis; docs/MODEL.md, "Disturbance commands").
inline constexpr double kDisturbanceBlendS = 1.0;

/// One axis whose disturbance the operator may replace during a run. Until the first replace() it is the
/// scenario's disturbance, evaluated exactly as evaluate(). A replacement takes effect at
/// t_s = max(now, its start_s); until then the disturbance before it acts (a newer command for the axis
/// supersedes one whose time has not come). With blend_s > 0 the axis then follows
///   d(t) = d_new(t) + c(t),  c a quintic in (t - t_s) with c, c', c'' at t_s equal to the mismatch between the
///   disturbance in effect and d_new, and c = c' = c'' = 0 from t_s + blend_s on,
/// so that value, rate and acceleration stay continuous: a kinematic base (whose position is the disturbance)
/// never jumps when a disturbance is switched on, off or changed. With blend_s = 0 the switch is immediate (a
/// force on the dynamic base, which only changes the base's acceleration).
class SwitchedAxis {
 public:
  SwitchedAxis() = default;
  explicit SwitchedAxis(const AxisDisturbance& initial) : segments_{{Segment{initial}}}, count_(1) {}
  /// Precondition: next checked (check_disturbance), now_s and blend_s finite, blend_s >= 0.
  void replace(const AxisDisturbance& next, double now_s, double blend_s);
  DisturbanceValue at(double t_s) const;
  /// The newest disturbance accepted for this axis (the one in effect once its start has come).
  const AxisDisturbance& latest() const { return segments_[count_ - 1].d; }

 private:
  struct Segment {
    AxisDisturbance d{};
    double begin_s{-std::numeric_limits<double>::infinity()};
    double blend_s{0.0};
    bool blended{false};  // c != 0: c0, c1, c2 hold the mismatch's value, rate and acceleration at begin_s
    double c0{0.0}, c1{0.0}, c2{0.0};
  };
  const Segment& segment_at(double t_s) const;
  std::array<Segment, 2> segments_{};  // the one in effect and, if its time has not come, the next
  std::size_t count_{1};
};

/// The N axes of a base's disturbance, each a SwitchedAxis: until a replace() exactly the scenario's
/// AxisDisturbances<N> (the same evaluate() per axis, so the same numbers). The one implementation of a switched
/// disturbance for both dimensions (x, y planar; x, y, z in 3-D).
template <int N>
class SwitchedDisturbances {
 public:
  using Vector = Eigen::Matrix<double, N, 1>;
  SwitchedDisturbances() = default;
  explicit SwitchedDisturbances(const AxisDisturbances<N>& initial) {
    for (std::size_t i = 0; i < N; ++i) axes_[i] = SwitchedAxis(initial.axis[i]);
  }
  /// SwitchedAxis::replace of axis `axis`. Precondition: axis in [0, N), as SwitchedAxis::replace.
  void replace(int axis, const AxisDisturbance& next, double now_s, double blend_s) {
    axes_[static_cast<std::size_t>(axis)].replace(next, now_s, blend_s);
  }
  Vector value(double t_s) const {
    Vector v;
    for (int i = 0; i < N; ++i) v[i] = axes_[static_cast<std::size_t>(i)].at(t_s).value;
    return v;
  }
  Vector rate(double t_s) const {
    Vector v;
    for (int i = 0; i < N; ++i) v[i] = axes_[static_cast<std::size_t>(i)].at(t_s).rate;
    return v;
  }
  /// The newest disturbance accepted per axis (the scenario's until a command replaces it).
  AxisDisturbances<N> latest() const {
    AxisDisturbances<N> d;
    for (std::size_t i = 0; i < N; ++i) d.axis[i] = axes_[i].latest();
    return d;
  }

 private:
  std::array<SwitchedAxis, N> axes_{};
};

}  // namespace tandem::core
