#pragma once
// the one quantile: linear between order statistics (Hyndman & Fan type 7, numpy's default).

#include <utility>
#include <vector>

namespace tacksim {

/// Quantile q (0..1) of `sorted` (ascending, not empty).
double SortedQuantile(const std::vector<double>& sorted, double q);

/// Quantile q of `v` in any order; NaN when empty.
double Quantile(std::vector<double> v, double q);

/// Quantile(v, 0.5): the middle value, or the mean of the two middle ones.
inline double Median(std::vector<double> v) { return Quantile(std::move(v), 0.5); }

}  // namespace tacksim
