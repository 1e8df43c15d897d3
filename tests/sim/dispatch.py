"""Which of numpy's CPU-dispatched functions a piece of code calls.

numpy picks SIMD code for its transcendental ufuncs (sin, cos, arctan2, hypot, exp, log,
power, ...) by CPU (AVX-512 machines get SVML), and BLAS-backed calls (dot, matmul,
linalg.norm, ...) accumulate in an order that depends on the CPU's kernel; their last
bits differ between CPUs. ``recorded()`` replaces each of them, wherever the package or
numpy's own Python modules hold a reference to it, with a wrapper that records the call
and its caller, then restores them. (The ``@`` and ``**`` operators and ndarray.dot
cannot be wrapped: tests/sim/test_cpu_independence.py checks the source for those.)
"""

from __future__ import annotations

import contextlib
import sys
import traceback

import numpy as np

UFUNCS = ("sin", "cos", "tan", "arcsin", "arccos", "arctan", "arctan2", "hypot", "sinh",
          "cosh", "tanh", "arcsinh", "arccosh", "arctanh", "exp", "exp2", "expm1", "log",
          "log2", "log10", "log1p", "logaddexp", "logaddexp2", "power", "float_power", "cbrt",
          "matmul", "vecdot", "matvec", "vecmat")
FUNCTIONS = ("dot", "vdot", "inner", "outer", "tensordot", "einsum", "kron", "angle", "convolve",
             "correlate", "cov", "corrcoef", "polyfit", "unwrap", "sinc", "i0")
# Not listed, and why: + − × ÷, sqrt, abs, maximum, minimum, floor, mod, clip and the
# comparisons are correctly rounded (or exact) in every SIMD variant; sum and mean reduce
# in an order fixed by numpy's source (its pairwise sum), not by the CPU; np.interp, the
# random generators and scipy.ndimage are plain C compiled for the baseline CPU (no
# runtime dispatch), whose + − × ÷ give the same bits everywhere.
LINALG = ("norm", "solve", "lstsq", "inv", "pinv", "det", "eig", "eigh", "svd", "qr",
          "cholesky", "matrix_power", "multi_dot", "vector_norm", "matrix_norm", "vecdot")


def _targets():
    out = {}
    for name in UFUNCS + FUNCTIONS:
        f = getattr(np, name, None)
        if f is not None:
            out[id(f)] = (f, f"np.{name}")
    for name in LINALG:
        f = getattr(np.linalg, name, None)
        if f is not None:
            out[id(f)] = (f, f"np.linalg.{name}")
    return out


def _wrap(f, label, log):
    def recorder(*args, **kwargs):
        exact = all(isinstance(a, int | np.integer) or (isinstance(a, np.ndarray)
                    and a.dtype.kind in "iub") for a in args)   # integer arithmetic is exact
        if not log["busy"] and not (exact and label == "np.dot"):
            stack = traceback.extract_stack(limit=8)[:-1]
            log["calls"].append((label, [f"{fr.filename.split('/')[-1]}:{fr.lineno} {fr.name}"
                                         for fr in stack]))
        log["busy"] += 1          # calls made inside a recorded call are its own
        try:
            return f(*args, **kwargs)
        finally:
            log["busy"] -= 1
    recorder.__wrapped__ = f
    return recorder


@contextlib.contextmanager
def recorded():
    """Within: every call of a dispatch-dependent numpy function, as (name, stack)."""
    targets = _targets()
    log = {"calls": [], "busy": 0}
    wrappers = {k: _wrap(f, label, log) for k, (f, label) in targets.items()}
    patched = []
    modules = [m for name, m in list(sys.modules.items())
               if m is not None and (name.startswith("fdes_theory") or name.startswith("numpy")
                                     or name.startswith("scipy"))]
    for mod in modules:
        d = getattr(mod, "__dict__", None)
        if not isinstance(d, dict):
            continue
        for attr, value in list(d.items()):
            w = wrappers.get(id(value))
            if w is not None and targets[id(value)][0] is value:
                patched.append((d, attr, value))
                d[attr] = w
    try:
        yield log["calls"]
    finally:
        for d, attr, value in patched:
            d[attr] = value
