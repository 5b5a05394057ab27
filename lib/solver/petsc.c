/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The petsc solver's back end: Krylov methods over MPI (PETSc KSP), built as
 * the module frond-petsc.so that petsc_loader.c loads on first use, or
 * linked into a static libfrond (FROND_PETSC_LINKED).  This file makes the
 * Mat and the KSP, analyses, factors and solves, and holds the back end's
 * table; petsc_layout.c decides which rows each rank and each Schwarz
 * subdomain get (the spatial renumbering), and petsc_runtime.c owns PETSc's
 * runtime, error conversion and the ranks' agreement on a status
 * (petsc_impl.h lists what they share).
 *
 * Dense systems (global RBFs) go into MATDENSE, solved by GMRES with
 * restricted additive Schwarz (PCASM) as PetRBF does: subdomains of about
 * `block` neighbouring sites, each grown by the `overlap` sites nearest to
 * it, LU on each dense block (with one extra, empty block when PETSc 3.18's
 * PCASM would otherwise reject a dense matrix: see petsc_layout.c).  Sparse
 * systems go into MATAIJ with exact preallocation: CG with GAMG when the
 * matrix is known SPD, else GMRES with the same Schwarz blocks (GAMG cannot
 * take the zero diagonal block of the polynomial side conditions); a
 * kernel's interpolation matrix is factored by MUMPS instead (create_ksp
 * says why).
 *
 * PETSc's runtime.  The first entry point starts PETSc if the host has not;
 * frond finalizes only a PETSc it started (petsc_runtime.c).
 *
 * Options.  Each factorization has its own PetscOptions database
 * (PETSC_OPTIONS, then opts->petsc_args), attached to its KSP, PC and Mat
 * with the prefix opts->prefix or "frond_", read after frond's defaults so
 * that run-time options override them; the host's global database is
 * neither read for these objects nor changed.  The solvers PETSc creates
 * inside PCSetUp (Schwarz blocks, multigrid smoothers) configure
 * themselves from the global database; they are then given the
 * factorization's own and configured again.
 *
 * Errors.  PETSc's default error handler prints; every entry point that
 * calls PETSc pushes PetscReturnErrorHandler and turns a PetscErrorCode
 * into a frond status with PETSc's own message.  Every call here but info
 * and comm is collective on the factorization's communicator (destroy
 * too); a failure on one rank is agreed on by all (the first failing rank's
 * status and message), so that no rank is left waiting in a collective
 * call.
 *
 * Threads: PETSc is not thread-safe (its error-handler stack, logging and
 * object registry are process-wide).  A factorization must be used from
 * one thread, and two threads must not call into this back end at once. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "petsc_impl.h"

/* ---- values into the Mat ----------------------------------------------------------- */

static frond_status fill_dense(petsc_state *s, const frond_matrix *A, frond_error *e)
{
  PetscScalar *a = NULL;
  PetscInt lda = 0;
  PetscErrorCode ierr;
  frond_status st = FROND_OK;
  const PetscInt nloc = s->nloc, N = s->N;
  if ((ierr = MatDenseGetArrayWrite(s->A, &a)) || (ierr = MatDenseGetLDA(s->A, &lda)))
    return frond__petsc_fail(e, ierr, "getting the dense storage");
  int bad = 0;
  if (A->format == FROND_MATRIX_DENSE) { /* every rank holds it: this rank's rows, renumbered */
    for (PetscInt jn = 0; jn < N; jn++) {
      const double *col = A->a + (frond_index)(s->perm ? s->perm[jn] : jn) * A->lda;
      double *dst = a + (frond_index)jn * lda;
      for (PetscInt k = 0; k < nloc; k++) {
        double v = col[frond__petsc_old_row(s, k)];
        dst[k] = v;
        bad |= !isfinite(v);
      }
    }
  } else if (nloc > 0) {
    /* rows in chunks of about 32 MB, columns scattered to the new numbering */
    PetscInt ch = (PetscInt)((1 << 22) / N);
    if (ch < 1) ch = 1;
    if (ch > nloc) ch = nloc;
    double *tmp = frond__malloc_array((frond_index)ch * N, sizeof(double));
    frond_index *rows = frond__malloc_array(ch, sizeof(frond_index));
    if (!tmp || !rows) {
      st = frond__fail(e, FROND_ERR_NOMEM, "petsc: out of memory for a block of rows");
    } else {
      for (PetscInt r0 = 0; r0 < nloc && st >= 0; r0 += ch) {
        PetscInt m = nloc - r0 < ch ? nloc - r0 : ch;
        for (PetscInt k = 0; k < m; k++) rows[k] = frond__petsc_old_row(s, r0 + k);
        if ((st = A->rows->dense(A->rows->ctx, m, rows, tmp, m)) < 0) {
          st = frond__fail(e, st, "petsc: the row callback failed");
          break;
        }
        for (PetscInt j = 0; j < N; j++) {
          PetscInt jn = s->iperm ? s->iperm[j] : j;
          const double *src = tmp + (frond_index)j * m;
          double *dst = a + (frond_index)jn * lda + r0;
          for (PetscInt k = 0; k < m; k++) {
            dst[k] = src[k];
            bad |= !isfinite(src[k]);
          }
        }
      }
    }
    free(tmp);
    free(rows);
  }
  if ((ierr = MatDenseRestoreArrayWrite(s->A, &a)) && st >= 0)
    st = frond__petsc_fail(e, ierr, "restoring the dense storage");
  if (bad && st >= 0) st = frond__fail(e, FROND_ERR_INVALID, "petsc: the matrix has a non-finite entry");
  return st;
}

static frond_status fill_sparse(petsc_state *s, const frond_matrix *A, frond_error *e)
{
  petsc_local_rows L = {0};
  frond_status st = FROND_OK;
  if (s->first_cols && A->format == FROND_MATRIX_ROWS && A->rows == s->first_rows) {
    /* the first factorization of generated rows: the values the analysis asked for */
    L.ptr = frond__malloc_array((frond_index)s->nloc + 1, sizeof *L.ptr);
    if (!L.ptr) return frond__fail(e, FROND_ERR_NOMEM, "petsc: out of memory for the rows");
    memcpy(L.ptr, s->ptr, ((size_t)s->nloc + 1) * sizeof *L.ptr);
    L.cols = s->first_cols;
    L.vals = s->first_vals;
    s->first_cols = NULL;
    s->first_vals = NULL;
  } else {
    free(s->first_cols);
    free(s->first_vals);
    s->first_cols = NULL;
    s->first_vals = NULL;
    st = frond__petsc_local_rows(s, A, &L, e);
  }
  if (st < 0) return st;
  for (PetscInt k = 0; k <= s->nloc; k++)
    if (L.ptr[k] != s->ptr[k]) {
      frond__petsc_local_rows_free(&L);
      return frond__fail(e, FROND_ERR_INVALID,
                         "petsc: row %lld has another pattern than the analysed one",
                         (long long)frond__petsc_old_row(s, k > 0 ? k - 1 : 0));
    }
  for (PetscInt k = 0; k < s->nloc; k++) {
    PetscInt row = s->rstart + k, cnt = (PetscInt)(L.ptr[k + 1] - L.ptr[k]);
    PetscErrorCode ierr =
      MatSetValues(s->A, 1, &row, cnt, L.cols + L.ptr[k], L.vals + L.ptr[k], INSERT_VALUES);
    if (ierr) {
      st = frond__petsc_fail(e, ierr,
                             "setting a row (does the pattern differ from the analysed one?)");
      break;
    }
  }
  frond__petsc_local_rows_free(&L);
  return st;
}

/* ---- analysis ---------------------------------------------------------------------- */

/* PETSC_OPTIONS as rank 0 of the communicator sees it, then the caller's
 * options.  (PetscOptionsInsert would read the variable too, but it
 * broadcasts over PETSC_COMM_WORLD, a deadlock when the factorization
 * lives on a sub-communicator, and reads ~/.petscrc besides.) */
static PetscErrorCode options_create(petsc_state *s, const frond_solver_options *o)
{
  PetscCall(PetscOptionsCreate(&s->options));
  const char *env = NULL;
  int len = 0;
  if (s->rank == 0) {
    env = getenv("PETSC_OPTIONS");
    size_t l = env ? strlen(env) : 0;
    len = l > (size_t)INT_MAX - 1 ? INT_MAX - 1 : (int)l;
  }
  PetscCallMPI(MPI_Bcast(&len, 1, MPI_INT, 0, s->comm));
  if (len > 0) {
    char *buf = malloc((size_t)len + 1);
    PetscCheck(buf, PETSC_COMM_SELF, PETSC_ERR_MEM, "no memory for PETSC_OPTIONS");
    if (s->rank == 0) memcpy(buf, env, (size_t)len);
    buf[len] = '\0';
    PetscErrorCode ierr = MPI_Bcast(buf, len, MPI_CHAR, 0, s->comm);
    if (!ierr) ierr = PetscOptionsInsertString(s->options, buf);
    free(buf);
    PetscCall(ierr);
  }
  if (o->petsc_args[0]) PetscCall(PetscOptionsInsertString(s->options, o->petsc_args));
  return 0;
}

static PetscErrorCode has_option(const petsc_state *s, const char *name, PetscBool *set)
{
  PetscCall(PetscOptionsHasName(s->options, s->prefix, name, set));
  return 0;
}

/* name (with its leading '-') = value in the factorization's database, unless the options
 * set it. */
static PetscErrorCode default_option(petsc_state *s, const char *name, const char *value)
{
  PetscBool set;
  PetscCall(has_option(s, name, &set));
  if (set) return 0;
  char full[160];
  snprintf(full, sizeof full, "-%s%s", s->prefix, name + 1);
  PetscCall(PetscOptionsSetValue(s->options, full, value));
  return 0;
}

/* BoomerAMG (pc_type hypre) on a sparse matrix of more than PT_DENSE_ROWS entries per row,
 * as RBF-FD's (30 at p = 4): the parallel coarsening hypre recommends for 2-D and 3-D
 * problems, PMIS with extended+i interpolation truncated to 4 entries per row, in place of the
 * classical Ruge-Stueben (Falgout coarsening, classical interpolation) that PETSc's interface
 * selects, whose coarse operators fill in to 30-59 entries per row on such rows.  Measured
 * with bench/bench_fd_poisson (10^5 unknowns, 2 ranks, otherwise idle): RBF-FD's solve took
 * 4.1-4.7 us per unknown against 5.9-6.5 classical (15 iterations either way), while the
 * 5-point Laplacian took 1.0 classical against 1.6 with these (7 iterations against 9):
 * sparser matrices keep PETSc's choice.  A low-order companion as the matrix the multigrid is
 * built from (PHS r^3 with quadratics on 12-node stencils, or the graph Laplacian of the 6
 * nearest nodes) cut RBF-FD's solve by at most 15% and was not kept; so did BoomerAMG built
 * from RBF-FD's own matrix with every entry under 0.1 of its row's diagonal added to the
 * diagonal (6.5 entries per row left): its set-up and cycles cost half, but GMRES took 35
 * iterations against 15, and the solve 0.35 s either way (10^5 unknowns, 2 ranks).  Any
 * option given overrides these. */
static PetscErrorCode boomeramg_defaults(petsc_state *s)
{
  PetscCall(default_option(s, "-pc_hypre_boomeramg_coarsen_type", "PMIS"));
  PetscCall(default_option(s, "-pc_hypre_boomeramg_interp_type", "ext+i"));
  PetscCall(default_option(s, "-pc_hypre_boomeramg_P_max", "4"));
  return 0;
}

static PetscErrorCode create_mat(petsc_state *s, const petsc_local_rows *L)
{
  if (s->dense) {
    PetscCall(MatCreateDense(s->comm, s->nloc, s->nloc, s->N, s->N, NULL, &s->A));
  } else {
    PetscInt *dn = malloc(sizeof(PetscInt) * (size_t)(s->nloc > 0 ? s->nloc : 1));
    PetscInt *on = malloc(sizeof(PetscInt) * (size_t)(s->nloc > 0 ? s->nloc : 1));
    if (!dn || !on) {
      free(dn);
      free(on);
      SETERRQ(PETSC_COMM_SELF, PETSC_ERR_MEM, "no memory for the preallocation");
    }
    for (PetscInt k = 0; k < s->nloc; k++) {
      dn[k] = on[k] = 0;
      for (frond_index p = L->ptr[k]; p < L->ptr[k + 1]; p++)
        (L->cols[p] >= s->rstart && L->cols[p] < s->rend ? dn : on)[k]++;
    }
    PetscErrorCode ierr = MatCreate(s->comm, &s->A);
    if (!ierr) ierr = MatSetSizes(s->A, s->nloc, s->nloc, s->N, s->N);
    if (!ierr) ierr = MatSetType(s->A, MATAIJ);
    if (!ierr) ierr = MatXAIJSetPreallocation(s->A, 1, dn, on, NULL, NULL);
    free(dn);
    free(on);
    PetscCall(ierr);
    PetscCall(MatSetOption(s->A, MAT_NEW_NONZERO_ALLOCATION_ERR, PETSC_TRUE));
  }
  PetscCall(PetscObjectSetOptions((PetscObject)s->A, s->options));
  PetscCall(MatSetOptionsPrefix(s->A, s->prefix));
  PetscCall(MatSetOption(s->A, MAT_NO_OFF_PROC_ENTRIES, PETSC_TRUE));
  PetscCall(MatCreateVecs(s->A, &s->x, &s->b));
  PetscCall(VecDuplicate(s->b, &s->r));
  PetscCall(VecScatterCreateToAll(s->x, &s->toall, &s->xall));
  return 0;
}

/* frond's defaults, then the options database, then what depends on the
 * types finally chosen. */
static PetscErrorCode create_ksp(petsc_state *s, const frond_solver_options *o)
{
  PC pc;
  PetscCall(KSPCreate(s->comm, &s->ksp));
  PetscCall(PetscObjectSetOptions((PetscObject)s->ksp, s->options));
  PetscCall(KSPSetOptionsPrefix(s->ksp, s->prefix));
  /* The defaults.  Dense: GMRES with restricted additive Schwarz, as PetRBF.
   * Sparse: CG with GAMG for SPD systems (the operators of PDEs), GMRES with
   * Schwarz otherwise (a polynomial block's zero diagonal defeats GAMG).  But
   * a compact kernel's interpolation matrix has positive off-diagonal
   * entries and a condition number near 1e8 at 100 sites per support, which
   * no multigrid resolves: on 20,000 Wendland sites GAMG took 4,025 CG
   * iterations (35 s on 2 ranks), restricted Schwarz did not converge in
   * 10,000, while MUMPS's parallel Cholesky took 1.6 s.  Those get the
   * direct solve, or block Jacobi with one exact factor per rank where this
   * PETSc has no MUMPS. */
  const char *ksp_type = !s->dense && s->spd ? KSPCG : KSPGMRES;
  const char *pc_type = !s->dense && s->spd ? PCGAMG : PCASM;
  const char *factor_package = NULL;
  if (!s->dense && s->kernel) {
#ifdef PETSC_HAVE_MUMPS
    ksp_type = KSPPREONLY;
    pc_type = s->spd ? PCCHOLESKY : PCLU;
    factor_package = MATSOLVERMUMPS;
#else
    pc_type = PCBJACOBI;
#endif
  }
  if (o->ksp_type[0]) ksp_type = o->ksp_type;
  if (o->pc_type[0]) pc_type = o->pc_type;
  PetscCall(KSPSetType(s->ksp, ksp_type));
  PetscCall(KSPGMRESSetRestart(s->ksp, o->restart > 0 ? o->restart : PT_RESTART));
  PetscCall(KSPSetTolerances(s->ksp, o->rtol > 0 ? o->rtol : PT_RTOL,
                             o->atol > 0 ? o->atol : PT_ATOL, PETSC_DEFAULT,
                             o->max_it > 0 ? o->max_it : PT_MAX_IT));
  PetscCall(KSPGetPC(s->ksp, &pc));
  PetscCall(PCSetType(pc, pc_type));
  PetscCall(PCASMSetType(pc, PC_ASM_RESTRICT));
  if (factor_package && !strcmp(pc_type, s->spd ? PCCHOLESKY : PCLU))
    PetscCall(PCFactorSetMatSolverType(pc, factor_package));
  PetscCall(KSPSetFromOptions(s->ksp));
  PetscReal rtol;
  PetscCall(KSPGetTolerances(s->ksp, &rtol, NULL, NULL, NULL));
  s->rtol = (double)rtol;

  /* converge on the true residual: right preconditioning for GMRES, the
   * unpreconditioned norm for CG (unless the options chose otherwise) */
  PetscBool side = PETSC_FALSE, norm = PETSC_FALSE, is;
  PetscCall(has_option(s, "-ksp_pc_side", &side));
  PetscCall(has_option(s, "-ksp_norm_type", &norm));
  if (!side && !norm) {
    PetscCall(PetscObjectTypeCompare((PetscObject)s->ksp, KSPGMRES, &is));
    if (is) PetscCall(KSPSetPCSide(s->ksp, PC_RIGHT));
    PetscCall(PetscObjectTypeCompare((PetscObject)s->ksp, KSPCG, &is));
    if (is) PetscCall(KSPSetNormType(s->ksp, KSP_NORM_UNPRECONDITIONED));
  }
  return 0;
}

/* Our subdomains for PCASM, unless the options ask PETSc to make its own. */
static frond_status setup_asm(petsc_state *s, const frond_matrix *A, const frond_solver_options *o,
                              frond_error *e)
{
  PC pc;
  PetscBool is_asm = PETSC_FALSE, own_blocks = PETSC_FALSE, own_overlap = PETSC_FALSE, f;
  PetscErrorCode ierr = KSPGetPC(s->ksp, &pc);
  if (!ierr) ierr = PetscObjectTypeCompare((PetscObject)pc, PCASM, &is_asm);
  if (!ierr && is_asm) {
    ierr = has_option(s, "-pc_asm_blocks", &own_blocks);
    if (!ierr) ierr = has_option(s, "-pc_asm_local_blocks", &f);
    own_blocks = own_blocks || f;
    if (!ierr) ierr = has_option(s, "-pc_asm_overlap", &own_overlap);
  }
  if (ierr) return frond__petsc_fail(e, ierr, "configuring the preconditioner");
  if (!is_asm || own_blocks) {
    s->overlap = -1;
    return FROND_OK;
  }
  petsc_subdomains d;
  frond_status local = frond__petsc_subdomains(s, A, o, &d, e);
  frond_status st = frond__petsc_agree(s->comm, local, e);
  if (st < 0) {
    if (local >= 0) frond__petsc_subdomains_free(&d);
    return st;
  }
  if (!d.is && !own_overlap) { /* graph overlap: one level when any is wanted */
    ierr = PCASMSetOverlap(pc, s->overlap > 0 ? 1 : 0);
    s->graph_overlap = s->overlap > 0;
    s->overlap = -1;
  }
  if (!ierr) ierr = PCASMSetLocalSubdomains(pc, d.n, d.is, d.is_local);
  frond__petsc_subdomains_free(&d);
  if (ierr) return frond__petsc_fail(e, ierr, "setting the Schwarz subdomains");
  s->sub_natural = s->npos > 0 && s->npos < s->N;
  return FROND_OK;
}

static void pt_destroy(void *state)
{
  petsc_state *s = state;
  if (!s) return;
  PetscBool up = PETSC_FALSE;
  PetscInitialized(&up);
  if (up) { /* after PetscFinalize the objects are gone with it */
    PetscPushErrorHandler(PetscReturnErrorHandler, NULL);
    KSPDestroy(&s->ksp);
    MatDestroy(&s->A);
    VecDestroy(&s->b);
    VecDestroy(&s->x);
    VecDestroy(&s->r);
    VecDestroy(&s->xall);
    VecScatterDestroy(&s->toall);
    PetscOptionsDestroy(&s->options);
    PetscPopErrorHandler();
  }
  int gone = 1;
  MPI_Finalized(&gone);
  if (!gone && s->comm != MPI_COMM_NULL) MPI_Comm_free(&s->comm);
  free(s->perm);
  free(s->iperm);
  free(s->first_cols);
  free(s->first_vals);
  free(s->ptr);
  free(s);
}

static frond_status analyze_body(petsc_state *s, const frond_matrix *A,
                                 const frond_solver_options *o, frond_error *e)
{
  frond_status st = FROND_OK;
  PetscErrorCode ierr;
  int rc = MPI_Comm_dup(frond__petsc_base_comm(o), &s->comm);
  if (rc != MPI_SUCCESS) {
    s->comm = MPI_COMM_NULL;
    return frond__petsc_mpi_fail(e, rc, "duplicating the communicator");
  }
  MPI_Comm_set_errhandler(s->comm, MPI_ERRORS_RETURN);
  MPI_Comm_rank(s->comm, &s->rank);
  MPI_Comm_size(s->comm, &s->size);

  /* every rank must pass the same system */
  long long n[2] = {(long long)A->n, -(long long)A->n}, ext[2];
  if ((rc = MPI_Allreduce(n, ext, 2, MPI_LONG_LONG, MPI_MAX, s->comm)) != MPI_SUCCESS)
    return frond__petsc_mpi_fail(e, rc, "comparing the order");
  if (ext[0] != -ext[1])
    return frond__fail(e, FROND_ERR_INVALID, "petsc: the ranks pass matrices of different orders");
  if (A->n > PETSC_MAX_INT)
    return frond__fail(e, FROND_ERR_RANGE,
                       "petsc: order %lld exceeds this PETSc's 32-bit index type", (long long)A->n);
  s->N = (PetscInt)A->n;
  s->dense = A->format == FROND_MATRIX_DENSE || (A->format == FROND_MATRIX_ROWS && A->rows->dense);
  s->spd = A->positive_definite && A->symmetric;
  s->kernel = A->kernel_matrix != 0;

  /* the spatial renumbering, and this rank's rows of it */
  if ((st = frond__petsc_renumber(s, A, e)) < 0) return st;
  if ((st = frond__petsc_split_rows(s, e)) < 0) return st;

  snprintf(s->prefix, sizeof s->prefix, "%s", o->prefix[0] ? o->prefix : PT_PREFIX);
  if ((ierr = options_create(s, o))) return frond__petsc_fail(e, ierr, "reading the options");

  petsc_local_rows L;
  memset(&L, 0, sizeof L);
  if (!s->dense) st = frond__petsc_local_rows(s, A, &L, e);
  if ((st = frond__petsc_agree(s->comm, st, e)) < 0) {
    frond__petsc_local_rows_free(&L);
    return st;
  }
  long long lnnz = s->dense ? 0 : (long long)L.ptr[s->nloc], gnnz = 0;
  MPI_Allreduce(&lnnz, &gnnz, 1, MPI_LONG_LONG, MPI_SUM, s->comm);
  s->nnz = s->dense ? (frond_index)s->N * s->N : (frond_index)gnnz;
  if (!s->dense && s->nnz > PT_DENSE_ROWS * (frond_index)s->N && (ierr = boomeramg_defaults(s))) {
    frond__petsc_local_rows_free(&L);
    return frond__petsc_fail(e, ierr, "reading the options");
  }
  ierr = create_mat(s, &L);
  s->ptr = L.ptr; /* the pattern numeric() must match */
  L.ptr = NULL;
  if (!ierr && A->format == FROND_MATRIX_ROWS) { /* kept for the first numeric() */
    s->first_cols = L.cols;
    s->first_vals = L.vals;
    s->first_rows = A->rows;
    L.cols = NULL;
    L.vals = NULL;
  }
  frond__petsc_local_rows_free(&L);
  if (ierr) return frond__petsc_fail(e, ierr, "creating the matrix");

  if ((ierr = create_ksp(s, o))) return frond__petsc_fail(e, ierr, "setting up the Krylov solver");
  if ((st = setup_asm(s, A, o, e)) < 0) return st;
  s->residual = NAN;
  return FROND_OK;
}

static frond_status pt_analyze(void **state, const frond_matrix *A,
                               const frond_solver_options *opts, frond_error *err)
{
  frond_status st = frond__petsc_runtime(err);
  if (st < 0) return st;
  petsc_state *s = calloc(1, sizeof *s);
  if (!s) return frond__fail(err, FROND_ERR_NOMEM, "petsc: out of memory");
  s->comm = MPI_COMM_NULL;
  frond_error e;
  frond_error_clear(&e);
  PetscPushErrorHandler(PetscReturnErrorHandler, NULL);
  st = analyze_body(s, A, opts, &e);
  PetscPopErrorHandler();
  if (st < 0) {
    pt_destroy(s);
    return frond__fail(err, st, "%s", e.message);
  }
  *state = s;
  return FROND_OK;
}

/* ---- numeric ----------------------------------------------------------------------- */

static PetscErrorCode adopt_pc(petsc_state *s, PC pc, int depth);

/* A solver PETSc made inside PCSetUp reads the global options database:
 * give it the factorization's own and read that (once per solver object;
 * `lu` sets frond's Schwarz block default first, LU, in the natural order
 * when polynomial rows must stay last as PETSc's sparse LU does not
 * pivot). */
static PetscErrorCode adopt_ksp(petsc_state *s, KSP k, int lu, int depth)
{
  PetscOptions have = NULL;
  PC pc;
  PetscCall(PetscObjectGetOptions((PetscObject)k, &have));
  PetscCall(KSPGetPC(k, &pc));
  if (have != s->options) {
    PetscCall(PetscObjectSetOptions((PetscObject)k, s->options));
    PetscCall(PetscObjectSetOptions((PetscObject)pc, s->options));
    if (lu) {
      PetscCall(KSPSetType(k, KSPPREONLY));
      PetscCall(PCSetType(pc, PCLU));
      if (s->sub_natural && !s->dense) PetscCall(PCFactorSetMatOrderingType(pc, MATORDERINGNATURAL));
    }
    PetscCall(KSPSetFromOptions(k));
  }
  return adopt_pc(s, pc, depth + 1);
}

/* The nested solvers of pc: Schwarz and block Jacobi blocks, multigrid
 * smoothers (GAMG's too), recursively.  They exist once PCSetUp has run,
 * and GAMG may make new ones in a later set-up: called after each. */
static PetscErrorCode adopt_pc(petsc_state *s, PC pc, int depth)
{
  PetscBool is_asm, is_bj, is_mg;
  if (depth > 4) return 0;
  PetscCall(PetscObjectTypeCompare((PetscObject)pc, PCASM, &is_asm));
  PetscCall(PetscObjectTypeCompare((PetscObject)pc, PCBJACOBI, &is_bj));
  PetscCall(PetscObjectTypeCompareAny((PetscObject)pc, &is_mg, PCMG, PCGAMG, ""));
  PetscInt n = 0;
  KSP *sub = NULL;
  if (is_asm) PetscCall(PCASMGetSubKSP(pc, &n, NULL, &sub));
  if (is_bj) PetscCall(PCBJacobiGetSubKSP(pc, &n, NULL, &sub));
  for (PetscInt i = 0; i < n; i++) PetscCall(adopt_ksp(s, sub[i], is_asm && depth == 0, depth));
  if (is_mg) {
    PetscInt levels = 0;
    PetscCall(PCMGGetLevels(pc, &levels));
    for (PetscInt l = 0; l < levels; l++) {
      KSP k;
      PetscCall(PCMGGetSmoother(pc, l, &k));
      PetscCall(adopt_ksp(s, k, 0, depth));
    }
  }
  return 0;
}

/* A failed preconditioner set-up on this rank, in words; 0 when none. */
static PetscErrorCode pc_failure(petsc_state *s, char *why, size_t size, int *failed)
{
  PC pc;
  PCFailedReason r = PC_NOERROR;
  *failed = 0;
  PetscCall(KSPGetPC(s->ksp, &pc));
  PetscCall(PCGetFailedReason(pc, &r));
  if (r == PC_NOERROR) return 0;
  *failed = 1;
  snprintf(why, size, "%s", PCFailedReasons[r]);
  PetscBool is_asm;
  PetscCall(PetscObjectTypeCompare((PetscObject)pc, PCASM, &is_asm));
  if (r == PC_SUBPC_ERROR && is_asm) {
    PetscInt n = 0;
    KSP *sub = NULL;
    PetscCall(PCASMGetSubKSP(pc, &n, NULL, &sub)); /* not `first`: that is collective */
    for (PetscInt i = 0; i < n; i++) {
      PC spc;
      PCFailedReason sr = PC_NOERROR;
      PetscCall(KSPGetPC(sub[i], &spc));
      PetscCall(PCGetFailedReason(spc, &sr));
      if (sr != PC_NOERROR) {
        snprintf(why, size, "%s in the rank's Schwarz block %d", PCFailedReasons[sr], (int)i);
        break;
      }
    }
  }
  return 0;
}

static void describe(petsc_state *s)
{
  PC pc;
  KSPType kt = NULL;
  PCType pt = NULL;
  PetscBool is_asm = PETSC_FALSE;
  KSPGetType(s->ksp, &kt);
  KSPGetPC(s->ksp, &pc);
  PCGetType(pc, &pt);
  PetscObjectTypeCompare((PetscObject)pc, PCASM, &is_asm);
  char extra[48] = "";
  if (is_asm) {
    PetscInt n = 0;
    int mine, all = 0;
    PCASMGetLocalSubdomains(pc, &n, NULL, NULL);
    /* the SINGLEIS workaround's copy (petsc_layout.c) is not a block of its own */
    mine = (int)n - s->extra_blocks;
    MPI_Allreduce(&mine, &all, 1, MPI_INT, MPI_SUM, s->comm);
    if (s->graph_overlap)
      snprintf(extra, sizeof extra, " (%d block%s, graph overlap 1)", all, all == 1 ? "" : "s");
    else if (s->overlap > 0)
      snprintf(extra, sizeof extra, " (%d block%s, overlap %d)", all, all == 1 ? "" : "s",
               s->overlap);
    else
      snprintf(extra, sizeof extra, " (%d block%s)", all, all == 1 ? "" : "s");
  }
  PetscBool is_factor = PETSC_FALSE;
  PetscObjectTypeCompareAny((PetscObject)pc, &is_factor, PCLU, PCCHOLESKY, "");
  if (is_factor) {
    MatSolverType package = NULL;
    PCFactorGetMatSolverType(pc, &package);
    if (package) snprintf(extra, sizeof extra, " (%s)", package);
  }
  snprintf(s->method, sizeof s->method, "PETSc ksp %s, pc %s%s, %d rank%s", kt ? kt : "?",
           pt ? pt : "?", extra, s->size, s->size == 1 ? "" : "s");
}

static frond_status numeric_body(petsc_state *s, const frond_matrix *A, frond_error *e)
{
  PetscErrorCode ierr;
  frond_status st = s->dense ? fill_dense(s, A, e) : fill_sparse(s, A, e);
  if ((st = frond__petsc_agree(s->comm, st, e)) < 0) return st;
  ierr = MatAssemblyBegin(s->A, MAT_FINAL_ASSEMBLY);
  if (!ierr) ierr = MatAssemblyEnd(s->A, MAT_FINAL_ASSEMBLY);
  if (!ierr) ierr = MatSetOption(s->A, MAT_SYMMETRIC, A->symmetric ? PETSC_TRUE : PETSC_FALSE);
  if (!ierr)
    ierr = MatSetOption(s->A, MAT_SPD, s->spd && A->positive_definite ? PETSC_TRUE : PETSC_FALSE);
  if (ierr) return frond__petsc_fail(e, ierr, "assembling the matrix");
  if ((ierr = KSPSetOperators(s->ksp, s->A, s->A)))
    return frond__petsc_fail(e, ierr, "setting operators");
  ierr = KSPSetUp(s->ksp);
  if (ierr) st = frond__petsc_fail(e, ierr, "setting up the preconditioner");
  if ((st = frond__petsc_agree(s->comm, st, e)) < 0) return st;
  PC pc;
  if ((ierr = KSPGetPC(s->ksp, &pc)) || (ierr = adopt_pc(s, pc, 0)))
    st = frond__petsc_fail(e, ierr, "configuring the nested solvers");
  if ((st = frond__petsc_agree(s->comm, st, e)) < 0) return st;
  /* the block factorizations are local: a zero pivot shows on one rank.
   * PCASM never clears a block's failure: a refactorization must. */
  ierr = PCSetFailedReason(pc, PC_NOERROR);
  if (!ierr) ierr = KSPSetUpOnBlocks(s->ksp);
  if (ierr) {
    st = frond__petsc_fail(e, ierr, "factoring the preconditioner's blocks");
  } else {
    char why[128];
    int failed = 0;
    if ((ierr = pc_failure(s, why, sizeof why, &failed)))
      st = frond__petsc_fail(e, ierr, "checking the preconditioner");
    else if (failed)
      st = frond__fail(e, FROND_ERR_SINGULAR, "petsc: the preconditioner failed: %s", why);
  }
  if ((st = frond__petsc_agree(s->comm, st, e)) < 0) return st;
  describe(s);
  s->iterations = 0;
  s->residual = NAN;
  return FROND_OK;
}

static frond_status pt_numeric(void *state, const frond_matrix *A, frond_error *err)
{
  petsc_state *s = state;
  frond_status st = frond__petsc_runtime(err);
  if (st < 0) return st;
  frond_error e;
  frond_error_clear(&e);
  PetscPushErrorHandler(PetscReturnErrorHandler, NULL);
  st = numeric_body(s, A, &e);
  PetscPopErrorHandler();
  if (st < 0) return frond__fail(err, st, "%s", e.message);
  return FROND_OK;
}

/* ---- solves ------------------------------------------------------------------------ */

static frond_status solve_body(petsc_state *s, frond_index nrhs, double *B, frond_index ldb,
                               frond_error *e)
{
  PetscErrorCode ierr = 0;
  frond_status warn = FROND_OK;
  int worst_its = 0;
  double worst_res = 0;
  for (frond_index j = 0; j < nrhs; j++) {
    double *bj = B + j * ldb;
    PetscScalar *bb;
    const PetscScalar *xa;
    KSPConvergedReason reason;
    PetscInt its = 0;
    PetscReal rn = 0, bn = 0;
    if ((ierr = VecGetArrayWrite(s->b, &bb))) break;
    for (PetscInt k = 0; k < s->nloc; k++) bb[k] = bj[frond__petsc_old_row(s, k)];
    if ((ierr = VecRestoreArrayWrite(s->b, &bb))) break;
    if ((ierr = KSPSolve(s->ksp, s->b, s->x))) break;
    if ((ierr = KSPGetConvergedReason(s->ksp, &reason))) break;
    if ((ierr = KSPGetIterationNumber(s->ksp, &its))) break;
    /* the true residual, whatever norm the method converged in */
    if ((ierr = MatMult(s->A, s->x, s->r))) break;
    if ((ierr = VecAYPX(s->r, -1.0, s->b))) break;
    if ((ierr = VecNorm(s->r, NORM_2, &rn))) break;
    if ((ierr = VecNorm(s->b, NORM_2, &bn))) break;
    double rel = bn > 0 ? (double)(rn / bn) : (double)rn;
    if ((int)its > worst_its) worst_its = (int)its;
    if (!(rel <= worst_res)) worst_res = rel;
    s->iterations = worst_its;
    s->residual = worst_res;
    if (reason < 0 && reason != KSP_DIVERGED_ITS) {
      int breakdown = reason == KSP_DIVERGED_BREAKDOWN || reason == KSP_DIVERGED_BREAKDOWN_BICG ||
                      reason == KSP_DIVERGED_INDEFINITE_PC ||
                      reason == KSP_DIVERGED_INDEFINITE_MAT || reason == KSP_DIVERGED_PC_FAILED;
      return frond__fail(e, breakdown ? FROND_ERR_SINGULAR : FROND_ERR_INVALID,
                         "petsc: right-hand side %lld: the iteration failed after %d iterations "
                         "(%s%s)",
                         (long long)j, (int)its, KSPConvergedReasons[reason],
                         reason == KSP_DIVERGED_INDEFINITE_MAT || reason == KSP_DIVERGED_INDEFINITE_PC
                           ? ": the matrix or preconditioner is not positive definite; "
                             "try petsc.ksp_type gmres"
                           : "");
    }
    if ((ierr = VecScatterBegin(s->toall, s->x, s->xall, INSERT_VALUES, SCATTER_FORWARD))) break;
    if ((ierr = VecScatterEnd(s->toall, s->x, s->xall, INSERT_VALUES, SCATTER_FORWARD))) break;
    if ((ierr = VecGetArrayRead(s->xall, &xa))) break;
    int finite = 1;
    for (PetscInt i = 0; i < s->N && finite; i++) finite = isfinite(xa[i]);
    if (finite)
      for (PetscInt i = 0; i < s->N; i++) bj[s->perm ? s->perm[i] : i] = xa[i];
    if ((ierr = VecRestoreArrayRead(s->xall, &xa))) break;
    if (!finite)
      return frond__fail(e, FROND_ERR_INVALID,
                         "petsc: right-hand side %lld: the solution is not finite", (long long)j);
    if (reason == KSP_DIVERGED_ITS)
      warn = frond__fail(e, FROND_WARN_NOT_CONVERGED,
                         "petsc: right-hand side %lld: not converged in %d iterations (relative "
                         "residual %.3g, rtol %.3g); the result is returned",
                         (long long)j, (int)its, rel, s->rtol);
    else if (rel > PT_RESIDUAL_SLACK * s->rtol && warn == FROND_OK)
      /* converged by the method's own recurrence, while the true residual
       * stayed well above the tolerance: what an ill-conditioned system
       * does to a Krylov method in floating point */
      warn = frond__fail(e, FROND_WARN_ILL_CONDITIONED,
                         "petsc: right-hand side %lld: the true relative residual %.3g is above "
                         "the tolerance %.3g after %d iterations: the system is too "
                         "ill-conditioned for the iteration (a direct solver may do better)",
                         (long long)j, rel, s->rtol, (int)its);
  }
  if (ierr) return frond__petsc_fail(e, ierr, "solving");
  return warn;
}

static frond_status pt_solve(void *state, frond_index nrhs, double *B, frond_index ldb,
                             frond_error *err)
{
  petsc_state *s = state;
  frond_status st = frond__petsc_runtime(err);
  if (st < 0) return st;
  frond_error e;
  frond_error_clear(&e);
  PetscPushErrorHandler(PetscReturnErrorHandler, NULL);
  st = solve_body(s, nrhs, B, ldb, &e);
  PetscPopErrorHandler();
  st = frond__petsc_agree(s->comm, st, &e);
  if (st != FROND_OK) return frond__fail(err, st, "%s", e.message);
  return FROND_OK;
}

/* ---- the rest ---------------------------------------------------------------------- */

static void pt_info(const void *state, frond_factor_info *info)
{
  const petsc_state *s = state;
  info->rank = s->N;
  info->rcond = NAN;
  info->nnz = s->nnz;
  info->ranks = s->size;
  info->iterations = s->iterations;
  info->residual = s->residual;
  snprintf(info->method, sizeof info->method, "%s", s->method);
}

static frond_status pt_comm(const frond_solver_options *opts, int *rank, int *size,
                            frond_error *err)
{
  frond_status st = frond__petsc_runtime(err);
  if (st < 0) return st;
  MPI_Comm c = frond__petsc_base_comm(opts);
  int rc = MPI_Comm_rank(c, rank);
  if (rc == MPI_SUCCESS) rc = MPI_Comm_size(c, size);
  if (rc != MPI_SUCCESS) return frond__petsc_mpi_fail(err, rc, "reading the communicator");
  return FROND_OK;
}

static frond_status pt_allgather(void *state, const double *local, frond_index count, double *all,
                                 frond_error *err)
{
  petsc_state *s = state;
  frond_error e;
  frond_error_clear(&e);
  frond_status st = FROND_OK;
  long long mine = (long long)count, *counts = malloc(sizeof(long long) * (size_t)s->size);
  int *rc = malloc(sizeof(int) * (size_t)s->size), *displ = malloc(sizeof(int) * (size_t)s->size);
  if (!counts || !rc || !displ) st = frond__fail(&e, FROND_ERR_NOMEM, "petsc: out of memory");
  if ((st = frond__petsc_agree(s->comm, st, &e)) < 0) goto done;
  int code = MPI_Allgather(&mine, 1, MPI_LONG_LONG, counts, 1, MPI_LONG_LONG, s->comm);
  if (code != MPI_SUCCESS) {
    st = frond__petsc_mpi_fail(&e, code, "gathering counts");
    goto done;
  }
  long long total = 0;
  for (int r = 0; r < s->size; r++) {
    if (counts[r] < 0 || counts[r] > INT_MAX || total > (long long)INT_MAX - counts[r]) {
      /* every rank sees the same counts: the same verdict everywhere */
      st = frond__fail(&e, FROND_ERR_RANGE,
                       "petsc: allgather of %lld values from rank %d exceeds MPI's int counts",
                       counts[r], r);
      goto done;
    }
    rc[r] = (int)counts[r];
    displ[r] = (int)total;
    total += counts[r];
  }
  const void *send = local && local == all + displ[s->rank] ? MPI_IN_PLACE : (const void *)local;
  code = MPI_Allgatherv(send, (int)count, MPI_DOUBLE, all, rc, displ, MPI_DOUBLE, s->comm);
  if (code != MPI_SUCCESS) st = frond__petsc_mpi_fail(&e, code, "gathering values");
done:
  free(counts);
  free(rc);
  free(displ);
  if (st < 0) return frond__fail(err, st, "%s", e.message);
  return FROND_OK;
}

static const frond_solver petsc_backend = {
  .name = "petsc",
  .description = "Krylov methods over MPI (PETSc KSP): GMRES with restricted additive Schwarz "
                 "(LU blocks) for dense and indefinite sparse systems, CG with GAMG for SPD "
                 "sparse ones",
  .flags = FROND_SOLVER_DENSE | FROND_SOLVER_SPARSE | FROND_SOLVER_ROWS |
           FROND_SOLVER_DISTRIBUTED | FROND_SOLVER_ITERATIVE | FROND_SOLVER_REFACTOR,
  .analyze = pt_analyze,
  .numeric = pt_numeric,
  .solve = pt_solve,
  .info = pt_info,
  .destroy = pt_destroy,
  .comm = pt_comm,
  .allgather = pt_allgather,
};

const frond_solver *frond__petsc_backend(void) { return &petsc_backend; }
