/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Point sets: creation, accessors, coincident-site detection. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "points_impl.h"

frond_status frond__points_adopt(frond_points **out, frond_index n, int nvalues, double *xy,
                                 double *values, frond_error *err)
{
  frond_points *p = malloc(sizeof *p);
  if (!p) {
    free(xy);
    free(values);
    return frond__fail(err, FROND_ERR_NOMEM, "out of memory for a point set of %lld sites",
                       (long long)n);
  }
  p->n = n;
  p->nvalues = nvalues;
  p->xy = xy;
  p->values = nvalues > 0 ? values : NULL;
  if (nvalues == 0) free(values);
  *out = p;
  return FROND_OK;
}

frond_status frond_points_create(frond_points **out, frond_index n, int nvalues,
                                 const double *xy, const double *values, frond_error *err)
{
  frond_error_clear(err);
  if (!out) return frond__fail(err, FROND_ERR_INVALID, "points_create: out is NULL");
  *out = NULL;
  if (n < 0)
    return frond__fail(err, FROND_ERR_INVALID, "points_create: negative count %lld",
                       (long long)n);
  if (nvalues < 0)
    return frond__fail(err, FROND_ERR_INVALID, "points_create: negative value count %d",
                       nvalues);
  if (n < 1) return frond__fail(err, FROND_ERR_TOO_FEW, "points_create: no sites");
  if (!xy) return frond__fail(err, FROND_ERR_INVALID, "points_create: xy is NULL");
  if (nvalues > 0 && !values)
    return frond__fail(err, FROND_ERR_INVALID, "points_create: values is NULL but nvalues is %d",
                       nvalues);
  if (n > INT64_MAX / 2 || (nvalues > 0 && n > INT64_MAX / nvalues))
    return frond__fail(err, FROND_ERR_RANGE, "points_create: %lld sites overflow the index type",
                       (long long)n);

  for (frond_index k = 0; k < 2 * n; k++) {
    if (!isfinite(xy[k]))
      return frond__fail(err, FROND_ERR_INVALID,
                         "points_create: xy[%lld] (%c of site %lld) is not finite",
                         (long long)k, k % 2 ? 'y' : 'x', (long long)(k / 2));
  }
  for (frond_index k = 0; k < n * nvalues; k++) {
    if (!isfinite(values[k]))
      return frond__fail(err, FROND_ERR_INVALID,
                         "points_create: values[%lld] (column %lld of site %lld) is not finite",
                         (long long)k, (long long)(k / n), (long long)(k % n));
  }

  double *xy_copy = frond__malloc_array(2 * n, sizeof(double));
  double *val_copy = nvalues > 0 ? frond__malloc_array(n * nvalues, sizeof(double)) : NULL;
  if (!xy_copy || (nvalues > 0 && !val_copy)) {
    free(xy_copy);
    free(val_copy);
    return frond__fail(err, FROND_ERR_NOMEM, "points_create: out of memory for %lld sites",
                       (long long)n);
  }
  memcpy(xy_copy, xy, sizeof(double) * 2 * (size_t)n);
  if (nvalues > 0) memcpy(val_copy, values, sizeof(double) * (size_t)(n * nvalues));
  return frond__points_adopt(out, n, nvalues, xy_copy, val_copy, err);
}

void frond_points_destroy(frond_points **p)
{
  if (!p || !*p) return;
  free((*p)->xy);
  free((*p)->values);
  free(*p);
  *p = NULL;
}

frond_index frond_points_count(const frond_points *p) { return p ? p->n : 0; }
int frond_points_nvalues(const frond_points *p) { return p ? p->nvalues : 0; }
const double *frond_points_xy(const frond_points *p) { return p ? p->xy : NULL; }
const double *frond_points_values(const frond_points *p) { return p ? p->values : NULL; }

/* ---- coincident sites ---------------------------------------------------------------------
 *
 * Sorting all sites by (x, y) with qsort took about half the time of reading
 * a 200,000-line file, so sites are grouped by a 32-bit hash of their
 * coordinates first: a stable radix sort of (hash, index) words in three
 * passes brings equal sites together in input order, and only a run of equal
 * hashes holding different sites (a collision, or crafted input) is sorted by
 * coordinates with qsort.  The worst case stays O(n log n). */

/* qsort has no context argument (qsort_r is not portable), so the keys carry
 * their coordinates; the index breaks ties so that the order does not depend
 * on the C library's sorting algorithm. */
typedef struct site_key {
  double x, y;
  frond_index i;
} site_key;

static int site_key_cmp(const void *pa, const void *pb)
{
  const site_key *a = pa, *b = pb;
  if (a->x < b->x) return -1;
  if (a->x > b->x) return 1;
  if (a->y < b->y) return -1;
  if (a->y > b->y) return 1;
  return (a->i > b->i) - (a->i < b->i);
}

/* Group the m sites of keys (sorted here) into rep[]; returns the number of groups. */
static frond_index group_sorted(site_key *keys, frond_index m, frond_index *rep)
{
  qsort(keys, (size_t)m, sizeof *keys, site_key_cmp);
  frond_index groups = 0;
  for (frond_index k = 0; k < m;) {
    frond_index end = k + 1;
    /* == rather than memcmp: -0.0 and 0.0 are the same site. */
    while (end < m && keys[end].x == keys[k].x && keys[end].y == keys[k].y) end++;
    for (frond_index j = k; j < end; j++) rep[keys[j].i] = keys[k].i;
    groups++;
    k = end;
  }
  return groups;
}

static uint64_t mix64(uint64_t h)
{
  h = (h ^ (h >> 30)) * UINT64_C(0xbf58476d1ce4e5b9);
  h = (h ^ (h >> 27)) * UINT64_C(0x94d049bb133111eb);
  return h ^ (h >> 31);
}

static uint32_t site_hash(double x, double y)
{
  uint64_t kx, ky;
  /* Equal sites must hash alike, and -0.0 == 0.0. */
  if (x == 0) x = 0;
  if (y == 0) y = 0;
  memcpy(&kx, &x, sizeof kx);
  memcpy(&ky, &y, sizeof ky);
  /* Mixing x before combining matters: a linear combination of the two bit
   * patterns collided for a tenth of the sites of a regular grid. */
  return (uint32_t)(mix64(mix64(kx) ^ ky) >> 32);
}

#define RADIX_BITS 11
#define RADIX_SIZE (1 << RADIX_BITS)

frond_index frond__points_coincident(const double *xy, frond_index n, frond_index *rep)
{
  if (n <= 0) return 0;
  if ((uint64_t)n > UINT32_MAX) {
    /* The packed (hash, index) words hold 32-bit indices; sort everything instead. */
    site_key *keys = frond__malloc_array(n, sizeof *keys);
    if (!keys) return -1;
    for (frond_index i = 0; i < n; i++) keys[i] = (site_key){xy[2 * i], xy[2 * i + 1], i};
    frond_index groups = group_sorted(keys, n, rep);
    free(keys);
    return groups;
  }

  uint64_t *a = frond__malloc_array(n, sizeof *a), *b = frond__malloc_array(n, sizeof *b);
  size_t(*count)[RADIX_SIZE] = calloc(3, sizeof *count);
  if (!a || !b || !count) {
    free(a);
    free(b);
    free(count);
    return -1;
  }
  for (frond_index i = 0; i < n; i++) {
    uint32_t h = site_hash(xy[2 * i], xy[2 * i + 1]);
    a[i] = (uint64_t)h << 32 | (uint64_t)i;
    count[0][h & (RADIX_SIZE - 1)]++;
    count[1][(h >> RADIX_BITS) & (RADIX_SIZE - 1)]++;
    count[2][h >> 2 * RADIX_BITS]++;
  }
  for (int pass = 0; pass < 3; pass++) {
    int shift = 32 + pass * RADIX_BITS;
    size_t *c = count[pass], sum = 0;
    if (c[(a[0] >> shift) & (RADIX_SIZE - 1)] == (size_t)n) continue; /* one bucket: no-op */
    for (int d = 0; d < RADIX_SIZE; d++) {
      size_t t = c[d];
      c[d] = sum;
      sum += t;
    }
    for (frond_index i = 0; i < n; i++) b[c[(a[i] >> shift) & (RADIX_SIZE - 1)]++] = a[i];
    uint64_t *t = a;
    a = b;
    b = t;
  }
  free(b);
  free(count);

  frond_index groups = 0;
  int failed = 0;
  for (frond_index k = 0; k < n;) {
    frond_index end = k + 1;
    while (end < n && a[end] >> 32 == a[k] >> 32) end++;
    /* The sort is stable, so a run lists its sites in input order. */
    frond_index first = (frond_index)(a[k] & UINT32_MAX);
    double x = xy[2 * first], y = xy[2 * first + 1];
    frond_index j = k + 1;
    while (j < end) {
      frond_index i = (frond_index)(a[j] & UINT32_MAX);
      if (xy[2 * i] != x || xy[2 * i + 1] != y) break;
      j++;
    }
    if (j == end) {
      for (j = k; j < end; j++) rep[a[j] & UINT32_MAX] = first;
      groups++;
    } else {
      site_key *keys = frond__malloc_array(end - k, sizeof *keys);
      if (!keys) {
        failed = 1;
        break;
      }
      for (j = k; j < end; j++) {
        frond_index i = (frond_index)(a[j] & UINT32_MAX);
        keys[j - k] = (site_key){xy[2 * i], xy[2 * i + 1], i};
      }
      groups += group_sorted(keys, end - k, rep);
      free(keys);
    }
    k = end;
  }
  free(a);
  return failed ? -1 : groups;
}

/* Coincident sites hash alike, so when no two 32-bit hashes are equal no two
 * sites coincide: the hashes alone are sorted (three radix passes, 8 bytes a
 * site), and only the sites whose hash is shared (about n^2 / 2^33 of them
 * for distinct sites: 12,000 of 10^7) are compared by coordinates. */
int frond__points_any_coincident(const double *xy, frond_index n)
{
  if (n < 2) return 0;
  if ((uint64_t)n > UINT32_MAX) return 1;
  uint32_t *a = frond__malloc_array(n, sizeof *a), *b = frond__malloc_array(n, sizeof *b);
  size_t(*count)[RADIX_SIZE] = calloc(3, sizeof *count);
  if (!a || !b || !count) {
    free(a);
    free(b);
    free(count);
    return -1;
  }
  for (frond_index i = 0; i < n; i++) {
    uint32_t h = site_hash(xy[2 * i], xy[2 * i + 1]);
    a[i] = h;
    count[0][h & (RADIX_SIZE - 1)]++;
    count[1][(h >> RADIX_BITS) & (RADIX_SIZE - 1)]++;
    count[2][h >> 2 * RADIX_BITS]++;
  }
  for (int pass = 0; pass < 3; pass++) {
    int shift = pass * RADIX_BITS;
    size_t *c = count[pass], sum = 0;
    if (c[(a[0] >> shift) & (RADIX_SIZE - 1)] == (size_t)n) continue;
    for (int d = 0; d < RADIX_SIZE; d++) {
      size_t t = c[d];
      c[d] = sum;
      sum += t;
    }
    for (frond_index i = 0; i < n; i++) b[c[(a[i] >> shift) & (RADIX_SIZE - 1)]++] = a[i];
    uint32_t *t = a;
    a = b;
    b = t;
  }
  free(count);
  /* the shared hashes, each once, in increasing order */
  frond_index nd = 0;
  for (frond_index k = 1; k < n; k++)
    if (a[k] == a[k - 1] && (nd == 0 || b[nd - 1] != a[k])) b[nd++] = a[k];
  free(a);
  if (nd == 0) {
    free(b);
    return 0;
  }
  /* a bitmap of the shared hashes' top 23 bits passes few others to the search */
  enum { FILTER_SHIFT = 9, FILTER_WORDS = (1 << (32 - FILTER_SHIFT)) / 64 };
  uint64_t *filter = calloc(FILTER_WORDS, sizeof *filter);
  frond_index m = 0, cap = 2 * nd;
  site_key *keys = frond__malloc_array(cap, sizeof *keys);
  int result = -1;
  if (!filter || !keys) goto done;
  for (frond_index k = 0; k < nd; k++)
    filter[b[k] >> FILTER_SHIFT >> 6] |= UINT64_C(1) << (b[k] >> FILTER_SHIFT & 63);
  for (frond_index i = 0; i < n; i++) {
    double x = xy[2 * i], y = xy[2 * i + 1];
    uint32_t h = site_hash(x, y);
    if (!(filter[h >> FILTER_SHIFT >> 6] >> (h >> FILTER_SHIFT & 63) & 1)) continue;
    frond_index lo = 0, hi = nd; /* b[lo] <= h < b[hi] */
    while (hi - lo > 1) {
      frond_index mid = lo + (hi - lo) / 2;
      if (b[mid] <= h) lo = mid;
      else hi = mid;
    }
    if (b[lo] != h) continue;
    if (m == cap) {
      site_key *t = cap < INT64_MAX / 2 ? realloc(keys, sizeof *keys * (size_t)(2 * cap)) : NULL;
      if (!t) goto done;
      keys = t;
      cap *= 2;
    }
    keys[m++] = (site_key){x, y, i};
  }
  qsort(keys, (size_t)m, sizeof *keys, site_key_cmp);
  result = 0;
  for (frond_index k = 1; k < m && !result; k++)
    result = keys[k].x == keys[k - 1].x && keys[k].y == keys[k - 1].y;
done:
  free(filter);
  free(keys);
  free(b);
  return result;
}

void frond__format_double(char *buf, size_t size, double v)
{
  if (!buf || size == 0) return;
  char s[FROND_DOUBLE_CHARS];
  frond_format_double(s, v);
  snprintf(buf, size, "%s", s);
}

frond_status frond_points_find_duplicate(const frond_points *p, frond_index *first,
                                         frond_index *second, frond_error *err)
{
  frond_error_clear(err);
  if (first) *first = -1;
  if (second) *second = -1;
  if (!p) return frond__fail(err, FROND_ERR_INVALID, "points_find_duplicate: points is NULL");

  int some = frond__points_any_coincident(p->xy, p->n);
  if (some == 0) return FROND_OK;
  frond_index *rep = some > 0 ? frond__malloc_array(p->n, sizeof *rep) : NULL;
  if (!rep || frond__points_coincident(p->xy, p->n, rep) < 0) {
    free(rep);
    return frond__fail(err, FROND_ERR_NOMEM, "points_find_duplicate: out of memory for %lld sites",
                       (long long)p->n);
  }
  /* Report the earliest repeat, which is what a user scanning the input meets first. */
  frond_index a = -1, b = -1;
  for (frond_index i = 0; i < p->n; i++) {
    if (rep[i] != i) {
      a = rep[i];
      b = i;
      break;
    }
  }
  free(rep);
  if (b < 0) return FROND_OK;

  char sx[32], sy[32];
  frond__format_double(sx, sizeof sx, p->xy[2 * b]);
  frond__format_double(sy, sizeof sy, p->xy[2 * b + 1]);
  if (first) *first = a;
  if (second) *second = b;
  return frond__fail(err, FROND_ERR_DUPLICATE, "duplicate sites %lld and %lld: (%s, %s)",
                     (long long)a, (long long)b, sx, sy);
}
