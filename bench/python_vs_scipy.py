#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers
"""The Python package frond against scipy.interpolate, in-process, same data.

  data    n = 3,000 pseudo-random sites in the unit square (fixed seed) with
          Franke's function, m = 100,000 pseudo-random queries (another seed);
          errors are against Franke's function itself.
  MQ      frond.RBF(xy, f, kernel="mq", c=C, degree=0, solver=S) against
          scipy.interpolate.RBFInterpolator(xy, f, kernel="multiquadric",
          epsilon=1/C, degree=0): the same interpolant (scipy's -sqrt(1 + (eps r)^2)
          is frond's sqrt(C^2 + r^2) times -eps, which the coefficients absorb).
          C is fixed for both, Franke's rule 1.25 D / sqrt(n) (frond.shape(...,
          strategy="franke")), not Rippa's search, which scipy has no peer for.
          S = lu is like with like (scipy solves the same saddle system by LU);
          frond's default (auto: ldlt's null-space Cholesky where tsvd would
          truncate nothing, else tsvd), ldlt and tsvd (the seed's solver) are
          shown too.
  CT      frond.Interpolator(xy, f, scheme="ct-nielson") against
          scipy.interpolate.CloughTocher2DInterpolator(xy, f): Clough-Tocher on the
          Delaunay triangulation with Nielson's gradients (the elements' edge
          conditions differ); errors over the queries inside the convex hull.

Each measurement runs in a child process of its own (this file with --child), so
that its peak memory is its own: VmHWM from /proc/self/status at the end, and
the rise over VmRSS just before the fit.  Times are of the fit (constructor) and
the evaluation (one call on all queries), perf_counter in the child; a row's
time is the median over --runs runs (default 5), all rows interleaved in each
run.  Every child runs on --threads threads (OPENBLAS_NUM_THREADS and
OMP_NUM_THREADS; default 1), so that both sides use the same cores.

--profile also times, for frond's rows, the C calls alone (the same ctypes call
without the package's argument checks and array handling) to show where the
time goes.  Run with /usr/bin/python3 (Debian's numpy and scipy); the package is
taken from --build/python (default ../_build/python).
"""
import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
SITE_SEED = 20240607
QUERY_SEED = 7

CASES = {
    # name: (peer group, description)
    "scipy-rbf": ("mq", "scipy RBFInterpolator(kernel='multiquadric', epsilon=1/C, degree=0)"),
    "frond-rbf-lu": ("mq", "frond.RBF(kernel='mq', c=C, degree=0, solver='lu')"),
    "frond-rbf-ldlt": ("mq", "frond.RBF(kernel='mq', c=C, degree=0, solver='ldlt')"),
    "frond-rbf-default": ("mq", "frond.RBF(kernel='mq', c=C, degree=0) (frond's default solver, auto)"),
    "frond-rbf-tsvd": ("mq", "frond.RBF(kernel='mq', c=C, degree=0, solver='tsvd')"),
    "scipy-ct": ("ct", "scipy CloughTocher2DInterpolator"),
    "frond-ct-nielson": ("ct", "frond.Interpolator(scheme='ct-nielson')"),
}


def franke(np, x, y):
    return (0.75 * np.exp(-((9 * x - 2) ** 2 + (9 * y - 2) ** 2) / 4)
            + 0.75 * np.exp(-(9 * x + 1) ** 2 / 49 - (9 * y + 1) / 10)
            + 0.5 * np.exp(-((9 * x - 7) ** 2 + (9 * y - 3) ** 2) / 4)
            - 0.2 * np.exp(-(9 * x - 4) ** 2 - (9 * y - 7) ** 2))


def proc_status(key):
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith(key + ":"):
                return int(line.split()[1]) / 1024.0  # MiB
    return float("nan")


def child(case, n, m, c, profile):
    import warnings

    import numpy as np

    xy = np.random.default_rng(SITE_SEED).random((n, 2))
    f = franke(np, xy[:, 0], xy[:, 1])
    q = np.random.default_rng(QUERY_SEED).random((m, 2))
    truth = franke(np, q[:, 0], q[:, 1])
    out = {"case": case}
    if case.startswith("scipy"):
        from scipy.interpolate import CloughTocher2DInterpolator, RBFInterpolator
    else:
        import frond
    rss0 = proc_status("VmRSS")
    caught = []
    with warnings.catch_warnings(record=True) as w:
        warnings.simplefilter("always")
        t0 = time.perf_counter()
        if case == "scipy-rbf":
            obj = RBFInterpolator(xy, f, kernel="multiquadric", epsilon=1.0 / c, degree=0)
        elif case.startswith("frond-rbf"):
            solver = case.split("-")[-1]
            given = {} if solver == "default" else {"solver": solver}
            obj = frond.RBF(xy, f, kernel="mq", c=c, degree=0, **given)
        elif case == "scipy-ct":
            obj = CloughTocher2DInterpolator(xy, f)
        else:
            obj = frond.Interpolator(xy, f, scheme="ct-nielson")
        t1 = time.perf_counter()
        v = obj(q)
        t2 = time.perf_counter()
        caught = [str(x.message) for x in w]
    out.update(fit=t1 - t0, eval=t2 - t1, peak_mib=proc_status("VmHWM"),
               rise_mib=proc_status("VmHWM") - rss0, warnings=caught)
    ok = np.isfinite(v)
    e = v[ok] - truth[ok]
    out.update(rms=float(np.sqrt(np.mean(e * e))), max=float(np.abs(e).max()),
               finite=int(ok.sum()))
    np.save(os.environ["FROND_BENCH_VALUES"], v)
    if profile and case.startswith("frond"):
        out.update(profile_frond(frond, obj, xy, f, q, c, case))
    print(json.dumps(out))


def profile_frond(frond, obj, xy, f, q, c, case):
    """The same work through the bare ctypes calls: what the package adds."""
    import ctypes

    import numpy as np
    from frond import _lib

    L = _lib.lib
    m = q.shape[0]
    val = np.empty(m)
    qp, vp = _lib.dptr(q), _lib.dptr(val)
    res = {}
    if case.startswith("frond-rbf"):
        h = obj._h
        t0 = time.perf_counter()
        L.frond_rbf_eval(h, m, qp, vp, None, None)
        res["eval_c"] = time.perf_counter() - t0
        # the fit: create, options, fit, destroy, as the constructor does
        r = ctypes.c_void_p()
        err = _lib.Error()
        t0 = time.perf_counter()
        L.frond_rbf_create(ctypes.byref(r), None, err)
        opts = [("kernel", "mq"), ("c", repr(c)), ("degree", "0")]
        if case.split("-")[-1] != "default":
            opts.append(("solver", case.split("-")[-1]))
        for k, v in opts:
            L.frond_rbf_set_option(r, k.encode(), v.encode())
        L.frond_rbf_fit(r, xy.shape[0], _lib.dptr(xy), 1, _lib.dptr(f))
        res["fit_c"] = time.perf_counter() - t0
        L.frond_rbf_destroy(ctypes.byref(r))
    else:
        it = obj._handles.items[0]
        t0 = time.perf_counter()
        L.frond_interp_eval(it, m, qp, vp, None)
        res["eval_c"] = time.perf_counter() - t0
        sch = L.frond_scheme_by_name(b"ct-nielson")
        h = ctypes.c_void_p()
        p = ctypes.c_void_p()
        err = _lib.Error()
        t0 = time.perf_counter()
        L.frond_interp_create(ctypes.byref(h), sch, err)
        L.frond_points_create(ctypes.byref(p), xy.shape[0], 1, _lib.dptr(xy), _lib.dptr(f), err)
        t_points = time.perf_counter()
        L.frond_interp_fit(h, p)
        t1 = time.perf_counter()
        res["fit_c"] = t1 - t0
        res["fit_c_points_create"] = t_points - t0
        L.frond_points_destroy(ctypes.byref(p))
        L.frond_interp_destroy(ctypes.byref(h))
    # the fixed cost of one call: one query, many calls, through the package and bare
    calls = 20000
    q1 = np.ascontiguousarray(q[:1])
    v1 = np.empty(1)
    bare = ((lambda: L.frond_rbf_eval(obj._h, 1, _lib.dptr(q1), _lib.dptr(v1), None, None))
            if case.startswith("frond-rbf") else
            (lambda: L.frond_interp_eval(obj._handles.items[0], 1, _lib.dptr(q1), _lib.dptr(v1),
                                         None)))
    t0 = time.perf_counter()
    for _ in range(calls):
        obj(q1)
    t1 = time.perf_counter()
    for _ in range(calls):
        bare()
    t2 = time.perf_counter()
    res["call_us"] = (t1 - t0) / calls * 1e6
    res["bare_call_us"] = (t2 - t1) / calls * 1e6
    return res


def run_child(case, args, c, values_path):
    env = dict(os.environ)
    t = str(args.threads)
    env.update(OPENBLAS_NUM_THREADS=t, OMP_NUM_THREADS=t, FROND_BENCH_VALUES=values_path)
    pkg = os.path.join(os.path.abspath(args.build), "python")
    env["PYTHONPATH"] = pkg + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
    cmd = [sys.executable, os.path.abspath(__file__), "--child", case, "--sites", str(args.sites),
           "--queries", str(args.queries), "--c", repr(c)]
    if args.profile:
        cmd.append("--profile")
    p = subprocess.run(cmd, env=env, capture_output=True, text=True)
    if p.returncode != 0:
        raise SystemExit("child %s failed:\n%s" % (case, p.stderr))
    return json.loads(p.stdout.strip().splitlines()[-1])


def machine():
    cpu = platform.processor()
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return "%s, %d cores, Linux %s, Python %s" % (cpu, os.cpu_count(), platform.release(),
                                                  platform.python_version())


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--sites", type=int, default=3000)
    ap.add_argument("--queries", type=int, default=100000)
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--cases", default=",".join(CASES))
    ap.add_argument("--build", default=os.path.join(ROOT, "_build"))
    ap.add_argument("--profile", action="store_true")
    ap.add_argument("--json", help="write every run's measurements here")
    ap.add_argument("--child", help=argparse.SUPPRESS)
    ap.add_argument("--c", type=float, help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child:
        return child(args.child, args.sites, args.queries, args.c, args.profile)

    import tempfile

    import numpy as np

    sys.path.insert(0, os.path.join(os.path.abspath(args.build), "python"))
    import frond
    import scipy

    xy = np.random.default_rng(SITE_SEED).random((args.sites, 2))
    c = frond.shape(xy, strategy="franke").c
    cases = args.cases.split(",")
    runs = {k: [] for k in cases}
    values = {}
    with tempfile.TemporaryDirectory(prefix="frond-bench-") as tmp:
        for r in range(args.runs):
            order = cases[r % len(cases):] + cases[:r % len(cases)]  # rotate: interleaved
            for case in order:
                path = os.path.join(tmp, case + ".npy")
                runs[case].append(run_child(case, args, c, path))
                if r == 0:
                    values[case] = np.load(path)
                print("run %d %-16s fit %.3f s  eval %.3f s" % (
                    r + 1, case, runs[case][-1]["fit"], runs[case][-1]["eval"]),
                    file=sys.stderr)
    if args.json:
        with open(args.json, "w") as f:
            json.dump({"c": c, "runs": runs}, f, indent=1)

    med = {k: {key: statistics.median(x[key] for x in v) for key in
               ("fit", "eval", "peak_mib", "rise_mib")} for k, v in runs.items()}
    for k in med:
        med[k]["total"] = statistics.median(x["fit"] + x["eval"] for x in runs[k])
    print("## frond's Python package against scipy.interpolate (bench/python_vs_scipy.py)\n")
    print("%s; numpy %s, scipy %s, frond %s (%s); %d sites, %d queries, %d thread%s per "
          "process, median of %d interleaved runs; MQ with a fixed c = %.6g (Franke's "
          "rule), not Rippa's.\n" % (machine(), np.__version__, scipy.__version__,
                                     frond.__version__, frond.library_path, args.sites,
                                     args.queries, args.threads,
                                     "" if args.threads == 1 else "s", args.runs, c))
    print("| case | fit s | eval s | total s | total / scipy | peak RSS MiB | rise MiB "
          "| RMS error | max error |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    peer = {"mq": "scipy-rbf", "ct": "scipy-ct"}
    for k in cases:
        p = peer[CASES[k][0]]
        ratio = med[k]["total"] / med[p]["total"] if p in med else float("nan")
        x = runs[k][0]
        print("| %s | %.3f | %.3f | %.3f | %.3f | %.0f | %.0f | %.3e | %.3e |" % (
            CASES[k][1], med[k]["fit"], med[k]["eval"], med[k]["total"], ratio,
            med[k]["peak_mib"], med[k]["rise_mib"], x["rms"], x["max"]))
    print()
    for k in cases:
        p = peer[CASES[k][0]]
        if k == p or p not in values:
            continue
        a, b = values[k], values[p]
        ok = np.isfinite(a) & np.isfinite(b)
        print("- %s vs %s: values differ by %.2e at most (RMS %.2e) at the %d queries "
              "where both are finite; NaN at %d (frond) and %d (scipy)" % (
                  k, p, np.abs(a[ok] - b[ok]).max(), np.sqrt(np.mean((a[ok] - b[ok]) ** 2)),
                  ok.sum(), np.isnan(a).sum(), np.isnan(b).sum()))
    warned = {k: runs[k][0]["warnings"] for k in cases if runs[k][0]["warnings"]}
    for k, w in warned.items():
        print("- %s warned: %s" % (k, "; ".join(w)))
    if args.profile:
        print()
        for k in cases:
            if not k.startswith("frond"):
                continue
            fc = statistics.median(x["fit_c"] for x in runs[k])
            ec = statistics.median(x["eval_c"] for x in runs[k])
            extra = ""
            if "fit_c_points_create" in runs[k][0]:
                extra = " (frond_points_create %.4f s of it)" % statistics.median(
                    x["fit_c_points_create"] for x in runs[k])
            print("- %s: the bare C calls take fit %.4f s%s, eval %.4f s (the package's calls: "
                  "%.4f s and %.4f s, other runs); one call with one query costs %.1f us "
                  "through the package, %.1f us as a bare ctypes call" % (
                      k, fc, extra, ec, med[k]["fit"], med[k]["eval"],
                      statistics.median(x["call_us"] for x in runs[k]),
                      statistics.median(x["bare_call_us"] for x in runs[k])))


if __name__ == "__main__":
    main()
