/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The seed's leaf reconstruction through the library API.
 *
 *   examples/leaf [SCAN [OUTDIR]]
 *
 * Without SCAN it makes a synthetic scan (frond_synth_leaf), so that the
 * example runs anywhere and can be checked against the true surface.  The
 * steps follow the seed paper's: choose triangulation points, find c by
 * Rippa's method, estimate gradients with local multiquadric RBFs, solve by
 * truncated SVD, build the Clough-Tocher surface; frond_leaf_run adds the
 * cleaning, the plane frame and the scoring around them. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <frond.h>

static void progress(void *ctx, const char *step, int done, double seconds)
{
  (void)ctx;
  if (done) fprintf(stderr, "leaf: %-8s %.3f s\n", step, seconds);
}

int main(int argc, char **argv)
{
  frond_error err;
  frond_error_clear(&err);
  frond_index n = 0;
  double *xyz = NULL, *truth = NULL, sigma = 0;

  /* The scan: a file, or a synthetic leaf with its truth. */
  if (argc > 1) {
    if (frond_scan_read(argv[1], &n, &xyz, &err) != FROND_OK) {
      fprintf(stderr, "leaf: %s\n", err.message);
      return 1;
    }
  } else {
    frond_synth_leaf_options so;
    frond_synth_leaf_defaults(&so);
    so.seed = 42;
    if (frond_synth_leaf(&so, &n, &xyz, &truth, &sigma, &err) != FROND_OK) {
      fprintf(stderr, "leaf: %s\n", err.message);
      return 1;
    }
  }
  const char *dir = argc > 2 ? argv[2] : "examples/leaf-output";
  mkdir(dir, 0777);

  frond_leaf *L = NULL;
  if (frond_leaf_create(&L, &err) != FROND_OK) return 1;
  /* Step 1: the triangulation points, a Gmsh quality mesh of the outline
   * snapped to scan points (the seed used EasyMesh), 9% of the points. */
  frond_leaf_set_option(L, "nodes", "auto");
  frond_leaf_set_option(L, "node_fraction", "0.09");
  /* Steps 2-4: c by Rippa's method, local MQ RBF gradients, TSVD: the
   * defaults of the ct-rbf-local scheme. */
  frond_leaf_set_option(L, "scheme", "ct-rbf-local");
  frond_leaf_set_option(L, "fit.shape", "rippa");
  frond_leaf_set_option(L, "fit.solver", "tsvd");
  frond_leaf_set_progress(L, progress, NULL);
  /* Step 5: the Clough-Tocher surface, scored on the points left out. */
  frond_status st = frond_leaf_run(L, n, xyz);
  if (st < 0) {
    fprintf(stderr, "leaf: %s\n", frond_leaf_last_message(L));
    frond_leaf_destroy(&L);
    free(xyz), free(truth);
    return 1;
  }
  const frond_leaf_report *r = frond_leaf_report_of(L);
  printf("scaled RMS %.5f, scaled max %.5f, noise floor %.5f\n", r->scaled_rms, r->scaled_max,
         r->noise_floor);
  printf("%lld nodes (%lld on the boundary), %lld triangles, %lld points tested, %lld outside\n",
         (long long)r->triangulation_points, (long long)r->boundary_points, (long long)r->triangles,
         (long long)r->points_tested, (long long)r->outside_points);
  printf("surface area %.2f, projected area %.2f\n", r->surface_area, r->projected_area);
  int rc = 0;
  if (truth) {
    double rms;
    frond_leaf_truth_rms(L, n, truth, sigma, &rms, NULL);
    printf("RMS against the true surface %.4g = %.3f sigma (the scan itself: 1 sigma)\n", rms,
           rms / sigma);
    rc = rms < sigma ? 0 : 1; /* the fit must be closer to the truth than the scan */
  }
  if (frond_leaf_write(L, dir, 0) != FROND_OK) {
    fprintf(stderr, "leaf: %s\n", frond_leaf_last_message(L));
    rc = 1;
  } else {
    printf("outputs in %s/\n", dir);
  }
  frond_leaf_destroy(&L);
  free(xyz), free(truth);
  return rc;
}
