/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* RBF-FD's ghost nodes at Neumann nodes.  A Neumann node's one-sided normal-derivative row
 * alone leaves some node sets with a near-null mode along the Neumann boundary: Franke's
 * function on one set of 1,010 square nodes came out 0.6 wrong there, with a backward error
 * of 1e-16 and nothing else to show it.  The standard cure puts a ghost node G outside the
 * boundary, on the node's outward normal at the distance h of its nearest neighbour, and
 * collocates both -Lap u = f and du/dn = g at the node.  Here the ghost lives in that node's
 * stencil alone (its k - 1 nearest nodes and G), so its value is eliminated at once: the
 * node's row is L - (L_G / D_G) D with right-hand side f - (L_G / D_G) g, L and D the -Lap
 * and du/dn weights of the stencil.  The matrix keeps one row and one unknown per node.
 * (Ghosts as unknowns of their own, in every nearby stencil, were as accurate but took
 * BoomerAMG 423 iterations on 20,000 disk nodes where this takes 20.)  bench/pde.py
 * --neumann-only compares a Neumann side with the Dirichlet problem over node seeds. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/internal.h"
#include "frond/rbffd.h"
#include "ghosts.h"

/* No ghost where it would fall within this fraction of h of another node (a concave
 * corner), or where its weight in D is below this fraction of D's largest (the elimination
 * would divide by little): such a node keeps the plain du/dn row. */
#define GHOST_CLEARANCE 0.5
#define GHOST_WEIGHT_MIN 0.05

void frond__pde_ghost_rows_free(frond__ghost_rows *g)
{
  free(g->slot);
  free(g->cols);
  free(g->vals);
  memset(g, 0, sizeof *g);
}

/* The row of Neumann node i on its ghosted stencil into cols/vals (width entries), and its
 * right-hand side; 0 when the node gets no ghost. */
static int ghost_row(const frond_pde *p, frond_rbffd_work *work, frond_index i,
                     const double *normal, frond_index k, double f, double *rhs,
                     frond_index *cols, double *vals, double *sxy, double *w)
{
  double x = p->xi[2 * i], y = p->xi[2 * i + 1];
  double d2[FROND__KNN_MAX];
  int m = frond__grid_knn(p->grid, x, y, (int)k, cols, d2);
  if (m != k || m < 3) return 0; /* the row must fill its width, k - 1 */
  double h = sqrt(d2[1]); /* d2[0] is i itself: the nodes are distinct */
  double gx = x + h * normal[2 * i], gy = y + h * normal[2 * i + 1];
  frond_index near;
  double dn2;
  frond__grid_knn(p->grid, gx, gy, 1, &near, &dn2);
  if (!(sqrt(dn2) >= GHOST_CLEARANCE * h)) return 0;
  for (int j = 0; j < m - 1; j++) {
    sxy[2 * j] = p->xi[2 * cols[j]];
    sxy[2 * j + 1] = p->xi[2 * cols[j] + 1];
  }
  sxy[2 * (m - 1)] = gx;
  sxy[2 * (m - 1) + 1] = gy;
  frond_error e;
  if (frond_rbffd_weights(work, p->kernel, p->c_xi, p->degree, m, sxy, x, y, normal + 2 * i,
                          FROND_OP_LAP | FROND_OP_DN, w, NULL, &e) < 0)
    return 0; /* the plain row reports whatever is wrong with the stencil */
  const double *lap = w, *dn = w + m;
  double dmax = 0;
  for (int j = 0; j < m; j++) dmax = fmax(dmax, fabs(dn[j]));
  double dg = dn[m - 1];
  if (!(fabs(dg) >= GHOST_WEIGHT_MIN * dmax)) return 0;
  double a = -lap[m - 1] / dg; /* L_G / D_G, with L = -lap */
  for (int j = 0; j < m - 1; j++) vals[j] = -lap[j] - a * dn[j];
  *rhs = f - a * *rhs;
  frond__pde_sort_row(m - 1, cols, vals);
  return 1;
}

frond_status frond__pde_ghost_rows(const frond_pde *p, const double *normal,
                                   const unsigned char *neumann, frond_index k,
                                   const double *neumann_src, double *rhs,
                                   frond__ghost_rows *out, frond_error *err)
{
  memset(out, 0, sizeof *out);
  frond_index nn = 0;
  for (frond_index i = 0; neumann && i < p->nb; i++) nn += neumann[i] != 0;
  if (nn == 0) return FROND_OK;
  out->width = k - 1;
  out->slot = frond__malloc_array(p->nb, sizeof *out->slot);
  out->cols = frond__malloc_array(nn * k, sizeof *out->cols); /* k: room for the search */
  out->vals = frond__malloc_array(nn * k, sizeof *out->vals);
  double *sxy = frond__malloc_array(2 * k, sizeof *sxy), *w = frond__malloc_array(2 * k, sizeof *w);
  frond_rbffd_work *work = NULL;
  frond_status st = out->slot && out->cols && out->vals && sxy && w
                        ? frond_rbffd_work_create(&work, k, p->degree, err)
                        : frond__fail(err, FROND_ERR_NOMEM, "out of memory for the ghost rows");
  for (frond_index i = 0; st == FROND_OK && i < p->nb; i++) {
    out->slot[i] = -1;
    if (!neumann[i]) continue;
    frond_index s = out->count;
    if (ghost_row(p, work, i, normal, k, neumann_src[i], rhs + i, out->cols + s * out->width,
                  out->vals + s * out->width, sxy, w))
      out->slot[i] = out->count++;
  }
  frond_rbffd_work_destroy(&work);
  free(sxy);
  free(w);
  if (st != FROND_OK) frond__pde_ghost_rows_free(out);
  return st;
}
