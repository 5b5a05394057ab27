# SPDX-License-Identifier: BSD-3-Clause  Copyright (c) The frond developers
"""Helpers of the Python package's tests: the CLI, text files, a data set."""

import os
import subprocess
import tempfile

import numpy as np

FROND = os.environ.get("FROND") or os.path.join(
    os.path.dirname(os.path.abspath(__file__)), "..", "..", "_build", "cli", "frond")


def run_cli(*args, cwd=None, check=True):
    """Run the frond command; returns (stdout, stderr) as text."""
    p = subprocess.run([FROND] + [str(a) for a in args], cwd=cwd, capture_output=True,
                       text=True, stdin=subprocess.DEVNULL)
    if check and p.returncode != 0:
        raise AssertionError("frond %s: exit %d: %s" % (" ".join(map(str, args)), p.returncode,
                                                         p.stderr.strip()))
    return p.stdout, p.stderr, p.returncode


def write_rows(path, *columns):
    """Columns as text rows, every number exactly (17 significant digits)."""
    a = np.column_stack(columns)
    np.savetxt(path, a, fmt="%.17g")
    return path


def read_rows(path_or_text, from_text=False):
    if from_text:
        rows = [line.split() for line in path_or_text.splitlines()
                if line.strip() and not line.startswith("#")]
        return np.array([[float(v) for v in r] for r in rows])
    return np.loadtxt(path_or_text, comments="#", ndmin=2)


def franke_like(x, y):
    """The test data's function (not the package's own example) and its gradient."""
    e = np.exp(-y ** 2 / 10)
    f = np.cos(x / 5) * e + 0.1 * x
    fx = -np.sin(x / 5) / 5 * e + 0.1
    fy = np.cos(x / 5) * e * (-y / 5)
    return f, fx, fy


def dataset(n=160, m=300, seed=792013):
    """Scattered sites on [10, 40] x [-5, 5] and queries on a larger box (some
    outside the hull), plus a few queries at the sites."""
    rng = np.random.default_rng(seed)
    xy = np.column_stack([10 + 30 * rng.random(n), -5 + 10 * rng.random(n)])
    q = np.column_stack([8 + 34 * rng.random(m), -6 + 12 * rng.random(m)])
    q = np.vstack([q, xy[:5]])
    return xy, q


class TempDir:
    def __enter__(self):
        self._t = tempfile.TemporaryDirectory(prefix="frond-py-")
        return self._t.name

    def __exit__(self, *exc):
        self._t.cleanup()


def vm_rss_kb():
    """The process's resident set size in kB (/proc/self/status VmRSS)."""
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    raise RuntimeError("no VmRSS in /proc/self/status")
