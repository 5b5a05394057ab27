/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* bench_nodes: node generation (frond_nodes_generate) and the mesh ratio, time per node.
 *
 *   make bench/bench_nodes && bench/bench_nodes [-r REPEATS] [-s SWEEPS] [-S SEED] [-q] [N ...]
 *                                           (default N: 10000 100000 1000000, SEED 1)
 *
 * For each domain (the unit square, the unit disk, an L-shape, a leaf-like outline of 4000
 * vertices) and target N: the relaxation sweeps (-s, default FROND_NODES_RELAX_SWEEPS; 0 for
 * the front alone), the node count, boundary count, spacing h, generation time (wall clock,
 * CLOCK_MONOTONIC, the minimum of the repeats, default 3) in seconds and nanoseconds per node,
 * and (unless -q) the mesh ratio and its time, and the smallest spacings over h between
 * interior nodes and between an interior and a boundary node (the nearest neighbour of a node
 * is one of its Delaunay neighbours, so the triangulation's edges give them exactly), and the
 * fill distance over h (the mesh ratio times the smallest spacing).  One line of key=value
 * pairs per run.  Machines are shared and noisy; nothing here is an assertion. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <frond.h>

#define PI 3.14159265358979323846

static double now(void)
{
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void die(const char *what, const frond_error *err)
{
  fprintf(stderr, "bench_nodes: %s: %s\n", what, err->message);
  exit(1);
}

/* Two serrated arcs from (0, 0) to (1, 0): nv vertices each. */
static frond_domain *leaf(int nv)
{
  double *v = malloc(sizeof *v * 4 * (size_t)nv);
  if (!v) exit(1);
  for (int k = 0; k < nv; k++) {
    double s = (double)k / nv, s2 = 1 - s;
    v[2 * k] = s;
    v[2 * k + 1] = 0.35 * sin(PI * s) * (1 - 0.3 * s) + 0.008 * sin(40 * PI * s) * sin(PI * s);
    v[2 * (nv + k)] = s2;
    v[2 * (nv + k) + 1] = -0.3 * sin(PI * s2) * (1 - 0.2 * s2);
  }
  frond_domain *d = NULL;
  frond_error err;
  if (frond_domain_polygon(&d, 2 * nv, v, &err) != FROND_OK) die("leaf", &err);
  free(v);
  return d;
}

/* The smallest spacings over the Delaunay edges of s: interior-interior and
 * interior-boundary, and between any two nodes. */
static void spacings(const frond_nodes *s, double *ii, double *ib, double *all)
{
  frond_mesh *m = NULL;
  frond_error err;
  if (frond_mesh_delaunay(&m, s->n, s->xy, FROND_DELAUNAY_INCREMENTAL, &err) != FROND_OK)
    die("delaunay", &err);
  const frond_index *tri = frond_mesh_triangles(m);
  double d2[3] = {INFINITY, INFINITY, INFINITY};
  for (frond_index t = 0; t < frond_mesh_ntriangles(m); t++)
    for (int e = 0; e < 3; e++) {
      frond_index a = tri[3 * t + e], b = tri[3 * t + (e + 1) % 3];
      double dx = s->xy[2 * a] - s->xy[2 * b], dy = s->xy[2 * a + 1] - s->xy[2 * b + 1];
      double q = dx * dx + dy * dy;
      int kind = (a < s->nb) + (b < s->nb); /* 0 interior pair, 1 mixed, 2 boundary pair */
      if (kind < 2 && q < d2[kind]) d2[kind] = q;
      if (q < d2[2]) d2[2] = q;
    }
  frond_mesh_destroy(&m);
  *ii = sqrt(d2[0]) / s->h;
  *ib = sqrt(d2[1]) / s->h;
  *all = sqrt(d2[2]) / s->h;
}

int main(int argc, char **argv)
{
  int repeats = 3, ratio = 1;
  uint64_t seed = 1;
  frond_nodes_options opts = {FROND_NODES_RELAX_SWEEPS};
  long targets[16];
  int nt = 0;
  for (int a = 1; a < argc; a++) {
    if (!strcmp(argv[a], "-r") && a + 1 < argc) repeats = atoi(argv[++a]);
    else if (!strcmp(argv[a], "-s") && a + 1 < argc) opts.relax_sweeps = atoi(argv[++a]);
    else if (!strcmp(argv[a], "-S") && a + 1 < argc) seed = strtoull(argv[++a], NULL, 10);
    else if (!strcmp(argv[a], "-q")) ratio = 0;
    else if (nt < 16) targets[nt++] = atol(argv[a]);
  }
  if (nt == 0) {
    targets[nt++] = 10000;
    targets[nt++] = 100000;
    targets[nt++] = 1000000;
  }
  if (repeats < 1) repeats = 1;
  frond_error err;
  frond_domain *dom[4] = {NULL, NULL, NULL, NULL};
  const char *name[4] = {"square", "disk", "L-shape", "leaf"};
  const double L_shape[12] = {0, 0, 2, 0, 2, 1, 1, 1, 1, 2, 0, 2};
  if (frond_domain_square(&dom[0], 0, 0, 1, &err) != FROND_OK) die("square", &err);
  if (frond_domain_disk(&dom[1], 0, 0, 1, &err) != FROND_OK) die("disk", &err);
  if (frond_domain_polygon(&dom[2], 6, L_shape, &err) != FROND_OK) die("L-shape", &err);
  dom[3] = leaf(2000);
  for (int t = 0; t < nt; t++)
    for (int k = 0; k < 4; k++) {
      frond_nodes s = {0};
      double best = INFINITY;
      for (int r = 0; r < repeats; r++) {
        frond_nodes_free(&s);
        double t0 = now();
        if (frond_nodes_generate_opts(dom[k], targets[t], seed, &opts, &s, &err) != FROND_OK)
          die("generate", &err);
        best = fmin(best, now() - t0);
      }
      printf("domain=%s sweeps=%d target=%ld nodes=%lld boundary=%lld miss_percent=%.2f h=%.6g "
             "seconds=%.4f ns_per_node=%.1f",
             name[k], opts.relax_sweeps, targets[t], (long long)s.n, (long long)s.nb,
             100.0 * (double)(s.n - targets[t]) / (double)targets[t], s.h, best,
             1e9 * best / (double)s.n);
      if (ratio) {
        double rho, t0 = now();
        if (frond_nodes_mesh_ratio(&s, dom[k], &rho, &err) != FROND_OK) die("mesh ratio", &err);
        double tr = now() - t0;
        double ii, ib, all;
        spacings(&s, &ii, &ib, &all);
        printf(" mesh_ratio=%.4f ratio_seconds=%.4f ratio_ns_per_node=%.1f spacing_ii=%.4f "
               "spacing_ib=%.4f fill=%.4f",
               rho, tr, 1e9 * tr / (double)s.n, ii, ib, rho * all);
      }
      printf("\n");
      fflush(stdout);
      frond_nodes_free(&s);
    }
  for (int k = 0; k < 4; k++) frond_domain_destroy(&dom[k]);
  return 0;
}
