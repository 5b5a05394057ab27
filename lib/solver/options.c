/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Solver options: defaults, the string layer shared with the CLI, and the
 * check that every option set is read by the chosen back end. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../core/internal.h"
#include "solver_impl.h"

#define FROND_TSVD_TOL_DEFAULT 1e-14
#define FROND_WARN_RCOND_DEFAULT 1e-13

void frond_solver_options_default(frond_solver_options *opts)
{
  if (!opts) return;
  memset(opts, 0, sizeof *opts);
  opts->tsvd_tol = FROND_TSVD_TOL_DEFAULT;
  opts->warn_rcond = FROND_WARN_RCOND_DEFAULT;
}

void frond__solver_options_resolve(const frond_solver_options *in, frond_solver_options *out)
{
  frond_solver_options_default(out);
  if (!in) return;
  *out = *in;
  /* !(x > 0) also catches NaN, which would otherwise silently disable truncation. */
  if (!(in->tsvd_tol > 0)) out->tsvd_tol = FROND_TSVD_TOL_DEFAULT;
  if (!(in->warn_rcond > 0)) out->warn_rcond = FROND_WARN_RCOND_DEFAULT;
  /* strings from a caller's struct: make sure they end */
  out->ordering[sizeof out->ordering - 1] = '\0';
  out->ksp_type[sizeof out->ksp_type - 1] = '\0';
  out->pc_type[sizeof out->pc_type - 1] = '\0';
  out->prefix[sizeof out->prefix - 1] = '\0';
  out->petsc_args[sizeof out->petsc_args - 1] = '\0';
}

/* ---- the string layer ---------------------------------------------------------------- */

typedef frond_status (*opt_fn)(frond_solver_options *o, const char *key, const char *v,
                               frond_error *err);


static frond_status set_string(char *dst, size_t cap, const char *key, const char *v,
                               frond_error *err)
{
  size_t len = strlen(v);
  if (len == 0 || len >= cap)
    return frond__fail(err, FROND_ERR_INVALID, "%s: expected a name of 1 to %zu characters",
                       key, cap - 1);
  for (size_t i = 0; i < len; i++)
    if (!((v[i] >= 'a' && v[i] <= 'z') || (v[i] >= 'A' && v[i] <= 'Z') ||
          (v[i] >= '0' && v[i] <= '9') || v[i] == '_' || v[i] == '-'))
      return frond__fail(err, FROND_ERR_INVALID, "%s: '%s' is not a name", key, v);
  memcpy(dst, v, len + 1);
  return FROND_OK;
}

static frond_status opt_tsvd_tol(frond_solver_options *o, const char *key, const char *v,
                                 frond_error *err)
{
  double t;
  if (!frond__parse_double(v, &t) || !(t > 0) || t >= 1)
    return frond__fail(err, FROND_ERR_INVALID, "%s must be in (0, 1), got '%s'", key, v);
  o->tsvd_tol = t;
  return FROND_OK;
}

static frond_status opt_rcond_warn(frond_solver_options *o, const char *key, const char *v,
                                   frond_error *err)
{
  double t;
  if (!frond__parse_double(v, &t) || !(t > 0) || t >= 1)
    return frond__fail(err, FROND_ERR_INVALID, "%s must be in (0, 1), got '%s'", key, v);
  o->warn_rcond = t;
  return FROND_OK;
}

static frond_status opt_ordering(frond_solver_options *o, const char *key, const char *v,
                                 frond_error *err)
{
  static const char *const names[] = {"auto",   "geometric", "amd",    "metis",
                                      "nesdis", "colamd",    "natural"};
  for (size_t i = 0; i < sizeof names / sizeof names[0]; i++)
    if (!strcmp(v, names[i])) {
      snprintf(o->ordering, sizeof o->ordering, "%s", i == 0 ? "" : v);
      return FROND_OK;
    }
  return frond__fail(err, FROND_ERR_INVALID,
                     "%s must be auto, geometric, amd, metis, nesdis, colamd or natural, got '%s'",
                     key, v);
}

static frond_status opt_supernodal(frond_solver_options *o, const char *key, const char *v,
                                   frond_error *err)
{
  if (!strcmp(v, "auto")) o->supernodal = 0;
  else if (!strcmp(v, "yes") || !strcmp(v, "1")) o->supernodal = 1;
  else if (!strcmp(v, "no") || !strcmp(v, "0")) o->supernodal = -1;
  else return frond__fail(err, FROND_ERR_INVALID, "%s must be auto, yes or no, got '%s'", key, v);
  return FROND_OK;
}

static frond_status opt_ksp(frond_solver_options *o, const char *key, const char *v,
                            frond_error *err)
{
  return set_string(o->ksp_type, sizeof o->ksp_type, key, v, err);
}

static frond_status opt_pc(frond_solver_options *o, const char *key, const char *v,
                           frond_error *err)
{
  return set_string(o->pc_type, sizeof o->pc_type, key, v, err);
}

static frond_status opt_prefix(frond_solver_options *o, const char *key, const char *v,
                               frond_error *err)
{
  frond_status st = set_string(o->prefix, sizeof o->prefix, key, v, err);
  if (st >= 0 && (v[0] == '-' || v[strlen(v) - 1] != '_'))
    return frond__fail(err, FROND_ERR_INVALID,
                       "%s: a PETSc prefix must not start with '-' and must end in '_', got '%s'",
                       key, v);
  return st;
}

static frond_status opt_tolerance(double *dst, const char *key, const char *v, frond_error *err)
{
  double t;
  if (!frond__parse_double(v, &t) || !(t > 0) || t >= 1)
    return frond__fail(err, FROND_ERR_INVALID, "%s must be in (0, 1), got '%s'", key, v);
  *dst = t;
  return FROND_OK;
}

static frond_status opt_rtol(frond_solver_options *o, const char *key, const char *v,
                             frond_error *err)
{
  return opt_tolerance(&o->rtol, key, v, err);
}

static frond_status opt_atol(frond_solver_options *o, const char *key, const char *v,
                             frond_error *err)
{
  return opt_tolerance(&o->atol, key, v, err);
}

static frond_status opt_count(int *dst, int lo, const char *key, const char *v, frond_error *err)
{
  int k;
  if (!frond__parse_int(v, &k) || k < lo)
    return frond__fail(err, FROND_ERR_INVALID, "%s must be an integer >= %d, got '%s'", key, lo,
                       v);
  *dst = k;
  return FROND_OK;
}

static frond_status opt_max_it(frond_solver_options *o, const char *key, const char *v,
                               frond_error *err)
{
  return opt_count(&o->max_it, 1, key, v, err);
}

static frond_status opt_restart(frond_solver_options *o, const char *key, const char *v,
                                frond_error *err)
{
  return opt_count(&o->restart, 1, key, v, err);
}

static frond_status opt_overlap(frond_solver_options *o, const char *key, const char *v,
                                frond_error *err)
{
  int k = 0;
  frond_status st = opt_count(&k, 0, key, v, err);
  if (st >= 0) o->overlap = k == 0 ? -1 : k;
  return st;
}

static frond_status opt_block(frond_solver_options *o, const char *key, const char *v,
                              frond_error *err)
{
  return opt_count(&o->block, 1, key, v, err);
}

static frond_status opt_petsc_args(frond_solver_options *o, const char *key, const char *v,
                                   frond_error *err)
{
  size_t have = strlen(o->petsc_args), add = strlen(v);
  if (have + add + 2 > sizeof o->petsc_args)
    return frond__fail(err, FROND_ERR_RANGE, "%s: more than %zu characters of PETSc options", key,
                       sizeof o->petsc_args - 1);
  if (have) o->petsc_args[have++] = ' ';
  memcpy(o->petsc_args + have, v, add + 1);
  return FROND_OK;
}

/* owners: the solvers that read the option, space-separated; NULL: all. */
static const struct {
  const char *key, *owners;
  opt_fn set;
} table[] = {
  {"tsvd.tol", NULL, opt_tsvd_tol},
  {"rcond.warn", NULL, opt_rcond_warn},
  {"ordering", "cholmod umfpack", opt_ordering},
  {"cholmod.supernodal", "cholmod", opt_supernodal},
  {"petsc.ksp_type", "petsc", opt_ksp},
  {"petsc.pc_type", "petsc", opt_pc},
  {"petsc.rtol", "petsc", opt_rtol},
  {"petsc.atol", "petsc", opt_atol},
  {"petsc.max_it", "petsc", opt_max_it},
  {"petsc.restart", "petsc", opt_restart},
  {"petsc.overlap", "petsc", opt_overlap},
  {"petsc.block", "petsc", opt_block},
  {"petsc.prefix", "petsc", opt_prefix},
  {"petsc.options", "petsc", opt_petsc_args},
};
enum { NTABLE = sizeof table / sizeof table[0] };

int frond_solver_options_has_key(const char *key)
{
  if (!key) return 0;
  for (int i = 0; i < NTABLE; i++)
    if (!strcmp(table[i].key, key)) return 1;
  return 0;
}

frond_status frond_solver_options_set(frond_solver_options *opts, const char *key,
                                      const char *value, frond_error *err)
{
  if (!opts || !key || !value)
    return frond__fail(err, FROND_ERR_INVALID, "solver option: NULL argument");
  for (int i = 0; i < NTABLE; i++)
    if (!strcmp(table[i].key, key)) {
      frond_status st = table[i].set(opts, key, value, err);
      if (st >= 0 && table[i].owners) opts->set_mask |= 1u << i;
      return st;
    }
  return frond__fail(err, FROND_ERR_UNKNOWN_NAME, "unknown solver option '%s'", key);
}

static int owned_by(const char *owners, const char *name)
{
  size_t len = strlen(name);
  for (const char *p = owners; (p = strstr(p, name)) != NULL; p += len)
    if ((p == owners || p[-1] == ' ') && (p[len] == ' ' || p[len] == '\0')) return 1;
  return 0;
}

frond_status frond_solver_options_check(const frond_solver_options *opts, const frond_solver *s,
                                        frond_error *err)
{
  if (!opts || !s) return FROND_OK;
  for (int i = 0; i < NTABLE; i++)
    if ((opts->set_mask & (1u << i)) && table[i].owners && !owned_by(table[i].owners, s->name))
      return frond__fail(err, FROND_ERR_INVALID,
                         "option %s is read by solver %s only; this fit uses %s", table[i].key,
                         table[i].owners, s->name);
  return FROND_OK;
}
