/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Droplet paths on a fitted leaf, through the library API: the seed's
 * motivating application.  A synthetic scan (known surface) goes through the
 * leaf pipeline; droplets start at a few points across the blade and run
 * down the C1 surface under gravity (the scanner's -z) until they leave the
 * leaf or settle in a hollow.
 *
 *   examples/droplet [OUTDIR]     writes OUTDIR/droplets.txt (default: none) */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include <frond.h>

int main(int argc, char **argv)
{
  frond_error err;
  frond_error_clear(&err);
  frond_synth_leaf_options so;
  frond_synth_leaf_defaults(&so);
  so.seed = 7;
  frond_index n = 0;
  double *xyz = NULL, *truth = NULL, sigma = 0;
  if (frond_synth_leaf(&so, &n, &xyz, &truth, &sigma, &err) != FROND_OK) {
    fprintf(stderr, "droplet: %s\n", err.message);
    return 1;
  }
  frond_leaf *L = NULL;
  frond_leaf_create(&L, &err);
  if (frond_leaf_run(L, n, xyz) < 0) {
    fprintf(stderr, "droplet: %s\n", frond_leaf_last_message(L));
    return 1;
  }
  const frond_leaf_report *r = frond_leaf_report_of(L);
  /* gravity is the scanner's -z; in the plane frame it is R (0, 0, -1) */
  frond_droplet_options o;
  frond_droplet_defaults(&o);
  for (int k = 0; k < 3; k++) o.gravity[k] = -r->rotation[3 * k + 2];
  /* start at a few points across the blade: nodes spread through the mesh */
  const frond_mesh *mesh = frond_leaf_mesh(L);
  const double *xy = frond_mesh_xy(mesh);
  frond_index nn = frond_mesh_npoints(mesh);
  FILE *out = argc > 1 ? fopen(argv[1], "w") : NULL;
  int rc = 0, left = 0;
  for (int k = 0; k < 6; k++) {
    /* a point a little inside the triangle fan of an interior node */
    frond_index v = (frond_index)((k + 0.5) * (double)nn / 6.0);
    double start[2] = {xy[2 * v], xy[2 * v + 1]};
    frond_index np = 0;
    double *uvw = NULL;
    frond_droplet_stop stop;
    if (frond_droplet_path(frond_leaf_surface(L), start, &o, &np, &uvw, &stop, &err) < 0) {
      fprintf(stderr, "droplet: start %d: %s\n", k, err.message);
      continue;
    }
    /* gravity's potential must fall along the path */
    double g0 = 0, g1 = 0;
    for (int d = 0; d < 3; d++) g0 += o.gravity[d] * uvw[d], g1 += o.gravity[d] * uvw[3 * (np - 1) + d];
    if (np > 1 && !(g1 >= g0)) rc = 1;
    left += stop == FROND_DROPLET_LEFT_LEAF;
    printf("droplet %d: %lld points, from (%.2f, %.2f, %.2f) to (%.2f, %.2f, %.2f), %s\n", k,
           (long long)np, uvw[0], uvw[1], uvw[2], uvw[3 * np - 3], uvw[3 * np - 2], uvw[3 * np - 1],
           stop == FROND_DROPLET_LEFT_LEAF ? "left the leaf" : stop == FROND_DROPLET_HOLLOW ? "in a hollow" : "step limit");
    if (out)
      for (frond_index j = 0; j < np; j++)
        fprintf(out, "%d %.9g %.9g %.9g\n", k, uvw[3 * j], uvw[3 * j + 1], uvw[3 * j + 2]);
    free(uvw);
  }
  if (out) fclose(out);
  printf("%d of 6 droplets ran off the leaf\n", left);
  frond_leaf_destroy(&L);
  free(xyz), free(truth);
  return rc;
}
