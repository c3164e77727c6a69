#pragma once
// The arithmetic of benchmark reports: gaps to a reference and the aggregates over runs.

#include <span>

namespace auvplan {

/// A run "hits" its reference when its gap is at most this (weights are sums of scores).
inline constexpr double kHitTolerance = 1e-9;

/// (reference - value) / reference: 0 at the reference, positive below it, negative for a
/// new best. NaN when there is no usable reference (NaN or <= 0).
double relative_gap(double reference, double value) noexcept;

/// gap <= kHitTolerance (false for NaN).
bool is_hit(double gap) noexcept;

/// Aggregates over the finite entries of `values` (NaN entries are skipped: runs without a
/// reference); NaN when there are none.
double mean_of(std::span<const double> values) noexcept;
double max_of(std::span<const double> values) noexcept;
double min_of(std::span<const double> values) noexcept;
/// The middle value, or the mean of the two middle values for an even count.
double median_of(std::span<const double> values);

}  // namespace auvplan
