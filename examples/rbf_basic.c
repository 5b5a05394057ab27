/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The smallest complete use of libfrond: fit scattered values with a
 * multiquadric RBF whose c is chosen by Rippa's leave-one-out method, then
 * evaluate values and gradients.  Built and run by `make check`. */
#include <frond.h>
#include <math.h>
#include <stdio.h>

int main(void)
{
  enum { N = 50 };
  double xy[2 * N], f[N];
  for (int i = 0; i < N; i++) { /* a Halton-like spread of sites in the unit square */
    xy[2 * i] = fmod(0.5 + i * 0.618033988749895, 1.0);
    xy[2 * i + 1] = (i + 0.5) / N;
    f[i] = sin(3 * xy[2 * i]) * cos(2 * xy[2 * i + 1]);
  }

  frond_rbf *rbf = NULL;
  frond_error err;
  if (frond_rbf_create(&rbf, frond_kernel_mq, &err) != FROND_OK) {
    fprintf(stderr, "rbf_basic: %s\n", err.message);
    return 1;
  }
  frond_rbf_set_shape(rbf, frond_shape_rippa);  /* c by leave-one-out */
  frond_rbf_set_solver(rbf, frond_solver_tsvd); /* truncated eigendecomposition */
  frond_status st = frond_rbf_fit(rbf, N, xy, 1, f);
  if (st < 0) {
    fprintf(stderr, "rbf_basic: %s\n", frond_rbf_last_message(rbf));
    frond_rbf_destroy(&rbf);
    return 1;
  }
  if (st > 0) fprintf(stderr, "rbf_basic: warning: %s\n", frond_rbf_last_message(rbf));

  double q[2] = {0.3, 0.7}, value, grad[2];
  frond_rbf_eval(rbf, 1, q, &value, grad, NULL);
  double exact = sin(0.9) * cos(1.4);
  printf("c = %.4g, s(0.3, 0.7) = %.6f (exact %.6f), grad = (%.4f, %.4f)\n", frond_rbf_c(rbf),
         value, exact, grad[0], grad[1]);
  frond_rbf_destroy(&rbf); /* NULL-safe; sets rbf to NULL */
  return fabs(value - exact) < 1e-3 ? 0 : 1;
}
