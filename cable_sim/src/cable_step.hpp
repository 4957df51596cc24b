#pragma once
/// @file cable_step.hpp
/// The cable's part of a step between its inputs and CableLogic<D>, without DDS, once for both dimensions: at step
/// k the cable gets both vehicles' states k, as in sim::run_in_process<D>. CableNode<D> runs it on DDS; the stepping
/// shell's tests run it on an in-memory bus against run_in_process<D>.
#include <cstdint>
#include <string>

#include "tandem/cable_sim/cable_logic.hpp"

namespace tandem::cable_sim {

template <class D>
class CableStep {
 public:
  using VehicleSample = typename D::VehicleSample;
  using CableSample = typename D::CableSample;

  /// Throws std::invalid_argument (CableLogic: a bad key, no static equilibrium between the initial ends).
  explicit CableStep(const CableLogicParams<D>& params) : logic_(params) {}

  /// Step k on both vehicles' states k: result() is the cable's state k; "" or why the run must end (a failed
  /// cable step; the vehicles end at that step too, as they read its status).
  std::string step(std::int64_t k, const VehicleSample& base_k, const VehicleSample& tool_k) {
    result_ = logic_.step(base_k, tool_k);
    if (result_.status != core::CableStatus::kOk)
      return std::string("cable: ") + core::to_string(result_.status) + " at step " + std::to_string(k);
    return "";
  }

  /// The cable's state of the last step.
  const CableSample& result() const { return result_; }
  const CableLogic<D>& logic() const { return logic_; }

 private:
  CableLogic<D> logic_;
  CableSample result_{};
};

}  // namespace tandem::cable_sim
