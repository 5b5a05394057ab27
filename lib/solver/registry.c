/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The table of linear solvers built into this libfrond, lookups by name
 * and by capability, and the names of the optional back ends a build may
 * lack, so that the CLI can tell "not built in" from "no such solver". */
#include <string.h>

#include "../core/internal.h"
#include "solver_impl.h"

/* Addresses of the exported descriptor pointers: those are address constants,
 * which a static initializer may use, while the pointers' values are not.
 * The order is the order of preference of frond_solver_find. */
static const frond_solver *const *const builtin[] = {
  &frond_solver_lu,
  &frond_solver_ldlt,
  &frond_solver_cholesky,
  &frond_solver_tsvd,
  &frond_solver_auto,
#ifdef FROND_HAVE_CHOLMOD
  &frond__solver_cholmod,
#endif
#ifdef FROND_HAVE_UMFPACK
  &frond__solver_umfpack,
#endif
#ifdef FROND_HAVE_PETSC
  &frond__solver_petsc,
#endif
};

/* Optional back ends and what a build without them lacks. */
static const struct {
  const char *name, *why;
} optional[] = {
  {"cholmod", "solver 'cholmod' is not built into this frond: configure found no SuiteSparse "
              "CHOLMOD (Debian: libsuitesparse-dev) or was given --without-cholmod"},
  {"umfpack", "solver 'umfpack' is not built into this frond: configure found no SuiteSparse "
              "UMFPACK (Debian: libsuitesparse-dev) or was given --without-umfpack"},
  {"petsc", "solver 'petsc' is not built into this frond: configure found no PETSc "
            "(Debian: petsc-dev)"},
};

#define COUNT(a) ((int)(sizeof(a) / sizeof((a)[0])))

const frond_solver *frond_solver_at(int i)
{
  if (i < 0 || i >= COUNT(builtin)) return NULL;
  return *builtin[i];
}

const frond_solver *frond_solver_by_name(const char *name)
{
  if (!name) return NULL;
  for (int i = 0; i < COUNT(builtin); i++)
    if (strcmp((*builtin[i])->name, name) == 0) return *builtin[i];
  return NULL;
}

const char *frond_solver_unavailable(const char *name)
{
  if (!name || frond_solver_by_name(name)) return NULL;
  for (int i = 0; i < COUNT(optional); i++)
    if (strcmp(optional[i].name, name) == 0) return optional[i].why;
  return NULL;
}

int frond_solver_has(const frond_solver *s, unsigned flags)
{
  return s && (s->flags & flags) == flags;
}

const frond_solver *frond_solver_find(unsigned need, unsigned avoid)
{
  for (int i = 0; i < COUNT(builtin); i++) {
    const frond_solver *s = *builtin[i];
    if ((s->flags & need) == need && !(s->flags & avoid)) return s;
  }
  return NULL;
}

frond_status frond_solver_comm(const frond_solver *s, const frond_solver_options *opts,
                               int *rank, int *size, frond_error *err)
{
  if (rank) *rank = 0;
  if (size) *size = 1;
  if (!s) return frond__fail(err, FROND_ERR_INVALID, "frond_solver_comm: solver is NULL");
  if (!s->comm) return FROND_OK;
  int r = 0, z = 1;
  frond_status st = s->comm(opts, &r, &z, err);
  if (st < 0) return st;
  if (rank) *rank = r;
  if (size) *size = z;
  return st;
}
