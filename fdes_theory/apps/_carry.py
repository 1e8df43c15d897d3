"""The modulator's reading of the carried-over vector, until the engine provides it.

Which F_i state a decision cycle hands to the next one is a reading the
thesis leaves open (§4.4, §7.3): the *predicted* ṡ_i of the Prediction
stage or the *executed* s̃̇_i of the Action-execution stage. The engine's
:class:`~fdes_theory.behavior.Modulator` takes it as ``carry=``; on an engine
without that option this module supplies the same option from outside it:
:func:`modulator` builds a Modulator that remembers its reading and
:func:`decide` hands the chosen vector on (rescaled to a largest component of
1, as the engine keeps every state). Chapters 6 and 7 build and run their
modulators only through these two functions, so that they read the option
the same way whichever engine is installed.
"""

from __future__ import annotations

from dataclasses import dataclass, fields, replace

from ..automaton import normalize
from ..behavior import Modulator
from ..behavior import decide as _decide
from ..errors import FDESValueError

__all__ = ["CARRY", "ENGINE_HAS_CARRY", "decide", "modulator"]

CARRY = ("predicted", "executed")
ENGINE_HAS_CARRY = "carry" in {f.name for f in fields(Modulator)}


if not ENGINE_HAS_CARRY:
    @dataclass(frozen=True)
    class _CarryModulator(Modulator):
        """A Modulator that also records which vector it carries (engines without ``carry``)."""

        carry: str = "executed"


def modulator(behaviors, *, carry: str, **options) -> Modulator:
    """``Modulator(behaviors, carry=carry, **options)`` on any engine.

    Examples
    --------
    >>> from fdes_theory.textbook import example_modulator
    >>> modulator(example_modulator().behaviors, carry="predicted").carry
    'predicted'
    """
    if carry not in CARRY:
        raise FDESValueError(f"carry: expected one of {', '.join(map(repr, CARRY))}, "
                             f"got {carry!r}")
    if ENGINE_HAS_CARRY:
        return Modulator(tuple(behaviors), carry=carry, **options)
    return _CarryModulator(tuple(behaviors), carry=carry, **options)


def decide(mod: Modulator, state, readings, angles):
    """:func:`~fdes_theory.behavior.decide`, handing on the vector ``mod.carry`` names.

    Examples
    --------
    >>> import numpy as np
    >>> from fdes_theory.behavior import initial_state
    >>> from fdes_theory.textbook import example_modulator
    >>> mod = modulator(example_modulator().behaviors, carry="predicted")
    >>> d = decide(mod, initial_state(mod), [[0.2, 0.9]] * 3, [0, 10, 90])
    >>> bool(np.allclose(d.state.behaviors, d.predicted / d.predicted.max(axis=1, keepdims=True)))
    True
    """
    d = _decide(mod, state, readings, angles)
    if ENGINE_HAS_CARRY or getattr(mod, "carry", "executed") == "executed":
        return d
    kept = normalize(d.predicted) if mod.normalize else d.predicted
    return replace(d, state=replace(d.state, behaviors=kept))
