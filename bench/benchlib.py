#!/usr/bin/python3
# SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers
"""Common pieces of bench/sparse_vs_scipy.py and bench/solvers.py.

  data       n sites uniform in [0,1]^2 (fixed seed), f = sin(3x) cos(2y) + 0.3 x^2,
             m query points (another fixed seed), written as text for frond and as
             .npy for the scipy peers (the same doubles: text is %.17g).
  children   one process per measurement; wall clock from fork to reap and the
             child's peak resident set from /usr/bin/time -f %M (see run_child for
             why not this process's own wait4), with a time limit and a memory
             watchdog that kill the child's whole session.
  scipy      the Wendland C2 system assembled with cKDTree.sparse_distance_matrix,
             solved by cg, splu or spsolve; the dense MQ interpolant by
             RBFInterpolator.  Both run in a peer process (this file with --peer)
             so that their peak memory is their own.
  report     machine line, frond's -v costs, Markdown sections between markers.

Run with /usr/bin/python3 (Debian's numpy and scipy).  As a program this file is
only the peer: bench/benchlib.py --peer sparse|dense ... (see peer_main).
"""
import argparse
import datetime
import json
import math
import os
import re
import signal
import subprocess
import sys
import tempfile
import threading
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
SITE_SEED = 20240607
QUERY_SEED = 7
DIAMETER = math.sqrt(2.0)       # of the unit square
SPARSE_ROUTES = ('splu-mmd-sym', 'splu-colamd', 'spsolve', 'cg', 'splu-mmd')
GNU_TIME = '/usr/bin/time'
THREAD_VARS = ('OPENBLAS_NUM_THREADS', 'GOTO_NUM_THREADS', 'OMP_NUM_THREADS')


# ---------------------------------------------------------------- data

def test_function(x, y):
    return np.sin(3.0 * x) * np.cos(2.0 * y) + 0.3 * x * x


def make_sites(n, seed=SITE_SEED):
    xy = np.random.default_rng(seed).random((n, 2))
    return xy, test_function(xy[:, 0], xy[:, 1])


def make_queries(m, seed=QUERY_SEED):
    return np.random.default_rng(seed).random((m, 2))


def wendland_radius(n, k=100):
    """Support radius holding about k sites of n uniform in the unit square: pi c^2 n = k."""
    return math.sqrt(k / (math.pi * n))


def franke_c(n):
    """Franke's shape parameter c = 1.25 D / sqrt(n), D = sqrt 2 (the unit square)."""
    return 1.25 * DIAMETER / math.sqrt(n)


def write_text(path, xy, f=None):
    data = xy if f is None else np.column_stack([xy, f])
    np.savetxt(path, data, fmt='%.17g')


def write_data(work, tag, xy, f=None):
    """Text for frond and .npy for the peer; returns (text path, npy path)."""
    txt = os.path.join(work, tag + '.txt')
    npy = os.path.join(work, tag + '.npy')
    write_text(txt, xy, f)
    np.save(npy, xy if f is None else np.column_stack([xy, f]))
    return txt, npy


def read_values(path, m):
    """Column 3 of frond interp's output; None if the count is wrong."""
    try:
        vals = np.loadtxt(path, usecols=2, ndmin=1)
    except (OSError, ValueError, IndexError):
        return None
    return vals if vals.shape[0] == m else None


def rel_diff(a, b, scale):
    """max |a - b| / scale; inf if either is missing or not finite."""
    if a is None or b is None or a.shape != b.shape:
        return math.inf
    d = float(np.max(np.abs(a - b))) / scale
    return d if math.isfinite(d) else math.inf


# ---------------------------------------------------------------- children

class Run:
    """One finished (or killed) child: wall s, peak RSS kB, exit code, stderr."""

    def __init__(self, wall, rss_kb, rc, stderr, timed_out, mem_killed, sampled_kb):
        self.wall, self.rss_kb, self.rc = wall, rss_kb, rc
        self.stderr, self.timed_out = stderr, timed_out
        self.mem_killed = mem_killed      # killed by the memory watchdog
        self.sampled_kb = sampled_kb      # largest sampled sum of RSS over the session

    @property
    def ok(self):
        return self.rc == 0 and not self.timed_out and not self.mem_killed

    @property
    def mb(self):
        return self.rss_kb / 1024.0


_PAGE_KB = os.sysconf('SC_PAGE_SIZE') // 1024


def session_procs(sid):
    """[(pid, rss kB)] of the processes in session sid (from /proc)."""
    out = []
    for name in os.listdir('/proc'):
        if not name.isdigit():
            continue
        try:
            with open(f'/proc/{name}/stat') as fh:
                st = fh.read()
        except OSError:
            continue
        fields = st[st.rfind(')') + 2:].split()
        if len(fields) > 21 and int(fields[3]) == sid:
            out.append((int(name), int(fields[21]) * _PAGE_KB))
    return out


def session_rss_kb(sid):
    """Sum of the resident sets of the processes in session sid, kB."""
    return sum(kb for _, kb in session_procs(sid))


def run_child(cmd, stdout_path=None, env=None, timeout=None, cwd=None, mem_limit=None):
    """Run cmd in its own session; wall time fork->reap, peak RSS from /usr/bin/time.

    The peak is GNU time's %M (ru_maxrss of its child, from wait4), not the rusage of
    a child forked from this Python process: Linux carries the forking process's
    high-water RSS through fork/vfork and exec into the child's ru_maxrss, so a child
    of a Python holding 400 MB reports >= 400 MB even for /bin/true.  /usr/bin/time
    is small (~1 MB), so what it reports is the command's own peak.  Without
    /usr/bin/time the wait4 figure is used (an upper bound).

    On timeout the session gets SIGTERM, then SIGKILL 5 s later; the Run says timed_out.
    mem_limit (bytes): a watchdog sums the resident sets of the session's processes
    every 0.25 s and kills the session when the sum passes the limit (mem_killed), so
    that a run too large for the machine fails instead of swapping or calling the OOM
    killer.  (An address-space rlimit would be simpler, but OpenBLAS then spins in
    blas_memory_alloc instead of failing.)"""
    out = open(stdout_path, 'w') if stdout_path else subprocess.DEVNULL
    err = tempfile.TemporaryFile(mode='w+')
    tfile = None
    if os.access(GNU_TIME, os.X_OK):
        fd, tfile = tempfile.mkstemp(prefix='frond-time-')
        os.close(fd)
        cmd = [GNU_TIME, '-f', '%e %M', '-o', tfile] + list(cmd)
    timed_out, mem_killed, done = threading.Event(), threading.Event(), threading.Event()
    sampled = [0]
    try:
        t0 = time.perf_counter()
        proc = subprocess.Popen(cmd, stdout=out, stderr=err, env=env, cwd=cwd,
                                start_new_session=True)

        def kill():
            # everything in the session but /usr/bin/time itself, so that it still
            # reports the peak of what it ran; then the whole session
            for sig, pause in ((signal.SIGTERM, 5.0), (signal.SIGKILL, 5.0)):
                for pid, _ in session_procs(proc.pid):
                    if pid != proc.pid or not tfile:
                        try:
                            os.kill(pid, sig)
                        except ProcessLookupError:
                            pass
                if done.wait(pause):
                    return
            try:
                os.killpg(proc.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass

        def expire():
            timed_out.set()
            kill()

        def watch():
            while not done.wait(0.25):
                kb = session_rss_kb(proc.pid)
                sampled[0] = max(sampled[0], kb)
                if mem_limit and kb * 1024 > mem_limit:
                    mem_killed.set()
                    kill()
                    return

        timer = threading.Timer(timeout, expire) if timeout else None
        if timer:
            timer.daemon = True
            timer.start()
        watcher = threading.Thread(target=watch, daemon=True)
        watcher.start()
        _, status, usage = os.wait4(proc.pid, 0)
        wall = time.perf_counter() - t0
        done.set()
        if timer:
            timer.cancel()
        proc.returncode = os.waitstatus_to_exitcode(status)
        # the session may outlive its leader (an MPI rank): make sure nothing is left
        try:
            os.killpg(proc.pid, signal.SIGKILL)
        except (ProcessLookupError, PermissionError):
            pass
    finally:
        if stdout_path:
            out.close()
    err.seek(0)
    text = err.read()
    err.close()
    rss_kb = usage.ru_maxrss
    if tfile:
        try:
            with open(tfile) as fh:
                last = fh.read().strip().splitlines()[-1].split()
            rss_kb = int(last[1])
        except (OSError, IndexError, ValueError):
            pass
        os.remove(tfile)
    return Run(wall, rss_kb, proc.returncode, text, timed_out.is_set(),
               mem_killed.is_set(), sampled[0])


def child_env(base=None, threads=None):
    """The environment for a timed child: BLAS thread variables removed (all cores), or
    all set to `threads`."""
    env = dict(os.environ if base is None else base)
    for var in THREAD_VARS:
        env.pop(var, None)
    if threads:
        for var in THREAD_VARS:
            env[var] = str(threads)
    return env


def frond_program(path):
    """(program, env, note): the real binary behind an uninstalled build's libtool
    wrapper, with LD_LIBRARY_PATH set, so that no shell start-up is timed."""
    import rbf_vs_scipy  # bench/rbf_vs_scipy.py; imported here so peers do not load it
    path = os.path.abspath(path)
    if not os.access(path, os.X_OK):
        sys.exit(f'frond not found at {path} (build it, or pass --frond)')
    program, env, wrapper = rbf_vs_scipy.resolve_libtool(path)
    note = (f'frond is run as {shown(program)} with LD_LIBRARY_PATH set, not through the '
            f'libtool wrapper {shown(wrapper)}' if wrapper else f'frond: {shown(program)}')
    return program, env, note


def default_frond():
    return os.environ.get('FROND', os.path.join(ROOT, '_build', 'cli', 'frond'))


def shown(path):
    rel = os.path.relpath(os.path.abspath(path), ROOT)
    return path if rel.startswith('..') else rel


_FLOAT = r'([0-9.eE+-]+|nan|inf)'


def parse_verbose(stderr):
    """frond interp -v: fit s, analysis s, factorization s, iterations, entries, fill."""
    out = {}
    for key, pat in (('fit', r'fit ' + _FLOAT + ' s'),
                     ('analysis', r'analysis ' + _FLOAT + ' s'),
                     ('factorization', r'factorization ' + _FLOAT + ' s'),
                     ('iterations', r'(\d+) iterations'),
                     ('entries', r'matrix (\d+) entries'),
                     ('factor_entries', r'factor (\d+) entries'),
                     ('fill', r'\(fill ' + _FLOAT + r'\)'),
                     ('rcond', r'rcond ' + _FLOAT),
                     ('residual', r'relative residual ' + _FLOAT)):
        m = re.search(pat, stderr)
        if m:
            out[key] = float(m.group(1)) if key not in ('iterations', 'entries',
                                                        'factor_entries') else int(m.group(1))
    m = re.search(r'solver \w+: ([^;]*)', stderr)
    if m:
        out['solver'] = m.group(1).strip()
    out['warnings'] = [ln for ln in stderr.splitlines() if 'warning' in ln]
    return out


def out_of_memory(run):
    return run.mem_killed or (not run.ok and not run.timed_out and
            re.search(r'MemoryError|[Nn]ot enough memory|out of memory|cannot allocate|'
                      r'std::bad_alloc|Unable to allocate|malloc', run.stderr) is not None)


def last_error(stderr, n=3):
    lines = [ln for ln in stderr.strip().splitlines() if ln.strip()]
    return ' / '.join(lines[-n:])[:300]


# ---------------------------------------------------------------- report

def cpu_model():
    try:
        with open('/proc/cpuinfo') as fh:
            for line in fh:
                if line.startswith('model name'):
                    return line.split(':', 1)[1].strip()
    except OSError:
        pass
    return 'unknown CPU'


def machine_line():
    try:
        nproc = len(os.sched_getaffinity(0))
    except AttributeError:
        nproc = os.cpu_count()
    try:
        with open('/proc/meminfo') as fh:
            mem = int(fh.readline().split()[1]) / 2 ** 20
        mem = f', {mem:.0f} GiB RAM'
    except (OSError, ValueError, IndexError):
        mem = ''
    date = datetime.datetime.now().astimezone().strftime('%Y-%m-%d %H:%M %Z')
    return f'{cpu_model()}, nproc {nproc}{mem}; {date}'


def versions_line():
    import platform
    import scipy
    return (f'python {platform.python_version()}, numpy {np.__version__}, '
            f'scipy {scipy.__version__}')


def command_line(script):
    """The command that reproduces this run, as typed from the source tree."""
    import shlex
    return ' '.join(['/usr/bin/python3', shown(script)] + [shlex.quote(a) for a in sys.argv[1:]])


def replace_section(path, name, text):
    """Put text between <!-- NAME begin --> and <!-- NAME end --> in path (markers
    appended at the end when absent; the file is created when missing)."""
    begin, end = f'<!-- {name} begin -->', f'<!-- {name} end -->'
    try:
        with open(path) as fh:
            old = fh.read()
    except FileNotFoundError:
        old = ''
    block = f'{begin}\n{text.rstrip()}\n{end}'
    i, j = old.find(begin), old.find(end)
    if i >= 0 and j > i:
        new = old[:i] + block + old[j + len(end):]
    else:
        new = old + ('\n' if old and not old.endswith('\n') else '') + \
            ('\n' if old else '') + block + '\n'
    with open(path, 'w') as fh:
        fh.write(new)


def md_table(header, rows, align=None):
    align = align or ['---:'] * len(header)
    out = ['| ' + ' | '.join(header) + ' |', '|' + '|'.join(align) + '|']
    out += ['| ' + ' | '.join(str(c) for c in r) + ' |' for r in rows]
    return out


def progress(msg):
    print(msg, file=sys.stderr, flush=True)


# ---------------------------------------------------------------- scipy: Wendland C2

def wendland_c2(r, c):
    """phi(r) = (1 - r/c)^4_+ (4 r/c + 1), vectorised, overwriting r (float64 array)."""
    t = np.divide(r, c, out=r)
    np.minimum(t, 1.0, out=t)
    s = 1.0 - t
    s *= s
    s *= s                      # (1 - t)^4
    t *= 4.0
    t += 1.0
    t *= s
    return t


def wendland_matrix(tree, c):
    """The n x n Wendland C2 matrix A_ij = phi(|x_i - x_j|), CSR, diagonal phi(0) = 1 set
    explicitly: sparse_distance_matrix may leave zero distances out (whether it does
    depends on the scipy version), so its diagonal entries are dropped and 1 added."""
    import scipy.sparse as sp
    n = tree.n
    coo = tree.sparse_distance_matrix(tree, c, output_type='coo_matrix')
    row, col, r = coo.row, coo.col, coo.data
    off = row != col
    row, col, r = row[off], col[off], r[off]
    vals = wendland_c2(np.ascontiguousarray(r, dtype=np.float64), c)
    diag = np.arange(n, dtype=row.dtype)
    a = sp.coo_matrix((np.concatenate([vals, np.ones(n)]),
                       (np.concatenate([row, diag]), np.concatenate([col, diag]))),
                      shape=(n, n)).tocsr()
    return a


def wendland_eval_matrix(qtree, tree, c):
    """B_kj = phi(|q_k - x_j|) as CSR (query tree against site tree).  A query that
    coincides with a site contributes phi(0) only if this scipy keeps zero distances
    (1.10 does); uniform random queries coincide with no site."""
    import scipy.sparse as sp
    coo = qtree.sparse_distance_matrix(tree, c, output_type='coo_matrix')
    vals = wendland_c2(np.ascontiguousarray(coo.data, dtype=np.float64), c)
    return sp.csr_matrix((vals, (coo.row, coo.col)), shape=(qtree.n, tree.n))


def sparse_solve(a, f, route, cg_maxiter=None):
    """Solve A x = f by one route; returns (x, info dict)."""
    import scipy.sparse.linalg as sla
    info = {}
    if route == 'cg':
        import inspect
        iters = [0]

        def count(_):
            iters[0] += 1
        kw = {'rtol': 1e-10} if 'rtol' in inspect.signature(sla.cg).parameters else {'tol': 1e-10}
        maxiter = cg_maxiter or 10 * a.shape[0]
        x, flag = sla.cg(a, f, atol=0.0, maxiter=maxiter, callback=count, **kw)
        info.update(iterations=iters[0], converged=(flag == 0), maxiter=maxiter,
                    tol_keyword=list(kw)[0])
    elif route in ('splu-mmd', 'splu-colamd'):
        # SuperLU's defaults: partial pivoting (diag_pivot_thresh 1)
        spec = 'MMD_AT_PLUS_A' if route == 'splu-mmd' else 'COLAMD'
        lu = sla.splu(a.tocsc(), permc_spec=spec)
        x = lu.solve(f)
        info.update(permc_spec=spec, factor_entries=int(lu.L.nnz + lu.U.nnz))
    elif route == 'splu-mmd-sym':
        # SuperLU as its manual advises for a symmetric, diagonally dominant-ish (here
        # SPD) matrix: symmetric ordering of A^T + A, diagonal pivots preferred
        lu = sla.splu(a.tocsc(), permc_spec='MMD_AT_PLUS_A', diag_pivot_thresh=0.0,
                      options=dict(SymmetricMode=True))
        x = lu.solve(f)
        info.update(permc_spec='MMD_AT_PLUS_A, diag_pivot_thresh=0, SymmetricMode',
                    factor_entries=int(lu.L.nnz + lu.U.nnz))
    elif route == 'spsolve':
        x = sla.spsolve(a.tocsc(), f)
        info.update(permc_spec='COLAMD (spsolve default; SuperLU, no scikit-umfpack)')
    else:
        raise ValueError(route)
    return x, info


def peer_sparse(ns):
    """Time assembly, solve and evaluation of the Wendland system from loaded arrays."""
    from scipy.spatial import cKDTree
    data = np.load(ns.data)
    q = np.load(ns.query)
    xy, f = np.ascontiguousarray(data[:, :2]), np.ascontiguousarray(data[:, 2])
    base = rss_now()
    t0 = time.perf_counter()
    tree = cKDTree(xy)
    a = wendland_matrix(tree, ns.c)
    t1 = time.perf_counter()
    coef, info = sparse_solve(a, f, ns.route, ns.cg_maxiter)
    t2 = time.perf_counter()
    qtree = cKDTree(q)
    b = wendland_eval_matrix(qtree, tree, ns.c)
    vals = b @ coef
    t3 = time.perf_counter()
    res = float(np.linalg.norm(a @ coef - f) / np.linalg.norm(f))
    np.save(ns.out, vals)
    info.update(route=ns.route, assemble=t1 - t0, solve=t2 - t1, evaluate=t3 - t2,
                total=t3 - t0, residual=res, nnz=int(a.nnz), eval_nnz=int(b.nnz),
                baseline_mb=base)
    return info


def peer_dense(ns):
    """RBFInterpolator(sites, f, kernel='multiquadric', epsilon=1/c, degree=0): fit + eval."""
    from scipy.interpolate import RBFInterpolator
    data = np.load(ns.data)
    q = np.load(ns.query)
    xy, f = np.ascontiguousarray(data[:, :2]), np.ascontiguousarray(data[:, 2])
    base = rss_now()
    t0 = time.perf_counter()
    interp = RBFInterpolator(xy, f, kernel='multiquadric', epsilon=1.0 / ns.c, degree=0)
    t1 = time.perf_counter()
    vals = interp(q)
    t2 = time.perf_counter()
    np.save(ns.out, vals)
    return dict(route='RBFInterpolator', solve=t1 - t0, evaluate=t2 - t1, total=t2 - t0,
                baseline_mb=base)


def rss_now():
    """This process's resident set now, MB (what python, numpy, scipy and the data take
    before the timed part)."""
    try:
        with open('/proc/self/status') as fh:
            for line in fh:
                if line.startswith('VmRSS:'):
                    return int(line.split()[1]) / 1024.0
    except OSError:
        pass
    return float('nan')


def run_peer(kind, data_npy, query_npy, c, work, tag, timeout, route=None, cg_maxiter=None,
             env=None, mem_limit=None):
    """Run this file as a peer process; returns (Run, info dict or None, values or None)."""
    out = os.path.join(work, f'peer-{tag}.npy')
    js = os.path.join(work, f'peer-{tag}.json')
    for p in (out, js):
        if os.path.exists(p):
            os.remove(p)
    cmd = [sys.executable, os.path.abspath(__file__), '--peer', kind, '--data', data_npy,
           '--query', query_npy, '--c', '%.17g' % c, '--out', out, '--json', js]
    if route:
        cmd += ['--route', route]
    if cg_maxiter:
        cmd += ['--cg-maxiter', str(cg_maxiter)]
    run = run_child(cmd, env=env if env is not None else child_env(), timeout=timeout,
                    mem_limit=mem_limit)
    info = vals = None
    if run.ok and os.path.exists(js):
        with open(js) as fh:
            info = json.load(fh)
        vals = np.load(out)
    return run, info, vals


def peer_main(argv=None):
    ap = argparse.ArgumentParser(description='benchlib peer: one scipy solve, timed in-process')
    ap.add_argument('--peer', choices=('sparse', 'dense'), required=True)
    ap.add_argument('--route', choices=SPARSE_ROUTES, default='splu-mmd')
    ap.add_argument('--data', required=True, help='.npy of rows x y f')
    ap.add_argument('--query', required=True, help='.npy of rows x y')
    ap.add_argument('--c', type=float, required=True, help='support radius / MQ c')
    ap.add_argument('--cg-maxiter', type=int, default=None)
    ap.add_argument('--out', required=True, help='.npy for the values at the queries')
    ap.add_argument('--json', required=True, help='file for the timings')
    ns = ap.parse_args(argv)
    info = peer_sparse(ns) if ns.peer == 'sparse' else peer_dense(ns)
    with open(ns.json, 'w') as fh:
        json.dump(info, fh)
    return 0


if __name__ == '__main__':
    sys.exit(peer_main())
