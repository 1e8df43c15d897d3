"""Mamdani max-min-centroid fuzzy inference (Chapter 3, eq. 3.6) and its rule tables.

A :class:`FIS` has ``J`` inputs, each with ``N_j`` membership functions, ``K``
output sets over a declared output universe, and one rule per combination of
input sets: rule ``i`` reads "if z₁ is X₁ₙ and … and z_J is X_Jl then β is
Y_q" (§3.3.2). :func:`infer` evaluates eq. 3.6:

.. math::

    P_i(Z) = \\min_j f_{j\\cdot}(z_j), \\quad
    f(\\beta) = \\max_i \\min(P_i(Z), f_{q(i)}(\\beta)), \\quad
    \\beta = \\int \\beta f(\\beta)\\,d\\beta \\Big/ \\int f(\\beta)\\,d\\beta .

**The centroid is integrated exactly**, not on a grid: the output sets are
piecewise linear, so the clipped-and-maxed ``f(β)`` is piecewise linear too,
with kinks only at the sets' breakpoints, where two sets cross, and where a set
meets a firing level. :func:`infer` finds those points and integrates each
linear piece in closed form, so the only error is floating-point rounding. (A
grid of ``M`` points, as scikit-fuzzy uses, misses the kinks and is off by
``O(1/M²)`` of the universe's width.) A kink that rounds onto the end of its
piece (a firing level of 1e-300, say) keeps its exact value and its true place
among the points it coincides with, so tiny levels get the right centroid too.

Rule tables are integer arrays of shape ``(N₁, …, N_J)`` whose C-order
ravel is the thesis's rule order ``i = N₂N₃(n−1) + N₃(m−1) + l``. Indices are
0-based, as everywhere in this package: the thesis's output set ``Y_q`` is
index ``q − 1``. :func:`rules_fs_o`, :func:`rules_fs_w`, :func:`rules_fs_r` and
:func:`rules_fs_t` generate them from eq. 3.7–3.10.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from numbers import Integral, Real

import numpy as np

from .errors import FDESTypeError, FDESValueError, real_array
from .membership import PiecewiseLinear

__all__ = [
    "FIS",
    "firing_strengths",
    "infer",
    "output_levels",
    "output_membership",
    "rules_fs_o",
    "rules_fs_r",
    "rules_fs_t",
    "rules_fs_w",
]


@dataclass(frozen=True)
class FIS:
    """A Mamdani fuzzy inference system with a full rule table (§3.3.2).

    Parameters
    ----------
    inputs
        One tuple of membership functions per input: ``inputs[j][n]`` is the
        thesis's ``f_{j,n+1}``.
    outputs
        The output sets ``Y_1 … Y_K`` as :class:`PiecewiseLinear` functions.
    rules
        The output-set index (0-based) of every rule, either as an array of
        shape ``(N₁, …, N_J)`` or flat in the thesis's rule order ``i``.
        Stored flat, as a tuple; :attr:`table` gives the shaped array.
    output_range
        ``(lo, hi)``: the universe of β over which eq. 3.6 integrates.

    Examples
    --------
    >>> from fdes_theory.membership import partition
    >>> fis = FIS(inputs=(partition(0, 10, 2),), outputs=partition(0, 1, 2),
    ...           rules=[1, 0], output_range=(0, 1))
    >>> fis.table.tolist()
    [1, 0]
    >>> round(infer(fis, [0.0]), 4), round(infer(fis, [10.0]), 4)
    (0.6667, 0.3333)
    """

    inputs: tuple
    outputs: tuple
    rules: tuple
    output_range: tuple
    _pieces: tuple = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        inputs = _mf_tuple(self.inputs, "inputs", nested=True)
        outputs = _mf_tuple(self.outputs, "outputs")
        shape = tuple(len(mfs) for mfs in inputs)
        rules = _rule_tuple(self.rules, shape, len(outputs))
        lo, hi = _range(self.output_range)
        for name, value in (("inputs", inputs), ("outputs", outputs), ("rules", rules),
                            ("output_range", (lo, hi))):
            object.__setattr__(self, name, value)
        object.__setattr__(self, "_pieces", _linear_pieces(outputs, lo, hi))

    @property
    def shape(self) -> tuple[int, ...]:
        """``(N₁, …, N_J)``: the number of sets of every input."""
        return tuple(len(mfs) for mfs in self.inputs)

    @property
    def table(self) -> np.ndarray:
        """The rule table as an integer array of shape :attr:`shape`."""
        return np.array(self.rules, dtype=int).reshape(self.shape)


def firing_strengths(fis: FIS, z) -> np.ndarray:
    """``P_i(Z)`` of every rule, in rule order ``i`` (eq. 3.6, min-AND).

    Parameters
    ----------
    fis
        The inference system.
    z
        Readings, shape ``(..., J)``.

    Returns
    -------
    numpy.ndarray
        Shape ``(..., N₁·…·N_J)``.

    Examples
    --------
    >>> from fdes_theory.membership import partition
    >>> fis = FIS((partition(0, 1, 2), partition(0, 1, 2)), partition(0, 1, 3),
    ...           [[1, 2], [0, 1]], (0, 1))
    >>> firing_strengths(fis, [0.25, 1.0]).tolist()
    [0.0, 0.75, 0.0, 0.25]
    """
    zz = _readings(fis, z)
    w = None
    for j, mfs in enumerate(fis.inputs):
        mu = np.stack([f(zz[..., j]) for f in mfs], axis=-1)  # (..., N_j)
        w = mu if w is None else np.minimum(w[..., :, None], mu[..., None, :]).reshape(
            *zz.shape[:-1], -1)
    return w


def output_levels(fis: FIS, z) -> np.ndarray:
    """The clipping level of every output set: the max of its rules' ``P_i(Z)``.

    Returns an array of shape ``(..., K)``; a set no rule fires has level 0.

    Examples
    --------
    >>> from fdes_theory.membership import partition
    >>> fis = FIS((partition(0, 1, 2), partition(0, 1, 2)), partition(0, 1, 3),
    ...           [[1, 2], [0, 1]], (0, 1))
    >>> output_levels(fis, [0.25, 1.0]).tolist()
    [0.0, 0.25, 0.75]
    """
    w = firing_strengths(fis, z)
    onehot = np.eye(len(fis.outputs))[list(fis.rules)]  # (R, K)
    return (w[..., :, None] * onehot).max(axis=-2)


def output_membership(fis: FIS, z, beta) -> np.ndarray:
    """The aggregated output ``f(β) = max_k min(level_k, f_k(β))`` (eq. 3.6).

    ``z`` has shape ``(..., J)`` and ``beta`` any shape ``B``; the result has
    shape ``(..., *B)`` -- handy for drawing what the centroid integrates.

    Examples
    --------
    >>> from fdes_theory.membership import partition
    >>> fis = FIS((partition(0, 10, 2),), partition(0, 1, 2), [1, 0], (0, 1))
    >>> output_membership(fis, [2.5], [0.0, 0.5, 1.0]).tolist()
    [0.25, 0.5, 0.75]
    """
    b = np.asarray(beta, dtype=float)
    s = output_levels(fis, z)
    mu = np.stack([f(b) for f in fis.outputs], axis=-1)  # (*B, K)
    s = s.reshape(s.shape[:-1] + (1,) * b.ndim + s.shape[-1:])
    return np.minimum(s, mu).max(axis=-1)


def infer(fis: FIS, z):
    """Crisp output β of ``fis`` for readings ``z``: max-min inference, exact centroid.

    Parameters
    ----------
    fis
        The inference system.
    z
        Readings, shape ``(J,)`` or a batch ``(..., J)``.

    Returns
    -------
    float or numpy.ndarray
        The centroid of ``f(β)`` over ``fis.output_range`` (eq. 3.6): a float
        for one reading vector, an array of shape ``(...)`` for a batch.
        ``nan`` where no rule fires (``f(β) ≡ 0``, the centroid is undefined);
        that cannot happen when every input's sets cover its readings.

    Examples
    --------
    >>> from fdes_theory.membership import partition
    >>> fis = FIS((partition(0, 10, 3),), partition(0, 1, 3), [2, 1, 0], (0, 1))
    >>> infer(fis, [5.0])
    0.5
    >>> np.round(infer(fis, [[0.0], [2.5], [10.0]]), 4).tolist()
    [0.8333, 0.5595, 0.1667]
    """
    s = output_levels(fis, z)  # (..., K)
    batch = s.shape[:-1]
    a, b, ma, mb, sets, fixed = fis._pieces  # the P sloped pieces of the sets, fixed points
    # Where the piece of set j = sets[p] on [a_p, b_p] meets level s_k, as a fraction t from
    # a_p and u = 1 - t from b_p (u stays exact where t rounds to 1). Shape (..., K, P).
    lvl = s[..., :, None]
    t, u = (lvl - ma) / (mb - ma), (lvl - mb) / (ma - mb)
    hit = (t >= 0) & (t <= 1)
    near_b = hit & (t > 0.5)
    pts = {"y": np.where(near_b, b - u * (b - a), np.where(hit, a + t * (b - a), a)),
           # order of points that round to the same y: their true order along the axis
           "side": np.where(near_b, 0, np.where(hit, 2, 1)),
           "key": np.where(near_b, -u, np.where(hit, t, 0.0)),
           # the set whose membership at the point is exactly the level (-1: none)
           "set": np.where(hit, sets, -1),
           "level": np.broadcast_to(lvl, hit.shape)}
    first = {"y": fixed, "side": 1, "key": 0.0, "set": -1, "level": 0.0}
    pts = {name: np.concatenate([np.broadcast_to(first[name], batch + fixed.shape),
                                 v.reshape(*batch, -1)], axis=-1)
           for name, v in pts.items()}
    order = np.lexsort((pts["key"], pts["side"], pts["y"]), axis=-1)
    y, who, level = (np.take_along_axis(pts[n], order, axis=-1) for n in ("y", "set", "level"))
    g = np.zeros_like(y)  # f(beta) at the points y, linear between them
    for j, f in enumerate(fis.outputs):
        sj = s[..., j, None]
        g = np.maximum(g, np.where(who == j, np.minimum(level, sj), np.minimum(f(y), sj)))
    y0, y1, g0, g1 = y[..., :-1], y[..., 1:], g[..., :-1], g[..., 1:]
    dy = y1 - y0
    area = (dy * (g0 + g1) / 2).sum(axis=-1)
    moment = (dy * (2 * y0 * g0 + y0 * g1 + y1 * g0 + 2 * y1 * g1) / 6).sum(axis=-1)
    with np.errstate(divide="ignore", invalid="ignore"):
        beta = np.where(area > 0, moment / area, np.nan)
    return float(beta) if beta.ndim == 0 else beta


# --- rule tables from the index formulas (eq. 3.7-3.10) ---------------------------------------

def rules_fs_o(n1: int = 3, n2: int = 3) -> np.ndarray:
    """Rule table of FS_O, eq. 3.7: ``q = [N₁ − (n − 1)] + (m − 1)``.

    ``n`` indexes z₁ᴼ (closest-obstacle distance: q falls as n rises), ``m``
    indexes z₂ᴼ (angle between V̂_O and the heading: q rises with m). The
    table needs ``N₁ + N₂ − 1`` output sets: 5 for the thesis's N₁ = N₂ = 3.

    Returns
    -------
    numpy.ndarray
        Shape ``(N₁, N₂)``, entries ``q − 1`` (0-based).

    Examples
    --------
    >>> (rules_fs_o() + 1).tolist()   # Table 3.1(a), as the thesis prints it
    [[3, 4, 5], [2, 3, 4], [1, 2, 3]]
    """
    n, m = _grid(n1=n1, n2=n2)
    q = (n1 - (n - 1)) + (m - 1)
    return q - 1


def rules_fs_w(n1: int = 3, n2: int = 3) -> np.ndarray:
    """Rule table of FS_W, eq. 3.8: q peaks where z₂ᵂ's set sits at 90°.

    ``q = [N₁ − (n − 1)] + 2(m − 1)`` if ``m ≤ N₂/2``, else
    ``[N₁ − (n − 1)] + 2(N₂ − m)``. The table needs
    ``N₁ + 2(⌈N₂/2⌉ − 1)`` output sets: 5 for N₁ = N₂ = 3. For odd N₂ the peak
    is the single set ``m = ⌈N₂/2⌉`` (m = 2 of 3, reached through the second
    branch); the thesis's "centred on 90° for m = N₂/2" fits that only as
    ``⌈N₂/2⌉``. For even N₂ the formula gives a plateau at ``m = N₂/2`` and
    ``N₂/2 + 1``.

    Examples
    --------
    >>> (rules_fs_w() + 1).tolist()   # Table 3.1(b)
    [[3, 5, 3], [2, 4, 2], [1, 3, 1]]
    """
    n, m = _grid(n1=n1, n2=n2)
    base = n1 - (n - 1)
    q = np.where(m <= n2 / 2, base + 2 * (m - 1), base + 2 * (n2 - m))
    return q - 1


def rules_fs_r(n1: int = 3, n2: int = 3, n3: int = 3) -> np.ndarray:
    """Rule table of FS_R, eq. 3.9: ``q = (n − 1) + (m − 1) + [N₃ − (l − 1)]``.

    q rises with the subgoal distance (n) and the obstacle distance (m) and
    falls with the angle between V̂_R and V̂_O (l). The table needs
    ``N₁ + N₂ + N₃ − 2`` output sets: 7 for N = 3.

    Returns
    -------
    numpy.ndarray
        Shape ``(N₁, N₂, N₃)``, entries ``q − 1``. Table 3.2 prints it with
        rows ``(m, l)`` and columns ``n``: that is ``table.transpose(1, 2, 0)``.

    Examples
    --------
    >>> (rules_fs_r()[:, 0, 0] + 1).tolist()   # first row of Table 3.2(a)
    [3, 4, 5]
    """
    n, m, l = _grid(n1=n1, n2=n2, n3=n3)
    q = (n - 1) + (m - 1) + (n3 - (l - 1))
    return q - 1


def rules_fs_t(n1: int = 3, n2: int = 3, n3: int = 3) -> np.ndarray:
    """Rule table of FS_T, eq. 3.10: ``q = (N₁ − n) + m + (N₃ − l)``.

    q falls with the second-subgoal distance (n) and the angle between V̂_T
    and V̂_O (l) and rises with the obstacle distance (m). The table needs
    ``N₁ + N₂ + N₃ − 2`` output sets: 7 for N = 3.

    Examples
    --------
    >>> (rules_fs_t()[:, 0, 0] + 1).tolist()   # first row of Table 3.2(b)
    [5, 4, 3]
    """
    n, m, l = _grid(n1=n1, n2=n2, n3=n3)
    q = (n1 - n) + m + (n3 - l)
    return q - 1


# --- helpers ---------------------------------------------------------------------------------

def _grid(**sizes):
    for name, v in sizes.items():
        if isinstance(v, bool) or not isinstance(v, Integral) or v < 1:
            raise FDESValueError(f"{name}: expected a whole number ≥ 1 of sets, got {v!r}")
    return np.indices(tuple(int(v) for v in sizes.values())) + 1  # the thesis's 1-based n, m, l


def _mf_tuple(value, name, nested=False):
    if isinstance(value, str | bytes) or not isinstance(value, tuple | list):
        raise FDESTypeError(f"{name}: expected a tuple of "
                            f"{'tuples of ' if nested else ''}membership functions, "
                            f"got {type(value).__name__}")
    if not value:
        raise FDESValueError(f"{name}: expected at least one "
                             f"{'input' if nested else 'membership function'}, got none")
    if nested:
        return tuple(_mf_tuple(v, f"{name}[{j}]") for j, v in enumerate(value))
    for k, f in enumerate(value):
        if not isinstance(f, PiecewiseLinear):
            raise FDESTypeError(f"{name}[{k}]: expected a PiecewiseLinear membership function, "
                                f"got {type(f).__name__}")
    return tuple(value)


def _rule_tuple(value, shape, k):
    if isinstance(value, str | bytes | dict | set) or value is None:
        raise FDESTypeError(f"rules: expected an array of output-set indices, "
                            f"got {type(value).__name__}")
    try:
        arr = np.asarray(value)
    except ValueError:
        raise FDESValueError("rules: expected a rectangular array, got a ragged list") from None
    if arr.dtype.kind not in "iu" and not (arr.dtype.kind == "f" and arr.size
                                           and np.isfinite(arr).all()
                                           and (arr == np.round(arr)).all()):
        raise FDESTypeError(f"rules: expected whole-number output-set indices, got {value!r}")
    size = int(np.prod(shape))
    if arr.shape not in (shape, (size,)):
        raise FDESValueError(f"rules: expected shape {shape} or ({size},), one rule per "
                             f"combination of input sets, got shape {arr.shape}")
    flat = arr.astype(int).ravel()
    if (flat < 0).any() or (flat >= k).any():
        raise FDESValueError(f"rules: expected indices 0…{k - 1} of the {k} output sets, "
                             f"got {flat.min()}…{flat.max()}")
    return tuple(int(v) for v in flat)


def _range(value):
    if isinstance(value, str | bytes) or not isinstance(value, tuple | list | np.ndarray):
        raise FDESTypeError(f"output_range: expected (lo, hi), got {type(value).__name__}")
    if len(value) != 2:
        raise FDESValueError(f"output_range: expected (lo, hi), got {len(value)} values")
    for v in value:
        if isinstance(v, bool) or not isinstance(v, Real) or not np.isfinite(float(v)):
            raise FDESTypeError(f"output_range: expected finite numbers, got {v!r}")
    lo, hi = float(value[0]), float(value[1])
    if not hi > lo:
        raise FDESValueError(f"output_range: expected lo < hi, got ({lo}, {hi})")
    return lo, hi


def _linear_pieces(outputs, lo, hi):
    """The sloped pieces of the output sets on [lo, hi], and the points every centroid needs.

    Returns ``a, b, f(a), f(b), set`` for every piece on which a set has a nonzero slope
    (intervals between consecutive breakpoints of all sets), and the fixed candidate points:
    the universe's ends, every breakpoint inside it, and where two sets cross.
    """
    xs = np.array(sorted({lo, hi, *(float(x) for f in outputs for x in f.xs if lo < x < hi)}))
    mu = np.stack([f(xs) for f in outputs])  # (K, X)
    a, b, ma, mb = xs[:-1], xs[1:], mu[:, :-1], mu[:, 1:]
    da, db = ma[:, None] - ma[None], mb[:, None] - mb[None]  # (K, K, I)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = da / (da - db)
    crossing = (a + t * (b - a))[da * db < 0]
    j, i = np.nonzero(ma != mb)
    return a[i], b[i], ma[j, i], mb[j, i], j, np.unique(np.concatenate([xs, crossing]))


def _readings(fis, z):
    zz = real_array(z, "z", "finite readings", kind="an array of real readings")
    j = len(fis.inputs)
    if zz.ndim < 1 or zz.shape[-1] != j:
        raise FDESValueError(f"z: expected shape (..., {j}), one reading per input, "
                             f"got shape {zz.shape}")
    return zz
