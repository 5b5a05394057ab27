/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Private interfaces between the node-generation files of lib/pde: the boundary nodes
 * (boundary.c) and the advancing front (front.c), both in the unit frame that nodes.c sets
 * up.  Not installed. */
#ifndef FROND_PDE_NODES_IMPL_H
#define FROND_PDE_NODES_IMPL_H

#include <stdint.h>

#include "domain_impl.h"

/* A growing node list: n nodes (xy interleaved) of capacity cap.  The boundary nodes come
 * first, with their normals, parts and (vtx) the polygon vertex each stands on, -1 for none. */
typedef struct frond__node_list {
  frond_index n, cap, nb;
  double *xy;
  double *normal; /* 2 nb */
  int *part;      /* nb */
  frond_index *vtx; /* nb */
} frond__node_list;

/* Append room for at least extra more nodes.  FROND_ERR_NOMEM. */
frond_status frond__node_list_reserve(frond__node_list *L, frond_index extra, frond_error *err);
void frond__node_list_free(frond__node_list *L);

/* The number of boundary nodes spacing h would put on domain t (exact, cheap: no nodes are
 * made). */
frond_index frond__boundary_count(const frond_domain *t, double h);

/* Put the boundary nodes of domain t at spacing about h in L (empty on entry).  See nodes.h
 * for the rules (corners, even spacing per stretch). */
frond_status frond__boundary_nodes(const frond_domain *t, double h, frond__node_list *L,
                                   frond_error *err);

/* Grow interior nodes in t from the nodes in L by the advancing front at spacing h, with the
 * random rotations drawn from seed.  L's nodes all take part as seeds and obstacles. */
frond_status frond__front_fill(const frond_domain *t, double h, uint64_t seed,
                               frond__node_list *L, frond_error *err);

/* The relaxation's parameters (relax.c): the number of sweeps; the force's cutoff, the step
 * (the move is step a times the summed force) and the largest move per sweep, all in the
 * spacing a of a hexagonal pattern of the interior's density; and the gap kept from every
 * boundary node, in h. */
typedef struct frond__relax_params {
  int sweeps;
  double cutoff, step, max_move, boundary_gap;
  double momentum, plain_fraction; /* the heavy ball's, and the share of plain last sweeps */
  const unsigned char *movable; /* n flags: only these interior nodes move (NULL: all) */
  double force_a;     /* the force's length scale a (0: from the domain's area and the count) */
  const double *box;  /* the neighbour grid's extent, xmin xmax ymin ymax (NULL: t's box) */
} frond__relax_params;

/* The relaxation's force scale for n nodes, nb of them on the boundary, in t: the spacing of a
 * hexagonal pattern of the interior's density (boundary nodes taken as half in the domain). */
double frond__relax_scale(const frond_domain *t, frond_index n, frond_index nb);

/* Move the interior nodes of L in t (boundary nodes fixed) by repulsion; see relax.c.  Every
 * node stays in t and at least P->boundary_gap h from every boundary node.  FROND_ERR_NOMEM. */
frond_status frond__relax(const frond_domain *t, double h, const frond__relax_params *P,
                          frond__node_list *L, frond_error *err);

/* Repair the worst holes and the nearest pairs the relaxation left, node by node; see
 * polish.c.  Boundary nodes stay fixed; every interior node stays in t and at least gap from
 * every boundary node.  FROND_ERR_NOMEM. */
frond_status frond__polish(const frond_domain *t, double h, double gap, frond__node_list *L,
                           frond_error *err);

/* The holes the polish leaves, repaired by relaxing the nodes about each and polishing again
 * (holes.c); P is the relaxation's parameters.  FROND_ERR_NOMEM. */
frond_status frond__repair_holes(const frond_domain *t, double h, const frond__relax_params *P,
                                 frond__node_list *L, frond_error *err);

/* The cell of coordinate v in a row of g cells of size c from v0, clamped to 0..g-1 (the
 * front's and the relaxation's neighbour grids). */
static inline frond_index frond__cell_1d(double v, double v0, double c, frond_index g)
{
  double t = (v - v0) / c;
  if (!(t > 0)) return 0;
  if (t >= (double)g) return g - 1;
  return (frond_index)t;
}

#endif
