#pragma once
/// @file evaluate.hpp
/// One run of a sweep: the in-process runner (sim::run_in_process<D>, the reference run, either dimension) with a sink that takes
/// the metrics (io::MetricsAccumulator, the recorder's own, so a run's numbers equal tandem-sim's summary.json)
/// and the peaks, and classifies the run. Nothing is written unless `also` writes it.
#include <atomic>

#include "tandem/core/scenario.hpp"
#include "tandem/sim/lockstep.hpp"
#include "tandem/sweep/results.hpp"
#include "tandem/sweep/spec.hpp"

namespace tandem::sweep {

/// Thrown by execute_run_of when *stop became true during the run (Ctrl-C): the run is not recorded.
struct RunInterrupted {};

/// Runs scenario (of dimension D: core::Planar or core::Spatial) with its tool.controller. The outcome:
/// - diverged at the first step whose tracking error ||q1^d - q1|| (in the plane; in 3-D, in space) exceeds
///   limits.max_error_m, or whose error, thrust, sigma estimate, cable force or base position is not finite, or
///   at the step the runner stopped at (cable failure, non-finite vehicle state); the run stops there;
/// - saturated when it ran to the end but an EHGO estimate used by the law reached its tool.ehgo.max_* limit
///   (planar: velocity error, sigma, sigma_beta; 3-D: velocity error, sigma, on any axis), the commanded tilt
///   reached pi/2 - guard.tilt_margin_rad, or (3-D) the thrust or a torque reached its actuator bound
///   tool.max_thrust_n / tool.max_torque_nm, at some step: event_step is the first, reason says which and for
///   how many steps;
/// - error when the run threw (its message), ok otherwise.
/// peak_tilt_rad is max |beta| in the plane, in 3-D the largest angle of the tool's thrust axis (body z) from the
/// vertical. stop is polled every 256 steps (may be null). also, if set, sees every step (a recorder for
/// --keep-runs).
template <class D>
RunOutcome execute_run_of(const core::Scenario& scenario, const Limits& limits, const std::atomic<bool>* stop,
                          const sim::StepSinkOf<D>& also);
extern template RunOutcome execute_run_of<core::Planar>(const core::Scenario&, const Limits&, const std::atomic<bool>*,
                                                        const sim::StepSinkOf<core::Planar>&);
extern template RunOutcome execute_run_of<core::Spatial>(const core::Scenario&, const Limits&,
                                                         const std::atomic<bool>*, const sim::StepSinkOf<core::Spatial>&);

}  // namespace tandem::sweep
