/* A fixed, user-given shape parameter. */
#include <math.h>

#include "../core/internal.h"
#include "shape_impl.h"

static frond_status fixed_choose(const frond_shape_problem *p, frond_shape_result *res,
                                 frond_error *err)
{
  if (!(p->fixed_c > 0) || !isfinite(p->fixed_c))
    return frond__fail(err, FROND_ERR_INVALID, "fixed: c must be a positive number, got %g",
                       p->fixed_c);
  res->c = p->fixed_c;
  return FROND_OK;
}

const frond_shape frond__shape_fixed_desc = {
    .name = "fixed",
    .description = "a given value of c",
    .needs_values = 0,
    .choose = fixed_choose,
};
