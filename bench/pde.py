#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers
"""The Poisson benchmark: frond pde poisson's convergence and cost, and an RBF-FD peer in
NumPy/SciPy on the same nodes.  Writes doc/pde.md and its pictures.

  /usr/bin/python3 bench/pde.py            the full run (about half an hour; 10^6 nodes
                                           need ~3 GB)
  /usr/bin/python3 bench/pde.py --quick    small sizes, to check the script (writes to
                                           OUT, default /tmp/frond-pde-quick.md)
  --scale-only, --neumann-only             rerun one section of the page in place

Series (Franke's function as the manufactured solution; errors at check points that are
not nodes, printed by frond pde poisson itself):
  kansa      the unit square, Dirichlet, MQ with the leave-one-out c, TSVD
  rbf-fd     the disk, Dirichlet, PHS r^3 with p = 2, 4, 6 at the default stencils
             (12, 30, 56); the square with Neumann on the left side, p = 4
  neumann    Neumann on the left side against Dirichlet on the same nodes, square and
             disk, 500 to 3,000 nodes, node seeds 1 to 40
  peer       the same disk nodes (frond's nodes.txt) solved by a plain RBF-FD written
             here with NumPy (batched dense solves for the weights, the same PHS r^3,
             p = 4, 30-node stencils from scipy's cKDTree) and SciPy's spsolve
             (SuperLU); its error at frond's check points (check.txt).  Timing: each
             side's own solve (frond's seconds, the peer's weights + assembly + solve),
             and each process's wall time and peak resident memory.
Each measurement is its own process (bench/benchlib.py run_child: /usr/bin/time's %M).

Environment: FROND (default _build/cli/frond).
"""
import argparse
import math
import os
import re
import shutil
import sys
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import benchlib  # noqa: E402

ROOT = benchlib.ROOT
# One thread for both sides (OMP_NUM_THREADS, OPENBLAS_NUM_THREADS): the machines these run on
# are shared, and a fair ratio needs the same cores on each side.
THREADS = 1
NEUMANN_TITLE = '## A Neumann side against Dirichlet, over node seeds'


# ---------------------------------------------------------------- the peer

def phs3_weights_lap_value(stencils, centres, degree):
    """RBF-FD weights of -Laplacian (or of the value, when centres are not nodes) for
    every stencil at once: [A P; P^T 0] [w; g] = [L phi; L p], in each stencil's frame."""
    n, k, _ = stencils.shape
    scale = np.max(np.linalg.norm(stencils - centres[:, None, :], axis=2), axis=1)
    scale[scale == 0] = 1
    s = (stencils - centres[:, None, :]) / scale[:, None, None]
    d = np.linalg.norm(s[:, :, None, :] - s[:, None, :, :], axis=3)
    A = d ** 3
    powers = [(i - j, j) for i in range(degree + 1) for j in range(i + 1)]
    npoly = len(powers)
    P = np.stack([s[:, :, 0] ** a * s[:, :, 1] ** b for a, b in powers], axis=2)
    M = np.zeros((n, k + npoly, k + npoly))
    M[:, :k, :k] = A
    M[:, :k, k:] = P
    M[:, k:, :k] = np.transpose(P, (0, 2, 1))
    r = np.linalg.norm(s, axis=2)
    rhs = np.zeros((n, k + npoly, 2))
    rhs[:, :k, 0] = -9 * r                   # -Lap r^3 = -9 r
    rhs[:, :k, 1] = r ** 3                   # the value at the centre
    for q, (a, b) in enumerate(powers):      # -Lap and value of the monomials at 0
        lap = 0.0
        if (a, b) == (2, 0) or (a, b) == (0, 2):
            lap = 2.0
        rhs[:, k + q, 0] = -lap
        rhs[:, k + q, 1] = 1.0 if (a, b) == (0, 0) else 0.0
    w = np.linalg.solve(M, rhs)[:, :k, :]
    w[:, :, 0] /= (scale ** 2)[:, None]
    return w


def peer_main(argv):
    from scipy.spatial import cKDTree
    import scipy.sparse as sp
    import scipy.sparse.linalg as spl
    nodes_txt, check_txt, out_path = argv
    nodes = np.loadtxt(nodes_txt)
    check = np.loadtxt(check_txt)
    xy, kind = nodes[:, :2], nodes[:, 2].astype(int)
    exact_nodes = nodes[:, 6]
    degree, k = 4, 30
    t0 = time.perf_counter()
    tree = cKDTree(xy)
    inner = np.nonzero(kind == 0)[0]
    _, idx = tree.query(xy[inner], k=k)
    w = np.empty((len(inner), k))
    for b in range(0, len(inner), 20000):    # batches bound the peer's memory
        sl = slice(b, b + 20000)
        w[sl] = phs3_weights_lap_value(xy[idx[sl]], xy[inner[sl]], degree)[:, :, 0]
    bnd = np.nonzero(kind != 0)[0]
    rows = np.concatenate([np.repeat(inner, k), bnd])
    cols = np.concatenate([idx.ravel(), bnd])
    vals = np.concatenate([w.ravel(), np.ones(len(bnd))])
    A = sp.csc_matrix((vals, (rows, cols)), shape=(len(xy), len(xy)))
    rhs = np.empty(len(xy))
    # the same data frond solved: f at interior nodes from its exact column, by the
    # manufactured solution's Laplacian, is not in nodes.txt; rebuild it from Franke's
    rhs[bnd] = exact_nodes[bnd]
    rhs[inner] = -franke_lap(xy[inner], nodes_frame(xy))
    t1 = time.perf_counter()
    u = spl.spsolve(A, rhs)
    t2 = time.perf_counter()
    cxy = check[:, :2]
    _, cidx = tree.query(cxy, k=k)
    cw = np.empty((len(cxy), k))
    for b in range(0, len(cxy), 20000):
        sl = slice(b, b + 20000)
        cw[sl] = phs3_weights_lap_value(xy[cidx[sl]], cxy[sl], degree)[:, :, 1]
    uc = np.sum(cw * u[cidx], axis=1)
    err = np.abs(uc - check[:, 3])
    with open(out_path, 'w') as fh:
        fh.write(f'max_error={err.max():.6g} rms_error={math.sqrt(np.mean(err ** 2)):.6g} '
                 f'assembly_seconds={t1 - t0:.6g} solve_seconds={t2 - t1:.6g} '
                 f'seconds={t2 - t0:.6g}\n')


def nodes_frame(xy):
    """frond_pde_frame_of: the lower-left corner of the nodes' box and its larger side."""
    lo = xy.min(axis=0)
    return lo[0], lo[1], max(xy[:, 0].max() - lo[0], xy[:, 1].max() - lo[1])


FRANKE = ((0.75, 0.25, 2, 0.25, 0, 2), (0.75, 1 / 49, -1, 0, 0.1, -1),
          (0.5, 0.25, 7, 0.25, 0, 3), (-0.2, 1, 4, 1, 0, 7))


def franke_lap(xy, frame):
    x0, y0, L = frame
    x, y = (xy[:, 0] - x0) / L, (xy[:, 1] - y0) / L
    total = np.zeros(len(xy))
    for a, A, xc, B, C, yc in FRANKE:
        X, Y = 9 * x - xc, 9 * y - yc
        e = a * np.exp(-A * X * X - B * Y * Y - C * Y)
        ex, ey = -18 * A * X, -9 * (2 * B * Y + C)
        total += e * (ex * ex + ey * ey - 162 * (A + B))
    return total / L / L


# ---------------------------------------------------------------- frond runs

def parse_kv(line):
    out = {}
    for tok in line.split():
        if '=' in tok:
            k, v = tok.split('=', 1)
            try:
                out[k] = float(v)
            except ValueError:
                out[k] = v
    return out


def run_frond(program, env, args, work, tag, timeout):
    out = os.path.join(work, tag + '.out')
    run = benchlib.run_child([program, 'pde', 'poisson'] + args, stdout_path=out, env=env,
                             timeout=timeout, mem_limit=int(6e9))
    if not run.ok:
        benchlib.progress(f'  {tag}: failed: {benchlib.last_error(run.stderr)}')
        return None
    with open(out) as fh:
        kv = parse_kv(fh.read())
    kv['wall'], kv['mb'] = run.wall, run.mb
    benchlib.progress(f'  {tag}: nodes {kv["nodes"]:.0f} max error {kv["max_error"]:.3g} '
                      f'seconds {kv["seconds"]:.3g} peak {run.mb:.0f} MB')
    return kv


def orders(rows):
    """Observed orders in h between consecutive rows."""
    out = ['']
    for a, b in zip(rows, rows[1:]):
        out.append(f'{math.log(a["max_error"] / b["max_error"]) / math.log(a["h"] / b["h"]):.2f}')
    return out


def series_table(rows):
    table = benchlib.md_table(
        ['nodes', 'h', 'max error', 'rms error', 'order', 'c', 'seconds', 'assembly s',
         'solve s', 'peak MB'],
        [[f'{r["nodes"]:.0f}', f'{r["h"]:.4g}', f'{r["max_error"]:.3g}',
          f'{r["rms_error"]:.3g}', o, f'{r["c"]:.4g}' if r['c'] == r['c'] else '-',
          f'{r["seconds"]:.3g}', f'{r["assembly_seconds"]:.3g}', f'{r["solve_seconds"]:.3g}',
          f'{r["mb"]:.0f}'] for r, o in zip(rows, orders(rows))])
    return table


def scale_section(program, env, work, quick, build):
    """RBF-FD at 10^6 nodes on two MPI ranks, end to end, and the solver's cost per unknown
    against the 5-point finite-difference Laplacian of the same size (bench_fd_poisson)."""
    mpiexec = shutil.which('mpiexec') or shutil.which('mpirun')
    fdprog = os.path.join(build, 'bench', 'bench_fd_poisson')  # make bench/bench_fd_poisson
    shown_fd = benchlib.shown(fdprog)
    fdprog, fdenv, _ = benchlib.frond_program(fdprog) if os.access(fdprog, os.X_OK) else (None, None, None)
    if not mpiexec:
        return ['No mpiexec: the scale runs were skipped.']
    if not fdprog:
        benchlib.progress(f'  {shown_fd}: not built (make bench/bench_fd_poisson): no fd5 column')
    menv = dict(env)
    menv.update(OMPI_ALLOW_RUN_AS_ROOT='1', OMPI_ALLOW_RUN_AS_ROOT_CONFIRM='1')
    mpi = [mpiexec, '-n', '2', '--oversubscribe']
    sizes = [100000] if quick else [100000, 1000000]
    rows, cost = [], []
    for n in sizes:
        out = os.path.join(work, f'scale{n}.out')
        run = benchlib.run_child(mpi + [program, 'pde', 'poisson', '--solver', 'petsc', '--nodes',
                                        str(n)], stdout_path=out, env=menv, timeout=3600,
                                 mem_limit=int(12e9))
        if not run.ok:
            benchlib.progress(f'  scale {n}: failed: {benchlib.last_error(run.stderr)}')
            continue
        with open(out) as fh:
            kv = parse_kv(fh.read())
        m = re.search(r'^frond pde: nodes ([0-9.]+) s$', run.stderr, re.M)
        gen = float(m.group(1)) if m else float('nan')
        rows.append([f'{kv["nodes"]:.0f}', f'{gen:.3g}' if gen == gen else '< 1',
                     f'{kv["assembly_seconds"]:.3g}', f'{kv["solve_seconds"]:.3g}',
                     f'{kv["seconds"]:.3g}', f'{run.wall:.3g}', f'{kv["iterations"]:.0f}',
                     f'{kv["max_error"]:.3g}', f'{run.mb:.0f}'])
        benchlib.progress(f'  scale {n}: solve {kv["seconds"]:.3g} s, wall {run.wall:.3g} s')
        if fdprog:
            fout = os.path.join(work, f'fd{n}.out')
            fenv = dict(menv)
            fenv.update({k: v for k, v in fdenv.items() if k == 'LD_LIBRARY_PATH'})
            frun = benchlib.run_child(mpi + [fdprog, str(n)], stdout_path=fout, env=fenv,
                                      timeout=3600, mem_limit=int(12e9))
            if frun.ok:
                with open(fout) as fh:
                    lines = [parse_kv(x) for x in fh if x.strip()]
                by = {x.get('method'): x for x in lines}
                if 'fd5' in by and 'rbf-fd' in by:
                    a, b = by['rbf-fd'], by['fd5']
                    c = by.get('fd5-pmis', b)
                    v = by.get('fv-nodes')
                    q = by.get('rbf-fd-p2')
                    cost.append([f'{a["unknowns"]:.0f}', f'{a["per_unknown_us"]:.3g}',
                                 f'{a["iterations"]:.0f}', f'{b["per_unknown_us"]:.3g}',
                                 f'{b["iterations"]:.0f}',
                                 f'{a["per_unknown_us"] / b["per_unknown_us"]:.2f}',
                                 f'{c["per_unknown_us"]:.3g}', f'{c["iterations"]:.0f}',
                                 f'{a["per_unknown_us"] / c["per_unknown_us"]:.2f}'] +
                                ([f'{v["per_unknown_us"]:.3g}', f'{v["iterations"]:.0f}',
                                  f'{v["per_unknown_us"] / b["per_unknown_us"]:.2f}']
                                 if v else ['-', '-', '-']) +
                                ([f'{q["per_unknown_us"]:.3g}', f'{q["iterations"]:.0f}',
                                  f'{q["per_unknown_us"] / b["per_unknown_us"]:.2f}']
                                 if q else ['-', '-', '-']))
            else:
                benchlib.progress(f'  fd {n}: failed: {benchlib.last_error(frun.stderr)}')
    lines = ['Two MPI ranks (`mpiexec -n 2 frond pde poisson --solver petsc --nodes N`: the unit '
             'square, Dirichlet, PHS r^3, p = 4, GMRES with hypre\'s BoomerAMG, one thread per '
             'rank).  Node generation, the stencils (assembly) and the solve are timed apart; '
             'wall is the whole run, check points included; peak memory is the largest process\'s.', '']
    lines += benchlib.md_table(['nodes', 'node generation s', 'assembly s', 'solve s',
                                'solve total s', 'wall s', 'iterations', 'max error',
                                'peak MB'], rows) + ['']
    lines += ['The solver\'s cost per unknown against the 5-point finite-difference Laplacian of '
              'the same size on the same two ranks, with the same solver and options '
              '(`mpiexec -n 2 bench/bench_fd_poisson N`: setup and solve, RBF-FD\'s stencils not '
              'counted).  frond\'s BoomerAMG set-up depends on the rows\' density: PMIS '
              'coarsening for RBF-FD\'s 30 entries per row, PETSc\'s classical one for the '
              'Laplacian\'s 5, the faster for each.  fd5 pmis solves the Laplacian with '
              'RBF-FD\'s set-up, and that ratio is against it.  fv nodes is the second-order '
              'finite-volume Laplacian on RBF-FD\'s own nodes (cotangent weights on their '
              'Delaunay triangulation, about 7 entries per row, PETSc\'s classical set-up as '
              'for fd5): what the scattered nodes alone cost the same solver, against fd5.  '
              'rbf-fd p2 is RBF-FD with quadratics on its default 12-node stencils, second order '
              'as fd5 is (RBF-FD\'s set-up), against fd5.', '']
    lines += benchlib.md_table(['unknowns', 'rbf-fd us per unknown', 'rbf-fd iterations',
                                'fd5 us per unknown', 'fd5 iterations', 'ratio',
                                'fd5 pmis us per unknown', 'fd5 pmis iterations',
                                'ratio to fd5 pmis', 'fv nodes us per unknown',
                                'fv nodes iterations', 'fv nodes ratio to fd5',
                                'rbf-fd p2 us per unknown', 'rbf-fd p2 iterations',
                                'rbf-fd p2 ratio to fd5'], cost) + ['']
    return lines


def neumann_section(program, env, work, quick):
    """RBF-FD with Neumann data on the left side against the Dirichlet problem on the same
    nodes, over many node seeds: the worst seed is what a user meets, not the typical."""
    seeds = range(1, 6 if quick else 41)
    sizes = [500, 1000] if quick else [500, 1000, 1500, 3000]
    rows = []
    for domain in ('square', 'disk'):
        for n in sizes:
            ratios, worst_n, worst_d = [], 0.0, 0.0
            for seed in seeds:
                err = {}
                for bc in ('neumann-left', 'dirichlet'):
                    out = os.path.join(work, f'neu-{domain}{n}-{seed}-{bc}.out')
                    run = benchlib.run_child(
                        [program, 'pde', 'poisson', '--method', 'rbf-fd', '--domain', domain,
                         '--nodes', str(n), '--seed', str(seed), '--bc', bc],
                        stdout_path=out, env=env, timeout=600)
                    if not run.ok:
                        benchlib.progress(f'  {domain} {n} seed {seed} {bc}: failed: '
                                          f'{benchlib.last_error(run.stderr)}')
                        break
                    with open(out) as fh:
                        err[bc] = parse_kv(fh.read())['max_error']
                if len(err) < 2:
                    continue
                worst_n, worst_d = max(worst_n, err['neumann-left']), max(worst_d, err['dirichlet'])
                ratios.append((err['neumann-left'] / err['dirichlet'], seed))
            if not ratios:
                continue
            ratios.sort()
            rows.append([domain, str(n), str(len(ratios)), f'{worst_n:.3g}', f'{worst_d:.3g}',
                         f'{ratios[len(ratios) // 2][0]:.2f}',
                         f'{ratios[-1][0]:.2f} (seed {ratios[-1][1]})'])
            benchlib.progress(f'  {domain} {n}: worst Neumann {worst_n:.3g}, Dirichlet '
                              f'{worst_d:.3g}, worst ratio {ratios[-1][0]:.2f}')
    return ['RBF-FD, PHS r^3, p = 4, Franke\'s function: `frond pde poisson --method rbf-fd '
            '--domain D --nodes N --seed S --bc neumann-left` and the same with `--bc '
            'dirichlet`, for every seed S.  The ratio is the Neumann problem\'s max error over '
            'the Dirichlet problem\'s on the same nodes; the worst Neumann and Dirichlet errors '
            'are over all seeds.', ''] + benchlib.md_table(
        ['domain', 'nodes', 'seeds', 'worst Neumann error', 'worst Dirichlet error',
         'median ratio', 'worst ratio'], rows)


def plot(series, path):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 5))
    for name, rows in series.items():
        if len(rows) < 2:
            continue
        h = [r['h'] for r in rows]
        ax.loglog(h, [r['max_error'] for r in rows], 'o-', label=name)
    ax.set_xlabel('h = sqrt(area / nodes)')
    ax.set_ylabel('max error at check points')
    ax.set_title('Poisson, Franke\'s function: frond pde poisson')
    ax.grid(True, which='both', alpha=0.3)
    ax.invert_xaxis()
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--quick', action='store_true')
    ap.add_argument('--out', default=None)
    ap.add_argument('--frond', default=benchlib.default_frond())
    ap.add_argument('--scale-only', action='store_true',
                    help='rerun only the two-rank scale section of the page')
    ap.add_argument('--neumann-only', action='store_true',
                    help='rerun only the section of Neumann against Dirichlet over node seeds')
    args = ap.parse_args()
    out = args.out or ('/tmp/frond-pde-quick.md' if args.quick else
                       os.path.join(ROOT, 'doc', 'pde.md'))
    picdir = os.path.dirname(os.path.abspath(out))
    program, env, note = benchlib.frond_program(args.frond)
    build = os.path.dirname(os.path.dirname(os.path.abspath(args.frond)))
    env = benchlib.child_env(env, threads=THREADS)
    work = tempfile.mkdtemp(prefix='frond-pde-bench-')
    q = args.quick
    if args.scale_only:
        benchlib.progress('scale: two MPI ranks')
        benchlib.replace_section(out, 'pde-scale', '\n'.join(
            ['## 10^6 nodes on two ranks', ''] + scale_section(program, env, work, q, build)))
        benchlib.progress(f'wrote the scale section of {out}')
        shutil.rmtree(work, ignore_errors=True)
        return
    if args.neumann_only:
        benchlib.progress('Neumann against Dirichlet over node seeds')
        benchlib.replace_section(out, 'pde-neumann', '\n'.join(
            [NEUMANN_TITLE, ''] + neumann_section(program, env, work, q)))
        benchlib.progress(f'wrote the Neumann section of {out}')
        shutil.rmtree(work, ignore_errors=True)
        return
    kansa_n = [100, 200, 400] if q else [100, 200, 400, 800, 1600]
    fd_n = [1000, 4000] if q else [1000, 4000, 16000, 64000, 256000]
    series = {}
    benchlib.progress('kansa, square, Dirichlet')
    series['kansa, MQ (loo c), square'] = [r for r in (
        run_frond(program, env, ['--method', 'kansa', '--nodes', str(n)], work, f'kansa{n}', 1800)
        for n in kansa_n) if r]
    for p in (2, 4, 6):
        benchlib.progress(f'rbf-fd p = {p}, disk, Dirichlet')
        ns = [n for n in fd_n if p < 6 or n <= 64000]  # p = 6 at 256,000 passes 6 GB
        rows = []
        for n in ns:
            extra = ['--out', os.path.join(work, f'disk{n}')] if p == 4 and n <= 64000 else []
            r = run_frond(program, env, ['--method', 'rbf-fd', '--domain', 'disk', '--degree',
                                         str(p), '--nodes', str(n)] + extra, work,
                          f'fd{p}-{n}', 3600)
            if r:
                rows.append(r)
        series[f'rbf-fd, PHS r^3, p = {p}, disk'] = rows
    benchlib.progress('rbf-fd p = 4, square, Neumann on the left')
    series['rbf-fd, p = 4, square, Neumann left'] = [r for r in (
        run_frond(program, env, ['--method', 'rbf-fd', '--bc', 'neumann-left', '--nodes',
                                 str(n)], work, f'neu{n}', 3600) for n in fd_n) if r]

    benchlib.progress('peer: NumPy/SciPy RBF-FD on the same disk nodes')
    peer_rows = []
    frond_p4 = {int(r['nodes']): r for r in series['rbf-fd, PHS r^3, p = 4, disk']}
    for n in [x for x in fd_n if x <= 64000]:
        d = os.path.join(work, f'disk{n}')
        if not os.path.exists(os.path.join(d, 'nodes.txt')):
            continue
        res = os.path.join(work, f'peer{n}.txt')
        run = benchlib.run_child([sys.executable, os.path.abspath(__file__), '--peer',
                                  os.path.join(d, 'nodes.txt'), os.path.join(d, 'check.txt'),
                                  res], env=benchlib.child_env(threads=THREADS), timeout=3600,
                                 mem_limit=int(6e9))
        if not run.ok:
            benchlib.progress(f'  peer {n}: failed: {benchlib.last_error(run.stderr)}')
            continue
        with open(res) as fh:
            kv = parse_kv(fh.read())
        with open(os.path.join(d, 'nodes.txt')) as fh:
            nn = sum(1 for line in fh if not line.startswith('#'))
        f = frond_p4.get(nn)
        if not f:
            continue
        peer_rows.append([f'{nn}', f'{f["max_error"]:.3g}', f'{kv["max_error"]:.3g}',
                          f'{f["seconds"]:.3g}', f'{kv["seconds"]:.3g}',
                          f'{kv["seconds"] / f["seconds"]:.1f}', f'{f["mb"]:.0f}',
                          f'{run.mb:.0f}'])
        benchlib.progress(f'  peer {nn}: max error {kv["max_error"]:.3g} seconds '
                          f'{kv["seconds"]:.3g} peak {run.mb:.0f} MB')

    conv = os.path.join(picdir, 'pde_convergence.png')
    plot(series, conv)
    shown_pic = None
    for n in (4000, 1000):
        src = os.path.join(work, f'disk{n}', 'pde.png')
        if os.path.exists(src):
            shown_pic = os.path.join(picdir, 'pde_disk.png')
            shutil.copyfile(src, shown_pic)
            break

    lines = ['# The Poisson problem on scattered nodes: convergence and cost', '',
             f'Written by `{benchlib.command_line(__file__)}` on {benchlib.machine_line()}.',
             benchlib.versions_line() + '; ' + note + '.', '',
             '-Laplacian u = f with Franke\'s function (TOMS 792 test function 1) as the exact '
             'solution; errors at check points that are not nodes (a Halton set inside the '
             'domain), as `frond pde poisson` prints them.  h = sqrt(area / nodes).  '
             '"seconds" is the solve (choosing c, assembly, factorization and solve); peak '
             'memory is the whole process\'s.  Every process runs on one thread '
             f'(OMP_NUM_THREADS={THREADS}, OPENBLAS_NUM_THREADS={THREADS}).', '',
             f'![convergence]({os.path.basename(conv)})', '']
    for name, rows in series.items():
        lines += [f'## {name}', ''] + series_table(rows) + ['']
    benchlib.progress('Neumann against Dirichlet over node seeds')
    lines += ['<!-- pde-neumann begin -->', NEUMANN_TITLE, ''] + \
        neumann_section(program, env, work, q) + ['<!-- pde-neumann end -->', '']
    lines += ['## Against a NumPy/SciPy RBF-FD on the same nodes', '',
              'The same disk nodes and check points (frond\'s nodes.txt and check.txt), PHS '
              'r^3, p = 4, 30-node stencils, Dirichlet; the peer computes its weights by '
              'batched dense solves in NumPy and solves with SciPy\'s spsolve (SuperLU).  '
              'Seconds are each side\'s own solve; the ratio is peer over frond.', '']
    lines += benchlib.md_table(['nodes', 'frond max error', 'peer max error', 'frond s',
                                'peer s', 'peer / frond', 'frond peak MB', 'peer peak MB'],
                               peer_rows) + ['']
    benchlib.progress('scale: two MPI ranks')
    scale = scale_section(program, env, work, q, build)
    lines += ['<!-- pde-scale begin -->', '## 10^6 nodes on two ranks', ''] + scale + \
        ['<!-- pde-scale end -->', '']
    if shown_pic:
        lines += ['## A solution', '', 'RBF-FD on the disk (`--out DIR` writes it as pde.png): '
                  'the solution, and the error at the check points.', '',
                  f'![disk]({os.path.basename(shown_pic)})', '']
    with open(out, 'w') as fh:
        fh.write('\n'.join(lines))
    benchlib.progress(f'wrote {out}')
    shutil.rmtree(work, ignore_errors=True)


if __name__ == '__main__':
    if len(sys.argv) > 1 and sys.argv[1] == '--peer':
        peer_main(sys.argv[2:])
    else:
        main()
