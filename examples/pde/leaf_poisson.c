/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* A Poisson problem on a leaf: the outline frond leaf writes (outline.txt) is the domain,
 * filled with quasi-uniform nodes and solved by RBF-FD, with Franke's function put on the
 * outline's bounding box as the manufactured solution.
 *
 *   examples/pde/leaf_poisson [OUTLINE [OUTDIR]]
 *
 * Without OUTLINE it runs the leaf pipeline on a synthetic scan first and takes the outline
 * from it, so that the example runs anywhere.  Writes nodes.txt, check.txt and pde.png into
 * OUTDIR (default examples/pde-leaf-output).  Exit status 0 when the error is below 1e-3. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/stat.h>

#include <frond.h>

/* The outline of a synthetic leaf, through the leaf pipeline. */
static int synthetic_outline(frond_domain **d)
{
  frond_error err;
  frond_synth_leaf_options so;
  frond_synth_leaf_defaults(&so);
  so.seed = 42;
  frond_index n = 0;
  double *xyz = NULL, *truth = NULL, sigma = 0;
  if (frond_synth_leaf(&so, &n, &xyz, &truth, &sigma, &err) != FROND_OK) {
    fprintf(stderr, "leaf_poisson: %s\n", err.message);
    return 1;
  }
  frond_leaf *L = NULL;
  int rc = 1;
  if (frond_leaf_create(&L, &err) != FROND_OK) goto done;
  frond_leaf_set_option(L, "nodes", "greedy"); /* no Gmsh needed for an outline */
  if (frond_leaf_run(L, n, xyz) < 0) {
    fprintf(stderr, "leaf_poisson: %s\n", frond_leaf_last_message(L));
    goto done;
  }
  const double *uv = NULL;
  frond_index nv = frond_leaf_outline(L, &uv);
  if (frond_domain_polygon(d, nv, uv, &err) != FROND_OK) {
    fprintf(stderr, "leaf_poisson: the outline: %s\n", err.message);
    goto done;
  }
  printf("outline of a synthetic leaf: %lld vertices\n", (long long)nv);
  rc = 0;
done:
  frond_leaf_destroy(&L);
  free(xyz);
  free(truth);
  return rc;
}

int main(int argc, char **argv)
{
  frond_error err;
  frond_domain *d = NULL;
  if (argc > 1) {
    if (frond_domain_read_polygon(&d, argv[1], &err) != FROND_OK) {
      fprintf(stderr, "leaf_poisson: %s\n", err.message);
      return 1;
    }
  } else if (synthetic_outline(&d) != 0) {
    return 1;
  }
  const char *dir = argc > 2 ? argv[2] : "examples/pde-leaf-output";
  mkdir(dir, 0777);

  /* About 3000 quasi-uniform nodes in the leaf, the boundary ones with outward normals. */
  frond_nodes nodes;
  if (frond_nodes_generate(d, 3000, 1, &nodes, &err) != FROND_OK) {
    fprintf(stderr, "leaf_poisson: %s\n", err.message);
    frond_domain_destroy(&d);
    return 1;
  }
  double ratio = NAN;
  frond_nodes_mesh_ratio(&nodes, d, &ratio, &err);
  printf("%lld nodes, %lld on the boundary, spacing %.4g, mesh ratio %.3f\n", (long long)nodes.n,
         (long long)nodes.nb, nodes.h, ratio);

  /* Franke's function on the outline's bounding box; Dirichlet data on the margin. */
  const frond_pde_exact *e = frond_pde_exact_by_name("franke");
  frond_pde_frame fr;
  frond_pde_frame_of(&nodes, &fr);
  /* src: the source at every node; g: the boundary values, after it */
  double *src = malloc((size_t)(nodes.n + nodes.nb) * sizeof *src), *g = src + nodes.n;
  frond_pde_manufacture(e, &fr, &nodes, NULL, src, g);

  frond_pde *p = NULL;
  frond_pde_create(&p, &err);
  frond_pde_set_option(p, "method", "rbf-fd"); /* PHS r^3, degree 4, 30-node stencils */
  int rc = 1;
  frond_status st = frond_pde_solve_poisson(p, &nodes, NULL, src, g);
  if (st < 0) {
    fprintf(stderr, "leaf_poisson: %s\n", frond_pde_last_message(p));
    goto done;
  }
  /* The error at the centroids of a grid over the box that fall inside the leaf. */
  double xy[2 * 2500], u[2500], worst = 0;
  int m = 0;
  for (int i = 0; i < 50; i++)
    for (int j = 0; j < 50; j++) {
      double x = fr.x0 + (i + 0.5) / 50 * fr.L, y = fr.y0 + (j + 0.5) / 50 * fr.L;
      if (frond_domain_contains(d, x, y)) xy[2 * m] = x, xy[2 * m + 1] = y, m++;
    }
  frond_pde_eval(p, m, xy, u);
  for (int k = 0; k < m; k++)
    worst = fmax(worst, fabs(u[k] - frond_pde_exact_value(e, &fr, xy[2 * k], xy[2 * k + 1])));
  frond_pde_info in;
  frond_pde_get_info(p, &in);
  printf("rbf-fd on the leaf: max error %.3e at %d check points (%.2f s)\n", worst, m,
         in.assembly_seconds + in.solve_seconds);
  if (frond_pde_write(p, dir, d, e, &fr, m, xy) != FROND_OK) {
    fprintf(stderr, "leaf_poisson: %s\n", frond_pde_last_message(p));
    goto done;
  }
  printf("outputs in %s/\n", dir);
  rc = worst < 1e-3 ? 0 : 1;
done:
  frond_pde_destroy(&p);
  frond_nodes_free(&nodes);
  frond_domain_destroy(&d);
  free(src);
  return rc;
}
