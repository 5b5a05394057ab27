/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The Poisson problem -Laplacian u = f on scattered nodes through the library API: Kansa's
 * collocation on the unit square and RBF-FD on the disk, each at three node counts, with
 * Franke's function as the manufactured solution; prints the errors and the observed orders.
 *
 *   examples/pde/poisson
 *
 * Exit status 0 when both methods converge (errors falling with the node count, and Kansa's
 * below 1e-4 at 800 nodes). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include <frond.h>

/* The largest error at points of a 60 x 60 grid that lie in the domain: never nodes. */
static double max_error(frond_pde *p, const frond_domain *d, const frond_pde_exact *e,
                        const frond_pde_frame *fr)
{
  double xy[2 * 3600], u[3600];
  int m = 0;
  for (int i = 0; i < 60; i++)
    for (int j = 0; j < 60; j++) {
      double x = (i + 0.5) / 60, y = (j + 0.5) / 60;
      if (frond_domain_contains(d, x, y)) xy[2 * m] = x, xy[2 * m + 1] = y, m++;
    }
  if (frond_pde_eval(p, m, xy, u) != FROND_OK) return NAN;
  double worst = 0;
  for (int k = 0; k < m; k++) worst = fmax(worst, fabs(u[k] - frond_pde_exact_value(e, fr, xy[2 * k], xy[2 * k + 1])));
  return worst;
}

/* Solve on about n nodes of d with the given method; the error, and the node count in *nn. */
static double run(const char *method, const frond_domain *d, frond_index n, frond_index *nn)
{
  frond_error err;
  frond_nodes nodes;
  if (frond_nodes_generate(d, n, 1, &nodes, &err) != FROND_OK) {
    fprintf(stderr, "poisson: %s\n", err.message);
    return NAN;
  }
  const frond_pde_exact *e = frond_pde_exact_by_name("franke");
  frond_pde_frame fr;
  frond_pde_frame_of(&nodes, &fr);
  /* src: the source at every node; g: the boundary values, after it */
  double *src = malloc((size_t)(nodes.n + nodes.nb) * sizeof *src), *g = src + nodes.n;
  frond_pde_manufacture(e, &fr, &nodes, NULL, src, g); /* Dirichlet everywhere */
  frond_pde *p = NULL;
  frond_pde_create(&p, &err);
  frond_pde_set_option(p, "method", method); /* the defaults: MQ with loo c, or PHS r^3, p = 4 */
  frond_status st = frond_pde_solve_poisson(p, &nodes, NULL, src, g);
  double worst = NAN;
  if (st < 0) {
    fprintf(stderr, "poisson: %s\n", frond_pde_last_message(p));
  } else {
    frond_pde_info in;
    frond_pde_get_info(p, &in);
    worst = max_error(p, d, e, &fr);
    printf("%-7s %6lld nodes  max error %.3e  c %-9.4g  %.2f s\n", method, (long long)nodes.n,
           worst, in.c, in.shape_seconds + in.assembly_seconds + in.solve_seconds);
  }
  *nn = nodes.n;
  frond_pde_destroy(&p);
  frond_nodes_free(&nodes);
  free(src);
  return worst;
}

static int study(const char *method, const frond_domain *d, const frond_index *n, double target)
{
  double e[3];
  frond_index nn[3];
  int ok = 1;
  for (int k = 0; k < 3; k++) {
    e[k] = run(method, d, n[k], &nn[k]);
    if (!(e[k] < 1)) ok = 0;
    if (k > 0 && ok) {
      double order = log(e[k - 1] / e[k]) / (0.5 * log((double)nn[k] / (double)nn[k - 1]));
      printf("        observed order %.2f in h\n", order);
      if (!(e[k] < e[k - 1])) ok = 0;
    }
  }
  if (!(e[2] < target)) ok = 0;
  return ok;
}

int main(void)
{
  frond_error err;
  frond_domain *square = NULL, *disk = NULL;
  if (frond_domain_square(&square, 0, 0, 1, &err) != FROND_OK ||
      frond_domain_disk(&disk, 0.5, 0.5, 0.5, &err) != FROND_OK) {
    fprintf(stderr, "poisson: %s\n", err.message);
    return 1;
  }
  const frond_index kansa_n[3] = {200, 400, 800}, fd_n[3] = {1000, 4000, 16000};
  int ok = study("kansa", square, kansa_n, 1e-4);
  ok &= study("rbf-fd", disk, fd_n, 1e-4);
  frond_domain_destroy(&square);
  frond_domain_destroy(&disk);
  return ok ? 0 : 1;
}
