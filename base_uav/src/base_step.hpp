#pragma once
/// @file base_step.hpp
/// The base's part of a step between its inputs and BaseLogic<D>, without DDS, once for both dimensions: at step
/// k the logic gets what sim::run_in_process<D> gives it (cable k's force on the base, the tool's state k; the
/// kinematic base ignores the latter, and its node does not subscribe to it). BaseNode<D> runs it on DDS; the
/// stepping shell's tests run it on an in-memory bus against run_in_process<D>.
#include <cstdint>
#include <string>

#include "tandem/base_uav/base_logic.hpp"
#include "tandem/core/catenary.hpp"
#include "tandem/core/step_end.hpp"

namespace tandem::base_uav {

template <class D>
class BaseStep {
 public:
  using VehicleSample = typename D::VehicleSample;
  using CableSample = typename D::CableSample;

  /// Throws std::invalid_argument (BaseLogic). catenary: the true cable's (real time: the force on the base while
  /// the cable's state has stopped); steps: of the run (the last step's successor is not checked).
  BaseStep(const BaseLogicParams<D>& params, const core::CatenaryParams& catenary, std::int64_t steps)
      : logic_(params), catenary_(catenary), steps_(steps) {}

  /// The dynamic base reads the tool's state; the kinematic one does not.
  bool reads_tool() const { return logic_.dynamic(); }

  /// The state that opens step k (the base's vehicle state k).
  VehicleSample open() const { return logic_.sample(); }

  /// A disturbance command, from this step on (BaseLogic::apply).
  core::CommandResult apply(const core::DisturbanceCommand& cmd) { return logic_.apply(cmd); }

  /// Step k on cable k and the tool's state k (null when !reads_tool()): "" or why the run must end. Real time,
  /// while the cable's state has stopped (cable_stale), cable k is the last one received with the quasi-static
  /// catenary force on the base between the base and the tool where it was last seen (the last force where the
  /// catenary has no solution): estimate() of what the base holds.
  std::string step(std::int64_t k, const CableSample& cable_k, const VehicleSample* tool_k, bool cable_stale = false) {
    VehicleSample unread{};  // the kinematic base's: ignored
    unread.step = k;
    const VehicleSample& tool = tool_k ? *tool_k : unread;
    if (cable_stale) {
      used_ = estimate(k, cable_k, tool);
      logic_.advance(used_, tool);
    } else {
      logic_.advance(cable_k, tool);
    }
    return core::non_finite_successor(logic_.sample(), k, steps_, "base");
  }

  /// The catenary estimate the last stale step used (real time).
  const CableSample& estimated() const { return used_; }
  const BaseLogic<D>& logic() const { return logic_; }

 private:
  CableSample estimate(std::int64_t k, const CableSample& last, const VehicleSample& tool) const {
    CableSample c = last;
    const auto cat = core::solve_catenary(logic_.sample().p_m, tool.p_m, catenary_);
    if (cat.status == core::CatenaryStatus::kOk) c.force_on_base_n = cat.force_on_base_n;
    c.step = k;
    return c;
  }

  BaseLogic<D> logic_;
  core::CatenaryParams catenary_;
  std::int64_t steps_;
  CableSample used_{};
};

}  // namespace tandem::base_uav
