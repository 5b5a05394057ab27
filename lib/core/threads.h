/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Per-object thread counts without process-wide state: OpenMP's thread count
 * (nthreads-var) belongs to the calling thread, so an entry point that sets
 * it for the duration of one call and puts it back leaves every other thread
 * of the caller alone.  Objects with threads = 0 leave it as it is (their
 * caller's, or an outer frond object's).  Not installed. */
#ifndef FROND_CORE_THREADS_H
#define FROND_CORE_THREADS_H

#include <stdlib.h>

#ifdef _OPENMP
#include <omp.h>
#endif

/* The value of a "threads" option: an integer 0..1024 into *out; 0 when
 * value is not one. */
static inline int frond__parse_threads(const char *value, int *out)
{
  char *end;
  long k = strtol(value, &end, 10);
  if (*value == '\0' || *end != '\0' || k < 0 || k > 1024) return 0;
  *out = (int)k;
  return 1;
}

typedef struct frond__threads {
  int saved, set;
} frond__threads;

static inline frond__threads frond__threads_enter(int threads)
{
  frond__threads t = {0, 0};
#ifdef _OPENMP
  if (threads > 0) {
    t.saved = omp_get_max_threads();
    t.set = 1;
    omp_set_num_threads(threads);
  }
#else
  (void)threads;
#endif
  return t;
}

static inline void frond__threads_leave(frond__threads t)
{
#ifdef _OPENMP
  if (t.set) omp_set_num_threads(t.saved);
#else
  (void)t;
#endif
}

/* 1 on the thread that entered the current parallel region (the caller's),
 * or outside one. */
static inline int frond__thread_is_caller(void)
{
#ifdef _OPENMP
  return omp_get_thread_num() == 0;
#else
  return 1;
#endif
}

#endif
