/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Fuzz the boundary file of `frond leaf --boundary FILE` through the library
 * calls the command makes (cli/cmd_leaf.c, set_boundary): a file whose first
 * row has 2 columns is read as plane coordinates by the point reader
 * (FROND_READ_XY), any other (x y z text or PLY) by the scan reader; the
 * points go to frond_leaf_set_boundary, and the pipeline runs with them on a
 * small fixed scan.  Options keep a run short: no outlier test or petiole
 * trim, greedy nodes, raw values, the piecewise linear fit.
 *
 * Every step either succeeds or refuses with a one-line message; a run
 * that succeeds gives a mesh and finite figures. */
#include "fuzz_util.h"

#include <math.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

enum { SCAN_SIDE = 12, SCAN_N = SCAN_SIDE * SCAN_SIDE };

/* cli_count_columns: the fields of the first row that has any. */
static int count_columns(const uint8_t *s, size_t n)
{
  int fields = 0, in_field = 0, in_comment = 0;
  for (size_t i = 0; i < n; i++) {
    int ch = s[i];
    if (ch == '\n') {
      if (fields > 0) return fields;
      in_field = in_comment = 0;
      continue;
    }
    if (in_comment) continue;
    if (ch == '#') {
      in_comment = 1;
      in_field = 0;
    } else if (ch == ' ' || ch == '\t' || ch == ',' || ch == '\r') {
      in_field = 0;
    } else if (!in_field) {
      in_field = 1;
      fields++;
    }
  }
  return fields;
}

/* A gently curved leaf over [0, 11]^2, tilted, on a jittered lattice. */
static const double *scan(void)
{
  static double xyz[3 * SCAN_N];
  static int made;
  if (!made) {
    for (int i = 0; i < SCAN_N; i++) {
      double u = i % SCAN_SIDE + 0.3 * sin(7.1 * i), v = i / SCAN_SIDE + 0.3 * cos(3.7 * i);
      xyz[3 * i] = u;
      xyz[3 * i + 1] = v;
      xyz[3 * i + 2] = 0.2 * u + 0.1 * v + 0.3 * sin(0.5 * u) * cos(0.4 * v);
    }
    made = 1;
  }
  return xyz;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  int plane = count_columns(data, size) == 2;
  frond_error err;
  frond_points *bp = NULL;
  frond_index n = 0;
  double *b = NULL;
  FILE *f = fuzz_stream(data, size);
  frond_status st = plane ? frond_points_read_stream(&bp, f, "boundary.txt", FROND_READ_XY, 0, &err)
                          : frond_scan_read_stream(f, "boundary.txt", &n, &b, &err);
  fclose(f);
  if (st != FROND_OK) {
    fuzz_check_refusal(st, err.message, "boundary.txt");
    return 0;
  }
  if (plane) n = frond_points_count(bp);

  frond_leaf *L = NULL;
  FUZZ_REQUIRE(frond_leaf_create(&L, &err) == FROND_OK, "%s", err.message);
  static const char *const opts[][2] = {{"outliers", "off"}, {"petiole", "0"}, {"nodes", "greedy"},
                                        {"values", "raw"},   {"scheme", "linear"}};
  for (size_t k = 0; k < sizeof opts / sizeof opts[0]; k++)
    FUZZ_REQUIRE(frond_leaf_set_option(L, opts[k][0], opts[k][1]) == FROND_OK, "%s",
                 frond_leaf_last_message(L));
  st = frond_leaf_set_boundary(L, n, plane ? 2 : 3, plane ? frond_points_xy(bp) : b);
  frond_points_destroy(&bp);
  free(b);
  if (st != FROND_OK) {
    fuzz_check_refusal(st, frond_leaf_last_message(L), NULL);
    frond_leaf_destroy(&L);
    return 0;
  }
  st = frond_leaf_run(L, SCAN_N, scan());
  if (st < 0) {
    fuzz_check_refusal(st, frond_leaf_last_message(L), NULL);
  } else {
    const frond_leaf_report *R = frond_leaf_report_of(L);
    FUZZ_REQUIRE(R != NULL, "no report after a run");
    FUZZ_REQUIRE(R->triangles >= 1 && frond_leaf_mesh(L) != NULL, "%lld triangles",
                 (long long)R->triangles);
    const double *uv = NULL;
    FUZZ_REQUIRE(frond_leaf_outline(L, &uv) >= 3, "an outline of fewer than 3 points");
    FUZZ_REQUIRE(isfinite(R->surface_area) && R->surface_area > 0, "surface area %g",
                 R->surface_area);
    FUZZ_REQUIRE(isfinite(R->projected_area) && R->projected_area > 0, "projected area %g",
                 R->projected_area);
    FUZZ_REQUIRE(!(R->points_tested > 0) || (isfinite(R->rms) && R->rms >= 0), "rms %g over %lld points",
                 R->rms, (long long)R->points_tested);
  }
  frond_leaf_destroy(&L);
  return 0;
}
