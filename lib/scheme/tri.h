/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* What the triangulated schemes share: the values at the vertices, the
 * point locator, and extrapolation outside the triangulation (continuous
 * across its boundary).  Private. */
#ifndef FROND_SCHEME_TRI_H
#define FROND_SCHEME_TRI_H

#include "frond/mesh.h"
#include "frond/rbf.h"
#include "scheme_impl.h"

struct frond__tri_ext; /* tri.c: the grids of extrapolation */

typedef struct frond__tri {
  const frond_mesh *mesh; /* the fit's triangulation, in the frame (frond_interp's) */
  double *f;              /* values at its vertices */
  frond_locator *loc;
  int extrapolate;
  frond_index *boundary;  /* the boundary edges, as 3 t + k (the edge opposite vertex k of t) */
  frond_index nboundary;
  struct frond__tri_ext *ext;
  const frond_kernel *ext_kernel; /* the local extrapolant's kernel and c (<= 0: Franke's) */
  double ext_c;
  const frond_rbf *global; /* when set, the extrapolant is this RBF (ct-rbf-global's) */
} frond__tri;

/* The values, the locator and (when extrapolating) the boundary of in's mesh. */
frond_status frond__tri_setup(frond__tri *t, const frond__fit_input *in, frond_error *err);
void frond__tri_clear(frond__tri *t);

/* The interpolant where it is defined, NaN elsewhere: one point p. */
typedef frond_status (*frond__tri_inside_fn)(const void *state, const double *p, double *v);

/* Replace the NaN values among m points q (outside the triangulation) by
 * the interpolant at the nearest boundary point plus the extrapolant's
 * change from there; the gradient there is the extrapolant's. */
frond_status frond__tri_extrapolate(const frond__tri *t, frond_index m, const double *q,
                                    double *val, double *grad, frond__tri_inside_fn inside,
                                    const void *state);

#endif
