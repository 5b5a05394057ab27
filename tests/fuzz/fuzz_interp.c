/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Fuzz the interpolation entry point, frond_interp, for the schemes linear,
 * ct-nielson, ct-lsq, ct-rbf-local, rbf and pu-rbf on small site sets decoded from
 * the input: 3..40 sites, generic, exactly or nearly collinear, with
 * repeated sites, or on a lattice; all coordinates times 2^e with e in
 * [-1000, 990]; values from a plane a + b x + c y, from the input, constant
 * or quadratic, times 2^ev with ev in [-100, 100].  Kernels, degrees, how c
 * is chosen (a fixed c mostly, so that no Rippa search runs) and the solver
 * are picked by the input too; pu-rbf, which refuses any solver but its own
 * unless a shape strategy chooses c per patch, is given one half the time
 * (the bit that picks ct's reduced element), so that its default, phs3 with
 * its own solver, is fuzzed.
 *
 * A refusal (negative status, with a message) is an allowed outcome.  A fit
 * that succeeds must keep its promises, or the target aborts:
 *   - at the sites its values are the data: to rounding for the
 *     triangulated schemes (their vertex values are the data by
 *     construction), and for rbf to its condition estimate (64 n eps /
 *     rcond of the values' magnitude) when it reports no warning (a warning,
 *     status > 0, says the system was ill-conditioned or truncated, and then
 *     the fit need not interpolate);
 *   - its values at queries inside the hull are finite (the triangulated
 *     schemes: centroids of the fit's triangles that lie in them exactly),
 *     unless a fit that warned declines them (NaN) with a warning of the
 *     evaluation's own;
 *   - data from a plane are reproduced, at the queries, by every scheme
 *     that claims it: linear always; when they report no warning, ct-nielson
 *     and ct-lsq (their estimators are exact for linear data) where no
 *     vertex's small system is near the rank-one threshold below which they
 *     leave the gradient across it at zero, ct-rbf-local with a polynomial
 *     of degree >= 1 where no stencil is near the threshold below which it
 *     drops the degree, rbf with degree >= 1, and pu-rbf with degree >= 1
 *     and a kernel without a length scale.  The tolerances are rounding
 *     amplified by what conditions each result: a triangle's shape, the
 *     estimators' systems, the RBF's condition estimate; for pu-rbf, whose
 *     sites within 1e-13 of the box's diagonal of a line count as on it,
 *     also the plane's change over a few times that.
 *
 * Input bytes: scheme and element, kernel and degree, shape and solver,
 * coordinate exponent, site count, layout and data kind, value exponent,
 * plane coefficients, then per-site bytes. */
#include "fuzz_util.h"

#include <float.h>
#include <math.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

enum { NMIN = 3, NMAX = 40, QMAX = 2 * 3 * NMAX };

static const char *const schemes[] = {"linear", "ct-nielson", "ct-lsq", "ct-rbf-local", "rbf",
                                      "pu-rbf"};
enum { SCHEME_RBF = 4, SCHEME_PU = 5 };
static const char *const kernels[] = {"mq", "imq", "gaussian", "tps", "phs3", "phs5", "wendland-c2"};
static const char *const solvers[] = {"tsvd", "lu", "ldlt"};
#define COUNT(a) ((int)(sizeof(a) / sizeof((a)[0])))

typedef struct problem {
  int scheme, reduced, kernel, degree, shape, solver, e, ev, layout, kind;
  double cexp;     /* c = 2^(e + cexp) when fixed */
  double a, b, c;  /* the plane (and the quadratic's linear part) */
  frond_index n;
  double xy[2 * NMAX], uv[2 * NMAX], f[NMAX]; /* uv: xy before the scaling */
} problem;

static double plane_or_quadratic(const problem *p, double u, double v)
{
  double s = p->a + p->b * u + p->c * v;
  if (p->kind == 3) s += u * u - 2 * u * v + 0.5 * v * v;
  return ldexp(s, p->ev);
}

static void decode(fuzz_bytes *in, problem *p)
{
  unsigned b = fuzz_byte(in);
  p->scheme = b % COUNT(schemes);
  p->reduced = (b / COUNT(schemes)) % 2; /* and for pu-rbf: a solver is given */
  b = fuzz_byte(in);
  p->kernel = b % COUNT(kernels);
  p->degree = (int)((b / COUNT(kernels)) % 5) - 2; /* -2: the kernel's minimum */
  b = fuzz_byte(in);
  p->shape = b % 8; /* 0 auto, 1 franke, 2 hardy, else a fixed c */
  p->cexp = (double)((b / 8) % 10) - 7;
  p->solver = (b / 80) % COUNT(solvers);
  p->e = -1000 + (int)(fuzz_byte(in) * 1990u / 255u);
  p->n = NMIN + fuzz_byte(in) % (NMAX - NMIN + 1);
  b = fuzz_byte(in);
  p->layout = b % 4; /* generic, collinear, repeats, lattice */
  p->kind = (b / 4) % 4; /* plane, from the input, constant, quadratic */
  p->ev = (int)(fuzz_byte(in) * 200u / 255u) - 100;
  p->a = ((double)fuzz_byte(in) - 128) / 32;
  p->b = ((double)fuzz_byte(in) - 128) / 32;
  p->c = ((double)fuzz_byte(in) - 128) / 32;

  double *uv = p->uv;
  if (p->layout == 1) {
    /* exactly collinear (dyadic steps along a dyadic direction), the last
     * site nudged off the line by 2^-k when k < 60 */
    double dx = (double)(fuzz_byte(in) % 16) / 16, dy = (double)(fuzz_byte(in) % 16) / 16;
    if (dx == 0 && dy == 0) dx = 1.0 / 16;
    unsigned nudge = fuzz_byte(in);
    for (frond_index i = 0; i < p->n; i++) {
      double t = (double)fuzz_byte(in) / 16;
      uv[2 * i] = t * dx;
      uv[2 * i + 1] = t * dy;
    }
    if (nudge % 64 < 60) {
      double d = ldexp(1, -(int)(nudge % 64));
      if (dy != 0) uv[2 * p->n - 2] += d; /* across any line but a horizontal one */
      else uv[2 * p->n - 1] += d;
    }
  } else if (p->layout == 3) {
    int side = 2 + (int)(fuzz_byte(in) % 6);
    if (p->n > side * side) p->n = side * side;
    for (frond_index i = 0; i < p->n; i++) {
      uv[2 * i] = (double)(i % side) / side;
      uv[2 * i + 1] = (double)(i / side) / side;
    }
  } else {
    for (frond_index i = 0; i < p->n; i++) {
      uv[2 * i] = fuzz_u16(in) / 65536.0;
      uv[2 * i + 1] = fuzz_u16(in) / 65536.0;
    }
    if (p->layout == 2)
      for (frond_index i = 1; i < p->n; i++) {
        unsigned r = fuzz_byte(in);
        if (r & 1) {
          frond_index j = (frond_index)(r >> 1) % i;
          uv[2 * i] = uv[2 * j];
          uv[2 * i + 1] = uv[2 * j + 1];
        }
      }
  }
  for (frond_index i = 0; i < p->n; i++) {
    p->xy[2 * i] = ldexp(uv[2 * i], p->e);
    p->xy[2 * i + 1] = ldexp(uv[2 * i + 1], p->e);
    /* the data belong where the site is: scaling into the subnormals rounds */
    uv[2 * i] = ldexp(p->xy[2 * i], -p->e);
    uv[2 * i + 1] = ldexp(p->xy[2 * i + 1], -p->e);
    if (p->kind == 1) p->f[i] = ldexp(((double)fuzz_byte(in) - 128) / 64, p->ev);
    else if (p->kind == 2) p->f[i] = ldexp(p->a, p->ev);
    else p->f[i] = plane_or_quadratic(p, uv[2 * i], uv[2 * i + 1]);
  }
}

/* Set up the interpolator; a refusal here is allowed (returns < 0). */
static frond_status configure(frond_interp *it, const problem *p)
{
  frond_status st = FROND_OK;
  int triangulated_ct = p->scheme >= 1 && p->scheme <= 3;
  if (triangulated_ct && p->reduced) st = frond_interp_set_option(it, "element", "reduced");
  if (p->scheme < 3) return st; /* no RBF in linear, nielson, lsq */
  const frond_kernel *k = frond_kernel_by_name(kernels[p->kernel]);
  if (st >= 0) st = frond_interp_set_kernel(it, k);
  if (st >= 0 && p->degree != -2) st = frond_interp_set_degree(it, p->degree);
  if (st >= 0 && p->shape == 1) st = frond_interp_set_shape(it, frond_shape_franke);
  if (st >= 0 && p->shape == 2) st = frond_interp_set_shape(it, frond_shape_hardy);
  if (st >= 0 && p->shape >= 3 && k->uses_c) st = frond_interp_set_c(it, ldexp(1, p->e + (int)p->cexp));
  /* pu-rbf takes its own solver unless told (with phs and tps, always) */
  if (st >= 0 && (p->scheme != SCHEME_PU || p->reduced))
    st = frond_interp_set_solver(it, frond_solver_by_name(solvers[p->solver]));
  return st;
}

/* Inside or on triangle t, by the exact predicate. */
static int in_triangle(const double *xy, const frond_index *t, const double q[2])
{
  const double *a = xy + 2 * t[0], *b = xy + 2 * t[1], *c = xy + 2 * t[2];
  double u = frond_orient2d(a, b, q), v = frond_orient2d(b, c, q), w = frond_orient2d(c, a, q);
  return u >= 0 && v >= 0 && w >= 0; /* the fit's triangles are counter-clockwise */
}

/* How much rounding in a triangle's barycentric coordinates is amplified:
 * its longest edge squared over twice its area (1.15 when equilateral,
 * huge for the slivers of nearly collinear sites).  Values inside a
 * triangle are good to about eps times this, not to eps. */
static double amplification(const double *xy, const frond_index *t)
{
  const double *a = xy + 2 * t[0], *b = xy + 2 * t[1], *c = xy + 2 * t[2];
  /* relative to a and in units of the largest difference, so that neither
   * the squares nor orient2d's own rescaling at extreme scales get in the way */
  double s = fmax(fmax(fabs(b[0] - a[0]), fabs(b[1] - a[1])), fmax(fabs(c[0] - a[0]), fabs(c[1] - a[1])));
  if (!(s > 0)) return INFINITY;
  double p0[2] = {0, 0}, p1[2] = {(b[0] - a[0]) / s, (b[1] - a[1]) / s},
         p2[2] = {(c[0] - a[0]) / s, (c[1] - a[1]) / s};
  double l2 = fmax(fmax(p1[0] * p1[0] + p1[1] * p1[1], p2[0] * p2[0] + p2[1] * p2[1]),
                   (p2[0] - p1[0]) * (p2[0] - p1[0]) + (p2[1] - p1[1]) * (p2[1] - p1[1]));
  double area2 = fabs(frond_orient2d(p0, p1, p2));
  return area2 > 0 ? l2 / area2 : INFINITY;
}

/* Query points inside the hull (and their unscaled positions): centroids of
 * the fit's triangles, or for rbf and pu-rbf midpoints and centroids of the
 * sites (for pu-rbf kept inside the sites' box).
 * kappa[i]: the amplification of query i's triangle (0 for rbf). */
static frond_index queries(const frond_interp *it, const problem *p, double *q, double *quv,
                           double *kappa)
{
  frond_index m = 0;
  const frond_mesh *mesh = frond_interp_mesh(it);
  if (mesh) {
    const double *xy = frond_mesh_xy(mesh);
    const frond_index *tri = frond_mesh_triangles(mesh);
    for (frond_index t = 0; t < frond_mesh_ntriangles(mesh) && m < QMAX; t++) {
      const frond_index *v = tri + 3 * t;
      for (int d = 0; d < 2; d++) {
        q[2 * m + d] = (xy[2 * v[0] + d] + xy[2 * v[1] + d] + xy[2 * v[2] + d]) / 3;
        quv[2 * m + d] = ldexp(q[2 * m + d], -p->e);
      }
      kappa[m] = amplification(xy, v);
      if (in_triangle(xy, v, q + 2 * m)) m++;
    }
    return m;
  }
  for (frond_index i = 0; i < p->n && m + 2 <= QMAX; i++) {
    frond_index j = (i + 1) % p->n, k = (i + 2) % p->n;
    for (int d = 0; d < 2; d++) {
      quv[2 * m + d] = (p->uv[2 * i + d] + p->uv[2 * j + d]) / 2;
      quv[2 * m + 2 + d] = (p->uv[2 * i + d] + p->uv[2 * j + d] + p->uv[2 * k + d]) / 3;
    }
    for (int d = 0; d < 4; d++) {
      q[2 * m + d] = ldexp(quv[2 * m + d], p->e);
      quv[2 * m + d] = ldexp(q[2 * m + d], -p->e);
    }
    kappa[m] = kappa[m + 1] = 0;
    m += 2;
  }
  if (p->scheme == SCHEME_PU) {
    /* pu-rbf's region is the sites' bounding box, closed: a centroid of
     * three equal coordinates can round an ulp past it */
    double lo[2] = {p->xy[0], p->xy[1]}, hi[2] = {p->xy[0], p->xy[1]};
    for (frond_index i = 1; i < p->n; i++)
      for (int d = 0; d < 2; d++)
        lo[d] = fmin(lo[d], p->xy[2 * i + d]), hi[d] = fmax(hi[d], p->xy[2 * i + d]);
    for (frond_index i = 0; i < m; i++)
      for (int d = 0; d < 2; d++) {
        q[2 * i + d] = fmin(fmax(q[2 * i + d], lo[d]), hi[d]);
        quv[2 * i + d] = ldexp(q[2 * i + d], -p->e);
      }
  }
  return m;
}

/* The smallest eigenvalue of the symmetric [q0 q1; q1 q2] over the largest
 * (0 when the largest is not positive), as the estimators take it. */
static double sym2_ratio(double q0, double q1, double q2)
{
  double half_tr = 0.5 * (q0 + q2), dd = 0.5 * (q0 - q2), rad = sqrt(dd * dd + q1 * q1);
  double lmax = half_tr + rad, lmin = half_tr - rad;
  return lmax > 0 ? fmax(lmin, 0) / lmax : 0;
}

/* The same for a symmetric 3 x 3 matrix, by Jacobi rotations. */
static double sym3_ratio(double a[3][3])
{
  for (int sweep = 0; sweep < 50; sweep++) {
    double off = fabs(a[0][1]) + fabs(a[0][2]) + fabs(a[1][2]);
    if (!(off > 1e-300)) break;
    for (int p = 0; p < 2; p++)
      for (int q = p + 1; q < 3; q++) {
        if (a[p][q] == 0) continue;
        double theta = (a[q][q] - a[p][p]) / (2 * a[p][q]);
        double t = (theta >= 0 ? 1 : -1) / (fabs(theta) + sqrt(theta * theta + 1));
        double c = 1 / sqrt(t * t + 1), sn = t * c;
        for (int k = 0; k < 3; k++) { /* columns p, q */
          double akp = a[k][p], akq = a[k][q];
          a[k][p] = c * akp - sn * akq;
          a[k][q] = sn * akp + c * akq;
        }
        for (int k = 0; k < 3; k++) { /* rows p, q */
          double apk = a[p][k], aqk = a[q][k];
          a[p][k] = c * apk - sn * aqk;
          a[q][k] = sn * apk + c * aqk;
        }
      }
  }
  double lo = fmin(a[0][0], fmin(a[1][1], a[2][2])), hi = fmax(a[0][0], fmax(a[1][1], a[2][2]));
  return hi > 0 ? fmax(lo, 0) / hi : 0;
}

/* What the fit's mesh says about how well its gradients can be estimated.
 *   height: the site set's extent over the smallest triangle height (a
 *     vertex gradient from a sliver of height w is off by about eps |f| / w,
 *     and a triangle of size L that uses it by eps |f| L / w);
 *   nielson, lsq: the smallest, over the vertices, ratio of the eigenvalues
 *     of the 2 x 2 matrix that ct-nielson's network and ct-lsq's linear fit
 *     solve there (each treats one below 1e-12 as rank one and leaves the
 *     gradient across it at zero, by design; above, rounding in the solve
 *     is amplified by about its inverse);
 *   local: the smallest ratio of the eigenvalues of the Gram matrix of
 *     (1, x, y) over a ct-rbf-local stencil (the nodes nearest to a
 *     triangle's vertices and centroid), below 1e-12 of which the stencil
 *     drops to a lower degree, by design. */
typedef struct mesh_quality {
  double height, nielson, lsq, local;
} mesh_quality;

enum { LOCAL_K = 5, LSQ_K = 12 };

/* Indices of the k sites nearest to (x, y), nearest first, ties by index;
 * skip (or -1) is left out. */
static int nearest(frond_index n, const double *u, double x, double y, int k, frond_index skip,
                   frond_index *idx, double *dist)
{
  int got = 0;
  for (frond_index j = 0; j < n; j++) {
    if (j == skip) continue;
    double d = hypot(u[2 * j] - x, u[2 * j + 1] - y);
    if (skip >= 0 && d == 0) continue; /* a repeat adds nothing (lsq) */
    int pos = got < k ? got++ : k;
    if (pos == k && d >= dist[k - 1]) continue;
    if (pos == k) pos = k - 1;
    while (pos > 0 && dist[pos - 1] > d) {
      dist[pos] = dist[pos - 1];
      idx[pos] = idx[pos - 1];
      pos--;
    }
    dist[pos] = d;
    idx[pos] = j;
  }
  return got;
}

static mesh_quality quality(const frond_interp *it)
{
  mesh_quality q = {0, 1, 1, 1};
  const frond_mesh *mesh = frond_interp_mesh(it);
  if (!mesh) return q;
  const double *xy = frond_mesh_xy(mesh);
  const frond_index *tri = frond_mesh_triangles(mesh);
  frond_index n = frond_mesh_npoints(mesh), nt = frond_mesh_ntriangles(mesh);
  double lo[2] = {xy[0], xy[1]}, hi[2] = {xy[0], xy[1]};
  for (frond_index i = 1; i < n; i++)
    for (int d = 0; d < 2; d++) lo[d] = fmin(lo[d], xy[2 * i + d]), hi[d] = fmax(hi[d], xy[2 * i + d]);
  double ext = fmax(hi[0] - lo[0], hi[1] - lo[1]);
  if (!(ext > 0) || n > NMAX) {
    q.height = INFINITY, q.nielson = q.lsq = q.local = 0;
    return q;
  }
  /* in units of the extent: no under- or overflow at any scale */
  double u[2 * NMAX];
  for (frond_index i = 0; i < n; i++)
    for (int d = 0; d < 2; d++) u[2 * i + d] = (xy[2 * i + d] - lo[d]) / ext;
  static unsigned char adj[NMAX][NMAX];
  memset(adj, 0, sizeof adj);
  for (frond_index t = 0; t < nt; t++) {
    const frond_index *v = tri + 3 * t;
    const double *a = u + 2 * v[0], *b = u + 2 * v[1], *c = u + 2 * v[2];
    double p0[2] = {0, 0}, p1[2] = {b[0] - a[0], b[1] - a[1]}, p2[2] = {c[0] - a[0], c[1] - a[1]};
    double l = sqrt(fmax(fmax(p1[0] * p1[0] + p1[1] * p1[1], p2[0] * p2[0] + p2[1] * p2[1]),
                         (p2[0] - p1[0]) * (p2[0] - p1[0]) + (p2[1] - p1[1]) * (p2[1] - p1[1])));
    double area2 = fabs(frond_orient2d(p0, p1, p2));
    q.height = fmax(q.height, area2 > 0 ? 2 * l / area2 : INFINITY);
    for (int k = 0; k < 3; k++) adj[v[k]][v[(k + 1) % 3]] = adj[v[(k + 1) % 3]][v[k]] = 1;

    /* the rbf-local stencil of this triangle */
    frond_index st[4 * LOCAL_K], idx[LOCAL_K];
    double dist[LOCAL_K];
    int len = 0;
    for (int s = 0; s < 4; s++) {
      double cx = s < 3 ? u[2 * v[s]] : (a[0] + b[0] + c[0]) / 3;
      double cy = s < 3 ? u[2 * v[s] + 1] : (a[1] + b[1] + c[1]) / 3;
      int got = nearest(n, u, cx, cy, LOCAL_K, -1, idx, dist);
      for (int j = 0; j < got; j++) {
        int seen = 0;
        for (int r = 0; r < len && !seen; r++) seen = st[r] == idx[j];
        if (!seen) st[len++] = idx[j];
      }
    }
    double bl[2] = {INFINITY, INFINITY}, bh[2] = {-INFINITY, -INFINITY};
    for (int r = 0; r < len; r++)
      for (int d = 0; d < 2; d++) bl[d] = fmin(bl[d], u[2 * st[r] + d]), bh[d] = fmax(bh[d], u[2 * st[r] + d]);
    double cx = (bl[0] + bh[0]) / 2, cy = (bl[1] + bh[1]) / 2, sc = fmax(bh[0] - bl[0], bh[1] - bl[1]) / 2;
    double g[3][3] = {{0}};
    for (int r = 0; r < len && sc > 0; r++) {
      double pv[3] = {1, (u[2 * st[r]] - cx) / sc, (u[2 * st[r] + 1] - cy) / sc};
      for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) g[i][j] += pv[i] * pv[j];
    }
    q.local = fmin(q.local, sc > 0 ? sym3_ratio(g) : 0);
  }
  for (frond_index i = 0; i < n; i++) {
    /* nielson: sum over the edges at i of e e^T / |e|^3 */
    double a0 = 0, a1 = 0, a2 = 0;
    for (frond_index j = 0; j < n; j++) {
      if (!adj[i][j]) continue;
      double ex = u[2 * j] - u[2 * i], ey = u[2 * j + 1] - u[2 * i + 1], l = hypot(ex, ey);
      if (!(l > 0)) continue;
      double w = 1 / (l * l * l);
      a0 += w * ex * ex, a1 += w * ex * ey, a2 += w * ey * ey;
    }
    q.nielson = fmin(q.nielson, sym2_ratio(a0, a1, a2));
    /* lsq: the weighted linear fit on the 12 nearest other sites */
    frond_index idx[LSQ_K];
    double dist[LSQ_K];
    int k = nearest(n, u, u[2 * i], u[2 * i + 1], LSQ_K, i, idx, dist);
    double b0 = 0, b1 = 0, b2 = 0;
    for (int j = 0; j < k; j++) {
      double h = dist[k - 1], du = (u[2 * idx[j]] - u[2 * i]) / h, dv = (u[2 * idx[j] + 1] - u[2 * i + 1]) / h;
      double rho = dist[j] / h, sw = (1.1 - rho) / (1.1 * rho), w = sw * sw;
      b0 += w * du * du, b1 += w * du * dv, b2 += w * dv * dv;
    }
    if (k > 0) q.lsq = fmin(q.lsq, sym2_ratio(b0, b1, b2));
  }
  return q;
}

/* pu-rbf promises planes to rounding with a polynomial of degree >= 1 (its
 * default) and a kernel without a length scale (PHS, TPS: its default
 * phs3 among them).  With a c (a Gaussian at Franke's c, say) a patch may
 * be conditioned to 1e-12 and still meet its sites, off them by 1e-4: no
 * promise there. */
static int pu_claims_planes(const frond_interp *it, int degree)
{
  const frond_rbf_settings *s = frond_interp_settings(it);
  return (degree >= 1 || s->degree == FROND_DEGREE_DEFAULT) &&
         !frond_rbf_settings_kernel(s)->uses_c;
}

/* What pu-rbf's planes may miss by beyond rounding: its tree counts a site
 * within 1e-13 of the box's diagonal of a line as on it, so that a slope
 * across the line from such sites alone is lost; the fit along the line
 * then interpolates the plane's change over that distance as data along
 * it, overshooting it by up to 2.5 times (a row and a site 2^-40 off it,
 * zero on the row).  Eight times the plane's change over the tolerance. */
static double pu_line_tol(const problem *p)
{
  double lo[2] = {p->uv[0], p->uv[1]}, hi[2] = {p->uv[0], p->uv[1]};
  for (frond_index i = 1; i < p->n; i++)
    for (int d = 0; d < 2; d++)
      lo[d] = fmin(lo[d], p->uv[2 * i + d]), hi[d] = fmax(hi[d], p->uv[2 * i + d]);
  return 8 * 1e-13 * hypot(hi[0] - lo[0], hi[1] - lo[1]) * ldexp(hypot(p->b, p->c), p->ev);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  fuzz_bytes in = {data, size};
  static problem p;
  memset(&p, 0, sizeof p);
  decode(&in, &p);
  const char *name = schemes[p.scheme];

  frond_error err;
  frond_interp *it = NULL;
  FUZZ_REQUIRE(frond_interp_create(&it, frond_scheme_by_name(name), &err) == FROND_OK, "%s",
               err.message);
  frond_status st = configure(it, &p);
  if (st < 0) {
    fuzz_check_refusal(st, frond_interp_last_message(it), NULL);
    frond_interp_destroy(&it);
    return 0;
  }
  frond_points *pts = NULL;
  FUZZ_REQUIRE(frond_points_create(&pts, p.n, 1, p.xy, p.f, &err) == FROND_OK, "%s", err.message);
  const frond_status fit_st = st = frond_interp_fit(it, pts);
  frond_points_destroy(&pts);
  if (st < 0) {
    fuzz_check_refusal(st, frond_interp_last_message(it), NULL);
    frond_interp_destroy(&it);
    return 0;
  }

  double vscale = 0;
  for (frond_index i = 0; i < p.n; i++) vscale = fmax(vscale, fabs(p.f[i]));
  if (vscale == 0) vscale = DBL_MIN;
  int triangulated = p.scheme < SCHEME_RBF;
  int degree = frond_rbf_settings_degree(frond_interp_settings(it));

  /* at the sites */
  static double val[QMAX], q[2 * QMAX], quv[2 * QMAX], kappa[QMAX];
  st = frond_interp_eval(it, p.n, p.xy, val, NULL);
  FUZZ_REQUIRE(st >= 0, "%s: eval at the sites: %s", name, frond_interp_last_message(it));
  /* the global RBF solves to its condition: refit with frond_rbf (the same
   * settings give the same fit) to read the condition estimate */
  double rbf_tol = 0;
  if (p.scheme == SCHEME_RBF) {
    frond_rbf *r = NULL;
    FUZZ_REQUIRE(frond_rbf_create(&r, NULL, &err) == FROND_OK, "%s", err.message);
    FUZZ_REQUIRE(frond_rbf_set_settings(r, frond_interp_settings(it)) == FROND_OK, "%s",
                 frond_rbf_last_message(r));
    frond_status rst = frond_rbf_fit(r, p.n, p.xy, 1, p.f);
    FUZZ_REQUIRE(rst == fit_st, "frond_rbf_fit gives %d where the rbf scheme gave %d", (int)rst,
                 (int)fit_st);
    double rc = frond_rbf_rcond(r);
    rbf_tol = 1e-12 + 64 * (double)p.n * DBL_EPSILON / (rc > 0 ? rc : DBL_MIN);
    frond_rbf_destroy(&r);
  }
  /* pu-rbf: each patch holding a site meets it to 1e-9 of the patch's data,
   * its values formed as evaluation forms them (a fit with a patch that
   * does not warns), and the blend of such values does too */
  double site_tol = triangulated ? 1e-10 : p.scheme == SCHEME_PU ? 1e-6 : rbf_tol;
  int check_sites = triangulated || fit_st == 0;
  for (frond_index i = 0; i < p.n && check_sites; i++)
    FUZZ_REQUIRE(fabs(val[i] - p.f[i]) <= site_tol * vscale,
                 "%s: site %lld (%.17g, %.17g): value %.17g, data %.17g (|f| up to %g)", name,
                 (long long)i, p.xy[2 * i], p.xy[2 * i + 1], val[i], p.f[i], vscale);

  /* inside the hull */
  frond_index m = queries(it, &p, q, quv, kappa);
  st = frond_interp_eval(it, m, q, val, NULL);
  FUZZ_REQUIRE(st >= 0, "%s: eval inside: %s", name, frond_interp_last_message(it));
  /* a fit that warned may decline values (NaN) with a warning of the
   * evaluation's own; a fit that did not must give them */
  int may_decline = fit_st > 0 && st > 0;
  for (frond_index i = 0; i < m; i++)
    FUZZ_REQUIRE(isfinite(val[i]) || (may_decline && isnan(val[i])),
                 "%s: value %g inside the hull at (%.17g, %.17g) (fit status %d, eval status %d)",
                 name, val[i], q[2 * i], q[2 * i + 1], (int)fit_st, (int)st);

  /* linear precision */
  if (p.kind == 0) {
    mesh_quality mq = quality(it);
    /* held to it only where they promise it: ct-nielson and ct-lsq where no
     * vertex's system is near their rank-one threshold, ct-rbf-local where
     * no stencil is near its threshold for dropping the degree (1e-12, with
     * a margin of a thousand) */
    int claims = p.scheme == 0 ||
                 (fit_st == 0 && ((p.scheme == 1 && mq.nielson > 1e-9) || (p.scheme == 2 && mq.lsq > 1e-9) ||
                                  (p.scheme == 3 && degree >= 1 && mq.local > 1e-9) ||
                                  (p.scheme == SCHEME_RBF && degree >= 1) ||
                                  (p.scheme == SCHEME_PU && pu_claims_planes(it, degree))));
    /* pu-rbf: and a slope across a line lost to its tolerance (an absolute
     * amount: a plane zero on a row of sites has tiny values there) */
    const double line_slack = p.scheme == SCHEME_PU ? pu_line_tol(&p) : 0;
    for (frond_index i = 0; claims && i < m; i++) {
      /* rounding, amplified: for linear by the query's own triangle; for
       * the CT schemes by the worst triangle (their vertex gradients come
       * from the triangles around) and by the estimator's own systems; the
       * RBF solves to their condition, which a warning would have said was
       * poor */
      double tol;
      switch (p.scheme) {
      case 0: tol = 1e-12 + 64 * DBL_EPSILON * kappa[i]; break;
      case 1: tol = 1e-12 + 64 * DBL_EPSILON * (mq.height + 1 / mq.nielson); break;
      case 2: tol = 1e-12 + 64 * DBL_EPSILON * (mq.height + 1e4 + 1 / mq.lsq); break;
      case 3: tol = 1e-6; break;
      case SCHEME_PU: tol = 1e-6; break;
      default: tol = rbf_tol; break;
      }
      double want = plane_or_quadratic(&p, quv[2 * i], quv[2 * i + 1]);
      FUZZ_REQUIRE(fabs(val[i] - want) <= tol * vscale + line_slack,
                   "%s (degree %d): plane data not reproduced at (%.17g, %.17g): %.17g, want "
                   "%.17g (|f| up to %g; mesh: height %g, nielson %g, lsq %g, local %g)",
                   name, degree, q[2 * i], q[2 * i + 1], val[i], want, vscale, mq.height,
                   mq.nielson, mq.lsq, mq.local);
    }
  }
  frond_interp_destroy(&it);
  return 0;
}
