#pragma once
/// @file cable.hpp
/// Lumped-mass cable (the paper's simulation plant, Section V, after Kotaru & Sreenath), planar (Vec2, y up)
/// and 3-D (Vec3, z up): one implementation, templated on the vector type, whose planar instantiation
/// performs exactly the operations of the planar model. A 3-D cable whose ends stay in the x-z plane
/// therefore reproduces the planar cable bit for bit (planar y <-> 3-D z), with every y exactly 0.
///
/// N segments of rest length L/N. Each segment's mass lambda L / N is split half onto its two nodes:
/// interior nodes carry lambda L / N, the two end half-masses ride on the UAVs (their weight is part of
/// the force on each end; their inertia is the UAV's). Links are tension-only axial spring-dampers:
/// k = EA / (L/N), c = 2 zeta sqrt(k m_node); tension = max(0, k (l - l0) + c dl/dt) when l > l0, else 0.
/// Node 0 is the base end, node N the tool end. Contract (MoorDyn style): end kinematics in, end forces out.
#include <vector>

#include "tandem/core/types.hpp"

namespace tandem::core {

struct CableParams {
  double length_m{10.0};
  double lambda_kgpm{0.5};
  int segments{10};
  double axial_stiffness_n{1.0e5};  ///< EA; +infinity means inextensible (statics only)
  double damping_ratio{0.05};       ///< zeta of one link's axial mode, >= 0
  double g_mps2{9.81};
};

/// Throws std::invalid_argument naming the field and value, e.g. "cable.length_m = -1: must be > 0".
/// Infinite axial_stiffness_n is accepted here; LumpedMassCable's dynamics reject it.
void validate(const CableParams& p, const char* prefix = "cable");

enum class CableStatus { kOk, kTaut, kNotConverged, kInvalidInput, kNonFinite };
const char* to_string(CableStatus s);

/// Kinematics of the two ends at the start of a step; held as constant velocity over the step.
template <class V>
struct CableEndsT {
  V p_base_m{V::Zero()};
  V v_base_mps{V::Zero()};
  V p_tool_m{V::Zero()};
  V v_tool_mps{V::Zero()};
};

template <class V>
struct CableOutputT {
  V force_on_base_n{V::Zero()};  ///< includes the weight of the base-end half-mass
  V force_on_tool_n{V::Zero()};  ///< includes the weight of the tool-end half-mass
  CableStatus status{CableStatus::kOk};
};

/// Discrete static equilibrium of the chain (including stretch) between two fixed ends.
template <class V>
struct CableStaticsT {
  CableStatus status{CableStatus::kInvalidInput};
  std::vector<V> nodes_m;            ///< N+1 nodes, base first
  V force_on_base_n{V::Zero()};
  V force_on_tool_n{V::Zero()};
  int iterations{0};
};

using CableEnds = CableEndsT<Vec2>;
using CableOutput = CableOutputT<Vec2>;
using CableStatics = CableStaticsT<Vec2>;
using CableEnds3 = CableEndsT<Vec3>;
using CableOutput3 = CableOutputT<Vec3>;
using CableStatics3 = CableStaticsT<Vec3>;

/// Static equilibrium for the given ends. axial_stiffness_n may be +infinity (inextensible links).
/// kTaut when no equilibrium exists (ends farther apart than the stretched chain can reach with
/// finite tension for an inextensible chain: distance >= L).
CableStatics solve_cable_statics(const CableParams& p, const Vec2& p_base_m, const Vec2& p_tool_m);

/// 3-D statics (z up): the planar equilibrium in the vertical plane through the two ends, its horizontal
/// axis u = +-(horizontal direction base -> tool) oriented with u_x > 0 (or u_x = 0, u_y > 0), so that
/// for ends in the x-z plane u = (1, 0) and the result is the planar one, embedded exactly. A vertical
/// span (ends above one another) uses u = (1, 0). The end nodes are the given end positions exactly.
CableStatics3 solve_cable_statics_3d(const CableParams& p, const Vec3& p_base_m, const Vec3& p_tool_m);

/// The 3-D overload for any 3-vector expression. (Eigen converts any vector expression to any fixed size,
/// so plain Vec2 and Vec3 overloads would make solve_cable_statics(p, Vec2::Zero(), ...) ambiguous.)
template <class A, class B>
  requires(A::RowsAtCompileTime == 3 && B::RowsAtCompileTime == 3)
CableStatics3 solve_cable_statics(const CableParams& p, const A& p_base_m, const B& p_tool_m) {
  return solve_cable_statics_3d(p, Vec3(p_base_m), Vec3(p_tool_m));
}

/// Longest stable RK4 sub-step [s] of the dynamics: kRk4StableHOmega / |lambda| of the highest axial mode
/// ~ 2 N sqrt(EA / (lambda L^2)) (damping included). 0 or NaN for unusable parameters.
double cable_rk4_max_substep_s(const CableParams& p);

/// The dynamic chain. V is Vec2 (planar, y up) or Vec3 (z up); gravity acts along the last component.
template <class V>
class LumpedMassCableT {
 public:
  using Ends = CableEndsT<V>;
  using Output = CableOutputT<V>;
  /// Index of the vertical (up) component: y in the plane, z in space.
  static constexpr int kUp = V::RowsAtCompileTime - 1;

  /// Throws std::invalid_argument (via validate) on bad params or infinite stiffness.
  explicit LumpedMassCableT(const CableParams& params);

  /// Places the cable at rest in its discrete static equilibrium for the given ends.
  CableStatus init_static(const V& p_base_m, const V& p_tool_m);

  /// Forces on both ends for the current node state and the given end kinematics (no state change).
  Output forces(const Ends& ends) const;

  /// Returns the forces at the start of the step (as forces(ends)), then advances the interior nodes
  /// over dt_s with RK4 sub-steps, the ends moving at constant velocity from their given positions.
  Output step(const Ends& ends, double dt_s);

  /// Sub-steps used for a step of dt_s: ceil(dt_s * omega_max / h_max) with omega_max the highest axial
  /// mode ~ 2 N sqrt(EA / (lambda L^2)) (damping included), at least 1.
  int substeps(double dt_s) const;

  /// All N+1 node positions (ends as last set by init_static/step), base first.
  const std::vector<V>& nodes_m() const { return pos_; }
  const std::vector<V>& velocities_mps() const { return vel_; }

  /// Kinetic + gravitational + elastic energy of the interior nodes and links [J] (ends excluded
  /// from kinetic energy; their potential is excluded).
  double energy_j() const;

  const CableParams& params() const { return p_; }

 private:
  CableParams p_;
  double node_mass_kg_{0.0};
  double rest_len_m_{0.0};
  double k_npm_{0.0};
  double c_nspm_{0.0};
  std::vector<V> pos_;  // N+1
  std::vector<V> vel_;  // N+1

  // Implementation details (no API): RK4 sub-step bound and preallocated work buffers so that
  // step() never allocates.
  double h_max_s_{0.0};
  std::vector<V> x_work_, v_work_, x_stage_, v_stage_, acc_, sum_x_, sum_v_;  // N+1 each
  V link_force(const V& xa, const V& xb, const V& va, const V& vb) const;
  void accelerations(const V* x, const V* v, V* a) const;
  friend struct CableTestAccess;  // unit tests only: set arbitrary node states
};

// Both instantiations are compiled once, in cable_dynamics.cpp.
extern template class LumpedMassCableT<Vec2>;
extern template class LumpedMassCableT<Vec3>;

using LumpedMassCable = LumpedMassCableT<Vec2>;   ///< planar (y up)
using LumpedMassCable3 = LumpedMassCableT<Vec3>;  ///< 3-D (z up)

}  // namespace tandem::core
