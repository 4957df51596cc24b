#pragma once
/// @file draws.hpp
/// Monte Carlo draws that depend only on (seed, draw index, key path): draw j of a key is the same whatever
/// the other keys, the number of runs, the shard or the thread that asks for it. Each (seed, j, key) seeds
/// its own std::mt19937_64 (whose output the C++ standard fixes) through a splitmix64 hash, and the
/// distributions are computed here from the engine's raw 64-bit output (no std::*_distribution, whose
/// algorithms differ between standard libraries).
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "tandem/sweep/spec.hpp"

namespace tandem::sweep {

/// splitmix64's finaliser: a bijection of 64-bit words that mixes every input bit into every output bit.
std::uint64_t mix64(std::uint64_t x);
/// The engine seed of draw `draw` of `key` in a sweep seeded `seed`.
std::uint64_t draw_seed(std::uint64_t seed, std::int64_t draw, const std::string& key);
/// A uniform number in the open interval (0, 1) from one engine output: (53 high bits + 1/2) / 2^53.
double unit_open(std::mt19937_64& engine);

/// Standard normal CDF Phi(x) = erfc(-x / sqrt 2) / 2.
double normal_cdf(double x);
/// Phi^-1(p) for 0 < p < 1: Acklam's rational approximation refined by one Halley step (full double precision).
double normal_quantile(double p);
/// Probability that N(mean, std^2) lies in [lo, hi].
double truncated_normal_mass(double mean, double std, double lo, double hi);
/// The value of N(mean, std^2) truncated to [lo, hi] at probability u in (0, 1) (inverse CDF: one engine output
/// per draw, whatever the bounds; the upper tail is mirrored so that both tails keep their precision).
double truncated_normal(double mean, double std, double lo, double hi, double u);

/// of times factor, element by element; a list of three positive numbers that satisfies a triangle inequality
/// (each at most the sum of the other two, core::require_inertia's rule) keeps it after rounding (an element the
/// rounding put above the sum of the others is set to that sum, within two ulps).
std::vector<double> scaled(const std::vector<double>& of, double factor);
/// The value a drawn number x gives: x itself, or for a scale distribution (d.of not empty) the list
/// scaled(d.of, x), in YAML flow form ("[0.033, 0.033, 0.055]", each element in shortest round-trip form).
Value distribution_value(const Distribution& d, double x);
/// Draw `draw` of `key` from d.
Value draw_value(const Distribution& d, std::uint64_t seed, std::int64_t draw, const std::string& key);

}  // namespace tandem::sweep
