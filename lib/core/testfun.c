/* SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers */
/* The ten test functions of R. J. Renka and R. Brown, "Algorithm 792:
 * Accuracy tests of ACM algorithms for interpolation of scattered data in the
 * plane", ACM TOMS 25 (1999) 78-94 (see <frond/testfun.h>); bench/toms792.py
 * has the same formulas for the Python peers. */
#include <math.h>
#include <stddef.h>

#include "frond/testfun.h"

static const char *const test_function_names[10] = {
    "Franke's exponential", "cliff",      "saddle",
    "gentle",               "steep",      "sphere",
    "trig",                 "synergistic Gaussian", "cloverleaf asymmetric peak/valley",
    "cosine peak"};

double frond_test_function(int k, double x, double y)
{
  switch (k) {
  case 1:
    return 0.75 * exp(-(pow(9 * x - 2, 2) + pow(9 * y - 2, 2)) / 4) +
           0.75 * exp(-pow(9 * x + 1, 2) / 49 - (9 * y + 1) / 10) +
           0.5 * exp(-(pow(9 * x - 7, 2) + pow(9 * y - 3, 2)) / 4) -
           0.2 * exp(-pow(9 * x - 4, 2) - pow(9 * y - 7, 2));
  case 2: return (tanh(9 * (y - x)) + 1) / 9;
  case 3: return (1.25 + cos(5.4 * y)) / (6 + 6 * pow(3 * x - 1, 2));
  case 4: return exp(-5.0625 * (pow(x - .5, 2) + pow(y - .5, 2))) / 3;
  case 5: return exp(-20.25 * (pow(x - .5, 2) + pow(y - .5, 2))) / 3;
  case 6: return sqrt(64 - 81 * (pow(x - .5, 2) + pow(y - .5, 2))) / 9 - 0.5;
  case 7: return 2 * cos(10 * x) * sin(10 * y) + sin(10 * x * y);
  case 8: {
    double t1 = exp(-pow(5 - 10 * x, 2) / 2), t2 = exp(-pow(5 - 10 * y, 2) / 2);
    return t1 + 0.75 * t2 * (1 + t1);
  }
  case 9: {
    double t1 = exp((10 - 20 * x) / 3), t2 = exp((10 - 20 * y) / 3);
    double t3 = 1 / (1 + t1), t4 = 1 / (1 + t2);
    return pow(pow(20.0 / 3, 3) * t1 * t2, 2) * pow(t3 * t4, 5) * (t1 - 2 * t3) * (t2 - 2 * t4);
  }
  case 10: {
    double r = sqrt(pow(80 * x - 40, 2) + pow(90 * y - 45, 2));
    return exp(-0.04 * r) * cos(0.15 * r);
  }
  }
  return NAN;
}

const char *frond_test_function_name(int k)
{
  return k >= 1 && k <= 10 ? test_function_names[k - 1] : NULL;
}
