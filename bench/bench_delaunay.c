/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* bench_delaunay: frond's incremental Delaunay triangulation against Qhull's,
 * and point location on the result.
 *
 * Standalone build, from the top of the source tree (configured in _build):
 *   gcc -std=gnu11 -O2 -fopenmp -Ilib -I_build -DHAVE_CONFIG_H bench/bench_delaunay.c lib/core/error.c lib/core/alloc.c lib/mesh/[a-z]*.c $(pkg-config --cflags --libs qhull_r) -lm -o bench_delaunay
 *
 *   bench_delaunay [-r REPEATS] [-R QHULL_REPEATS] [-m QUERIES] [N ...]
 *                                           (default N: 10000 100000 1000000)
 *
 * For each n: n pseudo-random sites, uniform in the unit square (fixed seed).
 *
 *   delaunay  frond_mesh_delaunay with FROND_DELAUNAY_INCREMENTAL against
 *             FROND_DELAUNAY_QHULL (qh_new_qhull "d Qt Qbb Qc Qz Q12" plus
 *             frond's duplicate check and neighbour search, which are a few
 *             percent of Qhull's time).  Both results are validated (exact
 *             in-circle test on every edge) outside the timing; the ratio is
 *             Qhull's time over frond's.
 *   locate    on the largest mesh: frond_locator_create, then m queries
 *             (default 1,000,000) uniform in a box 2% larger than the sites'
 *             (some fall outside), in random order, with barycentric
 *             coordinates: frond_locate_many (OpenMP threads) and a plain
 *             loop of frond_locate (one thread); then the same queries sorted
 *             along rows.  Rates are queries per second.
 *
 * Every time is wall clock (CLOCK_MONOTONIC), the minimum of the repeats
 * (default 3 for frond, 1 for Qhull, which takes seconds per million sites);
 * the first repeat also warms the allocator.  Output is Markdown tables.
 * Machines are shared and noisy: read the ratios, not the seconds; nothing
 * here is an assertion. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <frond.h>
#include <frond/mesh.h>

#ifdef _OPENMP
#include <omp.h>
#endif

static double now(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double uniform(unsigned long long *s)
{
  *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
  return (double)(*s >> 11) / 9007199254740992.0;
}

static void die(const char *what, frond_status st, const frond_error *err)
{
  fprintf(stderr, "bench_delaunay: %s: %s (%s)\n", what, frond_strerror(st),
          err ? err->message : "");
  exit(1);
}

/* Best-of-repeats time of one triangulation; the last mesh is kept in *out. */
static double time_delaunay(frond_index n, const double *xy, frond_delaunay_method method,
                            int repeats, frond_mesh **out)
{
  double best = INFINITY;
  for (int r = 0; r < repeats; r++) {
    frond_mesh *m = NULL;
    frond_error err;
    double t0 = now();
    frond_status st = frond_mesh_delaunay(&m, n, xy, method, &err);
    double t = now() - t0;
    if (st != FROND_OK) die(method == FROND_DELAUNAY_QHULL ? "qhull" : "incremental", st, &err);
    if (t < best) best = t;
    frond_mesh_destroy(out);
    *out = m;
  }
  return best;
}

static int cmp_row(const void *pa, const void *pb)
{
  const double *a = pa, *b = pb;
  /* rows of height 1/1000, x within a row */
  double ra = floor(a[1] * 1000), rb = floor(b[1] * 1000);
  if (ra != rb) return ra < rb ? -1 : 1;
  return (a[0] > b[0]) - (a[0] < b[0]);
}

int main(int argc, char **argv)
{
  int repeats = 3, qrepeats = 1;
  frond_index nq = 1000000, sizes[32], nsizes = 0;
  for (int i = 1; i < argc; i++) {
    if (!strcmp(argv[i], "-r") && i + 1 < argc) repeats = atoi(argv[++i]);
    else if (!strcmp(argv[i], "-R") && i + 1 < argc) qrepeats = atoi(argv[++i]);
    else if (!strcmp(argv[i], "-m") && i + 1 < argc) nq = atoll(argv[++i]);
    else if (argv[i][0] != '-' && nsizes < 32) sizes[nsizes++] = (frond_index)atof(argv[i]);
    else {
      fprintf(stderr,
              "usage: bench_delaunay [-r REPEATS] [-R QHULL_REPEATS] [-m QUERIES] [N ...]\n");
      return 2;
    }
  }
  if (nsizes == 0) {
    sizes[0] = 10000;
    sizes[1] = 100000;
    sizes[2] = 1000000;
    nsizes = 3;
  }
  if (repeats < 1) repeats = 1;
  if (qrepeats < 0) qrepeats = 0;
  int threads = 1;
#ifdef _OPENMP
  threads = omp_get_max_threads();
#endif
  printf("# frond %s: incremental Delaunay vs Qhull, point location (%d OpenMP threads)\n\n",
         frond_version(), threads);
  printf("| n | triangles | frond (s) | Qhull (s) | Qhull / frond | Msites/s (frond) |\n");
  printf("|---:|---:|---:|---:|---:|---:|\n");

  frond_mesh *big = NULL;
  frond_index nbig = 0;
  double *xybig = NULL;
  for (frond_index s = 0; s < nsizes; s++) {
    frond_index n = sizes[s];
    double *xy = malloc(sizeof *xy * 2 * (size_t)n);
    unsigned long long seed = 12345 + (unsigned long long)n;
    for (frond_index i = 0; i < 2 * n; i++) xy[i] = uniform(&seed);
    frond_mesh *mf = NULL, *mq = NULL;
    frond_error err;
    double tf = time_delaunay(n, xy, FROND_DELAUNAY_INCREMENTAL, repeats, &mf);
    frond_status st = frond_mesh_validate(mf, 1, &err);
    if (st != FROND_OK) die("validate incremental", st, &err);
    double tq = NAN;
    if (qrepeats > 0) {
      frond_mesh *probe = NULL;
      st = frond_mesh_delaunay(&probe, 3, (const double[]){0, 0, 1, 0, 0, 1},
                               FROND_DELAUNAY_QHULL, &err);
      frond_mesh_destroy(&probe);
      if (st == FROND_OK) {
        tq = time_delaunay(n, xy, FROND_DELAUNAY_QHULL, qrepeats, &mq);
        st = frond_mesh_validate(mq, 1, &err);
        if (st != FROND_OK) die("validate qhull", st, &err);
        if (frond_mesh_ntriangles(mq) != frond_mesh_ntriangles(mf))
          fprintf(stderr, "bench_delaunay: n=%lld: %lld triangles from frond, %lld from Qhull\n",
                  (long long)n, (long long)frond_mesh_ntriangles(mf),
                  (long long)frond_mesh_ntriangles(mq));
      }
    }
    printf("| %lld | %lld | %.3f | %.3f | %.1f | %.2f |\n", (long long)n,
           (long long)frond_mesh_ntriangles(mf), tf, tq, tq / tf, (double)n / tf / 1e6);
    fflush(stdout);
    frond_mesh_destroy(&mq);
    if (n >= nbig) {
      frond_mesh_destroy(&big);
      free(xybig);
      big = mf;
      xybig = xy;
      nbig = n;
    } else {
      frond_mesh_destroy(&mf);
      free(xy);
    }
  }

  /* point location on the largest mesh */
  double *q = malloc(sizeof *q * 2 * (size_t)nq);
  double *bary = malloc(sizeof *bary * 3 * (size_t)nq);
  frond_index *tri = malloc(sizeof *tri * (size_t)nq);
  unsigned long long seed = 777;
  for (frond_index i = 0; i < 2 * nq; i++) q[i] = -0.01 + 1.02 * uniform(&seed);
  frond_locator *L = NULL;
  frond_error err;
  double tc = INFINITY;
  for (int r = 0; r < repeats; r++) {
    frond_locator_destroy(&L);
    double t0 = now();
    frond_status st = frond_locator_create(&L, big, &err);
    double t = now() - t0;
    if (st != FROND_OK) die("locator", st, &err);
    if (t < tc) tc = t;
  }
  double tmany = INFINITY, tloop = INFINITY, tsorted = INFINITY;
  for (int r = 0; r < repeats; r++) {
    double t0 = now();
    frond_locate_many(L, nq, q, tri, bary);
    double t1 = now();
    for (frond_index i = 0; i < nq; i++)
      tri[i] = frond_locate(L, q[2 * i], q[2 * i + 1], bary + 3 * i);
    double t2 = now();
    tmany = fmin(tmany, t1 - t0);
    tloop = fmin(tloop, t2 - t1);
  }
  frond_index outside = 0;
  for (frond_index i = 0; i < nq; i++) outside += tri[i] < 0;
  qsort(q, (size_t)nq, 2 * sizeof *q, cmp_row);
  for (int r = 0; r < repeats; r++) {
    double t0 = now();
    for (frond_index i = 0; i < nq; i++)
      tri[i] = frond_locate(L, q[2 * i], q[2 * i + 1], bary + 3 * i);
    tsorted = fmin(tsorted, now() - t0);
  }
  printf("\n| point location on n = %lld (%lld triangles) | time (s) | Mqueries/s |\n",
         (long long)nbig, (long long)frond_mesh_ntriangles(big));
  printf("|---|---:|---:|\n");
  printf("| frond_locator_create | %.3f | |\n", tc);
  printf("| %lld random-order queries, frond_locate_many (%d threads) | %.3f | %.2f |\n",
         (long long)nq, threads, tmany, (double)nq / tmany / 1e6);
  printf("| %lld random-order queries, frond_locate loop (1 thread) | %.3f | %.2f |\n",
         (long long)nq, tloop, (double)nq / tloop / 1e6);
  printf("| %lld row-sorted queries, frond_locate loop (1 thread) | %.3f | %.2f |\n",
         (long long)nq, tsorted, (double)nq / tsorted / 1e6);
  printf("\n%lld of %lld queries fell outside the hull.\n", (long long)outside, (long long)nq);
  frond_locator_destroy(&L);
  frond_mesh_destroy(&big);
  free(xybig);
  free(q);
  free(bary);
  free(tri);
  return 0;
}
