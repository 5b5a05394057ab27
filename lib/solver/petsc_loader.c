/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The petsc solver as libfrond registers it.  Its calls go to the back end
 * in lib/solver/petsc.c, which is built as a module (frond-petsc.so) and
 * loaded on first use: linking PETSc and MPI into libfrond would cost every
 * frond process about a hundred shared libraries (65 ms) at start-up, and
 * most never solve over MPI.  The module is looked for beside libfrond
 * itself (the build tree) and in its frond/ subdirectory (an installed
 * tree), or wherever FROND_PETSC_MODULE points.  Static-only builds link
 * the back end in instead.  The loaded table is immutable, so caching it is
 * the only process-wide state here, set once under pthread_once. */
#define _GNU_SOURCE /* dladdr */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../core/internal.h"
#include "solver_impl.h"

#ifndef FROND_PETSC_LINKED
#include <dlfcn.h>
#include <pthread.h>

static pthread_once_t load_once = PTHREAD_ONCE_INIT;
static const frond_solver *loaded;
static char load_error[FROND_MESSAGE_MAX];

static void *try_open(const char *path)
{
  return dlopen(path, RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE);
}

static void load(void)
{
  void *h = NULL;
  const char *env = getenv("FROND_PETSC_MODULE");
  char path[4096], first_error[512] = "";
  if (env && *env) {
    h = try_open(env);
    if (!h) snprintf(first_error, sizeof first_error, "%s", dlerror());
  } else {
    Dl_info info;
    if (dladdr((const void *)&frond__solver_petsc, &info) && info.dli_fname) {
      const char *slash = strrchr(info.dli_fname, '/');
      int dir = slash ? (int)(slash - info.dli_fname) : 0;
      static const char *const tails[] = {"/frond-petsc.so", "/frond/frond-petsc.so"};
      for (size_t i = 0; i < sizeof tails / sizeof tails[0] && !h; i++) {
        snprintf(path, sizeof path, "%.*s%s", dir, slash ? info.dli_fname : ".", tails[i]);
        h = try_open(path);
        if (!h && !first_error[0]) snprintf(first_error, sizeof first_error, "%s", dlerror());
      }
    }
  }
  if (!h) {
    snprintf(load_error, sizeof load_error,
             "petsc: cannot load the PETSc back end module (set FROND_PETSC_MODULE): %s",
             first_error[0] ? first_error : "libfrond's location is unknown");
    return;
  }
  const frond_solver *(*entry)(void) = NULL;
  *(void **)&entry = dlsym(h, "frond__petsc_backend");
  if (!entry) {
    snprintf(load_error, sizeof load_error, "petsc: the module has no back end: %s", dlerror());
    return;
  }
  loaded = entry();
}

static const frond_solver *backend(frond_error *err)
{
  pthread_once(&load_once, load);
  if (!loaded) frond__fail(err, FROND_ERR_UNSUPPORTED, "%s", load_error);
  return loaded;
}
#else
static const frond_solver *backend(frond_error *err)
{
  (void)err;
  return frond__petsc_backend();
}
#endif

/* Every state was made by the back end, which is loaded by then. */
static frond_status ld_analyze(void **state, const frond_matrix *A,
                               const frond_solver_options *opts, frond_error *err)
{
  const frond_solver *b = backend(err);
  return b ? b->analyze(state, A, opts, err) : FROND_ERR_UNSUPPORTED;
}

static frond_status ld_numeric(void *state, const frond_matrix *A, frond_error *err)
{
  return backend(err)->numeric(state, A, err);
}

static frond_status ld_solve(void *state, frond_index nrhs, double *B, frond_index ldb,
                             frond_error *err)
{
  return backend(err)->solve(state, nrhs, B, ldb, err);
}

static void ld_info(const void *state, frond_factor_info *info)
{
  backend(NULL)->info(state, info);
}

static void ld_destroy(void *state)
{
  if (state) backend(NULL)->destroy(state);
}

static frond_status ld_comm(const frond_solver_options *opts, int *rank, int *size,
                            frond_error *err)
{
  const frond_solver *b = backend(err);
  return b ? b->comm(opts, rank, size, err) : FROND_ERR_UNSUPPORTED;
}

static frond_status ld_allgather(void *state, const double *local, frond_index count,
                                 double *all, frond_error *err)
{
  return backend(err)->allgather(state, local, count, all, err);
}

static const frond_solver petsc_solver = {
  .name = "petsc",
  .description = "Krylov solvers over MPI (PETSc KSP), dense or sparse systems",
  .flags = FROND_SOLVER_DENSE | FROND_SOLVER_SPARSE | FROND_SOLVER_ROWS |
           FROND_SOLVER_DISTRIBUTED | FROND_SOLVER_ITERATIVE | FROND_SOLVER_REFACTOR,
  .analyze = ld_analyze,
  .numeric = ld_numeric,
  .solve = ld_solve,
  .info = ld_info,
  .destroy = ld_destroy,
  .comm = ld_comm,
  .allgather = ld_allgather,
};

const frond_solver *const frond__solver_petsc = &petsc_solver;
