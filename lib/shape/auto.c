/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The default strategy: Rippa's leave-one-out c where the system is dense,
 * and for a compactly supported kernel on a solver that takes no dense
 * matrix the density strategy, because there Rippa's trials (dense
 * factorizations) are out of reach and the support radius sets the
 * sparsity the solver was chosen for. */
#include "../core/internal.h"
#include "shape_impl.h"

const frond_shape *frond_shape_resolve(const frond_shape *s, const frond_rbf_settings *rbf)
{
  if (s != &frond__shape_auto_desc) return s;
  frond_rbf_settings scratch;
  if (!rbf) {
    frond_rbf_settings_default(&scratch);
    rbf = &scratch;
  }
  const frond_kernel *k = frond_rbf_settings_kernel(rbf);
  const frond_solver *sv = frond_rbf_settings_solver(rbf);
  if (k->compact && !(sv->flags & FROND_SOLVER_DENSE)) return &frond__shape_density_desc;
  return &frond__shape_rippa_desc;
}

static frond_status auto_choose(const frond_shape_problem *p, frond_shape_result *res,
                                frond_error *err)
{
  const frond_shape *s = frond_shape_resolve(&frond__shape_auto_desc, p->rbf);
  frond_status st = frond_shape_choose(s, p, res, err);
  res->used = s;
  return st;
}

const frond_shape frond__shape_auto_desc = {
    .name = "auto",
    .description = "rippa; for a compactly supported kernel on a sparse-only solver, density",
    .needs_values = 1,
    .choose = auto_choose,
};
