#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers
"""Large N: frond's pu-rbf, ct-rbf-local and ct-nielson against scipy's
RBFInterpolator(neighbors=30, thin-plate) and CloughTocher2DInterpolator.

For each n: n sites uniform in [0,1]^2 and n queries uniform in [0.01, 0.99]^2
(fixed seeds), f = sin(3x) cos(2y) + 0.3 x^2 (bench/benchlib.py).  frond runs as a
whole `frond interp --scheme S DATA.npy QUERY.npy -o OUT.npy` process; scipy runs in
a child process of this script (--peer), fit and evaluation, from the same .npy
files.  Each measurement is one process: wall time and its peak resident set (GNU
time's %M).  RMS error against f over the queries where the method gives a value
(the triangulated ones: inside the convex hull).  A peer that passes --timeout
seconds (default 600) is stopped and shown as such.

usage: bench/pu_vs_scipy.py [--sizes N ...] [--frond PATH] [--timeout S]
                            [--markdown doc/benchmarks.md] [--plot doc/pu_scaling.png]
"""
import argparse
import os
import sys
import tempfile
import time

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import benchlib  # noqa: E402

FROND_SCHEMES = ['pu-rbf', 'ct-rbf-local', 'ct-nielson']
PEERS = ['scipy RBFInterpolator(neighbors=30)', 'scipy CloughTocher2DInterpolator']


def peer_main(argv):
    kind, data, query, out = argv
    from scipy.interpolate import CloughTocher2DInterpolator, RBFInterpolator
    d = np.load(data)
    q = np.load(query)
    if kind == 'rbf':
        v = RBFInterpolator(d[:, :2], d[:, 2], neighbors=30, kernel='thin_plate_spline')(q)
    else:
        v = CloughTocher2DInterpolator(d[:, :2], d[:, 2])(q)
    np.save(out, v)


def measure(cmd, out, truth, timeout, env=None):
    run = benchlib.run_child(cmd, timeout=timeout, env=env)
    row = {'wall': run.wall, 'rss_mb': run.rss_kb / 1024.0, 'timed_out': run.timed_out,
           'ok': run.ok}
    if row['ok']:
        v = np.load(out)
        v = v[:, 2] if v.ndim == 2 else v
        e = v - truth
        fin = np.isfinite(e)
        row['rms'] = float(np.sqrt(np.mean(e[fin] ** 2)))
        row['tested'] = int(fin.sum())
        os.remove(out)
    else:
        row['error'] = benchlib.last_error(run.stderr) if not run.timed_out else ''
    return row


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('--sizes', type=int, nargs='+',
                    default=[10000, 30000, 100000, 300000, 1000000, 2000000])
    ap.add_argument('--frond', default=benchlib.default_frond())
    ap.add_argument('--timeout', type=float, default=600)
    ap.add_argument('--peer-max', type=int, default=3000000,
                    help='skip the scipy peers above this n')
    ap.add_argument('--markdown')
    ap.add_argument('--plot')
    ap.add_argument('--peer', nargs=4, help=argparse.SUPPRESS)
    a = ap.parse_args()
    if a.peer:
        return peer_main(a.peer)
    program, env, _ = benchlib.frond_program(a.frond)
    results = {}
    with tempfile.TemporaryDirectory(prefix='frond-pu-') as work:
        for n in a.sizes:
            xy, f = benchlib.make_sites(n)
            q = 0.01 + 0.98 * benchlib.make_queries(n)
            truth = benchlib.test_function(q[:, 0], q[:, 1])
            data, query = os.path.join(work, 'd.npy'), os.path.join(work, 'q.npy')
            np.save(data, np.column_stack([xy, f]))
            np.save(query, q)
            out = os.path.join(work, 'out.npy')
            for s in FROND_SCHEMES:
                benchlib.progress(f'pu_vs_scipy: n={n} frond {s}')
                results[(n, s)] = measure([program, 'interp', '--scheme', s, '-q', '-o', out,
                                           data, query], out, truth, a.timeout, env)
            for kind, name in zip(['rbf', 'ct'], PEERS):
                if n > a.peer_max:
                    continue
                benchlib.progress(f'pu_vs_scipy: n={n} {name}')
                results[(n, name)] = measure(['/usr/bin/python3', os.path.abspath(__file__),
                                              '--peer', kind, data, query, out], out, truth,
                                             a.timeout)
    report(a, results)


def cell(r):
    if r is None:
        return 'not run'
    if r.get('timed_out'):
        return 'over the limit'
    if not r['ok']:
        return 'failed: ' + r.get('error', '')[:40]
    return f"{r['wall']:.2f} s, {r['rss_mb']:.0f} MB, RMS {r['rms']:.2e}"


def report(a, results):
    lines = ['## Large N: pu-rbf against scipy', '',
             benchlib.command_line(os.path.abspath(__file__)), '',
             benchlib.machine_line(), '',
             f'n sites and n queries, uniform; whole `frond interp` processes from .npy files; '
             f'scipy fit and evaluation in a child process; each cell: wall time, peak '
             f'resident memory, RMS error where the method gives values; limit '
             f'{a.timeout:.0f} s.', '']
    names = FROND_SCHEMES + PEERS
    header = ['n'] + [('frond ' + s) if s in FROND_SCHEMES else s.replace('scipy ', 'scipy ')
                      for s in names]
    rows = [[f'{n:,}'] + [cell(results.get((n, s))) for s in names] for n in a.sizes]
    lines += benchlib.md_table(header, rows, ['---:'] + ['---'] * len(names))
    lines += ['', 'Per site (pu-rbf, whole process):', '']
    per = []
    for n in a.sizes:
        r = results.get((n, 'pu-rbf'))
        if r and r['ok']:
            per.append([f'{n:,}', f"{1e6 * r['wall'] / n:.2f} µs", f"{r['rss_mb'] * 2**20 / n:.0f} B"])
    lines += benchlib.md_table(['n', 'time per site', 'peak memory per site'], per)
    text = '\n'.join(lines)
    print(text)
    if a.markdown:
        benchlib.replace_section(a.markdown, 'pu_vs_scipy', text)
    if a.plot:
        plot(a, results, names)


def plot(a, results, names):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(1, 3, figsize=(15, 4.5))
    for s in names:
        pts = [(n, results[(n, s)]) for n in a.sizes if results.get((n, s), {}).get('ok')]
        if not pts:
            continue
        ns = [p[0] for p in pts]
        label = ('frond ' + s) if s in FROND_SCHEMES else s
        ax[0].loglog(ns, [p[1]['wall'] for p in pts], 'o-', label=label)
        ax[1].loglog(ns, [p[1]['rss_mb'] for p in pts], 'o-', label=label)
        ax[2].loglog(ns, [p[1]['rms'] for p in pts], 'o-', label=label)
    for x, t in zip(ax, ['wall time (s)', 'peak memory (MB)', 'RMS error']):
        x.set_xlabel('sites (= queries)')
        x.set_title(t)
        x.grid(True, which='both', alpha=0.3)
    ax[0].legend(fontsize=8)
    fig.suptitle('frond pu-rbf against scipy (bench/pu_vs_scipy.py)')
    fig.tight_layout()
    fig.savefig(a.plot + '.tmp.png', dpi=110)
    os.replace(a.plot + '.tmp.png', a.plot)


if __name__ == '__main__':
    sys.exit(main())
