#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers
"""frond's global MQ RBF interpolant against scipy's RBFInterpolator, same data, one run.

For each n: n pseudo-random sites in the unit square (fixed seed) carrying
Franke's function, m query points (default 100,000), one fixed c from
Franke's rule c = 1.25 D / sqrt(n) (D from `frond shape --strategy franke`).

  scipy   RBFInterpolator(sites, f, kernel='multiquadric', epsilon=1/c, degree=0)
          in this process; the constructor (fit) and __call__ (evaluation) are
          timed separately.  scipy's multiquadric is -sqrt(1 + (eps r)^2), which
          with a constant term gives the same interpolant as sqrt(c^2 + r^2).
  frond   `frond interp --scheme rbf --kernel mq --shape C --solver lu --degree 0 DATA QUERY > OUT`
          as a whole process reading and writing text (wall clock).  The fit is
          the same command with a one-line QUERY; evaluation is the difference.

Every time is the minimum over --repeat runs, frond and scipy interleaved.
Speed is reported as ratios only; machines are shared and noisy, and nothing
here asserts a time.  Run with /usr/bin/python3 (Debian's numpy and scipy).
"""
import argparse
import ctypes
import datetime
import os
import platform
import re
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np
import scipy
from scipy.interpolate import RBFInterpolator

SITE_SEED = 20240607
QUERY_SEED = 7


def franke(x, y):
    """Franke's test function 1."""
    return (0.75 * np.exp(-((9 * x - 2) ** 2 + (9 * y - 2) ** 2) / 4)
            + 0.75 * np.exp(-(9 * x + 1) ** 2 / 49 - (9 * y + 1) / 10)
            + 0.5 * np.exp(-((9 * x - 7) ** 2 + (9 * y - 3) ** 2) / 4)
            - 0.2 * np.exp(-(9 * x - 4) ** 2 - (9 * y - 7) ** 2))


def default_frond():
    here = os.path.dirname(os.path.abspath(__file__))
    return os.path.join(here, '..', '_build', 'cli', 'frond')


def resolve_libtool(frond):
    """The real program behind a libtool wrapper script, with the environment it needs.

    An uninstalled build's cli/frond is a shell script that sets LD_LIBRARY_PATH
    and execs cli/.libs/frond; its start-up (a shell and sed) is no part of
    frond, so the timed runs call the program itself, as an installed frond is
    called.  Returns (program, env, wrapper or None)."""
    env = dict(os.environ)
    try:
        with open(frond, 'rb') as fh:
            head = fh.read(65536)
    except OSError:
        return frond, env, None
    if not head.startswith(b'#!') or b'libtool' not in head:
        return frond, env, None
    real = os.path.join(os.path.dirname(frond), '.libs', os.path.basename(frond))
    m = re.search(rb'LD_LIBRARY_PATH="([^"$]*?):?\$LD_LIBRARY_PATH"', head)
    if not os.access(real, os.X_OK) or not m:
        return frond, env, None
    libdir = m.group(1).decode()
    env['LD_LIBRARY_PATH'] = libdir + (':' + env['LD_LIBRARY_PATH']
                                       if env.get('LD_LIBRARY_PATH') else '')
    return real, env, frond


def cpu_model():
    try:
        with open('/proc/cpuinfo') as f:
            for line in f:
                if line.startswith('model name'):
                    return line.split(':', 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or 'unknown'


def openblas_info():
    """Core name, thread count and config of the OpenBLAS scipy loaded, or None."""
    for name in ('libopenblas.so.0', 'libopenblasp-r0.3.21.so', 'libblas.so.3'):
        try:
            lib = ctypes.CDLL(name)
            lib.openblas_get_corename.restype = ctypes.c_char_p
            lib.openblas_get_config.restype = ctypes.c_char_p
            return (lib.openblas_get_corename().decode(), lib.openblas_get_num_threads(),
                    lib.openblas_get_config().decode())
        except (OSError, AttributeError):
            continue
    return None


def shown(path):
    """A path as the report shows it: relative to the source tree when inside it."""
    top = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    rel = os.path.relpath(os.path.abspath(path), top)
    return path if rel.startswith('..') else rel


def environment_lines(frond):
    lines = []
    ncpu = os.cpu_count()
    try:
        avail = len(os.sched_getaffinity(0))
    except AttributeError:
        avail = ncpu
    lines.append(f'date: {datetime.datetime.now().astimezone().strftime("%Y-%m-%d %H:%M %Z")}')
    lines.append(f'machine: {cpu_model()}, nproc {avail} (of {ncpu}), '
                 f'{platform.system()} {platform.release()}')
    for var in ('OPENBLAS_NUM_THREADS', 'OMP_NUM_THREADS', 'OPENBLAS_CORETYPE', 'OPENBLAS_L2_SIZE'):
        val = os.environ.get(var)
        lines.append(f'{var}: {val if val is not None else "(unset)"}')
    ob = openblas_info()
    if ob:
        lines.append(f'OpenBLAS (as loaded by scipy): core {ob[0]}, {ob[1]} threads, {ob[2]}')
    if os.environ.get('OPENBLAS_CORETYPE'):
        lines.append('note: OPENBLAS_CORETYPE is set in this environment and left as it is for '
                     'both frond and scipy (same environment for both peers)')
    lines.append(f'python {platform.python_version()}, numpy {np.__version__}, '
                 f'scipy {scipy.__version__}; frond: {frond}')
    return lines


def write_xyf(path, xy, f=None):
    data = xy if f is None else np.column_stack([xy, f])
    np.savetxt(path, data, fmt='%.17g')


class Frond:
    """How to run frond: the program and its environment."""

    def __init__(self, program, env):
        self.program = program
        self.env = env


def frond_c(frond, data_path):
    out = subprocess.run([frond.program, 'shape', '--strategy', 'franke', data_path],
                         check=True, capture_output=True, text=True, env=frond.env).stdout
    return float(out.split()[-1])


def run_frond(frond, c, data_path, query_path, out_path):
    cmd = [frond.program, 'interp', '--scheme', 'rbf', '--kernel', 'mq', '--shape', '%.17g' % c,
           '--solver', 'lu', '--degree', '0', data_path, query_path]
    with open(out_path, 'w') as out:
        t0 = time.perf_counter()
        proc = subprocess.run(cmd, stdout=out, stderr=subprocess.PIPE, text=True,
                              env=frond.env)
        t = time.perf_counter() - t0
    if proc.returncode != 0:
        sys.exit(f'frond failed ({proc.returncode}): {" ".join(cmd)}\n{proc.stderr}')
    return t, proc.stderr.strip()


def run_scipy(xy, f, c, q):
    t0 = time.perf_counter()
    interp = RBFInterpolator(xy, f, kernel='multiquadric', epsilon=1.0 / c, degree=0)
    t1 = time.perf_counter()
    val = interp(q)
    t2 = time.perf_counter()
    return t1 - t0, t2 - t1, val


def read_values(path, m):
    vals = np.loadtxt(path, usecols=2, ndmin=1)
    if vals.shape[0] != m:
        sys.exit(f'frond printed {vals.shape[0]} lines for {m} queries')
    return vals


COLUMNS = ['n', 'c', 'scipy fit s', 'scipy eval s', 'scipy total s', 'frond fit s',
           'frond eval s', 'frond whole s', 'frond/scipy', 'max rel diff']


def fmt_row(r):
    return [str(r['n']), '%.4g' % r['c'], '%.3f' % r['sfit'], '%.3f' % r['seval'],
            '%.3f' % r['stotal'], '%.3f' % r['ffit'], '%.3f' % r['feval'],
            '%.3f' % r['fwhole'], '%.2f' % r['ratio'], '%.1e' % r['rel']]


def print_table(rows, file=sys.stdout):
    cells = [COLUMNS] + [fmt_row(r) for r in rows]
    widths = [max(len(c[i]) for c in cells) for i in range(len(COLUMNS))]
    for k, c in enumerate(cells):
        print('  '.join(s.rjust(w) for s, w in zip(c, widths)), file=file)
        if k == 0:
            print('  '.join('-' * w for w in widths), file=file)
    file.flush()


def markdown(rows, env, args, probe):
    out = ['## frond vs scipy RBFInterpolator (global MQ, fixed c, degree 0)', '']
    out.append(f'Command: `/usr/bin/python3 bench/rbf_vs_scipy.py --sizes '
               f'{" ".join(map(str, args.sizes))} --queries {args.queries}'
               + (f' --repeat {args.repeat}' if args.repeat else '') + '`')
    out.append('')
    out += ['- ' + line for line in env]
    out.append(f'- data: n sites uniform in the unit square (seed {SITE_SEED}), Franke\'s '
               f'function 1; {args.queries} uniform query points (seed {QUERY_SEED}); '
               'c = 1.25 D / sqrt(n) from `frond shape --strategy franke`')
    out.append('- scipy: `RBFInterpolator(sites, f, kernel="multiquadric", epsilon=1/c, degree=0)` '
               'in-process; fit = constructor, eval = `__call__` on the queries')
    out.append('- frond: `frond interp --scheme rbf --kernel mq --shape C --solver lu --degree 0 '
               'DATA QUERY > OUT` '
               'as a whole process (text in, text out, wall clock); frond fit = the same with a '
               'one-line QUERY; frond eval = whole - fit')
    out.append('- each time is the minimum of the repeats (3 for n <= 4000, 1 above, unless '
               '--repeat); frond/scipy = frond whole process / scipy fit+eval; max rel diff = '
               'max|frond - scipy| / max|scipy| over the queries')
    if probe is not None:
        out.append(f'- text I/O floor: frond interp with {probe[0]} sites and the same '
                   f'{args.queries} queries takes {probe[1]:.3f} s as a whole process')
    out.append('')
    out.append('| ' + ' | '.join(COLUMNS) + ' |')
    out.append('|' + '|'.join('---:' for _ in COLUMNS) + '|')
    for r in rows:
        out.append('| ' + ' | '.join(fmt_row(r)) + ' |')
    out.append('')
    if rows:
        ratios = [r['ratio'] for r in rows]
        lo, hi = rows[ratios.index(min(ratios))], rows[ratios.index(max(ratios))]
        out.append(f'What these show: the whole frond process (text in and out included) took '
                   f'{lo["ratio"]:.2f} (n = {lo["n"]}) to {hi["ratio"]:.2f} (n = {hi["n"]}) times '
                   'scipy\'s in-process fit and evaluation; at the largest n, '
                   f'{rows[-1]["n"]}, frond\'s fit took {rows[-1]["ffit"]:.3f} s against scipy\'s '
                   f'{rows[-1]["sfit"]:.3f} s and its evaluation {rows[-1]["feval"]:.3f} s against '
                   f'{rows[-1]["seval"]:.3f} s.  The two interpolants differed by at most '
                   f'{max(r["rel"] for r in rows):.1e} relative to max |scipy|.')
        out.append('')
    return '\n'.join(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('--sizes', type=int, nargs='+', default=[1000, 2000, 3000, 4000, 8000])
    ap.add_argument('--queries', type=int, default=100000)
    ap.add_argument('--repeat', type=int, default=0,
                    help='runs per size, minimum taken (default 3 for n <= 4000, else 1)')
    ap.add_argument('--frond', default=os.environ.get('FROND', default_frond()))
    ap.add_argument('--label', help='how the report names the frond program (default: its path)')
    ap.add_argument('--tol', type=float, default=1e-6, help='agreement tolerance (relative)')
    ap.add_argument('--markdown', metavar='FILE', help='also write the table as Markdown')
    ap.add_argument('--keep', metavar='DIR', help='write the data files here and keep them')
    args = ap.parse_args()
    path = os.path.abspath(args.frond)
    if not os.access(path, os.X_OK):
        sys.exit(f'frond not found at {path} (build it, or pass --frond)')
    program, penv, wrapper = resolve_libtool(path)
    frond = Frond(program, penv)

    env = environment_lines(args.label or shown(program))
    if wrapper:
        # What the wrapper alone costs, so that the choice is visible.
        def start(cmd, e):
            best = np.inf
            for _ in range(5):
                t0 = time.perf_counter()
                subprocess.run(cmd, stdout=subprocess.DEVNULL, env=e, check=True)
                best = min(best, time.perf_counter() - t0)
            return best
        tw = start([wrapper, 'interp', '--help'], dict(os.environ))
        tp = start([program, 'interp', '--help'], penv)
        env.append(f'frond is run as {shown(program)} with LD_LIBRARY_PATH set, not through '
                   f'the libtool wrapper {shown(wrapper)}: `frond interp --help` takes '
                   f'{tw:.3f} s through '
                   f'the wrapper and {tp:.3f} s direct')
    for line in env:
        print('# ' + line)
    print(f'# {args.queries} queries; times are the minimum of the repeats; '
          'frond/scipy = frond whole process / scipy in-process fit+eval')
    sys.stdout.flush()

    work = args.keep or tempfile.mkdtemp(prefix='frond-bench-')
    os.makedirs(work, exist_ok=True)
    q = np.random.default_rng(QUERY_SEED).random((args.queries, 2))
    query_path = os.path.join(work, 'query.txt')
    one_path = os.path.join(work, 'query1.txt')
    out_path = os.path.join(work, 'out.txt')
    write_xyf(query_path, q)
    write_xyf(one_path, q[:1])

    # The cost of text in and text out alone: a tiny fit, every query.
    probe = None
    tiny = np.random.default_rng(SITE_SEED).random((16, 2))
    tiny_path = os.path.join(work, 'tiny.txt')
    write_xyf(tiny_path, tiny, franke(tiny[:, 0], tiny[:, 1]))
    tiny_c = frond_c(frond, tiny_path)
    tprobe = min(run_frond(frond, tiny_c, tiny_path, query_path, out_path)[0] for _ in range(3))
    probe = (16, tprobe)
    print(f'# text I/O floor: frond interp with 16 sites and {args.queries} queries: '
          f'{tprobe:.3f} s whole process')

    rows = []
    failed = []
    for n in args.sizes:
        xy = np.random.default_rng(SITE_SEED).random((n, 2))
        f = franke(xy[:, 0], xy[:, 1])
        data_path = os.path.join(work, f'data{n}.txt')
        write_xyf(data_path, xy, f)
        c = frond_c(frond, data_path)
        reps = args.repeat or (3 if n <= 4000 else 1)
        best = dict(sfit=np.inf, seval=np.inf, stotal=np.inf, ffit=np.inf, fwhole=np.inf)
        sval = None
        for _ in range(reps):
            sfit, seval, sval = run_scipy(xy, f, c, q)
            best['sfit'] = min(best['sfit'], sfit)
            best['seval'] = min(best['seval'], seval)
            best['stotal'] = min(best['stotal'], sfit + seval)
            tw, warn = run_frond(frond, c, data_path, query_path, out_path)
            best['fwhole'] = min(best['fwhole'], tw)
            fvals = read_values(out_path, args.queries)
            tf, _ = run_frond(frond, c, data_path, one_path, out_path + '.1')
            best['ffit'] = min(best['ffit'], tf)
        # NaN (frond printed nan somewhere) counts as disagreement
        rel = float(np.max(np.abs(fvals - sval)) / np.max(np.abs(sval)))
        if not np.isfinite(rel):
            rel = np.inf
        row = dict(n=n, c=c, sfit=best['sfit'], seval=best['seval'], stotal=best['stotal'],
                   ffit=best['ffit'], feval=max(best['fwhole'] - best['ffit'], 0.0),
                   fwhole=best['fwhole'], ratio=best['fwhole'] / best['stotal'], rel=rel)
        rows.append(row)
        ok = rel <= args.tol
        if not ok:
            failed.append(n)
        print(f'# n={n}: c={c:.6g}, {reps} run(s), frond {"agrees with" if ok else "DIFFERS from"} '
              f'scipy: max rel diff {rel:.2e} (tolerance {args.tol:g})'
              + (f'; frond stderr: {warn}' if warn else ''))
        sys.stdout.flush()
        if not args.keep:
            os.remove(data_path)

    print()
    print_table(rows)
    print()
    if failed:
        print(f'agreement: FAILED at n = {failed} (max rel diff > {args.tol:g})')
    else:
        print(f'agreement: frond equals scipy to {args.tol:g} relative at every n')
    if args.markdown:
        text = markdown(rows, env, args, probe)
        text += ('\nAgreement: ' + (f'frond and scipy differ by more than {args.tol:g} '
                                    f'at n = {failed}.'
                                    if failed else f'frond equals scipy to {args.tol:g} '
                                    '(relative to max |scipy|) at every n.') + '\n')
        with open(args.markdown, 'w') as fh:
            fh.write(text)
    if not args.keep:
        shutil.rmtree(work, ignore_errors=True)
    return 1 if failed else 0


if __name__ == '__main__':
    sys.exit(main())
