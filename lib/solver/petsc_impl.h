/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The PETSc back end's private state, and what its three files share:
 *
 *   petsc_runtime.c  PETSc's process-wide runtime (initialization and
 *                    finalization), PETSc and MPI errors as frond statuses,
 *                    cross-rank agreement on a status
 *   petsc_layout.c   which unknowns each rank and each Schwarz subdomain
 *                    get: the spatial renumbering, the row split, the
 *                    subdomains, a rank's own stored entries
 *   petsc.c          the Mat and the KSP, analyze/numeric/solve and the
 *                    back end's table (frond__petsc_backend)
 *
 * Compiled only with PETSc's headers, into the module frond-petsc.so or into
 * a static libfrond; not installed. */
#ifndef FROND_PETSC_IMPL_H
#define FROND_PETSC_IMPL_H

#include <petscksp.h>

#include "../core/internal.h"
#include "solver_impl.h"

/* The module's one export is frond__petsc_backend: these shared functions
 * stay inside it (and inside a static libfrond's link). */
#if defined(__GNUC__)
#define PT_HIDDEN __attribute__((visibility("hidden")))
#else
#define PT_HIDDEN
#endif

/* frond's defaults for the options of frond/solver.h that are unset */
#define PT_RTOL 1e-10
#define PT_ATOL 1e-50
#define PT_MAX_IT 10000
#define PT_RESTART 200
#define PT_OVERLAP 256 /* measured: 64 took 444 GMRES iterations on 4,000 MQ sites, 256 took 14 */
#define PT_BLOCK 1000
#define PT_RESIDUAL_SLACK 100 /* true residual above 100 rtol after convergence: warn */
#define PT_PREFIX "frond_"
#define PT_DENSE_ROWS 8 /* sparse rows denser than this on average get BoomerAMG's PMIS set-up */

/* ---- the state ----------------------------------------------------------------------- */

typedef struct petsc_state {
  MPI_Comm comm; /* a duplicate of the caller's, for the factorization's lifetime */
  int rank, size;
  PetscInt N, nloc, rstart, rend;
  PetscInt npos;          /* positioned unknowns (the first npos of the new numbering) */
  PetscInt *perm, *iperm; /* new -> old and old -> new; NULL: the identity */
  int dense, spd;
  int kernel;             /* a kernel's interpolation matrix (frond_matrix.kernel_matrix) */
  frond_index *ptr;       /* sparse: the analysed local row pattern (nloc + 1 offsets) */
  PetscInt *first_cols;   /* generated rows: the analysis's columns and values, kept for the */
  double *first_vals;     /* first numeric factorization so that the callbacks that compute
                             them (RBF-FD stencils) run once; NULL once used */
  const frond_matrix_rows *first_rows; /* ... when numeric() is given these rows again */
  frond_index nnz;        /* global stored entries */
  PetscOptions options;
  char prefix[32];
  Mat A;
  KSP ksp;
  Vec b, x, r, xall;
  VecScatter toall;
  int sub_natural;        /* sub-LU in the natural order: polynomial rows last */
  int extra_blocks;       /* this rank's copies for the SINGLEIS workaround (petsc_layout.c) */
  int overlap;            /* the overlap given to the subdomains (sites), -1 none */
  int graph_overlap;      /* PETSc grows the subdomains by one level of the graph */
  double rtol;
  int iterations;
  double residual;
  char method[96];
} petsc_state;

/* old index of local row k */
static inline PetscInt frond__petsc_old_row(const petsc_state *s, PetscInt k)
{
  return s->perm ? s->perm[s->rstart + k] : s->rstart + k;
}

/* ---- petsc_runtime.c ----------------------------------------------------------------- */

/* Start PETSc if neither the host nor frond has (once per process), and
 * check that it is up: FROND_ERR_UNSUPPORTED when PetscInitialize failed,
 * FROND_ERR_STATE once PETSc has been finalized.  Every entry point calls
 * it first. */
PT_HIDDEN frond_status frond__petsc_runtime(frond_error *err);

/* The communicator the options name, else PETSC_COMM_WORLD. */
PT_HIDDEN MPI_Comm frond__petsc_base_comm(const frond_solver_options *o);

/* A PETSc or MPI error code as a frond status, with the library's own
 * message and `what` frond was doing. */
PT_HIDDEN frond_status frond__petsc_fail(frond_error *e, PetscErrorCode ierr, const char *what);
PT_HIDDEN frond_status frond__petsc_mpi_fail(frond_error *e, int rc, const char *what);

/* Collective: the first (lowest) rank's error, with its message, on every
 * rank; a status >= 0 when no rank failed. */
PT_HIDDEN frond_status frond__petsc_agree(MPI_Comm comm, frond_status st, frond_error *e);

/* ---- petsc_layout.c ------------------------------------------------------------------ */

/* The positions of A's unknowns (generated rows' own, else the matrix's),
 * and how many are positioned; NULL when none. */
PT_HIDDEN const double *frond__petsc_positions(const frond_matrix *A, frond_index *npositioned);

/* Collective: s->npos, s->perm and s->iperm from the positions A gives (none:
 * the identity), agreed on by every rank. */
PT_HIDDEN frond_status frond__petsc_renumber(petsc_state *s, const frond_matrix *A,
                                             frond_error *e);

/* Collective: this rank's contiguous range [s->rstart, s->rend) of the new
 * numbering (s->nloc rows), agreed on by every rank. */
PT_HIDDEN frond_status frond__petsc_split_rows(petsc_state *s, frond_error *e);

/* The subdomains of PCASM on this rank: index sets in the new numbering. */
typedef struct petsc_subdomains {
  PetscInt n;
  IS *is, *is_local; /* is NULL: PETSc grows the overlap from the graph */
} petsc_subdomains;

/* Called on every rank (for a dense system it sizes the SINGLEIS
 * workaround over the ranks); the caller agrees on the status.  Sets
 * s->overlap and s->extra_blocks.  On failure d holds nothing. */
PT_HIDDEN frond_status frond__petsc_subdomains(petsc_state *s, const frond_matrix *A,
                                               const frond_solver_options *o,
                                               petsc_subdomains *d, frond_error *e);
PT_HIDDEN void frond__petsc_subdomains_free(petsc_subdomains *d);

/* This rank's stored entries of a sparse matrix, rows of the new numbering
 * with their columns renumbered. */
typedef struct petsc_local_rows {
  frond_index *ptr; /* nloc + 1 */
  PetscInt *cols;   /* new numbering */
  double *vals;
} petsc_local_rows;

/* Local: FROND_ERR_INVALID for a bad callback answer or a non-finite entry,
 * FROND_ERR_RANGE past PETSc's index type.  On failure L holds nothing. */
PT_HIDDEN frond_status frond__petsc_local_rows(const petsc_state *s, const frond_matrix *A,
                                               petsc_local_rows *L, frond_error *e);
PT_HIDDEN void frond__petsc_local_rows_free(petsc_local_rows *L);

#endif
