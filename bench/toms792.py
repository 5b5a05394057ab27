#!/usr/bin/python3
"""Renka & Brown's TOMS 792 test suite: frond beside scipy and CSHEP2D.

For each of the five node sets in ../shared/data/toms792 and each of the ten
test functions, fit the node values, evaluate on the 33x33 grid of the unit
square and compute SSE/SSM (the sum of squared errors over the sum of squared
deviations of the true values from their mean), as CSHEP2D's published test
driver does.  frond runs as a whole `frond interp` process per fit; scipy's
RBFInterpolator (thin-plate spline, its default kernel) runs in-process.

usage: bench/toms792.py [--frond PATH] [--data DIR] [--markdown FILE]
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile

import numpy as np
from scipy.interpolate import RBFInterpolator

HERE = os.path.dirname(os.path.abspath(__file__))
NODE_SETS = ["nodes1_franke100", "nodes2_franke33", "nodes3_lawson25",
             "nodes4_random100", "nodes5_grid81"]

# frond configurations: (label, interp options)
FROND_RUNS = [
    ("frond MQ, Rippa c, TSVD", ["--kernel", "mq", "--shape", "rippa", "--solver", "tsvd"]),
    ("frond TPS", ["--kernel", "tps", "--solver", "lu"]),
]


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


def sse_ssm(v, t):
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


def frond_fit(frond, opts, nodes, f, grid, tmp):
    data, query = os.path.join(tmp, "data.txt"), os.path.join(tmp, "grid.txt")
    np.savetxt(data, np.c_[nodes, f], fmt="%.17g")
    if not os.path.exists(query):
        np.savetxt(query, grid, fmt="%.17g")
    out = subprocess.run([frond, "interp", *opts, data, query], capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"toms792.py: frond failed: {out.stderr.strip()}")
    return np.loadtxt(out.stdout.splitlines())[:, 2]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--frond", default=os.path.join(HERE, "..", "_build", "cli", "frond"))
    ap.add_argument("--data", default=os.environ.get(
        "FROND_DATA", os.path.join(HERE, "..", "..", "shared", "data")))
    ap.add_argument("--markdown", help="write the table as Markdown to this file")
    args = ap.parse_args()
    pub = published(os.path.join(args.data, "toms792", "cshep2d_reference_errors.txt"))
    g = np.linspace(0, 1, 33)
    X, Y = np.meshgrid(g, g)
    grid = np.c_[X.ravel(), Y.ravel()]
    labels = [r[0] for r in FROND_RUNS] + ["scipy RBFInterpolator (TPS)", "CSHEP2D (published)"]
    means = {}
    per_function = {}
    with tempfile.TemporaryDirectory() as tmp:
        for s, name in enumerate(NODE_SETS, start=1):
            nodes = np.loadtxt(os.path.join(args.data, "toms792", name + ".txt"))
            sums = np.zeros(len(labels))
            for k in range(1, 11):
                f = test_function(k, nodes[:, 0], nodes[:, 1])
                t = test_function(k, grid[:, 0], grid[:, 1])
                row = [sse_ssm(frond_fit(args.frond, opts, nodes, f, grid, tmp), t)
                       for _, opts in FROND_RUNS]
                row.append(sse_ssm(RBFInterpolator(nodes, f)(grid), t))
                row.append(pub[(s, k)])
                per_function[(s, k)] = row
                sums += np.array(row) / 10
                print(f"set {s} f{k:2d} " + " ".join(f"{v:10.3g}" for v in row), file=sys.stderr)
            means[s] = sums
    lines = ["| node set | n | " + " | ".join(labels) + " |",
             "|---|---|" + "---|" * len(labels)]
    for s, name in enumerate(NODE_SETS, start=1):
        n = len(np.loadtxt(os.path.join(args.data, "toms792", name + ".txt")))
        lines.append(f"| {s} ({name.split('_')[1]}) | {n} | "
                     + " | ".join(f"{v:.5f}" for v in means[s]) + " |")
    table = "\n".join(lines)
    print(table)
    if args.markdown:
        with open(args.markdown, "w") as f:
            f.write("# Accuracy: the TOMS 792 test suite\n\n")
            f.write("Mean SSE/SSM over Renka & Brown's ten test functions, on the 33x33 grid of "
                    "the unit square, for the five node sets of TOMS 792 "
                    "(`../shared/data/toms792`). Lower is better.\n\n")
            f.write(f"Reproduce with `bench/toms792.py --markdown doc/accuracy.md` "
                    f"(frond {FROND_RUNS[0][1]!r} runs as `frond interp` processes; scipy "
                    f"in-process; CSHEP2D's figures are the published ones).\n\n")
            f.write(table + "\n\n")
            f.write("Per function (SSE/SSM), node set 1:\n\n")
            f.write("| function | " + " | ".join(labels) + " |\n|---|" + "---|" * len(labels) + "\n")
            for k in range(1, 11):
                f.write(f"| {k} | " + " | ".join(f"{v:.3g}" for v in per_function[(1, k)]) + " |\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
