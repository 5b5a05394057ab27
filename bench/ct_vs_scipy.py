#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers
"""frond's triangulation schemes against scipy's CloughTocher2DInterpolator, same data, one run.

n pseudo-random sites uniform in the unit square (default 100,000; fixed seed)
carrying TOMS 792 test function 1 (Franke's) or 10 (the cosine peak), and m
query points uniform in the unit square in random order (default 200,000; a
few fall outside the convex hull of the sites).

  scipy   CloughTocher2DInterpolator(sites, f) in this process (Qhull's
          Delaunay triangulation, Nielson's minimum-norm-network gradients and
          scipy's own CT element, whose edge condition differs from frond's);
          the constructor and __call__(queries) are timed separately.  For
          scale, __call__ on the same queries sorted along rows is timed too.
  frond   `frond interp --scheme S DATA QUERY > OUT` as a whole process reading
          and writing text (wall clock), for S in ct-rbf-local (the default),
          ct-nielson, ct-lsq and linear (ct-rbf-global is left out: its global
          RBF is a dense O(n^3) fit).  frond fit = the same with a one-line
          QUERY; the whole process is also timed with OMP_NUM_THREADS=1.

Accuracy: the RMS error against the true function over the queries inside the
hull (ConvexHull of the sites, by its facet equations), for frond and scipy;
the same over the queries at least 0.05 from the square's edges (away from the
thin triangles along the hull); the count of non-finite values inside the hull
(must be 0); and whether frond's NaN set is exactly scipy's and the outside set.
Exit status 1 when a check fails.  Every time is the minimum over --repeat
runs, frond and scipy interleaved.  Speed is reported as ratios; the machine is
shared and noisy, and nothing here asserts a time.  Run with /usr/bin/python3.
"""
import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np
from scipy.interpolate import CloughTocher2DInterpolator
from scipy.spatial import ConvexHull

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from rbf_vs_scipy import (QUERY_SEED, SITE_SEED, Frond, default_frond,  # noqa: E402
                          environment_lines, resolve_libtool, shown, write_xyf)

SCHEMES = ['ct-rbf-local', 'ct-nielson', 'ct-lsq', 'linear']
INTERIOR = 0.05  # margin of the interior box


def franke(x, y):
    """TOMS 792 test function 1 (Franke's)."""
    return (0.75 * np.exp(-((9 * x - 2) ** 2 + (9 * y - 2) ** 2) / 4)
            + 0.75 * np.exp(-(9 * x + 1) ** 2 / 49 - (9 * y + 1) / 10)
            + 0.5 * np.exp(-((9 * x - 7) ** 2 + (9 * y - 3) ** 2) / 4)
            - 0.2 * np.exp(-(9 * x - 4) ** 2 - (9 * y - 7) ** 2))


def cosine_peak(x, y):
    """TOMS 792 test function 10."""
    r = np.sqrt((80 * x - 40) ** 2 + (90 * y - 45) ** 2)
    return np.exp(-0.04 * r) * np.cos(0.15 * r)


FUNCTIONS = {1: ('F1 (Franke)', franke), 10: ('F10 (cosine peak)', cosine_peak)}


def run_frond(frond, scheme, data_path, query_path, out_path, threads=None):
    cmd = [frond.program, 'interp', '--scheme', scheme, data_path, query_path]
    env = dict(frond.env)
    if threads is not None:
        env['OMP_NUM_THREADS'] = str(threads)
    with open(out_path, 'w') as out:
        t0 = time.perf_counter()
        proc = subprocess.run(cmd, stdout=out, stderr=subprocess.PIPE, text=True, env=env)
        t = time.perf_counter() - t0
    if proc.returncode != 0:
        sys.exit(f'frond failed ({proc.returncode}): {" ".join(cmd)}\n{proc.stderr}')
    return t, proc.stderr.strip()


def read_output(path, q):
    """frond's values, after checking that it printed the queries in order."""
    out = np.loadtxt(path, ndmin=2)
    if out.shape[0] != q.shape[0] or out.shape[1] < 3:
        sys.exit(f'frond printed {out.shape[0]} lines of {out.shape[1]} fields for '
                 f'{q.shape[0]} queries')
    if np.max(np.abs(out[:, :2] - q)) > 1e-12:
        sys.exit('frond printed the queries out of order or altered')
    return out[:, 2]


def run_scipy(xy, f, q, qsorted):
    t0 = time.perf_counter()
    interp = CloughTocher2DInterpolator(xy, f)
    t1 = time.perf_counter()
    val = interp(q)
    t2 = time.perf_counter()
    interp(qsorted)
    t3 = time.perf_counter()
    return t1 - t0, t2 - t1, t3 - t2, val


def accuracy(val, truth, inside, interior):
    """RMS inside the hull, RMS in the interior box, non-finite inside."""
    ok = inside & np.isfinite(val)
    e = val - truth
    rms = float(np.sqrt(np.mean(e[ok] ** 2))) if ok.any() else np.nan
    ok_in = interior & np.isfinite(val)
    rms_in = float(np.sqrt(np.mean(e[ok_in] ** 2))) if ok_in.any() else np.nan
    return rms, rms_in, int(np.count_nonzero(inside & ~np.isfinite(val)))


SCIPY_COLUMNS = ['function', 'scipy construct s', 'scipy eval s', 'scipy total s',
                 'scipy eval s (row-sorted queries)', 'RMS error', 'interior RMS error',
                 'non-finite inside', 'NaN = outside']
FROND_COLUMNS = ['function', 'scheme', 'frond whole s', 'frond fit s', 'frond eval s',
                 'frond/scipy', 'whole s (1 thread)', 'frond/scipy (1 thread)',
                 'frond/scipy (scipy on row-sorted queries)', 'RMS error',
                 'RMS / scipy RMS', 'interior RMS error', 'interior RMS / scipy',
                 'max |frond - scipy|', 'interior max |frond - scipy|', 'non-finite inside',
                 'NaN = scipy NaN']


def yes(b):
    return 'yes' if b else 'NO'


def scipy_cells(s):
    return [s['fname'], '%.3f' % s['fit'], '%.3f' % s['eval'], '%.3f' % s['total'],
            '%.3f' % s['eval_sorted'], '%.2e' % s['rms'], '%.2e' % s['rms_in'],
            str(s['bad']), yes(s['nan_ok'])]


def frond_cells(r):
    return [r['fname'], r['scheme'], '%.3f' % r['whole'], '%.3f' % r['fit'],
            '%.3f' % r['eval'], '%.3f' % r['ratio'], '%.3f' % r['whole1'],
            '%.3f' % r['ratio1'], '%.3f' % r['ratio_sorted'], '%.2e' % r['rms'],
            '%.2f' % r['rms_ratio'],
            '%.2e' % r['rms_in'], '%.2f' % r['rms_in_ratio'], '%.1e' % r['maxdiff'],
            '%.1e' % r['maxdiff_in'], str(r['bad']), yes(r['nan_ok'])]


def print_table(columns, rows, file=sys.stdout):
    cells = [columns] + rows
    widths = [max(len(c[i]) for c in cells) for i in range(len(columns))]
    for k, c in enumerate(cells):
        print('  '.join(s.rjust(w) for s, w in zip(c, widths)), file=file)
        if k == 0:
            print('  '.join('-' * w for w in widths), file=file)
    file.flush()


def md_table(columns, rows):
    out = ['| ' + ' | '.join(columns) + ' |',
           '|' + '|'.join('---' if c in ('function', 'scheme') else '---:'
                          for c in columns) + '|']
    out += ['| ' + ' | '.join(r) + ' |' for r in rows]
    return out


def summary(srows, frows):
    """What the tables show, in sentences built from their numbers only."""
    parts = []
    by_f = {}
    for r in frows:
        by_f.setdefault(r['fname'], []).append(r)
    ratios = [r['ratio'] for r in frows]
    parts.append('Over every function and scheme above, the whole frond process '
                 f'(text in and out included) took {min(ratios):.2f} to {max(ratios):.2f} times '
                 'the time scipy spent in-process on construction and evaluation '
                 f'({min(r["ratio1"] for r in frows):.2f} to {max(r["ratio1"] for r in frows):.2f}'
                 ' on one thread).')
    s0 = srows[0]
    parts.append(f'Of scipy\'s {s0["total"]:.2f} s on {s0["fname"]}, {s0["eval"]:.2f} s was the '
                 'evaluation of the random-order queries; the same queries sorted along rows '
                 f'took it {s0["eval_sorted"]:.2f} s, and against scipy\'s construction plus that '
                 'sorted evaluation frond\'s whole process took '
                 f'{min(r["ratio_sorted"] for r in frows):.2f} to '
                 f'{max(r["ratio_sorted"] for r in frows):.2f} times as long.')
    for s in srows:
        rs = by_f[s['fname']]
        nl = next((r for r in rs if r['scheme'] == 'ct-nielson'), None)
        best = min(rs, key=lambda r: r['rms_in'])
        text = f'On {s["fname"]}, '
        if nl:
            text += (f'ct-nielson\'s RMS error was {nl["rms_ratio"]:.2f} times scipy\'s '
                     f'({nl["rms_in_ratio"]:.2f} in the interior; largest difference from '
                     f'scipy {nl["maxdiff"]:.1e} over the hull, {nl["maxdiff_in"]:.1e} in the '
                     'interior), ')
        ratio = [r['rms'] / r['rms_in'] for r in rs] + [s['rms'] / s['rms_in']]
        text += (f'the smallest interior RMS error was {best["scheme"]}\'s ({best["rms_in"]:.2e}, '
                 f'{best["rms_in_ratio"]:.2f} times scipy\'s), and the RMS error over the whole '
                 f'hull was {min(ratio):.1f} to {max(ratio):.1f} times the interior one '
                 '(scipy included).')
        parts.append(text)
    bad = sum(r['bad'] for r in frows)
    nan_ok = all(r['nan_ok'] for r in frows)
    parts.append(('No' if bad == 0 else f'{bad}') + ' non-finite values inside the hull; '
                 + ('every frond NaN set equalled scipy\'s and the queries outside the hull.'
                    if nan_ok else 'SOME NaN SETS DIFFERED FROM scipy\'s.'))
    return ' '.join(parts)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('--sites', type=int, default=100000)
    ap.add_argument('--queries', type=int, default=200000)
    ap.add_argument('--functions', type=int, nargs='+', default=[1, 10], choices=[1, 10])
    ap.add_argument('--schemes', nargs='+', default=SCHEMES)
    ap.add_argument('--repeat', type=int, default=2, help='runs per measurement, minimum taken')
    ap.add_argument('--frond', default=os.environ.get('FROND', default_frond()))
    ap.add_argument('--label', help='how the report names the frond program (default: its path)')
    ap.add_argument('--markdown', metavar='FILE', help='also write the section as Markdown')
    ap.add_argument('--keep', metavar='DIR', help='write the data files here and keep them')
    args = ap.parse_args()
    path = os.path.abspath(args.frond)
    if not os.access(path, os.X_OK):
        sys.exit(f'frond not found at {path} (build it, or pass --frond)')
    program, penv, _ = resolve_libtool(path)
    frond = Frond(program, penv)
    env = environment_lines(args.label or shown(program))
    for line in env:
        print('# ' + line)
    sys.stdout.flush()

    work = args.keep or tempfile.mkdtemp(prefix='frond-bench-ct-')
    os.makedirs(work, exist_ok=True)
    n, m = args.sites, args.queries
    xy = np.random.default_rng(SITE_SEED).random((n, 2))
    q = np.random.default_rng(QUERY_SEED).random((m, 2))
    qsorted = q[np.lexsort((q[:, 0], np.floor(q[:, 1] * 1000)))]
    hull = ConvexHull(xy)
    dist = np.max(q @ hull.equations[:, :2].T + hull.equations[:, 2], axis=1)
    inside = dist <= 0
    near = int(np.count_nonzero(np.abs(dist) < 1e-12))
    interior = np.all((q >= INTERIOR) & (q <= 1 - INTERIOR), axis=1)
    if np.any(interior & ~inside):
        sys.exit('the interior box is not inside the hull')
    print(f'# {n} sites, {m} queries: {m - int(inside.sum())} outside the hull '
          f'({near} within 1e-12 of it), {int(interior.sum())} in the interior box')

    query_path = os.path.join(work, 'query.txt')
    one_path = os.path.join(work, 'query1.txt')
    out_path = os.path.join(work, 'out.txt')
    write_xyf(query_path, q)
    write_xyf(one_path, np.array([[0.5, 0.5]]))

    # The cost of text in and text out alone: linear on four sites whose hull
    # holds every query.
    box = np.array([[-0.1, -0.1], [1.1, -0.1], [-0.1, 1.1], [1.1, 1.1]])
    box_path = os.path.join(work, 'box.txt')
    write_xyf(box_path, box, box[:, 0] + box[:, 1])
    tprobe = min(run_frond(frond, 'linear', box_path, query_path, out_path)[0]
                 for _ in range(max(args.repeat, 2)))
    print(f'# text I/O floor: frond interp --scheme linear on 4 sites, {m} queries: '
          f'{tprobe:.3f} s whole process')

    srows, frows, failed = [], [], []
    for k in args.functions:
        fname, fun = FUNCTIONS[k]
        f = fun(xy[:, 0], xy[:, 1])
        truth = fun(q[:, 0], q[:, 1])
        data_path = os.path.join(work, f'data_f{k}.txt')
        write_xyf(data_path, xy, f)
        best = dict(fit=np.inf, eval=np.inf, total=np.inf, eval_sorted=np.inf)
        fbest = {s: dict(whole=np.inf, fit=np.inf, whole1=np.inf) for s in args.schemes}
        fvals = {}
        for _ in range(args.repeat):
            sfit, seval, ssorted, sval = run_scipy(xy, f, q, qsorted)
            best['fit'] = min(best['fit'], sfit)
            best['eval'] = min(best['eval'], seval)
            best['total'] = min(best['total'], sfit + seval)
            best['eval_sorted'] = min(best['eval_sorted'], ssorted)
            for s in args.schemes:
                tw, warn = run_frond(frond, s, data_path, query_path, out_path)
                fbest[s]['whole'] = min(fbest[s]['whole'], tw)
                fvals[s] = (read_output(out_path, q), warn)
                tf, _ = run_frond(frond, s, data_path, one_path, out_path + '.1')
                fbest[s]['fit'] = min(fbest[s]['fit'], tf)
                t1, _ = run_frond(frond, s, data_path, query_path, out_path + '.t1', threads=1)
                fbest[s]['whole1'] = min(fbest[s]['whole1'], t1)
        snan = np.isnan(sval)
        rms, rms_in, bad = accuracy(sval, truth, inside, interior)
        srow = dict(fname=fname, rms=rms, rms_in=rms_in, bad=bad,
                    nan_ok=bool(np.array_equal(snan, ~inside)), **best)
        srows.append(srow)
        print(f'# {fname}: scipy construct {best["fit"]:.3f} s, eval {best["eval"]:.3f} s '
              f'(row-sorted {best["eval_sorted"]:.3f} s), RMS {rms:.3e}')
        for s in args.schemes:
            val, warn = fvals[s]
            rms_f, rms_in_f, bad_f = accuracy(val, truth, inside, interior)
            both = inside & np.isfinite(val) & np.isfinite(sval)
            maxdiff = float(np.max(np.abs(val[both] - sval[both]))) if both.any() else np.nan
            both &= interior
            maxdiff_in = float(np.max(np.abs(val[both] - sval[both]))) if both.any() else np.nan
            nan_ok = bool(np.array_equal(np.isnan(val), snan)
                          and np.array_equal(np.isnan(val), ~inside))
            b = fbest[s]
            r = dict(fname=fname, scheme=s, whole=b['whole'], fit=b['fit'],
                     eval=max(b['whole'] - b['fit'], 0.0), ratio=b['whole'] / best['total'],
                     whole1=b['whole1'], ratio1=b['whole1'] / best['total'],
                     ratio_sorted=b['whole'] / (best['fit'] + best['eval_sorted']), rms=rms_f,
                     rms_ratio=rms_f / rms, rms_in=rms_in_f, rms_in_ratio=rms_in_f / rms_in,
                     maxdiff=maxdiff, maxdiff_in=maxdiff_in, bad=bad_f, nan_ok=nan_ok)
            frows.append(r)
            if bad_f or not nan_ok:
                failed.append(f'{fname} {s}')
            print(f'# {fname} {s}: whole {b["whole"]:.3f} s, fit {b["fit"]:.3f} s, '
                  f'1 thread {b["whole1"]:.3f} s, RMS {rms_f:.3e}, non-finite inside {bad_f}, '
                  f'NaN set {"equals" if nan_ok else "DIFFERS from"} scipy\'s'
                  + (f'; frond stderr: {warn}' if warn else ''))
            sys.stdout.flush()
        if not args.keep:
            os.remove(data_path)

    print()
    print_table(SCIPY_COLUMNS, [scipy_cells(s) for s in srows])
    print()
    print_table(FROND_COLUMNS, [frond_cells(r) for r in frows])
    print()
    text = summary(srows, frows)
    print('What these show: ' + text)
    if failed:
        print(f'checks FAILED: {", ".join(failed)}')
    if args.markdown:
        out = [f'## frond vs scipy CloughTocher2DInterpolator ({n} sites, {m} queries)', '']
        out.append('Command: `/usr/bin/python3 bench/ct_vs_scipy.py'
                   + (f' --sites {n}' if n != 100000 else '')
                   + (f' --queries {m}' if m != 200000 else '')
                   + (f' --repeat {args.repeat}' if args.repeat != 2 else '') + '`')
        out.append('')
        out += ['- ' + line for line in env]
        out.append(f'- data: {n} sites uniform in the unit square (seed {SITE_SEED}) carrying '
                   'TOMS 792 function 1 (Franke\'s) or 10 (the cosine peak); '
                   f'{m} queries uniform in the unit square in random order (seed {QUERY_SEED}), '
                   f'{m - int(inside.sum())} of them outside the convex hull of the sites '
                   '(scipy ConvexHull facet equations)')
        out.append('- scipy: `CloughTocher2DInterpolator(sites, f)` in-process (single-threaded); '
                   'construct = the constructor, eval = `__call__` on the queries, total = '
                   'construct + eval; row-sorted = `__call__` on the same queries sorted along '
                   'rows of height 1/1000, for scale (frond always gets them in random order)')
        out.append('- frond: `frond interp --scheme S DATA QUERY > OUT` as a whole process '
                   '(text in, text out, wall clock, OpenMP threads as the environment gives); '
                   'frond fit = the same with a one-line QUERY; eval = whole - fit; 1 thread = '
                   'the whole process with OMP_NUM_THREADS=1; ct-rbf-global is left out (a '
                   'dense O(n^3) global fit at this n)')
        out.append(f'- each time is the minimum of {args.repeat} run'
                   + ('s' if args.repeat != 1 else '') + ', frond and scipy '
                   'interleaved; frond/scipy = frond whole process / scipy total')
        out.append(f'- RMS error: against the true function over the queries inside the hull; '
                   f'interior: over the {int(interior.sum())} queries in '
                   f'[{INTERIOR}, {1 - INTERIOR}]^2; max |frond - scipy| over the queries '
                   'inside the hull; NaN = scipy NaN: frond\'s NaN set is exactly scipy\'s and '
                   'the set outside the hull')
        out.append(f'- text I/O floor: frond interp --scheme linear on 4 sites whose hull holds '
                   f'every query, the same {m} queries: {tprobe:.3f} s as a whole process')
        out.append('')
        out += md_table(SCIPY_COLUMNS, [scipy_cells(s) for s in srows])
        out.append('')
        out += md_table(FROND_COLUMNS, [frond_cells(r) for r in frows])
        out.append('')
        out.append('What these show: ' + text)
        if failed:
            out.append('')
            out.append(f'Checks failed: {", ".join(failed)}.')
        out.append('')
        with open(args.markdown, 'w') as fh:
            fh.write('\n'.join(out))
    if not args.keep:
        shutil.rmtree(work, ignore_errors=True)
    return 1 if failed else 0


if __name__ == '__main__':
    sys.exit(main())
