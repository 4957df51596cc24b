#pragma once
/// @file evaluate.hpp
/// One run of a sweep: the in-process runner (sim::run_in_process, the reference run) with a sink that takes
/// the metrics (io::MetricsAccumulator, the recorder's own, so a run's numbers equal tandem-sim's summary.json)
/// and the peaks, and classifies the run. Nothing is written unless `also` writes it.
#include <atomic>

#include "tandem/core/scenario.hpp"
#include "tandem/sim/lockstep.hpp"
#include "tandem/sweep/results.hpp"
#include "tandem/sweep/spec.hpp"

namespace tandem::sweep {

/// Thrown by execute_run when *stop became true during the run (Ctrl-C): the run is not recorded.
struct RunInterrupted {};

/// Runs scenario with its tool.controller. The outcome:
/// - diverged at the first step whose tracking error ||q1^d - q1|| exceeds limits.max_error_m, or whose error,
///   thrust, sigma estimate, cable force or base position is not finite, or at the step the runner stopped at (cable failure, non-finite vehicle
///   state); the run stops there;
/// - saturated when it ran to the end but an EHGO estimate used by the law (velocity error, sigma, sigma_beta)
///   reached its tool.ehgo.max_* limit, or the commanded tilt reached pi/2 - guard.tilt_margin_rad, at some step:
///   event_step is the first, reason says which and for how many steps;
/// - error when the run threw (its message), ok otherwise.
/// stop is polled every 256 steps (may be null). also, if set, sees every step (a recorder for --keep-runs).
RunOutcome execute_run(const core::Scenario& scenario, const Limits& limits, const std::atomic<bool>* stop,
                       const sim::StepSinkOf<core::Planar>& also = {});

}  // namespace tandem::sweep
