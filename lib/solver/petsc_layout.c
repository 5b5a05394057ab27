/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Which unknowns each rank and each Schwarz subdomain of the PETSc back end
 * (petsc.c) get.
 *
 * Distribution.  When the matrix gives positions (generated rows: sites
 * first, polynomial coefficients after them), the unknowns are renumbered
 * by recursive coordinate bisection and the unpositioned ones put last, so
 * that every contiguous range of the new numbering is a compact region.
 * Ranks own contiguous ranges (PetscSplitOwnership) and ask the row
 * callbacks for their own rows only: no rank ever holds the whole matrix.
 * Dense and CSC input, which every rank holds whole, is taken row-wise too.
 *
 * Subdomains.  Restricted additive Schwarz (PCASM) gets subdomains of about
 * `block` neighbouring sites, each grown by the `overlap` sites nearest to
 * it, as PetRBF does.  Every polynomial row joins every subdomain, so that
 * each local block is a small augmented system of its own and nonsingular;
 * one subdomain owns it.  PCASM works on dense matrices in PETSc 3.18
 * (MatCreateSubMatrices_MPIDense) but for one case: with exactly one
 * subdomain on every rank, PCSetUp_ASM sets MAT_SUBMAT_SINGLEIS, which the
 * dense types reject ("unknown option").  Then rank 0 gets a second copy of
 * its subdomain that contributes nothing (an empty restricted part): the
 * SINGLEIS workaround. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../neighbor/grid.h"
#include "petsc_impl.h"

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

/* The positions of the unknowns: the generated rows' own, else the
 * matrix's (any format). */
const double *frond__petsc_positions(const frond_matrix *A, frond_index *npositioned)
{
  const frond_matrix_rows *R = A->format == FROND_MATRIX_ROWS ? A->rows : NULL;
  if (R && R->xy && R->npositioned > 1) {
    *npositioned = R->npositioned;
    return R->xy;
  }
  *npositioned = A->xy ? A->npositioned : 0;
  return A->xy && A->npositioned > 1 ? A->xy : NULL;
}

frond_status frond__petsc_renumber(petsc_state *s, const frond_matrix *A, frond_error *e)
{
  frond_status st = FROND_OK;
  frond_index np = 0;
  const double *pxy = frond__petsc_positions(A, &np);
  if (pxy) {
    s->npos = np > s->N ? s->N : (PetscInt)np;
    s->perm = frond__malloc_array(s->N, sizeof(PetscInt));
    s->iperm = frond__malloc_array(s->N, sizeof(PetscInt));
    if (s->perm && s->iperm) {
      for (PetscInt i = 0; i < s->N; i++) s->perm[i] = i;
      rcb(pxy, s->perm, s->npos);
      for (PetscInt i = 0; i < s->N; i++) s->iperm[s->perm[i]] = i;
    } else {
      st = frond__fail(e, FROND_ERR_NOMEM, "petsc: out of memory for the renumbering");
    }
  }
  return frond__petsc_agree(s->comm, st, e);
}

frond_status frond__petsc_split_rows(petsc_state *s, frond_error *e)
{
  frond_status st = FROND_OK;
  PetscErrorCode ierr;
  int rc;
  s->nloc = PETSC_DECIDE;
  PetscInt Nd = s->N;
  if ((ierr = PetscSplitOwnership(s->comm, &s->nloc, &Nd)))
    return frond__petsc_fail(e, ierr, "splitting the rows");
  if ((rc = MPI_Scan(&s->nloc, &s->rend, 1, MPIU_INT, MPI_SUM, s->comm)) != MPI_SUCCESS)
    return frond__petsc_mpi_fail(e, rc, "computing the row ranges");
  s->rstart = s->rend - s->nloc;
  if (s->dense && (frond_index)s->nloc * s->N > PETSC_MAX_INT)
    st = frond__fail(e, FROND_ERR_RANGE,
                     "petsc: %lld local dense entries exceed PETSc's 32-bit index; use more ranks",
                     (long long)s->nloc * s->N);
  return frond__petsc_agree(s->comm, st, e);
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

void frond__petsc_subdomains_free(petsc_subdomains *d)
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
frond_status frond__petsc_subdomains(petsc_state *s, const frond_matrix *A,
                                     const frond_solver_options *o, petsc_subdomains *d,
                                     frond_error *e)
{
  memset(d, 0, sizeof *d);
  const int block = o->block > 0 ? o->block : PT_BLOCK;
  const int ov = o->overlap == 0 ? PT_OVERLAP : o->overlap < 0 ? 0 : o->overlap;
  const PetscInt N = s->N, npos = s->npos;
  const int positioned = npos > 0;
  frond_index np_unused = 0;
  const double *xy = positioned ? frond__petsc_positions(A, &np_unused) : NULL;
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
      st = frond__petsc_fail(e, ierr, "making a subdomain");
      goto fail;
    }
    if ((ierr = make_is(lv, lm, &d->is_local[t]))) {
      st = frond__petsc_fail(e, ierr, "making a subdomain");
      goto fail;
    }
  }
  frond__grid_destroy(&grid);
  return FROND_OK;
fail:
  frond__grid_destroy(&grid);
  frond__petsc_subdomains_free(d);
  return st;
}

/* ---- local rows ---------------------------------------------------------------------- */

void frond__petsc_local_rows_free(petsc_local_rows *L)
{
  free(L->ptr);
  free(L->cols);
  free(L->vals);
  memset(L, 0, sizeof *L);
}

/* The stored entries of this rank's rows, from CSC (scanned whole: every
 * rank holds it) or from the sparse row callbacks (asked for these rows
 * only), with rows and columns in the new numbering. */
frond_status frond__petsc_local_rows(const petsc_state *s, const frond_matrix *A,
                                     petsc_local_rows *L, frond_error *e)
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
        frond_index i = s->iperm ? s->iperm[A->rowind[p]] : A->rowind[p];
        if (i >= s->rstart && i < s->rend) L->ptr[i - s->rstart + 1]++;
      }
  } else {
    oldrows = frond__malloc_array(nloc > 0 ? nloc : 1, sizeof(frond_index));
    if (!oldrows) goto nomem;
    for (PetscInt k = 0; k < nloc; k++) oldrows[k] = frond__petsc_old_row(s, k);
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
        frond_index i = s->iperm ? s->iperm[A->rowind[p]] : A->rowind[p];
        if (i < s->rstart || i >= s->rend) continue;
        frond_index q = next[i - s->rstart]++;
        L->cols[q] = s->iperm ? s->iperm[j] : (PetscInt)j;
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
  frond__petsc_local_rows_free(L);
  return st;
}
