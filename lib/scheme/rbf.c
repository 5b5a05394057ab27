/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* rbf: the global RBF interpolant (frond_rbf), which normalizes its
 * coordinates itself. */
#include <math.h>
#include <stdlib.h>

#include "../core/internal.h"
#include "frond/rbf.h"
#include "scheme_impl.h"

typedef struct rbf_state {
  frond_rbf *model;
} rbf_state;

static frond_status rbf_create(const frond_scheme *s, void **state, frond_error *err)
{
  (void)s;
  *state = calloc(1, sizeof(rbf_state));
  return *state ? FROND_OK : frond__fail(err, FROND_ERR_NOMEM, "out of memory");
}

static void rbf_clear(void *state) { frond_rbf_destroy(&((rbf_state *)state)->model); }

static void rbf_destroy(void *state)
{
  if (!state) return;
  rbf_clear(state);
  free(state);
}

static frond_status rbf_fit(void *state, const frond__fit_input *in, double *c,
                            frond_error *err)
{
  rbf_state *r = state;
  frond_status st = frond_rbf_create(&r->model, NULL, err);
  if (st >= 0) st = frond_rbf_set_settings(r->model, in->set);
  if (st >= 0) st = frond_rbf_fit(r->model, in->n, in->xy, 1, in->f);
  if (st != FROND_OK && r->model) frond__fail(err, st, "%s", frond_rbf_last_message(r->model));
  if (st >= 0) *c = frond_rbf_c(r->model);
  return st;
}

static frond_status rbf_eval(const void *state, frond_index m, const double *q, double *val,
                             double *grad, double *lap)
{
  return frond_rbf_eval(((const rbf_state *)state)->model, m, q, val, grad, lap);
}

const frond_scheme frond__scheme_rbf = {
    .name = "rbf",
    .description = "the global RBF interpolant",
    .flags = FROND_SCHEME_MESHLESS | FROND_SCHEME_GRADIENTS | FROND_SCHEME_LAPLACIANS |
             FROND_SCHEME_FITS_RBF,
    .own_frame = 1,
    .create = rbf_create,
    .destroy = rbf_destroy,
    .clear = rbf_clear,
    .fit = rbf_fit,
    .eval = rbf_eval,
};
const frond_scheme *const frond_scheme_rbf = &frond__scheme_rbf;
