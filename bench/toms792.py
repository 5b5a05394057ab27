#!/usr/bin/python3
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


def summary(toms, rand):
    """Sentences computed from the measured means, so that they stay true
    when the numbers change."""
    col = {l: i for i, l in enumerate(LABELS)}
    out = []

    def count(sets, a, b):
        return sum(1 for s in sets if s[3][col[a]] < s[3][col[b]])

    allsets = toms + rand
    nt, na = len(toms), len(allsets)
    best = []
    for name, _, _, means in allsets:
        m = np.array([v for v in means[:-1]])
        best.append(short(LABELS[int(np.nanargmin(m))]))
    out.append("Lowest mean SSE/SSM among the measured methods (CSHEP2D aside), per node set: "
               + "; ".join(f"{s[0]}: {b}" for s, b in zip(allsets, best)) + ".")
    out.append(f"frond's MQ interpolant with Rippa's c is below CSHEP2D's published mean on "
               f"{count(toms, 'frond rbf MQ, Rippa c, TSVD', CSHEP)} of {nt} TOMS node sets, "
               f"and below scipy's TPS RBFInterpolator on "
               f"{count(allsets, 'frond rbf MQ, Rippa c, TSVD', 'scipy RBFInterpolator (TPS)')} "
               f"of {na} node sets.")
    diff = max(abs(s[3][col["frond rbf TPS"]] - s[3][col["scipy RBFInterpolator (TPS)"]])
               / s[3][col["scipy RBFInterpolator (TPS)"]] for s in allsets)
    out.append(f"frond's TPS and scipy's TPS (the same interpolant) agree to a relative "
               f"{diff:.1e} in mean SSE/SSM.")
    for a in ["frond ct-rbf-global", "frond ct-rbf-local"]:
        out.append(f"{short(a)} is below scipy's Clough-Tocher (Nielson gradients) on "
                   f"{count(allsets, a, 'scipy CloughTocher2D')} of {na} node sets and below "
                   f"frond's ct-nielson on {count(allsets, a, 'frond ct-nielson')} of {na}.")
    diff = max(abs(s[3][col["frond ct-nielson"]] - s[3][col["scipy CloughTocher2D"]])
               / s[3][col["scipy CloughTocher2D"]] for s in allsets)
    out.append(f"frond's ct-nielson and scipy's CloughTocher2DInterpolator (the same estimator "
               f"family) differ by at most a relative {diff:.2g} in mean SSE/SSM.")
    out.append(f"Every CT scheme is below piecewise linear on "
               + ", ".join(f"{count(allsets, a, 'frond linear')}" for a in
                           ["frond ct-rbf-global", "frond ct-rbf-local", "frond ct-nielson",
                            "frond ct-lsq"])
               + f" of {na} node sets (ct-rbf-global, ct-rbf-local, ct-nielson, ct-lsq).")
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
    notes = summary(toms, rand)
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
          "counts them, of 1089); the hull leaves out the grid's edges and corners, where "
          "errors are largest, so these columns are not directly comparable with the whole-grid "
          "ones. The last table gives the RBF columns on the hull too. CSHEP2D's figures are "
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
