# SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers
"""frond.leaf (the leaf pipeline, frond_leaf) and frond.synth_leaf (synthetic
scans with a known truth, frond_synth_leaf)."""

import collections
import collections.abc
import ctypes
import os
import weakref

import numpy as np

from . import _arrays, _errors, _lib
from ._interp import mesh_arrays

L = _lib.lib

# point roles (lib/frond/leaf.h)
TESTED, NODE, OUTSIDE = 0, 1, 2

_REPORT_SCALARS = [name for name, _ in _lib.LeafReport._fields_
                   if name not in ("origin", "rotation", "scheme", "raw_values")]
_REPORT_INTS = {"boundary_points", "points_tested", "triangulation_points", "outside_points",
                "triangles", "points", "outliers_removed", "petiole_removed",
                "duplicates_removed", "isolated_removed"}
_REPORT_BOOLS = {"parametric", "flattening_refused"}


class LeafResult(collections.abc.Mapping):
    """The result of :func:`leaf`: the report and arrays as a read-only mapping.

    A leaf is fitted either as a height field w(u, v) over its least-squares
    plane, or (``parametric`` true: a leaf that curls, folds or turns steep,
    option ``surface``) as a parametric surface: the cleaned points flattened
    to parameters (s, t), and u(s, t), v(s, t), w(s, t) each fitted on one
    mesh over (s, t).  For a height field (s, t) = (u, v).

    Keys
    ----
    Report (``frond_leaf_report``, the figures of report.json):
        ``scaled_rms``, ``scaled_max`` (errors at the tested scan points over
        the range of their heights: the seed's Table 1; for a parametric fit
        distances along the surface's normal), ``rms``,
        ``max_error``, ``height_range``, ``noise_floor``, ``noise_rms``,
        ``surface_area``, ``projected_area`` (over the mesh; for a parametric
        fit the area of the mesh in (s, t)),
        ``surface_area_margin``, ``projected_area_margin`` (with the band
        between the outline and the blade's edge, ``margin_gap`` wide: the
        unbiased areas), ``distance_rms``, ``distance_robust``,
        ``noise_normal``, ``far_share`` (the tested points' distances to the
        surface, their robust RMS, the local-quadric noise floor they compare
        with, the share beyond 5 floors), ``fold_fraction``,
        ``steep_fraction`` (the share of points whose local normal lies over
        60 degrees from the plane's), ``edge``, ``c``, ``truth_rms``,
        ``truth_sigma``, ``truth_distance`` (the RMS distance of the true
        points to the surface), ``area_distortion``, ``area_distortion_p95``,
        ``angle_distortion``, ``angle_distortion_p95`` (the flattening's
        median and 95th percentile of |log(area ratio)| and of the singular
        value ratio less 1 over its triangles; 0 for a height field) (floats;
        NaN when not measured); ``boundary_points``, ``points_tested``,
        ``triangulation_points``, ``outside_points``, ``triangles``,
        ``points``, ``outliers_removed`` (``isolated_removed`` of them with
        no close neighbours), ``petiole_removed``, ``duplicates_removed``
        (ints); ``origin`` (3,), ``rotation`` (3, 3)
        (``uvw = rotation @ (xyz - origin)``); ``scheme`` (str);
        ``raw_values``, ``parametric`` (a parametric fit),
        ``flattening_refused`` (``surface='auto'`` found the leaf steep but
        its flattening distorted areas too much, and fitted a height field)
        (bools).
    Arrays (copies; plane frame u, v, w unless said otherwise):
        ``points_uvw`` (p, 3) the scan points kept after cleaning,
        ``points_fit`` (p,) the fitted height there (NaN outside the mesh;
        for a parametric fit the w of the point's nearest surface point),
        ``points_param`` (p, 2) each kept point's parameters (s, t) (its
        place on the flattened leaf; its (u, v) for a height field),
        ``points_nearest`` (p, 3) its nearest point on the surface (NaN where
        none was found), ``points_distance`` (p,) its signed distance to the
        surface along the normal there (+ on the normal's side: +w for a
        height field; NaN where no nearest point was found),
        ``points_role`` (p,) uint8 (``frond.leaf_roles``: 0 tested, 1 node,
        2 outside), ``points_source`` (p,) each kept point's index in the
        scan; ``tested`` (k, 3) the tested points; ``nodes`` (t, 3) the
        surface's points at the mesh's vertices (for a height field u, v and
        the node value); ``nodes_param`` (t, 2) the mesh's vertices, the
        nodes' (s, t) (their (u, v) for a height field), the boundary
        ones moved out by ``margin_gap`` to the blade's edge (smooth values);
        ``nodes_source`` (t,) the kept point each node was chosen at;
        ``mesh_triangles``
        (s, 3) its triangles (vertex indices); ``outline`` (o, 2) the outline
        polygon in (s, t) (the plane's (u, v) for a height field);
        ``removed`` (r, 3) the removed points (outliers, petiole) in scanner
        coordinates.

    Methods :meth:`write`, :meth:`display`, :meth:`surface_points` and
    :meth:`evaluate` use the fitted pipeline, which the object keeps.
    """

    def __init__(self, handle, finalizer):
        self._h = handle
        self._finalizer = finalizer
        r = L.frond_leaf_report_of(handle).contents
        d = {}
        for name in _REPORT_SCALARS:
            v = getattr(r, name)
            d[name] = (int(v) if name in _REPORT_INTS else bool(v) if name in _REPORT_BOOLS
                       else float(v))
        d["origin"] = np.array(r.origin[:], dtype=np.float64)
        d["rotation"] = np.array(r.rotation[:], dtype=np.float64).reshape(3, 3)
        d["scheme"] = _lib.text(r.scheme)
        d["raw_values"] = bool(r.raw_values)
        p = L.frond_leaf_npoints(handle)
        d["points_uvw"] = _arrays.copy_doubles(L.frond_leaf_points_uvw(handle), 3 * p, (p, 3))
        d["points_fit"] = _arrays.copy_doubles(L.frond_leaf_points_fit(handle), p, (p,))
        d["points_param"] = _arrays.copy_doubles(L.frond_leaf_points_param(handle), 2 * p, (p, 2))
        d["points_nearest"] = _arrays.copy_doubles(L.frond_leaf_points_nearest(handle), 3 * p,
                                                   (p, 3))
        d["points_distance"] = _arrays.copy_doubles(L.frond_leaf_points_distance(handle), p, (p,))
        role = L.frond_leaf_points_role(handle)
        d["points_role"] = (np.ctypeslib.as_array(role, shape=(p,)).copy() if p and role
                     else np.empty(0, dtype=np.uint8))
        d["points_source"] = _arrays.copy_indices(L.frond_leaf_points_source(handle), p, (p,))
        d["tested"] = np.ascontiguousarray(d["points_uvw"][d["points_role"] == TESTED])
        mesh = L.frond_leaf_mesh(handle)
        if mesh:
            m = mesh_arrays(mesh)
            nv = m.vertices.shape[0]
            # the surface's points at the mesh's vertices, whose (s, t) are nodes_param
            d["nodes"] = _arrays.copy_doubles(L.frond_leaf_node_points(handle), 3 * nv, (nv, 3))
            d["nodes_param"] = m.vertices
            d["nodes_source"] = _arrays.copy_indices(L.frond_leaf_node_sources(handle), nv, (nv,))
            d["mesh_triangles"] = m.triangles
        uv = _lib.c_double_p()
        no = L.frond_leaf_outline(handle, ctypes.byref(uv))
        d["outline"] = _arrays.copy_doubles(uv, 2 * no, (no, 2))
        nr = L.frond_leaf_nremoved(handle)
        d["removed"] = _arrays.copy_doubles(L.frond_leaf_removed_xyz(handle), 3 * nr, (nr, 3))
        self._d = d

    def __getitem__(self, key):
        return self._d[key]

    def __iter__(self):
        return iter(self._d)

    def __len__(self):
        return len(self._d)

    def __getattr__(self, name):
        # r.scaled_rms as well as r["scaled_rms"]
        d = self.__dict__.get("_d")
        if d is not None and name in d:
            return d[name]
        raise AttributeError(name)

    def _message(self):
        return _lib.text(L.frond_leaf_last_message(self._h))

    def write(self, directory, scanner=False):
        """Write the pipeline's outputs into an existing directory (frond_leaf_write).

        Writes report.json, points.txt, nodes.txt, triangles.txt, surface.ply,
        surface.vtu and (when pictures are built in) leaf.png, all together
        or none (staged and renamed under a lock on the directory).

        Parameters
        ----------
        directory : str or os.PathLike
            An existing directory.
        scanner : bool, optional
            Coordinates in the scanner frame instead of the plane frame.

        Raises
        ------
        OSError
            The directory is missing, not writable, or locked by another run.
        """
        path = os.fsencode(directory)
        _errors.check(L.frond_leaf_write(self._h, path, 1 if scanner else 0), self._message())

    def display(self, refine=4):
        """The fitted surface refined for display (frond_leaf_display).

        Parameters
        ----------
        refine : int, optional
            Every triangle split into refine**2 (1..64).

        Returns
        -------
        vertices : ndarray, shape (v, 3)
            Plane-frame points of the surface (u, v, height; for a
            parametric fit the surface's points over the refined mesh in
            (s, t)).
        normals : ndarray, shape (v, 3)
            Unit normals there.
        triangles : ndarray, shape (t, 3)
            Vertex indices.
        """
        nv = _lib.c_index()
        nt = _lib.c_index()
        uvw = _lib.c_double_p()
        nor = _lib.c_double_p()
        tri = _lib.c_index_p()
        st = L.frond_leaf_display(self._h, int(refine), ctypes.byref(nv), ctypes.byref(uvw),
                                  ctypes.byref(nor), ctypes.byref(nt), ctypes.byref(tri))
        try:
            _errors.check(st, self._message())
            v, t = nv.value, nt.value
            return (_arrays.copy_doubles(uvw, 3 * v, (v, 3)),
                    _arrays.copy_doubles(nor, 3 * v, (v, 3)),
                    _arrays.copy_indices(tri, 3 * t, (t, 3)))
        finally:
            for p in (uvw, nor, tri):
                L.frond_free(ctypes.cast(p, ctypes.c_void_p))

    def surface_points(self, st, normals=False):
        """The fitted surface's points (and unit normals) at parameters (frond_leaf_evaluate).

        Parameters
        ----------
        st : array_like, shape (..., 2)
            Parameters (s, t) on the mesh (``points_param``, ``nodes_param``);
            for a height field the plane-frame (u, v).
        normals : bool, optional
            Also return the unit normals (S_s x S_t normalised; +w for a
            height field).

        Returns
        -------
        points : ndarray
            Shape st.shape[:-1] + (3,): surface points (u, v, w) in the plane
            frame; NaN rows outside the mesh.
        normals : ndarray
            With ``normals=True``, the same shape; NaN rows outside.
        """
        q, shape = _arrays.queries((st,))
        m = q.shape[0]
        uvw = np.empty((m, 3), dtype=np.float64)
        nrm = np.full((m, 3), np.nan) if normals else None
        rc = L.frond_leaf_evaluate(self._h, m, _lib.dptr(q), _lib.dptr(uvw), _lib.dptr(nrm))
        if rc != 0:
            _errors.check(rc, "")
        if normals:
            return uvw.reshape(shape + (3,)), nrm.reshape(shape + (3,))
        return uvw.reshape(shape + (3,))

    def evaluate(self, uv, gradient=False):
        """The fitted w (and its gradient) over the mesh's plane.

        For a height field the surface's height at plane-frame points (u, v);
        for a parametric fit the coordinate w(s, t) at parameters (s, t) (the
        whole surface point is :meth:`surface_points`).

        Parameters
        ----------
        uv : array_like, shape (..., 2)
            Points of the mesh's plane: (u, v) for a height field, (s, t) for
            a parametric fit.
        gradient : bool, optional
            Also return (dw/du, dw/dv) (parametric: (dw/ds, dw/dt)).

        Returns
        -------
        heights : ndarray
            Shape uv.shape[:-1]; NaN outside the mesh.
        gradients : ndarray
            With ``gradient=True``, shape uv.shape[:-1] + (2,).
        """
        q, shape = _arrays.queries((uv,))
        it = L.frond_leaf_surface(self._h)
        m = q.shape[0]
        val = np.empty(m, dtype=np.float64)
        grad = np.empty((m, 2), dtype=np.float64) if gradient else None
        st = L.frond_interp_eval(it, m, _lib.dptr(q), _lib.dptr(val), _lib.dptr(grad))
        if st != 0:
            _errors.check(st, _lib.text(L.frond_interp_last_message(it)) if st < 0 else "")
        if gradient:
            return val.reshape(shape), grad.reshape(shape + (2,))
        return val.reshape(shape)

    def close(self):
        """Free the pipeline now (it is freed with the object otherwise)."""
        self._finalizer()

    def __repr__(self):
        return "<frond.LeafResult %s: scaled RMS %.5f over %d points, %d triangles>" % (
            self._d["scheme"], self._d["scaled_rms"], self._d["points_tested"],
            self._d["triangles"])


def leaf(scan, *, boundary=None, truth=None, sigma=None, **options):
    """Run the leaf pipeline on a scan: from raw points to a measured C1 surface.

    The steps of ``frond leaf``: clean (outliers, petiole), least-squares
    plane and fold test, outline, nodes, node values, fit, score.  A leaf
    that folds over its plane or turns steep is flattened to parameters
    (s, t) and fitted as a parametric surface (u, v and w each over (s, t);
    ``result["parametric"]``), unless ``surface='height'`` is asked for.

    Parameters
    ----------
    scan : array_like, shape (n, 3)
        The scan points, scanner coordinates.
    boundary : str or array_like, optional
        ``'concave'`` (default) or ``'convex'``, or given boundary points:
        shape (b, 3) in scanner coordinates or (b, 2) in the plane frame.
    truth : array_like, shape (n, 3), optional
        The noiseless point each scan point measures (NaN rows for points
        with none), e.g. from :func:`synth_leaf`: the report then holds
        ``truth_rms``.
    sigma : float, optional
        The scan's noise level, for the report's ``truth_sigma``.
    **options
        frond_leaf's options (``frond leaf --option``), e.g. ``scheme``,
        ``values`` (``'smooth'``/``'raw'``), ``nodes``, ``edge``,
        ``node_fraction``, ``petiole`` (bool), ``outliers``, ``threads``,
        ``surface`` (``'auto'``, the default: parametric when more than
        ``fold.max`` of the points fold or more than ``steep.max`` are
        steep, unless the flattening would distort areas too much;
        ``'height'``: always a height field w(u, v), refusing a leaf that
        folds; ``'parametric'``: always flattened and fitted over (s, t)),
        and keys with a dot as ``**{"fold.max": 0.1, "steep.max": 0.1}``,
        ``fit.KEY`` for the fit: ``**{"fit.local.neighbors": 20}``.

    Returns
    -------
    LeafResult
        The report and arrays, a mapping; ``.write(dir)`` writes the outputs.

    Raises
    ------
    ValueError
        An unknown option or bad value, too few points, with
        ``surface='height'`` a curled scan that folds over its plane
        (frond's message says how much folds).
    RuntimeError
        A failed fit.

    Warns
    -----
    FrondWarning
        Warnings of the fit.
    """
    xyz = _arrays.sites(scan, "scan", 3)
    h = ctypes.c_void_p()
    err = _errors.new_error()
    _errors.check(L.frond_leaf_create(ctypes.byref(h), err), _errors.error_message(err))
    holder = [h]

    def destroy(hs=holder):
        while hs:
            L.frond_leaf_destroy(ctypes.byref(hs.pop()))

    try:
        def message():
            return _lib.text(L.frond_leaf_last_message(h))

        for key, value in options.items():
            st = L.frond_leaf_set_option(h, key.encode(), _arrays.option_text(key, value).encode())
            if st < 0:
                _errors.check(st, message())
        if boundary is not None:
            if isinstance(boundary, str):
                st = L.frond_leaf_set_option(h, b"boundary", boundary.encode())
                if st < 0:
                    _errors.check(st, message())
            else:
                b = _arrays.float_array(boundary, "boundary")
                if b.ndim != 2 or b.shape[1] not in (2, 3):
                    raise ValueError("boundary must have shape (b, 3) (scanner frame) or (b, 2) "
                                     "(plane frame), got %s" % (b.shape,))
                st = L.frond_leaf_set_boundary(h, b.shape[0], b.shape[1], _lib.dptr(b))
                if st < 0:
                    _errors.check(st, message())
        st = L.frond_leaf_run(h, xyz.shape[0], _lib.dptr(xyz))
        _errors.check(st, message(), stacklevel=3)
        if truth is not None:
            t = _arrays.sites(truth, "truth", 3)
            rms = ctypes.c_double()
            used = _lib.c_index()
            s = float("nan") if sigma is None else float(sigma)
            st = L.frond_leaf_truth_rms(h, t.shape[0], _lib.dptr(t), s, ctypes.byref(rms),
                                        ctypes.byref(used))
            _errors.check(st, message())
        result = LeafResult(h, None)
    except BaseException:
        destroy()
        raise
    result._finalizer = weakref.finalize(result, destroy)
    return result


SyntheticScan = collections.namedtuple("SyntheticScan", ["scan", "truth", "sigma"])
SyntheticScan.__doc__ = """A synthetic leaf scan (:func:`synth_leaf`).

Attributes
----------
scan : ndarray, shape (n, 3)
    The noisy scan points, scanner coordinates.
truth : ndarray, shape (n, 3)
    The noiseless point each scan point measures; NaN rows for the gross
    outliers.
sigma : float
    The noise standard deviation in scanner units.
"""

_SYNTH_FIELDS = [name for name, _ in _lib.SynthLeafOptions._fields_]
_SYNTH_INTS = ("points", "waves", "outliers", "seed")


def _synth_options(given):
    """``frond_synth_leaf_options``: the defaults, with the given values (None: default)."""
    o = _lib.SynthLeafOptions()
    L.frond_synth_leaf_defaults(ctypes.byref(o))
    for name, v in given.items():
        if v is None:
            continue
        if name in _SYNTH_INTS:
            if isinstance(v, (bool, np.bool_)) or int(v) != v:
                raise TypeError("%s must be an integer, got %r" % (name, v))
            v = int(v)
            if name == "seed" and not 0 <= v < 2 ** 64:
                raise ValueError("seed must be an integer from 0 to 2^64 - 1, got %d" % v)
            if name in ("points", "outliers") and not -2 ** 63 <= v < 2 ** 63:
                raise ValueError("%s out of range: %d" % (name, v))
            if name == "waves" and not -2 ** 31 <= v < 2 ** 31:
                raise ValueError("waves out of range: %d" % v)
        else:
            v = float(v)
        setattr(o, name, v)
    return o


def synth_leaf(seed=1, *, points=None, length=None, width=None, fold=None, bend=None, curl=None,
               wave=None, waves=None, undulation=None, noise=None, outliers=None, petiole=None,
               tilt=None):
    """A synthetic leaf scan with its known true surface (``frond synth-leaf``).

    An ovate blade with a wavy margin, folded along the midrib, bent,
    gently undulating, optionally rolled around its midrib, sampled by a
    virtual line scanner, with normal noise, a few gross outliers and an
    optional petiole, moved by a random rigid motion.  The same seed gives
    the same scan.  :func:`synth_leaf_area` gives the blade's true surface
    area.

    Parameters
    ----------
    seed : int, optional
        Random seed (default 1).
    points : int, optional
        Scan points on the blade, 100..10^7 (default 4000).
    length, width : float, optional
        Blade length and width at its widest, mm (defaults 80, 45).
    fold : float, optional
        Rise of the margin per unit distance from the midrib (0.12).
    bend : float, optional
        Curvature along the midrib, 1/mm (0.004).
    curl : float, optional
        Radius of a roll of the blade around its midrib, mm: the leaf wrapped
        onto a cylinder of that radius, its axis along the midrib that high
        above it, the margins curling up (0: no roll, the default).  Refused
        when the roll would fold the blade onto itself (a margin turning
        beyond 162 degrees, or a radius under twice the leaf's greatest
        height above its plane).  The sample positions, the noise draws and
        the motion do not depend on it, and sigma is that of the unrolled
        leaf.
    wave : float, optional
        Margin wave amplitude, fraction of the width (0.03).
    waves : int, optional
        Margin waves along each side (7).
    undulation : float, optional
        Amplitude of the random undulation, mm (0.6).
    noise : float, optional
        Noise sigma as a fraction of the height range, 0..0.2 (0.005).
    outliers : int, optional
        Gross outliers (3).
    petiole : float, optional
        Petiole length, mm (0: none).
    tilt : float, optional
        Tilt of the leaf plane in the scanner frame, degrees (25).

    Returns
    -------
    SyntheticScan
        ``(scan, truth, sigma)``.

    Raises
    ------
    ValueError
        An option out of range (frond's message).
    """
    o = _synth_options(dict(points=points, length=length, width=width, fold=fold, bend=bend,
                            curl=curl, wave=wave, waves=waves, undulation=undulation,
                            noise=noise, outliers=outliers, petiole=petiole, tilt=tilt,
                            seed=seed))
    n = _lib.c_index()
    xyz = _lib.c_double_p()
    truth = _lib.c_double_p()
    sig = ctypes.c_double()
    err = _errors.new_error()
    st = L.frond_synth_leaf(ctypes.byref(o), ctypes.byref(n), ctypes.byref(xyz),
                            ctypes.byref(truth), ctypes.byref(sig), err)
    try:
        _errors.check(st, _errors.error_message(err))
        k = n.value
        return SyntheticScan(_arrays.copy_doubles(xyz, 3 * k, (k, 3)),
                             _arrays.copy_doubles(truth, 3 * k, (k, 3)), float(sig.value))
    finally:
        L.frond_free(ctypes.cast(xyz, ctypes.c_void_p))
        L.frond_free(ctypes.cast(truth, ctypes.c_void_p))


def synth_leaf_area(seed=1, *, points=None, length=None, width=None, fold=None, bend=None,
                    curl=None, wave=None, waves=None, undulation=None, noise=None, outliers=None,
                    petiole=None, tilt=None):
    """The true surface area of the blade :func:`synth_leaf` scans (frond_synth_leaf_area).

    The area of the folded, bent, undulating and rolled blade (the petiole
    excluded), in mm^2, to a relative accuracy better than 1e-9: the
    reference for a fitted surface's area (``frond.leaf(...)["surface_area_margin"]``,
    which adds the band between the outline and the blade's edge to
    ``surface_area``).
    It is what ``frond synth-leaf`` writes as ``true_area=`` in its header.

    Parameters
    ----------
    seed, points, length, width, fold, bend, curl, wave, waves, undulation, ...
        The arguments of :func:`synth_leaf`, checked as it checks them; those
        that only sample or move the leaf (points, noise, outliers, tilt) do
        not change the area.

    Returns
    -------
    float
        The area, mm^2.

    Raises
    ------
    ValueError
        An option out of range (frond's message).
    """
    o = _synth_options(dict(points=points, length=length, width=width, fold=fold, bend=bend,
                            curl=curl, wave=wave, waves=waves, undulation=undulation,
                            noise=noise, outliers=outliers, petiole=petiole, tilt=tilt,
                            seed=seed))
    area = ctypes.c_double()
    err = _errors.new_error()
    _errors.check(L.frond_synth_leaf_area(ctypes.byref(o), ctypes.byref(area), err),
                  _errors.error_message(err))
    return float(area.value)
