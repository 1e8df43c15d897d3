"""Perceptual sequencing (§6.4, Fig. 6.5): the baseline coordinator of Chapter 6.

A finite-state machine whose states are behaviours; binary-threshold events
computed from the same inputs z_ij as the FDES coordinator move it from one
behaviour to the next, and the active behaviour alone drives the robot
(β_i = 1, β_k = 0, as Fig. 6.10(b) shows).

The events are printed in §6.4; Fig. 6.5, the machine's diagram, is lost.
:data:`TRANSITIONS` is our reading of it, the sequence the thesis describes
(go to the object, swirl round it to find the anchor, go to the anchor,
anchor, then go to the goal) with swirl-obstacle reachable from every
behaviour and left when its event stops: each state lists its rules in the
order they are tried, the first one whose event holds fires, and a state
with no rule that holds stays.
"""

from __future__ import annotations

from ..errors import FDESValueError
from .pulling import CH6, PIX_MM, PullParams

__all__ = ["BEHAVIOUR_OF", "EVENTS", "START", "STATES", "TRANSITIONS", "events", "next_state"]

STATES = ("go-to-object", "swirl-object", "go-to-anchor", "anchor-object", "swirl-obstacle",
          "go-to-goal", "swirl-obstacle-anchored", "at-goal")
START = "go-to-object"
EVENTS = ("aobs", "gobj", "sobj", "ganc", "anch", "goal", "anchored")

#: state -> ordered rules (event, negated?, next state); "anchored" is object-anchored.
TRANSITIONS = {
    "go-to-object": (("aobs", False, "swirl-obstacle"), ("anch", False, "anchor-object"),
                     ("sobj", False, "swirl-object"), ("gobj", True, "go-to-anchor")),
    "swirl-object": (("aobs", False, "swirl-obstacle"), ("anch", False, "anchor-object"),
                     ("ganc", False, "go-to-anchor"), ("gobj", False, "go-to-object")),
    "go-to-anchor": (("aobs", False, "swirl-obstacle"), ("anch", False, "anchor-object"),
                     ("sobj", False, "swirl-object"), ("gobj", False, "go-to-object")),
    "anchor-object": (("anchored", False, "go-to-goal"),),
    "swirl-obstacle": (("aobs", True, "go-to-object"),),
    "go-to-goal": (("goal", False, "at-goal"), ("aobs", False, "swirl-obstacle-anchored")),
    "swirl-obstacle-anchored": (("goal", False, "at-goal"), ("aobs", True, "go-to-goal")),
    "at-goal": (),
}
#: The behaviour (1-based, B1…B6) each state activates.
BEHAVIOUR_OF = {"go-to-object": 5, "swirl-object": 4, "go-to-anchor": 3, "anchor-object": 2,
                "swirl-obstacle": 6, "go-to-goal": 1, "swirl-obstacle-anchored": 6,
                "at-goal": 1}


def events(z: dict, *, anchored: bool, params: PullParams = CH6) -> dict:
    """The binary-threshold events of §6.4 from the inputs z_ij (mm and degrees).

    Examples
    --------
    >>> from fdes_theory.apps.pulling import readings
    >>> z = readings([0, 0, 0, 90, 0, 90], None, subgoal_mm=5000, anchor_mm=150,
    ...              object_mm=150, obstacle_mm=5000, anchor_seen=True, anchored=False)
    >>> sorted(k for k, v in events(z, anchored=False).items() if v)
    ['anch', 'ganc']
    """
    near, far = params.near_goal_pix * PIX_MM, params.near_object_pix * PIX_MM
    a = params.aligned_deg
    return {
        "aobs": z[(6, 1)] <= far and z[(6, 2)] >= a,
        "gobj": z[(5, 1)] >= far,
        "sobj": z[(4, 1)] < far and z[(4, 2)] >= a,
        "ganc": z[(3, 1)] < a,
        "anch": z[(2, 1)] < a and z[(2, 2)] <= near,
        "goal": z[(1, 1)] <= near,
        "anchored": bool(anchored),
    }


def next_state(state: str, occurred: dict) -> str:
    """The machine's next state: the first rule of ``state`` whose event holds.

    Examples
    --------
    >>> e = dict.fromkeys(EVENTS, False)
    >>> next_state("go-to-object", {**e, "gobj": True})     # far: keep going to the object
    'go-to-object'
    >>> next_state("go-to-object", {**e, "sobj": True})     # near and misaligned: swirl
    'swirl-object'
    >>> next_state("go-to-goal", {**e, "aobs": True})
    'swirl-obstacle-anchored'
    """
    if state not in TRANSITIONS:
        raise FDESValueError(f"state: expected one of {', '.join(STATES)}, got {state!r}")
    for event, negated, target in TRANSITIONS[state]:
        if bool(occurred[event]) != negated:
            return target
    return state
