#pragma once
// a parallel loop over independent items, for work whose results land in slots of their own
// (each item writes only its own slot, so the result is the same for any number of threads).

#include <cstddef>
#include <functional>

namespace tacksim {

/// Calls fn(i) for every i in [0, n) on `jobs` threads (0: one per core). The first exception
/// thrown stops the others taking new items and is rethrown once all have stopped.
void ParallelFor(size_t n, int jobs, const std::function<void(size_t)>& fn);

}  // namespace tacksim
