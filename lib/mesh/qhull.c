/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The Delaunay triangulation by Qhull's reentrant library (qhull_r), kept as
 * the reference for frond's own.  Qhull lifts the sites onto the paraboloid
 * ('d'), and the lower facets of the 3-d hull are the Delaunay triangles.
 * Qhull reports trouble on its error stream; that stream is an in-memory
 * buffer here, so that the library stays silent and the first line of
 * Qhull's message can go into frond's own error record. */
#define _POSIX_C_SOURCE 200809L /* open_memstream */
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mesh_impl.h"

#ifdef FROND_HAVE_QHULL
#include <libqhull_r/qhull_ra.h>

#include "predicates.h"

/* Qt: triangulated output (cocircular sites give one facet otherwise); Qbb:
 * scale the lifted coordinate, Qz: a point at infinity, both for precision
 * with cocircular input; Qc: keep coplanar points so that a dropped site can
 * be reported; Q12: accept wide facets rather than fail on them. */
static const char qhull_options[] = "qhull d Qt Qbb Qc Qz Q12";

/* The first line of Qhull's message, for the error record. */
static void first_line(char *dst, size_t size, const char *msg)
{
  size_t len = 0;
  if (msg)
    while (msg[len] && msg[len] != '\n' && len + 1 < size) len++;
  memcpy(dst, msg ? msg : "", len);
  dst[len] = '\0';
}

static frond_status collect_triangles(qhT *qh, frond_index n, const double *xy, frond_mesh **out,
                                      frond_error *err)
{
  facetT *facet;
  vertexT *vertex, **vertexp;
  frond_index count = 0;
  FORALLfacets {
    if (!facet->upperdelaunay) count++;
  }
  frond_mesh *m;
  frond_status st = frond__mesh_alloc(&m, n, xy, count, err);
  if (st != FROND_OK) return st;
  frond_index t = 0;
  FORALLfacets {
    if (facet->upperdelaunay) continue;
    if (qh_setsize(qh, facet->vertices) != 3) {
      frond_mesh_destroy(&m);
      return frond__fail(err, FROND_ERR_INVALID, "Qhull returned a facet of %d vertices",
                         qh_setsize(qh, facet->vertices));
    }
    frond_index *v = m->tri + 3 * t, k = 0;
    FOREACHvertex_(facet->vertices) {
      frond_index id = qh_pointid(qh, vertex->point);
      if (id < 0 || id >= n) {
        frond_mesh_destroy(&m);
        return frond__fail(err, FROND_ERR_INVALID, "Qhull returned an unknown vertex %lld",
                           (long long)id);
      }
      v[k++] = id;
    }
    double o = frond__orient2d(xy + 2 * v[0], xy + 2 * v[1], xy + 2 * v[2]);
    if (o == 0) {
      frond_mesh_destroy(&m);
      return frond__fail(err, FROND_ERR_INVALID,
                         "Qhull returned a zero-area triangle (%lld, %lld, %lld)",
                         (long long)v[0], (long long)v[1], (long long)v[2]);
    }
    if (o < 0) {
      frond_index s = v[1];
      v[1] = v[2];
      v[2] = s;
    }
    t++;
  }
  /* Qhull drops a site it cannot separate from another within its precision;
   * a triangulation that silently misses a site is no triangulation of them */
  unsigned char *used = frond__calloc_array(n, 1);
  if (!used) {
    frond_mesh_destroy(&m);
    return frond__fail(err, FROND_ERR_NOMEM, "out of memory checking Qhull's output");
  }
  for (frond_index i = 0; i < 3 * count; i++) used[m->tri[i]] = 1;
  for (frond_index i = 0; i < n && st == FROND_OK; i++)
    if (!used[i])
      st = frond__fail(err, FROND_ERR_INVALID,
                       "Qhull left out site %lld (nearly coincident or degenerate within its "
                       "precision)",
                       (long long)i);
  free(used);
  if (st == FROND_OK) st = frond__mesh_build_neighbors(m, err);
  if (st != FROND_OK) {
    frond_mesh_destroy(&m);
    return st;
  }
  *out = m;
  return FROND_OK;
}

frond_status frond__delaunay_qhull(frond_mesh **out, frond_index n, const double *xy,
                                   frond_error *err)
{
  if (n > INT_MAX / 4)
    return frond__fail(err, FROND_ERR_RANGE, "%lld sites: too many for Qhull", (long long)n);
  char *msg = NULL;
  size_t msglen = 0;
  FILE *errfile = open_memstream(&msg, &msglen);
  qhT *qh = malloc(sizeof *qh);
  coordT *pts = frond__malloc_array(2 * n, sizeof *pts);
  char options[sizeof qhull_options];
  if (!errfile || !qh || !pts) {
    if (errfile) fclose(errfile);
    free(msg);
    free(qh);
    free(pts);
    return frond__fail(err, FROND_ERR_NOMEM, "out of memory starting Qhull");
  }
  /* Qhull's API takes non-const arrays; give it copies */
  memcpy(pts, xy, sizeof *pts * 2 * (size_t)n);
  memcpy(options, qhull_options, sizeof options);
  /* no QHULL_LIB_CHECK: on a mismatch it prints and exits, and the build
   * already compiled against this library's headers */
  qh_zero(qh, errfile);
  int code = qh_new_qhull(qh, 2, (int)n, pts, False, options, NULL, errfile);
  frond_status st;
  if (code == 0) {
    st = collect_triangles(qh, n, xy, out, err);
  } else {
    char line[256];
    fflush(errfile);
    first_line(line, sizeof line, msg);
    st = frond__fail(err, FROND_ERR_INVALID, "Qhull failed (exit code %d): %s", code, line);
  }
  int curlong, totlong;
  qh_freeqhull(qh, !qh_ALL);
  qh_memfreeshort(qh, &curlong, &totlong);
  fclose(errfile);
  free(msg);
  free(qh);
  free(pts);
  return st;
}

#else
/* Without Qhull, frond_mesh_delaunay answers FROND_ERR_UNSUPPORTED for it. */
typedef int frond__qhull_not_built;
#endif
