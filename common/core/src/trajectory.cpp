#include "tandem/core/trajectory.hpp"

#include <algorithm>

namespace tandem::core {

void rest_to_rest_profile(double u, double out[5]) {
  if (u <= 0.0) {
    out[0] = out[1] = out[2] = out[3] = out[4] = 0.0;
    return;
  }
  if (u >= 1.0) {
    out[0] = 1.0;
    out[1] = out[2] = out[3] = out[4] = 0.0;
    return;
  }
  // s(u) = 126u^5 - 420u^6 + 540u^7 - 315u^8 + 70u^9 and its derivatives, in Horner form.
  const double u2 = u * u, u3 = u2 * u, u4 = u3 * u;
  out[0] = u4 * u * (126.0 + u * (-420.0 + u * (540.0 + u * (-315.0 + u * 70.0))));
  out[1] = u4 * (630.0 + u * (-2520.0 + u * (3780.0 + u * (-2520.0 + u * 630.0))));
  out[2] = u3 * (2520.0 + u * (-12600.0 + u * (22680.0 + u * (-17640.0 + u * 5040.0))));
  out[3] = u2 * (7560.0 + u * (-50400.0 + u * (113400.0 + u * (-105840.0 + u * 35280.0))));
  out[4] = u * (15120.0 + u * (-151200.0 + u * (453600.0 + u * (-529200.0 + u * 211680.0))));
}

template <class V>
TrajectoryT<V>::TrajectoryT(const V& start_m) : start_m_(start_m) {}

template <class V>
double TrajectoryT<V>::end_time_s() const { return segments_.empty() ? 0.0 : segments_.back().t0_s + segments_.back().duration_s; }

template <class V>
const V& TrajectoryT<V>::final_point_m() const { return segments_.empty() ? start_m_ : segments_.back().to_m; }

template <class V>
void TrajectoryT<V>::append(const std::vector<Wp>& waypoints, double t_now_s) {
  double t0 = std::max(t_now_s, end_time_s());
  V from = final_point_m();
  for (const Wp& w : waypoints) {
    segments_.push_back(Segment{t0, w.duration_s, from, w.p_m});
    t0 += w.duration_s;
    from = w.p_m;
  }
}

template <class V>
void TrajectoryT<V>::drop_pending(double t_now_s) {
  segments_.erase(std::remove_if(segments_.begin(), segments_.end(), [&](const Segment& s) { return s.t0_s > t_now_s; }),
                  segments_.end());
}

template <class V>
FlatOutputT<V> TrajectoryT<V>::evaluate(double t_s) const {
  Flat out;
  // The active segment is the last one that has started; before the first, hold the start.
  const Segment* active = nullptr;
  for (const Segment& s : segments_) {
    if (s.t0_s <= t_s) active = &s;
    else break;
  }
  if (active == nullptr) {
    out.p_m = start_m_;
    return out;
  }
  const double T = active->duration_s;
  double prof[5];
  rest_to_rest_profile((t_s - active->t0_s) / T, prof);
  const V delta = active->to_m - active->from_m;
  out.p_m = active->from_m + prof[0] * delta;
  out.v_mps = (prof[1] / T) * delta;
  out.a_mps2 = (prof[2] / (T * T)) * delta;
  out.j_mps3 = (prof[3] / (T * T * T)) * delta;
  out.s_mps4 = (prof[4] / (T * T * T * T)) * delta;
  return out;
}

template class TrajectoryT<Vec2>;
template class TrajectoryT<Vec3>;

}  // namespace tandem::core
