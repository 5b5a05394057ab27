# SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers
"""The Python package frond against scipy.interpolate where the methods are
the same: the thin-plate spline with a linear polynomial, the multiquadric
with a fixed width, and piecewise-linear interpolation on the Delaunay
triangulation.

Run by tests/python/scipy.sh (make check), which skips without scipy.
"""

import unittest

import numpy as np
from scipy.interpolate import LinearNDInterpolator, RBFInterpolator

import frond
from util import franke_like


def data(n, seed):
    rng = np.random.default_rng(seed)
    xy = np.column_stack([10 + 30 * rng.random(n), -5 + 10 * rng.random(n)])
    q = np.column_stack([8 + 34 * rng.random(2000), -6 + 12 * rng.random(2000)])
    return xy, franke_like(xy[:, 0], xy[:, 1])[0], q


class AgainstScipy(unittest.TestCase):
    def test_tps_degree_1_is_scipy_thin_plate_spline(self):
        xy, f, q = data(300, 11)
        want = RBFInterpolator(xy, f, kernel="thin_plate_spline", degree=1)(q)
        for solver in ("tsvd", "lu", "ldlt"):
            with self.subTest(solver=solver):
                got = frond.RBF(xy, f, kernel="tps", degree=1, solver=solver)(q)
                np.testing.assert_allclose(got, want, rtol=1e-9, atol=1e-9 * np.abs(f).max())
                got = frond.Interpolator(xy, f, scheme="rbf", kernel="tps", degree=1,
                                         solver=solver)(q)
                np.testing.assert_allclose(got, want, rtol=1e-9, atol=1e-9 * np.abs(f).max())
        # and not a tautology: another degree is another interpolant
        other = frond.RBF(xy, f, kernel="tps", degree=2)(q)
        self.assertGreater(np.abs(other - want).max(), 1e-6)

    def test_mq_fixed_c_is_scipy_multiquadric(self):
        # frond sqrt(c^2 + r^2) = c * sqrt(1 + (r/c)^2), scipy -sqrt(1 + (eps r)^2):
        # with eps = 1/c the kernels differ by a factor, which the coefficients absorb
        xy, f, q = data(250, 12)
        c = 2.5
        want = RBFInterpolator(xy, f, kernel="multiquadric", epsilon=1 / c, degree=0)(q)
        got = frond.RBF(xy, f, kernel="mq", c=c, degree=0, solver="lu")(q)
        np.testing.assert_allclose(got, want, rtol=1e-8, atol=1e-8 * np.abs(f).max())

    def test_linear_is_scipy_linear_inside_the_hull(self):
        xy, f, q = data(400, 13)
        want = LinearNDInterpolator(xy, f)(q)
        it = frond.Interpolator(xy, f, scheme="linear")
        got, grad = it(q, gradient=True)
        inside = ~np.isnan(want)
        self.assertTrue(inside.any() and (~inside).any())
        np.testing.assert_array_equal(np.isnan(got), ~inside)  # NaN outside, as scipy
        np.testing.assert_allclose(got[inside], want[inside], rtol=1e-13,
                                   atol=1e-13 * np.abs(f).max())
        # the same triangulation (the Delaunay triangulation of sites in general position)
        from scipy.spatial import Delaunay

        mine = {tuple(sorted(t)) for t in it.mesh.triangles.tolist()}
        theirs = {tuple(sorted(t)) for t in Delaunay(xy).simplices.tolist()}
        self.assertEqual(mine, theirs)
        # gradients: constant per triangle, so a small step inside agrees
        h = 1e-6
        fd_x = (LinearNDInterpolator(xy, f)(q + [h, 0]) - want) / h
        ok = inside & ~np.isnan(fd_x)
        np.testing.assert_allclose(grad[ok, 0], fd_x[ok], rtol=1e-4, atol=1e-6)


if __name__ == "__main__":
    unittest.main()
