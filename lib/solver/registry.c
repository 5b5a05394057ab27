/* The table of linear solvers built into this libfrond, and the names of
 * every solver frond knows of, so that the CLI can tell "not built in" from
 * "no such solver". */
#ifdef HAVE_CONFIG_H
#include "config.h"
#endif

#include <string.h>

#include "frond/solver.h"

/* Addresses of the exported descriptor pointers: those are address constants,
 * which a static initializer may use, while the pointers' values are not. */
static const frond_solver *const *const builtin[] = {
  &frond_solver_lu,
  &frond_solver_cholesky,
  &frond_solver_tsvd,
  /* Optional back ends add one line each here, e.g.
   *   #ifdef FROND_HAVE_CHOLMOD
   *     &frond_solver_cholmod,
   *   #endif
   * with the extern declared in frond/solver.h; likewise FROND_HAVE_UMFPACK
   * (umfpack) and FROND_HAVE_PETSC (petsc). */
};

/* Every solver name frond knows, built in or not.  The optional ones are
 * listed unconditionally so that a build without them can say so. */
static const char *const known_names[] = {"lu", "cholesky", "tsvd", "cholmod", "umfpack", "petsc"};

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

int frond_solver_known(const char *name)
{
  if (!name) return 0;
  if (frond_solver_by_name(name)) return 1;
  for (int i = 0; i < COUNT(known_names); i++)
    if (strcmp(known_names[i], name) == 0) return 1;
  return 0;
}
