/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The registry of shape-parameter strategies and the common entry point. */
#include <math.h>
#include <string.h>

#include "../core/internal.h"
#include "shape_impl.h"

static const frond_shape *const shape_registry[] = {
    &frond__shape_auto_desc,   &frond__shape_rippa_desc,   &frond__shape_franke_desc,
    &frond__shape_hardy_desc,  &frond__shape_density_desc, &frond__shape_fixed_desc,
};
enum { SHAPE_COUNT = sizeof shape_registry / sizeof shape_registry[0] };

const frond_shape *frond_shape_by_name(const char *name)
{
  if (!name) return NULL;
  for (int i = 0; i < SHAPE_COUNT; i++)
    if (!strcmp(shape_registry[i]->name, name)) return shape_registry[i];
  return NULL;
}

const frond_shape *frond_shape_at(int i)
{
  return i >= 0 && i < SHAPE_COUNT ? shape_registry[i] : NULL;
}

void frond_shape_problem_init(frond_shape_problem *p)
{
  if (!p) return;
  memset(p, 0, sizeof *p);
}

const frond_rbf_settings *frond__shape_settings(const frond_shape_problem *p,
                                                frond_rbf_settings *scratch)
{
  if (p->rbf) return p->rbf;
  frond_rbf_settings_default(scratch);
  return scratch;
}

frond_status frond_shape_choose(const frond_shape *s, const frond_shape_problem *p,
                                frond_shape_result *res, frond_error *err)
{
  if (!s || !p || !res) return frond__fail(err, FROND_ERR_INVALID, "shape: NULL argument");
  memset(res, 0, sizeof *res);
  res->c = NAN;
  res->cost = NAN;
  if (p->n < 2)
    return frond__fail(err, FROND_ERR_TOO_FEW, "%s: needs at least 2 sites, got %lld", s->name,
                       (long long)p->n);
  if (!p->xy) return frond__fail(err, FROND_ERR_INVALID, "%s: sites are NULL", s->name);
  for (frond_index i = 0; i < 2 * p->n; i++)
    if (!isfinite(p->xy[i]))
      return frond__fail(err, FROND_ERR_INVALID, "%s: site %lld is not finite", s->name,
                         (long long)(i / 2));
  if (s->needs_values && (!p->values || p->nvalues < 1))
    return frond__fail(err, FROND_ERR_INVALID, "%s: needs values", s->name);
  res->used = s;
  return s->choose(p, res, err);
}

const frond_shape *const frond_shape_franke = &frond__shape_franke_desc;
const frond_shape *const frond_shape_hardy = &frond__shape_hardy_desc;
const frond_shape *const frond_shape_rippa = &frond__shape_rippa_desc;
const frond_shape *const frond_shape_fixed = &frond__shape_fixed_desc;
const frond_shape *const frond_shape_density = &frond__shape_density_desc;
const frond_shape *const frond_shape_auto = &frond__shape_auto_desc;
