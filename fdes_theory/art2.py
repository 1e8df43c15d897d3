"""ART2 (Carpenter & Grossberg, 1987): the long-term memory of Chapter 7 (§7.3).

An ART2 network clusters analogue input vectors. Its F1 layer normalises the
input and suppresses noise; the F2 layer holds one node per learned category;
a vigilance test decides whether the input resonates with the chosen category
or resets it and searches on, and an uncommitted node is recruited when no
committed one resonates (the number of categories grows as new objects are
learned, as §7.3 requires).

The equations, for an input I of n non-negative components (Carpenter &
Grossberg 1987, eq. 5–10 of the F1 layer, eq. 20 of the reset test, fast
learning at equilibrium), with ``‖·‖`` the Euclidean norm::

    w = I + a u                x = w / (e + ‖w‖)
    v = f(x) + b f(q)          u = v / (e + ‖v‖)
    p = u + d z_J   (z_J: the top-down weights of the F2 winner J; p = u if none)
    q = p / (e + ‖p‖)
    f(s) = s if s ≥ θ else 0                        (noise suppression)
    T_j = Σ_i p_i z_ij                              (F2 choice, bottom-up)
    r = (u + c p) / (e + ‖u‖ + ‖c p‖);  reset J when ‖r‖ < ρ   (vigilance)
    fast learning: z_J (top-down) = z_J (bottom-up) = u / (1 − d)

``learning="mean"`` is the other reading of repeated learning (§7.3 learns an
object for several cycles "to increase robustness of the learned feature
vector"): each presentation's fast-learned weights u/(1 − d), with u at its
bottom-up equilibrium, enter a running mean over the category's
presentations, so that the prototype is the average of what was seen rather
than what fast learning keeps (the category's own feedback holds F1 near its
first sight, so later sights move the weights little).

An uncommitted node has zero top-down weights, so p = u and ‖r‖ = 1 − O(e):
it always passes the vigilance test, which is how a new category is recruited.
The parameters must satisfy c d / (1 − d) ≤ 1 (the paper's condition for the
reset test to work). The F1 layer is iterated a fixed number of times to its
equilibrium (the paper's STM equations at equilibrium). The vigilance test
uses u at its bottom-up equilibrium and p = u + d z_J as the chosen node's
top-down signal first arrives (before F1 settles with it, after which u would
match z_J whatever the input); this is the form of the standard algorithmic
statement of ART2 (e.g. Fausett 1994, §5.3).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .errors import FDESValueError, count, real_array, real_number

__all__ = ["ART2", "ART2Params", "LEARNING", "Resonance"]

LEARNING = ("fast", "mean")   # how repeated presentations of a category combine


@dataclass(frozen=True)
class ART2Params:
    """ART2's constants (Carpenter & Grossberg 1987; a = b = 10, c = 0.1, d = 0.9 as usual).

    ``theta`` is the noise-suppression threshold of f; the usual 1/√n would
    zero most of Chapter 7's six features (several are about 0.1 after
    normalisation), so the default is lower. ``rho`` is the vigilance.
    ``learning`` is ``"mean"`` (the weights are the mean over the category's
    presentations of the weights each would have learned alone: §7.3 learns a
    new object for several cycles "to increase robustness of the learned
    feature vector") or ``"fast"`` (each presentation moves the chosen
    category's weights to the F1 equilibrium with its own feedback, Carpenter &
    Grossberg's fast learning, under which repeated sights change little).
    """

    a: float = 10.0
    b: float = 10.0
    c: float = 0.1
    d: float = 0.9
    e: float = 1e-9
    theta: float = 0.05
    rho: float = 0.995
    f1_iterations: int = 10
    learning: str = "mean"

    def __post_init__(self):
        for name in ("a", "b", "c", "d", "theta", "rho"):
            v = real_number(getattr(self, name), name)
            if v < 0:
                raise FDESValueError(f"{name}: expected a number ≥ 0, got {v!r}")
        if not 0 < self.d < 1:
            raise FDESValueError(f"d: expected a number in (0, 1), got {self.d!r}")
        if self.c * self.d / (1 - self.d) > 1 + 1e-12:
            raise FDESValueError(f"c, d: expected c·d/(1 − d) ≤ 1, got "
                                 f"{self.c * self.d / (1 - self.d):g}")
        if not 0 < self.rho <= 1:
            raise FDESValueError(f"rho: expected a vigilance in (0, 1], got {self.rho!r}")
        count(self.f1_iterations, "f1_iterations", least=1)
        if self.learning not in LEARNING:
            raise FDESValueError(f"learning: expected one of {', '.join(map(repr, LEARNING))}, "
                                 f"got {self.learning!r}")


@dataclass(frozen=True)
class Resonance:
    """The outcome of presenting one input."""

    category: int | None
    """The resonating category (None if no committed one resonates and none was recruited)."""
    new: bool
    """True if the category was recruited for this input."""
    match: float
    """‖r‖ of the vigilance test for that category (0 when none resonated)."""


def _f(s, theta):
    return np.where(s >= theta, s, 0.0)


def _norm(v) -> float:
    """‖v‖ as √(Σ v_i²), the sum by numpy's add.reduce (a fixed order; np.linalg.norm
    of a vector is a BLAS dot product, whose order depends on the CPU's kernel)."""
    return float(np.sqrt((v * v).sum()))


def _unit(v, e):
    return v / (e + _norm(v))


@dataclass
class ART2:
    """An ART2 network with fast learning; categories are added as they are needed.

    Examples
    --------
    A familiar pattern resonates with its category; a different one recruits a new one:

    >>> net = ART2(3)
    >>> net.learn([1.0, 0.2, 0.1]).category, net.learn([0.1, 0.2, 1.0]).new
    (0, True)
    >>> net.present([0.98, 0.21, 0.1]).category, net.present([0.1, 1.0, 0.1]).category
    (0, None)
    """

    n_inputs: int
    params: ART2Params = field(default_factory=ART2Params)
    top_down: np.ndarray = field(init=False)
    """Shape (K, n): z_Ji of each committed category."""
    bottom_up: np.ndarray = field(init=False)
    """Shape (K, n): z_iJ of each committed category."""
    presentations: np.ndarray = field(init=False)
    """Shape (K,): how many times each category has been learned."""

    def __post_init__(self):
        count(self.n_inputs, "n_inputs", least=1)
        if not isinstance(self.params, ART2Params):
            raise FDESValueError("params: expected an ART2Params")
        self.top_down = np.zeros((0, self.n_inputs))
        self.bottom_up = np.zeros((0, self.n_inputs))
        self.presentations = np.zeros(0, dtype=int)

    @property
    def n_categories(self) -> int:
        return self.top_down.shape[0]

    def _input(self, pattern):
        s = real_array(pattern, "pattern", f"{self.n_inputs} finite numbers ≥ 0")
        if s.shape != (self.n_inputs,):
            raise FDESValueError(f"pattern: expected {self.n_inputs} numbers, got shape {s.shape}")
        if (s < 0).any():
            raise FDESValueError("pattern: expected numbers ≥ 0")
        return s

    def _f1(self, s, z):
        """F1 at equilibrium with top-down weights ``z`` (zeros: no F2 winner): (u, p)."""
        P = self.params
        u = np.zeros_like(s)
        q = np.zeros_like(s)
        for _ in range(P.f1_iterations):
            w = s + P.a * u
            x = _unit(w, P.e)
            v = _f(x, P.theta) + P.b * _f(q, P.theta)
            u = _unit(v, P.e)
            p = u + P.d * z
            q = _unit(p, P.e)
        return u, p

    def _match(self, u, p):
        P = self.params
        r = (u + P.c * p) / (P.e + _norm(u) + _norm(P.c * p))
        return _norm(r)

    def _search(self, s):
        """The resonating committed category and its match, or (None, 0)."""
        if self.n_categories == 0:
            return None, 0.0
        u0, p0 = self._f1(s, np.zeros_like(s))
        t = (self.bottom_up * p0).sum(axis=1)     # bottom-up inputs T_j, without BLAS
        order = np.argsort(-t, kind="stable")     # F2 choice, largest T first
        for j in order.tolist():   # the test as the winner's top-down signal first reaches F1
            m = self._match(u0, u0 + self.params.d * self.top_down[j])
            if m >= self.params.rho:
                return j, m
        return None, 0.0

    def present(self, pattern) -> Resonance:
        """Test a pattern against the memory without learning (the novelty query of §7.3)."""
        j, m = self._search(self._input(pattern))
        return Resonance(j, False, m)

    def learn(self, pattern) -> Resonance:
        """Present a pattern and learn it (fast learning): its resonating category or a new one."""
        s = self._input(pattern)
        j, m = self._search(s)
        new = j is None
        zero = np.zeros(self.n_inputs)
        if new:
            self.top_down = np.vstack([self.top_down, zero])
            self.bottom_up = np.vstack([self.bottom_up, zero])
            self.presentations = np.append(self.presentations, 0)
            j = self.n_categories - 1
            u, p = self._f1(s, zero)
            m = self._match(u, p)
        d = self.params.d
        self.presentations[j] += 1
        if self.params.learning == "mean":           # running mean of the lone sights
            u, _ = self._f1(s, zero)
            k = self.presentations[j]
            self.top_down[j] = self.top_down[j] + (u / (1 - d) - self.top_down[j]) / k
            self.bottom_up[j] = self.top_down[j]
            return Resonance(int(j), new, m)
        for _ in range(self.params.f1_iterations):   # fast learning: weights → u/(1 − d)
            u, _ = self._f1(s, self.top_down[j])
            self.top_down[j] = self.bottom_up[j] = u / (1 - d)
        return Resonance(int(j), new, m)

    def prototype(self, category: int) -> np.ndarray:
        """The unit direction a category has learned (its top-down weights, normalised)."""
        k = count(category, "category")
        if k >= self.n_categories:
            raise FDESValueError(f"category: expected one of 0…{self.n_categories - 1}, got {k}")
        z = self.top_down[k]
        return z / _norm(z)
