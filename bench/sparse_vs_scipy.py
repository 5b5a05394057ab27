#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers
"""frond's sparse solvers against scipy on one compactly supported RBF system.

Data: N sites uniform in [0,1]^2 (fixed seed), f = sin(3x) cos(2y) + 0.3 x^2,
M query points (another fixed seed), as text files.  Kernel Wendland C2,
phi(r) = (1 - r/c)^4_+ (4 r/c + 1), no polynomial, support radius
c = sqrt(K / (pi N)) so that a support disc holds about K sites (unit square;
boundary discs hold fewer).

  frond   one whole process per solver, text in and text out, wall clock and peak
          RSS: frond interp --scheme rbf --kernel wendland-c2 --degree -1 --shape C
          --solver cholmod|umfpack -v DATA QUERY > OUT   (-v only prints the costs).
  scipy   a peer process per route (bench/benchlib.py --peer sparse), timed inside
          from loaded arrays: cKDTree + sparse_distance_matrix -> phi (vectorised) ->
          CSR (diagonal set to phi(0) = 1 explicitly), then
            splu-mmd-sym splu(A.tocsc(), permc_spec='MMD_AT_PLUS_A', diag_pivot_thresh=0,
                         options=dict(SymmetricMode=True)) + solve: SuperLU's symmetric
                         mode, as its manual advises for symmetric matrices
            splu-colamd  splu(A.tocsc(), permc_spec='COLAMD') + solve
            spsolve      spsolve(A.tocsc(), f)  (SuperLU, COLAMD, partial pivoting)
            cg           scipy.sparse.linalg.cg, relative tolerance 1e-10 (tol= in scipy
                         < 1.12, rtol= after), atol 0, maxiter 10 n, iterations counted
            splu-mmd     splu(A.tocsc(), permc_spec='MMD_AT_PLUS_A') + solve, SuperLU's
                         default partial pivoting (which spoils the ordering here)
          then a second sparse_distance_matrix (queries against sites) and one
          sparse matvec.  Peak RSS is the peer process's (python and scipy included).
Peak RSS is /usr/bin/time's %M around each child (see benchlib.run_child).

Each route has a time limit (--peer-timeout); one that exceeds it is reported as
"> limit".  Every child also runs under a memory watchdog (--mem-limit: the
summed RSS of the child's session, sampled every 0.25 s), so a route that would
need more memory is killed and reported as "out of memory" instead of swapping.
BLAS threads: OPENBLAS_NUM_THREADS / OMP_NUM_THREADS are removed from every
child's environment, so frond and scipy both use all cores.  Ratios are of
one run on the same data; nothing here asserts a time.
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

TOL = 1e-6
SECTION = 'sparse_vs_scipy'


def run_frond(program, env, solver, c, data, query, out, timeout, mem_limit):
    cmd = [program, 'interp', '--scheme', 'rbf', '--kernel', 'wendland-c2', '--degree', '-1',
           '--shape', '%.17g' % c, '--solver', solver, '-v', data, query]
    run = bl.run_child(cmd, stdout_path=out, env=bl.child_env(env), timeout=timeout,
                       mem_limit=mem_limit)
    return run, bl.parse_verbose(run.stderr)


def outcome(run, mem_gib):
    if run.timed_out:
        return '> limit'
    if bl.out_of_memory(run):
        return f'out of memory (> {mem_gib:g} GiB)'
    if run.rc != 0:
        return f'FAILED rc {run.rc}: {bl.last_error(run.stderr)}'
    return None


def fmt_t(x):
    return '%.2f' % x if x >= 0.995 else '%.3f' % x


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    ap.add_argument('--n', type=int, default=200000, help='sites (default 200000)')
    ap.add_argument('--m', type=int, default=None, help='queries (default = n)')
    ap.add_argument('--k', type=float, default=100, help='sites per support (default 100)')
    ap.add_argument('--routes', nargs='+', choices=bl.SPARSE_ROUTES, default=list(bl.SPARSE_ROUTES),
                    help='scipy routes (default all)')
    ap.add_argument('--peer-timeout', type=float, default=1800, help='s per scipy route')
    ap.add_argument('--timeout', type=float, default=1800, help='s per frond run')
    ap.add_argument('--mem-limit', type=float, default=20,
                    help='GiB of resident memory per child (session sum) before it is killed '
                         '(default 20)')
    ap.add_argument('--frond', default=bl.default_frond())
    ap.add_argument('--work', help='directory for the data files (kept); default a temp dir')
    ap.add_argument('--markdown', metavar='FILE',
                    help=f'replace the section between <!-- {SECTION} begin/end --> in FILE')
    args = ap.parse_args()
    n, m = args.n, args.m or args.n
    program, fenv, fnote = bl.frond_program(args.frond)
    work = args.work or tempfile.mkdtemp(prefix='frond-sparse-')
    os.makedirs(work, exist_ok=True)
    c = bl.wendland_radius(n, args.k)
    mem = args.mem_limit * 2 ** 30

    bl.progress(f'sparse_vs_scipy: n {n}, m {m}, c {c:.6g}, work {work}')
    xy, f = bl.make_sites(n)
    q = bl.make_queries(m)
    data_txt, data_npy = bl.write_data(work, f'sites{n}', xy, f)
    query_txt, query_npy = bl.write_data(work, f'query{m}', q)
    fmax = float(np.max(np.abs(f)))

    rows = {}      # name -> dict(run, info, vals)
    for solver in ('cholmod', 'umfpack'):
        bl.progress(f'  frond {solver} ...')
        out = os.path.join(work, f'frond-{solver}.txt')
        run, v = run_frond(program, fenv, solver, c, data_txt, query_txt, out, args.timeout,
                           mem)
        vals = bl.read_values(out, m) if run.ok else None
        rows['frond ' + solver] = dict(run=run, info=v, vals=vals)
        bl.progress(f'    {run.wall:.2f} s, {run.mb:.0f} MB'
                    + ('' if run.ok else ', ' + outcome(run, args.mem_limit)))
    for route in args.routes:
        bl.progress(f'  scipy {route} ...')
        run, info, vals = bl.run_peer('sparse', data_npy, query_npy, c, work, route,
                                      args.peer_timeout, route=route, mem_limit=mem)
        rows['scipy ' + route] = dict(run=run, info=info, vals=vals)
        bl.progress(f'    {run.wall:.2f} s (process), '
                    + (f'{info["total"]:.2f} s timed, ' if info else '')
                    + f'{run.mb:.0f} MB' + ('' if run.ok else ', ' + outcome(run, args.mem_limit)))

    ref = rows['frond cholmod']['vals']
    scipy_done = {k: r for k, r in rows.items() if k.startswith('scipy') and r['info']}
    fastest = min(scipy_done, key=lambda k: scipy_done[k]['info']['total']) if scipy_done else None
    chol = rows['frond cholmod']['run']
    ratio = (chol.wall / scipy_done[fastest]['info']['total']
             if fastest and chol.ok else math.nan)
    nnz = next((r['info']['nnz'] for r in scipy_done.values()), None)
    diffs = {k: bl.rel_diff(r['vals'], ref, fmax) for k, r in rows.items() if k != 'frond cholmod'}

    text = report(args, n, m, c, nnz, rows, fastest, ratio, diffs, fnote)
    print(text)
    if args.markdown:
        bl.replace_section(args.markdown, SECTION, text)
        bl.progress(f'wrote section {SECTION} of {args.markdown}')
    if not args.work:
        shutil.rmtree(work, ignore_errors=True)
    return 0


def status(r, limit, mem_gib):
    run = r['run']
    if run.timed_out:
        return f'> {limit:.0f} s (limit)'
    if bl.out_of_memory(run):
        return f'out of memory (> {mem_gib:g} GiB)'
    if not run.ok:
        return f'failed (exit {run.rc})'
    return None


def report(args, n, m, c, nnz, rows, fastest, ratio, diffs, fnote):
    out = [f'## Sparse Wendland C2 system: frond against scipy (n = {n})', '']
    out.append(f'Command: `{bl.command_line(__file__)}`')
    out.append('')
    out.append(f'- machine: {bl.machine_line()}')
    out.append(f'- {bl.versions_line()}; {fnote}')
    out.append('- BLAS threads: OPENBLAS_NUM_THREADS and OMP_NUM_THREADS unset for every '
               'child (frond and scipy both use all cores)')
    out.append(f'- data: n = {n} sites uniform in [0,1]^2 (seed {bl.SITE_SEED}), '
               f'f = sin(3x) cos(2y) + 0.3 x^2; m = {m} uniform queries (seed {bl.QUERY_SEED}); '
               f'Wendland C2 phi(r) = (1 - r/c)^4_+ (4 r/c + 1), no polynomial, '
               f'c = sqrt(K / (pi n)) = {c:.6g} with K = {args.k:g} (about K sites per support '
               'in the unit square)')
    out.append('- frond: `frond interp --scheme rbf --kernel wendland-c2 --degree -1 --shape C '
               '--solver cholmod|umfpack -v DATA QUERY > OUT`, one whole process (text in, '
               'text out), wall clock and peak RSS (`/usr/bin/time -f %M` around the process)')
    out.append('- scipy: one peer process per route, timed in-process from loaded arrays: '
               'assembly (cKDTree, `sparse_distance_matrix(tree, c, output_type="coo_matrix")`, '
               'phi vectorised, diagonal set to 1, CSR) + solve + evaluation (query tree '
               'against site tree, one sparse matvec); peak RSS of the whole peer process '
               '(`/usr/bin/time -f %M`; python, numpy, scipy and the loaded data included)')
    out.append(f'- time limit {args.peer_timeout:.0f} s per scipy route and {args.timeout:.0f} s '
               'per frond run; a route over it is shown as "> limit"; a child whose resident memory '
               f'passes {args.mem_limit:g} GiB is killed and shown as "out of memory"')
    out.append('- routes: splu-mmd-sym = `splu(A, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0, '
               'options=dict(SymmetricMode=True))`; splu-colamd = `splu(A, permc_spec="COLAMD")`; '
               'splu-mmd = `splu(A, permc_spec="MMD_AT_PLUS_A")` (partial pivoting); spsolve = '
               '`spsolve(A, f)` (SuperLU, COLAMD); cg = `cg(A, f, tol=1e-10, atol=0, maxiter=10 n)` '
               '(the keyword is rtol from scipy 1.12)')
    out.append('- columns: time = whole process for frond, assembly + solve + evaluation for '
               'scipy; residual = ||A a - f|| / ||f|| of the scipy coefficients; diff vs cholmod = '
               'max |v - v(frond cholmod)| / max |f| over the queries (flagged above '
               f'{TOL:g}); cholmod / fastest scipy = frond cholmod\'s whole process / the '
               'fastest scipy route that finished')
    out.append('')
    # summary row
    head = ['n', 'm', 'c', 'nnz(A)', 'frond cholmod s', 'MB', 'frond umfpack s', 'MB']
    cells = [str(n), str(m), '%.4g' % c, str(nnz) if nnz else '-']
    for s in ('frond cholmod', 'frond umfpack'):
        r = rows[s]
        st = status(r, args.timeout, args.mem_limit)
        cells += [st or fmt_t(r['run'].wall), '%.0f' % r['run'].mb]
    for k in rows:
        if k.startswith('scipy'):
            head += [k + ' s', 'MB']
            r = rows[k]
            st = status(r, args.peer_timeout, args.mem_limit)
            cells += [st or fmt_t(r['info']['total']), '%.0f' % r['run'].mb]
    head += ['cholmod / fastest scipy', 'max diff']
    finite = [d for d in diffs.values() if math.isfinite(d)]
    cells += [('%.2f (%s)' % (ratio, fastest.split()[1])) if math.isfinite(ratio) else '-',
              '%.1e' % max(finite) if finite else '-']
    out += bl.md_table(head, [cells])
    out.append('')
    # detail rows
    head = ['solver', 'time s', 'peak MB', 'parts s', 'iterations', 'residual',
            'diff vs cholmod', 'note']
    detail = []
    flagged = []
    for k, r in rows.items():
        run, info = r['run'], r['info']
        limit = args.timeout if k.startswith('frond') else args.peer_timeout
        st = status(r, limit, args.mem_limit)
        d = diffs.get(k)
        dtxt = '(reference)' if k == 'frond cholmod' else ('-' if d is None or st else
                                                          '%.1e' % d)
        if d is not None and not st and d > TOL:
            dtxt += ' FLAGGED'
            flagged.append(k)
        if k.startswith('frond'):
            parts = (f'fit {info.get("fit", math.nan):.2f} (analysis '
                     f'{info.get("analysis", math.nan):.2f}, factorization '
                     f'{info.get("factorization", math.nan):.2f})') if not st else '-'
            note = (f'{info.get("solver", "")}; matrix {info.get("entries", "?")} entries, '
                    f'factor {info.get("factor_entries", "?")} (fill {info.get("fill", math.nan):.2f})'
                    if not st else bl.last_error(run.stderr))
            detail.append([k, st or fmt_t(run.wall), '%.0f' % run.mb, parts, '-', '-', dtxt, note])
        else:
            if st:
                detail.append([k, st, '%.0f' % run.mb, '-', '-', '-', '-',
                               'killed at the time limit' if run.timed_out else
                               'killed by the memory watchdog' if run.mem_killed else
                               bl.last_error(run.stderr)])
                continue
            parts = (f'assembly {info["assemble"]:.2f}, solve {info["solve"]:.2f}, '
                     f'evaluation {info["evaluate"]:.2f}')
            its = str(info.get('iterations', '-'))
            if info.get('converged') is False:
                its += f' (NOT converged, maxiter {info["maxiter"]})'
            note = f'process {run.wall:.2f} s; {info["baseline_mb"]:.0f} MB before the timed part'
            if 'factor_entries' in info:
                note += f'; L+U {info["factor_entries"]} entries'
            if 'tol_keyword' in info:
                note += f'; cg called with {info["tol_keyword"]}=1e-10, atol=0'
            if k == fastest:
                note += '; fastest scipy route'
            detail.append([k, fmt_t(info['total']), '%.0f' % run.mb, parts, its,
                           '%.1e' % info['residual'], dtxt, note])
    out += bl.md_table(head, detail, ['---', '---:', '---:', '---', '---:', '---:', '---:', '---'])
    out.append('')
    # what it shows, from the numbers
    chol = rows['frond cholmod']['run']
    unfinished = ', '.join(f'{k} ({outcome(r["run"], args.mem_limit)})'
                           for k, r in rows.items() if not r['run'].ok)
    if fastest and chol.ok:
        f_info = rows[fastest]['info']
        out.append(
            f'What this shows: at n = {n} the whole frond cholmod process (text in and out '
            f'included) took {chol.wall:.2f} s and {chol.mb:.0f} MB; scipy\'s fastest route that '
            f'finished, {fastest.split()[1]}, took {f_info["total"]:.2f} s from loaded arrays '
            f'and {rows[fastest]["run"].mb:.0f} MB, a ratio of {ratio:.2f}.'
            + (f'  Did not finish: {unfinished}.' if unfinished else '')
            + (f'  Values differing from frond cholmod by more than {TOL:g} of max |f|: '
               f'{", ".join(flagged)}.' if flagged else
               f'  Every finished route agrees with frond cholmod to {TOL:g} of max |f|.'))
    elif not chol.ok:
        out.append('frond cholmod did not finish; no ratio.')
    else:
        out.append('No scipy route finished within the limit; no ratio.')
    out.append('')
    return '\n'.join(out)


if __name__ == '__main__':
    sys.exit(main())
