/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* RBF-FD stencil weights (frond/rbffd.h): the kernel block and the monomials
 * of one stencil in its own frame, a right-hand side per operator, one
 * symmetric indefinite factorization (Bunch-Kaufman) for all of them.
 *
 * The frame is the centre x0 and the largest distance s from x0 to a node:
 * every scaled node lies in the unit disc, the monomials there are at most
 * 1 in size and the polynomial rows of the right-hand side are the monomials'
 * derivatives at the origin (0 or a small factorial).  Working in that frame
 * is what makes the weights invariant to motion and scale (the kernel of a
 * scaled stencil is the same kernel, up to a constant factor that the
 * weights do not see, once c is measured in the same units), and it keeps
 * the condition number a property of the stencil's shape rather than of its
 * size or position.  The scaled weights are those of the scaled operator;
 * a derivative of order q in x is s^-q times the one in the scaled
 * coordinates.
 *
 * Everything a stencil needs lives in frond_rbffd_work, sized once: a
 * thread computes any number of stencils without allocating. */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../basis/basis.h"
#include "../core/blas.h"
#include "../core/internal.h"
#include "frond/rbffd.h"
#include "frond/settings.h"

enum { NOPS = 8 };

/* The operators in bit order: the order in which their weights come out. */
static const struct {
  unsigned bit;
  int order;
  const char *name;
} op_table[NOPS] = {
  {FROND_OP_VALUE, 0, "VALUE"}, {FROND_OP_DX, 1, "DX"},   {FROND_OP_DY, 1, "DY"},
  {FROND_OP_DXX, 2, "DXX"},     {FROND_OP_DXY, 2, "DXY"}, {FROND_OP_DYY, 2, "DYY"},
  {FROND_OP_LAP, 2, "LAP"},     {FROND_OP_DN, 1, "DN"},
};

/* Operators that need phi'/r, and those that need the Hessian's d2mix. */
#define OPS_GRADIENT                                                                            \
  (FROND_OP_DX | FROND_OP_DY | FROND_OP_DN | FROND_OP_DXX | FROND_OP_DXY | FROND_OP_DYY)
#define OPS_HESSIAN (FROND_OP_DXX | FROND_OP_DXY | FROND_OP_DYY)

struct frond_rbffd_work {
  frond_index m_max;
  int degree_max;
  int n_max;   /* m_max + the monomials of degree_max: the largest system */
  int lwork;   /* doubles in work: dsytrf's optimum at n_max, and >= 2 n_max for dsycon */
  double *M;   /* n_max^2: the system (lower triangle), factored in place */
  double *B;   /* n_max * NOPS: the right-hand sides, then the scaled weights */
  double *u;   /* 2 m_max: the nodes in the scaled frame */
  double *t;   /* 4 m_max: squared distances to the centre and kernel terms there */
  double *work;
  int *ipiv;   /* n_max */
  int *iwork;  /* n_max */
};

int frond_rbffd_op_count(unsigned ops)
{
  int n = 0;
  for (int i = 0; i < NOPS; i++) n += (ops & op_table[i].bit) != 0;
  return n;
}

frond_index frond_rbffd_default_stencil(int p)
{
  if (p < -1 || p > FROND__DEGREE_MAX) return 0;
  frond_index n = 2 * (frond_index)frond_poly_count(p);
  return n < 7 ? 7 : n;
}

void frond_rbffd_work_destroy(frond_rbffd_work **w)
{
  if (!w || !*w) return;
  frond_rbffd_work *k = *w;
  free(k->M);
  free(k->B);
  free(k->u);
  free(k->t);
  free(k->work);
  free(k->ipiv);
  free(k->iwork);
  free(k);
  *w = NULL;
}

frond_status frond_rbffd_work_create(frond_rbffd_work **out, frond_index m_max, int degree_max,
                                     frond_error *err)
{
  if (!out) return frond__fail(err, FROND_ERR_INVALID, "rbffd: work_create: out is NULL");
  *out = NULL;
  if (m_max < 1)
    return frond__fail(err, FROND_ERR_INVALID, "rbffd: m_max must be >= 1 (got %lld)",
                       (long long)m_max);
  if (degree_max < -1 || degree_max > FROND__DEGREE_MAX)
    return frond__fail(err, FROND_ERR_INVALID, "rbffd: degree_max must be in -1..%d (got %d)",
                       FROND__DEGREE_MAX, degree_max);
  frond_index n = m_max + frond_poly_count(degree_max);
  /* LAPACK takes the order and the leading dimension as int and indexes
   * a(i, j) with int arithmetic, so n^2 must stay below 2^31 */
  if (!frond__fits_int(n) || n > 46340)
    return frond__fail(err, FROND_ERR_RANGE,
                       "rbffd: m_max %lld is too large for a dense stencil system",
                       (long long)m_max);
  frond_rbffd_work *k = calloc(1, sizeof *k);
  if (!k) return frond__fail(err, FROND_ERR_NOMEM, "rbffd: out of memory");
  k->m_max = m_max;
  k->degree_max = degree_max;
  k->n_max = (int)n;

  /* dsytrf's workspace query at the largest order: its optimum (n nb)
   * covers every smaller system */
  int nn = k->n_max, ld = nn, lq = -1, info = 0, ipiv1 = 0;
  double q = 0, a1 = 0;
  dsytrf_("L", &nn, &a1, &ld, &ipiv1, &q, &lq, &info, 1);
  double want = info == 0 && q > 0 ? q : (double)nn;
  if (want < 2.0 * nn) want = 2.0 * nn;
  if (want > (double)INT_MAX) want = 2.0 * nn;
  k->lwork = (int)want;

  k->M = frond__malloc_array(n * n, sizeof(double));
  k->B = frond__malloc_array(n * NOPS, sizeof(double));
  k->u = frond__malloc_array(2 * m_max, sizeof(double));
  k->t = frond__malloc_array(4 * m_max, sizeof(double));
  k->work = frond__malloc_array(k->lwork, sizeof(double));
  k->ipiv = frond__malloc_array(n, sizeof(int));
  k->iwork = frond__malloc_array(n, sizeof(int));
  if (!k->M || !k->B || !k->u || !k->t || !k->work || !k->ipiv || !k->iwork) {
    frond_rbffd_work_destroy(&k);
    return frond__fail(err, FROND_ERR_NOMEM,
                       "rbffd: out of memory for stencils of %lld nodes (degree %d)",
                       (long long)m_max, degree_max);
  }
  *out = k;
  return FROND_OK;
}

/* The arguments as the header states them; FROND_OK or the refusal. */
static frond_status check_arguments(const frond_rbffd_work *work, const frond_kernel *k, double c,
                                    int p, frond_index m, const double *xy, double x0, double y0,
                                    const double *normal, unsigned ops, const double *w,
                                    frond_error *err)
{
  if (!work || !k || !xy || !w)
    return frond__fail(err, FROND_ERR_INVALID, "rbffd: %s is NULL",
                       !work ? "the work" : !k ? "the kernel" : !xy ? "the stencil" : "w");
  if (ops == 0) return frond__fail(err, FROND_ERR_INVALID, "rbffd: no operator asked for");
  if (ops & ~FROND_OP_ALL)
    return frond__fail(err, FROND_ERR_INVALID, "rbffd: unknown operator bits 0x%x in ops",
                       ops & ~FROND_OP_ALL);
  if (m < 1 || m > work->m_max)
    return frond__fail(err, FROND_ERR_INVALID,
                       "rbffd: stencil of %lld nodes: the work holds 1..%lld", (long long)m,
                       (long long)work->m_max);
  if (p < -1 || p > FROND__DEGREE_MAX)
    return frond__fail(err, FROND_ERR_INVALID, "rbffd: degree %d is outside -1..%d", p,
                       FROND__DEGREE_MAX);
  if (p > work->degree_max)
    return frond__fail(err, FROND_ERR_INVALID, "rbffd: degree %d is past the work's maximum %d",
                       p, work->degree_max);
  if ((ops & FROND_OP_DN) && !normal)
    return frond__fail(err, FROND_ERR_INVALID, "rbffd: DN asked for without a normal");
  if ((ops & FROND_OP_DN) && !(isfinite(normal[0]) && isfinite(normal[1])))
    return frond__fail(err, FROND_ERR_INVALID, "rbffd: the normal (%g, %g) is not finite",
                       normal[0], normal[1]);
  if (!isfinite(x0) || !isfinite(y0))
    return frond__fail(err, FROND_ERR_INVALID, "rbffd: the centre (%g, %g) is not finite", x0,
                       y0);
  for (frond_index j = 0; j < m; j++)
    if (!isfinite(xy[2 * j]) || !isfinite(xy[2 * j + 1]))
      return frond__fail(err, FROND_ERR_INVALID, "rbffd: node %lld (%g, %g) is not finite",
                         (long long)j, xy[2 * j], xy[2 * j + 1]);
  if (k->uses_c && !(c > 0 && isfinite(c)))
    return frond__fail(err, FROND_ERR_INVALID, "rbffd: %s needs a finite c > 0 (got %g)",
                       k->name, c);

  if (!k->phi_block || ((ops & OPS_GRADIENT) && !k->dphi_over_r_block) ||
      ((ops & OPS_HESSIAN) && !k->d2mix_block) || ((ops & FROND_OP_LAP) && !k->lap_block))
    return frond__fail(err, FROND_ERR_INVALID,
                       "rbffd: kernel %s lacks the derivatives the operators need", k->name);

  /* Without a shape parameter the kernel cannot make the weights of an
   * order-q operator converge: the polynomials must carry it (Flyer et al.
   * 2016).  A degree below the kernel's min_degree is allowed, as in the
   * global RBF: unique solvability is then not guaranteed but holds on
   * practical stencils, and the condition estimate catches the rest. */
  if (!k->uses_c) {
    int top = -1, order = 0;
    for (int i = 0; i < NOPS; i++)
      if ((ops & op_table[i].bit) && op_table[i].order >= order) {
        order = op_table[i].order;
        top = i;
      }
    if (p < order)
      return frond__fail(err, FROND_ERR_INVALID,
                         "rbffd: %s has no shape parameter: degree %d cannot carry the order-%d "
                         "operator %s (use degree >= %d)",
                         k->name, p, order, op_table[top].name, order);
  }
  return FROND_OK;
}

/* The first pair of coincident nodes: exact equality, since nearly
 * coincident nodes are the condition estimate's business.  m^2/2
 * comparisons cost less than the m^3/3 of the factorization. */
static frond_status check_distinct(frond_index m, const double *xy, frond_error *err)
{
  for (frond_index i = 1; i < m; i++)
    for (frond_index j = 0; j < i; j++)
      if (xy[2 * i] == xy[2 * j] && xy[2 * i + 1] == xy[2 * j + 1])
        return frond__fail(err, FROND_ERR_DUPLICATE,
                           "rbffd: stencil nodes %lld and %lld coincide at (%g, %g)",
                           (long long)j, (long long)i, xy[2 * i], xy[2 * i + 1]);
  return FROND_OK;
}

/* The lower triangle of [A P; P^T 0] for the scaled nodes u, column-major
 * with leading dimension n = m + np. */
static void assemble(const frond_kernel *k, double cs, int p, int np, frond_index m,
                     const double *u, double *M, int n)
{
  double pv[FROND__POLY_MAX];
  for (frond_index j = 0; j < m; j++) {
    double *col = M + j * (frond_index)n;
    for (frond_index i = j; i < m; i++) {
      double dx = u[2 * i] - u[2 * j], dy = u[2 * i + 1] - u[2 * j + 1];
      col[i] = dx * dx + dy * dy;
    }
    k->phi_block(m - j, col + j, cs, col + j); /* in place: the block forms allow it */
    frond__poly_eval2(p, u[2 * j], u[2 * j + 1], pv, NULL, NULL, NULL, NULL, NULL);
    for (int a = 0; a < np; a++) col[m + a] = pv[a];
  }
  for (frond_index j = m; j < n; j++)
    for (frond_index i = j; i < n; i++) M[i + j * (frond_index)n] = 0.0;
}

/* The right-hand sides: L applied to phi(|x - u_j|) and to the monomials,
 * at the centre, which is the origin of the scaled frame (so x - u_j there
 * is -u_j).  The Hessian of phi(|d|) is d2mix d d^T + (phi'/r) I. */
static void right_hand_sides(const frond_kernel *k, double cs, int p, int np, frond_index m,
                             const double *u, const double *normal, unsigned ops, double *t,
                             double *B, int n)
{
  double *r2 = t, *phi = t + m, *dor = t + 2 * m, *d2m = t + 3 * m;
  double nx = normal && (ops & FROND_OP_DN) ? normal[0] : 0.0;
  double ny = normal && (ops & FROND_OP_DN) ? normal[1] : 0.0;
  for (frond_index j = 0; j < m; j++) r2[j] = u[2 * j] * u[2 * j] + u[2 * j + 1] * u[2 * j + 1];
  if (ops & OPS_GRADIENT) k->dphi_over_r_block(m, r2, cs, dor);
  if (ops & OPS_HESSIAN) k->d2mix_block(m, r2, cs, d2m);

  double P[FROND__POLY_MAX], Pu[FROND__POLY_MAX], Pv[FROND__POLY_MAX];
  double Puu[FROND__POLY_MAX], Puv[FROND__POLY_MAX], Pvv[FROND__POLY_MAX];
  frond__poly_eval2(p, 0.0, 0.0, P, Pu, Pv, Puu, Puv, Pvv);

  double *b = B;
  for (int i = 0; i < NOPS; i++) {
    unsigned bit = op_table[i].bit;
    if (!(ops & bit)) continue;
    switch (bit) {
    case FROND_OP_VALUE:
      k->phi_block(m, r2, cs, phi);
      for (frond_index j = 0; j < m; j++) b[j] = phi[j];
      for (int a = 0; a < np; a++) b[m + a] = P[a];
      break;
    case FROND_OP_DX:
      for (frond_index j = 0; j < m; j++) b[j] = -dor[j] * u[2 * j];
      for (int a = 0; a < np; a++) b[m + a] = Pu[a];
      break;
    case FROND_OP_DY:
      for (frond_index j = 0; j < m; j++) b[j] = -dor[j] * u[2 * j + 1];
      for (int a = 0; a < np; a++) b[m + a] = Pv[a];
      break;
    case FROND_OP_DXX:
      for (frond_index j = 0; j < m; j++) b[j] = d2m[j] * u[2 * j] * u[2 * j] + dor[j];
      for (int a = 0; a < np; a++) b[m + a] = Puu[a];
      break;
    case FROND_OP_DXY:
      for (frond_index j = 0; j < m; j++) b[j] = d2m[j] * u[2 * j] * u[2 * j + 1];
      for (int a = 0; a < np; a++) b[m + a] = Puv[a];
      break;
    case FROND_OP_DYY:
      for (frond_index j = 0; j < m; j++) b[j] = d2m[j] * u[2 * j + 1] * u[2 * j + 1] + dor[j];
      for (int a = 0; a < np; a++) b[m + a] = Pvv[a];
      break;
    case FROND_OP_LAP:
      k->lap_block(m, r2, cs, b); /* r2 is read before b is written: distinct arrays */
      for (int a = 0; a < np; a++) b[m + a] = Puu[a] + Pvv[a];
      break;
    case FROND_OP_DN:
      for (frond_index j = 0; j < m; j++)
        b[j] = -dor[j] * (nx * u[2 * j] + ny * u[2 * j + 1]);
      for (int a = 0; a < np; a++) b[m + a] = nx * Pu[a] + ny * Pv[a];
      break;
    }
    b += n;
  }
}

frond_status frond_rbffd_weights(frond_rbffd_work *work, const frond_kernel *k, double c, int p,
                                 frond_index m, const double *xy, double x0, double y0,
                                 const double *normal, unsigned ops, double *w, double *rcond,
                                 frond_error *err)
{
  if (rcond) *rcond = 0.0;
  frond_status st = check_arguments(work, k, c, p, m, xy, x0, y0, normal, ops, w, err);
  if (st < 0) return st;
  st = check_distinct(m, xy, err);
  if (st < 0) return st;

  /* the frame: hypot neither overflows nor underflows on the way */
  double s = 0.0;
  for (frond_index j = 0; j < m; j++) s = fmax(s, hypot(xy[2 * j] - x0, xy[2 * j + 1] - y0));
  if (!isfinite(s))
    return frond__fail(err, FROND_ERR_INVALID,
                       "rbffd: the distances from the centre (%g, %g) overflow", x0, y0);
  if (s == 0.0) s = 1.0; /* one node, at the centre */
  double cs = k->uses_c ? c / s : 1.0;
  if (k->uses_c && !(cs > 0 && isfinite(cs)))
    return frond__fail(err, FROND_ERR_INVALID,
                       "rbffd: c = %g is out of range against the stencil's radius %g", c, s);

  frond__frame f = {x0, y0, s};
  st = frond__check_unisolvent(m, xy, p, &f, err);
  if (st < 0) {
    frond__error_prefix(err, "rbffd");
    return st;
  }

  int np = frond_poly_count(p), n = (int)m + np, nops = frond_rbffd_op_count(ops);
  double *u = work->u;
  for (frond_index j = 0; j < m; j++) {
    u[2 * j] = (xy[2 * j] - x0) / s;
    u[2 * j + 1] = (xy[2 * j + 1] - y0) / s;
  }
  assemble(k, cs, p, np, m, u, work->M, n);
  right_hand_sides(k, cs, p, np, m, u, normal, ops, work->t, work->B, n);

  int info = 0;
  double anorm = dlansy_("1", "L", &n, work->M, &n, work->work, 1, 1);
  if (!isfinite(anorm))
    return frond__fail(err, FROND_ERR_INVALID,
                       "rbffd: %s at c = %g gives a non-finite system on this stencil", k->name,
                       c);
  dsytrf_("L", &n, work->M, &n, work->ipiv, work->work, &work->lwork, &info, 1);
  if (info < 0) return frond__fail(err, FROND_ERR_LAPACK, "rbffd: dsytrf: argument %d", -info);
  if (info > 0)
    return frond__fail(err, FROND_ERR_SINGULAR,
                       "rbffd: the stencil system (%d x %d) is singular (zero pivot %d)", n, n,
                       info);
  double rc = 0.0;
  dsycon_("L", &n, work->M, &n, work->ipiv, &anorm, &rc, work->work, work->iwork, &info, 1);
  if (info < 0) return frond__fail(err, FROND_ERR_LAPACK, "rbffd: dsycon: argument %d", -info);
  if (rcond) *rcond = rc;
  if (!(rc >= DBL_EPSILON))
    return frond__fail(err, FROND_ERR_SINGULAR,
                       "rbffd: the stencil system is singular to working precision "
                       "(rcond %.3g, %lld nodes, %s, degree %d)",
                       rc, (long long)m, k->name, p);
  dsytrs_("L", &n, &nops, work->M, &n, work->ipiv, work->B, &n, &info, 1);
  if (info < 0) return frond__fail(err, FROND_ERR_LAPACK, "rbffd: dsytrs: argument %d", -info);

  /* back to the stencil's units: s^-order, dividing in turn so that s^2
   * cannot underflow where w / s / s is still representable */
  const double *b = work->B;
  double *wi = w;
  for (int i = 0; i < NOPS; i++) {
    if (!(ops & op_table[i].bit)) continue;
    int order = op_table[i].order;
    for (frond_index j = 0; j < m; j++) {
      double v = b[j];
      for (int q = 0; q < order; q++) v /= s;
      if (!isfinite(v))
        return frond__fail(err, FROND_ERR_RANGE,
                           "rbffd: %s weights overflow at the stencil's radius %g",
                           op_table[i].name, s);
      wi[j] = v;
    }
    b += n;
    wi += m;
  }
  return FROND_OK;
}
