#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers
"""Renka & Brown's TOMS 792 test suite: every frond scheme beside scipy and CSHEP2D.

For each of the five node sets in ../shared/data/toms792, three sets of 100
uniformly random points (fixed seeds), and each of the ten test functions,
fit the node values, evaluate on the 33x33 grid of the unit square and
compute SSE/SSM (the sum of squared errors over the sum of squared deviations
of the true values from their mean), as CSHEP2D's published test driver does.

Global RBF interpolants (frond's rbf scheme, scipy's RBFInterpolator) are
measured on the whole grid, as CSHEP2D's published figures are.
Triangulation schemes (frond's ct-* and linear, scipy's
CloughTocher2DInterpolator) are defined only in the convex hull of the nodes,
so they are measured on the grid points inside it (each method's own finite
values; the script checks that every triangulated method has the same set).

frond runs as a whole `frond interp --scheme S` process per fit; scipy runs
in-process.

usage: bench/toms792.py [--frond PATH] [--data DIR] [--markdown FILE]
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile

import numpy as np
from scipy.interpolate import CloughTocher2DInterpolator, RBFInterpolator

HERE = os.path.dirname(os.path.abspath(__file__))
NODE_SETS = ["nodes1_franke100", "nodes2_franke33", "nodes3_lawson25",
             "nodes4_random100", "nodes5_grid81"]
# Uniformly random node sets: (label, seed of numpy's default_rng, n)
RANDOM_SETS = [("random A", 1, 100), ("random B", 2, 100), ("random C", 3, 100)]

# frond configurations: (label, interp options, triangulated)
FROND_RUNS = [
    ("frond rbf MQ, Rippa c, TSVD",
     ["--scheme", "rbf", "--kernel", "mq", "--shape", "rippa", "--solver", "tsvd"], False),
    ("frond rbf TPS", ["--scheme", "rbf", "--kernel", "tps", "--solver", "lu"], False),
    ("frond ct-rbf-global", ["--scheme", "ct-rbf-global"], True),
    ("frond ct-rbf-local", ["--scheme", "ct-rbf-local"], True),
    ("frond ct-nielson", ["--scheme", "ct-nielson"], True),
    ("frond ct-lsq", ["--scheme", "ct-lsq"], True),
    ("frond linear", ["--scheme", "linear"], True),
    ("frond pu-rbf (extrapolating)", ["--scheme", "pu-rbf", "--extrapolate"], False),
]
SCIPY_RUNS = [
    ("scipy RBFInterpolator (TPS)", lambda nodes, f: RBFInterpolator(nodes, f), False),
    ("scipy CloughTocher2D", lambda nodes, f: CloughTocher2DInterpolator(nodes, f), True),
]
CSHEP = "CSHEP2D (published)"
LABELS = [r[0] for r in FROND_RUNS] + [r[0] for r in SCIPY_RUNS] + [CSHEP]
TRIANGULATED = [r[2] for r in FROND_RUNS] + [r[2] for r in SCIPY_RUNS] + [False]
# The global RBF columns, also measured on the hull only (a like-for-like
# comparison with the triangulated ones).
RBF_COLUMNS = [i for i, t in enumerate(TRIANGULATED[:-1]) if not t]


def test_function(k, x, y):
    e = np.exp
    if k == 1:
        return (0.75 * e(-((9 * x - 2) ** 2 + (9 * y - 2) ** 2) / 4)
                + 0.75 * e(-(9 * x + 1) ** 2 / 49 - (9 * y + 1) / 10)
                + 0.5 * e(-((9 * x - 7) ** 2 + (9 * y - 3) ** 2) / 4)
                - 0.2 * e(-(9 * x - 4) ** 2 - (9 * y - 7) ** 2))
    if k == 2:
        return (np.tanh(9 * (y - x)) + 1) / 9
    if k == 3:
        return (1.25 + np.cos(5.4 * y)) / (6 + 6 * (3 * x - 1) ** 2)
    if k == 4:
        return e(-5.0625 * ((x - .5) ** 2 + (y - .5) ** 2)) / 3
    if k == 5:
        return e(-20.25 * ((x - .5) ** 2 + (y - .5) ** 2)) / 3
    if k == 6:
        return np.sqrt(64 - 81 * ((x - .5) ** 2 + (y - .5) ** 2)) / 9 - .5
    if k == 7:
        return 2 * np.cos(10 * x) * np.sin(10 * y) + np.sin(10 * x * y)
    if k == 8:
        t1, t2 = e(-(5 - 10 * x) ** 2 / 2), e(-(5 - 10 * y) ** 2 / 2)
        return t1 + 0.75 * t2 * (1 + t1)
    if k == 9:
        t1, t2 = e((10 - 20 * x) / 3), e((10 - 20 * y) / 3)
        t3, t4 = 1 / (1 + t1), 1 / (1 + t2)
        return ((20 / 3) ** 3 * t1 * t2) ** 2 * (t3 * t4) ** 5 * (t1 - 2 * t3) * (t2 - 2 * t4)
    r = np.sqrt((80 * x - 40) ** 2 + (90 * y - 45) ** 2)
    return e(-0.04 * r) * np.cos(0.15 * r)


def sse_ssm(v, t, mask=None):
    if mask is not None:
        v, t = v[mask], t[mask]
    return float(np.sum((v - t) ** 2) / np.sum((t - t.mean()) ** 2))


def published(path):
    """SSE/SSM per (node set, function) from CSHEP2D's published driver output."""
    table, current = {}, None
    with open(path) as f:
        for line in f:
            m = re.match(r"\s*Node set\s+(\d)", line)
            if m:
                current = int(m.group(1))
                continue
            m = re.match(r"\s+(\d+)\s+([\d.]+)\s+([\d.]+)\s+([\d.]+)\s*$", line)
            if m and current:
                table[(current, int(m.group(1)))] = float(m.group(4))
    return table


def frond_command(path):
    """The real binary with its library path when a libtool build is found,
    else PATH as given (a libtool wrapper works too, a little slower)."""
    path = os.path.abspath(path)
    real = os.path.join(os.path.dirname(path), ".libs", os.path.basename(path))
    libs = os.path.join(os.path.dirname(path), "..", "lib", ".libs")
    env = dict(os.environ)
    if os.access(real, os.X_OK) and os.path.isdir(libs):
        env["LD_LIBRARY_PATH"] = os.path.abspath(libs) + (
            ":" + env["LD_LIBRARY_PATH"] if env.get("LD_LIBRARY_PATH") else "")
        return real, env
    return path, env


def frond_fit(frond, opts, nodes, f, tmp):
    exe, env = frond
    data, query = os.path.join(tmp, "data.txt"), os.path.join(tmp, "grid.txt")
    np.savetxt(data, np.c_[nodes, f], fmt="%.17g")
    out = subprocess.run([exe, "interp", *opts, data, query], capture_output=True, text=True,
                         env=env)
    if out.returncode != 0:
        sys.exit(f"toms792.py: frond interp {' '.join(opts)} failed: {out.stderr.strip()}")
    return np.loadtxt(out.stdout.splitlines())[:, 2]


def run_set(frond, nodes, grid, tmp, label):
    """SSE/SSM per function (rows) and method (columns); the hull mask; the
    RBF columns' SSE/SSM on the hull."""
    rows, rbf_hull, mask = [], [], None
    for k in range(1, 11):
        f = test_function(k, nodes[:, 0], nodes[:, 1])
        t = test_function(k, grid[:, 0], grid[:, 1])
        values = [frond_fit(frond, opts, nodes, f, tmp) for _, opts, _ in FROND_RUNS]
        values += [make(nodes, f)(grid) for _, make, _ in SCIPY_RUNS]
        row = []
        for v, tri, name in zip(values, TRIANGULATED, LABELS):
            finite = np.isfinite(v)
            if tri:
                if mask is None:
                    mask = finite
                elif not np.array_equal(mask, finite):
                    print(f"toms792.py: {label} f{k}: {name} is finite on {finite.sum()} grid "
                          f"points, the first triangulated method on {mask.sum()}",
                          file=sys.stderr)
                row.append(sse_ssm(v, t, finite))
            else:
                if not finite.all():
                    sys.exit(f"toms792.py: {label} f{k}: {name} gave non-finite values")
                row.append(sse_ssm(v, t))
        row.append(np.nan)  # CSHEP2D: filled in from the published figures
        rbf_hull.append([sse_ssm(values[i], t, mask) for i in RBF_COLUMNS])
        rows.append(row)
        print(f"{label:>10} f{k:2d} " + " ".join(f"{v:9.3g}" for v in row), file=sys.stderr)
    return np.array(rows), mask, np.array(rbf_hull)


def fmt_mean(v):
    return "—" if v is None or np.isnan(v) else f"{v:.5f}"


def fmt_one(v):
    return "—" if v is None or np.isnan(v) else f"{v:.3g}"


def set_table(sets, short):
    """Markdown table of mean SSE/SSM per node set."""
    head = ["node set", "n", "grid points in hull"] + [short(l) for l in LABELS]
    lines = ["| " + " | ".join(head) + " |", "|---|---:|---:|" + "---:|" * len(LABELS)]
    for name, n, inside, means in sets:
        lines.append(f"| {name} | {n} | {inside} | " + " | ".join(fmt_mean(v) for v in means)
                     + " |")
    return "\n".join(lines)


def short(label):
    return label.replace("frond ", "").replace(" (published)", "")


def gradient_check(frond, nodes, tmp):
    """Largest difference between frond ct-nielson's vertex gradients and
    scipy's estimate_gradients_2d_global (the gradients of its
    CloughTocher2DInterpolator, iterated to convergence) on nodes, test
    function 7, relative to the largest gradient; None when scipy lacks it."""
    try:
        from scipy.interpolate.interpnd import estimate_gradients_2d_global
        from scipy.spatial import Delaunay
    except ImportError:
        return None
    exe, env = frond
    f = test_function(7, nodes[:, 0], nodes[:, 1])
    data, query = os.path.join(tmp, "gdata.txt"), os.path.join(tmp, "gquery.txt")
    np.savetxt(data, np.c_[nodes, f], fmt="%.17g")
    np.savetxt(query, nodes, fmt="%.17g")
    out = subprocess.run([exe, "interp", "--scheme", "ct-nielson", "--gradient", data, query],
                         capture_output=True, text=True, env=env)
    if out.returncode != 0:
        sys.exit(f"toms792.py: frond interp --gradient failed: {out.stderr.strip()}")
    g = np.loadtxt(out.stdout.splitlines())[:, 3:5]
    gs = estimate_gradients_2d_global(Delaunay(nodes), f, maxiter=100000, tol=1e-12)
    return float(np.max(np.abs(g - gs)) / np.max(np.abs(gs)))


def summary(toms, rand, hull_rows, grad_diff):
    """Sentences computed from the measured means, so that they stay true
    when the numbers change."""
    col = {l: i for i, l in enumerate(LABELS)}
    allsets = toms + rand
    nt, na = len(toms), len(allsets)
    mq, tps, stps = "frond rbf MQ, Rippa c, TSVD", "frond rbf TPS", "scipy RBFInterpolator (TPS)"
    sct, nielson = "scipy CloughTocher2D", "frond ct-nielson"
    tri_cols = [i for i, t in enumerate(TRIANGULATED) if t]

    def count(sets, a, b):
        return sum(1 for s in sets if s[3][col[a]] < s[3][col[b]])

    out = []
    out.append(f"Whole grid: frond's MQ interpolant with Rippa's c has a lower mean SSE/SSM than "
               f"CSHEP2D's published figures on {count(toms, mq, CSHEP)} of {nt} TOMS node sets "
               f"and than the thin-plate spline (frond's or scipy's) on "
               f"{count(allsets, mq, stps)} of {na} node sets.")
    diff = max(abs(s[3][col[tps]] - s[3][col[stps]]) / s[3][col[stps]] for s in allsets)
    out.append(f"frond's TPS and scipy's RBFInterpolator (the same interpolant) agree to a "
               f"relative {diff:.1e} in mean SSE/SSM.")
    best = [short(LABELS[min(tri_cols, key=lambda i: s[3][i])]) for s in allsets]
    out.append("Inside the hull, the lowest triangulated mean SSE/SSM per node set: "
               + "; ".join(f"{s[0]}: {b}" for s, b in zip(allsets, best)) + ".")
    for a in ["frond ct-rbf-global", "frond ct-rbf-local"]:
        out.append(f"{short(a)} is below scipy's CloughTocher2DInterpolator on "
                   f"{count(allsets, a, sct)} of {na} node sets and below frond's ct-nielson on "
                   f"{count(allsets, a, nielson)} of {na}.")
    ct = ["frond ct-rbf-global", "frond ct-rbf-local", "frond ct-nielson", "frond ct-lsq"]
    out.append("Each Clough-Tocher scheme is below piecewise linear on "
               + ", ".join(f"{count(allsets, a, 'frond linear')}" for a in ct)
               + f" of {na} node sets (" + ", ".join(short(a) for a in ct) + ").")
    imq = RBF_COLUMNS.index(col[mq])
    below = sum(1 for (_, means, hull) in hull_rows
                if hull[imq] < min(means[i] for i in tri_cols))
    out.append(f"Measured on the hull like the triangulated schemes, the MQ interpolant is "
               f"below the best triangulated column on {below} of {len(hull_rows)} node sets.")
    diff = max(abs(s[3][col[nielson]] - s[3][col[sct]]) / s[3][col[sct]] for s in allsets)
    sentence = (f"frond's ct-nielson and scipy's CloughTocher2DInterpolator differ by up to a "
                f"relative {diff:.2g} in mean SSE/SSM")
    if grad_diff is not None:
        sentence += (f", although their vertex gradients agree (node set 1, function 7: largest "
                     f"difference {grad_diff:.1e} of the largest gradient, against scipy's "
                     f"estimate_gradients_2d_global iterated to 1e-12), so the difference is "
                     f"not in the gradients")
    out.append(sentence + ".")
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--frond", default=os.path.join(HERE, "..", "_build", "cli", "frond"))
    ap.add_argument("--data", default=os.environ.get(
        "FROND_DATA", os.path.join(HERE, "..", "..", "shared", "data")))
    ap.add_argument("--markdown", help="write the page as Markdown to this file")
    args = ap.parse_args()
    frond = frond_command(args.frond)
    pub = published(os.path.join(args.data, "toms792", "cshep2d_reference_errors.txt"))
    g = np.linspace(0, 1, 33)
    X, Y = np.meshgrid(g, g)
    grid = np.c_[X.ravel(), Y.ravel()]
    toms, rand, hull_rows = [], [], []
    per_function = None
    with tempfile.TemporaryDirectory() as tmp:
        np.savetxt(os.path.join(tmp, "grid.txt"), grid, fmt="%.17g")
        for s, name in enumerate(NODE_SETS, start=1):
            nodes = np.loadtxt(os.path.join(args.data, "toms792", name + ".txt"))
            rows, mask, rbf_hull = run_set(frond, nodes, grid, tmp, f"set {s}")
            rows[:, -1] = [pub[(s, k)] for k in range(1, 11)]
            if s == 1:
                per_function = rows
            label = f"{s} ({name.split('_')[1]})"
            toms.append((label, len(nodes), int(mask.sum()), rows.mean(axis=0)))
            hull_rows.append((label, rows.mean(axis=0), rbf_hull.mean(axis=0)))
        for label, seed, n in RANDOM_SETS:
            nodes = np.random.default_rng(seed).random((n, 2))
            rows, mask, rbf_hull = run_set(frond, nodes, grid, tmp, label)
            rows[:, -1] = np.nan
            full = f"{label} (seed {seed})"
            rand.append((full, n, int(mask.sum()), rows.mean(axis=0)))
            hull_rows.append((full, rows.mean(axis=0), rbf_hull.mean(axis=0)))
    t1, t2 = set_table(toms, short), set_table(rand, short)
    print(t1 + "\n\n" + t2)
    with tempfile.TemporaryDirectory() as tmp:
        grad_diff = gradient_check(
            frond, np.loadtxt(os.path.join(args.data, "toms792", NODE_SETS[0] + ".txt")), tmp)
    notes = summary(toms, rand, hull_rows, grad_diff)
    print("\n".join(notes))
    if not args.markdown:
        return 0
    with open(args.markdown, "w") as f:
        w = f.write
        w("# Accuracy: the TOMS 792 test suite\n\n")
        w("Mean SSE/SSM (the sum of squared errors over the sum of squared deviations of the "
          "true values from their mean) over Renka & Brown's ten test functions (ACM TOMS "
          "Algorithm 792, 1999), on the 33x33 grid of the unit square, for the five node sets "
          "of TOMS 792 (`../shared/data/toms792`) and for three sets of 100 uniformly random "
          "points in the unit square (numpy `default_rng(seed).random((100, 2))`, seeds 1, 2, "
          "3). Lower is better.\n\n")
        w("**Where the errors are measured.** The global RBF columns (frond's `rbf` scheme, "
          "scipy's `RBFInterpolator`) are measured on the whole grid, like CSHEP2D's published "
          "figures. The triangulated columns (frond's `ct-*` and `linear` schemes, scipy's "
          "`CloughTocher2DInterpolator`) are defined only inside the convex hull of the nodes "
          "and are measured on the grid points inside it (the column *grid points in hull* "
          "counts them, of 1089). Where the hull does not cover the whole grid, the points left "
          "out lie along the grid's edges and corners, where an interpolant extrapolates, so "
          "these columns are not directly comparable with the whole-grid ones; the last table "
          "gives the RBF columns on the hull too, and shows how much of their error lies "
          "outside it. CSHEP2D's figures are "
          "the published test-driver output (whole grid; not available for the random "
          "sets).\n\n")
        w("Columns: `rbf MQ, Rippa c, TSVD` is `frond interp --scheme rbf --kernel mq --shape "
          "rippa --solver tsvd`; `rbf TPS` is `--scheme rbf --kernel tps --solver lu`; the "
          "`ct-*` and `linear` columns are `--scheme NAME` with the defaults (the RBF-gradient "
          "schemes use MQ with Rippa's c); scipy's RBFInterpolator uses its default kernel, "
          "the thin-plate spline, and CloughTocher2DInterpolator its defaults.\n\n")
        w("Reproduce with `bench/toms792.py --markdown doc/accuracy.md` (frond runs as one "
          "`frond interp` process per fit; scipy in-process, Debian's python3-scipy "
          f"{__import__('scipy').__version__}). The numbers depend on nothing random but the "
          "fixed seeds; `frond compare DATA --function K` prints the same kind of table for "
          "one data set and one function.\n\n")
        w("## The TOMS 792 node sets\n\n" + t1 + "\n\n")
        w("## Random node sets (100 uniform points)\n\n" + t2 + "\n\n")
        w("## Per function (SSE/SSM), node set 1\n\n")
        w("| function | " + " | ".join(short(l) for l in LABELS) + " |\n|---|"
          + "---:|" * len(LABELS) + "\n")
        for k in range(1, 11):
            w(f"| {k} | " + " | ".join(fmt_one(v) for v in per_function[k - 1]) + " |\n")
        w("\n## The RBF columns on the hull only\n\n")
        w("Mean SSE/SSM of the global RBF interpolants measured, like the triangulated "
          "schemes, on the grid points inside the convex hull of the nodes, beside their "
          "whole-grid figures and the best triangulated column.\n\n")
        names = [short(LABELS[i]) for i in RBF_COLUMNS]
        w("| node set | " + " | ".join(f"{n} (grid)" for n in names) + " | "
          + " | ".join(f"{n} (hull)" for n in names) + " | best triangulated (hull) |\n")
        w("|---|" + "---:|" * (2 * len(names) + 1) + "\n")
        tri_cols = [i for i, t in enumerate(TRIANGULATED) if t]
        for label, means, hull in hull_rows:
            bi = min(tri_cols, key=lambda i: means[i])
            w(f"| {label} | " + " | ".join(fmt_mean(means[i]) for i in RBF_COLUMNS) + " | "
              + " | ".join(fmt_mean(v) for v in hull) + f" | {fmt_mean(means[bi])} "
              f"({short(LABELS[bi])}) |\n")
        w("\n## What the numbers show\n\n")
        w("Computed from the tables above by the script:\n\n")
        for s in notes:
            w(f"- {s}\n")
        w("\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
