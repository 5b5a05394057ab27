/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Fuzz the triangle-list reader (frond_mesh_read_triangles_stream, which
 * frond droplet reads triangles.txt with) and what frond droplet does with
 * its result: frond_mesh_from_triangles over a set of nodes, a locator, and
 * a fit of the mesh evaluated inside its triangles.
 *
 * Input: byte 0 the node count (1..64), byte 1 how the nodes lie (a 4 x 4
 * lattice with its collinear and cocircular sites and repeats, or spread by
 * a hash), byte 2 the scheme of the fit; then the file. */
#include "fuzz_util.h"

#include <math.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* Inside or on triangle t, by the exact predicate. */
static int in_triangle(const double *xy, const frond_index *t, const double q[2])
{
  const double *a = xy + 2 * t[0], *b = xy + 2 * t[1], *c = xy + 2 * t[2];
  double s = frond_orient2d(a, b, c);
  double u = frond_orient2d(a, b, q), v = frond_orient2d(b, c, q), w = frond_orient2d(c, a, q);
  return s > 0 ? u >= 0 && v >= 0 && w >= 0 : u <= 0 && v <= 0 && w <= 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  if (size < 3) return 0;
  frond_index n = 1 + data[0] % 64;
  int layout = data[1] % 4, scheme = data[2] % 3;
  double xy[2 * 64], f[64];
  for (frond_index i = 0; i < n; i++) {
    if (layout == 0) {
      xy[2 * i] = (double)(i % 4), xy[2 * i + 1] = (double)(i / 4 % 4);
    } else {
      uint32_t h = (uint32_t)(i + 1) * 2654435761u ^ (uint32_t)data[1] * 40503u;
      xy[2 * i] = (double)(h & 0xffff) / 65536.0 * (layout == 3 ? 1e-3 : 1);
      xy[2 * i + 1] = (double)(h >> 16) / 65536.0;
    }
    f[i] = 1 + 2 * xy[2 * i] - 3 * xy[2 * i + 1];
  }
  FILE *in = fuzz_stream(data + 3, size - 3);
  frond_index ntri = -1, *tri = (frond_index *)&ntri;
  frond_error err;
  frond_status st = frond_mesh_read_triangles_stream(in, "triangles.txt", n, &ntri, &tri, &err);
  fclose(in);
  if (st != FROND_OK) {
    fuzz_check_refusal(st, err.message, "triangles.txt");
    FUZZ_REQUIRE(ntri == 0 && tri == NULL, "a refused read left %lld triangles", (long long)ntri);
    return 0;
  }
  FUZZ_REQUIRE(ntri >= 1 && tri != NULL, "FROND_OK with %lld triangles", (long long)ntri);
  for (frond_index k = 0; k < 3 * ntri; k++)
    FUZZ_REQUIRE(tri[k] >= 0 && tri[k] < n, "vertex %lld of %lld nodes", (long long)tri[k], (long long)n);

  frond_mesh *mesh = NULL;
  st = frond_mesh_from_triangles(&mesh, n, xy, ntri, tri, &err);
  free(tri);
  if (st != FROND_OK) {
    fuzz_check_refusal(st, err.message, NULL);
    FUZZ_REQUIRE(mesh == NULL, "a refused mesh was made");
    return 0;
  }
  st = frond_mesh_validate(mesh, 0, &err);
  FUZZ_REQUIRE(st == FROND_OK, "frond_mesh_from_triangles made a mesh that fails its own check: %s",
               err.message);
  const double *mxy = frond_mesh_xy(mesh);
  const frond_index *mt = frond_mesh_triangles(mesh);
  frond_index nt = frond_mesh_ntriangles(mesh);

  frond_locator *loc = NULL;
  st = frond_locator_create(&loc, mesh, &err);
  if (st == FROND_OK) {
    for (frond_index t = 0; t < nt && t < 64; t++) {
      const frond_index *v = mt + 3 * t;
      double q[2] = {(mxy[2 * v[0]] + mxy[2 * v[1]] + mxy[2 * v[2]]) / 3,
                     (mxy[2 * v[0] + 1] + mxy[2 * v[1] + 1] + mxy[2 * v[2] + 1]) / 3};
      if (!in_triangle(mxy, v, q)) continue; /* the rounded centroid of a sliver */
      double bary[3];
      frond_index found = frond_locate(loc, q[0], q[1], bary);
      FUZZ_REQUIRE(found >= 0 && found < nt, "the centroid of triangle %lld is not found (%lld)",
                   (long long)t, (long long)found);
      FUZZ_REQUIRE(in_triangle(mxy, mt + 3 * found, q),
                   "the centroid of triangle %lld is located in triangle %lld, which does not hold it",
                   (long long)t, (long long)found);
    }
  } else {
    fuzz_check_refusal(st, err.message, NULL);
  }
  frond_locator_destroy(&loc);

  /* frond droplet refits the surface on the mesh it read */
  static const char *const names[3] = {"linear", "ct-nielson", "ct-lsq"};
  frond_interp *it = NULL;
  st = frond_interp_create(&it, frond_scheme_by_name(names[scheme]), &err);
  FUZZ_REQUIRE(st == FROND_OK, "interp_create: %s", err.message);
  st = frond_interp_fit_mesh(it, mesh, f);
  if (st >= 0) {
    double q[2 * 64], val[64];
    frond_index m = 0;
    for (frond_index t = 0; t < nt && m < 64; t++) {
      const frond_index *v = mt + 3 * t;
      q[2 * m] = (mxy[2 * v[0]] + mxy[2 * v[1]] + mxy[2 * v[2]]) / 3;
      q[2 * m + 1] = (mxy[2 * v[0] + 1] + mxy[2 * v[1] + 1] + mxy[2 * v[2] + 1]) / 3;
      if (in_triangle(mxy, v, q + 2 * m)) m++;
    }
    st = frond_interp_eval(it, m, q, val, NULL);
    FUZZ_REQUIRE(st >= 0, "eval after a fit: %s", frond_interp_last_message(it));
    for (frond_index i = 0; i < m; i++)
      FUZZ_REQUIRE(isfinite(val[i]), "%s: value %g inside the mesh at (%g, %g)", names[scheme],
                   val[i], q[2 * i], q[2 * i + 1]);
  } else {
    fuzz_check_refusal(st, frond_interp_last_message(it), NULL);
  }
  frond_interp_destroy(&it);
  frond_mesh_destroy(&mesh);
  return 0;
}
