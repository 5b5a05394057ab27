# SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers
"""frond.Interpolator (every scheme, through frond_interp) and frond.RBF (the
global RBF, through frond_rbf)."""

import collections
import ctypes
import weakref

import numpy as np

from . import _arrays, _errors, _lib

L = _lib.lib

Mesh = collections.namedtuple("Mesh", ["vertices", "triangles"])
Mesh.__doc__ = """A triangulation.

Attributes
----------
vertices : ndarray, shape (n, 2)
    The vertices (the sites), float64.
triangles : ndarray, shape (t, 3)
    Vertex indices of each triangle, counter-clockwise, int64.
"""


def schemes():
    """The names of the interpolation schemes this libfrond provides.

    Returns
    -------
    list of str
        In registry order, e.g. ``['rbf', 'ct-rbf-local', ...]``.
    """
    out = []
    i = 0
    while True:
        s = L.frond_scheme_at(i)
        if not s:
            return out
        out.append(_lib.text(L.frond_scheme_name(s)))
        i += 1


def kernels():
    """The names of the RBF kernels this libfrond provides.

    Returns
    -------
    list of str
        E.g. ``['mq', 'imq', 'gaussian', 'tps', ...]``.
    """
    out = []
    i = 0
    while L.frond_kernel_at(i):
        out.append(_lib.name_of(L.frond_kernel_at(i)))
        i += 1
    return out


def solvers():
    """The names of the linear solvers built into this libfrond.

    Returns
    -------
    list of str
        E.g. ``['lu', 'ldlt', 'cholesky', 'tsvd', 'cholmod', ...]``.
    """
    out = []
    i = 0
    while L.frond_solver_at(i):
        out.append(_lib.name_of(L.frond_solver_at(i)))
        i += 1
    return out


def mesh_arrays(mesh):
    """Copies of a frond_mesh's vertices and triangles."""
    n = L.frond_mesh_npoints(mesh)
    t = L.frond_mesh_ntriangles(mesh)
    return Mesh(_arrays.copy_doubles(L.frond_mesh_xy(mesh), 2 * n, (n, 2)),
                _arrays.copy_indices(L.frond_mesh_triangles(mesh), 3 * t, (t, 3)))


def _settings_options(kernel, shape, c, degree, solver, options):
    """The RBF settings and options of a constructor, as (key, text) pairs in
    the order frond interp sets them."""
    if shape is not None and c is not None:
        raise ValueError("give shape or c, not both (a number as shape is a fixed c)")
    pairs = []
    if kernel is not None:
        pairs.append(("kernel", _arrays.option_text("kernel", kernel)))
    if shape is not None:
        pairs.append(("shape", _arrays.option_text("shape", shape)))
    if c is not None:
        pairs.append(("c", _arrays.option_text("c", float(c))))
    if solver is not None:
        pairs.append(("solver", _arrays.option_text("solver", solver)))
    if degree is not None:
        if isinstance(degree, (bool, np.bool_)) or not isinstance(degree, (int, np.integer)):
            raise TypeError("degree must be an integer, got %r" % (degree,))
        pairs.append(("degree", str(int(degree))))
    for key, value in options.items():
        pairs.append((key, _arrays.option_text(key, value)))
    return pairs


class _Handles:
    """C objects of one Python object, destroyed in reverse order of creation
    (later interpolators may use the first one's triangulation)."""

    def __init__(self, destroy):
        self.items = []
        self.destroy = destroy

    def close(self):
        while self.items:
            h = self.items.pop()
            self.destroy(ctypes.byref(h))


class Interpolator:
    """Scattered-data interpolation in the plane by any of frond's schemes.

    Shaped like scipy.interpolate's interpolators: fit on construction, then
    call with the query points.  Values of shape (n, k) give k interpolants on
    the same sites (the triangulated schemes share one triangulation).

    Parameters
    ----------
    points : array_like, shape (n, 2)
        The sites.
    values : array_like, shape (n,) or (n, k)
        The values at the sites, one column per value set.
    scheme : str, optional
        ``'ct-rbf-local'`` (default: Clough-Tocher with gradients from local
        RBFs), ``'ct-rbf-global'``, ``'ct-nielson'`` (scipy's
        CloughTocher2DInterpolator's gradients), ``'ct-lsq'``, ``'linear'``
        or ``'rbf'`` (the global RBF); :func:`frond.schemes` lists them.
    kernel : str, optional
        RBF kernel of the schemes that fit RBFs (``'mq'`` by default; see
        :func:`frond.kernels`).  The other schemes refuse it.
    shape : str or float, optional
        How c is chosen: ``'rippa'`` (default), ``'franke'``, ``'hardy'``,
        ``'density'``, ``'auto'``, or a number (a fixed c).
    c : float, optional
        A fixed shape parameter (the same as a number as ``shape``).
    degree : int, optional
        Polynomial augmentation degree, -1..6 (default: the kernel's minimum).
    solver : str, optional
        Linear solver (``'auto'`` by default: ldlt where tsvd would truncate nothing, else tsvd; see :func:`frond.solvers`).
    extrapolate : bool, optional
        Outside the convex hull of the sites, evaluate a local RBF (the
        global one for ct-rbf-global) instead of giving NaN.  The rbf
        scheme always extrapolates.
    gradients : array_like, shape (n, 2) or (n, k, 2), optional
        The gradients (df/dx, df/dy) at the sites, for the scheme
        ``'ct-user'`` (which needs them; the others refuse them).
    **options
        frond's key=value options (those of ``frond interp --option``), e.g.
        ``threads=1`` or ``**{"local.neighbors": 20}``.  Numbers and booleans
        are converted to frond's text.

    Raises
    ------
    ValueError
        Bad input: wrong shapes, non-finite numbers, coincident or collinear
        sites, too few sites, an unknown scheme, kernel or option, an option
        the scheme does not read (frond's message).
    RuntimeError
        A numerical failure (a singular system...).

    Warns
    -----
    FrondWarning
        The fit is usable but, e.g., ill-conditioned.

    Notes
    -----
    The C calls release the GIL (ctypes does for every call into libfrond),
    so several Python threads may fit and evaluate at once; a fitted
    interpolator may be called from several threads at the same time.
    frond's own OpenMP threads are set per object with ``threads=N``.

    Examples
    --------
    >>> import numpy as np, frond
    >>> rng = np.random.default_rng(0)
    >>> xy = rng.random((200, 2))
    >>> f = np.sin(3 * xy[:, 0]) * xy[:, 1]
    >>> it = frond.Interpolator(xy, f, scheme="ct-nielson")
    >>> v, g = it([[0.5, 0.5]], gradient=True)
    >>> v.shape, g.shape
    ((1,), (1, 2))
    """

    def __init__(self, points, values, scheme="ct-rbf-local", kernel=None, shape=None, c=None,
                 degree=None, solver=None, extrapolate=False, gradients=None, **options):
        xy = _arrays.sites(points)
        n = xy.shape[0]
        vals, k = _arrays.value_columns(values, n)
        if not isinstance(scheme, str):
            raise TypeError("scheme must be a str, got %s" % type(scheme).__name__)
        sch = L.frond_scheme_by_name(scheme.encode())
        if not sch:
            raise _errors.FrondValueError(
                "unknown scheme '%s' (valid: %s)" % (scheme, ", ".join(schemes())),
                _errors.ERR_UNKNOWN_NAME)
        pairs = _settings_options(kernel, shape, c, degree, solver, options)
        if extrapolate:
            pairs.append(("extrapolate", "1"))
        user = scheme == "ct-user"
        if user != (gradients is not None):
            raise ValueError("gradients are for the scheme ct-user, which needs them" if user
                             else "gradients are for the scheme ct-user, not %s" % scheme)
        if user:
            grads = _arrays.float_array(gradients, "gradients")
            want = (n, 2) if k is None else (n, k, 2)
            if grads.shape != want:
                raise ValueError("gradients must have shape %s, got %s" % (want, grads.shape))
        self._scheme = _lib.text(L.frond_scheme_name(sch))
        self._triangulated = bool(L.frond_scheme_is_triangulated(sch))
        self._n = n
        self._k = k
        self._handles = _Handles(L.frond_interp_destroy)
        self._finalizer = weakref.finalize(self, self._handles.close)
        ncols = 1 if k is None else k
        pts = None
        try:
            for j in range(ncols):
                it = ctypes.c_void_p()
                err = _errors.new_error()
                _errors.check(L.frond_interp_create(ctypes.byref(it), sch, err),
                              _errors.error_message(err))
                self._handles.items.append(it)
                for key, text in pairs:
                    st = L.frond_interp_set_option(it, key.encode(), text.encode())
                    if st < 0:
                        _errors.check(st, self._message(it))
                if user:
                    # copied by the fit below: gj only has to live until then
                    gj = grads if k is None else np.ascontiguousarray(grads[:, j, :])
                    _errors.check(L.frond_interp_set_gradients(it, _lib.dptr(gj), None),
                                  self._message(it))
                column = vals if k is None else np.ascontiguousarray(vals[:, j])
                if j == 0 or not self._triangulated:
                    if pts is not None:
                        _arrays.destroy_points(pts)
                        pts = None
                    pts = _arrays.make_points(xy, column)
                    st = L.frond_interp_fit(it, pts)
                else:
                    # the first fit's triangulation, shared (it outlives this one)
                    st = L.frond_interp_fit_mesh(it, L.frond_interp_mesh(self._handles.items[0]),
                                                 _lib.dptr(column))
                _errors.check(st, self._message(it), stacklevel=3)
        except BaseException:
            self._finalizer()
            raise
        finally:
            if pts is not None:
                _arrays.destroy_points(pts)

    def _live(self):
        if not self._handles.items:
            raise _errors.FrondRuntimeError("the interpolator was closed", _errors.ERR_STATE)

    @staticmethod
    def _message(it):
        return _lib.text(L.frond_interp_last_message(it))

    def __call__(self, *xi, gradient=False):
        """Evaluate the interpolant.

        Parameters
        ----------
        xi : array_like, shape (..., 2), or a tuple (x, y), or x, y
            Query points: an array whose last axis holds x and y, or
            coordinates as two arrays that broadcast together.
        gradient : bool, optional
            Also return the gradients (df/dx, df/dy).

        Returns
        -------
        values : ndarray
            Shape ``S`` for 1-D values, ``S + (k,)`` for k value columns, where
            ``S`` is the query shape (xi.shape[:-1], or the broadcast shape of
            x and y).  NaN outside the convex hull of the sites for the
            triangulated schemes unless ``extrapolate`` was set.
        gradients : ndarray
            With ``gradient=True``: shape ``S + (2,)`` or ``S + (k, 2)``.

        Warns
        -----
        FrondWarning
            Queries so far from the sites that rounding swamps the value
            (given as NaN).
        """
        self._live()
        q, shape = _arrays.queries(xi)
        m = q.shape[0]
        ncols = 1 if self._k is None else self._k
        if self._k is None:
            val = np.empty(m, dtype=np.float64)
            grad = np.empty((m, 2), dtype=np.float64) if gradient else None
            st = L.frond_interp_eval(self._handles.items[0], m, _lib.dptr(q), _lib.dptr(val),
                                     _lib.dptr(grad))
            self._eval_status(st, self._handles.items[0])
        else:
            val = np.empty((m, ncols), dtype=np.float64)
            grad = np.empty((m, ncols, 2), dtype=np.float64) if gradient else None
            vj = np.empty(m, dtype=np.float64)
            gj = np.empty((m, 2), dtype=np.float64) if gradient else None
            for j, it in enumerate(self._handles.items):
                st = L.frond_interp_eval(it, m, _lib.dptr(q), _lib.dptr(vj), _lib.dptr(gj))
                self._eval_status(st, it)
                val[:, j] = vj
                if gradient:
                    grad[:, j, :] = gj
        tail = () if self._k is None else (ncols,)
        val = val.reshape(shape + tail)
        if gradient:
            return val, grad.reshape(shape + tail + (2,))
        return val

    def _eval_status(self, st, it):
        if st == 0:
            return
        msg = self._message(it) if st < 0 else ""
        _errors.check(st, msg and "evaluation: " + msg, stacklevel=4)

    @property
    def scheme(self):
        """str: The scheme's name."""
        return self._scheme

    @property
    def c(self):
        """float or ndarray: The shape parameter used (one per value column for
        (n, k) values); NaN where none applies (kernels without c, the
        nielson, lsq and linear schemes, ct-rbf-local with a c per patch)."""
        self._live()
        cs = np.array([L.frond_interp_c(it) for it in self._handles.items])
        return float(cs[0]) if self._k is None else cs

    @property
    def mesh(self):
        """Mesh or None: The triangulation (vertices (n, 2), triangles (t, 3)),
        a copy; None for the meshless rbf scheme."""
        self._live()
        m = L.frond_interp_mesh(self._handles.items[0])
        return mesh_arrays(m) if m else None

    @property
    def kernel(self):
        """str or None: The RBF kernel of the schemes that fit RBFs (None for the
        others)."""
        if self._scheme not in ("rbf", "ct-rbf-local", "ct-rbf-global"):
            return None
        self._live()
        s = L.frond_interp_settings(self._handles.items[0])
        return _lib.name_of(L.frond_rbf_settings_kernel(s))

    @property
    def degree(self):
        """int or None: The polynomial degree of the RBFs (None for schemes
        without)."""
        if self.kernel is None:
            return None
        return int(L.frond_rbf_settings_degree(L.frond_interp_settings(self._handles.items[0])))

    @property
    def n(self):
        """int: The number of sites."""
        return self._n

    def close(self):
        """Free the C objects now (they are freed with the object otherwise)."""
        self._finalizer()

    def __repr__(self):
        k = "" if self._k is None else ", %d value columns" % self._k
        return "<frond.Interpolator %s, %d sites%s>" % (self._scheme, self._n, k)


class RBF:
    """The global radial-basis-function interpolant (frond_rbf).

    ``s(x) = sum_j a_j phi(|x - x_j|; c) + polynomial of degree <= degree``,
    fitted in a normalized frame so that the result does not depend on units.
    Several value columns share one factorization.

    Parameters
    ----------
    points : array_like, shape (n, 2)
        The sites.
    values : array_like, shape (n,) or (n, k)
        The values, one column per value set.
    kernel : str, optional
        ``'mq'`` (default), ``'imq'``, ``'gaussian'``, ``'tps'``, ``'phs3'``,
        ``'phs5'``, ``'phs7'``, ``'wendland-c2'``, ``'wendland-c4'``,
        ``'wendland-c6'``.
    shape : str or float, optional
        How c is chosen (``'auto'``, the default: Rippa's leave-one-out for
        dense systems; ``'rippa'``, ``'franke'``, ``'hardy'``, ``'density'``),
        or a number: a fixed c.
    c : float, optional
        A fixed c (the same as a number as ``shape``).
    degree : int, optional
        Polynomial degree -1..6 (default: the kernel's minimum).
    solver : str, optional
        ``'auto'`` (default), ``'tsvd'``, ``'lu'``, ``'ldlt'``, ``'cholesky'``, and the
        sparse back ends built in (:func:`frond.solvers`).
    **options
        frond's RBF options: ``tsvd.tol``, ``rcond.warn``, ``rippa.norm``,
        ``rippa.cmin``, ``rippa.cmax``, ``rippa.scan``, ``density.sites``,
        ``threads``, the solver options.

    Raises
    ------
    ValueError, RuntimeError
        As :class:`Interpolator`.

    Notes
    -----
    The peer of ``scipy.interpolate.RBFInterpolator``; with ``kernel='tps'``
    and ``degree=1`` both fit the same interpolant.  scipy's multiquadric
    ``-sqrt(1 + (eps r)^2)`` is frond's MQ ``sqrt(c^2 + r^2)`` with
    ``c = 1/eps`` up to a factor and sign that the coefficients absorb.

    Examples
    --------
    >>> import numpy as np, frond
    >>> xy = np.random.default_rng(1).random((100, 2))
    >>> r = frond.RBF(xy, np.exp(xy[:, 0]), kernel="mq", shape=0.3)
    >>> v, lap = r([[0.5, 0.5]], laplacian=True)
    """

    def __init__(self, points, values, kernel="mq", shape=None, c=None, degree=None, solver=None,
                 **options):
        xy = _arrays.sites(points)
        n = xy.shape[0]
        vals, k = _arrays.value_columns(values, n)
        pairs = _settings_options(kernel, shape, c, degree, solver, options)
        self._n = n
        self._k = k
        self._handles = _Handles(L.frond_rbf_destroy)
        self._finalizer = weakref.finalize(self, self._handles.close)
        h = ctypes.c_void_p()
        err = _errors.new_error()
        _errors.check(L.frond_rbf_create(ctypes.byref(h), None, err), _errors.error_message(err))
        self._handles.items.append(h)
        self._h = h
        try:
            for key, text in pairs:
                st = L.frond_rbf_set_option(h, key.encode(), text.encode())
                if st < 0:
                    _errors.check(st, self._message())
            # column-major: value set s of site i at s * n + i
            colmajor = vals if k is None else np.ascontiguousarray(vals.T)
            st = L.frond_rbf_fit(h, n, _lib.dptr(xy), 1 if k is None else k,
                                 _lib.dptr(colmajor))
            _errors.check(st, self._message(), stacklevel=3)
        except BaseException:
            self._finalizer()
            raise

    def _message(self):
        return _lib.text(L.frond_rbf_last_message(self._h))

    def _live(self):
        if not self._handles.items:
            raise _errors.FrondRuntimeError("the interpolator was closed", _errors.ERR_STATE)

    def __call__(self, *xi, gradient=False, laplacian=False):
        """Evaluate the interpolant.

        Parameters
        ----------
        xi : array_like, shape (..., 2), or a tuple (x, y), or x, y
            Query points.
        gradient : bool, optional
            Also return the gradients (df/dx, df/dy).
        laplacian : bool, optional
            Also return the Laplacians.

        Returns
        -------
        values : ndarray
            Shape ``S`` (1-D values) or ``S + (k,)``, ``S`` the query shape.
        gradients : ndarray
            With ``gradient=True``: ``S + (2,)`` or ``S + (k, 2)``.
        laplacians : ndarray
            With ``laplacian=True``: the shape of values.  A tuple (values,
            gradients, laplacians) is returned in this order, without the
            parts not asked for.
        """
        self._live()
        q, shape = _arrays.queries(xi)
        m = q.shape[0]
        ncols = 1 if self._k is None else self._k
        val = np.empty((ncols, m), dtype=np.float64)
        grad = np.empty((ncols, m, 2), dtype=np.float64) if gradient else None
        lap = np.empty((ncols, m), dtype=np.float64) if laplacian else None
        st = L.frond_rbf_eval(self._h, m, _lib.dptr(q), _lib.dptr(val), _lib.dptr(grad),
                              _lib.dptr(lap))
        if st != 0:
            msg = self._message() if st < 0 else ""
            _errors.check(st, msg and "evaluation: " + msg)
        if self._k is None:
            out = [val.reshape(shape)]
            if gradient:
                out.append(grad.reshape(shape + (2,)))
            if laplacian:
                out.append(lap.reshape(shape))
        else:
            out = [np.ascontiguousarray(val.T).reshape(shape + (ncols,))]
            if gradient:
                out.append(np.ascontiguousarray(grad.transpose(1, 0, 2)).reshape(
                    shape + (ncols, 2)))
            if laplacian:
                out.append(np.ascontiguousarray(lap.T).reshape(shape + (ncols,)))
        return out[0] if len(out) == 1 else tuple(out)

    def loo_errors(self):
        """Leave-one-out errors ``f_k - s^(k)(x_k)`` (Rippa's formula).

        Returns
        -------
        ndarray
            Shape (n,) or (n, k).
        """
        self._live()
        ncols = 1 if self._k is None else self._k
        e = np.empty((ncols, self._n), dtype=np.float64)
        st = L.frond_rbf_loo_errors(self._h, _lib.dptr(e))
        _errors.check(st, self._message())
        return e[0] if self._k is None else np.ascontiguousarray(e.T)

    @property
    def c(self):
        """float: The shape parameter used (NaN for kernels without one)."""
        self._live()
        return float(L.frond_rbf_c(self._h))

    @property
    def degree(self):
        """int: The polynomial degree used."""
        self._live()
        return int(L.frond_rbf_degree(self._h))

    @property
    def kernel(self):
        """str: The kernel's name."""
        self._live()
        return _lib.name_of(L.frond_rbf_kernel(self._h))

    @property
    def rank(self):
        """int: The numerical rank of the system (below its order when the
        truncated solver dropped directions)."""
        self._live()
        return int(L.frond_rbf_rank(self._h))

    @property
    def rcond(self):
        """float: The reciprocal condition estimate of the system."""
        self._live()
        return float(L.frond_rbf_rcond(self._h))

    @property
    def shape_cost(self):
        """float: Rippa's leave-one-out cost at c (NaN for other strategies)."""
        self._live()
        r = L.frond_rbf_shape_result(self._h)
        return float(r.contents.cost) if r else float("nan")

    @property
    def n(self):
        """int: The number of sites."""
        return self._n

    def close(self):
        """Free the C object now (it is freed with the object otherwise)."""
        self._finalizer()

    def __repr__(self):
        return "<frond.RBF %s, %d sites, c %g, degree %d>" % (self.kernel, self._n, self.c,
                                                             self.degree)
