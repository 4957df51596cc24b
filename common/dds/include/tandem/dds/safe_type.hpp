#pragma once
/// @file safe_type.hpp
/// The generated deserialisers throw on a malformed payload (fastcdr's BadParamException for a bad
/// encapsulation header, for instance), and Fast DDS would let that escape on its receive thread. Every
/// topic registers its type through SafeType, which turns any exception into a rejected sample, so a
/// malformed packet from the network is dropped and never takes a process down.
#include <atomic>
#include <cstdint>

#include <fastdds/rtps/common/SerializedPayload.h>

namespace tandem::dds {

template <class PubSubT>
class SafeType final : public PubSubT {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    try {
      return PubSubT::deserialize(payload, data);
    } catch (...) {
      rejected_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
  }
  std::uint64_t rejected() const { return rejected_.load(std::memory_order_relaxed); }

 private:
  std::atomic<std::uint64_t> rejected_{0};
};

}  // namespace tandem::dds
