/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The registered schemes, in the order --help lists them.  A new scheme is
 * its file and one line here. */
#include <string.h>

#include "scheme_impl.h"

static const frond_scheme *const registry[] = {
    &frond__scheme_ct_rbf_local, &frond__scheme_ct_rbf_global, &frond__scheme_ct_nielson,
    &frond__scheme_ct_lsq,       &frond__scheme_ct_user,       &frond__scheme_linear,
    &frond__scheme_rbf,          &frond__scheme_pu_rbf,
};
enum { SCHEME_COUNT = sizeof registry / sizeof registry[0] };

const frond_scheme *frond_scheme_by_name(const char *name)
{
  if (!name) return NULL;
  for (int i = 0; i < SCHEME_COUNT; i++)
    if (!strcmp(registry[i]->name, name)) return registry[i];
  return NULL;
}

const frond_scheme *frond_scheme_at(int i)
{
  return i >= 0 && i < SCHEME_COUNT ? registry[i] : NULL;
}

const char *frond_scheme_name(const frond_scheme *s) { return s ? s->name : NULL; }
const char *frond_scheme_description(const frond_scheme *s) { return s ? s->description : NULL; }
unsigned frond_scheme_flags(const frond_scheme *s) { return s ? s->flags : 0; }
int frond_scheme_is_triangulated(const frond_scheme *s)
{
  return (frond_scheme_flags(s) & FROND_SCHEME_TRIANGULATED) != 0;
}

int frond_scheme_takes_option(const frond_scheme *s, const char *key)
{
  if (!s || !key || !s->options) return 0;
  for (const char *const *k = s->options; *k; k++)
    if (!strcmp(*k, key)) return 1;
  return 0;
}

int frond__parse_flag(const char *v, int *out)
{
  if (!strcmp(v, "1") || !strcmp(v, "yes") || !strcmp(v, "true")) return *out = 1, 1;
  if (!strcmp(v, "0") || !strcmp(v, "no") || !strcmp(v, "false")) return *out = 0, 1;
  return 0;
}
