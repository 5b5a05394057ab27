/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Manufactured solutions of the Poisson problem: closed forms with their exact gradients and
 * Laplacians, the frame that puts them on a domain, and the right-hand sides they give. */
#include <math.h>
#include <stddef.h>
#include <string.h>

#include "frond/pde.h"

/* Franke's function is a sum of four terms a exp(E), E = -A X^2 - B Y^2 - C Y with
 * X = 9x - x0, Y = 9y - y0; so grad E = 9 (-2 A X, -2 B Y - C) and
 * Laplacian exp(E) = exp(E) (|grad E|^2 - 162 (A + B)). */
typedef struct franke_term {
  double a, A, x0, B, C, y0;
} franke_term;

static const franke_term franke_terms[4] = {
    {0.75, 0.25, 2, 0.25, 0, 2},
    {0.75, 1.0 / 49, -1, 0, 0.1, -1},
    {0.5, 0.25, 7, 0.25, 0, 3},
    {-0.2, 1, 4, 1, 0, 7},
};

static void franke_all(double x, double y, double *u, double *ux, double *uy, double *lap)
{
  double su = 0, sx = 0, sy = 0, sl = 0;
  for (int t = 0; t < 4; t++) {
    const franke_term *k = &franke_terms[t];
    double X = 9 * x - k->x0, Y = 9 * y - k->y0;
    double e = k->a * exp(-k->A * X * X - k->B * Y * Y - k->C * Y);
    double ex = -18 * k->A * X, ey = -9 * (2 * k->B * Y + k->C);
    su += e;
    sx += e * ex;
    sy += e * ey;
    sl += e * (ex * ex + ey * ey - 162 * (k->A + k->B));
  }
  if (u) *u = su;
  if (ux) *ux = sx;
  if (uy) *uy = sy;
  if (lap) *lap = sl;
}

static double franke_u(double x, double y)
{
  double u;
  franke_all(x, y, &u, NULL, NULL, NULL);
  return u;
}
static void franke_grad(double x, double y, double *ux, double *uy)
{
  franke_all(x, y, NULL, ux, uy, NULL);
}
static double franke_lap(double x, double y)
{
  double l;
  franke_all(x, y, NULL, NULL, NULL, &l);
  return l;
}

static double trig_u(double x, double y) { return sin(3 * x) * cos(2 * y); }
static void trig_grad(double x, double y, double *ux, double *uy)
{
  *ux = 3 * cos(3 * x) * cos(2 * y);
  *uy = -2 * sin(3 * x) * sin(2 * y);
}
static double trig_lap(double x, double y) { return -13 * sin(3 * x) * cos(2 * y); }

static double quad_u(double x, double y) { return 1 + x - 2 * y + x * x + x * y - 0.5 * y * y; }
static void quad_grad(double x, double y, double *ux, double *uy)
{
  *ux = 1 + 2 * x + y;
  *uy = -2 + x - y;
}
static double quad_lap(double x, double y)
{
  (void)x;
  (void)y;
  return 1;
}

static const frond_pde_exact exacts[] = {
    {"franke", "Franke's exponential (TOMS 792 test function 1)", franke_u, franke_grad,
     franke_lap},
    {"trig", "sin(3x) cos(2y)", trig_u, trig_grad, trig_lap},
    {"quad", "1 + x - 2y + x^2 + xy - y^2/2", quad_u, quad_grad, quad_lap},
};
#define NEXACT ((int)(sizeof exacts / sizeof exacts[0]))

const frond_pde_exact *frond_pde_exact_at(int i)
{
  return i >= 0 && i < NEXACT ? &exacts[i] : NULL;
}

const frond_pde_exact *frond_pde_exact_by_name(const char *name)
{
  for (int i = 0; name && i < NEXACT; i++)
    if (strcmp(exacts[i].name, name) == 0) return &exacts[i];
  return NULL;
}

void frond_pde_frame_of(const frond_nodes *nodes, frond_pde_frame *f)
{
  double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
  for (frond_index i = 0; nodes && i < nodes->n; i++) {
    double x = nodes->xy[2 * i], y = nodes->xy[2 * i + 1];
    xmin = fmin(xmin, x);
    xmax = fmax(xmax, x);
    ymin = fmin(ymin, y);
    ymax = fmax(ymax, y);
  }
  f->x0 = xmin;
  f->y0 = ymin;
  f->L = fmax(xmax - xmin, ymax - ymin);
  if (!(f->L > 0)) f->L = 1;
}

double frond_pde_exact_value(const frond_pde_exact *e, const frond_pde_frame *f, double x,
                             double y)
{
  return e->u((x - f->x0) / f->L, (y - f->y0) / f->L);
}

void frond_pde_exact_grad(const frond_pde_exact *e, const frond_pde_frame *f, double x, double y,
                          double *ux, double *uy)
{
  e->grad((x - f->x0) / f->L, (y - f->y0) / f->L, ux, uy);
  *ux /= f->L;
  *uy /= f->L;
}

double frond_pde_exact_lap(const frond_pde_exact *e, const frond_pde_frame *f, double x, double y)
{
  /* Dividing twice rather than by L^2 keeps the scale 1e-150 from underflowing L^2. */
  return e->lap((x - f->x0) / f->L, (y - f->y0) / f->L) / f->L / f->L;
}

void frond_pde_manufacture(const frond_pde_exact *e, const frond_pde_frame *f,
                           const frond_nodes *nodes, const unsigned char *neumann, double *src,
                           double *g)
{
  for (frond_index i = 0; i < nodes->n; i++) {
    double x = nodes->xy[2 * i], y = nodes->xy[2 * i + 1];
    src[i] = -frond_pde_exact_lap(e, f, x, y);
    if (i >= nodes->nb) continue;
    if (neumann && neumann[i]) {
      double ux, uy;
      frond_pde_exact_grad(e, f, x, y, &ux, &uy);
      g[i] = ux * nodes->normal[2 * i] + uy * nodes->normal[2 * i + 1];
    } else {
      g[i] = frond_pde_exact_value(e, f, x, y);
    }
  }
}
