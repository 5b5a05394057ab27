/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* A fixed, user-given shape parameter. */
#include <math.h>

#include "../core/internal.h"
#include "shape_impl.h"

static frond_status fixed_choose(const frond_shape_problem *p, frond_shape_result *res,
                                 frond_error *err)
{
  double c = p->rbf ? p->rbf->c : NAN;
  if (!(c > 0) || !isfinite(c))
    return frond__fail(err, FROND_ERR_INVALID, "fixed: c must be a positive number, got %g", c);
  res->c = c;
  return FROND_OK;
}

const frond_shape frond__shape_fixed_desc = {
    .name = "fixed",
    .description = "a given value of c",
    .needs_values = 0,
    .choose = fixed_choose,
};
