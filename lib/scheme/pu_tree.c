/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* pu-rbf's sliding-midpoint kd-tree (Maneewongvatana and Mount): a cell is
 * split at the midpoint of its longer side, or, when every site lies on one
 * side of it, at the nearest site's coordinate, so that cells keep a
 * bounded aspect ratio where the sites allow and no cell is empty.
 * Written here rather than taken from the neighbour grid: clustered data
 * (a few dense clumps in a large box) put thousands of sites in one grid
 * cell, while the tree's leaves follow the density. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "../core/internal.h"
#include "pu_tree.h"
#include "../neighbor/knn_list.h"

/* Sites begin..end of t (tree order) split at s on dim: the left part
 * (coordinate < s) first; returns its end. */
static frond_index partition(frond__pu_tree *t, frond_index begin, frond_index end, int dim,
                             double s)
{
  frond_index i = begin, j = end - 1;
  while (i <= j) {
    if (t->xy[2 * i + dim] < s) {
      i++;
      continue;
    }
    double x = t->xy[2 * i], y = t->xy[2 * i + 1];
    t->xy[2 * i] = t->xy[2 * j], t->xy[2 * i + 1] = t->xy[2 * j + 1];
    t->xy[2 * j] = x, t->xy[2 * j + 1] = y;
    frond_index p = t->perm[i];
    t->perm[i] = t->perm[j];
    t->perm[j] = p;
    j--;
  }
  return i;
}

/* Quickselect: the sites begin..end ordered so that the k-th (begin <= k <
 * end) has the value it would have sorted by coordinate dim, the lower ones
 * before it. */
static void select_kth(frond__pu_tree *t, frond_index begin, frond_index end, frond_index k,
                       int dim)
{
  while (end - begin > 1) {
    double pivot = t->xy[2 * (begin + (end - begin) / 2) + dim];
    frond_index mid = partition(t, begin, end, dim, pivot); /* < pivot first */
    if (mid == begin) {
      /* pivot is the minimum: put the copies of it first */
      frond_index m2 = partition(t, begin, end, dim, nextafter(pivot, INFINITY));
      if (k < m2) return; /* every site in begin..m2 equals the pivot */
      begin = m2;
      continue;
    }
    if (k < mid) end = mid;
    else begin = mid;
  }
}

/* Node `node` split at s on dim, its sites begin..mid to the left child and
 * mid..end to the right one (both appended, room checked by the caller):
 * the left child's index. */
static int32_t split_node(frond__pu_tree *t, int32_t node, int dim, double s, frond_index mid)
{
  int32_t left = t->nnodes++, right = t->nnodes++;
  frond__pu_node *nd = &t->nodes[node];
  nd->split = s;
  nd->dim = dim;
  nd->left = left;
  nd->right = right;
  t->nodes[left].begin = nd->begin;
  t->nodes[left].end = mid;
  t->nodes[right].begin = mid;
  t->nodes[right].end = nd->end;
  t->nodes[left].right = t->nodes[right].right = -1;
  return left;
}

typedef struct frame {
  int32_t node, depth;
  double cell[4];
} frame;

static frond_status refine(frond__pu_tree *t, double overlap, int kmax, frond_error *err);
static void node_lines(frond__pu_tree *t);

frond_status frond__pu_tree_build(frond__pu_tree *t, frond_index n, const double *xy, int leaf,
                                  double overlap, int kmax, frond_error *err)
{
  memset(t, 0, sizeof *t);
  if (n < 1 || n > INT32_MAX / 2)
    return frond__fail(err, FROND_ERR_INVALID, "pu-rbf takes 1..%d sites, got %lld",
                       INT32_MAX / 2, (long long)n);
  if (leaf < 1) leaf = 1;
  t->n = n;
  t->xy = frond__malloc_array(2 * n, sizeof(double));
  t->perm = frond__malloc_array(n, sizeof(frond_index));
  frond_index maxnodes = 2 * n; /* no leaf is empty: at most n leaves */
  t->nodes = frond__malloc_array(maxnodes, sizeof *t->nodes);
  frame *stack = frond__malloc_array(maxnodes, sizeof *stack);
  if (!t->xy || !t->perm || !t->nodes || !stack) {
    free(stack);
    frond__pu_tree_free(t);
    return frond__fail(err, FROND_ERR_NOMEM, "out of memory for pu-rbf's tree of %lld sites",
                       (long long)n);
  }
  memcpy(t->xy, xy, sizeof(double) * 2 * (size_t)n);
  for (frond_index i = 0; i < n; i++) t->perm[i] = i;
  frond__bbox(n, xy, t->box);

  /* depth first, the left child right after its parent */
  frond_index top = 0;
  t->nnodes = 1;
  t->nodes[0].begin = 0;
  t->nodes[0].end = n;
  stack[top].node = 0;
  stack[top].depth = 0;
  memcpy(stack[top].cell, t->box, sizeof t->box);
  top++;
  t->nleaves = 0;
  const int32_t midpoint_depth = 64 + ilogb((double)n) + 1;
  while (top > 0) {
    frame f = stack[--top];
    frond__pu_node *nd = &t->nodes[f.node];
    frond_index b = nd->begin, e = nd->end;
    /* the sites' extent */
    double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
    for (frond_index i = b; i < e; i++)
      for (int d = 0; d < 2; d++) {
        lo[d] = fmin(lo[d], t->xy[2 * i + d]);
        hi[d] = fmax(hi[d], t->xy[2 * i + d]);
      }
    int dim = f.cell[1] - f.cell[0] >= f.cell[3] - f.cell[2] ? 0 : 1;
    if (!(hi[dim] > lo[dim])) dim = 1 - dim;
    if (e - b <= leaf || !(hi[dim] > lo[dim])) {
      nd->right = -1;
      nd->dim = t->nleaves++;
      memcpy(nd->sup, f.cell, sizeof f.cell); /* the cell, until the patches are set */
      continue;
    }
    double s;
    frond_index mid;
    if (f.depth < midpoint_depth) {
      s = 0.5 * (f.cell[2 * dim] + f.cell[2 * dim + 1]);
      if (!(s > lo[dim])) s = nextafter(lo[dim], INFINITY); /* slide: the lowest sites go left */
      if (s > hi[dim]) s = hi[dim];                         /* slide: the highest sites go right */
      mid = partition(t, b, e, dim, s);
    } else {
      /* the median, on the sites' longer extent; both sides non-empty */
      dim = hi[0] - lo[0] >= hi[1] - lo[1] ? 0 : 1;
      select_kth(t, b, e, b + (e - b) / 2, dim);
      s = t->xy[2 * (b + (e - b) / 2) + dim];
      if (!(s > lo[dim])) s = nextafter(lo[dim], INFINITY);
      mid = partition(t, b, e, dim, s);
    }
    int32_t left = split_node(t, f.node, dim, s, mid), right = left + 1;
    frame fr = f, fl = f;
    fl.cell[2 * dim + 1] = s;
    fr.cell[2 * dim] = s;
    fl.node = left;
    fr.node = right;
    fl.depth = fr.depth = f.depth + 1;
    stack[top++] = fr;
    stack[top++] = fl;
  }
  free(stack);
  t->capacity = (int32_t)maxnodes;
  frond_status st = refine(t, overlap, kmax, err);
  if (st < 0) {
    frond__pu_tree_free(t);
    return st;
  }
  t->leaf_node = frond__malloc_array(t->nleaves, sizeof *t->leaf_node);
  t->cell = frond__malloc_array(4 * (frond_index)t->nleaves, sizeof(double));
  if (!t->leaf_node || !t->cell) {
    frond__pu_tree_free(t);
    return frond__fail(err, FROND_ERR_NOMEM, "out of memory for pu-rbf's tree of %lld sites",
                       (long long)n);
  }
  for (int32_t i = 0; i < t->nnodes; i++)
    if (t->nodes[i].right < 0) {
      int32_t j = t->nodes[i].dim;
      t->leaf_node[j] = i;
      memcpy(t->cell + 4 * j, t->nodes[i].sup, 4 * sizeof(double));
    }
  t->line_tol = 1e-13 * hypot(t->box[1] - t->box[0], t->box[3] - t->box[2]);
  node_lines(t);
  return FROND_OK;
}

/* ---- collinear subtrees ----------------------------------------------------------- */

int frond__pu_tree_on_line(const frond__pu_tree *t, frond_index a, frond_index b, frond_index p)
{
  const double *xa = t->xy + 2 * a, *xb = t->xy + 2 * b, *xp = t->xy + 2 * p;
  double ux = xb[0] - xa[0], uy = xb[1] - xa[1], len = hypot(ux, uy);
  double px = xp[0] - xa[0], py = xp[1] - xa[1];
  if (len == 0) return hypot(px, py) <= t->line_tol;
  return fabs(ux * py - uy * px) <= t->line_tol * len;
}

void frond__pu_tree_span(const frond__pu_tree *t, const frond_index *s, int k, frond_index *la,
                         frond_index *lb)
{
  frond_index a = s[0], b = s[0];
  for (int pass = 0; pass < 2; pass++) {
    double far = -1;
    frond_index from = pass == 0 ? s[0] : b;
    for (int i = 0; i < k; i++) {
      double d = hypot(t->xy[2 * s[i]] - t->xy[2 * from], t->xy[2 * s[i] + 1] - t->xy[2 * from + 1]);
      if (d > far) far = d, (pass == 0 ? (b = s[i]) : (a = s[i]));
    }
  }
  *la = a, *lb = b;
}

int frond__pu_tree_line_of(const frond__pu_tree *t, const frond_index *s, int k, int32_t *la,
                           int32_t *lb)
{
  frond_index a, b;
  if (k < 1) return 0;
  frond__pu_tree_span(t, s, k, &a, &b);
  for (int i = 0; i < k; i++)
    if (!frond__pu_tree_on_line(t, a, b, s[i])) {
      *la = *lb = -1;
      return 0;
    }
  *la = (int32_t)a, *lb = (int32_t)b;
  return 1;
}

/* Each node's line, leaves first (children have larger indices). */
static void node_lines(frond__pu_tree *t)
{
  for (int32_t i = t->nnodes - 1; i >= 0; i--) {
    frond__pu_node *nd = &t->nodes[i];
    if (nd->right < 0) {
      if (nd->end == nd->begin) {
        nd->la = nd->lb = -2;
        continue;
      }
      nd->la = (int32_t)nd->begin, nd->lb = (int32_t)nd->begin;
      for (frond_index p = nd->begin + 1; p < nd->end && nd->la >= 0; p++) {
        if (nd->la == nd->lb) { /* so far one point: p makes the line, or coincides */
          if (!frond__pu_tree_on_line(t, nd->la, nd->la, p)) nd->lb = (int32_t)p;
        } else if (!frond__pu_tree_on_line(t, nd->la, nd->lb, p)) {
          nd->la = nd->lb = -1;
        }
      }
      continue;
    }
    const frond__pu_node *l = &t->nodes[nd->left], *r = &t->nodes[nd->right];
    if (l->la == -1 || r->la == -1) {
      nd->la = nd->lb = -1;
    } else if (l->la == -2 || r->la == -2) {
      nd->la = l->la == -2 ? r->la : l->la;
      nd->lb = l->la == -2 ? r->lb : l->lb;
    } else {
      frond_index s[4] = {l->la, l->lb, r->la, r->lb};
      frond__pu_tree_line_of(t, s, 4, &nd->la, &nd->lb);
    }
  }
}

typedef struct off_line {
  frond_index a, b, best;
  double best_d2;
} off_line;

static void off_line_node(const frond__pu_tree *t, int32_t node, double x, double y, double gap2,
                          off_line *o)
{
  if (gap2 > o->best_d2) return;
  const frond__pu_node *nd = &t->nodes[node];
  if (nd->la == -2) return;
  if (nd->la >= 0 && frond__pu_tree_on_line(t, o->a, o->b, nd->la) &&
      frond__pu_tree_on_line(t, o->a, o->b, nd->lb))
    return; /* the whole subtree is on the line */
  if (nd->right < 0) {
    for (frond_index i = nd->begin; i < nd->end; i++) {
      double dx = t->xy[2 * i] - x, dy = t->xy[2 * i + 1] - y, d = dx * dx + dy * dy;
      if (d < o->best_d2 && !frond__pu_tree_on_line(t, o->a, o->b, i)) o->best = i, o->best_d2 = d;
    }
    return;
  }
  double off = (nd->dim == 0 ? x : y) - nd->split;
  int32_t near = off < 0 ? nd->left : nd->right, far = off < 0 ? nd->right : nd->left;
  off_line_node(t, near, x, y, gap2, o);
  off_line_node(t, far, x, y, off * off > gap2 ? off * off : gap2, o);
}

frond_index frond__pu_tree_off_line(const frond__pu_tree *t, double x, double y, frond_index a,
                                    frond_index b)
{
  off_line o = {a, b, -1, INFINITY};
  off_line_node(t, 0, x, y, 0, &o);
  return o.best;
}

void frond__pu_tree_free(frond__pu_tree *t)
{
  free(t->xy);
  free(t->perm);
  free(t->nodes);
  free(t->leaf_node);
  free(t->cell);
  memset(t, 0, sizeof *t);
}

static int32_t left_of(const frond__pu_tree *t, int32_t node) { return t->nodes[node].left; }

/* ---- k nearest ------------------------------------------------------------------ */

static void knn_node(const frond__pu_tree *t, int32_t node, double x, double y, double gap2, frond__knn_list *h)
{
  if (gap2 > frond__knn_bound(h)) return;
  const frond__pu_node *nd = &t->nodes[node];
  if (nd->right < 0) {
    for (frond_index i = nd->begin; i < nd->end; i++) {
      double dx = t->xy[2 * i] - x, dy = t->xy[2 * i + 1] - y;
      frond__knn_offer(h, i, dx * dx + dy * dy);
    }
    return;
  }
  double q = nd->dim == 0 ? x : y, off = q - nd->split;
  int32_t near = off < 0 ? left_of(t, node) : nd->right, far = off < 0 ? nd->right : left_of(t, node);
  knn_node(t, near, x, y, gap2, h);
  /* the far side lies |off| beyond the split: a lower bound that only grows */
  double g = off * off;
  knn_node(t, far, x, y, g > gap2 ? g : gap2, h);
}

int frond__pu_tree_knn(const frond__pu_tree *t, double x, double y, int k, frond_index *idx,
                       double *d2)
{
  if (k > FROND__PU_KNN_MAX) k = FROND__PU_KNN_MAX;
  if (k > t->n) k = (int)t->n;
  double dd[FROND__PU_KNN_MAX];
  frond__knn_list h = {k, 0, idx, d2 ? d2 : dd};
  if (k > 0) knn_node(t, 0, x, y, 0, &h);
  return h.len;
}

/* ---- within a radius ------------------------------------------------------------ */

static void radius_node(const frond__pu_tree *t, int32_t node, double x, double y, double r2,
                        frond_index cap, frond_index *idx, double *d2, frond_index *count)
{
  const frond__pu_node *nd = &t->nodes[node];
  if (nd->right < 0) {
    for (frond_index i = nd->begin; i < nd->end; i++) {
      double dx = t->xy[2 * i] - x, dy = t->xy[2 * i + 1] - y, d = dx * dx + dy * dy;
      if (!(d <= r2)) continue;
      if (*count < cap) {
        idx[*count] = i;
        if (d2) d2[*count] = d;
      }
      (*count)++;
    }
    return;
  }
  double off = (nd->dim == 0 ? x : y) - nd->split;
  if (off < 0 || off * off <= r2) radius_node(t, left_of(t, node), x, y, r2, cap, idx, d2, count);
  if (off >= 0 || off * off <= r2) radius_node(t, nd->right, x, y, r2, cap, idx, d2, count);
}

frond_index frond__pu_tree_radius(const frond__pu_tree *t, double x, double y, double r,
                                  frond_index cap, frond_index *idx, double *d2)
{
  frond_index count = 0;
  radius_node(t, 0, x, y, r * r, cap, idx, d2, &count);
  return count;
}

/* ---- the patches' supports ------------------------------------------------------ */

void frond__pu_tree_supports(frond__pu_tree *t)
{
  /* children have larger indices than their parent: one backward sweep */
  for (int32_t i = t->nnodes - 1; i >= 0; i--) {
    frond__pu_node *nd = &t->nodes[i];
    if (nd->right < 0) continue;
    const double *a = t->nodes[left_of(t, i)].sup, *b = t->nodes[nd->right].sup;
    nd->sup[0] = fmin(a[0], b[0]);
    nd->sup[1] = fmax(a[1], b[1]);
    nd->sup[2] = fmin(a[2], b[2]);
    nd->sup[3] = fmax(a[3], b[3]);
  }
}

void frond__pu_tree_cover(const frond__pu_tree *t, double x, double y,
                          void (*visit)(void *ctx, int32_t leaf), void *ctx)
{
  int32_t stack[FROND__PU_DEPTH_MAX + 2];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    int32_t node = stack[--top];
    const frond__pu_node *nd = &t->nodes[node];
    if (!(x >= nd->sup[0] && x <= nd->sup[1] && y >= nd->sup[2] && y <= nd->sup[3])) continue;
    if (nd->right < 0) {
      visit(ctx, nd->dim);
      continue;
    }
    stack[top++] = nd->right;
    stack[top++] = left_of(t, node);
  }
}

/* ---- refinement ----------------------------------------------------------------- */

static int32_t depth_of(const frond__pu_tree *t, int32_t node)
{
  const frond__pu_node *nd = &t->nodes[node];
  if (nd->right < 0) return 0;
  int32_t a = depth_of(t, nd->left), b = depth_of(t, nd->right);
  return 1 + (a > b ? a : b);
}

/* A cell next to much denser sites (a large cell beside a cluster) would
 * give a patch of overlap x its half-diagonal holding more than kmax sites,
 * which its fit could not all take, and a patch must interpolate every site
 * its support holds.  Such cells are split at their midpoints, children
 * empty or not, until each patch disc holds at most kmax sites.  Sites too
 * clustered for the depth the searches allow are refused. */
static frond_status refine(frond__pu_tree *t, double overlap, int kmax, frond_error *err)
{
  int32_t *work = frond__malloc_array(t->capacity, sizeof *work);
  if (!work) return frond__fail(err, FROND_ERR_NOMEM, "out of memory for pu-rbf's tree");
  int32_t top = 0, cap = t->capacity;
  for (int32_t i = 0; i < t->nnodes; i++)
    if (t->nodes[i].right < 0) work[top++] = i;
  frond_status st = FROND_OK;
  while (top > 0 && st == FROND_OK) {
    int32_t node = work[--top];
    double cell[4];
    memcpy(cell, t->nodes[node].sup, sizeof cell);
    double w = cell[1] - cell[0], h = cell[3] - cell[2];
    double cx = 0.5 * (cell[0] + cell[1]), cy = 0.5 * (cell[2] + cell[3]);
    double r = overlap * 0.5 * hypot(w, h);
    if (!(w > 0 || h > 0) || frond__pu_tree_radius(t, cx, cy, r, 0, NULL, NULL) <= kmax) continue;
    if (t->nnodes + 2 > t->capacity || top + 2 > cap) {
      int32_t grow = t->capacity + t->capacity / 2 + 16;
      frond__pu_node *nodes = realloc(t->nodes, sizeof *nodes * (size_t)grow);
      int32_t *wk = realloc(work, sizeof *wk * (size_t)grow);
      if (nodes) t->nodes = nodes;
      if (wk) work = wk;
      if (!nodes || !wk) {
        st = frond__fail(err, FROND_ERR_NOMEM, "out of memory for pu-rbf's tree");
        break;
      }
      t->capacity = cap = grow;
    }
    int dim = w >= h ? 0 : 1;
    double s = 0.5 * (cell[2 * dim] + cell[2 * dim + 1]);
    frond_index b = t->nodes[node].begin, e = t->nodes[node].end;
    frond_index mid = b < e ? partition(t, b, e, dim, s) : b;
    int32_t left = split_node(t, node, dim, s, mid), right = left + 1;
    memcpy(t->nodes[left].sup, cell, sizeof cell);
    memcpy(t->nodes[right].sup, cell, sizeof cell);
    t->nodes[left].sup[2 * dim + 1] = s;
    t->nodes[right].sup[2 * dim] = s;
    work[top++] = left;
    work[top++] = right;
    t->nleaves++;
  }
  free(work);
  if (st < 0) return st;
  /* the leaves renumbered in node order */
  t->nleaves = 0;
  for (int32_t i = 0; i < t->nnodes; i++)
    if (t->nodes[i].right < 0) t->nodes[i].dim = t->nleaves++;
  if (depth_of(t, 0) > FROND__PU_DEPTH_MAX)
    return frond__fail(err, FROND_ERR_INVALID,
                       "pu-rbf: the sites are too clustered for its tree (depth over %d)",
                       FROND__PU_DEPTH_MAX);
  return FROND_OK;
}
