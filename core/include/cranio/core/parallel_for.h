// A parallel loop whose errors survive it: exceptions cannot leave an
// OpenMP region, so each index's is kept and the lowest index's rethrown
// after the loop (the same error a serial loop would have thrown first).
#pragma once

#include <cstddef>
#include <functional>

namespace cranio {

// body(i) for every i in [0, n), over the OpenMP threads, `chunk` indices
// at a time (dynamic schedule: the bodies may differ in cost). Loops inside
// a body run on one thread when it is already in a parallel region.
void parallel_for(std::size_t n, const std::function<void(std::size_t)>& body, int chunk = 1);

}  // namespace cranio
