# SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers
"""frond.shape, frond.compare and their helpers: the library calls behind
``frond shape`` and ``frond compare``, composed in Python."""

import ctypes
import time
import warnings

import numpy as np

from . import _arrays, _errors, _lib

SCHEME_BOUNDED = 1 << 5  # FROND_SCHEME_BOUNDED (lib/frond/interp.h)

L = _lib.lib

# ``frond shape --curve`` keeps this many samples of the cost curve
CURVE_CAPACITY = 4096


class _ShapeDesc(ctypes.Structure):
    """The leading fields of ``frond_shape`` (lib/frond/shape.h)."""

    _fields_ = [("name", ctypes.c_char_p), ("description", ctypes.c_char_p),
                ("needs_values", ctypes.c_int)]


class _KernelDesc(ctypes.Structure):
    """The leading fields of ``frond_kernel`` (lib/frond/kernel.h)."""

    _fields_ = [("name", ctypes.c_char_p), ("formula", ctypes.c_char_p),
                ("min_degree", ctypes.c_int), ("uses_c", ctypes.c_int)]


def _strategies():
    out = []
    i = 0
    while L.frond_shape_at(i):
        name = _lib.name_of(L.frond_shape_at(i))
        if name != "fixed":
            out.append(name)
        i += 1
    return out


class RbfSettings:
    """A ``frond_rbf_settings`` in an opaque buffer, set through the string layer."""

    def __init__(self):
        self.buf = (ctypes.c_double * (_lib.RBF_SETTINGS_BYTES // 8))()
        self.ptr = ctypes.cast(self.buf, ctypes.c_void_p)
        L.frond_rbf_settings_default(self.ptr)

    def set(self, key, value):
        err = _errors.new_error()
        st = L.frond_rbf_settings_set(self.ptr, key.encode(), value.encode(), err)
        if st < 0:
            _errors.check(st, _errors.error_message(err))

    @property
    def kernel(self):
        return L.frond_rbf_settings_kernel(self.ptr)


class ShapeResult(tuple):
    """What :func:`shape` returns: ``(c, curve)``, with more as attributes.

    Attributes
    ----------
    c : float
        The chosen shape parameter.
    curve : ndarray, shape (k, 2)
        Rippa's sampled cost curve, rows (c, cost) in increasing c (what
        ``frond shape --curve FILE`` writes); empty for the other strategies.
    cost : float
        Rippa's leave-one-out cost at c (NaN for other strategies).
    strategy : str
        The strategy that chose c (``auto`` names its pick).
    evaluations, tsvd_trials : int
        Rippa: cost evaluations made, and those solved by the truncated solver.
    at_bound : bool
        Rippa: the minimum lies at an end of the search interval.
    """

    def __new__(cls, c, curve, **attrs):
        self = super().__new__(cls, (c, curve))
        self.__dict__.update(attrs)
        return self

    c = property(lambda self: self[0], doc="float: The chosen shape parameter.")
    curve = property(lambda self: self[1], doc="ndarray (k, 2): Rippa's (c, cost) samples.")

    def __repr__(self):
        return "ShapeResult(c=%r, strategy=%r, cost=%r, curve=<%d samples>)" % (
            self.c, self.strategy, self.cost, len(self.curve))


def shape(points, values=None, strategy="rippa", kernel="mq", degree=None, solver=None,
          **options):
    """Choose the shape parameter c of an RBF kernel for the data (``frond shape``).

    Parameters
    ----------
    points : array_like, shape (n, 2)
        The sites.
    values : array_like, shape (n,) or (n, k), optional
        The values (needed by rippa; franke, hardy and density read only the
        sites).
    strategy : str, optional
        ``'rippa'`` (default: the c minimising the leave-one-out cost),
        ``'franke'``, ``'hardy'``, ``'density'``, ``'auto'``.
    kernel : str, optional
        The kernel whose c is chosen (rippa; default ``'mq'``).
    degree : int, optional
        Polynomial degree of rippa's fits (default: the kernel's minimum).
    solver : str, optional
        Solver of rippa's fits (default ``'auto'``).
    **options
        ``rippa.norm`` (1 or 2), ``rippa.cmin``, ``rippa.cmax``, ``rippa.scan``,
        ``density.sites``, ``tsvd.tol``: as ``frond interp --option``.

    Returns
    -------
    ShapeResult
        ``(c, curve)``; ``c`` is the number ``frond shape`` prints last, and
        ``curve`` an (k, 2) array of (c, cost) samples for rippa.

    Raises
    ------
    ValueError
        Unknown strategy, kernel or option, a kernel without c, too few or
        coincident sites, bad shapes.

    Warns
    -----
    FrondWarning
        The cost is smallest at an end of the search interval, or another
        warning of the fits.
    """
    xy = _arrays.sites(points)
    n = xy.shape[0]
    names = _strategies()
    s = L.frond_shape_by_name(strategy.encode()) if isinstance(strategy, str) else None
    if not s or strategy == "fixed":
        raise _errors.FrondValueError("unknown strategy '%s' (valid: %s)"
                                      % (strategy, ", ".join(names)), _errors.ERR_UNKNOWN_NAME)
    desc = ctypes.cast(s, ctypes.POINTER(_ShapeDesc)).contents
    settings = RbfSettings()
    settings.set("kernel", _arrays.option_text("kernel", kernel))
    if degree is not None:
        settings.set("degree", _arrays.option_text("degree", degree))
    if solver is not None:
        settings.set("solver", _arrays.option_text("solver", solver))
    for key, value in options.items():
        settings.set(key, _arrays.option_text(key, value))
    if desc.needs_values:
        k = ctypes.cast(settings.kernel, ctypes.POINTER(_KernelDesc)).contents
        if not k.uses_c:
            raise _errors.FrondValueError("kernel %s has no shape parameter to choose"
                                          % _lib.text(k.name), _errors.ERR_INVALID)
    nvalues = 0
    colmajor = None
    if values is not None:
        vals, kcols = _arrays.value_columns(values, n)
        nvalues = 1 if kcols is None else kcols
        colmajor = vals if kcols is None else np.ascontiguousarray(vals.T)
    elif desc.needs_values:
        raise ValueError("strategy %s needs values" % strategy)

    prob = _lib.ShapeProblem()
    L.frond_shape_problem_init(ctypes.byref(prob))
    prob.n = n
    prob.xy = _lib.dptr(xy)
    prob.nvalues = nvalues
    prob.values = _lib.dptr(colmajor)
    prob.rbf = settings.ptr
    curve = np.empty((2, CURVE_CAPACITY), dtype=np.float64)
    prob.curve_capacity = CURVE_CAPACITY
    prob.curve_c = _lib.dptr(curve[0])
    prob.curve_cost = _lib.dptr(curve[1])
    res = _lib.ShapeResult()
    err = _errors.new_error()
    st = L.frond_shape_choose(s, ctypes.byref(prob), ctypes.byref(res), err)
    used = _lib.name_of(res.used) if res.used else strategy
    if st < 0:
        _errors.check(st, _errors.error_message(err))
    used_needs = (ctypes.cast(res.used, ctypes.POINTER(_ShapeDesc)).contents.needs_values
                  if res.used else desc.needs_values)
    if used_needs and res.at_bound:
        warnings.warn(_errors.FrondWarning(
            "the cost is smallest at an end of the search interval (c = %g); widen it with "
            "rippa.cmin and rippa.cmax" % res.c, st if st > 0 else None), stacklevel=2)
    elif st > 0:
        _errors.check(st, _errors.error_message(err))
    length = min(res.curve_len, CURVE_CAPACITY)
    return ShapeResult(float(res.c), np.ascontiguousarray(curve[:, :length].T),
                       cost=float(res.cost), strategy=used, evaluations=int(res.evaluations),
                       tsvd_trials=int(res.tsvd_trials), at_bound=bool(res.at_bound))


# ---- compare ------------------------------------------------------------------------

# frond compare's rows for the rbf scheme, one per kernel (cli/cmd_compare.c)
COMPARE_RBF_KERNELS = ("mq", "tps", "phs3")
COMPARE_COLUMNS = ("scheme", "max error", "mean abs error", "SSE/SSM", "points tested",
                   "fit seconds", "eval seconds", "message")


def _compare_rows():
    """(row name, scheme name, kernel or None) for every row frond compare runs."""
    rows = []
    i = 0
    while L.frond_scheme_at(i):
        name = _lib.text(L.frond_scheme_name(L.frond_scheme_at(i)))
        i += 1
        if name == "ct-user":
            continue
        if name == "rbf":
            rows.extend(("%s %s" % (name, k), name, k) for k in COMPARE_RBF_KERNELS)
        else:
            rows.append((name, name, None))
    return rows


def _names_row(token, row):
    """Does a schemes token name the row, as frond compare --schemes reads it?"""
    _, sname, kernel = row
    if token == sname:
        return True
    if kernel is None:
        return False
    return any(token == sname + sep + kernel for sep in (" ", "-", ":"))


def _select_rows(schemes, rows):
    if isinstance(schemes, str):
        tokens = schemes.split(",")
    else:
        tokens = list(schemes)
    out = []
    for tok in tokens:
        if not isinstance(tok, str):
            raise TypeError("schemes: expected names, got %r" % (tok,))
        tok = tok.strip(" \t")
        if not tok:
            raise ValueError("schemes: empty scheme name")
        matched = [r for r in rows if _names_row(tok, r)]
        if not matched:
            if tok == "ct-user":
                raise ValueError("schemes: ct-user takes its gradients from the caller; "
                                 "compare cannot run it")
            valid = []
            for r in rows:
                if r[2] == COMPARE_RBF_KERNELS[0]:
                    valid.append(r[1])
                valid.append("%s-%s" % (r[1], r[2]) if r[2] else r[0])
            raise _errors.FrondValueError("schemes: unknown scheme '%s' (valid: %s)"
                                          % (tok, ", ".join(valid)), _errors.ERR_UNKNOWN_NAME)
        for r in matched:
            if r not in out:
                out.append(r)
    return out


def _seq_sum(a):
    """The left-to-right sum that a C loop makes (NumPy's sum is pairwise)."""
    return float(np.add.accumulate(a)[-1]) if a.size else 0.0


def _run_row(row, xy, f, q, t):
    """One row of frond compare: a dict of the row's numbers or a failure message."""
    name, sname, kernel = row
    sch = L.frond_scheme_by_name(sname.encode())
    it = ctypes.c_void_p()
    err = _errors.new_error()

    def failed(msg):
        return {"message": msg}

    st = L.frond_interp_create(ctypes.byref(it), sch, err)
    if st < 0:
        return failed(_errors.error_message(err) or _errors.strerror(st))
    pts = None
    loc = ctypes.c_void_p()
    try:
        if kernel is not None:
            st = L.frond_interp_set_option(it, b"kernel", kernel.encode())
            if st < 0:
                return failed(_lib.text(L.frond_interp_last_message(it)) or _errors.strerror(st))
        tri = bool(L.frond_scheme_is_triangulated(sch))
        bounded = not tri and bool(L.frond_scheme_flags(sch) & SCHEME_BOUNDED)
        pts = _arrays.make_points(xy, f)
        t0 = time.perf_counter()
        st = L.frond_interp_fit(it, pts)
        fit_s = time.perf_counter() - t0
        if st != 0:
            msg = _lib.text(L.frond_interp_last_message(it)) or _errors.strerror(st)
            if st < 0:
                return failed(msg)
            warnings.warn(_errors.FrondWarning("%s: %s" % (name, msg), st), stacklevel=3)
        m = q.shape[0]
        val = np.empty(m, dtype=np.float64)
        t0 = time.perf_counter()
        st = L.frond_interp_eval(it, m, _lib.dptr(q), _lib.dptr(val), None)
        eval_s = time.perf_counter() - t0
        if st < 0:
            msg = _lib.text(L.frond_interp_last_message(it)) or _errors.strerror(st)
            return failed("evaluation: " + msg)
        inside = np.ones(m, dtype=bool)
        if bounded:  # pu-rbf: the sites' bounding box
            lo, hi = xy.min(axis=0), xy.max(axis=0)
            inside = np.all((q >= lo) & (q <= hi), axis=1)
        if tri:
            st = L.frond_locator_create(ctypes.byref(loc), L.frond_interp_mesh(it), err)
            if st < 0:
                return failed("locating the test points: " +
                              (_errors.error_message(err) or _errors.strerror(st)))
            tris = np.empty(m, dtype=np.int64)
            st = L.frond_locate_many(loc, m, _lib.dptr(q), _lib.iptr(tris), None)
            if st < 0:
                return failed("locating the test points: " + _errors.strerror(st))
            inside = tris >= 0
    finally:
        L.frond_locator_destroy(ctypes.byref(loc))
        if pts is not None:
            _arrays.destroy_points(pts)
        L.frond_interp_destroy(ctypes.byref(it))
    vin = val[inside]
    bad = np.flatnonzero(~np.isfinite(vin))
    if bad.size:
        i = np.flatnonzero(inside)[bad[0]]
        return failed("non-finite value at (%.6g, %.6g)" % (q[i, 0], q[i, 1]))
    tin = t[inside]
    ntested = int(tin.size)
    if ntested == 0:
        return failed("no test point inside the region of the fitted sites")
    mean = 0.0
    for k, ti in enumerate(tin.tolist(), 1):  # the CLI's running mean, step for step
        mean += (ti - mean) / k
    e = np.abs(vin - tin)
    d = tin - mean
    sse = _seq_sum(e * e)
    ssm = _seq_sum(d * d)
    return {"message": "", "max error": float(e.max()), "mean abs error": _seq_sum(e) / ntested,
            "SSE/SSM": sse / ssm if ssm > 0 else float("nan"), "points tested": ntested,
            "fit seconds": fit_s, "eval seconds": eval_s}


def compare(points, values, queries, truth, schemes=None):
    """Every interpolation scheme on one data set: the table ``frond compare`` prints.

    Each row fits ``points``/``values`` with one scheme (rbf once per kernel
    mq, tps and phs3, with frond's defaults: c by Rippa, solver auto),
    evaluates at ``queries`` and measures the errors against ``truth``.
    Triangulated schemes are measured only at the queries inside the
    triangulation (the convex hull of the sites).

    Parameters
    ----------
    points : array_like, shape (n, 2)
        The fitted sites.
    values : array_like, shape (n,)
        Their values.
    queries : array_like, shape (m, 2)
        The test points.
    truth : array_like, shape (m,)
        The true values there.
    schemes : str or list of str, optional
        The rows to run, in that order (default: all): scheme names, ``'rbf'``
        for its three rows, or ``'rbf mq'`` / ``'rbf-mq'`` / ``'rbf:mq'`` for one.

    Returns
    -------
    dict of str to ndarray
        The table's columns, one entry per row: ``'scheme'`` (str),
        ``'max error'``, ``'mean abs error'``, ``'SSE/SSM'`` (the sum of squared
        errors over the sum of squared deviations of the truth from its mean),
        ``'points tested'`` (int), ``'fit seconds'``, ``'eval seconds'``, and
        ``'message'``: ``''`` for a row that ran, else why it failed (its
        numbers are then NaN and its count 0).

    Raises
    ------
    ValueError
        Bad shapes, an unknown scheme name.

    Notes
    -----
    The numbers are those of ``frond compare`` on the same split: to rerun
    ``frond compare DATA --holdout F --seed S``, pass
    ``holdout_split(points, values, F, S)``; for ``--function K``, the test
    function's values (:func:`test_function`) at the sites and on the 33x33
    grid of the unit square.  The times are of the calls in this process.
    """
    xy = _arrays.sites(points)
    f, k = _arrays.value_columns(values, xy.shape[0])
    if k is not None:
        raise ValueError("compare takes one value column, got shape %s" % (f.shape,))
    q = _arrays.sites(queries, "queries")
    t, kt = _arrays.value_columns(truth, q.shape[0], "truth")
    if kt is not None:
        raise ValueError("truth must have shape (%d,), got %s" % (q.shape[0], t.shape))
    rows = _compare_rows()
    if schemes is not None:
        rows = _select_rows(schemes, rows)
    results = [_run_row(r, xy, f, q, t) for r in rows]
    nan = float("nan")
    table = {"scheme": np.array([r[0] for r in rows], dtype=str)}
    for col in ("max error", "mean abs error", "SSE/SSM", "fit seconds", "eval seconds"):
        table[col] = np.array([res.get(col, nan) for res in results], dtype=np.float64)
    table["points tested"] = np.array([res.get("points tested", 0) for res in results],
                                      dtype=np.int64)
    table["message"] = np.array([res["message"] for res in results], dtype=str)
    return {c: table[c] for c in COMPARE_COLUMNS}


def _splitmix64(state):
    state = (state + 0x9E3779B97F4A7C15) & 0xFFFFFFFFFFFFFFFF
    z = state
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & 0xFFFFFFFFFFFFFFFF
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & 0xFFFFFFFFFFFFFFFF
    return state, z ^ (z >> 31)


def holdout_split(points, values, fraction=0.2, seed=1):
    """Split data as ``frond compare --holdout FRACTION --seed SEED`` does.

    Parameters
    ----------
    points : array_like, shape (n, 2)
    values : array_like, shape (n,)
    fraction : float, optional
        The share held out, in (0, 1); ``round(fraction * n)`` points, at least one.
    seed : int, optional
        The seed of the pseudo-random subset (>= 0), the same on every machine.

    Returns
    -------
    fit_points, fit_values, test_points, test_values : ndarray
        Both parts in their original order.
    """
    xy = _arrays.sites(points)
    f, k = _arrays.value_columns(values, xy.shape[0])
    if k is not None:
        raise ValueError("holdout_split takes one value column, got shape %s" % (f.shape,))
    if not (0 < fraction < 1):
        raise ValueError("fraction must be a number in (0, 1), got %r" % (fraction,))
    if int(seed) != seed or seed < 0:
        raise ValueError("seed must be an integer >= 0, got %r" % (seed,))
    n = xy.shape[0]
    h = max(int(np.floor(fraction * n + 0.5)), 1)
    if n - h < 3:
        raise ValueError("holding out %d of %d points leaves %d to fit; at least 3 are needed"
                         % (h, n, n - h))
    perm = list(range(n))
    held = np.zeros(n, dtype=bool)
    state = int(seed)
    for i in range(h):
        state, z = _splitmix64(state)
        u = (z >> 11) / 9007199254740992.0
        j = i + int(u * float(n - i))
        if j >= n:
            j = n - 1
        perm[i], perm[j] = perm[j], perm[i]
        held[perm[i]] = True
    return (np.ascontiguousarray(xy[~held]), np.ascontiguousarray(f[~held]),
            np.ascontiguousarray(xy[held]), np.ascontiguousarray(f[held]))


def test_function(k, x, y):
    """Renka and Brown's test function k (ACM TOMS 792) at (x, y).

    Parameters
    ----------
    k : int
        1..10: 1 Franke's exponential, 2 cliff, 3 saddle, 4 gentle, 5 steep,
        6 sphere, 7 trig, 8 synergistic Gaussian, 9 cloverleaf asymmetric
        peak/valley, 10 cosine peak.
    x, y : array_like
        Coordinates; they broadcast together.

    Returns
    -------
    ndarray
        The values, of the broadcast shape of x and y (a float for scalars).
    """
    if isinstance(k, (bool, np.bool_)) or not isinstance(k, (int, np.integer)) or not 1 <= k <= 10:
        raise ValueError("test function k must be an integer from 1 to 10, got %r" % (k,))
    x, y = np.broadcast_arrays(_arrays.float_array(x, "x"), _arrays.float_array(y, "y"))
    fn = L.frond_test_function
    out = np.array([fn(int(k), a, b) for a, b in zip(x.ravel().tolist(), y.ravel().tolist())],
                   dtype=np.float64).reshape(x.shape)
    return float(out) if out.ndim == 0 else out
