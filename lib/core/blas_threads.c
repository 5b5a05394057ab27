/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Whether BLAS may be called from several OpenMP threads at once without harm.  OpenBLAS's
 * pthreads build (Debian's default) runs its own thread pool behind every call; OpenMP
 * threads that each call it for small systems then fight over that pool (the RBF-FD stencils
 * of 40,000 nodes took 5.5 s on two threads against 0.7 s with one OpenBLAS thread).  Its
 * OpenMP and sequential builds, a single OpenBLAS thread, or another BLAS are fine.  The
 * question is asked of OpenBLAS (weak symbols: other BLAS libraries lack them) and nothing is
 * changed: its thread count belongs to the application. */
#include "blas.h"

extern int openblas_get_parallel(void) __attribute__((weak));
extern int openblas_get_num_threads(void) __attribute__((weak));

int frond__blas_concurrent_ok(void)
{
  if (!openblas_get_parallel || !openblas_get_num_threads) return 1;
  return openblas_get_parallel() != 1 || openblas_get_num_threads() <= 1;
}
