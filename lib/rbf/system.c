/* Assembly of the augmented RBF system [A P; P^T 0] and its polynomial basis. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/internal.h"
#include "../solver/lapack.h"
#include "frond/points.h"
#include "rbf_impl.h"

int frond_poly_count(int degree) { return degree < 0 ? 0 : (degree + 1) * (degree + 2) / 2; }

void frond__frame_of(frond_index n, const double *xy, frond__frame *f)
{
  double b[4];
  frond__bbox(n, xy, b);
  f->cx = 0.5 * (b[0] + b[1]);
  f->cy = 0.5 * (b[2] + b[3]);
  f->scale = 0.5 * fmax(b[1] - b[0], b[3] - b[2]);
  if (!(f->scale > 0)) f->scale = 1.0;
}

void frond__poly_eval(int degree, double u, double v, double *p, double *pu, double *pv,
                      double *plap)
{
  /* powers up to degree 3; index 0 holds the power 0 */
  double up[5] = {1, u, u * u, u * u * u, 0}, vp[5] = {1, v, v * v, v * v * v, 0};
  int k = 0;
  for (int d = 0; d <= degree; d++) {
    for (int b = 0; b <= d; b++) {
      int a = d - b;
      if (p) p[k] = up[a] * vp[b];
      if (pu) pu[k] = a > 0 ? a * up[a - 1] * vp[b] : 0.0;
      if (pv) pv[k] = b > 0 ? b * up[a] * vp[b - 1] : 0.0;
      if (plap)
        plap[k] = (a > 1 ? a * (a - 1) * up[a - 2] * vp[b] : 0.0) +
                  (b > 1 ? b * (b - 1) * up[a] * vp[b - 2] : 0.0);
      k++;
    }
  }
}

frond_status frond__check_unisolvent(frond_index n, const double *xy, int degree,
                                     const frond__frame *f, frond_error *err)
{
  int np = frond_poly_count(degree);
  if (np == 0) return FROND_OK;
  if (n < np)
    return frond__fail(err, FROND_ERR_NOT_UNISOLVENT,
                       "%lld sites cannot determine a degree-%d polynomial (%d coefficients)",
                       (long long)n, degree, np);
  /* The Gram matrix P^T P of the scaled monomials; its eigenvalues tell
   * whether P has full column rank (np <= 10, so this is cheap). */
  double G[100] = {0}, p[10];
  for (frond_index i = 0; i < n; i++) {
    frond__poly_eval(degree, (xy[2 * i] - f->cx) / f->scale, (xy[2 * i + 1] - f->cy) / f->scale,
                     p, NULL, NULL, NULL);
    for (int a = 0; a < np; a++)
      for (int b = 0; b < np; b++) G[a + b * np] += p[a] * p[b];
  }
  double w[10], work[64];
  int nn = np, lwork = 64, iwork[16], liwork = 16, info = 0;
  dsyevd_("N", "L", &nn, G, &nn, w, work, &lwork, iwork, &liwork, &info, 1, 1);
  if (info != 0) return frond__fail(err, FROND_ERR_LAPACK, "dsyevd failed (info %d)", info);
  if (!(w[0] > 1e-12 * w[np - 1]))
    return frond__fail(err, FROND_ERR_NOT_UNISOLVENT,
                       "sites are not unisolvent for degree-%d polynomials (%s): "
                       "use a lower --degree",
                       degree, degree == 1 ? "they are collinear" : "they lie on a low-degree curve");
  return FROND_OK;
}

/* Column j of the kernel block: squared distances into r2, kernel values into
 * out (which may be r2). */
static void assemble_column(const frond_kernel *k, double c, frond_index n, const double *xy,
                            frond_index j, double *r2, double *out)
{
  double xj = xy[2 * j], yj = xy[2 * j + 1];
  for (frond_index i = 0; i < n; i++) {
    double dx = xy[2 * i] - xj, dy = xy[2 * i + 1] - yj;
    r2[i] = dx * dx + dy * dy;
  }
  k->phi_block(n, r2, c, out);
}

frond_status frond__assemble(const frond_kernel *k, double c, frond_index n, const double *xy,
                             int degree, const frond__frame *f, double *M, frond_index ld,
                             frond_error *err)
{
  int np = frond_poly_count(degree);
  int nomem = 0;
  /* Column by column: squared distances, then one vectorisable kernel call.
   * Small systems (the local patches, thousands of them) stay out of OpenMP
   * altogether: even a region with a false if() costs futex calls. */
  if (n < 256) {
    for (frond_index j = 0; j < n; j++) assemble_column(k, c, n, xy, j, M + j * ld, M + j * ld);
  } else {
#pragma omp parallel reduction(| : nomem)
    {
      double *col = frond__malloc_array(n, sizeof(double));
      if (!col) nomem = 1;
#pragma omp for schedule(static)
      for (frond_index j = 0; j < n; j++)
        if (col) assemble_column(k, c, n, xy, j, col, M + j * ld);
      free(col);
    }
  }
  if (nomem)
    return frond__fail(err, FROND_ERR_NOMEM, "out of memory assembling %lld sites",
                       (long long)n);
  if (np > 0) {
    double p[10];
    for (frond_index i = 0; i < n; i++) {
      frond__poly_eval(degree, (xy[2 * i] - f->cx) / f->scale,
                       (xy[2 * i + 1] - f->cy) / f->scale, p, NULL, NULL, NULL);
      for (int a = 0; a < np; a++) {
        M[i + (n + a) * ld] = p[a];
        M[(n + a) + i * ld] = p[a];
      }
    }
    for (int a = 0; a < np; a++)
      for (int b = 0; b < np; b++) M[(n + a) + (n + b) * ld] = 0.0;
  }
  for (frond_index j = 0; j < n + np; j++)
    for (frond_index i = 0; i < n + np; i++)
      if (!isfinite(M[i + j * ld]))
        return frond__fail(err, FROND_ERR_INVALID,
                           "kernel %s gives a non-finite matrix entry at c = %g", k->name, c);
  return FROND_OK;
}

void frond__rhs(frond_index n, int npoly, int nvalues, const double *values, double *B)
{
  frond_index N = n + npoly;
  for (int s = 0; s < nvalues; s++) {
    memcpy(B + s * N, values + s * n, sizeof(double) * (size_t)n);
    for (int a = 0; a < npoly; a++) B[s * N + n + a] = 0.0;
  }
}

frond_status frond__check_distinct(frond_index n, const double *xy, frond_error *err)
{
  frond_points *p = NULL;
  frond_status st = frond_points_create(&p, n, 0, xy, NULL, err);
  if (st < 0) return st;
  frond_index a = -1, b = -1;
  st = frond_points_find_duplicate(p, &a, &b, err);
  frond_points_destroy(&p);
  if (st == FROND_ERR_DUPLICATE)
    return frond__fail(err, st, "sites %lld and %lld coincide at (%g, %g)", (long long)a,
                       (long long)b, xy[2 * a], xy[2 * a + 1]);
  return st;
}
