/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* Fuzz the key=value string layers: frond_rbf_settings_set,
 * frond_solver_options_set, frond_rbf_set_option, frond_interp_set_option
 * and frond_leaf_set_option.  The input is lines "key=value" (split at the
 * first '='; a line without one is a key with an empty value), each given to
 * every layer; byte 0 picks the interpolator's scheme and whether it then
 * fits a small fixed data set with whatever the lines set.  Every call
 * either takes its option or refuses it with a one-line message; the
 * settings' own check and the fit either pass or refuse the same way, and
 * a fit that succeeds has a finite value inside its sites' hull (or, when
 * it warned, a NaN with a warning of the evaluation's).  The fit is skipped
 * when rippa.scan asks for more than SCAN_FIT_MAX trials: up to 10,000
 * Rippa trials (per patch for ct-rbf-local) are legitimate work, seconds of
 * it, and no path of the string layers; they held a 10^6 run to 70
 * executions a second.  For the same reason the interpolator starts from
 * rippa.scan=SCAN_FIT_START, not the default 48, which the lines may
 * change like any other setting: a ct-rbf-local fit runs Rippa on every
 * vertex's patch, and 48 trials each kept the whole run near 100 a second. */
#include "fuzz_util.h"

#include <math.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

enum { LINE_MAX_BYTES = 2048, NSITES = 8, SCAN_FIT_MAX = 48 };
#define SCAN_FIT_START "5"

static void check(frond_status st, const char *message)
{
  if (st < 0) fuzz_check_refusal(st, message, NULL);
}

static void fit_small(frond_interp *it)
{
  double xy[2 * NSITES], f[NSITES];
  for (int i = 0; i < NSITES; i++) {
    /* a perturbed 4 x 2 lattice: no three sites collinear by accident */
    xy[2 * i] = (i % 4) + 0.1 * sin(3.0 * i);
    xy[2 * i + 1] = (i / 4) + 0.1 * cos(5.0 * i);
    f[i] = sin(xy[2 * i]) + xy[2 * i + 1] * xy[2 * i + 1];
  }
  frond_points *p = NULL;
  frond_error err;
  FUZZ_REQUIRE(frond_points_create(&p, NSITES, 1, xy, f, &err) == FROND_OK, "%s", err.message);
  frond_status st = frond_interp_fit(it, p);
  if (st < 0) {
    fuzz_check_refusal(st, frond_interp_last_message(it), NULL);
  } else {
    /* the centroid of the first three sites lies inside their hull; a fit
     * that warned may decline it (NaN) with a warning of the evaluation's */
    double q[2] = {(xy[0] + xy[2] + xy[8]) / 3, (xy[1] + xy[3] + xy[9]) / 3}, v = NAN;
    frond_status est = frond_interp_eval(it, 1, q, &v, NULL);
    FUZZ_REQUIRE(est >= 0, "eval after a fit: %s", frond_interp_last_message(it));
    FUZZ_REQUIRE(isfinite(v) || (st > 0 && est > 0 && isnan(v)),
                 "value %g inside the hull (fit status %d, eval status %d)", v, (int)st, (int)est);
  }
  frond_points_destroy(&p);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
  if (size < 1) return 0;
  int nschemes = 0;
  while (frond_scheme_at(nschemes)) nschemes++;
  const frond_scheme *scheme = frond_scheme_at(data[0] % nschemes);
  int fit = (data[0] / nschemes) % 2;

  frond_rbf_settings set;
  frond_rbf_settings_default(&set);
  frond_solver_options opts;
  frond_solver_options_default(&opts);
  frond_error err;
  frond_rbf *rbf = NULL;
  frond_interp *it = NULL;
  frond_leaf *leaf = NULL;
  FUZZ_REQUIRE(frond_rbf_create(&rbf, NULL, &err) == FROND_OK, "%s", err.message);
  FUZZ_REQUIRE(frond_interp_create(&it, scheme, &err) == FROND_OK, "%s", err.message);
  FUZZ_REQUIRE(frond_leaf_create(&leaf, &err) == FROND_OK, "%s", err.message);
  /* refused by the schemes without an RBF (linear, ct-nielson, ct-lsq) */
  (void)frond_interp_set_option(it, "rippa.scan", SCAN_FIT_START);

  char line[LINE_MAX_BYTES + 1];
  size_t i = 1;
  while (i < size) {
    size_t len = 0;
    while (i < size && data[i] != '\n') {
      if (len < LINE_MAX_BYTES) line[len++] = (char)data[i];
      i++;
    }
    i++; /* the '\n' */
    line[len] = '\0';
    char *key = line, *eq = strchr(line, '='), *value = eq ? eq + 1 : line + len;
    if (eq) *eq = '\0';
    check(frond_rbf_settings_set(&set, key, value, &err), err.message);
    check(frond_solver_options_set(&opts, key, value, &err), err.message);
    check(frond_rbf_set_option(rbf, key, value), frond_rbf_last_message(rbf));
    check(frond_interp_set_option(it, key, value), frond_interp_last_message(it));
    check(frond_leaf_set_option(leaf, key, value), frond_leaf_last_message(leaf));
  }
  check(frond_rbf_settings_check(&set, &err), err.message);
  check(frond_rbf_settings_check(frond_rbf_settings_of(rbf), &err), err.message);
  for (int s = 0; frond_solver_at(s); s++)
    check(frond_solver_options_check(&opts, frond_solver_at(s), &err), err.message);
  FUZZ_REQUIRE(frond_rbf_settings_kernel(&set) != NULL, "no kernel in effect");
  FUZZ_REQUIRE(frond_rbf_settings_solver(&set) != NULL, "no solver in effect");
  int degree = frond_rbf_settings_degree(&set);
  FUZZ_REQUIRE(degree >= -1 && degree <= FROND_DEGREE_MAX, "degree %d in effect", degree);
  if (fit && frond_interp_settings(it)->shape_opts.scan_points <= SCAN_FIT_MAX) fit_small(it);

  frond_rbf_destroy(&rbf);
  frond_interp_destroy(&it);
  frond_leaf_destroy(&leaf);
  return 0;
}
