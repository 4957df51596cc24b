#pragma once
/// @file cable.hpp
/// Planar lumped-mass cable (the paper's simulation plant, Section V, after Kotaru & Sreenath).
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
struct CableEnds {
  Vec2 p_base_m{Vec2::Zero()};
  Vec2 v_base_mps{Vec2::Zero()};
  Vec2 p_tool_m{Vec2::Zero()};
  Vec2 v_tool_mps{Vec2::Zero()};
};

struct CableOutput {
  Vec2 force_on_base_n{Vec2::Zero()};  ///< includes the weight of the base-end half-mass
  Vec2 force_on_tool_n{Vec2::Zero()};  ///< includes the weight of the tool-end half-mass
  CableStatus status{CableStatus::kOk};
};

/// Discrete static equilibrium of the chain (including stretch) between two fixed ends.
struct CableStatics {
  CableStatus status{CableStatus::kInvalidInput};
  std::vector<Vec2> nodes_m;            ///< N+1 nodes, base first
  Vec2 force_on_base_n{Vec2::Zero()};
  Vec2 force_on_tool_n{Vec2::Zero()};
  int iterations{0};
};

/// Static equilibrium for the given ends. axial_stiffness_n may be +infinity (inextensible links).
/// kTaut when no equilibrium exists (ends farther apart than the stretched chain can reach with
/// finite tension for an inextensible chain: distance >= L).
CableStatics solve_cable_statics(const CableParams& p, const Vec2& p_base_m, const Vec2& p_tool_m);

/// Longest stable RK4 sub-step [s] of the dynamics: kRk4StableHOmega / |lambda| of the highest axial mode
/// ~ 2 N sqrt(EA / (lambda L^2)) (damping included). 0 or NaN for unusable parameters.
double cable_rk4_max_substep_s(const CableParams& p);

class LumpedMassCable {
 public:
  /// Throws std::invalid_argument (via validate) on bad params or infinite stiffness.
  explicit LumpedMassCable(const CableParams& params);

  /// Places the cable at rest in its discrete static equilibrium for the given ends.
  CableStatus init_static(const Vec2& p_base_m, const Vec2& p_tool_m);

  /// Forces on both ends for the current node state and the given end kinematics (no state change).
  CableOutput forces(const CableEnds& ends) const;

  /// Returns the forces at the start of the step (as forces(ends)), then advances the interior nodes
  /// over dt_s with RK4 sub-steps, the ends moving at constant velocity from their given positions.
  CableOutput step(const CableEnds& ends, double dt_s);

  /// Sub-steps used for a step of dt_s: ceil(dt_s * omega_max / h_max) with omega_max the highest axial
  /// mode ~ 2 N sqrt(EA / (lambda L^2)) (damping included), at least 1.
  int substeps(double dt_s) const;

  /// All N+1 node positions (ends as last set by init_static/step), base first.
  const std::vector<Vec2>& nodes_m() const { return pos_; }
  const std::vector<Vec2>& velocities_mps() const { return vel_; }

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
  std::vector<Vec2> pos_;  // N+1
  std::vector<Vec2> vel_;  // N+1

  // Implementation details (no API): RK4 sub-step bound and preallocated work buffers so that
  // step() never allocates.
  double h_max_s_{0.0};
  std::vector<Vec2> x_work_, v_work_, x_stage_, v_stage_, acc_, sum_x_, sum_v_;  // N+1 each
  Vec2 link_force(const Vec2& xa, const Vec2& xb, const Vec2& va, const Vec2& vb) const;
  void accelerations(const Vec2* x, const Vec2* v, Vec2* a) const;
  friend struct CableTestAccess;  // unit tests only: set arbitrary node states
};

}  // namespace tandem::core
