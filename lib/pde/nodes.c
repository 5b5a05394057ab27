/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* frond_nodes_generate, frond_nodes_generate_opts and frond_nodes_generate_h: the choice of
 * spacing from a target count, the unit frame (a shift and a power-of-two scale, so that
 * results are invariant to both), the order of the stages (boundary, front, relaxation), and
 * the way back to the caller's frame with boundary nodes put exactly on the boundary. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/internal.h"
#include "nodes_impl.h"

/* The count model, fitted once to squares and disks of 1e2..1e6 nodes (within 1% there): an
 * interior node takes AREA_PER_NODE h^2 of area, and the front leaves a layer along the
 * boundary thinner by BOUNDARY_LAYER nodes per length h; the boundary itself has about one
 * node per length h.  So n(h) = A / (AREA_PER_NODE h^2) + (1 - BOUNDARY_LAYER) P / h. */
#define AREA_PER_NODE 1.146
#define BOUNDARY_LAYER 0.63
#define MAX_NODES 1e8
/* a first run that misses the target by more than this fraction is corrected once */
#define COUNT_TOLERANCE 0.02

void frond_nodes_free(frond_nodes *nodes)
{
  if (!nodes) return;
  free(nodes->xy);
  free(nodes->normal);
  free(nodes->part);
  memset(nodes, 0, sizeof *nodes);
}

typedef struct frame {
  double tx, ty, s;
} frame;

static frame unit_frame(const frond_domain *d)
{
  frame f;
  frond__domain_unit_frame(d, &f.tx, &f.ty, &f.s);
  return f;
}

/* The expected node count at spacing h in the unit-frame domain t with nb boundary nodes. */
static double expected_count(const frond_domain *t, double h, frond_index nb)
{
  return t->area / (AREA_PER_NODE * h * h) + (double)nb;
}

/* Put boundary node j, mapped back to d's frame, exactly on the closed domain: a polygon's
 * vertex is the caller's vertex, a square's side its coordinate; other nodes (on polygon
 * edges, round the disk) are moved inwards along the normal by a few ulps until the exact
 * membership test holds. */
static void settle_boundary_node(const frond_domain *d, const frond__node_list *L, frond_index j,
                                 double *x, double *y)
{
  if (d->kind == FROND__DOMAIN_SQUARE) {
    int side = L->part[j];
    if (L->vtx[j] >= 0) {
      const double c[4][2] = {{d->x0, d->y0}, {d->x1, d->y0}, {d->x1, d->y1}, {d->x0, d->y1}};
      *x = c[L->vtx[j]][0];
      *y = c[L->vtx[j]][1];
      return;
    }
    *x = fmin(fmax(*x, d->x0), d->x1);
    *y = fmin(fmax(*y, d->y0), d->y1);
    if (side == 0) *y = d->y0;
    if (side == 1) *x = d->x1;
    if (side == 2) *y = d->y1;
    if (side == 3) *x = d->x0;
    return;
  }
  if (d->kind == FROND__DOMAIN_POLYGON && L->vtx[j] >= 0) {
    *x = d->xy[2 * L->vtx[j]];
    *y = d->xy[2 * L->vtx[j] + 1];
    return;
  }
  double nx = L->normal[2 * j], ny = L->normal[2 * j + 1];
  double x0 = *x, y0 = *y, ulp = fmax(fabs(x0), fabs(y0)) * 0x1p-52;
  if (!(ulp > 0)) ulp = 0x1p-1074;
  for (int k = 0; k < 64 && !frond_domain_contains(d, *x, *y); k++) {
    double step = ldexp(ulp, k);
    *x = x0 - nx * step;
    *y = y0 - ny * step;
  }
}

/* The relaxation after the front (relax.c), tuned on squares, disks, L-shapes and leaf
 * outlines of 1e3..1e5 nodes (bench/bench_nodes): a cutoff of 1.4 hexagonal spacings keeps the
 * forces to nearest neighbours, so that a node beside the boundary's single row is pushed as
 * much as one in the bulk and rows do not crowd against the boundary; the step is about the
 * largest for which plain sweeps do not oscillate.  Momentum 0.9 with the last fifth plain
 * (measured before the polish): 0.8 left the mesh ratio 0.04 higher after 100 sweeps at 10^4
 * nodes, 0.5 higher still, 0.95 no lower; without the plain tail the ratio at 10^5 nodes
 * swung by 0.04 from 100 sweeps to 160. */
static const frond__relax_params RELAX = {
    .sweeps = FROND_NODES_RELAX_SWEEPS, .cutoff = 1.4, .step = 0.07, .max_move = 0.3,
    .boundary_gap = 0.8, .momentum = 0.9, .plain_fraction = 0.2};
#define MAX_SWEEPS 10000

/* Boundary nodes and the front at unit-frame spacing h in t, into L (empty on entry). */
static frond_status front_unit(const frond_domain *t, double h, uint64_t seed,
                               frond__node_list *L, frond_error *err)
{
  frond_status st = frond__boundary_nodes(t, h, L, err);
  if (st != FROND_OK) return st;
  double expect = expected_count(t, h, L->nb);
  st = frond__node_list_reserve(L, (frond_index)(1.1 * expect) + 16 - L->n, err);
  if (st != FROND_OK) return st;
  return frond__front_fill(t, h, seed, L, err);
}

/* Relax the unit-frame nodes of L (spacing h in t) by sweeps, map them back to d's frame
 * (f) and hand them to *nodes.  L is emptied either way. */
static frond_status finish(const frond_domain *d, const frond_domain *t, frame f, double h,
                           int sweeps, frond__node_list *L, frond_nodes *nodes, frond_error *err)
{
  frond__relax_params P = RELAX;
  P.sweeps = sweeps;
  frond_status st = frond__relax(t, h, &P, L, err);
  if (st == FROND_OK && sweeps > 0)
    st = frond__polish(t, h, P.boundary_gap * h, L, err);
  if (st == FROND_OK && sweeps > 0) st = frond__repair_holes(t, h, &P, L, err);
  if (st != FROND_OK) {
    frond__node_list_free(L);
    return st;
  }
  /* back to the caller's frame; s is a power of two, so dividing by it is exact */
  frond_index w = 0;
  for (frond_index i = 0; i < L->n; i++) {
    double x = L->xy[2 * i] / f.s + f.tx, y = L->xy[2 * i + 1] / f.s + f.ty;
    if (i < L->nb) {
      settle_boundary_node(d, L, i, &x, &y);
    } else if (!frond_domain_contains(d, x, y)) {
      /* interior nodes keep at least 0.8 h from every boundary node, hence a good part of h
       * from the boundary, so rounding in the frame change cannot move one out; this is a
       * guard, not a path taken */
      continue;
    }
    L->xy[2 * w] = x;
    L->xy[2 * w + 1] = y;
    w++;
  }
  double *xy = realloc(L->xy, sizeof *xy * 2 * (size_t)w);
  if (xy) L->xy = xy;
  nodes->n = w;
  nodes->nb = L->nb;
  nodes->xy = L->xy;
  nodes->normal = L->normal;
  nodes->part = L->part;
  nodes->h = h / f.s;
  free(L->vtx);
  memset(L, 0, sizeof *L);
  return FROND_OK;
}

static frond_status check_args(const frond_domain *d, frond_nodes *nodes, frond_error *err)
{
  if (nodes) memset(nodes, 0, sizeof *nodes);
  if (!d || !nodes) return frond__fail(err, FROND_ERR_INVALID, "nodes: NULL domain or node set");
  return FROND_OK;
}

frond_status frond_nodes_generate_h(const frond_domain *d, double h, uint64_t seed,
                                    frond_nodes *nodes, frond_error *err)
{
  frond_status st = check_args(d, nodes, err);
  if (st != FROND_OK) return st;
  if (!(h > 0) || !isfinite(h))
    return frond__fail(err, FROND_ERR_INVALID, "nodes: spacing h = %g must be finite and > 0", h);
  frame f = unit_frame(d);
  double hu = h * f.s;
  frond_domain *t = NULL;
  st = frond__domain_transformed(&t, d, f.tx, f.ty, f.s, err);
  if (st != FROND_OK) return st;
  /* refuse before making anything: the domain's area and perimeter bound the count */
  double guess = t->area / (AREA_PER_NODE * hu * hu) + t->perimeter / hu;
  if (!(guess <= 1.05 * MAX_NODES)) {
    frond_domain_destroy(&t);
    return frond__fail(err, FROND_ERR_RANGE,
                       "nodes: spacing h = %g would make about %.3g nodes (at most 1e8)", h, guess);
  }
  frond__node_list L = {0};
  st = front_unit(t, hu, seed, &L, err);
  if (st == FROND_OK) st = finish(d, t, f, hu, RELAX.sweeps, &L, nodes, err);
  frond__node_list_free(&L);
  frond_domain_destroy(&t);
  return st;
}

/* The unit-frame spacing h that should give n nodes when the interior holds
 * k (A / (AREA_PER_NODE h^2) - BOUNDARY_LAYER P / h) nodes and the boundary nb_len / h: the
 * positive root of a u^2 + b u = n in u = 1 / h. */
static double spacing_for(double n, double area, double peri, double nb_len, double k)
{
  double a = k * area / AREA_PER_NODE, b = nb_len - k * BOUNDARY_LAYER * peri;
  if (b < 0) b = 0; /* a domain all boundary layer: let the area term decide */
  double u = (-b + sqrt(b * b + 4 * a * n)) / (2 * a);
  return 1 / u;
}

frond_status frond_nodes_generate_opts(const frond_domain *d, frond_index n_target,
                                       uint64_t seed, const frond_nodes_options *opts,
                                       frond_nodes *nodes, frond_error *err)
{
  frond_status st = check_args(d, nodes, err);
  if (st != FROND_OK) return st;
  int sweeps = opts ? opts->relax_sweeps : RELAX.sweeps;
  if (sweeps < 0 || sweeps > MAX_SWEEPS)
    return frond__fail(err, FROND_ERR_INVALID, "nodes: relax_sweeps = %d is outside 0..%d",
                       sweeps, MAX_SWEEPS);
  if (n_target < 10 || (double)n_target > MAX_NODES)
    return frond__fail(err, FROND_ERR_RANGE, "nodes: target %lld is outside 10..1e8",
                       (long long)n_target);
  frame f = unit_frame(d);
  frond_domain *t = NULL;
  st = frond__domain_transformed(&t, d, f.tx, f.ty, f.s, err);
  if (st != FROND_OK) return st;
  double N = (double)n_target;
  double h = spacing_for(N, t->area, t->perimeter, t->perimeter, 1.0);
  frond__node_list L = {0};
  st = front_unit(t, h, seed, &L, err);
  /* the relaxation keeps the count, so the count is settled on the front alone */
  if (st == FROND_OK && fabs((double)L.n - N) > COUNT_TOLERANCE * N) {
    double interior = (double)(L.n - L.nb), nb = (double)L.nb, h2;
    double predicted = t->area / (AREA_PER_NODE * h * h) - BOUNDARY_LAYER * t->perimeter / h;
    if (interior > 0 && predicted > 0.5 * interior) {
      /* once more, with the interior's density relative to the model and the boundary count
       * this run measured */
      h2 = spacing_for(N, t->area, t->perimeter, nb * h, interior / predicted);
    } else {
      /* a domain mostly boundary layer (thin strips, combs): the model does not apply;
       * scale the measured counts, the boundary's as 1 / h and the interior's as 1 / h^2:
       * interior v^2 + nb v = N in v = h / h2 */
      double v =
          interior > 0 ? (-nb + sqrt(nb * nb + 4 * interior * N)) / (2 * interior) : N / nb;
      h2 = h / v;
    }
    frond__node_list_free(&L);
    h = h2;
    st = front_unit(t, h, seed, &L, err);
  }
  if (st == FROND_OK) st = finish(d, t, f, h, sweeps, &L, nodes, err);
  frond__node_list_free(&L);
  frond_domain_destroy(&t);
  if (st != FROND_OK) frond_nodes_free(nodes);
  return st;
}

frond_status frond_nodes_generate(const frond_domain *d, frond_index n_target, uint64_t seed,
                                  frond_nodes *nodes, frond_error *err)
{
  return frond_nodes_generate_opts(d, n_target, seed, NULL, nodes, err);
}
