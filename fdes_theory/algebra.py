"""Fuzzy relational algebra: compositions, union, the unobservable closure.

Every function works on float arrays and, unchanged, on object arrays of sympy
numbers, so worked examples can be computed exactly. Leading axes broadcast
(batches of states, of matrices, of automata).

Conventions: a state is a row vector ``s`` of shape ``(..., N)``; an event
matrix ``a`` has shape ``(..., N, N)`` and ``a[n, m]`` is the possibility of
the transition from state ``n`` to state ``m`` (eq. 4.3). Indices are 0-based:
the thesis's state 1 is index 0.
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "compose",
    "fuzzy_or",
    "max_min",
    "max_product",
    "max_product_form",
    "unobservable",
]

_TNORMS = {"product": np.multiply, "min": np.minimum}


def compose(a, b, *, tnorm: str = "product"):
    """Max–t-norm composition of matrices: ``(a ∘ b)[n, m] = max_k t(a[n, k], b[k, m])``.

    ``tnorm`` is ``"product"`` (the max-product ∘ of eq. 4.4) or ``"min"``
    (the max-min ⊗ of eq. 4.7).

    Examples
    --------
    >>> compose(np.array([[0.5, 1.0]]), np.array([[0.4], [0.3]]))
    array([[0.3]])
    >>> compose(np.array([[0.5, 1.0]]), np.array([[0.4], [0.3]]), tnorm="min")
    array([[0.4]])
    """
    return _TNORMS[tnorm](a[..., :, :, None], b[..., None, :, :]).max(axis=-2)


def max_product(s, a):
    """State-by-matrix max-product ``s ∘ a`` (eq. 4.4): ``max_n s[n] · a[n, m]``.

    Examples
    --------
    Example 1 of the thesis (§4.3.1), event α¹:

    >>> s = np.array([0.4, 0.7, 0.2])
    >>> a1 = np.array([[0.9, 0, 0], [0.9, 0, 0], [0, 0.9, 0]])
    >>> max_product(s, a1).round(6)
    array([0.63, 0.18, 0.  ])
    """
    return (s[..., :, None] * a).max(axis=-2)


def max_min(a, b):
    """Max-min composition ``a ⊗ b`` of matrices (eq. 4.7)."""
    return compose(a, b, tnorm="min")


def fuzzy_or(*xs):
    """Element-wise maximum, the fuzzy OR ∪̃ of eq. 4.6 and 4.8."""
    out = xs[0]
    for x in xs[1:]:
        out = np.maximum(out, x)
    return out


def max_product_form(x, m, y):
    """The max-product form ``x ∘ m ∘ yᵀ = max_{n,k} x[n] · m[n, k] · y[k]`` (eq. 4.9, 4.10).

    Examples
    --------
    Example 3 (§4.3.1): C = 1 − s ∘ W ∘ ṡᵀ.

    >>> s, s_next = np.array([0.4, 0.7, 0.2]), np.array([0.504, 0.168, 0.12])
    >>> W = np.array([[0, 0, 1], [0, 0, 0], [1, 0, 0]])
    >>> round(float(1 - max_product_form(s, W, s_next)), 6)
    0.8992
    """
    return (x[..., :, None] * m * y[..., None, :]).max(axis=(-2, -1))


def identity_like(a):
    """The N×N identity with ``a``'s dtype (exact 0/1 for object arrays)."""
    n = a.shape[-1]
    if a.dtype == object:
        import sympy

        eye = np.full((n, n), sympy.Integer(0), dtype=object)
        np.fill_diagonal(eye, sympy.Integer(1))
        return eye
    return np.eye(n, dtype=a.dtype)


def unobservable(a):
    """Unobservable form of an event (eq. 4.6): ``I ∪ a ∪ a⊗a ∪ … ∪ aᴺ`` (max-min powers).

    Computed as ``(I ∪ a)^k`` by repeated squaring with ``k ≥ N − 1``: for a
    reflexive relation the powers grow monotonically and stop changing at
    ``N − 1``, so this equals the union of the powers 0…N of eq. 4.6.

    Examples
    --------
    Example 2 (§4.3.1):

    >>> a1 = np.array([[0.9, 0, 0], [0.9, 0, 0], [0, 0.9, 0]])
    >>> unobservable(a1)
    array([[1. , 0. , 0. ],
           [0.9, 1. , 0. ],
           [0.9, 0.9, 1. ]])
    """
    r = fuzzy_or(identity_like(a), a)
    reach = 1
    while reach < a.shape[-1] - 1:
        r = max_min(r, r)
        reach *= 2
    return r
