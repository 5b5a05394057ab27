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
Scans that frond fits as parametric surfaces (curled, folded, steep) have
no height-field peer: their rows give frond's figures across the surface.
Then synthetic scans against their truth: frond synth-leaf flat (seeds
1-5) and rolled (--curl R), the rolled ones also forced through a height
field (--surface height --fold-max 1) to show what the parametric fit buys.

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
            rep, pts, _ = load(out)
            # the peer's nodes: frond's raw run's (scan points; smooth values move the
            # boundary nodes out to the blade's edge), the same nodes before that move
            praw, _ = run_frond(frond, scan, out + "-raw", ["--values", "raw"])
            if praw.returncode != 0:
                print(f"synthetic seed {seed} raw: {praw.stderr.strip()}", file=sys.stderr)
                continue
            _, pts_raw, nodes = load(out + "-raw")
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
            key = {(u, v): w for u, v, w in pts_raw[:, :3]}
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


def rolled(frond, radii, seeds):
    """frond synth-leaf --curl R against its truth: the default fit and a forced height field."""
    rows = []
    tmp = tempfile.mkdtemp(prefix="frond-rolled-")
    try:
        for R in radii:
            for seed in seeds:
                scan, truth = os.path.join(tmp, "s.xyz"), os.path.join(tmp, "t.xyz")
                subprocess.run([frond, "synth-leaf", "--seed", str(seed), "--curl", str(R),
                                "--out", scan, "--truth", truth], check=True)
                with open(scan) as f:
                    head = f.readline()
                true_area = float(head.split("true_area=")[1].split()[0])
                row = dict(R=R, seed=seed)
                for kind, extra in (("auto", []),
                                    ("height", ["--surface", "height", "--fold-max", "1"])):
                    out = os.path.join(tmp, f"{kind}{R}-{seed}")
                    p, dt = run_frond(frond, scan, out, ["--truth", truth] + extra)
                    if p.returncode != 0:
                        row[kind] = None
                        print(f"rolled R {R} seed {seed} {kind}: {p.stderr.strip()}", file=sys.stderr)
                        continue
                    with open(os.path.join(out, "report.json")) as f:
                        rep = json.load(f)
                    n = rep["points"] - 3  # the generator's 3 outliers
                    row[kind] = dict(surface=rep["surface"], area=rep["surface_area_margin"] / true_area - 1,
                                     truth=rep["truth_distance_sigmas"], fold=rep["fold_fraction"],
                                     removed=(rep["outliers_removed"] - 3 + rep["petiole_removed"]) / n,
                                     seconds=dt)
                a = row["auto"]
                if a:
                    print(f"rolled R {R} seed {seed}: {a['surface']}, area {100 * a['area']:+.2f}%, "
                          f"truth {a['truth']:.3f} sigma; height field: "
                          + (f"area {100 * row['height']['area']:+.2f}%, truth "
                             f"{row['height']['truth']:.3f} sigma" if row["height"] else "failed"))
                rows.append(row)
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
            rep_raw, pts_raw, nodes_raw = (load(out + "-raw") if praw.returncode == 0
                                           else ({"scaled_rms": float("nan")}, None, None))
            par = rep["surface"] == "parametric"
            nan = float("nan")
            smooth = rep["scaled_rms"]
            if par:  # no height field to compare with a height-field peer
                sc, sc_nan, nf = nan, 0, nan
            else:
                # the peer on the raw run's nodes (scan points: smooth values move the boundary
                # nodes out to the blade's edge) and its tested points, frond smooth on the same
                tested = pts_raw[:, 4] == 1
                sc, sc_nan, sc_dt = scipy_ct(pts_raw, nodes_raw, tested)
                both = tested & np.isfinite(pts[:, 3])
                e, w = pts[both, 3] - pts[both, 2], pts[both, 2]
                smooth = np.sqrt(np.mean(e ** 2)) / (w.max() - w.min())
                nrem = rep["outliers_removed"] + rep.get("petiole_removed", 0)
                kept = pts[: len(pts) - nrem]
                res = loo_noise(kept[:, :2], kept[:, 2])
                wt = kept[kept[:, 4] == 1, 2]
                nf = np.sqrt(np.mean(res[kept[:, 4] == 1] ** 2)) / (wt.max() - wt.min())
            row = dict(name=name, points=rep["points"], nodes=rep["triangulation_points"],
                       tested=rep["points_tested"], smooth=smooth,
                       raw=rep_raw["scaled_rms"], scipy=sc, scipy_nan=sc_nan,
                       noise=nf, noise_frond=rep["noise_floor"], seconds=dt,
                       area=rep["surface_area"], projected=rep["projected_area"],
                       area_margin=rep["surface_area_margin"],
                       across=rep["distance_robust"] / rep["noise_normal"],
                       far=rep["far_share"], outliers=rep["outliers_removed"],
                       petiole=rep["petiole_removed"], surface=rep["surface"],
                       fold=rep["fold_fraction"], steep=rep["steep_fraction"],
                       distortion=rep["area_distortion"])
            rows.append(row)
            print(f"{name}: {row['surface']}, frond {row['smooth']:.5f} raw {row['raw']:.5f} "
                  f"scipy CT raw {sc:.5f}, noise floor {nf:.5f}, distance {row['across']:.3f} "
                  f"floors ({100 * row['far']:.1f}% beyond 5), {row['nodes']} nodes, {dt:.2f} s")
            if picdir:
                shutil.copy(os.path.join(out, "leaf.png"), os.path.join(picdir, name + ".png"))
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    synth = synthetic(args.frond, range(1, 6))
    curled = rolled(args.frond, (8.5, 10, 14, 20), range(1, 4))
    if args.markdown:
        write_markdown(args.markdown, rows, refused, synth, curled)
    return 0


def write_markdown(path, rows, refused, synth, curled):
    with open(path, "w") as f:
        f.write("# frond leaf on the shared leaf scans\n\n")
        f.write("Generated by `bench/leaves.py --markdown doc/leaves.md` (frond's default "
                "pipeline: concave outline, Gmsh nodes snapped to scan points, at most 10% of the "
                "points as nodes, smoothed node values, ct-rbf-local). Scaled RMS is the seed's: "
                "RMS over the tested points (scan points that are not nodes, inside the mesh) "
                "divided by the range of their heights. scipy CT is "
                "CloughTocher2DInterpolator on frond's node positions with raw values (the "
                "height of the scan point each node sits on: the nodes of frond's raw run, whose "
                "mesh stays on the outline), tested on the same points as frond raw, and frond "
                "smooth is scored on those points too (its own report, with the band out to the "
                "edge, tests the outline's points as well). The "
                "noise floor is recomputed by the script: a leave-one-out local quadratic fit "
                "of the 30 nearest points in the plane frame, over the tested points; no "
                "surface through noisy points can score much below it on held-out points. "
                "Across the surface: frond's robust RMS of the tested points' distances to the "
                "surface (1.4826 x their median magnitude) over its local-quadric noise floor "
                "(the same figure of leave-one-out residuals of quadratics fitted to the 30 "
                "nearest points in space, along their own normal). Surface area: over the outline, "
                "which runs through the outermost points; with the margin: over the mesh moved "
                "out to the blade's edge beyond them (half the spacing of the rows of points "
                "inward from the outline).\n\n")
        f.write("| scan | fit | fold / steep | points | petiole | nodes | tested | frond smooth | "
                "frond raw | scipy CT raw | smooth / scipy | noise floor | smooth / noise | "
                "across / floor | beyond 5 floors | surface area | with the margin | projected | "
                "seconds |\n")
        f.write("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n")

        def num(v, fmt):
            return "—" if not np.isfinite(v) else format(v, fmt)
        for r in rows:
            f.write(f"| {r['name']} | {r['surface']} | {r['fold']:.3f} / {r['steep']:.3f} | "
                    f"{r['points']} | {r['petiole']} | {r['nodes']} | {r['tested']} | "
                    f"{r['smooth']:.5f} | {r['raw']:.5f} | {num(r['scipy'], '.5f')} | "
                    f"{num(r['smooth'] / r['scipy'], '.3f')} | {num(r['noise'], '.5f')} | "
                    f"{num(r['smooth'] / r['noise'], '.3f')} | {r['across']:.3f} | "
                    f"{100 * r['far']:.1f}% | {r['area']:.1f} | "
                    f"{r['area_margin']:.1f} | {r['projected']:.1f} | {r['seconds']:.2f} |\n")
        f.write("\nfit: frond's choice (option surface auto): a height field over the plane, or "
                "a parametric surface over the flattened leaf when more than 5% of the points "
                "fold over the plane or more than 5% are steeper than 60 degrees (fold / steep: "
                "those shares). A parametric fit's scaled RMS is of the distances along the "
                "normal, and its projected area is the flattened leaf's; no height-field peer "
                "applies (—).\n")
        if refused:
            f.write("\nRefused:\n\n")
            for name, msg in refused:
                f.write(f"- {name}: {msg}\n")
        f.write("\nSeconds: the whole `frond leaf` process (read, fit, score, all outputs and "
                "the picture), wall clock on the machine that ran the script.\n\n")
        f.write("## Synthetic scans against their truth\n\n"
                "`frond synth-leaf --seed N` (4,000 blade points, noise sigma 0.5% of the height "
                "range, 3 outliers), fitted by the default pipeline; RMS of the fitted height "
                "minus the true height over the tested points, in units of sigma (the scan "
                "itself is 1 sigma from the truth). scipy CT: CloughTocher2DInterpolator on "
                "frond's node positions (its raw run's, on the scan points) with raw values, on "
                "the same points where it is defined (frond's mesh reaches the blade's edge, "
                "beyond scipy's hull).\n\n"
                "| seed | points | nodes | frond / sigma | scipy CT raw / sigma |\n|---|---|---|---|---|\n")
        for r in synth:
            f.write(f"| {r['seed']} | {r['points']} | {r['nodes']} | {r['frond']:.3f} | "
                    f"{r['scipy']:.3f} |\n")
        f.write("\n### Rolled\n\n"
                "`frond synth-leaf --seed N --curl R` (the same blades rolled around the midrib "
                "with radius R mm: the margins, 23 mm out, turn up to 160 degrees at R = 8.5), "
                "fitted by the default pipeline and, beside it, forced through a height field "
                "(`--surface height --fold-max 1`). Area: `surface_area_margin` against the "
                "header's `true_area`. Truth: `truth_distance`, the RMS distance of the true "
                "points to the surface, in sigma. Removed: points taken beyond the generator's 3 "
                "outliers.\n\n"
                "| R | seed | fold | fit | area | truth / sigma | removed | seconds | height field: "
                "area | truth / sigma |\n|---|---|---|---|---|---|---|---|---|---|\n")
        for r in curled:
            a, h = r["auto"], r["height"]
            if not a:
                f.write(f"| {r['R']} | {r['seed']} | failed | | | | | | | |\n")
                continue
            hs = (f"{100 * h['area']:+.2f}% | {h['truth']:.3f}" if h else "failed | ")
            f.write(f"| {r['R']} | {r['seed']} | {a['fold']:.3f} | {a['surface']} | "
                    f"{100 * a['area']:+.2f}% | {a['truth']:.3f} | {100 * a['removed']:.2f}% | "
                    f"{a['seconds']:.2f} | {hs} |\n")
        f.write("\n")
        for r in rows:
            f.write(f"## {r['name']}\n\n![{r['name']}](leaves/{r['name']}.png)\n\n")


if __name__ == "__main__":
    sys.exit(main())
