#pragma once
/// @file step_handoff.hpp
/// The hand-off from the ground station's recorder to its live server: a bounded single-producer,
/// single-consumer ring. The producer (the recorder's thread) never blocks and never allocates once a slot has
/// held a value of the same size: a full ring refuses the value (the caller counts it as dropped). The consumer
/// (the server's thread) swaps values out, so slots keep their storage for the next push.
#include <atomic>
#include <cstddef>
#include <new>
#include <stdexcept>
#include <utility>
#include <vector>

namespace tandem::live {

template <class T>
class SpscRing {
 public:
  /// capacity: how many values the ring holds at most (>= 1).
  explicit SpscRing(std::size_t capacity) : slots_(capacity + 1) {
    if (capacity == 0) throw std::invalid_argument("SpscRing capacity must be >= 1");
  }
  SpscRing(const SpscRing&) = delete;
  SpscRing& operator=(const SpscRing&) = delete;

  /// Producer only. Copies v into the next slot; false (nothing copied) when the ring is full.
  bool try_push(const T& v) {
    const std::size_t t = tail_.load(std::memory_order_relaxed);
    const std::size_t next = t + 1 == slots_.size() ? 0 : t + 1;
    if (next == head_.load(std::memory_order_acquire)) return false;
    slots_[t] = v;  // copy-assignment: a vector in T reuses the slot's capacity
    tail_.store(next, std::memory_order_release);
    return true;
  }

  /// Consumer only. Swaps the oldest value into out; false when the ring is empty.
  bool try_pop(T& out) {
    const std::size_t h = head_.load(std::memory_order_relaxed);
    if (h == tail_.load(std::memory_order_acquire)) return false;
    using std::swap;
    swap(out, slots_[h]);
    head_.store(h + 1 == slots_.size() ? 0 : h + 1, std::memory_order_release);
    return true;
  }

  std::size_t capacity() const { return slots_.size() - 1; }

 private:
  std::vector<T> slots_;
  alignas(64) std::atomic<std::size_t> head_{0};  // next slot to pop (written by the consumer)
  alignas(64) std::atomic<std::size_t> tail_{0};  // next slot to push (written by the producer)
};

}  // namespace tandem::live
