#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers
"""Run frond leaf on every shared leaf scan and write doc/leaves.md.

For each scan: frond's default pipeline (smooth node values, ct-rbf-local)
and the same with raw values, beside scipy's CloughTocher2DInterpolator on
the same node positions with raw values (the height of the scan point each
node sits on), all scored on the same tested points as the seed does
(scaled RMS = RMS / range of the tested heights).  The noise floor is
recomputed here independently of frond: a leave-one-out local quadratic
fit of the 30 nearest points in the plane frame, over the tested points.

usage: bench/leaves.py [--frond PATH] [--data DIR] [--markdown doc/leaves.md]
Needs Debian's python3-scipy (run with /usr/bin/python3).
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np
from scipy.interpolate import CloughTocher2DInterpolator
from scipy.spatial import cKDTree

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def run_frond(frond, scan, out, extra):
    t0 = time.perf_counter()
    p = subprocess.run([frond, "leaf", scan, "--out", out, "--quiet"] + extra,
                       capture_output=True, text=True)
    dt = time.perf_counter() - t0
    return p, dt


def load(out):
    with open(os.path.join(out, "report.json")) as f:
        rep = json.load(f)
    pts = np.loadtxt(os.path.join(out, "points.txt"), comments="#", ndmin=2)
    nodes = np.loadtxt(os.path.join(out, "nodes.txt"), comments="#", ndmin=2)
    return rep, pts, nodes


def loo_noise(uv, w, k=30):
    tree = cKDTree(uv)
    _, idx = tree.query(uv, k + 1)
    res = np.empty(len(w))
    for i, nb in enumerate(idx):
        nb = nb[nb != i][:k]
        d = uv[nb] - uv[i]
        a = np.c_[np.ones(len(nb)), d, d[:, 0] ** 2, d[:, 0] * d[:, 1], d[:, 1] ** 2]
        res[i] = np.linalg.lstsq(a, w[nb], rcond=None)[0][0] - w[i]
    return res


def scipy_ct(pts, nodes, tested):
    """scipy CT on the node positions with the raw heights of their scan points."""
    key = {(u, v): w for u, v, w in pts[:, :3]}
    raw = np.array([key[(u, v)] for u, v in nodes[:, :2]])
    t0 = time.perf_counter()
    ct = CloughTocher2DInterpolator(nodes[:, :2], raw)
    f = ct(pts[tested, 0], pts[tested, 1])
    dt = time.perf_counter() - t0
    w = pts[tested, 2]
    ok = np.isfinite(f)
    rng = w.max() - w.min()
    return np.sqrt(np.mean((f[ok] - w[ok]) ** 2)) / rng, int((~ok).sum()), dt


def synthetic(frond, seeds):
    """frond against the truth of synthetic scans, and scipy CT on the same nodes (raw values)."""
    rows = []
    tmp = tempfile.mkdtemp(prefix="frond-synth-")
    try:
        for seed in seeds:
            scan, truth = os.path.join(tmp, "s.xyz"), os.path.join(tmp, "t.xyz")
            subprocess.run([frond, "synth-leaf", "--seed", str(seed), "--out", scan, "--truth", truth],
                           check=True)
            out = os.path.join(tmp, f"fit{seed}")
            p, dt = run_frond(frond, scan, out, ["--truth", truth])
            if p.returncode != 0:
                print(f"synthetic seed {seed}: {p.stderr.strip()}", file=sys.stderr)
                continue
            rep, pts, nodes = load(out)
            sigma = rep["truth_sigma"]
            o, r = np.array(rep["frame"]["origin"]), np.array(rep["frame"]["rotation"])
            xyz, txyz = np.loadtxt(scan), np.loadtxt(truth)
            uvw, tuvw = (xyz - o) @ r.T, (txyz - o) @ r.T
            # points.txt rows to scan points (the same points in the same frame)
            d, idx = cKDTree(uvw).query(pts[:, :3])
            tested = (pts[:, 4] == 1) & (d < 1e-6 * np.abs(uvw).max())
            t = tuvw[idx[tested]]
            ok = np.all(np.isfinite(t), axis=1)
            t = t[ok]
            key = {(u, v): w for u, v, w in pts[:, :3]}
            raw = np.array([key[(u, v)] for u, v in nodes[:, :2]])
            f = CloughTocher2DInterpolator(nodes[:, :2], raw)(t[:, 0], t[:, 1])
            good = np.isfinite(f)
            sc = np.sqrt(np.mean((f[good] - t[good, 2]) ** 2)) / sigma
            rows.append(dict(seed=seed, points=rep["points"], nodes=rep["triangulation_points"],
                             frond=rep["truth_rms_sigmas"], scipy=sc, seconds=dt))
            print(f"synthetic seed {seed}: frond {rep['truth_rms_sigmas']:.3f} sigma, "
                  f"scipy CT raw on the same nodes {sc:.3f} sigma")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return rows


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--frond", default=os.path.join(ROOT, "_build", "cli", "frond"))
    ap.add_argument("--data", default=os.path.join(ROOT, "..", "shared", "data"))
    ap.add_argument("--markdown", default=None)
    args = ap.parse_args()
    leaves = os.path.join(args.data, "leaves")
    if not os.path.isdir(leaves):
        print(f"leaves.py: {leaves} not found", file=sys.stderr)
        return 77
    scans = sorted(f for f in os.listdir(leaves) if f.endswith(".xyz"))
    picdir = os.path.join(ROOT, "doc", "leaves") if args.markdown else None
    if picdir:
        os.makedirs(picdir, exist_ok=True)
    rows, refused = [], []
    tmp = tempfile.mkdtemp(prefix="frond-leaves-")
    try:
        for scan in scans:
            name = scan[:-4]
            path = os.path.join(leaves, scan)
            out = os.path.join(tmp, name)
            p, dt = run_frond(args.frond, path, out, [])
            if p.returncode != 0:
                msg = p.stderr.strip().split(": ", 2)[-1]
                refused.append((name, msg))
                print(f"{name}: refused: {msg}")
                continue
            rep, pts, nodes = load(out)
            praw, _ = run_frond(args.frond, path, out + "-raw", ["--values", "raw"])
            rep_raw = load(out + "-raw")[0] if praw.returncode == 0 else {"scaled_rms": float("nan")}
            tested = pts[:, 4] == 1
            sc, sc_nan, sc_dt = scipy_ct(pts, nodes, tested)
            nrem = rep["outliers_removed"] + rep.get("petiole_removed", 0)
            kept = pts[: len(pts) - nrem]
            res = loo_noise(kept[:, :2], kept[:, 2])
            wt = kept[kept[:, 4] == 1, 2]
            nf = np.sqrt(np.mean(res[kept[:, 4] == 1] ** 2)) / (wt.max() - wt.min())
            row = dict(name=name, points=rep["points"], nodes=rep["triangulation_points"],
                       tested=rep["points_tested"], smooth=rep["scaled_rms"],
                       raw=rep_raw["scaled_rms"], scipy=sc, scipy_nan=sc_nan,
                       noise=nf, noise_frond=rep["noise_floor"], seconds=dt,
                       area=rep["surface_area"], projected=rep["projected_area"],
                       area_margin=rep["surface_area_margin"],
                       across=rep["distance_robust"] / rep["noise_normal"],
                       outliers=rep["outliers_removed"])
            rows.append(row)
            print(f"{name}: frond {row['smooth']:.5f} raw {row['raw']:.5f} scipy CT raw {sc:.5f} "
                  f"ratio {row['smooth'] / sc:.3f}, noise floor {nf:.5f} ratio "
                  f"{row['smooth'] / nf:.3f}, distance {row['across']:.3f} floors, "
                  f"{row['nodes']} nodes, {dt:.2f} s")
            if picdir:
                shutil.copy(os.path.join(out, "leaf.png"), os.path.join(picdir, name + ".png"))
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    synth = synthetic(args.frond, range(1, 6))
    if args.markdown:
        write_markdown(args.markdown, rows, refused, synth)
    return 0


def write_markdown(path, rows, refused, synth):
    with open(path, "w") as f:
        f.write("# frond leaf on the shared leaf scans\n\n")
        f.write("Generated by `bench/leaves.py --markdown doc/leaves.md` (frond's default "
                "pipeline: concave outline, Gmsh nodes snapped to scan points, at most 10% of the "
                "points as nodes, smoothed node values, ct-rbf-local). Scaled RMS is the seed's: "
                "RMS over the tested points (scan points that are not nodes, inside the mesh) "
                "divided by the range of their heights. scipy CT is "
                "CloughTocher2DInterpolator on frond's node positions with raw values (the "
                "height of the scan point each node sits on), tested on the same points. The "
                "noise floor is recomputed by the script: a leave-one-out local quadratic fit "
                "of the 30 nearest points in the plane frame, over the tested points; no "
                "surface through noisy points can score much below it on held-out points. "
                "Across the surface: frond's robust RMS of the tested points' distances to the "
                "surface (1.4826 x their median magnitude) over its local-quadric noise floor "
                "(the same figure of leave-one-out residuals of quadratics fitted to the 30 "
                "nearest points in space, along their own normal). Area with the margin: the "
                "surface area plus the band between the outline, which runs through the "
                "outermost points, and the blade's edge beyond them.\n\n")
        f.write("| scan | points | nodes | tested | frond smooth | frond raw | scipy CT raw | "
                "smooth / scipy | noise floor | smooth / noise | across / floor | surface area | "
                "with the margin | projected | seconds |\n")
        f.write("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n")
        for r in rows:
            f.write(f"| {r['name']} | {r['points']} | {r['nodes']} | {r['tested']} | "
                    f"{r['smooth']:.5f} | {r['raw']:.5f} | {r['scipy']:.5f} | "
                    f"{r['smooth'] / r['scipy']:.3f} | {r['noise']:.5f} | "
                    f"{r['smooth'] / r['noise']:.3f} | {r['across']:.3f} | {r['area']:.1f} | "
                    f"{r['area_margin']:.1f} | {r['projected']:.1f} | {r['seconds']:.2f} |\n")
        if refused:
            f.write("\nRefused (not single-valued over the least-squares plane):\n\n")
            for name, msg in refused:
                f.write(f"- {name}: {msg}\n")
        f.write("\nSeconds: the whole `frond leaf` process (read, fit, score, all outputs and "
                "the picture), wall clock on the machine that ran the script.\n\n")
        f.write("## Synthetic scans against their truth\n\n"
                "`frond synth-leaf --seed N` (4,000 blade points, noise sigma 0.5% of the height "
                "range, 3 outliers), fitted by the default pipeline; RMS of the fitted height "
                "minus the true height over the tested points, in units of sigma (the scan "
                "itself is 1 sigma from the truth). scipy CT: CloughTocher2DInterpolator on "
                "frond's node positions with raw values, on the same points.\n\n"
                "| seed | points | nodes | frond / sigma | scipy CT raw / sigma |\n|---|---|---|---|---|\n")
        for r in synth:
            f.write(f"| {r['seed']} | {r['points']} | {r['nodes']} | {r['frond']:.3f} | "
                    f"{r['scipy']:.3f} |\n")
        f.write("\n")
        for r in rows:
            f.write(f"## {r['name']}\n\n![{r['name']}](leaves/{r['name']}.png)\n\n")


if __name__ == "__main__":
    sys.exit(main())
