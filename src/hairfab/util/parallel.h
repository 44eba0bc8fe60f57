// parallel_for over an index range, on oneTBB. Exceptions thrown by the body
// propagate to the caller (TBB rethrows the first one).
#pragma once

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <cstddef>

namespace hairfab {

// Calls body(i) for every i in [begin, end), in parallel, in chunks of at
// least `grain` indices.
template <typename Body>
void parallel_for(std::size_t begin, std::size_t end, const Body& body, std::size_t grain = 64) {
  if (end <= begin) return;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(begin, end, grain),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t i = r.begin(); i != r.end(); ++i) body(i);
                    });
}

}  // namespace hairfab
