/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Sparse and generated forms of the RBF system for compactly supported
 * kernels: compressed columns straight from a radius search, and rows on
 * demand for back ends that assemble their own storage. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/internal.h"
#include "basis.h"
#include "frond/rbf.h"

/* Kernel entries of column j: rows i of the support of site j, kept by the
 * triangle rule (keep(i, j)), into rows/vals; returns how many. */
static frond_index support_column(const frond__system *s, frond_index j, frond_triangle tri,
                                  frond_index cap, frond_index *rows, double *vals, double *d2)
{
  frond_index got = frond__grid_radius(s->grid, s->xy[2 * j], s->xy[2 * j + 1], s->c, cap, rows,
                                       d2);
  if (got > cap) return got; /* caller sized wrong: it checks */
  frond_index k = 0;
  for (frond_index t = 0; t < got; t++) {
    frond_index i = rows[t];
    if ((tri == FROND_TRIANGLE_LOWER && i < j) || (tri == FROND_TRIANGLE_UPPER && i > j)) continue;
    rows[k] = i;
    if (vals) vals[k] = d2[t];
    k++;
  }
  if (vals) s->kernel->phi_block(k, vals, s->c, vals); /* in place: r^2 to phi */
  return k;
}

/* The lower (or upper) entries are gathered "transposed": column j of the
 * opposite triangle is row j of the wanted one, and one transposition then
 * yields every column with its rows ascending. */
frond_status frond__assemble_csc(const frond__system *s, frond_triangle tri, frond_index **colptr,
                                 frond_index **rowind, double **values, frond_error *err)
{
  *colptr = NULL;
  *rowind = NULL;
  *values = NULL;
  if (!s->kernel->compact || !s->grid)
    return frond__fail(err, FROND_ERR_UNSUPPORTED,
                       "kernel %s has no compact support: its matrix is dense", s->kernel->name);
  const frond_index n = s->n, np = s->npoly, N = n + np;
  /* gathering triangle: the opposite of the wanted one */
  frond_triangle gather = tri == FROND_TRIANGLE_LOWER   ? FROND_TRIANGLE_UPPER
                          : tri == FROND_TRIANGLE_UPPER ? FROND_TRIANGLE_LOWER
                                                        : FROND_TRIANGLE_BOTH;
  frond_index *tp = frond__calloc_array(n + 1, sizeof(frond_index));
  frond_status st = FROND_OK;
  if (!tp) return frond__fail(err, FROND_ERR_NOMEM, "sparse assembly: out of memory");
  frond_index maxcol = 0;
  /* pass 1: support sizes */
#pragma omp parallel for schedule(dynamic, 1024) reduction(max : maxcol) if (n > 4096)
  for (frond_index j = 0; j < n; j++) {
    frond_index c = frond__grid_radius(s->grid, s->xy[2 * j], s->xy[2 * j + 1], s->c, 0, NULL, NULL);
    tp[j + 1] = c;
    if (c > maxcol) maxcol = c;
  }
  for (frond_index j = 0; j < n; j++) tp[j + 1] += tp[j];
  frond_index total = tp[n]; /* both triangles: an upper bound for one */
  frond_index *ti = frond__malloc_array(total, sizeof(frond_index));
  double *tv = frond__malloc_array(total, sizeof(double));
  frond_index *tcount = frond__calloc_array(n + 1, sizeof(frond_index));
  if (!ti || !tv || !tcount) {
    st = frond__fail(err, FROND_ERR_NOMEM,
                     "sparse assembly: out of memory for %lld kernel entries", (long long)total);
    goto done;
  }
  /* pass 2: entries of the gathering triangle, unsorted within a column */
  int nomem = 0;
#pragma omp parallel reduction(| : nomem) if (n > 4096)
  {
    double *d2 = frond__malloc_array(maxcol, sizeof(double));
    if (!d2) nomem = 1;
#pragma omp for schedule(dynamic, 1024)
    for (frond_index j = 0; j < n; j++) {
      if (!d2) continue;
      frond_index k = support_column(s, j, gather, tp[j + 1] - tp[j], ti + tp[j], tv + tp[j], d2);
      tcount[j] = k;
    }
    free(d2);
  }
  if (nomem) {
    st = frond__fail(err, FROND_ERR_NOMEM, "sparse assembly: out of memory");
    goto done;
  }
  /* the transposition: counts of the wanted columns, then a stable scatter
   * over gathering columns in order, which leaves rows ascending */
  frond_index *cp = frond__calloc_array(N + 1, sizeof(frond_index));
  if (!cp) {
    st = frond__fail(err, FROND_ERR_NOMEM, "sparse assembly: out of memory");
    goto done;
  }
  for (frond_index j = 0; j < n; j++)
    for (frond_index t = tp[j]; t < tp[j] + tcount[j]; t++) cp[ti[t] + 1]++;
  /* polynomial rows in every kernel column (below the kernel rows; upper
   * triangle: none), polynomial columns: their kernel rows (both, upper)
   * and the zero diagonal */
  for (frond_index j = 0; j < n; j++) cp[j + 1] += tri == FROND_TRIANGLE_UPPER ? 0 : np;
  for (frond_index a = 0; a < np; a++) cp[n + a + 1] = (tri == FROND_TRIANGLE_LOWER ? 0 : n) + 1;
  for (frond_index j = 0; j < N; j++) cp[j + 1] += cp[j];
  frond_index nnz = cp[N];
  frond_index *ri = frond__malloc_array(nnz, sizeof(frond_index));
  double *rv = frond__malloc_array(nnz, sizeof(double));
  frond_index *next = frond__malloc_array(N, sizeof(frond_index));
  if (!ri || !rv || !next) {
    free(ri);
    free(rv);
    free(next);
    free(cp);
    st = frond__fail(err, FROND_ERR_NOMEM,
                     "sparse assembly: out of memory for %lld entries", (long long)nnz);
    goto done;
  }
  for (frond_index j = 0; j < N; j++) next[j] = cp[j];
  for (frond_index j = 0; j < n; j++)
    for (frond_index t = tp[j]; t < tp[j] + tcount[j]; t++) {
      frond_index i = ti[t], q = next[i]++;
      ri[q] = j; /* entry (j, i) of the wanted triangle */
      rv[q] = tv[t];
    }
  if (np > 0) {
    double p[FROND__POLY_MAX];
    for (frond_index j = 0; j < n; j++) {
      frond__poly_eval(s->degree, (s->xy[2 * j] - s->frame.cx) / s->frame.scale,
                       (s->xy[2 * j + 1] - s->frame.cy) / s->frame.scale, p, NULL, NULL, NULL);
      for (frond_index a = 0; a < np; a++) {
        if (tri != FROND_TRIANGLE_UPPER) { /* row n + a of column j */
          frond_index q = next[j]++;
          ri[q] = n + a;
          rv[q] = p[a];
        }
        if (tri != FROND_TRIANGLE_LOWER) { /* row j of column n + a: j ascends */
          frond_index q = next[n + a]++;
          ri[q] = j;
          rv[q] = p[a];
        }
      }
    }
    for (frond_index a = 0; a < np; a++) {
      frond_index q = next[n + a]++;
      ri[q] = n + a;
      rv[q] = 0.0;
    }
  }
  free(next);
  *colptr = cp;
  *rowind = ri;
  *values = rv;
done:
  free(tp);
  free(ti);
  free(tv);
  free(tcount);
  return st;
}

/* ---- rows on demand ------------------------------------------------------------------ */

static void poly_at(const frond__system *s, frond_index i, double *p)
{
  frond__poly_eval(s->degree, (s->xy[2 * i] - s->frame.cx) / s->frame.scale,
                   (s->xy[2 * i + 1] - s->frame.cy) / s->frame.scale, p, NULL, NULL, NULL);
}

static frond_status rows_dense(void *ctx, frond_index nrows, const frond_index *rows, double *out,
                               frond_index ld)
{
  const frond__system *s = ctx;
  const frond_index n = s->n, np = s->npoly;
  int nomem = 0;
#pragma omp parallel reduction(| : nomem) if (nrows * n > (1 << 20))
  {
    double *r2 = frond__malloc_array(n, sizeof(double));
    if (!r2) nomem = 1;
#pragma omp for schedule(static)
    for (frond_index k = 0; k < nrows; k++) {
      if (!r2) continue;
      frond_index i = rows[k];
      double p[FROND__POLY_MAX];
      if (i < n) {
        double xi = s->xy[2 * i], yi = s->xy[2 * i + 1];
        for (frond_index j = 0; j < n; j++) {
          double dx = s->xy[2 * j] - xi, dy = s->xy[2 * j + 1] - yi;
          r2[j] = dx * dx + dy * dy;
        }
        s->kernel->phi_block(n, r2, s->c, r2);
        for (frond_index j = 0; j < n; j++) out[k + j * ld] = r2[j];
        if (np > 0) poly_at(s, i, p);
        for (frond_index a = 0; a < np; a++) out[k + (n + a) * ld] = p[a];
      } else {
        frond_index a = i - n;
        for (frond_index j = 0; j < n; j++) {
          poly_at(s, j, p);
          out[k + j * ld] = p[a];
        }
        for (frond_index b = 0; b < np; b++) out[k + (n + b) * ld] = 0.0;
      }
    }
    free(r2);
  }
  return nomem ? FROND_ERR_NOMEM : FROND_OK;
}

static frond_status rows_count(void *ctx, frond_index nrows, const frond_index *rows,
                               frond_index *count)
{
  const frond__system *s = ctx;
#pragma omp parallel for schedule(dynamic, 1024) if (nrows > 4096)
  for (frond_index k = 0; k < nrows; k++) {
    frond_index i = rows[k];
    count[k] = i < s->n ? frond__grid_radius(s->grid, s->xy[2 * i], s->xy[2 * i + 1], s->c, 0,
                                             NULL, NULL) + s->npoly
                        : s->n + 1;
  }
  return FROND_OK;
}

/* Sort a row's (column, value) pairs by column: supports hold about a
 * hundred entries, where a shell sort beats qsort's indirect compares. */
static void sort_pairs(frond_index *c, double *v, frond_index m)
{
  static const frond_index gaps[] = {701, 301, 132, 57, 23, 10, 4, 1};
  for (size_t g = 0; g < sizeof gaps / sizeof gaps[0]; g++) {
    frond_index h = gaps[g];
    for (frond_index i = h; i < m; i++) {
      frond_index ci = c[i];
      double vi = v[i];
      frond_index j = i;
      while (j >= h && c[j - h] > ci) {
        c[j] = c[j - h];
        v[j] = v[j - h];
        j -= h;
      }
      c[j] = ci;
      v[j] = vi;
    }
  }
}

static frond_status rows_fill(void *ctx, frond_index nrows, const frond_index *rows,
                              const frond_index *ptr, frond_index *cols, double *vals)
{
  const frond__system *s = ctx;
  const frond_index n = s->n, np = s->npoly;
  int bad = 0;
#pragma omp parallel for schedule(dynamic, 1024) reduction(| : bad) if (nrows > 4096)
  for (frond_index k = 0; k < nrows; k++) {
    frond_index i = rows[k], *c = cols + ptr[k];
    double *v = vals + ptr[k], p[FROND__POLY_MAX];
    frond_index room = ptr[k + 1] - ptr[k];
    if (i < n) {
      frond_index got = frond__grid_radius(s->grid, s->xy[2 * i], s->xy[2 * i + 1], s->c,
                                           room - np, c, v);
      if (got != room - np) {
        bad = 1;
        continue;
      }
      s->kernel->phi_block(got, v, s->c, v);
      sort_pairs(c, v, got);
      if (np > 0) poly_at(s, i, p);
      for (frond_index a = 0; a < np; a++) {
        c[got + a] = n + a;
        v[got + a] = p[a];
      }
    } else {
      frond_index a = i - n;
      for (frond_index j = 0; j < n; j++) {
        poly_at(s, j, p);
        c[j] = j;
        v[j] = p[a];
      }
      c[n] = i; /* the zero diagonal */
      v[n] = 0.0;
    }
  }
  return bad ? FROND_ERR_INVALID : FROND_OK;
}

void frond__system_rows(const frond__system *s, frond_matrix_rows *rows)
{
  memset(rows, 0, sizeof *rows);
  rows->ctx = (void *)s;
  if (s->kernel->compact && s->grid) {
    rows->sparse_count = rows_count;
    rows->sparse_fill = rows_fill;
  } else {
    rows->dense = rows_dense;
  }
  rows->npositioned = s->n;
  rows->xy = s->xy;
}
