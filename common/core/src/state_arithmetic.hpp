#pragma once
// Runge-Kutta arithmetic over the members of a state struct, named as pointers to member. Each member gets the
// expression written out for it, so the floating-point operations are exactly those of the spelled-out lines.

namespace tandem::core::detail {

/// s + h d, member by member.
template <auto... Members, class State>
State axpy_members(const State& s, double h, const State& d) {
  State r;
  ((r.*Members = s.*Members + h * d.*Members), ...);
  return r;
}

/// The classical RK4 update s + dt/6 (k1 + 2 k2 + 2 k3 + k4), member by member.
template <auto... Members, class State>
State rk4_combine_members(const State& s, double dt_s, const State& k1, const State& k2, const State& k3,
                          const State& k4) {
  const double w = dt_s / 6.0;
  State r;
  ((r.*Members = s.*Members + w * (k1.*Members + 2.0 * k2.*Members + 2.0 * k3.*Members + k4.*Members)), ...);
  return r;
}

}  // namespace tandem::core::detail
