/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Checked allocation (and the bounding box, a helper every module needs).  Large arrays (dense systems of thousands of sites)
 * are aligned to 2 MiB and marked for transparent huge pages on Linux: first
 * touching 70 MB in 4 KiB pages costs a fault per page, which on a virtual
 * machine took longer than the LU factorization itself. */
#define _DEFAULT_SOURCE /* madvise */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#if defined(__linux__)
#include <sys/mman.h>
#endif

#include "internal.h"

enum { HUGE_ALIGN = 1 << 21, HUGE_MIN = 1 << 21 };

static void *alloc_bytes(size_t bytes)
{
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  if (bytes >= HUGE_MIN) {
    void *p = NULL;
    if (posix_memalign(&p, HUGE_ALIGN, bytes) != 0) return NULL;
    madvise(p, bytes, MADV_HUGEPAGE); /* advice only: failure changes nothing */
    return p;
  }
#endif
  return malloc(bytes);
}

void *frond__malloc_array(frond_index count, size_t size)
{
  if (count < 0 || size == 0) return NULL;
  if (count == 0) count = 1;
  if ((size_t)count > SIZE_MAX / size) return NULL;
  return alloc_bytes((size_t)count * size);
}

void *frond__calloc_array(frond_index count, size_t size)
{
  if (count < 0 || size == 0) return NULL;
  if (count == 0) count = 1;
  if ((size_t)count > SIZE_MAX / size) return NULL;
  size_t bytes = (size_t)count * size;
  if (bytes < HUGE_MIN) return calloc((size_t)count, size);
  void *p = alloc_bytes(bytes);
  if (p) memset(p, 0, bytes);
  return p;
}

void frond__bbox(frond_index n, const double *xy, double box[4])
{
  box[0] = box[2] = INFINITY;
  box[1] = box[3] = -INFINITY;
  for (frond_index i = 0; i < n; i++) {
    box[0] = fmin(box[0], xy[2 * i]);
    box[1] = fmax(box[1], xy[2 * i]);
    box[2] = fmin(box[2], xy[2 * i + 1]);
    box[3] = fmax(box[3], xy[2 * i + 1]);
  }
}

/* The arrays handed to callers come from malloc or posix_memalign, which
 * free releases alike. */
void frond_free(void *p) { free(p); }
