# SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers
"""The Python package frond: the same numbers as the CLI, errors with frond's
messages, warnings, no leaks, the GIL released around C calls.

Run by tests/python/core.sh (make check) with the build tree's package and CLI.
"""

import ctypes
import json
import os
import subprocess
import sys
import threading
import time
import unittest
import warnings

import numpy as np

import frond
from util import (FROND, TempDir, dataset, franke_like, read_rows, run_cli, vm_rss_kb,
                  write_rows)

RTOL = 1e-12


def assert_same(tc, got, want, what):
    """NaN where the CLI has NaN, and equal to 1e-12 relative elsewhere."""
    got = np.asarray(got)
    want = np.asarray(want)
    tc.assertEqual(got.shape, want.shape, what)
    nan_got, nan_want = np.isnan(got), np.isnan(want)
    tc.assertTrue(np.array_equal(nan_got, nan_want),
                  "%s: NaN at %d points, the CLI at %d" % (what, nan_got.sum(), nan_want.sum()))
    ok = ~nan_want
    np.testing.assert_allclose(got[ok], want[ok], rtol=RTOL, atol=0, err_msg=what)


class CliAgreement(unittest.TestCase):
    """Interpolator and RBF give frond interp's numbers, for every scheme."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = TempDir()
        cls.dir = cls.tmp.__enter__()
        cls.xy, cls.q = dataset()
        cls.f, cls.fx, cls.fy = franke_like(cls.xy[:, 0], cls.xy[:, 1])
        cls.data = write_rows(os.path.join(cls.dir, "data.txt"), cls.xy, cls.f)
        cls.data5 = write_rows(os.path.join(cls.dir, "data5.txt"), cls.xy, cls.f, cls.fx, cls.fy)
        cls.query = write_rows(os.path.join(cls.dir, "query.txt"), cls.q)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.__exit__(None, None, None)

    def cli_interp(self, args, data=None):
        out, _, _ = run_cli("interp", "--gradient", *args, data or self.data, self.query)
        rows = read_rows(out, from_text=True)
        self.assertEqual(rows.shape, (self.q.shape[0], 5))
        np.testing.assert_array_equal(rows[:, :2], self.q)  # in query order
        return rows[:, 2], rows[:, 3:5]

    # (scheme, Python keyword arguments, the CLI's arguments)
    CASES = [
        ("rbf", {}, []),
        ("rbf", {"kernel": "tps"}, ["--kernel", "tps"]),
        ("rbf", {"kernel": "phs3", "degree": 2}, ["--kernel", "phs3", "--degree", "2"]),
        ("rbf", {"kernel": "gaussian", "shape": 4.5, "solver": "lu"},
         ["--kernel", "gaussian", "--shape", "4.5", "--solver", "lu"]),
        ("rbf", {"kernel": "imq", "shape": "hardy", "solver": "ldlt"},
         ["--kernel", "imq", "--shape", "hardy", "--solver", "ldlt"]),
        ("ct-rbf-local", {}, []),
        ("ct-rbf-local", {"extrapolate": True, "local.neighbors": 12, "threads": 1},
         ["--extrapolate", "--option", "local.neighbors=12", "--option", "threads=1"]),
        ("ct-rbf-global", {}, []),
        ("ct-rbf-global", {"extrapolate": True, "c": 6.0}, ["--extrapolate", "--shape", "6"]),
        ("ct-nielson", {}, []),
        ("ct-nielson", {"element": "reduced", "extrapolate": True},
         ["--option", "element=reduced", "--extrapolate"]),
        ("ct-lsq", {}, []),
        ("linear", {}, []),
        ("linear", {"extrapolate": True}, ["--extrapolate"]),
        ("ct-user", {}, []),
        ("pu-rbf", {}, []),
        ("pu-rbf", {"extrapolate": True, "pu.sites": 40}, ["--extrapolate", "--option", "pu.sites=40"]),
        ("pu-rbf", {"kernel": "mq"}, ["--kernel", "mq"]),
    ]

    def test_every_scheme_against_cli(self):
        seen = set()
        for scheme, kw, args in self.CASES:
            with self.subTest(scheme=scheme, options=kw):
                seen.add(scheme)
                kw = dict(kw)
                data = None
                if scheme == "ct-user":
                    kw["gradients"] = np.column_stack([self.fx, self.fy])
                    data = self.data5
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore", frond.FrondWarning)
                    it = frond.Interpolator(self.xy, self.f, scheme=scheme, **kw)
                    v, g = it(self.q, gradient=True)
                want_v, want_g = self.cli_interp(["--scheme", scheme] + args, data)
                assert_same(self, v, want_v, "%s values" % scheme)
                assert_same(self, g, want_g, "%s gradients" % scheme)
                self.assertEqual(it.scheme, scheme)
                if scheme != "rbf" and not kw.get("extrapolate"):
                    # NaN exactly outside the triangulation's hull (pu-rbf: the box)
                    self.assertTrue(np.isnan(v).any() and np.isfinite(v).any())
        self.assertEqual(seen, set(frond.schemes()), "a scheme is not tested")

    def test_rbf_class_with_laplacian(self):
        out, _, _ = run_cli("interp", "--scheme", "rbf", "--kernel", "mq", "--shape", "3.5",
                            "--gradient", "--laplacian", self.data, self.query)
        rows = read_rows(out, from_text=True)
        r = frond.RBF(self.xy, self.f, kernel="mq", shape=3.5)
        v, g, lap = r(self.q, gradient=True, laplacian=True)
        assert_same(self, v, rows[:, 2], "values")
        assert_same(self, g, rows[:, 3:5], "gradients")
        assert_same(self, lap, rows[:, 5], "laplacians")
        self.assertEqual(r.c, 3.5)
        self.assertEqual(r.degree, 0)
        self.assertEqual(r.kernel, "mq")
        v2, lap2 = r(self.q, laplacian=True)
        np.testing.assert_array_equal(v2, v)
        np.testing.assert_array_equal(lap2, lap)

    def test_value_columns_share_a_triangulation(self):
        F = np.column_stack([self.f, self.f ** 2, np.sin(self.f)])
        for scheme in ("ct-rbf-local", "rbf", "linear"):
            with self.subTest(scheme=scheme), warnings.catch_warnings():
                warnings.simplefilter("ignore", frond.FrondWarning)
                it = frond.Interpolator(self.xy, F, scheme=scheme)
                v, g = it(self.q, gradient=True)
                self.assertEqual(v.shape, (self.q.shape[0], 3))
                self.assertEqual(g.shape, (self.q.shape[0], 3, 2))
                self.assertTrue(v.flags.c_contiguous and g.flags.c_contiguous)
                self.assertEqual(np.shape(it.c), (3,))
                for j in range(3):
                    d = write_rows(os.path.join(self.dir, "col%d.txt" % j), self.xy, F[:, j])
                    want_v, want_g = self.cli_interp(["--scheme", scheme], d)
                    assert_same(self, v[:, j], want_v, "column %d values" % j)
                    assert_same(self, g[:, j], want_g, "column %d gradients" % j)

    def test_rbf_class_value_columns_share_a_factorization(self):
        F = np.column_stack([self.f, 2 - self.f])
        r = frond.RBF(self.xy, F, kernel="tps")
        v, g, lap = r(self.q, gradient=True, laplacian=True)
        self.assertEqual((v.shape, g.shape, lap.shape),
                         ((self.q.shape[0], 2), (self.q.shape[0], 2, 2), (self.q.shape[0], 2)))
        for j in range(2):
            single = frond.RBF(self.xy, F[:, j], kernel="tps")
            sv, sg, sl = single(self.q, gradient=True, laplacian=True)
            np.testing.assert_allclose(v[:, j], sv, rtol=1e-10, atol=1e-12)
            np.testing.assert_allclose(g[:, j], sg, rtol=1e-9, atol=1e-11)
            np.testing.assert_allclose(lap[:, j], sl, rtol=1e-8, atol=1e-10)

    def test_query_forms(self):
        it = frond.Interpolator(self.xy, self.f, scheme="ct-nielson")
        x = np.linspace(12, 38, 7)
        y = np.linspace(-4, 4, 5)
        X, Y = np.meshgrid(x, y)
        flat = it(np.column_stack([X.ravel(), Y.ravel()]))
        for v in (it((X, Y)), it(X, Y), it(np.dstack([X, Y]))):
            self.assertEqual(v.shape, (5, 7))
            np.testing.assert_array_equal(v.ravel(), flat)
        v, g = it((x[None, :], y[:, None]), gradient=True)  # broadcasting (1,7) with (5,1)
        self.assertEqual((v.shape, g.shape), ((5, 7), (5, 7, 2)))
        np.testing.assert_array_equal(v.ravel(), flat)
        self.assertEqual(it([[20.0, 0.0]]).shape, (1,))
        self.assertEqual(it(np.empty((0, 2))).shape, (0,))
        # exact at the sites
        np.testing.assert_allclose(it(self.xy), self.f, rtol=1e-13)

    def test_no_copy_of_contiguous_float64_input(self):
        from frond import _arrays

        q = np.ascontiguousarray(self.q)
        self.assertIs(_arrays.sites(q), q)
        self.assertIs(_arrays.value_columns(self.f, self.f.shape[0])[0], self.f)
        self.assertTrue(np.shares_memory(_arrays.queries((q,))[0], q))
        f = np.asfortranarray(self.q)  # another layout: a C-contiguous copy is made
        got = _arrays.sites(f)
        self.assertTrue(got.flags.c_contiguous and not np.shares_memory(got, f))
        np.testing.assert_array_equal(got, self.q)

    def test_properties(self):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", frond.FrondWarning)
            it = frond.Interpolator(self.xy, self.f, scheme="ct-rbf-global", shape=6.0)
        self.assertEqual(it.c, 6.0)
        self.assertEqual(it.kernel, "mq")
        self.assertEqual(it.degree, 0)
        m = it.mesh
        self.assertEqual(m.vertices.shape, self.xy.shape)
        np.testing.assert_array_equal(m.vertices, self.xy)
        self.assertEqual(m.triangles.dtype, np.int64)
        self.assertEqual(m.triangles.shape[1], 3)
        # Euler: t = 2n - 2 - h for a triangulation of n sites with h on the hull
        self.assertLess(m.triangles.shape[0], 2 * self.xy.shape[0])
        self.assertIsNone(frond.Interpolator(self.xy, self.f, scheme="rbf", c=5.0).mesh)
        self.assertTrue(np.isnan(frond.Interpolator(self.xy, self.f, scheme="linear").c))
        it.close()
        with self.assertRaises(RuntimeError):
            it(self.q)


class OtherCommands(unittest.TestCase):
    """shape, compare, synth_leaf and leaf give what the commands print and write."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = TempDir()
        cls.dir = cls.tmp.__enter__()
        cls.xy, _ = dataset(n=120, seed=31)
        cls.f = franke_like(cls.xy[:, 0], cls.xy[:, 1])[0]
        cls.data = write_rows(os.path.join(cls.dir, "data.txt"), cls.xy, cls.f)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.__exit__(None, None, None)

    def test_shape_against_cli(self):
        curve_file = os.path.join(self.dir, "curve.txt")
        for strategy, kernel, extra in (("rippa", "mq", {}), ("rippa", "gaussian", {}),
                                        ("rippa", "mq", {"rippa.norm": 2}),
                                        ("franke", "mq", {}), ("hardy", "mq", {})):
            with self.subTest(strategy=strategy, kernel=kernel, options=extra):
                args = ["shape", "--strategy", strategy, "--kernel", kernel]
                if extra:
                    args += ["--norm", "l2"]
                if strategy == "rippa":
                    args += ["--curve", curve_file]
                out, _, _ = run_cli(*args, self.data)
                res = frond.shape(self.xy, self.f, strategy=strategy, kernel=kernel, **extra)
                c, curve = res
                self.assertEqual(c, float(out.split()[-1]))
                self.assertEqual(res.strategy, strategy)
                if strategy == "rippa":
                    self.assertEqual(res.cost, float(out.split()[3]))
                    want = read_rows(curve_file)
                    np.testing.assert_array_equal(curve, want)
                    self.assertGreater(len(curve), 10)
                    self.assertTrue(np.all(np.diff(curve[:, 0]) >= 0))  # in order of c
                    self.assertEqual(res.cost, curve[:, 1].min())
                else:
                    self.assertEqual(curve.shape, (0, 2))
                    self.assertTrue(np.isnan(res.cost))

    def check_compare(self, table, cli_out, nrows):
        lines = [line for line in cli_out.splitlines() if line and not line.startswith("#")]
        self.assertTrue(lines[0].startswith("scheme"))
        rows = lines[1:]
        self.assertEqual(len(rows), nrows)
        self.assertEqual(list(table), ["scheme", "max error", "mean abs error", "SSE/SSM",
                                       "points tested", "fit seconds", "eval seconds",
                                       "message"])
        for i, line in enumerate(rows):
            tok = line.split()
            name = " ".join(tok[:-6])
            self.assertEqual(table["scheme"][i], name)
            self.assertEqual(table["message"][i], "")
            for col, text in zip(("max error", "mean abs error", "SSE/SSM"), tok[-6:-3]):
                self.assertEqual("%.3e" % table[col][i], text, "%s %s" % (name, col))
            self.assertEqual(table["points tested"][i], int(tok[-3]), name)

    def test_compare_holdout_against_cli(self):
        out, _, _ = run_cli("compare", self.data, "--holdout", "0.25", "--seed", "5")
        fit_xy, fit_f, q, t = frond.holdout_split(self.xy, self.f, 0.25, 5)
        self.assertEqual(q.shape, (30, 2))
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", frond.FrondWarning)
            table = frond.compare(fit_xy, fit_f, q, t)
        self.check_compare(table, out, 9)
        self.assertEqual(list(table["scheme"]), ["ct-rbf-local", "ct-rbf-global", "ct-nielson",
                                                 "ct-lsq", "linear", "rbf mq", "rbf tps",
                                                 "rbf phs3", "pu-rbf"])

    def test_compare_function_against_cli(self):
        unit = np.random.default_rng(8).random((90, 2))
        sites = write_rows(os.path.join(self.dir, "sites.txt"), unit)
        out, _, _ = run_cli("compare", sites, "--function", "3", "--schemes",
                            "linear,rbf-tps,ct-nielson")
        g = np.arange(33 * 33)
        grid = np.column_stack([(g % 33) / 32.0, (g // 33) / 32.0])
        table = frond.compare(unit, frond.test_function(3, unit[:, 0], unit[:, 1]), grid,
                              frond.test_function(3, grid[:, 0], grid[:, 1]),
                              schemes="linear,rbf-tps,ct-nielson")
        self.check_compare(table, out, 3)
        self.assertEqual(list(table["scheme"]), ["linear", "rbf tps", "ct-nielson"])
        self.assertEqual(table["points tested"][1], 33 * 33)  # rbf: everywhere

    def test_compare_failed_row_and_bad_names(self):
        xy = np.array([[0, 0], [1, 0], [0, 1], [1, 1.0]])
        table = frond.compare(xy, xy[:, 0], [[5.0, 5.0]], [5.0], schemes=["linear", "rbf mq"])
        self.assertEqual(list(table["message"]),
                         ["no test point inside the region of the fitted sites", ""])
        self.assertTrue(np.isnan(table["max error"][0]))
        self.assertEqual(table["points tested"][0], 0)
        with self.assertRaises(ValueError) as cm:
            frond.compare(xy, xy[:, 0], xy, xy[:, 0], schemes="linear,nope")
        self.assertTrue(str(cm.exception).startswith("schemes: unknown scheme 'nope' (valid: "))
        with self.assertRaisesRegex(ValueError, "ct-user takes its gradients"):
            frond.compare(xy, xy[:, 0], xy, xy[:, 0], schemes="ct-user")

    def test_synth_leaf_and_leaf_against_cli(self):
        scan, truth, sigma = frond.synth_leaf(seed=7, points=1500)
        d = self.dir
        run_cli("synth-leaf", "--seed", "7", "--points", "1500", "--out",
                os.path.join(d, "s.xyz"), "--truth", os.path.join(d, "t.xyz"))
        np.testing.assert_array_equal(scan, read_rows(os.path.join(d, "s.xyz")))
        np.testing.assert_array_equal(truth, read_rows(os.path.join(d, "t.xyz")))
        self.assertEqual(np.isnan(truth[:, 0]).sum(), 3)  # the gross outliers
        with open(os.path.join(d, "s.xyz")) as f:
            header = f.readline()
        cli_sigma = header.split("sigma=")[1].split()[0]
        self.assertEqual("%.9g" % sigma, cli_sigma)  # what synth-leaf prints
        cli_sigma = float(cli_sigma)

        run_cli("leaf", os.path.join(d, "s.xyz"), "--truth", os.path.join(d, "t.xyz"),
                "--out", os.path.join(d, "cli"), "--quiet")
        r = frond.leaf(scan, truth=truth, sigma=cli_sigma)
        os.mkdir(os.path.join(d, "py"))
        r.write(os.path.join(d, "py"))
        for name in ("report.json", "nodes.txt", "triangles.txt", "points.txt", "outline.txt"):
            with open(os.path.join(d, "cli", name)) as a, open(os.path.join(d, "py", name)) as b:
                self.assertEqual(a.read(), b.read(), name)
        with open(os.path.join(d, "cli", "report.json")) as f:
            rep = json.load(f)
        for key in ("scaled_rms", "scaled_max", "surface_area", "noise_floor", "truth_rms", "c"):
            self.assertEqual(r[key], rep[key], key)
        for key in ("points_tested", "triangles", "outliers_removed", "points"):
            self.assertEqual(r[key], rep[key], key)
        self.assertEqual(r.scheme, rep["scheme"])
        np.testing.assert_array_equal(r["rotation"], rep["frame"]["rotation"])
        self.assertEqual(len(r["tested"]), rep["points_tested"])
        self.assertEqual(r["mesh_triangles"].shape, (rep["triangles"], 3))
        self.assertEqual(r["nodes"].shape, (rep["triangulation_points"], 3))
        # the fitted surface evaluates to the pipeline's own fitted heights
        tested = r["points_role"] == frond.leaf_roles["tested"]
        np.testing.assert_allclose(r.evaluate(r["points_uvw"][tested, :2]),
                                   r["points_fit"][tested], rtol=1e-13)
        self.assertEqual(r["points_uvw"].shape, (rep["points"] - rep["outliers_removed"], 3))
        v, n, t = r.display(2)
        self.assertEqual(t.shape, (4 * rep["triangles"], 3))
        np.testing.assert_allclose(np.linalg.norm(n, axis=1), 1, rtol=1e-12)
        with self.assertRaises(OSError) as cm:
            r.write(os.path.join(d, "missing", "dir"))
        self.assertIn(os.path.join(d, "missing", "dir"), str(cm.exception))

    def test_synth_leaf_curl_bend_and_area_against_cli(self):
        kw = dict(seed=5, points=1200, bend=0.003, curl=12.0)
        scan, truth, sigma = frond.synth_leaf(**kw)
        d = self.dir
        run_cli("synth-leaf", "--seed", "5", "--points", "1200", "--bend", "0.003", "--curl", "12",
                "--out", os.path.join(d, "c.xyz"), "--truth", os.path.join(d, "ct.xyz"))
        np.testing.assert_array_equal(scan, read_rows(os.path.join(d, "c.xyz")))
        np.testing.assert_array_equal(truth, read_rows(os.path.join(d, "ct.xyz")))
        with open(os.path.join(d, "c.xyz")) as f:
            header = f.readline() + f.readline()
        self.assertIn(" bend=0.003 curl=12 ", header)
        area = frond.synth_leaf_area(**kw)
        self.assertEqual("%.10g" % area, header.split("true_area=")[1].split()[0])
        # the same samples, noise and motion as unrolled; the area is the blade's alone
        flat = frond.synth_leaf(seed=5, points=1200, bend=0.003)
        self.assertEqual(flat.sigma, sigma)
        out = np.isnan(truth[:, 0])
        np.testing.assert_array_equal(flat.scan[out], scan[out])
        self.assertGreater(np.abs(flat.truth[~out] - truth[~out]).max(), 5)
        self.assertEqual(frond.synth_leaf_area(seed=5, bend=0.003, curl=12.0, points=300,
                                               noise=0.1, outliers=0, tilt=-5, petiole=9), area)
        self.assertLess(area, frond.synth_leaf_area(seed=5, bend=0.003))


class LeafSurfaces(unittest.TestCase):
    """A rolled leaf fitted as a parametric surface, a flat one as a height field."""

    KW = dict(seed=4, points=2000, curl=10.0)

    @classmethod
    def setUpClass(cls):
        scan, truth, sigma = frond.synth_leaf(**cls.KW)
        cls.sigma = sigma
        cls.rolled = frond.leaf(scan, truth=truth, sigma=sigma)  # the defaults: surface auto
        flat_kw = dict(cls.KW, curl=0.0)
        cls.flat_scan = frond.synth_leaf(**flat_kw).scan
        cls.flat = frond.leaf(cls.flat_scan)
        cls.flat_area = frond.synth_leaf_area(**flat_kw)

    def test_report_fields(self):
        r = self.rolled
        self.assertIs(r["parametric"], True)
        self.assertIs(r["flattening_refused"], False)
        self.assertIs(self.flat["parametric"], False)
        self.assertIs(self.flat["flattening_refused"], False)
        # the rolled blade folds and turns steep over its plane; the flat one does neither
        self.assertGreater(r["fold_fraction"], 0.05)
        self.assertGreater(r["steep_fraction"], 0.05)
        self.assertEqual(self.flat["steep_fraction"], 0.0)
        # a flattening keeps areas and angles nearly, but not exactly
        self.assertTrue(0 < r["area_distortion"] <= r["area_distortion_p95"] < 0.1,
                        (r["area_distortion"], r["area_distortion_p95"]))
        self.assertTrue(0 < r["angle_distortion"] <= r["angle_distortion_p95"] < 0.2,
                        (r["angle_distortion"], r["angle_distortion_p95"]))
        for key in ("area_distortion", "area_distortion_p95", "angle_distortion",
                    "angle_distortion_p95"):
            self.assertEqual(self.flat[key], 0.0, key)
        self.assertTrue(0 < r["truth_distance"] < self.sigma, r["truth_distance"])
        self.assertTrue(np.isnan(self.flat["truth_distance"]))  # no truth given
        # every field where the C struct has it: report.json holds the same numbers
        with TempDir() as d:
            r.write(d)
            with open(os.path.join(d, "report.json")) as f:
                rep = json.load(f)
        self.assertEqual(rep["surface"], "parametric")
        for key in ("area_distortion", "area_distortion_p95", "angle_distortion",
                    "angle_distortion_p95", "steep_fraction", "truth_distance", "far_share",
                    "surface_area_margin", "truth_rms"):
            self.assertEqual(r[key], rep[key], key)
        self.assertEqual(int(r["flattening_refused"]), rep["flattening_refused"])

    def test_rolled_area(self):
        area = frond.synth_leaf_area(**self.KW)
        self.assertLess(abs(self.rolled["surface_area_margin"] / area - 1), 0.02,
                        (self.rolled["surface_area_margin"], area))
        self.assertLess(abs(self.flat["surface_area_margin"] / self.flat_area - 1), 0.02)
        # the rolled blade's fit is no flat leaf's over the same plane
        self.assertLess(self.rolled["surface_area_margin"], 0.9 * self.flat_area)

    def test_nearest_and_distance(self):
        r = self.rolled
        p = r["points_uvw"].shape[0]
        self.assertEqual(r["points_param"].shape, (p, 2))
        self.assertEqual(r["points_nearest"].shape, (p, 3))
        self.assertEqual(r["points_distance"].shape, (p,))
        tested = r["points_role"] == frond.leaf_roles["tested"]
        near = r["points_nearest"][tested]
        dist = r["points_distance"][tested]
        self.assertTrue(np.isfinite(near).all())
        self.assertTrue(np.isfinite(dist).all())
        # a parametric fit's points_fit is the w of the nearest surface point
        np.testing.assert_array_equal(r["points_fit"][tested], near[:, 2])
        # the distance is along the unit normal at the nearest point: never longer than the
        # offset, and equal to it where the nearest point is a foot point (all but a few,
        # whose search stopped at the mesh's edge)
        off = np.linalg.norm(r["points_uvw"][tested] - near, axis=1)
        self.assertTrue(np.all(np.abs(dist) <= off * (1 + 1e-12) + 1e-15))
        same = np.abs(off - np.abs(dist)) <= 1e-9 * self.sigma
        self.assertGreater(same.mean(), 0.99, same.mean())
        self.assertGreater(np.abs(dist).max(), self.sigma)  # distances, not zeros
        # its sign: + on the side of the normal (that at the point's own parameters)
        _, nrm = r.surface_points(r["points_param"][tested], normals=True)
        side = np.einsum("ij,ij->i", r["points_uvw"][tested] - near, nrm)
        self.assertGreater(np.mean(np.sign(side) == np.sign(dist)), 0.99)

    def test_surface_points_at_nodes(self):
        r = self.rolled
        nv = r["triangulation_points"]
        self.assertEqual(r["nodes"].shape, (nv, 3))
        self.assertEqual(r["nodes_param"].shape, (nv, 2))
        # the mesh lies in (s, t), not over the plane's (u, v)
        self.assertGreater(np.abs(r["nodes"][:, :2] - r["nodes_param"]).max(), 1.0)
        # each node at its point's parameters, or (on the boundary) moved out to the edge by
        # at most margin_gap; the nodes are interpolated: the surface gives them back
        src = r["nodes_source"]
        self.assertTrue((r["points_role"][src] == frond.leaf_roles["node"]).all())
        self.assertEqual(len(set(src.tolist())), nv)
        off = np.linalg.norm(r["points_param"][src] - r["nodes_param"], axis=1)
        self.assertTrue((off <= r["margin_gap"] * (1 + 1e-9)).all())
        self.assertGreater((off == 0).sum(), nv // 2)
        self.assertGreater((off > 0).sum(), 10)  # the boundary moved
        scale = np.abs(r["nodes"]).max()
        np.testing.assert_allclose(r.surface_points(r["nodes_param"]), r["nodes"], rtol=0,
                                   atol=1e-9 * scale)
        # any shape (..., 2) -> (..., 3); unit normals; NaN off the mesh
        grid = r["nodes_param"][:6].reshape(2, 3, 2)
        pts, nrm = r.surface_points(grid, normals=True)
        self.assertEqual(pts.shape, (2, 3, 3))
        np.testing.assert_allclose(pts.reshape(-1, 3), r["nodes"][:6], rtol=0, atol=1e-9 * scale)
        np.testing.assert_allclose(np.linalg.norm(nrm, axis=-1), 1, rtol=1e-12)
        far = r.surface_points([[1e6, 1e6]], normals=True)
        self.assertTrue(np.isnan(far[0]).all() and np.isnan(far[1]).all())
        # evaluate: w(s, t) alone on a parametric fit
        np.testing.assert_array_equal(r.evaluate(r["nodes_param"]),
                                      r.surface_points(r["nodes_param"])[:, 2])
        v, _, t = r.display(1)
        self.assertEqual(t.shape, (r["triangles"], 3))
        self.assertTrue(np.isfinite(v).all())

    def test_flat_leaf_is_a_height_field(self):
        r = self.flat
        np.testing.assert_array_equal(r["points_param"], r["points_uvw"][:, :2])
        np.testing.assert_array_equal(r["nodes"][:, :2], r["nodes_param"])
        # the node values are the heights over the mesh's (u, v)
        np.testing.assert_allclose(r["nodes"][:, 2], r.evaluate(r["nodes_param"]), rtol=0,
                                   atol=1e-9 * np.abs(r["nodes"]).max())
        np.testing.assert_array_equal(r.surface_points(r["nodes_param"])[:, :2], r["nodes_param"])
        _, nrm = r.surface_points(r["nodes_param"], normals=True)
        self.assertTrue(np.all(nrm[:, 2] > 0))  # +w
        tested = r["points_role"] == frond.leaf_roles["tested"]
        self.assertTrue(np.isfinite(r["points_nearest"][tested]).all())
        # the distance's sign is that of the height over the fit
        up = np.sign(r["points_uvw"][tested, 2] - r["points_fit"][tested])
        self.assertGreater(np.mean(up == np.sign(r["points_distance"][tested])), 0.99)

    def test_surface_option(self):
        curled = frond.synth_leaf(**self.KW).scan
        with self.assertRaises(ValueError) as cm:
            frond.leaf(curled, surface="height")
        self.assertTrue(str(cm.exception).startswith("the leaf folds over its least-squares "
                                                     "plane"), str(cm.exception))
        with self.assertRaises(ValueError) as cm:
            frond.leaf(curled, surface="bogus")
        self.assertEqual(str(cm.exception), "option surface: 'bogus' is not auto, height or "
                                            "parametric")
        forced = frond.leaf(self.flat_scan, surface="parametric")
        self.assertIs(forced["parametric"], True)
        self.assertGreater(np.abs(forced["points_param"] - forced["points_uvw"][:, :2]).max(), 0)
        self.assertLess(abs(forced["surface_area_margin"] / self.flat_area - 1), 0.02)


class Errors(unittest.TestCase):
    """Bad input raises the exception of its status, with frond's message."""

    def setUp(self):
        self.xy, self.q = dataset(n=40, m=10, seed=4)
        self.f = franke_like(self.xy[:, 0], self.xy[:, 1])[0]

    def cli_error(self, data_rows, *args):
        with TempDir() as d:
            data = write_rows(os.path.join(d, "data.txt"), *data_rows)
            query = write_rows(os.path.join(d, "q.txt"), self.q)
            _, err, rc = run_cli("interp", *args, data, query, check=False)
        self.assertNotEqual(rc, 0)
        return err.strip(), data

    def test_wrong_shapes(self):
        cases = [
            (lambda: frond.Interpolator(self.xy[:, :1], self.f),
             "points must have shape (n, 2), got (40, 1)"),
            (lambda: frond.Interpolator(self.xy.ravel(), self.f),
             "points must have shape (n, 2), got (80,)"),
            (lambda: frond.Interpolator(self.xy, self.f[:-1]),
             "values must have one entry per site: shape (40,) or (40, k), got (39,)"),
            (lambda: frond.RBF(self.xy, np.ones((40, 0))),
             "values must have shape (40,) or (40, k) with k >= 1, got (40, 0)"),
            (lambda: frond.Interpolator(self.xy, self.f)(np.ones((3, 3))),
             "xi must have shape (..., 2) (or be a tuple (x, y)), got (3, 3)"),
            (lambda: frond.Interpolator(self.xy, self.f)((np.ones(3), np.ones(4))),
             "x and y do not broadcast together: shapes (3,) and (4,)"),
        ]
        for fn, msg in cases:
            with self.subTest(msg=msg):
                with self.assertRaises(ValueError) as cm:
                    fn()
                self.assertEqual(str(cm.exception), msg)

    def test_nan_site(self):
        xy = self.xy.copy()
        xy[3, 1] = np.nan
        for scheme in ("ct-rbf-local", "rbf"):
            with self.assertRaises(frond.FrondValueError) as cm:
                frond.Interpolator(xy, self.f, scheme=scheme)
            self.assertEqual(str(cm.exception), "points_create: xy[7] (y of site 3) is not finite")
            self.assertEqual(cm.exception.status, "FROND_ERR_INVALID")
        f = self.f.copy()
        f[5] = np.inf
        with self.assertRaisesRegex(ValueError, "not finite"):
            frond.RBF(self.xy, f)

    def test_unknown_scheme_kernel_option(self):
        with self.assertRaises(ValueError) as cm:
            frond.Interpolator(self.xy, self.f, scheme="bogus")
        err, _ = self.cli_error((self.xy, self.f), "--scheme", "bogus")
        self.assertEqual("frond interp: " + str(cm.exception), err)
        self.assertEqual(cm.exception.status, "FROND_ERR_UNKNOWN_NAME")
        with self.assertRaises(ValueError) as cm:
            frond.RBF(self.xy, self.f, kernel="bogus")
        self.assertEqual(str(cm.exception), "unknown kernel 'bogus'")
        with self.assertRaises(ValueError) as cm:
            frond.Interpolator(self.xy, self.f, foo=1)
        self.assertEqual(str(cm.exception), "unknown option 'foo'")
        self.assertEqual(cm.exception.code, -9)

    def test_option_the_scheme_does_not_read(self):
        cases = [("ct-nielson", {"local.neighbors": 5}, "local.neighbors=5"),
                 ("linear", {"kernel": "tps"}, "kernel=tps"),
                 ("rbf", {"element": "reduced"}, "element=reduced")]
        for scheme, kw, opt in cases:
            with self.subTest(scheme=scheme, option=opt):
                with self.assertRaises(frond.FrondValueError) as cm:
                    frond.Interpolator(self.xy, self.f, scheme=scheme, **kw)
                self.assertEqual(cm.exception.status, "FROND_ERR_INVALID")
                if scheme != "rbf":  # frond interp runs rbf through frond_rbf, not frond_interp
                    err, _ = self.cli_error((self.xy, self.f), "--scheme", scheme, "--option", opt)
                    self.assertEqual(err, "frond interp: --option: " + str(cm.exception))
        with self.assertRaises(ValueError) as cm:
            frond.Interpolator(self.xy, self.f, scheme="ct-nielson", **{"local.neighbors": 5})
        self.assertEqual(str(cm.exception),
                         "option local.neighbors applies to scheme ct-rbf-local only, not "
                         "ct-nielson")

    def test_duplicate_sites(self):
        xy = self.xy.copy()
        xy[7] = xy[3]
        for scheme, msg in (("ct-rbf-local", "sites 3 and 7 coincide"),
                            ("rbf", "sites 3 and 7 coincide at (%.6g, %.6g)" % tuple(xy[3]))):
            with self.subTest(scheme=scheme):
                with self.assertRaises(frond.FrondValueError) as cm:
                    frond.Interpolator(xy, self.f, scheme=scheme)
                self.assertEqual(str(cm.exception), msg)
                self.assertEqual(cm.exception.status, "FROND_ERR_DUPLICATE")

    def test_too_few_and_collinear_sites(self):
        with self.assertRaises(frond.FrondValueError) as cm:
            frond.Interpolator(self.xy[:2], self.f[:2], scheme="linear")
        err, data = self.cli_error((self.xy[:2], self.f[:2]), "--scheme", "linear")
        self.assertEqual(err, "frond interp: %s: %s" % (data, cm.exception))
        self.assertEqual(str(cm.exception), "a triangulation needs 3 sites, got 2")
        self.assertEqual(cm.exception.status, "FROND_ERR_TOO_FEW")
        line = np.column_stack([np.arange(6.0), 2 * np.arange(6.0)])
        with self.assertRaises(ValueError) as cm:
            frond.Interpolator(line, np.arange(6.0))
        err, data = self.cli_error((line, np.arange(6.0)))
        self.assertEqual(err, "frond interp: %s: %s" % (data, cm.exception))
        self.assertEqual(str(cm.exception), "sites are collinear")

    def test_runtime_error(self):
        # cholesky on MQ's indefinite system: FROND_ERR_NOT_POSDEF, a RuntimeError
        with self.assertRaises(RuntimeError) as cm:
            frond.RBF(self.xy, self.f, solver="cholesky")
        self.assertIsInstance(cm.exception, frond.FrondError)
        self.assertEqual(cm.exception.status, "FROND_ERR_NOT_POSDEF")
        err, data = self.cli_error((self.xy, self.f), "--scheme", "rbf", "--solver", "cholesky")
        self.assertEqual(err, "frond interp: %s: %s" % (data, cm.exception))

    def test_bad_values_of_known_options(self):
        with self.assertRaises(ValueError) as cm:
            frond.Interpolator(self.xy, self.f, shape=-1)
        self.assertEqual(str(cm.exception), "shape must be a positive normal double "
                                            "(2.22507e-308 to 1.79769e+308), got '-1'")
        with self.assertRaises(ValueError) as cm:
            frond.Interpolator(self.xy, self.f, **{"local.neighbors": 0})
        self.assertEqual(str(cm.exception), "local.neighbors must be 1..64, got '0'")
        with self.assertRaises(ValueError):
            frond.Interpolator(self.xy, self.f, shape="rippa", c=1.0)
        with self.assertRaises(TypeError):
            frond.Interpolator(self.xy, self.f, threads=[1])
        with self.assertRaises(ValueError) as cm:
            frond.shape(self.xy, self.f, kernel="tps")
        self.assertEqual(str(cm.exception), "kernel tps has no shape parameter to choose")
        with self.assertRaises(ValueError) as cm:
            frond.synth_leaf(points=5)
        self.assertEqual(str(cm.exception), "points must be 100..10^7, got 5")
        with self.assertRaises(ValueError) as cm:
            frond.synth_leaf(curl=-1)
        self.assertEqual(str(cm.exception), "curl must be a finite radius >= 0 mm (0: no roll), "
                                            "got -1")
        with self.assertRaises(ValueError) as cm:
            frond.synth_leaf_area(curl=5)
        self.assertTrue(str(cm.exception).startswith("curl 5 mm rolls too tight: the margin "),
                        str(cm.exception))
        with self.assertRaises(ValueError) as cm:
            frond.leaf(np.zeros((10, 3)))
        self.assertEqual(str(cm.exception), "all 10 scan points coincide")
        with self.assertRaises(ValueError) as cm:
            frond.leaf(np.zeros((10, 3)), bogus=1)
        self.assertEqual(str(cm.exception), "no leaf option 'bogus'")

    def test_warning(self):
        with TempDir() as d:
            data = write_rows(os.path.join(d, "data.txt"), self.xy, self.f)
            query = write_rows(os.path.join(d, "q.txt"), self.q)
            _, err, rc = run_cli("interp", "--scheme", "rbf", "--kernel", "gaussian", "--shape",
                                 "50", data, query)
        self.assertEqual(rc, 0)
        with warnings.catch_warnings(record=True) as w:
            warnings.simplefilter("always")
            frond.Interpolator(self.xy, self.f, scheme="rbf", kernel="gaussian", shape=50)
        self.assertEqual(len(w), 1)
        self.assertIs(w[0].category, frond.FrondWarning)
        self.assertEqual(w[0].filename, __file__)  # points at the caller's line
        self.assertEqual(err.strip(), "frond interp: warning: %s: %s" % (data, w[0].message))
        self.assertEqual(w[0].message.code, 2)  # FROND_WARN_RANK_DEFICIENT
        with warnings.catch_warnings():
            warnings.simplefilter("error", frond.FrondWarning)
            with self.assertRaises(frond.FrondWarning):
                frond.RBF(self.xy, self.f, kernel="gaussian", shape=50)

    def test_exception_classes(self):
        E = frond._errors
        for code, base in ((-1, MemoryError), (-2, ValueError), (-3, OSError), (-4, ValueError),
                           (-5, ValueError), (-6, RuntimeError), (-7, ValueError),
                           (-8, RuntimeError), (-9, ValueError), (-10, RuntimeError),
                           (-11, RuntimeError), (-12, ValueError), (-13, RuntimeError),
                           (-14, ValueError)):
            with self.subTest(code=code):
                with self.assertRaises(base) as cm:
                    E.check(code, "the message")
                self.assertIsInstance(cm.exception, frond.FrondError)
                self.assertEqual(str(cm.exception), "the message")
                self.assertEqual(cm.exception.code, code)
        with self.assertRaises(RuntimeError) as cm:
            E.check(-6, "")
        self.assertEqual(str(cm.exception), "singular system")  # frond_strerror


class Resources(unittest.TestCase):
    LEAK_SCRIPT = r"""
import ctypes, sys, time
import numpy as np
import frond
from util import dataset, franke_like, vm_rss_kb

xy, q = dataset(n=12, m=4, seed=9)
f = franke_like(xy[:, 0], xy[:, 1])[0]
kinds = [("linear", {}), ("ct-nielson", {}), ("rbf", {"c": 5.0}),
         ("ct-rbf-local", {"c": 5.0, "threads": 1})]
trim = ctypes.CDLL(None).malloc_trim  # glibc: give freed heap pages back first

def cycles(count):
    for i in range(count):
        scheme, kw = kinds[i % len(kinds)]
        it = frond.Interpolator(xy, f, scheme=scheme, **kw)
        it(q, gradient=True)
        del it
        if i % 97 == 0:
            frond.RBF(xy, np.column_stack([f, f]), shape=5.0)(q, laplacian=True)

cycles(500)  # warm up allocator pools
trim(0)
before = vm_rss_kb()
t0 = time.perf_counter()
cycles(int(sys.argv[1]))
trim(0)
print(vm_rss_kb() - before, time.perf_counter() - t0)
"""

    def test_no_leak_over_10000_cycles(self):
        # in a process of its own, so that no earlier test's freed memory hides a leak
        p = subprocess.run([sys.executable, "-c", self.LEAK_SCRIPT, "10000"], capture_output=True,
                           text=True, cwd=os.path.dirname(os.path.abspath(__file__)))
        self.assertEqual(p.returncode, 0, p.stderr)
        grown, seconds = p.stdout.split()
        print("\n    10^4 create/fit/evaluate/destroy cycles: RSS %+d kB in %.1f s"
              % (int(grown), float(seconds)), end=" ")
        # a leak of one 12-site point set per cycle would be about 3 MB
        self.assertLess(int(grown), 512)

    GIL_SCRIPT = r"""
import ctypes, os, sys, threading
import frond
from frond import _lib

# A C call that blocks until another Python thread acts: frond_points_read on
# a named pipe waits in open() and read() for the writer, a Python thread.  If
# the call held the GIL, the writer could never run and this would hang.
fifo = sys.argv[1]
os.mkfifo(fifo)
read = _lib.lib.frond_points_read
read.restype = _lib.c_status
read.argtypes = [_lib.c_void_pp, ctypes.c_char_p, ctypes.c_int, ctypes.c_uint, _lib.Error_p]
out = {}

def reader():
    p = ctypes.c_void_p()
    err = _lib.Error()
    out["status"] = read(ctypes.byref(p), fifo.encode(), 1, 0, err)  # FROND_READ_XYF
    _lib.lib.frond_points_destroy(ctypes.byref(p))

t = threading.Thread(target=reader)
t.start()
with open(fifo, "w") as f:
    f.write("0 0 1\n1 0 2\n0 1 3\n")
t.join()
print(out["status"])
"""

    def test_gil_is_released_during_c_calls(self):
        L = frond._lib.lib
        # ctypes.CDLL, not PyDLL (a subclass that keeps the GIL): no Python-API flag
        self.assertIsInstance(L, ctypes.CDLL)
        self.assertNotIsInstance(L, ctypes.PyDLL)
        self.assertEqual(L.frond_interp_eval._flags_ & ctypes._FUNCFLAG_PYTHONAPI, 0)
        with TempDir() as d:
            try:
                p = subprocess.run([sys.executable, "-c", self.GIL_SCRIPT,
                                    os.path.join(d, "fifo")], capture_output=True, text=True,
                                   timeout=20)
            except subprocess.TimeoutExpired:
                self.fail("a C call blocked another Python thread: the GIL was held")
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertEqual(p.stdout.strip(), "0")

    def test_two_threads_evaluating_give_the_serial_results(self):
        rng = np.random.default_rng(3)
        xy = rng.random((300, 2))
        f = np.exp(xy[:, 0]) * np.sin(5 * xy[:, 1])
        a = frond.Interpolator(xy, f, scheme="ct-rbf-local", threads=1)
        b = frond.RBF(xy, f, shape=0.2, threads=1)
        qs = [rng.random((60000, 2)) for _ in range(2)]
        serial = {(name, i): (obj(q, gradient=True)) for name, obj in (("a", a), ("b", b))
                  for i, q in enumerate(qs)}
        got = {}
        errors = []

        def work(name, obj, i):
            try:
                for _ in range(3):
                    got[(name, i)] = obj(qs[i], gradient=True)
            except Exception as e:  # reported below, not lost in the thread
                errors.append(e)

        # the same object from two threads, and two objects at once
        for pairs in ([("a", a, 0), ("a", a, 1)], [("b", b, 0), ("b", b, 1)],
                      [("a", a, 0), ("b", b, 1)]):
            ts = [threading.Thread(target=work, args=p) for p in pairs]
            for t in ts:
                t.start()
            for t in ts:
                t.join()
        self.assertEqual(errors, [])
        self.assertEqual(set(got), set(serial))
        for key in serial:
            for g, s in zip(got[key], serial[key]):
                np.testing.assert_array_equal(g, s, err_msg=str(key))


class Package(unittest.TestCase):
    def test_version_and_library(self):
        out, _, _ = run_cli("--version", check=False)
        self.assertRegex(frond.__version__, r"^\d+\.\d+\.\d+$")
        self.assertIn(frond.__version__, out)
        build = os.path.dirname(os.path.dirname(os.path.abspath(FROND)))
        self.assertEqual(os.path.realpath(frond.library_path),
                         os.path.realpath(os.path.join(build, "lib", ".libs", "libfrond.so."
                                                       + os.environ.get("FROND_SOVERSION", "0"))))

    def test_docstrings(self):
        for name in frond.__all__:
            obj = getattr(frond, name)
            if isinstance(obj, (str, dict)):
                continue
            with self.subTest(name=name):
                self.assertTrue(obj.__doc__ and len(obj.__doc__.strip()) > 20, name)
                if isinstance(obj, type):
                    for attr, member in vars(obj).items():
                        if not attr.startswith("_") and (callable(member) or
                                                         isinstance(member, property)):
                            self.assertTrue(member.__doc__, "%s.%s" % (name, attr))

    def test_doc_example_runs(self):
        import contextlib
        import io
        import re

        srcdir = os.environ.get("FROND_SRCDIR") or os.path.join(
            os.path.dirname(os.path.abspath(__file__)), "..", "..")
        with open(os.path.join(srcdir, "doc", "python.md")) as f:
            code = re.search(r"```python\n(.*?)```", f.read(), re.S).group(1)
        out = io.StringIO()
        with contextlib.redirect_stdout(out), warnings.catch_warnings():
            warnings.simplefilter("ignore", frond.FrondWarning)
            exec(compile(code, "doc/python.md", "exec"), {})
        lines = out.getvalue().splitlines()
        self.assertEqual(len(lines), 7, out.getvalue())
        self.assertLess(float(lines[0].split("max error ")[1].split()[0]), 1e-3)
        self.assertEqual(lines[2], "two columns: (1, 2)")

    def test_lists(self):
        self.assertEqual(frond.schemes(), ["ct-rbf-local", "ct-rbf-global", "ct-nielson",
                                           "ct-lsq", "ct-user", "linear", "rbf", "pu-rbf"])
        self.assertIn("tps", frond.kernels())
        self.assertIn("tsvd", frond.solvers())
        self.assertEqual(frond.test_function(1, 0.5, 0.5),
                         float(np.asarray(frond.test_function(1, [0.5], [0.5]))[0]))


if __name__ == "__main__":
    unittest.main()
