/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The scheme descriptor: what frond_interp asks of a scheme.  Each scheme
 * is one file holding one descriptor (the Clough-Tocher file holds its five
 * variants, which differ only in the gradient estimator) and one line in
 * registry.c.  A scheme keeps its options and its fit in its own state;
 * frond_interp owns what every scheme shares: the RBF settings, the
 * power-of-two frame, the Delaunay triangulation of the triangulated ones,
 * extrapolation's switch and the thread count.  Private. */
#ifndef FROND_SCHEME_IMPL_H
#define FROND_SCHEME_IMPL_H

#include "frond/interp.h"

/* What a fit is given, in the frame (the caller's coordinates times 2^k;
 * schemes with own_frame get k = 0). */
typedef struct frond__fit_input {
  frond_index n;
  const double *xy;             /* the sites (the mesh's vertices for triangulated schemes) */
  const double *f;              /* one value per site */
  const frond_mesh *mesh;       /* triangulated schemes: the triangulation; else NULL */
  const frond_rbf_settings *set;/* the RBF settings (c and Rippa's interval in the frame) */
  const double *user_grad;      /* ct-user: 2 per site */
  const double *user_mid;       /* ct-user: 6 per triangle, or NULL */
  int extrapolate;              /* bounded schemes: give values outside the region */
  frond_progress_fn progress;   /* NULL, or called now and then from the calling thread */
  void *progress_user;
} frond__fit_input;

struct frond_scheme {
  const char *name;
  const char *description;
  unsigned flags;              /* FROND_SCHEME_* */
  int own_frame;               /* 1: the scheme normalizes its coordinates itself */
  const char *const *options;  /* its own option keys (NULL-terminated), or NULL */
  const void *variant;         /* what a shared implementation needs (the CT estimator) */
  /* The scheme's own defaults of the RBF settings (NULL: the library's). */
  void (*defaults)(frond_rbf_settings *s);
  /* The state: options at their defaults, no fit. */
  frond_status (*create)(const frond_scheme *s, void **state, frond_error *err);
  void (*destroy)(void *state);
  /* Drop the fit, keep the options. */
  void (*clear)(void *state);
  /* One of the scheme's own options (key is in options). */
  frond_status (*set_option)(void *state, const char *key, const char *value, frond_error *err);
  /* Fit; *c receives the c used (NaN where none applies).  A positive
   * status is a warning, with its message in err. */
  frond_status (*fit)(void *state, const frond__fit_input *in, double *c, frond_error *err);
  /* Values at m points of the frame, and gradients (2 per point) and
   * Laplacians when not NULL (lap only for FROND_SCHEME_LAPLACIANS). */
  frond_status (*eval)(const void *state, frond_index m, const double *q, double *val,
                       double *grad, double *lap);
};

/* The descriptors (registry.c lists them). */
extern const frond_scheme frond__scheme_ct_rbf_local, frond__scheme_ct_rbf_global,
    frond__scheme_ct_nielson, frond__scheme_ct_lsq, frond__scheme_ct_user,
    frond__scheme_linear, frond__scheme_rbf, frond__scheme_pu_rbf;

/* Parse 0|1|yes|no|true|false. */
int frond__parse_flag(const char *v, int *out);

#endif
