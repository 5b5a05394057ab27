#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers
"""Time and peak memory of frond's linear solvers against n, beside scipy, and a log-log plot.

One frond interp process per (method, n) through the CLI, with -v (its
"analysis X s, factorization Y s" line is kept beside the whole-process time);
wall clock from fork to reap and peak RSS from /usr/bin/time -f %M around it.  Data as in
bench/benchlib.py: n sites uniform in [0,1]^2 (fixed seed), f = sin(3x) cos(2y)
+ 0.3 x^2, the same m queries (default 10,000) for every n.

  dense    MQ sqrt(c^2 + r^2), degree 0, c = C0 = 1.25 sqrt(2) / sqrt(n) (Franke's
           rule, the unit square's diameter; fixed, so no Rippa search runs):
           frond --solver lu (reference), ldlt, tsvd, petsc (1 rank, 2 ranks);
           peer scipy.interpolate.RBFInterpolator(x, f, kernel='multiquadric',
           epsilon=1/C0, degree=0).  scipy's multiquadric is -sqrt(1 + (r/C0)^2) =
           -sqrt(C0^2 + r^2) / C0: its kernel block is frond's times -1/C0, and with
           the constant term the interpolant is the same (coefficients scaled by -C0).
  sparse   Wendland C2 (1 - r/c)^4_+ (4 r/c + 1), degree -1, c = sqrt(100 / (pi n)):
           frond --solver cholmod (reference), umfpack, petsc (1 rank, 2 ranks);
           peer: scipy's fastest route of bench/sparse_vs_scipy.py (--sparse-peer,
           default splu-mmd-sym), assembled and solved by bench/benchlib.py.

Threads: OPENBLAS_NUM_THREADS / OMP_NUM_THREADS are removed from the environment of
every single-process run (frond and scipy alike use all cores).  The 2-rank PETSc
runs are `mpirun -n 2 --oversubscribe` with OMP_NUM_THREADS=OPENBLAS_NUM_THREADS=1
(one thread per rank); each rank runs under /usr/bin/time -f "%e %M" writing its
own file, and the peak memory reported is the sum of the two ranks' peaks (mpirun
itself not counted).

Each (method, n) has a time limit (--timeout); a method that passes it at some n
is not run at larger n.  Sizes whose predicted peak memory passes --mem-limit are
skipped ("skipped: needs ~X GiB"); the prediction is, for dense methods, a count
of n^2 double copies (a priori for the first size, then the count measured at the
previous size), for sparse ones the previous peak extrapolated with the growth
exponent of the last two sizes.  A memory watchdog kills any run whose resident
set passes the limit anyway.  Timing rules: one run, same data, ratios only;
nothing here asserts a time.
"""
import argparse
import math
import os
import shutil
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import benchlib as bl  # noqa: E402

SECTION = 'solvers'
TOL = 1e-6
GIB = 2.0 ** 30
BASE_FROND = 25e6       # bytes a frond process holds besides the matrix (replaced by a probe)
BASE_PEER = 80e6        # python + numpy + scipy (replaced by the peer's own figure)
MPI_ENV = dict(OMPI_ALLOW_RUN_AS_ROOT='1', OMPI_ALLOW_RUN_AS_ROOT_CONFIRM='1')


class Method:
    def __init__(self, key, family, label, solver=None, ranks=1, peer=None, copies=2.0):
        self.key, self.family, self.label = key, family, label
        self.solver, self.ranks, self.peer = solver, ranks, peer
        self.copies = copies        # a-priori n^2 double copies (dense), for the guard

    @property
    def is_peer(self):
        return self.peer is not None


def methods(sparse_peers):
    out = [Method('lu', 'dense', 'frond lu', 'lu', copies=1.2),
           Method('ldlt', 'dense', 'frond ldlt', 'ldlt', copies=0.6),
           Method('tsvd', 'dense', 'frond tsvd', 'tsvd', copies=3.0),
           Method('petsc-dense', 'dense', 'frond petsc, 1 rank', 'petsc', copies=4.0),
           Method('petsc-dense-2', 'dense', 'frond petsc, 2 ranks', 'petsc', ranks=2, copies=4.0),
           Method('scipy-dense', 'dense', 'scipy RBFInterpolator', peer='dense', copies=2.5),
           Method('cholmod', 'sparse', 'frond cholmod', 'cholmod'),
           Method('umfpack', 'sparse', 'frond umfpack', 'umfpack'),
           Method('petsc', 'sparse', 'frond petsc, 1 rank', 'petsc'),
           Method('petsc-2', 'sparse', 'frond petsc, 2 ranks', 'petsc', ranks=2)]
    for route in sparse_peers:
        out.append(Method('scipy-sparse' if len(sparse_peers) == 1 else 'scipy-' + route,
                          'sparse', 'scipy ' + route, peer=route))
    return out


REFERENCE = {'dense': 'lu', 'sparse': 'cholmod'}


def shape_of(family, n):
    return bl.franke_c(n) if family == 'dense' else bl.wendland_radius(n, 100)


def frond_args(family, c):
    if family == 'dense':
        return ['--scheme', 'rbf', '--kernel', 'mq', '--shape', '%.17g' % c, '--degree', '0']
    return ['--scheme', 'rbf', '--kernel', 'wendland-c2', '--shape', '%.17g' % c,
            '--degree', '-1']


def run_frond(ctx, meth, c, data, out, tag):
    args = [ctx.program, 'interp'] + frond_args(meth.family, c) + \
        ['--solver', meth.solver, '-v', data, ctx.query_txt]
    if meth.ranks == 1:
        run = bl.run_child(args, stdout_path=out, env=bl.child_env(ctx.fenv),
                           timeout=ctx.args.timeout, mem_limit=ctx.mem)
        return run, bl.parse_verbose(run.stderr), None
    prefix = os.path.join(ctx.work, f'rank-{tag}')
    for r in range(meth.ranks):
        if os.path.exists(f'{prefix}.{r}'):
            os.remove(f'{prefix}.{r}')
    env = bl.child_env(ctx.fenv, threads=1)
    env.update(MPI_ENV)
    cmd = [ctx.mpirun, '-n', str(meth.ranks), '--oversubscribe', 'sh', '-c',
           'exec /usr/bin/time -f "%e %M" -o "$0.$OMPI_COMM_WORLD_RANK" "$@"', prefix] + args
    run = bl.run_child(cmd, stdout_path=out, env=env, timeout=ctx.args.timeout,
                       mem_limit=ctx.mem)
    ranks = []
    for r in range(meth.ranks):
        try:
            with open(f'{prefix}.{r}') as fh:
                last = fh.read().strip().splitlines()[-1].split()
            ranks.append((float(last[0]), int(last[1])))
        except (OSError, IndexError, ValueError):
            ranks.append(None)
    if all(ranks):
        run.rank_kb = [kb for _, kb in ranks]
        run.rss_kb = sum(run.rank_kb)       # peak memory = sum of the ranks' peaks
    return run, bl.parse_verbose(run.stderr), ranks


class Ctx:
    pass


def base_of(ctx, meth, res=None):
    """Bytes a process of this method holds besides the n^2 matrix copies."""
    if meth.is_peer:
        return res['baseline'] * 2 ** 20 if res and res.get('baseline') else BASE_PEER
    return ctx.probe.get(meth.key, BASE_FROND * meth.ranks)


def predict(ctx, meth, n, history):
    """Predicted peak bytes at n from a priori copies (dense) or the measured history."""
    done = [(m, r['rss']) for m, r in sorted(history.items()) if r.get('rss')
            and r.get('status') == 'ok']
    base = base_of(ctx, meth, history[done[-1][0]] if done else None)
    if meth.family == 'dense':
        copies = meth.copies
        if done:
            m0, b0 = done[-1]
            copies = max((b0 - base) / (8.0 * (m0 + 1) ** 2), 0.5)
        return base + copies * 8.0 * (n + 1) ** 2
    if not done:
        return 0.0
    m1, b1 = done[-1]
    p = 1.3
    if len(done) >= 2:
        m0, b0 = done[-2]
        if m1 > m0 and b1 > b0 > 0:
            p = min(max(math.log(b1 / b0) / math.log(m1 / m0), 1.0), 2.0)
    return b1 * (n / m1) ** p


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('--sizes-dense', type=int, nargs='+', default=None,
                    help='default 1000 2000 4000 8000 (and 16000 with --large)')
    ap.add_argument('--sizes-sparse', type=int, nargs='+', default=None,
                    help='default 10^4 3*10^4 10^5 3*10^5 10^6 (and 2*10^6 with --large)')
    ap.add_argument('--sizes-petsc', type=int, nargs='+', default=None,
                    help='sparse sizes for the PETSc methods (default: the sparse sizes)')
    ap.add_argument('--large', action='store_true', help='add n = 16000 dense, 2*10^6 sparse')
    ap.add_argument('--methods', nargs='+', default=None,
                    help='subset of: lu ldlt tsvd petsc-dense petsc-dense-2 scipy-dense cholmod '
                         'umfpack petsc petsc-2 scipy-sparse (default all)')
    ap.add_argument('--sparse-peer', nargs='+', choices=bl.SPARSE_ROUTES, default=['splu-mmd-sym'],
                    help='scipy route(s) for the sparse family: the fastest of '
                         'bench/sparse_vs_scipy.py (default splu-mmd-sym)')
    ap.add_argument('--m', type=int, default=10000, help='queries (default 10000)')
    ap.add_argument('--timeout', type=float, default=1800, help='s per (method, n)')
    ap.add_argument('--mem-limit', type=float, default=20, help='GiB (default 20)')
    ap.add_argument('--frond', default=bl.default_frond())
    ap.add_argument('--mpirun', default=shutil.which('mpirun') or 'mpirun')
    ap.add_argument('--work', help='directory for the data files (kept); default a temp dir')
    ap.add_argument('--markdown', metavar='FILE',
                    help=f'replace the section between <!-- {SECTION} begin/end --> in FILE')
    ap.add_argument('--png', default=os.path.join(bl.ROOT, 'doc', 'solvers.png'),
                    help='the plot (default doc/solvers.png; "none" for no plot)')
    args = ap.parse_args()
    if args.sizes_dense is None:
        args.sizes_dense = [1000, 2000, 4000, 8000] + ([16000] if args.large else [])
    if args.sizes_sparse is None:
        args.sizes_sparse = [10000, 30000, 100000, 300000, 1000000] + \
            ([2000000] if args.large else [])
    all_m = methods(args.sparse_peer)
    keys = [m.key for m in all_m]
    if args.methods:
        bad = [k for k in args.methods if k not in keys]
        if bad:
            ap.error(f'unknown methods {bad}; choose from {keys}')
        all_m = [m for m in all_m if m.key in args.methods]

    ctx = Ctx()
    ctx.args = args
    ctx.program, ctx.fenv, ctx.fnote = bl.frond_program(args.frond)
    ctx.mpirun = args.mpirun
    ctx.mem = args.mem_limit * GIB
    ctx.work = args.work or tempfile.mkdtemp(prefix='frond-solvers-')
    os.makedirs(ctx.work, exist_ok=True)
    q = bl.make_queries(args.m)
    ctx.query_txt, ctx.query_npy = bl.write_data(ctx.work, f'query{args.m}', q)

    if any(m.ranks > 1 for m in all_m) and not shutil.which(ctx.mpirun):
        bl.progress(f'no {ctx.mpirun}: the 2-rank methods are left out')
        all_m = [m for m in all_m if m.ranks == 1]
    # what each dense frond method holds besides the matrix: a 16-site run, same queries
    ctx.probe = {}
    tiny = [m for m in all_m if m.family == 'dense' and not m.is_peer]
    if tiny:
        xy, f = bl.make_sites(16)
        tiny_txt, _ = bl.write_data(ctx.work, 'sites16', xy, f)
        for meth in tiny:
            run, _, _ = run_frond(ctx, meth, bl.franke_c(16), tiny_txt,
                                  os.path.join(ctx.work, 'out-probe.txt'), 'probe')
            if run.ok:
                ctx.probe[meth.key] = run.rss_kb * 1024.0
        bl.progress('baseline (16 sites, the same queries): ' +
                    ', '.join(f'{k} {v / 2 ** 20:.0f} MB' for k, v in ctx.probe.items()))

    mpi_floor = None
    if any(m.ranks > 1 for m in all_m):
        env = bl.child_env(threads=1)
        env.update(MPI_ENV)
        r = bl.run_child([ctx.mpirun, '-n', '2', '--oversubscribe', 'true'], env=env, timeout=120)
        mpi_floor = r.wall if r.ok else None
        bl.progress(f'mpirun -n 2 true: {r.wall:.2f} s' + ('' if r.ok else ' (failed)'))

    results = {}      # (key, n) -> dict
    for family in ('dense', 'sparse'):
        fam = [m for m in all_m if m.family == family]
        if not fam:
            continue
        sizes = sorted(set(args.sizes_dense if family == 'dense' else
                           args.sizes_sparse + (args.sizes_petsc or [])))
        stop = {}     # key -> reason later sizes are not run
        for n in sizes:
            c = shape_of(family, n)
            petsc_sizes = args.sizes_petsc or args.sizes_sparse
            todo = [m for m in fam if family == 'dense'
                    or (n in petsc_sizes if m.solver == 'petsc' else n in args.sizes_sparse)]
            if not todo:
                continue
            bl.progress(f'{family} n = {n}, c = {c:.6g}')
            xy, f = bl.make_sites(n)
            data_txt, data_npy = bl.write_data(ctx.work, f'sites{n}', xy, f)
            fmax = float(np.max(np.abs(f)))
            # the reference first, so that the others can be compared as they finish
            todo.sort(key=lambda m: m.key != REFERENCE[family])
            for meth in todo:
                res = dict(n=n, c=c, family=family, key=meth.key, label=meth.label)
                results[(meth.key, n)] = res
                hist = {k[1]: v for k, v in results.items() if k[0] == meth.key and k[1] < n}
                need = predict(ctx, meth, n, hist)
                if meth.key in stop:
                    res['status'] = stop[meth.key]
                    bl.progress(f'  {meth.label}: {res["status"]}')
                    continue
                if need > ctx.mem:
                    res['status'] = f'skipped: needs ~{need / GIB:.1f} GiB'
                    bl.progress(f'  {meth.label}: {res["status"]}')
                    continue
                out = os.path.join(ctx.work, f'out-{meth.key}-{n}.txt')
                bl.progress(f'  {meth.label} ...')
                if meth.is_peer:
                    run, info, vals = bl.run_peer(
                        'dense' if family == 'dense' else 'sparse', data_npy, ctx.query_npy,
                        c, ctx.work, f'{meth.key}-{n}', args.timeout,
                        route=None if family == 'dense' else meth.peer, mem_limit=ctx.mem)
                    res.update(wall=run.wall, rss=run.rss_kb * 1024.0)
                    if info:
                        res.update(timed=info['total'], factor=info['solve'],
                                   fit=info['solve'] + info.get('assemble', 0.0),
                                   baseline=info.get('baseline_mb'),
                                   iterations=info.get('iterations'))
                else:
                    run, v, ranks = run_frond(ctx, meth, c, data_txt, out, f'{meth.key}-{n}')
                    vals = bl.read_values(out, args.m) if run.ok else None
                    res.update(wall=run.wall, rss=run.rss_kb * 1024.0,
                               factor=(v.get('analysis', 0.0) + v.get('factorization', 0.0)
                                       if 'factorization' in v else None),
                               analysis=v.get('analysis'), factorization=v.get('factorization'),
                               fit=v.get('fit'), iterations=v.get('iterations'),
                               solver_line=v.get('solver'), warnings=v.get('warnings'))
                    if ranks:
                        res['rank_mb'] = [r[1] / 1024.0 if r else None for r in ranks]
                    if os.path.exists(out):
                        os.remove(out)
                res['sampled_mb'] = run.sampled_kb / 1024.0
                if run.timed_out:
                    res['status'] = f'> {args.timeout:.0f} s (limit)'
                    stop[meth.key] = f'skipped: over the time limit at n = {n}'
                elif bl.out_of_memory(run):
                    res['status'] = f'out of memory (> {args.mem_limit:g} GiB)'
                    stop[meth.key] = f'skipped: out of memory at n = {n}'
                elif not run.ok or vals is None:
                    res['status'] = f'failed (exit {run.rc}): {bl.last_error(run.stderr, 2)}'
                else:
                    res['status'] = 'ok'
                    res['vals'] = vals
                    ref = results.get((REFERENCE[family], n), {}).get('vals')
                    res['diff'] = (None if meth.key == REFERENCE[family] or ref is None
                                   else bl.rel_diff(vals, ref, fmax))
                    if meth.family == 'dense':
                        res['copies'] = ((res['rss'] - base_of(ctx, meth, res))
                                         / (8.0 * (n + 1) ** 2))
                bl.progress(f'    {res["status"]}: {run.wall:.2f} s, {run.mb:.0f} MB'
                            + (f', factorization {res["factor"]:.2f} s'
                               if res.get('factor') is not None else '')
                            + (f', {res["iterations"]} iterations' if res.get('iterations')
                               else '')
                            + (f', diff {res["diff"]:.1e}' if res.get('diff') is not None
                               else ''))
            for p in (data_txt, data_npy):
                if not args.work and os.path.exists(p):
                    os.remove(p)
    for r in results.values():
        r.pop('vals', None)

    text = report(ctx, all_m, results, mpi_floor)
    print(text)
    if args.markdown:
        bl.replace_section(args.markdown, SECTION, text)
        bl.progress(f'wrote section {SECTION} of {args.markdown}')
    if args.png and args.png != 'none':
        plot(all_m, results, args.png)
        bl.progress(f'wrote {args.png}')
    if not args.work:
        shutil.rmtree(ctx.work, ignore_errors=True)
    return 0


# ---------------------------------------------------------------- report

def fmt_t(x):
    if x is None:
        return '-'
    return '%.2f' % x if x >= 0.995 else '%.3f' % x


def cell(r):
    if r is None:
        return '-'
    if r['status'] != 'ok':
        return r['status']
    t = r['timed'] if 'timed' in r else r['wall']
    return f'{fmt_t(t)} s, {r["rss"] / 2 ** 20:.0f} MB'


def slope(pts):
    """Growth exponent of y against n over the last two points."""
    if len(pts) < 2:
        return None
    (n0, y0), (n1, y1) = pts[-2], pts[-1]
    if y0 <= 0 or y1 <= 0 or n1 <= n0:
        return None
    return math.log(y1 / y0) / math.log(n1 / n0)


def time_of(r):
    return r['timed'] if 'timed' in r else r['wall']


def summary(family, fam, results):
    """A sentence or two computed from the numbers of one family."""
    ref = REFERENCE[family]
    ok = {m.key: sorted((n, r) for (k, n), r in results.items()
                        if k == m.key and r['status'] == 'ok') for m in fam}
    parts = []
    sizes = sorted({n for (k, n) in results if any(k == m.key for m in fam)})
    # the largest n at which the reference and at least one other finished
    for n in reversed(sizes):
        rr = results.get((ref, n))
        if not rr or rr['status'] != 'ok':
            continue
        others = [(m, results[(m.key, n)]) for m in fam if m.key != ref and
                  (m.key, n) in results and results[(m.key, n)]['status'] == 'ok']
        if not others:
            continue
        bits = [f'{m.label} {time_of(r) / time_of(rr):.2f}x the time and '
                f'{r["rss"] / rr["rss"]:.2f}x the memory' for m, r in others]
        parts.append(f'at n = {n}, against frond {ref} ({fmt_t(time_of(rr))} s, '
                     f'{rr["rss"] / 2 ** 20:.0f} MB): ' + '; '.join(bits) + '.')
        break
    grow = []
    for m in fam:
        pts = [(n, time_of(r)) for n, r in ok[m.key]]
        s = slope(pts)
        if s is not None:
            grow.append(f'{m.label} n^{s:.2f} (n = {pts[-2][0]} to {pts[-1][0]})')
    if grow:
        parts.append('Time grows like ' + ', '.join(grow) + '.')
    unfinished = [f'{m.label} at n = {n} ({r["status"]})' for m in fam for (k, n), r in
                  sorted(results.items()) if k == m.key and r['status'] != 'ok'
                  and not r['status'].startswith('skipped: over') and
                  not r['status'].startswith('skipped: out of')]
    if unfinished:
        parts.append('Not finished: ' + '; '.join(unfinished) + '.')
    diffs = [(r['diff'], m.label, n) for m in fam for n, r in ok[m.key]
             if r.get('diff') is not None]
    if diffs:
        d, lab, n = max(diffs)
        parts.append(f'The largest difference from frond {ref}\'s values is {d:.1e} of max |f| '
                     f'({lab}, n = {n})' + (f'; above {TOL:g}: ' + ', '.join(
                         sorted({f'{lab2} (n = {n2})' for d2, lab2, n2 in diffs if d2 > TOL}))
                         if d > TOL else f', within {TOL:g} everywhere') + '.')
    return ' '.join(parts)


def report(ctx, all_m, results, mpi_floor):
    a = ctx.args
    out = ['## frond\'s linear solvers against n (time and peak memory)', '']
    out.append(f'Command: `{bl.command_line(__file__)}`')
    out.append('')
    out.append(f'- machine: {bl.machine_line()}')
    out.append(f'- {bl.versions_line()}; {ctx.fnote}')
    out.append('- threads: OPENBLAS_NUM_THREADS and OMP_NUM_THREADS unset (all cores) for frond '
               'and scipy; the 2-rank PETSc runs are `mpirun -n 2 --oversubscribe` with '
               'OMP_NUM_THREADS = OPENBLAS_NUM_THREADS = 1 (one thread per rank)')
    out.append(f'- data: n sites uniform in [0,1]^2 (seed {bl.SITE_SEED}), f = sin(3x) cos(2y) '
               f'+ 0.3 x^2; the same {a.m} uniform queries (seed {bl.QUERY_SEED}) at every n')
    out.append('- time: frond = one whole `frond interp ... -v DATA QUERY > OUT` process (text in '
               'and out, wall clock); fit = the fit time of its -v line (assembly, factorization '
               'and solve; for PETSc the Krylov iterations), factorization = analysis + '
               'factorization from the same line (for PETSc: the preconditioner set-up); '
               'scipy = fit + evaluation timed inside a peer process from loaded arrays; its fit '
               '= the RBFInterpolator constructor (dense) or assembly + solve (sparse), its '
               'factorization = the constructor (dense) or the solve (sparse)')
    out.append('- peak memory: `/usr/bin/time -f %M` around the process; 2 ranks: the sum of the two '
               'ranks\' peaks, each measured by /usr/bin/time -f "%M" around the rank '
               '(`mpirun -n 2 sh -c \'exec /usr/bin/time -o FILE.$OMPI_COMM_WORLD_RANK "$@"\' '
               '...`), mpirun not counted; scipy: the whole peer process (python, numpy, scipy '
               'and the loaded data included)')
    if mpi_floor is not None:
        out.append(f'- `mpirun -n 2 --oversubscribe true` takes {mpi_floor:.2f} s here; the 2-rank '
                   'times include that start-up')
    out.append(f'- limits: {a.timeout:.0f} s per (method, n) (a method over it is not run at '
               f'larger n); sizes whose predicted peak passes {a.mem_limit:g} GiB are skipped; '
               'diff = max |v - v(reference)| / max |f| over the queries, reference frond lu '
               '(dense) and frond cholmod (sparse)')
    out.append('')
    for family in ('dense', 'sparse'):
        fam = [m for m in all_m if m.family == family]
        sizes = sorted({n for (k, n) in results if any(k == m.key for m in fam)})
        if not fam or not sizes:
            continue
        if family == 'dense':
            out.append('### Dense: MQ sqrt(c^2 + r^2), degree 0, c = C0 = 1.25 sqrt(2) / sqrt(n)')
            out.append('')
            out.append('`frond interp --scheme rbf --kernel mq --shape C0 --degree 0 --solver S -v`; '
                       'scipy: `RBFInterpolator(x, f, kernel="multiquadric", epsilon=1/C0, '
                       'degree=0)`, whose kernel -sqrt(1 + (r/C0)^2) is -1/C0 times frond\'s, the '
                       'same interpolant with the constant term.  "copies" = (peak - baseline) / '
                       '8 (n+1)^2 bytes, the baseline being the same method\'s peak with 16 sites '
                       '(' + ', '.join(f'{k} {v / 2 ** 20:.0f} MB' for k, v in ctx.probe.items()) +
                       ') or, for scipy, the peer\'s resident set before the timed part.')
        else:
            out.append('### Sparse: Wendland C2, degree -1, c = sqrt(100 / (pi n))')
            out.append('')
            out.append('`frond interp --scheme rbf --kernel wendland-c2 --shape C --degree -1 '
                       '--solver S -v`; scipy: bench/benchlib.py (cKDTree sparse_distance_matrix '
                       'assembly, ' + ', '.join(m.peer for m in fam if m.is_peer) +
                       ', sparse evaluation).')
        out.append('')
        head = ['n', 'c'] + [m.label for m in fam]
        rows = []
        for n in sizes:
            rows.append([str(n), '%.4g' % shape_of(family, n)] +
                        [cell(results.get((m.key, n))) for m in fam])
        out += bl.md_table(head, rows)
        out.append('')
        head = ['n', 'method', 'time s', 'fit s', 'factorization s', 'peak MB', 'iterations',
                'diff vs ' + REFERENCE[family]] + (['copies'] if family == 'dense' else []) + \
            ['status / note']
        rows = []
        for n in sizes:
            for m in fam:
                r = results.get((m.key, n))
                if r is None:
                    continue
                if r['status'] != 'ok':
                    rows.append([str(n), m.label, '-', '-', '-', '-', '-', '-'] +
                                (['-'] if family == 'dense' else []) + [r['status']])
                    continue
                note = []
                if r.get('rank_mb'):
                    note.append('ranks ' + ' + '.join('%.0f' % x for x in r['rank_mb'] if x) + ' MB')
                if r.get('baseline') is not None:
                    note.append(f'{r["baseline"]:.0f} MB before the timed part; process '
                                f'{r["wall"]:.2f} s')
                if r.get('warnings'):
                    note.append('warning: ' + r['warnings'][0].split('warning: ', 1)[-1][:160])
                if r.get('solver_line') and m.solver == 'petsc':
                    note.append(r['solver_line'])
                rows.append([str(n), m.label, fmt_t(time_of(r)), fmt_t(r.get('fit')),
                             fmt_t(r.get('factor')),
                             '%.0f' % (r['rss'] / 2 ** 20),
                             str(r['iterations']) if r.get('iterations') else '-',
                             '(reference)' if m.key == REFERENCE[family] else
                             ('%.1e' % r['diff'] + (' FLAGGED' if r['diff'] > TOL else '')
                              if r.get('diff') is not None else '-')] +
                            (['%.2f' % r['copies']] if family == 'dense' else []) +
                            ['; '.join(note)])
        out += bl.md_table(head, rows, ['---:', '---', '---:', '---:', '---:', '---:', '---:',
                                        '---:'] +
                           (['---:'] if family == 'dense' else []) + ['---'])
        out.append('')
        s = summary(family, fam, results)
        if s:
            out.append('What these show: ' + s)
            out.append('')
    return '\n'.join(out)


# ---------------------------------------------------------------- plot

def plot(all_m, results, path):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig, (ax_t, ax_m) = plt.subplots(1, 2, figsize=(13, 5.6))
    colors = {'lu': 'C0', 'ldlt': 'C1', 'tsvd': 'C2', 'petsc-dense': 'C3', 'petsc-dense-2': 'C4',
              'scipy-dense': 'k', 'cholmod': 'C5', 'umfpack': 'C6', 'petsc': 'C3', 'petsc-2': 'C4',
              'scipy-sparse': 'C7'}
    for i, m in enumerate(all_m):
        pts = sorted((n, time_of(r), r['rss']) for (k, n), r in results.items()
                     if k == m.key and r['status'] == 'ok')
        if not pts:
            continue
        n, t, b = zip(*pts)
        style = dict(color=colors.get(m.key, f'C{i % 10}'),
                     linestyle='--' if m.is_peer else '-',
                     marker='o' if m.family == 'dense' else 's', markersize=4,
                     label=f'{m.family}: {m.label}')
        ax_t.plot(n, t, **style)
        ax_m.plot(n, np.array(b) / 2 ** 20, **style)
    for ax, lab, title in ((ax_t, 'wall time [s]', 'time (whole process; scipy: fit + evaluation)'),
                           (ax_m, 'peak memory [MB]', 'peak resident memory (2 ranks: sum)')):
        ax.set_xscale('log')
        ax.set_yscale('log')
        ax.set_xlabel('n (sites)')
        ax.set_ylabel(lab)
        ax.set_title(title, fontsize=10)
        ax.grid(True, which='both', alpha=0.3)
    handles, labels = ax_t.get_legend_handles_labels()
    fig.legend(handles, labels, loc='lower center', ncol=4, fontsize=8, frameon=False)
    fig.suptitle('frond interp solvers against n: dense MQ (circles) and sparse Wendland C2 '
                 '(squares); scipy peers dashed', fontsize=11)
    fig.tight_layout(rect=(0, 0.12, 1, 0.95))
    d = os.path.dirname(os.path.abspath(path))
    os.makedirs(d, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)


if __name__ == '__main__':
    sys.exit(main())
