/* Private layout of frond_points and helpers shared by points.c and reader.c; not installed. */
#ifndef FROND_POINTS_IMPL_H
#define FROND_POINTS_IMPL_H

#include <stddef.h>

#include "frond/points.h"
#include "internal.h"

struct frond_points {
  frond_index n;  /* number of sites, >= 1 */
  int nvalues;    /* value columns, >= 0 */
  double *xy;     /* 2n numbers, interleaved x0 y0 x1 y1 ... */
  double *values; /* n * nvalues numbers, column-major; NULL when nvalues == 0 */
};

/* Wrap arrays the caller has already validated, taking ownership of them: on
 * failure (FROND_ERR_NOMEM) they are freed too, so the caller never has to
 * decide who cleans up.  Lets the reader avoid a second copy of large files. */
frond_status frond__points_adopt(frond_points **out, frond_index n, int nvalues, double *xy,
                                 double *values, frond_error *err);

/* Group coincident sites (exact equality of both coordinates, so -0.0 and
 * 0.0 coincide): rep[i] is the smallest index j with xy[j] == xy[i], so
 * rep[i] == i for the first occurrence of every site.  Linear time for
 * ordinary data, O(n log n) at worst.  Returns the number of distinct sites,
 * or -1 when scratch memory cannot be allocated. */
frond_index frond__points_coincident(const double *xy, frond_index n, frond_index *rep);

/* Format v with the fewest significant digits (15..17) that read back exactly,
 * so messages show 0.1 rather than 0.10000000000000001. */
void frond__format_double(char *buf, size_t size, double v);

#endif
