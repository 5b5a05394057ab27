/* The petsc solver's back end: Krylov methods over MPI (PETSc KSP), built as
 * the module frond-petsc.so that petsc_loader.c loads on first use, or
 * linked into a static libfrond (FROND_PETSC_LINKED).
 *
 * Distribution.  When the matrix gives positions (generated rows: sites
 * first, polynomial coefficients after them), the unknowns are renumbered
 * by recursive coordinate bisection and the unpositioned ones put last, so
 * that every contiguous range of the new numbering is a compact region.
 * Ranks own contiguous ranges (PetscSplitOwnership) and ask the row
 * callbacks for their own rows only: no rank ever holds the whole matrix.
 * Dense and CSC input, which every rank holds whole, is taken row-wise too.
 *
 * Dense systems (global RBFs) go into MATDENSE, solved by GMRES with
 * restricted additive Schwarz (PCASM) as PetRBF does: subdomains of about
 * `block` neighbouring sites, each grown by the `overlap` sites nearest to
 * it, LU on each dense block.  PCASM works on dense matrices in PETSc 3.18
 * (MatCreateSubMatrices_MPIDense) but for one case: with exactly one
 * subdomain on every rank, PCSetUp_ASM sets MAT_SUBMAT_SINGLEIS, which the
 * dense types reject ("unknown option").  Then rank 0 gets a second copy of
 * its subdomain that contributes nothing (an empty restricted part).
 * Sparse systems go into MATAIJ with exact preallocation: CG with GAMG when
 * the matrix is known SPD, else GMRES with the same Schwarz blocks (GAMG
 * cannot take the zero diagonal block of the polynomial side conditions).
 * Every polynomial row joins every subdomain, so that each local block is a
 * small augmented system of its own and nonsingular; one subdomain owns it.
 *
 * PETSc's runtime.  If the host has not initialized PETSc, the back end
 * does (with its signal handler off) and finalizes it at exit, or at the
 * start of the host's MPI_Finalize when the host started MPI itself (an
 * attribute on MPI_COMM_SELF: the hook the MPI standard gives libraries);
 * a host's PETSc is used and never finalized.  Whether frond started PETSc
 * is this module's only process-wide state, set once under pthread_once.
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
 * Errors.  PETSc's default error handler prints; every entry point pushes
 * PetscReturnErrorHandler and turns a PetscErrorCode into a frond status
 * with PETSc's own message.  Every call here but info and comm is
 * collective on the factorization's communicator (destroy too); a failure
 * on one rank is agreed on by all (the first failing rank's status and
 * message), so that no rank is left waiting in a collective call.
 *
 * Threads: PETSc is not thread-safe (its error-handler stack, logging and
 * object registry are process-wide).  A factorization must be used from
 * one thread, and two threads must not call into this back end at once. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <petscksp.h>

#include "../core/internal.h"
#include "../neighbor/grid.h"
#include "solver_impl.h"

#define PT_RTOL 1e-10
#define PT_ATOL 1e-50
#define PT_MAX_IT 10000
#define PT_RESTART 200
#define PT_OVERLAP 64
#define PT_BLOCK 1000
#define PT_PREFIX "frond_"

/* ---- PETSc's runtime ------------------------------------------------------------------- */

static pthread_once_t runtime_once = PTHREAD_ONCE_INIT;
static PetscErrorCode runtime_error;    /* PetscInitialize's failure, when frond called it */
static int runtime_was_finalized;       /* PETSc had been finalized before frond's first use */
static int runtime_ours, runtime_done;  /* frond started PETSc; and has finalized it */

static void runtime_stop(void)
{
  if (!runtime_ours || runtime_done) return;
  runtime_done = 1;
  PetscBool up = PETSC_FALSE;
  int mpi_gone = 0;
  if (PetscInitialized(&up) || !up) return;
  /* the host finalized MPI without frond's hook: PETSc cannot shut down cleanly */
  if (MPI_Finalized(&mpi_gone) != MPI_SUCCESS || mpi_gone) return;
  PetscPushErrorHandler(PetscReturnErrorHandler, NULL);
  (void)PetscFinalize();
}

/* MPI_Finalize deletes MPI_COMM_SELF's attributes first, while MPI still works. */
static int self_delete(MPI_Comm comm, int keyval, void *value, void *extra)
{
  (void)comm;
  (void)keyval;
  (void)value;
  (void)extra;
  runtime_stop();
  return MPI_SUCCESS;
}

/* PETSc keeps pointers to its arguments: static storage. */
static char runtime_arg0[] = "frond", runtime_arg1[] = "-no_signal_handler";
static char *runtime_argv[] = {runtime_arg0, runtime_arg1, NULL};
static int runtime_argc = 2;

static void runtime_start(void)
{
  PetscBool up = PETSC_FALSE, gone = PETSC_FALSE;
  PetscInitialized(&up);
  if (up) return; /* the host's PETSc: used, never finalized here */
  PetscFinalized(&gone);
  if (gone) {
    runtime_was_finalized = 1;
    return;
  }
  int mpi_up = 0;
  MPI_Initialized(&mpi_up);
  char **argv = runtime_argv;
  /* PetscInitialize reads PETSC_OPTIONS itself; the argument turns the signal handler off */
  PetscErrorCode ierr = PetscInitialize(&runtime_argc, &argv, NULL, NULL);
  if (ierr) {
    runtime_error = ierr;
    return;
  }
  runtime_ours = 1;
  if (mpi_up) {
    int key;
    if (MPI_Comm_create_keyval(MPI_COMM_NULL_COPY_FN, self_delete, &key, NULL) == MPI_SUCCESS) {
      MPI_Comm_set_attr(MPI_COMM_SELF, key, NULL);
      MPI_Comm_free_keyval(&key);
    }
  }
  atexit(runtime_stop);
}

static frond_status runtime(frond_error *err)
{
  pthread_once(&runtime_once, runtime_start);
  if (runtime_error)
    return frond__fail(err, FROND_ERR_UNSUPPORTED, "petsc: PetscInitialize failed (PETSc error %d)",
                       (int)runtime_error);
  PetscBool up = PETSC_FALSE;
  PetscInitialized(&up);
  if (runtime_was_finalized || !up)
    return frond__fail(err, FROND_ERR_STATE,
                       "petsc: PETSc has been finalized in this process and cannot start again");
  return FROND_OK;
}

static MPI_Comm base_comm(const frond_solver_options *o)
{
  return o && o->comm_set ? MPI_Comm_f2c(o->comm_f) : PETSC_COMM_WORLD;
}

/* ---- errors ---------------------------------------------------------------------------- */

static frond_status petsc_fail(frond_error *e, PetscErrorCode ierr, const char *what)
{
  const char *text = NULL;
  char *specific = NULL;
  PetscErrorMessage(ierr, &text, &specific);
  char msg[400];
  snprintf(msg, sizeof msg, "%s", specific && *specific ? specific : "error");
  for (size_t len = strlen(msg); len > 0 && (msg[len - 1] == '\n' || msg[len - 1] == ' ');)
    msg[--len] = '\0';
  frond_status code = FROND_ERR_INVALID;
  switch (ierr) {
  case PETSC_ERR_MEM: code = FROND_ERR_NOMEM; break;
  case PETSC_ERR_MAT_LU_ZRPVT:
  case PETSC_ERR_MAT_CH_ZRPVT: code = FROND_ERR_SINGULAR; break;
  case PETSC_ERR_ARG_UNKNOWN_TYPE: code = FROND_ERR_UNKNOWN_NAME; break;
  default: break;
  }
  return frond__fail(e, code, "petsc: %s: %s (%s)", what, msg, text ? text : "PETSc error");
}

static frond_status mpi_fail(frond_error *e, int rc, const char *what)
{
  char text[MPI_MAX_ERROR_STRING] = "";
  int len = 0;
  if (MPI_Error_string(rc, text, &len) != MPI_SUCCESS) snprintf(text, sizeof text, "code %d", rc);
  return frond__fail(e, FROND_ERR_INVALID, "petsc: %s: MPI error: %s", what, text);
}

/* Collective: the first (lowest) rank's error, with its message, on every
 * rank; a status >= 0 when no rank failed. */
static frond_status agree(MPI_Comm comm, frond_status st, frond_error *e)
{
  int size = 1;
  MPI_Comm_size(comm, &size);
  if (size == 1) return st;
  struct {
    int st, rank;
  } in, out;
  MPI_Comm_rank(comm, &in.rank);
  in.st = st < 0 ? (int)st : 0;
  int rc = MPI_Allreduce(&in, &out, 1, MPI_2INT, MPI_MINLOC, comm);
  if (rc != MPI_SUCCESS) return mpi_fail(e, rc, "agreeing on a status");
  if (out.st >= 0) return st;
  rc = MPI_Bcast(e->message, FROND_MESSAGE_MAX, MPI_CHAR, out.rank, comm);
  if (rc != MPI_SUCCESS) return mpi_fail(e, rc, "sharing an error");
  e->message[FROND_MESSAGE_MAX - 1] = '\0';
  e->code = (frond_status)out.st;
  /* name the rank when not every rank failed */
  int worst = in.st, best = 0;
  if ((rc = MPI_Allreduce(&worst, &best, 1, MPI_INT, MPI_MAX, comm)) != MPI_SUCCESS)
    return mpi_fail(e, rc, "agreeing on a status");
  size_t len = strlen(e->message);
  if (best >= 0 && len + 16 < FROND_MESSAGE_MAX)
    snprintf(e->message + len, FROND_MESSAGE_MAX - len, " [rank %d]", out.rank);
  return (frond_status)out.st;
}

/* ---- the state ----------------------------------------------------------------------- */

typedef struct petsc_state {
  MPI_Comm comm; /* a duplicate of the caller's, for the factorization's lifetime */
  int rank, size;
  PetscInt N, nloc, rstart, rend;
  PetscInt npos;          /* positioned unknowns (the first npos of the new numbering) */
  PetscInt *perm, *iperm; /* new -> old and old -> new; NULL: the identity */
  int dense, spd;
  frond_index *ptr;       /* sparse: the analysed local row pattern (nloc + 1 offsets) */
  frond_index nnz;        /* global stored entries */
  PetscOptions options;
  char prefix[32];
  Mat A;
  KSP ksp;
  Vec b, x, r, xall;
  VecScatter toall;
  int sub_natural;        /* sub-LU in the natural order: polynomial rows last */
  int extra_blocks;       /* this rank's copies for the SINGLEIS workaround */
  int overlap;            /* the overlap given to the subdomains (sites), -1 none */
  int graph_overlap;      /* PETSc grows the subdomains by one level of the graph */
  double rtol;
  int iterations;
  double residual;
  char method[96];
} petsc_state;

/* old index of local row k */
static PetscInt old_row(const petsc_state *s, PetscInt k)
{
  return s->perm ? s->perm[s->rstart + k] : s->rstart + k;
}

/* ---- the spatial renumbering ------------------------------------------------------- */

static int rcb_less(const double *xy, int axis, PetscInt a, PetscInt b)
{
  double ka = xy[2 * (frond_index)a + axis], kb = xy[2 * (frond_index)b + axis];
  return ka < kb || (ka == kb && a < b);
}

#define RCB_SWAP(p, q)                                                                            \
  do {                                                                                            \
    PetscInt t_ = (p);                                                                            \
    (p) = (q);                                                                                    \
    (q) = t_;                                                                                     \
  } while (0)

/* Reorder v[0..n) so that v[k] is the k-th smallest along axis, smaller
 * ones before it and larger after (Hoare's selection, median of three). */
static void rcb_select(const double *xy, int axis, PetscInt *v, PetscInt n, PetscInt k)
{
  PetscInt l = 0, ir = n - 1;
  for (;;) {
    if (ir <= l + 1) {
      if (ir == l + 1 && rcb_less(xy, axis, v[ir], v[l])) RCB_SWAP(v[l], v[ir]);
      return;
    }
    PetscInt mid = l + (ir - l) / 2;
    RCB_SWAP(v[mid], v[l + 1]);
    if (rcb_less(xy, axis, v[ir], v[l])) RCB_SWAP(v[l], v[ir]);
    if (rcb_less(xy, axis, v[ir], v[l + 1])) RCB_SWAP(v[l + 1], v[ir]);
    if (rcb_less(xy, axis, v[l + 1], v[l])) RCB_SWAP(v[l], v[l + 1]);
    PetscInt i = l + 1, j = ir, piv = v[l + 1];
    for (;;) {
      do i++;
      while (rcb_less(xy, axis, v[i], piv));
      do j--;
      while (rcb_less(xy, axis, piv, v[j]));
      if (j < i) break;
      RCB_SWAP(v[i], v[j]);
    }
    v[l + 1] = v[j];
    v[j] = piv;
    if (j >= k) ir = j - 1;
    if (j <= k) l = i;
  }
}

/* Halve along the wider extent, recursively: every contiguous range of the
 * result is a compact set of sites. */
static void rcb(const double *xy, PetscInt *v, PetscInt n)
{
  while (n > 2) {
    double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
    for (PetscInt i = 0; i < n; i++) {
      double x = xy[2 * (frond_index)v[i]], y = xy[2 * (frond_index)v[i] + 1];
      x0 = fmin(x0, x);
      x1 = fmax(x1, x);
      y0 = fmin(y0, y);
      y1 = fmax(y1, y);
    }
    int axis = x1 - x0 >= y1 - y0 ? 0 : 1;
    PetscInt h = n / 2;
    rcb_select(xy, axis, v, n, h);
    rcb(xy, v, h);
    v += h;
    n -= h;
  }
}

/* ---- subdomains ------------------------------------------------------------------------ */

typedef struct cand {
  double d2;
  PetscInt j;
} cand;

static int cand_cmp(const void *a, const void *b)
{
  const cand *p = a, *q = b;
  if (p->d2 != q->d2) return p->d2 < q->d2 ? -1 : 1;
  return (p->j > q->j) - (p->j < q->j);
}

/* The k positioned sites nearest to the core (new indices c0..c1-1) outside
 * it, by distance to the nearest core site, into out (new indices).  Every
 * site within delta of the core lies within delta of the core's bounding
 * box, so a disc query around the box finds them; delta doubles until k
 * sites are found. */
static frond_status grow(const petsc_state *s, const double *xy, const frond__grid *all,
                         double spacing, double reach, PetscInt c0, PetscInt c1, int k,
                         PetscInt *out, PetscInt *nout, frond_error *e)
{
  *nout = 0;
  PetscInt m = c1 - c0;
  if (k <= 0 || m <= 0) return FROND_OK;
  double *cxy = frond__malloc_array(2 * (frond_index)m, sizeof(double));
  if (!cxy) return frond__fail(e, FROND_ERR_NOMEM, "petsc: out of memory for subdomains");
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (PetscInt c = 0; c < m; c++) {
    frond_index o = s->perm[c0 + c];
    cxy[2 * c] = xy[2 * o];
    cxy[2 * c + 1] = xy[2 * o + 1];
    x0 = fmin(x0, cxy[2 * c]);
    x1 = fmax(x1, cxy[2 * c]);
    y0 = fmin(y0, cxy[2 * c + 1]);
    y1 = fmax(y1, cxy[2 * c + 1]);
  }
  frond__grid *core = NULL;
  frond_status st = frond__grid_create(&core, m, cxy, 0, e);
  if (st < 0) {
    free(cxy);
    return st;
  }
  double cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1);
  double half = 0.5 * hypot(x1 - x0, y1 - y0);
  double delta = spacing * (1.0 + k / (4.0 * sqrt((double)m)));
  frond_index *idx = NULL;
  cand *c = NULL;
  for (;;) {
    double R = half + delta;
    int everything = R >= reach;
    frond_index got = frond__grid_radius(all, cx, cy, R, 0, NULL, NULL);
    free(idx);
    free(c);
    idx = frond__malloc_array(got > 0 ? got : 1, sizeof(frond_index));
    c = frond__malloc_array(got > 0 ? got : 1, sizeof(cand));
    if (!idx || !c) {
      st = frond__fail(e, FROND_ERR_NOMEM, "petsc: out of memory for subdomains");
      break;
    }
    got = frond__grid_radius(all, cx, cy, R, got, idx, NULL);
    PetscInt kept = 0;
    for (frond_index t = 0; t < got; t++) {
      PetscInt jn = s->iperm[idx[t]];
      if (jn >= c0 && jn < c1) continue;
      frond_index near;
      double d2;
      if (frond__grid_knn(core, xy[2 * idx[t]], xy[2 * idx[t] + 1], 1, &near, &d2) < 1) continue;
      if (everything || d2 <= delta * delta) c[kept++] = (cand){d2, jn};
    }
    if (kept >= k || everything) {
      qsort(c, (size_t)kept, sizeof *c, cand_cmp);
      PetscInt take = kept < k ? kept : k;
      for (PetscInt t = 0; t < take; t++) out[t] = c[t].j;
      *nout = take;
      break;
    }
    delta *= 2;
  }
  free(idx);
  free(c);
  frond__grid_destroy(&core);
  free(cxy);
  return st;
}

static int cmp_pint(const void *a, const void *b)
{
  PetscInt p = *(const PetscInt *)a, q = *(const PetscInt *)b;
  return (p > q) - (p < q);
}

/* Sorted, without repeats, into an IS; frees v (malloc's, so PETSc copies:
 * its own allocator may be a tracing one). */
static PetscErrorCode make_is(PetscInt *v, PetscInt n, IS *is)
{
  qsort(v, (size_t)n, sizeof *v, cmp_pint);
  PetscInt m = 0;
  for (PetscInt i = 0; i < n; i++)
    if (m == 0 || v[i] != v[m - 1]) v[m++] = v[i];
  PetscErrorCode ierr = ISCreateGeneral(PETSC_COMM_SELF, m, v, PETSC_COPY_VALUES, is);
  free(v);
  PetscCall(ierr);
  return 0;
}

typedef struct subdomains {
  PetscInt n;
  IS *is, *is_local; /* is NULL: PETSc grows the overlap from the graph */
} subdomains;

static void subdomains_free(subdomains *d)
{
  for (PetscInt i = 0; i < d->n; i++) {
    if (d->is) ISDestroy(&d->is[i]);
    if (d->is_local) ISDestroy(&d->is_local[i]);
  }
  free(d->is);
  free(d->is_local);
  memset(d, 0, sizeof *d);
}

/* One set of cores per rank: `block` consecutive positioned unknowns of
 * this rank's range each (compact, by the renumbering), grown by the
 * nearest sites; the unpositioned unknowns join every subdomain and the
 * last one on their owner rank restricts to them.  Without positions the
 * cores are index ranges, grown by an index window (dense) or by the graph
 * (sparse, PETSc's MatIncreaseOverlap). */
static frond_status build_subdomains(petsc_state *s, const frond_matrix *A,
                                     const frond_solver_options *o, subdomains *d,
                                     frond_error *e)
{
  memset(d, 0, sizeof *d);
  const int block = o->block > 0 ? o->block : PT_BLOCK;
  const int ov = o->overlap == 0 ? PT_OVERLAP : o->overlap < 0 ? 0 : o->overlap;
  const PetscInt N = s->N, npos = s->npos;
  const int positioned = npos > 0;
  const double *xy = positioned ? A->rows->xy : NULL;
  PetscInt pend = positioned ? (s->rend < npos ? s->rend : npos) : s->rend;
  PetscInt ploc = pend > s->rstart ? pend - s->rstart : 0;
  /* the unpositioned rows this rank owns: [u0, rend) */
  PetscInt u0 = positioned ? (s->rstart > npos ? s->rstart : npos) : s->rend;
  if (u0 > s->rend) u0 = s->rend;
  PetscInt nu = positioned ? N - npos : 0;
  frond_status st = FROND_OK;
  frond__grid *grid = NULL;
  double spacing = 0, reach = INFINITY;
  PetscErrorCode ierr = 0;
  s->overlap = ov > 0 ? ov : -1;

  PetscInt ncore = ploc > 0 ? (ploc + block / 2) / block : 0;
  if (ploc > 0 && ncore < 1) ncore = 1;
  /* the dense SINGLEIS workaround (see the top of the file) */
  int extra = 0;
  if (s->dense) {
    int mine = ncore > 0 ? (int)ncore : 1, maxn = 0, sum = 0;
    MPI_Allreduce(&mine, &maxn, 1, MPI_INT, MPI_MAX, s->comm);
    MPI_Allreduce(&mine, &sum, 1, MPI_INT, MPI_SUM, s->comm);
    extra = maxn == 1 && sum == s->size && s->rank == 0;
  }
  d->n = (ncore > 0 ? ncore : 1) + extra;
  s->extra_blocks = extra;
  d->is_local = calloc((size_t)d->n, sizeof(IS));
  int graph = !positioned && !s->dense;
  if (!graph) d->is = calloc((size_t)d->n, sizeof(IS));
  if (!d->is_local || (!graph && !d->is)) {
    st = frond__fail(e, FROND_ERR_NOMEM, "petsc: out of memory for subdomains");
    goto fail;
  }
  if (positioned && ncore > 0 && ov > 0) {
    if ((st = frond__grid_create(&grid, npos, xy, 0, e)) < 0) goto fail;
    double b[4];
    frond__bbox(npos, xy, b);
    double w = b[1] - b[0], h = b[3] - b[2];
    spacing = w > 0 && h > 0 ? sqrt(w * h / (double)npos) : fmax(w, h) / (double)npos;
    if (!(spacing > 0)) spacing = 1;
    reach = hypot(w, h) + spacing; /* a disc this wide around any core covers every site */
  }
  for (PetscInt t = 0; t < d->n; t++) {
    PetscInt k = t < d->n - extra ? t : 0; /* the extra copies subdomain 0 */
    PetscInt c0, c1;
    if (ncore == 0) { /* no positioned rows here (tiny systems): the whole matrix */
      c0 = 0;
      c1 = N;
    } else {
      c0 = s->rstart + (PetscInt)((frond_index)ploc * k / ncore);
      c1 = s->rstart + (PetscInt)((frond_index)ploc * (k + 1) / ncore);
    }
    PetscInt cap = (c1 - c0) + (ov > 0 ? ov : 0) + nu;
    PetscInt *v = frond__malloc_array(cap > 0 ? cap : 1, sizeof(PetscInt));
    if (!v) {
      st = frond__fail(e, FROND_ERR_NOMEM, "petsc: out of memory for subdomains");
      goto fail;
    }
    PetscInt m = 0;
    for (PetscInt i = c0; i < c1; i++) v[m++] = i;
    if (ncore > 0 && ov > 0) {
      PetscInt got = 0;
      if (positioned) {
        st = grow(s, xy, grid, spacing, reach, c0, c1, ov, v + m, &got, e);
        if (st < 0) {
          free(v);
          goto fail;
        }
      } else if (s->dense) { /* half the window on either side */
        PetscInt lo = c0 - ov / 2 < 0 ? 0 : c0 - ov / 2, hi = c1 + (ov - ov / 2);
        if (hi > N) hi = N;
        for (PetscInt i = lo; i < c0; i++) v[m + got++] = i;
        for (PetscInt i = c1; i < hi; i++) v[m + got++] = i;
      }
      m += got;
    }
    if (ncore > 0)
      for (PetscInt i = npos; positioned && i < N; i++) v[m++] = i;
    /* the restricted part: the core, the owned unpositioned rows on the last
     * subdomain, nothing for the extra copy */
    PetscInt lcap = t < d->n - extra ? (c1 - c0) + (s->rend - u0) : 0;
    PetscInt *lv = frond__malloc_array(lcap > 0 ? lcap : 1, sizeof(PetscInt));
    if (!lv) {
      free(v);
      st = frond__fail(e, FROND_ERR_NOMEM, "petsc: out of memory for subdomains");
      goto fail;
    }
    PetscInt lm = 0;
    if (t < d->n - extra) {
      if (ncore == 0) {
        for (PetscInt i = s->rstart; i < s->rend; i++) lv[lm++] = i;
      } else {
        for (PetscInt i = c0; i < c1; i++) lv[lm++] = i;
        if (t == d->n - extra - 1)
          for (PetscInt i = u0; i < s->rend; i++) lv[lm++] = i;
      }
    }
    if (graph) {
      free(v);
    } else if ((ierr = make_is(v, m, &d->is[t]))) {
      free(lv);
      st = petsc_fail(e, ierr, "making a subdomain");
      goto fail;
    }
    if ((ierr = make_is(lv, lm, &d->is_local[t]))) {
      st = petsc_fail(e, ierr, "making a subdomain");
      goto fail;
    }
  }
  frond__grid_destroy(&grid);
  return FROND_OK;
fail:
  frond__grid_destroy(&grid);
  subdomains_free(d);
  return st;
}

/* ---- local rows ---------------------------------------------------------------------- */

typedef struct local_rows {
  frond_index *ptr; /* nloc + 1 */
  PetscInt *cols;   /* new numbering */
  double *vals;
} local_rows;

static void local_rows_free(local_rows *L)
{
  free(L->ptr);
  free(L->cols);
  free(L->vals);
  memset(L, 0, sizeof *L);
}

/* The stored entries of this rank's rows, from CSC (scanned whole: every
 * rank holds it) or from the sparse row callbacks (asked for these rows
 * only). */
static frond_status get_local_rows(const petsc_state *s, const frond_matrix *A, local_rows *L,
                                   frond_error *e)
{
  memset(L, 0, sizeof *L);
  const PetscInt nloc = s->nloc, N = s->N;
  frond_status st = FROND_OK;
  frond_index *fcols = NULL, *oldrows = NULL;
  L->ptr = frond__calloc_array((frond_index)nloc + 1, sizeof(frond_index));
  if (!L->ptr) goto nomem;
  if (A->format == FROND_MATRIX_CSC) {
    for (frond_index j = 0; j < N; j++)
      for (frond_index p = A->colptr[j]; p < A->colptr[j + 1]; p++) {
        frond_index i = A->rowind[p];
        if (i >= s->rstart && i < s->rend) L->ptr[i - s->rstart + 1]++;
      }
  } else {
    oldrows = frond__malloc_array(nloc > 0 ? nloc : 1, sizeof(frond_index));
    if (!oldrows) goto nomem;
    for (PetscInt k = 0; k < nloc; k++) oldrows[k] = old_row(s, k);
    if (nloc > 0 && (st = A->rows->sparse_count(A->rows->ctx, nloc, oldrows, L->ptr + 1)) < 0) {
      st = frond__fail(e, st, "petsc: the row callback failed to count row entries");
      goto fail;
    }
    for (PetscInt k = 0; k < nloc; k++)
      if (L->ptr[k + 1] < 0 || L->ptr[k + 1] > N) {
        st = frond__fail(e, FROND_ERR_INVALID, "petsc: row %lld has %lld entries",
                         (long long)oldrows[k], (long long)L->ptr[k + 1]);
        goto fail;
      }
  }
  for (PetscInt k = 0; k < nloc; k++) L->ptr[k + 1] += L->ptr[k];
  frond_index nnz = L->ptr[nloc];
  if (nnz > PETSC_MAX_INT) {
    st = frond__fail(e, FROND_ERR_RANGE,
                     "petsc: %lld local entries exceed PETSc's 32-bit index; use more ranks",
                     (long long)nnz);
    goto fail;
  }
  L->cols = frond__malloc_array(nnz > 0 ? nnz : 1, sizeof(PetscInt));
  L->vals = frond__malloc_array(nnz > 0 ? nnz : 1, sizeof(double));
  if (!L->cols || !L->vals) goto nomem;
  if (A->format == FROND_MATRIX_CSC) {
    frond_index *next = frond__malloc_array(nloc > 0 ? nloc : 1, sizeof(frond_index));
    if (!next) goto nomem;
    memcpy(next, L->ptr, sizeof(frond_index) * (size_t)nloc);
    for (frond_index j = 0; j < N; j++)
      for (frond_index p = A->colptr[j]; p < A->colptr[j + 1]; p++) {
        frond_index i = A->rowind[p];
        if (i < s->rstart || i >= s->rend) continue;
        frond_index q = next[i - s->rstart]++;
        L->cols[q] = (PetscInt)j;
        L->vals[q] = A->values[p];
      }
    free(next);
  } else {
    fcols = frond__malloc_array(nnz > 0 ? nnz : 1, sizeof(frond_index));
    if (!fcols) goto nomem;
    if (nloc > 0 &&
        (st = A->rows->sparse_fill(A->rows->ctx, nloc, oldrows, L->ptr, fcols, L->vals)) < 0) {
      st = frond__fail(e, st, "petsc: the row callback failed to fill rows");
      goto fail;
    }
    for (frond_index p = 0; p < nnz; p++) {
      if (fcols[p] < 0 || fcols[p] >= N) {
        st = frond__fail(e, FROND_ERR_INVALID, "petsc: the row callback gave column %lld of %lld",
                         (long long)fcols[p], (long long)N);
        goto fail;
      }
      L->cols[p] = s->iperm ? s->iperm[fcols[p]] : (PetscInt)fcols[p];
    }
  }
  for (frond_index p = 0; p < nnz; p++)
    if (!isfinite(L->vals[p])) {
      st = frond__fail(e, FROND_ERR_INVALID, "petsc: the matrix has a non-finite entry");
      goto fail;
    }
  free(fcols);
  free(oldrows);
  return FROND_OK;
nomem:
  st = frond__fail(e, FROND_ERR_NOMEM, "petsc: out of memory for the local rows");
fail:
  free(fcols);
  free(oldrows);
  local_rows_free(L);
  return st;
}

/* ---- values into the Mat ----------------------------------------------------------- */

static frond_status fill_dense(petsc_state *s, const frond_matrix *A, frond_error *e)
{
  PetscScalar *a = NULL;
  PetscInt lda = 0;
  PetscErrorCode ierr;
  frond_status st = FROND_OK;
  const PetscInt nloc = s->nloc, N = s->N;
  if ((ierr = MatDenseGetArrayWrite(s->A, &a)) || (ierr = MatDenseGetLDA(s->A, &lda)))
    return petsc_fail(e, ierr, "getting the dense storage");
  int bad = 0;
  if (A->format == FROND_MATRIX_DENSE) { /* no positions: the identity numbering */
    for (PetscInt j = 0; j < N; j++) {
      const double *col = A->a + (frond_index)j * A->lda + s->rstart;
      double *dst = a + (frond_index)j * lda;
      for (PetscInt k = 0; k < nloc; k++) {
        dst[k] = col[k];
        bad |= !isfinite(col[k]);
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
        for (PetscInt k = 0; k < m; k++) rows[k] = old_row(s, r0 + k);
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
    st = petsc_fail(e, ierr, "restoring the dense storage");
  if (bad && st >= 0) st = frond__fail(e, FROND_ERR_INVALID, "petsc: the matrix has a non-finite entry");
  return st;
}

static frond_status fill_sparse(petsc_state *s, const frond_matrix *A, frond_error *e)
{
  local_rows L;
  frond_status st = get_local_rows(s, A, &L, e);
  if (st < 0) return st;
  for (PetscInt k = 0; k <= s->nloc; k++)
    if (L.ptr[k] != s->ptr[k]) {
      local_rows_free(&L);
      return frond__fail(e, FROND_ERR_INVALID,
                         "petsc: row %lld has another pattern than the analysed one",
                         (long long)old_row(s, k > 0 ? k - 1 : 0));
    }
  for (PetscInt k = 0; k < s->nloc; k++) {
    PetscInt row = s->rstart + k, cnt = (PetscInt)(L.ptr[k + 1] - L.ptr[k]);
    PetscErrorCode ierr =
      MatSetValues(s->A, 1, &row, cnt, L.cols + L.ptr[k], L.vals + L.ptr[k], INSERT_VALUES);
    if (ierr) {
      st = petsc_fail(e, ierr, "setting a row (does the pattern differ from the analysed one?)");
      break;
    }
  }
  local_rows_free(&L);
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

static PetscErrorCode create_mat(petsc_state *s, const local_rows *L)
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
  const char *ksp_type = o->ksp_type[0] ? o->ksp_type : !s->dense && s->spd ? KSPCG : KSPGMRES;
  const char *pc_type = o->pc_type[0] ? o->pc_type : !s->dense && s->spd ? PCGAMG : PCASM;
  PetscCall(KSPSetType(s->ksp, ksp_type));
  PetscCall(KSPGMRESSetRestart(s->ksp, o->restart > 0 ? o->restart : PT_RESTART));
  PetscCall(KSPSetTolerances(s->ksp, o->rtol > 0 ? o->rtol : PT_RTOL,
                             o->atol > 0 ? o->atol : PT_ATOL, PETSC_DEFAULT,
                             o->max_it > 0 ? o->max_it : PT_MAX_IT));
  PetscCall(KSPGetPC(s->ksp, &pc));
  PetscCall(PCSetType(pc, pc_type));
  PetscCall(PCASMSetType(pc, PC_ASM_RESTRICT));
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
  if (ierr) return petsc_fail(e, ierr, "configuring the preconditioner");
  if (!is_asm || own_blocks) {
    s->overlap = -1;
    return FROND_OK;
  }
  subdomains d;
  frond_status local = build_subdomains(s, A, o, &d, e), st = agree(s->comm, local, e);
  if (st < 0) {
    if (local >= 0) subdomains_free(&d);
    return st;
  }
  if (!d.is && !own_overlap) { /* graph overlap: one level when any is wanted */
    ierr = PCASMSetOverlap(pc, s->overlap > 0 ? 1 : 0);
    s->graph_overlap = s->overlap > 0;
    s->overlap = -1;
  }
  if (!ierr) ierr = PCASMSetLocalSubdomains(pc, d.n, d.is, d.is_local);
  subdomains_free(&d);
  if (ierr) return petsc_fail(e, ierr, "setting the Schwarz subdomains");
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
  free(s->ptr);
  free(s);
}

static frond_status analyze_body(petsc_state *s, const frond_matrix *A,
                                 const frond_solver_options *o, frond_error *e)
{
  frond_status st = FROND_OK;
  PetscErrorCode ierr;
  int rc = MPI_Comm_dup(base_comm(o), &s->comm);
  if (rc != MPI_SUCCESS) {
    s->comm = MPI_COMM_NULL;
    return mpi_fail(e, rc, "duplicating the communicator");
  }
  MPI_Comm_set_errhandler(s->comm, MPI_ERRORS_RETURN);
  MPI_Comm_rank(s->comm, &s->rank);
  MPI_Comm_size(s->comm, &s->size);

  /* every rank must pass the same system */
  long long n[2] = {(long long)A->n, -(long long)A->n}, ext[2];
  if ((rc = MPI_Allreduce(n, ext, 2, MPI_LONG_LONG, MPI_MAX, s->comm)) != MPI_SUCCESS)
    return mpi_fail(e, rc, "comparing the order");
  if (ext[0] != -ext[1])
    return frond__fail(e, FROND_ERR_INVALID, "petsc: the ranks pass matrices of different orders");
  if (A->n > PETSC_MAX_INT)
    return frond__fail(e, FROND_ERR_RANGE,
                       "petsc: order %lld exceeds this PETSc's 32-bit index type", (long long)A->n);
  s->N = (PetscInt)A->n;
  s->dense = A->format == FROND_MATRIX_DENSE || (A->format == FROND_MATRIX_ROWS && A->rows->dense);
  s->spd = A->positive_definite && A->symmetric;

  /* the spatial renumbering */
  const frond_matrix_rows *R = A->format == FROND_MATRIX_ROWS ? A->rows : NULL;
  if (R && R->xy && R->npositioned > 1) {
    s->npos = R->npositioned > s->N ? s->N : (PetscInt)R->npositioned;
    s->perm = frond__malloc_array(s->N, sizeof(PetscInt));
    s->iperm = frond__malloc_array(s->N, sizeof(PetscInt));
    if (s->perm && s->iperm) {
      for (PetscInt i = 0; i < s->N; i++) s->perm[i] = i;
      rcb(R->xy, s->perm, s->npos);
      for (PetscInt i = 0; i < s->N; i++) s->iperm[s->perm[i]] = i;
    } else {
      st = frond__fail(e, FROND_ERR_NOMEM, "petsc: out of memory for the renumbering");
    }
  }
  if ((st = agree(s->comm, st, e)) < 0) return st;

  s->nloc = PETSC_DECIDE;
  PetscInt Nd = s->N;
  if ((ierr = PetscSplitOwnership(s->comm, &s->nloc, &Nd)))
    return petsc_fail(e, ierr, "splitting the rows");
  if ((rc = MPI_Scan(&s->nloc, &s->rend, 1, MPIU_INT, MPI_SUM, s->comm)) != MPI_SUCCESS)
    return mpi_fail(e, rc, "computing the row ranges");
  s->rstart = s->rend - s->nloc;
  if (s->dense && (frond_index)s->nloc * s->N > PETSC_MAX_INT)
    st = frond__fail(e, FROND_ERR_RANGE,
                     "petsc: %lld local dense entries exceed PETSc's 32-bit index; use more ranks",
                     (long long)s->nloc * s->N);
  if ((st = agree(s->comm, st, e)) < 0) return st;

  snprintf(s->prefix, sizeof s->prefix, "%s", o->prefix[0] ? o->prefix : PT_PREFIX);
  if ((ierr = options_create(s, o))) return petsc_fail(e, ierr, "reading the options");

  local_rows L;
  memset(&L, 0, sizeof L);
  if (!s->dense) st = get_local_rows(s, A, &L, e);
  if ((st = agree(s->comm, st, e)) < 0) {
    local_rows_free(&L);
    return st;
  }
  long long lnnz = s->dense ? 0 : (long long)L.ptr[s->nloc], gnnz = 0;
  MPI_Allreduce(&lnnz, &gnnz, 1, MPI_LONG_LONG, MPI_SUM, s->comm);
  s->nnz = s->dense ? (frond_index)s->N * s->N : (frond_index)gnnz;
  ierr = create_mat(s, &L);
  s->ptr = L.ptr; /* the pattern numeric() must match */
  L.ptr = NULL;
  local_rows_free(&L);
  if (ierr) return petsc_fail(e, ierr, "creating the matrix");

  if ((ierr = create_ksp(s, o))) return petsc_fail(e, ierr, "setting up the Krylov solver");
  if ((st = setup_asm(s, A, o, e)) < 0) return st;
  s->residual = NAN;
  return FROND_OK;
}

static frond_status pt_analyze(void **state, const frond_matrix *A,
                               const frond_solver_options *opts, frond_error *err)
{
  frond_status st = runtime(err);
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
    mine = (int)n - s->extra_blocks; /* the workaround's copy is not a block of its own */
    MPI_Allreduce(&mine, &all, 1, MPI_INT, MPI_SUM, s->comm);
    if (s->graph_overlap)
      snprintf(extra, sizeof extra, " (%d block%s, graph overlap 1)", all, all == 1 ? "" : "s");
    else if (s->overlap > 0)
      snprintf(extra, sizeof extra, " (%d block%s, overlap %d)", all, all == 1 ? "" : "s",
               s->overlap);
    else
      snprintf(extra, sizeof extra, " (%d block%s)", all, all == 1 ? "" : "s");
  }
  snprintf(s->method, sizeof s->method, "PETSc ksp %s, pc %s%s, %d rank%s", kt ? kt : "?",
           pt ? pt : "?", extra, s->size, s->size == 1 ? "" : "s");
}

static frond_status numeric_body(petsc_state *s, const frond_matrix *A, frond_error *e)
{
  PetscErrorCode ierr;
  frond_status st = s->dense ? fill_dense(s, A, e) : fill_sparse(s, A, e);
  if ((st = agree(s->comm, st, e)) < 0) return st;
  ierr = MatAssemblyBegin(s->A, MAT_FINAL_ASSEMBLY);
  if (!ierr) ierr = MatAssemblyEnd(s->A, MAT_FINAL_ASSEMBLY);
  if (!ierr) ierr = MatSetOption(s->A, MAT_SYMMETRIC, A->symmetric ? PETSC_TRUE : PETSC_FALSE);
  if (!ierr)
    ierr = MatSetOption(s->A, MAT_SPD, s->spd && A->positive_definite ? PETSC_TRUE : PETSC_FALSE);
  if (ierr) return petsc_fail(e, ierr, "assembling the matrix");
  if ((ierr = KSPSetOperators(s->ksp, s->A, s->A))) return petsc_fail(e, ierr, "setting operators");
  ierr = KSPSetUp(s->ksp);
  if (ierr) st = petsc_fail(e, ierr, "setting up the preconditioner");
  if ((st = agree(s->comm, st, e)) < 0) return st;
  PC pc;
  if ((ierr = KSPGetPC(s->ksp, &pc)) || (ierr = adopt_pc(s, pc, 0)))
    st = petsc_fail(e, ierr, "configuring the nested solvers");
  if ((st = agree(s->comm, st, e)) < 0) return st;
  /* the block factorizations are local: a zero pivot shows on one rank.
   * PCASM never clears a block's failure: a refactorization must. */
  ierr = PCSetFailedReason(pc, PC_NOERROR);
  if (!ierr) ierr = KSPSetUpOnBlocks(s->ksp);
  if (ierr) {
    st = petsc_fail(e, ierr, "factoring the preconditioner's blocks");
  } else {
    char why[128];
    int failed = 0;
    if ((ierr = pc_failure(s, why, sizeof why, &failed)))
      st = petsc_fail(e, ierr, "checking the preconditioner");
    else if (failed)
      st = frond__fail(e, FROND_ERR_SINGULAR, "petsc: the preconditioner failed: %s", why);
  }
  if ((st = agree(s->comm, st, e)) < 0) return st;
  describe(s);
  s->iterations = 0;
  s->residual = NAN;
  return FROND_OK;
}

static frond_status pt_numeric(void *state, const frond_matrix *A, frond_error *err)
{
  petsc_state *s = state;
  frond_status st = runtime(err);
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
    for (PetscInt k = 0; k < s->nloc; k++) bb[k] = bj[old_row(s, k)];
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
  }
  if (ierr) return petsc_fail(e, ierr, "solving");
  return warn;
}

static frond_status pt_solve(void *state, frond_index nrhs, double *B, frond_index ldb,
                             frond_error *err)
{
  petsc_state *s = state;
  frond_status st = runtime(err);
  if (st < 0) return st;
  frond_error e;
  frond_error_clear(&e);
  PetscPushErrorHandler(PetscReturnErrorHandler, NULL);
  st = solve_body(s, nrhs, B, ldb, &e);
  PetscPopErrorHandler();
  st = agree(s->comm, st, &e);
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
  frond_status st = runtime(err);
  if (st < 0) return st;
  MPI_Comm c = base_comm(opts);
  int rc = MPI_Comm_rank(c, rank);
  if (rc == MPI_SUCCESS) rc = MPI_Comm_size(c, size);
  if (rc != MPI_SUCCESS) return mpi_fail(err, rc, "reading the communicator");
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
  if ((st = agree(s->comm, st, &e)) < 0) goto done;
  int code = MPI_Allgather(&mine, 1, MPI_LONG_LONG, counts, 1, MPI_LONG_LONG, s->comm);
  if (code != MPI_SUCCESS) {
    st = mpi_fail(&e, code, "gathering counts");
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
  if (code != MPI_SUCCESS) st = mpi_fail(&e, code, "gathering values");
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
