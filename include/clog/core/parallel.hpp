#pragma once
/// @file
/// OpenMP helpers that cost nothing for small problems: below the threshold no parallel region is
/// entered at all (even a one-thread region costs a futex round trip in libgomp, measured as
/// ~8 μs per call, which dominated two-particle runs).

#include <cstddef>

#include <omp.h>

namespace clog {

/// f(i) for i in [0, n), in parallel (static schedule) when n >= min_parallel.
template <class F>
void parallel_for(std::size_t n, std::size_t min_parallel, F&& f) {
  if (n < min_parallel || omp_get_max_threads() == 1) {
    for (std::size_t i = 0; i < n; ++i) f(i);
    return;
  }
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) f(i);
}

/// Number of threads to use for a loop over n items: 1 below min_parallel.
inline int thread_count(std::size_t n, std::size_t min_parallel) {
  return n < min_parallel ? 1 : omp_get_max_threads();
}

/// body(t, nthreads) on `nthreads` threads (t = 0 .. nthreads−1), or directly when nthreads = 1.
template <class F>
void parallel_region(int nthreads, F&& body) {
  if (nthreads <= 1) {
    body(0, 1);
    return;
  }
#pragma omp parallel num_threads(nthreads)
  body(omp_get_thread_num(), nthreads);
}

}  // namespace clog
