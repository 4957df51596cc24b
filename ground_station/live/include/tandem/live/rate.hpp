#pragma once
/// @file rate.hpp
/// The live server's rates, pure (time is passed in): the decimation stride of the recorder's hand-off and the
/// token buckets that cap each channel's stream and each client's input.
#include <algorithm>
#include <cmath>
#include <cstdint>

namespace tandem::live {

/// Every how many steps the recorder offers a step to the live server so that the offered steps are at most
/// rate_hz apart in simulation time: ceil(1 / (rate_hz * control_period_s)), at least 1. In real time that is at
/// most rate_hz per second; in lockstep the channels' buckets cap what is sent.
inline std::int64_t offer_stride(double rate_hz, double control_period_s) {
  const double steps = 1.0 / (rate_hz * control_period_s);
  // 1e-9: 1 / (50 * 0.001) is 20 up to rounding, and must give 20, not 21.
  return std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(steps - 1e-9)));
}

/// A token bucket: `rate` tokens a second, at most `burst`; take() spends one. Over any interval of length T,
/// at most rate * T + burst takes succeed. Starts full.
class TokenBucket {
 public:
  TokenBucket(double rate_per_s, double burst) : rate_(rate_per_s), burst_(burst), tokens_(burst) {}
  /// now_s: a monotonic clock [s]. True (one token spent) when a token is there.
  bool take(double now_s) {
    if (started_) tokens_ = std::min(burst_, tokens_ + std::max(0.0, now_s - last_s_) * rate_);
    started_ = true;
    last_s_ = now_s;
    if (tokens_ < 1.0) return false;
    tokens_ -= 1.0;
    return true;
  }

 private:
  double rate_, burst_, tokens_;
  double last_s_{0.0};
  bool started_{false};
};

}  // namespace tandem::live
