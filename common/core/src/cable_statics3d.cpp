/// @file cable_statics3d.cpp
/// 3-D statics of the lumped-mass chain: the planar equilibrium (cable_statics.cpp) in the vertical plane
/// through the two ends. Gravity lies in that plane and the planar solution balances every node in it, so
/// the embedded chain is the 3-D equilibrium as well.
#include "tandem/core/cable.hpp"

#include <cmath>

#include "cable_internal.hpp"

namespace tandem::core {

CableStatics3 solve_cable_statics_3d(const CableParams& p, const Vec3& p_base_m, const Vec3& p_tool_m) {
  CableStatics3 out;
  if (!cable_detail::finite(p_base_m) || !cable_detail::finite(p_tool_m)) return out;  // kInvalidInput
  // Horizontal axis u of the plane, oriented with u_x > 0 (u_x = 0: u_y > 0). For ends in the x-z plane
  // u = (1, 0) exactly (sqrt(dx^2) = |dx|), n = (-0, 1), and every mapping below is the identity on x and z.
  const double dx = p_tool_m.x() - p_base_m.x();
  const double dy = p_tool_m.y() - p_base_m.y();
  double rho = std::sqrt(dx * dx + dy * dy);
  if (rho < 1e-140 && (dx != 0.0 || dy != 0.0)) rho = std::hypot(dx, dy);  // the squares underflowed
  Vec2 u(1.0, 0.0);
  if (rho > 0.0 && std::isfinite(rho)) {
    u = Vec2(dx / rho, dy / rho);
    if (u.x() < 0.0 || (u.x() == 0.0 && u.y() < 0.0)) u = -u;
  }
  const Vec2 n(-u.y(), u.x());
  // Offset of the plane along n (the same for both ends up to rounding; the base's is used).
  const double offset = n.x() * p_base_m.x() + n.y() * p_base_m.y();
  const auto to_plane = [&](const Vec3& q) { return Vec2(u.x() * q.x() + u.y() * q.y(), q.z()); };
  // + 0.0 turns a -0 from a product with a structural zero into +0 (and changes nothing else).
  const auto from_plane = [&](const Vec2& q) {
    return Vec3(q.x() * u.x() + offset * n.x() + 0.0, q.x() * u.y() + offset * n.y() + 0.0, q.y());
  };
  const auto force_from_plane = [&](const Vec2& f) { return Vec3(f.x() * u.x() + 0.0, f.x() * u.y() + 0.0, f.y()); };

  const CableStatics planar = solve_cable_statics(p, to_plane(p_base_m), to_plane(p_tool_m));
  out.status = planar.status;
  out.iterations = planar.iterations;
  if (planar.status == CableStatus::kInvalidInput) return out;
  out.nodes_m.resize(planar.nodes_m.size());
  for (std::size_t i = 0; i < planar.nodes_m.size(); ++i) out.nodes_m[i] = from_plane(planar.nodes_m[i]);
  out.nodes_m.front() = p_base_m;
  out.nodes_m.back() = p_tool_m;
  out.force_on_base_n = force_from_plane(planar.force_on_base_n);
  out.force_on_tool_n = force_from_plane(planar.force_on_tool_n);
  return out;
}

}  // namespace tandem::core
