#pragma once
// OpenMP without a hard dependency: the library builds and gives the same results without it.
// CDBCM_OMP(directive) expands to `#pragma omp directive` only when the translation unit is
// compiled with OpenMP (-fopenmp defines _OPENMP); otherwise it expands to nothing, so that a
// build without OpenMP sees no unknown pragma (-Wunknown-pragmas is part of -Wall).

#if defined(_OPENMP)
#include <omp.h>
#define CDBCM_OMP(directive) _Pragma(CDBCM_OMP_STRINGIFY(omp directive))
#define CDBCM_OMP_STRINGIFY(text) #text
#else
#define CDBCM_OMP(directive)
#endif

namespace cdbcm::solver::detail {

/// Threads an OpenMP parallel region would get (omp_get_max_threads), 1 without OpenMP.
inline int max_threads() {
#if defined(_OPENMP)
  return omp_get_max_threads();
#else
  return 1;
#endif
}

/// This thread's number in the innermost parallel region (omp_get_thread_num), 0 outside one and
/// without OpenMP.
inline int thread_index() {
#if defined(_OPENMP)
  return omp_get_thread_num();
#else
  return 0;
#endif
}

}  // namespace cdbcm::solver::detail
