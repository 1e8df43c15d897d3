"""The register of choices: every value the toolkit uses that the thesis does not print.

Huq's thesis lost its figures (membership functions, maps, several transition
diagrams), and its text leaves some readings open. Every value the applications
use is therefore either **printed** (a :class:`Printed` entry: the value and
where the thesis prints it) or **chosen** (a :class:`Choice`: the value, the
alternatives considered, the thesis text that constrains it, why this value,
and which chapters use it). This module is that register, as data. The book's
choices table and each chapter's parameter table are generated from it
(:func:`table`, :func:`parameters`), and ``tests/test_ledger.py`` checks it
against the code: every field of every parameter set in :data:`PARAMETER_SETS`
and every numeric module-level constant of :mod:`fdes_theory.apps` and
:mod:`fdes_theory.sim` must be registered, with the value the code uses, so a
silent choice is a failing test.

``where`` names the code that reads a value: ``"module:Class.field"`` (a
dataclass field's default), ``"module:NAME"`` (a module constant),
``"module:function(arg)"`` (a parameter's default) or ``"module:function"`` (a
convention implemented by that function; its value is a description).

Examples
--------
>>> choice("core.combine").value
'mean'
>>> sorted({c.kind for c in CHOICES.values()})[:3]
['convention', 'counting', 'learning']
>>> [r["field"] for r in parameters("fdes_theory.apps.navigation:NavParams")][:3]
['initial_state', 'degrees', 'delta_deg']
"""

from __future__ import annotations

import dataclasses
import importlib
import inspect
import math
from dataclasses import dataclass

from .errors import FDESTypeError, FDESValueError
from .membership import PiecewiseLinear, partition

__all__ = ["CHOICES", "KINDS", "PARAMETER_SETS", "PRINTED", "Choice", "Printed", "choice",
           "data", "parameters", "resolve", "table", "value"]

#: What a choice is about.
KINDS = ("convention", "membership", "map", "scene", "reading", "robot", "noise", "counting",
         "time limit", "learning", "numerics", "study")


@dataclass(frozen=True)
class Choice:
    """A value the thesis does not print, and why the toolkit uses it."""

    name: str
    """A dotted name, chapter first: ``"ch5.obstacle_mm"``; ``"core."`` for Chapter 4."""
    value: object
    """The value the code uses (for a convention, a description of it)."""
    alternatives: tuple
    """Other values considered (the plausible range a study may sweep)."""
    thesis: str
    """The text that constrains it: section, equation, figure, line of the thesis text."""
    why: str
    """Why this value, in a sentence or two."""
    used_by: tuple
    """The chapters whose results depend on it (4 for the core)."""
    kind: str
    """One of :data:`KINDS`."""
    where: str
    """The code that reads it (see the module docstring)."""

    def __post_init__(self):
        if self.kind not in KINDS:
            raise FDESValueError(f"kind: expected one of {KINDS}, got {self.kind!r}")
        if not self.used_by or not set(self.used_by) <= {3, 4, 5, 6, 7}:
            raise FDESValueError(f"used_by: expected chapters among 3–7, got {self.used_by!r}")


@dataclass(frozen=True)
class Printed:
    """A value the code takes from the thesis as printed."""

    where: str
    value: object
    section: str
    """Where the thesis prints it."""


def _c(name, value, alternatives, thesis, why, used_by, kind, where):
    return Choice(name, value, tuple(alternatives), thesis, why, tuple(used_by), kind, where)


_NAV = "fdes_theory.apps.navigation:NavParams."
_CH3 = "fdes_theory.apps.fuzzy_schemas:Ch3Params."
_ROBOT = "fdes_theory.sim.robot:RobotSpec."
_PULL = "fdes_theory.apps.pulling:PullParams."
_BOX = "fdes_theory.sim.pulling:BoxSpec."
_BCAM = "fdes_theory.sim.pulling:BearingCameraSpec."
_ATT = "fdes_theory.apps.attention:AttentionParams."
_ART2 = "fdes_theory.art2:ART2Params."
_CAM = "fdes_theory.sim.camera:CameraSpec."
_LOC = "fdes_theory.apps.localization:LocParams."
_LAB = "fdes_theory.apps.cases:LabParams."

_ROUTE_TEXT = ("§5.2: subgoals are Voronoi vertices of the known map; 'once the robot comes "
               "close to a subgoal, the available closest Voronoi vertex is redefined as the "
               "next subgoal'")

#: Every choice, by chapter.
_CHOICES = (
    # ------------------------------------------------------------------ Chapter 4 (the core)
    _c("core.indices", "0-based in code; drawings label states 1…N", ["1-based"],
       "§4.3.1 numbers states 1…N", "Python indexing; the drawings keep the thesis's labels.",
       [4], "convention", "fdes_theory.plotting:draw_structure"),
    _c("core.observability_0_over_0", "O = 1 when every ṡᵉ is zero",
       ["O = 0", "undefined (error)"], "eq. 4.9 divides by Σ_e ṡᵉ∘1∘ṡᵉᵀ",
       "No two states are possible together, so nothing is inconsistent.",
       [4, 5, 6, 7], "convention", "fdes_theory.automaton:observability"),
    _c("core.beta_0_over_0", "β = 0 for an all-zero state", ["undefined (error)"],
       "eq. 4.16 divides by Σ_n μ_n", "An automaton with no possible state has no activity.",
       [4, 5, 6, 7], "convention", "fdes_theory.behavior:defuzzify"),
    _c("core.beta_n1", "β = 1 for a non-zero state when N = 1", ["β = 0"],
       "eq. 4.16's level (n − 1)/(N − 1) is 0/0 for N = 1",
       "A single state is the only, hence the highest, activity.",
       [4], "convention", "fdes_theory.behavior:defuzzify"),
    _c("core.crisp_ties", "the lower event wins a tie in the crisp events of Remark 1",
       ["the higher event"], "Remark 1, eq. 4.17: 'the most possible event' fires",
       "The thesis is silent; the lower event is the conservative (less active) one.",
       [4, 5, 6], "convention", "fdes_theory.membership:crisp"),
    _c("core.step4_circle", "angles of Step 4 compared on the circle (359° and 1° are 2° apart)",
       ["plain difference"], "§4.4 Step 4: behaviours whose action angles differ by at most δ",
       "Headings are angles; a plain difference would split neighbours across ±180°.",
       [4, 5, 6, 7], "convention", "fdes_theory.behavior:arbitrate"),
    _c("core.closure_powers", "(I ∪ α)^k with k ≥ N − 1, equal to the union of max-min powers "
       "up to N", ["the union written out"], "eq. 4.6 (the power is damaged in the text)",
       "The same matrix in O(log N) products.", [4, 5, 6, 7], "numerics",
       "fdes_theory.algebra:unobservable"),
    _c("core.des_initial_state", "crisp: one-hot at the largest component of the configured state",
       ["the fuzzy state of §5.3"], "Remark 1; §5.6.2: DES gives O_a = C_a = 1",
       "§5.6.2's statement holds only for crisp states (see the errata).", [5, 6],
       "convention", "fdes_theory.behavior:initial_state"),
    _c("core.membership_shape", "piecewise linear, continuous, flat beyond the outer breakpoints",
       ["Gaussian", "trapezoids with open ends"], "§4.3.2, Fig. 4.7(b) (lost)",
       "Triangles and shoulders are what Fig. 4.7(b)'s description and §4.5.5 suggest.",
       [3, 4, 5, 6, 7], "membership", "fdes_theory.membership:PiecewiseLinear"),
    _c("core.fig47_partition", "three equal triangles on [0, 1] crossing at 0.5",
       ["other overlaps"], "§4.5.4, Example 8, Fig. 4.7(b) (lost): λ₂₁ = λ₃₂ = 0.5",
       "Example 8's overlaps fix the crossing height.", [4], "membership",
       "fdes_theory.membership:partition"),
    _c("core.example4_states",
       {"possibilities": ((0.3, 0.5, 0.7), (0.1, 0.9, 0.2)),
        "sensor_states": ((0.3, 0.3, 0.6), (0.8, 0.5, 0.5)), "behavior_state": (0.3, 0.3, 0.3)},
       ["any states reproducing the printed outputs"],
       "Example 4 prints the possibilities; Fig. 4.3, with the current states, is lost",
       "The chosen current states reproduce the printed F_ij outputs exactly with the reach "
       "structure.", [4],
       "convention", "fdes_theory.textbook:EXAMPLE4"),
    _c("core.exact_input", "a float becomes the decimal it prints as (0.35 → 7/20)",
       ["the float's binary value"], "the thesis prints decimals",
       "Exact arithmetic on the numbers as printed.", [4], "numerics", "fdes_theory:exact"),
    _c("core.combine", "mean", ["max"],
       "eq. 4.13 prints a max over j; the sentence after it and Example 4 take the mean",
       "Example 4's numbers (γ = 0.085, 0.51, 0.26) are the mean.", [4, 5, 6, 7], "reading",
       "fdes_theory.behavior:Modulator.combine"),
    _c("core.carry", "predicted", ["executed"],
       "for predicted: the notation list (lines 350–356) indexes ṡ_i(k), ṡ_ij(k) by decision "
       "cycle and has no s̃̇_i(k); §4.4 (line 1520) and §7.3 (line 2398) say the recalculated "
       "s̃̇_i are used 'to generate the modulating factors'; §7.3 (line 2391) keeps ṡ_i(k−1) "
       "and ṡ_ij(k−1) to start the next frame. For executed: line 354 calls s̃̇_i 'the "
       "modified state vector produced by Σ̃_i', line 1592 'the final activity state vector', "
       "and in supervisory control the events that occur are Σ̃_i",
       "Which F_i vector the next decision cycle starts from. The only sentence that says what "
       "is carried over (§7.3's lookup table) names the predicted vector; the text gives the "
       "executed vector one purpose, β. Both readings run in the book.", [5, 6, 7], "reading",
       "fdes_theory.behavior:Modulator.carry"),
    _c("core.rescale", "per_behavior", ["per_sensor", "none"],
       "silent: the max-product shrinks the state vectors every cycle (eq. 4.4), and the "
       "thesis's algebra unrescaled underflows within a few hundred cycles",
       "All F_ij outputs of a behaviour share one factor, F_i its own: the thesis's algebra up "
       "to positive factors, so β, Step 1 and O are exactly those of the unrescaled equations "
       "(per-F_ij rescaling would change the weights of the eq. 4.13 mean, hence γ and the "
       "Arbiter's choice); C (eq. 4.10) is computed on the rescaled states. 'none' raises "
       "FDESUnderflowError rather than lose the states silently.", [5, 6, 7], "reading",
       "fdes_theory.behavior:Modulator.rescale"),
    _c("core.step1_ties", "lower", ["higher"],
       "§4.4 Step 1 (line 1555): each behaviour is put in the state of its highest membership",
       "The thesis is silent on exact ties; the lower state is the conservative reading.",
       [5, 6, 7], "reading", "fdes_theory.behavior:Modulator.step1_ties"),
    _c("core.measured_step", "O_i and C_i measure F_i's Action-execution step",
       ["the Prediction step"], "§4.3.1 defines O and C of a step; §5.6 uses O_a, C_a",
       "The executed step is the one the robot acts on.", [5, 6, 7], "reading",
       "fdes_theory.behavior:decide"),

    # ------------------------------------------------------------------ Chapter 3
    _c("ch3.wall_follow_keep_deg", 0.0, [15.0, 90.0],
       "§3.2 (line 958): V̂_W ⟂ V̂_O 'directed towards the safe heading direction to the "
       "target'; Fig. 3.4(b): wall-follow lets the robot escape a U-shaped obstacle. How the "
       "side carries from cycle to cycle is not said",
       "0: the side chosen afresh every cycle, the plain reading, with no memory the text "
       "does not give. At the base of a U, V̂_R and V̂_O point almost opposite ways and "
       "sonar noise then flips the side from cycle to cycle. 15 (the sonar's half-beam) "
       "keeps the side near such a tie; 90 keeps it once chosen. The ch3 study runs all "
       "three.", [3], "reading", _CH3 + "wall_follow_keep_deg"),
    _c("ch3.obstacle_distance", partition(0, 2000, 3), ["partition(0, 1500, 3)",
                                                         "partition(0, 3000, 3)"],
       "§3.4.1, Fig. 3.10(a) (lost); sonar range 5 m",
       "Equal division (§4.5.5); 2 m is four robot widths, more than 10 s at 180 mm/s.",
       [3], "membership", _CH3 + "obstacle_distance"),
    _c("ch3.obstacle_angle", partition(0, 180, 3), [], "§3.4.1, Fig. 3.10(b) (lost); eq. 3.8",
       "Eq. 3.8 centres the middle set on 90°.", [3], "membership", _CH3 + "obstacle_angle"),
    _c("ch3.subgoal_distance", partition(0, 3000, 3), ["partition(0, 2000, 3)",
                                                        "partition(0, 4000, 3)"],
       "§3.4.1, Fig. 3.10(c) (lost)", "The spread of Voronoi-vertex spacings in the lab.",
       [3], "membership", _CH3 + "subgoal_distance"),
    _c("ch3.target_distance", partition(0, 4000, 3), ["1000 mm shorter or longer"],
       "§3.4.1, Fig. 3.10(e) (lost)", "One subgoal spacing beyond z₁ᴿ's range.", [3],
       "membership", _CH3 + "target_distance"),
    _c("ch3.cooperation_angle", partition(0, 180, 3), [], "§3.4.1, Fig. 3.10(d) (lost)",
       "Equal division of the angle range (§4.5.5).", [3], "membership",
       _CH3 + "cooperation_angle"),
    _c("ch3.beta_reactive", partition(0, 1, 5), [], "§3.4.1, Fig. 3.11(a) (lost); Tables 3.1",
       "Equal division; the rule tables need five output sets.", [3], "membership",
       _CH3 + "beta_reactive"),
    _c("ch3.beta_strategic", partition(0, 1, 7), [], "§3.4.1, Fig. 3.11(b) (lost); Table 3.2",
       "Equal division; the rule tables need seven output sets.", [3], "membership",
       _CH3 + "beta_strategic"),
    _c("ch3.beta_range", (0.0, 1.0), [], "eq. 3.5: β is a modulating factor",
       "A weight between none and full.", [3], "membership", _CH3 + "beta_range"),
    _c("ch3.sensitivity", {"obstacle_range_mm": (1500.0, 2000.0, 3000.0),
                           "subgoal_range_mm": (2000.0, 3000.0, 4000.0),
                           "overlap": (0.25, 0.5, 0.75)}, [],
       "Fig. 3.10–3.11 (lost)", "A narrower and a wider value of each chosen range.", [3],
       "study", "fdes_theory.apps.sensitivity:CH3_VARIATIONS"),
    _c("ch3.time_limit_s", 120.0, [300.0], "§3.4.3 reports no times beyond the figures",
       "Long enough for every successful path in the lab.", [3], "time limit",
       "fdes_theory.apps.nav_episode:CH3_TIME_LIMIT_S"),
    _c("ch3.subgoal_pick", "nearest", ["route (a misreading)"],
       "§3.2 (line 923): V̂_R is 'directed to the nearest subgoal (towards the target) with "
       "respect to current robot's position'; V̂_T to the second nearest",
       "The text's reading, as in Chapter 5.", [3], "reading",
       "fdes_theory.apps.nav_episode:CH3_SUBGOAL_PICK"),
    _c("ch3.study_factors", {"obstacle_range_mm": (1500.0, 3000.0),
                             "subgoal_range_mm": (2000.0, 4000.0), "overlap": (0.25, 0.75)},
       [], "Fig. 3.10–3.11 (lost)", "The plausible range of each chosen range; a Latin "
       "hypercube spreads the settings.", [3], "study", "fdes_theory.apps.ch3_study:FACTORS"),
    _c("ch3.study_default", {"obstacle_range_mm": 2000.0, "subgoal_range_mm": 3000.0,
                             "overlap": 0.5, "wall_follow_keep_deg": 0.0}, [],
       "Fig. 3.10–3.11 (lost)", "CH3_PARAMS's own values.", [3], "study",
       "fdes_theory.apps.ch3_study:DEFAULT"),
    _c("ch3.study_readings", {"wall_follow_keep_deg": (15.0, 90.0)}, [],
       "§3.2 (line 958): how wall-follow's side carries over is not said",
       "The other two readings of ch3.wall_follow_keep_deg, each run on the default set.",
       [3], "study", "fdes_theory.apps.ch3_study:READINGS"),
    _c("ch3.study_cases", (1, 2, 3, 4), [], "§3.4.2", "Every case.", [3], "study",
       "fdes_theory.apps.ch3_study:CASES"),
    _c("ch3.claim_rule", "a statement about one case holds when it holds for every seed",
       ["a majority of seeds"], "§3.4.3 reports single runs",
       "The strictest reading of a single reported run.", [3], "counting",
       "fdes_theory.apps.ch3_results:claims"),
    _c("ledger.trial_rule", 0.5, [0.8, 1.0],
       "the thesis reports one run per case and coordinator (Tables 5.1, 6.2 count 10 trials)",
       "A statement about single runs holds for a setting when it holds in more than half of "
       "its seeded trials.", [5, 7], "counting", "fdes_theory.claims:TRIAL_RULE"),

    # ------------------------------------------------------------------ Chapters 3 and 5: lab
    # The lab's free values are calibrated on the unmodulated coordinator only (issue 14):
    # apps.calibration's staged grids against Table 5.1's unmodulated row, frozen in
    # apps.cases.CALIBRATED before any other coordinator ran on the lab.
    _c("lab.map", "a 9 m × 12 m walled room, furniture along the walls only, route on its "
       "long axis", ["the earlier five-piece layout (twice as cluttered: the unmodulated robot "
                     "kept 1.1–1.2 m where Table 5.1 has 2.4–2.7 m)",
                     "an open-sided room: 9 m × 12 m is the laser map's extent, not the walls' "
                     "(not built: a prototype with the walls 1–4 m beyond the map still gave "
                     "Case I's unmodulated D_obs 1.46–1.67 m on 2 seeds; the box on the path, "
                     "not the walls, keeps it below Table 5.1's 2.39 m)"],
       "Fig. 3.2 (lost); §3.2 (line 921): 9 m × 12 m; §5.5: the same lab for every case",
       "The thesis's unmodulated robot keeps 2.4–2.7 m from everything in the open cases: a "
       "sparse lab.", [3, 5], "map", "fdes_theory.apps.cases:lab"),
    _c("lab.furniture", ((400.0, 7000.0, 800.0, 2400.0), (8500.0, 4000.0, 1000.0, 1200.0),
                         (1700.0, 11600.0, 2400.0, 800.0), (7200.0, 500.0, 2000.0, 1000.0)),
       ["none (walls only: the route's clearance changes by 4 mm)"], "Fig. 3.2 (lost)",
       "Four pieces against the walls, none on the route; the planner's Voronoi roadmap runs "
       "between them.", [3, 5], "map", _LAB + "furniture"),
    _c("lab.route_length_mm", 7800.0, [8000.0, 8200.0],
       "Table 5.1: the unmodulated D_tra is 8.2–8.7 m", "Calibrated (stage I).", [3, 5], "map",
       _LAB + "route_length_mm"),
    _c("lab.calibrated", {"route_length_mm": 7800.0, "case1_box_mm": 600.0,
                          "case1_offset_mm": 200.0, "case1_at": 0.35, "case2_u_depth_mm": 2400.0,
                          "case2_u_width_mm": 1500.0, "case2_offset_mm": 400.0,
                          "case2_box_mm": 700.0, "case2_at": 0.6, "case3_gap_mm": 900.0,
                          "case3_wall_mm": 1000.0, "case3_offset_mm": 0.0, "case3_at": 0.1},
       [], "Table 5.1's unmodulated row (lines ~1966–1984)",
       "What calibration.search found on the unmodulated coordinator (screened on seeds 0–2, "
       "confirmed on 0–9).", [3, 5],
       "map", "fdes_theory.apps.cases:CALIBRATED"),
    _c("lab.start", (4500.0, 2100.0, 90.0), [], "Fig. 3.2 (lost)",
       "On the room's long axis, facing the goal; symmetric about the centre with the goal.",
       [3, 5], "map", "fdes_theory.apps.cases:START"),
    _c("lab.goal", (4500.0, 9900.0), [], "Fig. 3.2 (lost)", "See lab.start.", [3, 5], "map",
       "fdes_theory.apps.cases:GOAL"),
    _c("lab.clearance_mm", 450.0, [], "§3.2 (line 921): 'obstacles are outgrown by an amount "
       "equal to the width of the robot'",
       "Half the robot's width (250 mm) plus a 200 mm margin.", [3, 5], "map",
       "fdes_theory.apps.cases:CLEARANCE_MM"),
    _c("lab.subgoal_spacing_mm", 1000.0, [], _ROUTE_TEXT,
       "About two robot lengths between subgoals after thinning the Voronoi route.", [3, 5],
       "map", "fdes_theory.apps.cases:SUBGOAL_SPACING_MM"),
    _c("lab.route_on_roadmap", "the route runs on the Voronoi roadmap all the way",
       ["a direct start–goal link when they see each other (the route is then the goal "
        "alone)"], "§3.2 (line 921): 'The Voronoi vertices within the optimum path are "
                   "considered as subgoals'",
       "Every subgoal is a Voronoi vertex, as the text has them.", [3, 5], "map",
       "fdes_theory.apps.cases:route"),
    _c("lab.subgoal_radius_mm", 400.0, ["a radius growing with the distance travelled (§5.8)"],
       "§5.8, Fig. 5.17: a radius around a subgoal within which it counts as reached",
       "Chapter 3: the robot's half-diagonal plus a margin (Chapter 5: NavParams).", [3],
       "map", "fdes_theory.apps.nav_episode:SUBGOAL_RADIUS_MM"),
    _c("lab.case1_box_mm", 600.0, [400.0], "§5.5: 'A box ... is placed on the safe path'",
       "Calibrated (stage I).", [5], "scene", _LAB + "case1_box_mm"),
    _c("lab.case1_at", 0.35, [0.1, 0.2, 0.5, 0.65, 0.8, 0.9], "§5.5; Fig. 5.8(a) (lost)",
       "Calibrated (stage I): the middle of the route's segment at 35 % of its length.", [5],
       "scene", _LAB + "case1_at"),
    _c("lab.case1_offset_mm", 200.0, [0.0], "§5.5: 'on the safe path'",
       "Calibrated (stage I); centred on the route the unmodulated robot jams against it.", [5],
       "scene", _LAB + "case1_offset_mm"),
    _c("lab.case2_u_width_mm", 1500.0, [1200.0], "§5.5: 'A U-shaped obstacle is placed at the "
       "initial position of the robot'", "Calibrated (stage II).", [5], "scene",
       _LAB + "case2_u_width_mm"),
    _c("lab.case2_u_depth_mm", 2400.0, [1200.0], "§5.5", "Calibrated (stage II).", [5],
       "scene", _LAB + "case2_u_depth_mm"),
    _c("lab.case2_u_mouth_deg", 0.0, [90.0, 180.0], "§5.5 (the U's orientation is not given)",
       "The mouth towards the goal: in earlier grids, facing sideways or away, the U never let "
       "the unmodulated robot out (Table 5.1 has it arrive).", [5], "scene",
       _LAB + "case2_u_mouth_deg"),
    _c("lab.case2_box_mm", 700.0, [400.0], "§5.5: 'a second obstacle is positioned on "
       "the way'", "Calibrated (stage II).", [5], "scene", _LAB + "case2_box_mm"),
    _c("lab.case2_at", 0.6, [0.3, 0.9], "§5.5", "Calibrated (stage II): between the U and "
       "the goal.", [5], "scene",
       _LAB + "case2_at"),
    _c("lab.case2_offset_mm", 400.0, [200.0], "§5.5", "Calibrated (stage II).", [5], "scene",
       _LAB + "case2_offset_mm"),
    _c("lab.case3_gap_mm", 900.0, [700.0, 1100.0], "§5.5: 'forced to pass through a narrow "
       "passage'", "Calibrated (stage III): 400 mm wider than the robot.", [5], "scene",
       _LAB + "case3_gap_mm"),
    _c("lab.case3_wall_mm", 1000.0, [1800.0], "§5.5", "Calibrated (stage III).", [5], "scene",
       _LAB + "case3_wall_mm"),
    _c("lab.case3_at", 0.1, [0.25, 0.5, 0.75, 0.9], "§5.5; Fig. 5.8(c) (lost)",
       "Calibrated (stage III).",
       [5], "scene", _LAB + "case3_at"),
    _c("lab.case3_offset_mm", 0.0, [500.0], "§5.5", "Calibrated (stage III).", [5], "scene",
       _LAB + "case3_offset_mm"),
    _c("lab.cases_ch5", "I: a box by the path; II: a U around the start and a second box; "
       "III: a passage across the route; moving: an obstacle that approaches (§5.7)",
       [], "§5.5: the three cases; §5.7: the moving obstacle",
       "Placed relative to the planned route (LabParams); the moving obstacle as before.", [5],
       "map", "fdes_theory.apps.cases:ch5_case"),
    _c("lab.cases_ch3", "I: a U on the way; II: two boxes 700 mm apart; III: a wall ending in a "
       "block; IV: a 900 mm corridor", [], "§3.4.2: the four cases, in the lab of Fig. 3.2",
       "Placed relative to the planned route of the calibrated lab.", [3],
       "map", "fdes_theory.apps.cases:ch3_case"),
    _c("lab.calibration_grids", {
        "I": {"route_length_mm": (7800.0, 8000.0, 8200.0), "case1_box_mm": (400.0, 600.0),
              "case1_offset_mm": (0.0, 200.0),
              "case1_at": (0.1, 0.2, 0.35, 0.5, 0.65, 0.8, 0.9)},
        "II": {"case2_u_depth_mm": (1200.0, 2400.0, 3600.0),
               "case2_u_width_mm": (1200.0, 1500.0), "case2_offset_mm": (200.0, 400.0),
               "case2_box_mm": (400.0, 700.0), "case2_at": (0.3, 0.6, 0.9)},
        "III": {"case3_gap_mm": (700.0, 900.0, 1100.0), "case3_wall_mm": (1000.0, 1800.0),
                "case3_offset_mm": (0.0, 500.0), "case3_at": (0.1, 0.25, 0.5, 0.75, 0.9)}},
       [], "Table 5.1's unmodulated row; §5.5's case descriptions",
       "A few values per case, each within what §5.5 describes.", [3, 5], "study",
       "fdes_theory.apps.calibration:GRIDS"),
    _c("lab.calibration_tolerance", {"D_obs_mm": 0.2, "D_tra_mm": 0.1, "t_nav_s": 0.15,
                                     "COL": 0.75}, [],
       "Table 5.1 (one run per cell; Case I's 8204 mm in 43.953 s is 187 mm/s, above §5.5's "
       "180 mm/s)", "Relative for the distances and the time, absolute for contacts per trial; "
       "t_nav must admit Case I's impossible speed.", [3, 5], "study",
       "fdes_theory.apps.calibration:TOLERANCE"),
    _c("lab.calibration_loss", "Σ relative errors of D_obs, D_tra, t_nav + |ΔCOL|/max(COL, 1) "
       "+ 10 × the share of trials not reaching", ["weighted errors"],
       "§5.6.1: the unmodulated robot reached the goal in every case",
       "Every metric counts alike; a lab the unmodulated robot cannot cross is out.", [3, 5],
       "study", "fdes_theory.apps.calibration:loss"),
    _c("ch5.d_obs_reading", "the nearest sonar reading, from the robot's position",
       ["the distance from the robot's position to the nearest obstacle the case adds "
        "(§5.5's box, U or passage; walls and furniture left out), from the map"],
       "§5.5 (line 1909): D_obs(k) is 'the distance to the nearest obstacle in the k-th "
       "decision cycle'; §3.2: obstacles are sensed by the sonar ring",
       "What the thesis's robot could measure itself. The other reading fits Table 5.1's "
       "unmodulated D_obs better on the calibrated lab (the Chapter 5 page gives both); the "
       "lab was calibrated under this one.", [3, 5], "counting",
       "fdes_theory.apps.nav_episode:run_episode"),

    # ------------------------------------------------------------------ Chapter 5
    _c("ch5.subgoal_pick", "nearest", ["route (the next two in route order: a misreading)"],
       "§5.2 (lines 1781–1784): V₂ 'directed to the nearest subgoal with respect to the "
       "current robot's position', V₁ to the second nearest; 'the available closest Voronoi "
       "vertex is redefined as the next subgoal'",
       "The text's reading; in route order z₁₂ = D₂ − D₁ was negative in 42–69 % of cycles.",
       [3, 5], "reading", _NAV + "subgoal_pick"),
    _c("ch5.obstacle_origin", "robot", ["transducer (the raw range: a misreading)"],
       "eq. 3.3 (line 955) and §5.3 (line 1822): 'distance to the closest obstacle with "
       "respect to current robot's position'",
       "The text's reading: ranges converted to the robot's centre (≈ 250 mm more).", [5],
       "reading", _NAV + "obstacle_origin"),
    _c("ch5.carry", "predicted", ["executed"], "see core.carry",
       "The project-wide reading (core.carry), the same in Chapters 5, 6 and 7; the claims "
       "study varies it.", [5], "reading", _NAV + "carry"),
    _c("ch5.rescale", "per_behavior", ["per_sensor", "none (underflows within ~100 cycles)"],
       "see core.rescale; the thesis's runs last thousands of cycles, so some rescaling was "
       "used", "The project-wide reading (core.rescale): the thesis's algebra up to a factor "
       "per behaviour. Per-F_ij rescaling is not scale-free: eq. 4.13 averages F_ij outputs, "
       "so it changes γ, hence β and the Arbiter's choice. The claims study varies it.",
       [5], "reading", _NAV + "rescale"),
    _c("ch5.step1_ties", "lower", ["higher"], "see core.step1_ties",
       "The project-wide reading (core.step1_ties); the claims study varies it.", [5],
       "reading", _NAV + "step1_ties"),
    _c("ch5.obstacle_mm", (600.0, 2400.0), [(300.0, 1500.0), (600.0, 5000.0)],
       "Fig. 5.4 (lost); §4.5.5: divide each range equally; §6.4 (line 2260): 30 pix = 600 mm "
       "is 'near'; Table 5.1: the unmodulated D_obs of the open Case I is 2388 mm; sonar 5 m",
       "f₁₁'s low peak at §6.4's 600 mm, its high peak at the distance the robot cruises at "
       "(Table 5.1's unmodulated row, never the FDES row).", [5], "membership",
       _NAV + "obstacle_mm"),
    _c("ch5.subgoal_gap_mm", (0.0, 1000.0), [(0.0, 500.0), (0.0, 1500.0)],
       "§5.3, Fig. 5.4 (lost): z₁₂ = D₂ − D₁",
       "With the nearest subgoals picked by distance, 0 ≤ D₂ − D₁ ≤ the subgoal spacing.", [5],
       "membership", _NAV + "subgoal_gap_mm"),
    _c("ch5.angle_deg", (0.0, 180.0), [(15.0, 180.0), (30.0, 180.0)],
       "§5.3, Fig. 5.4 (lost): z₁₃, z₂₃; δ = 15° (§5.3, §6.4)",
       "The whole range of an angle between two headings, divided equally.", [5],
       "membership", _NAV + "angle_deg"),
    _c("ch5.overlap", 0.2, [0.3, 0.45],
       "§5.3's L: l₁₂ = 0.4 gives λ = 0.2 through eq. 4.18; l₁₃ = 0.8 gives λ ≈ 0.45 "
       "through eq. 4.19", "The overlap the printed l₁₂ implies.", [5], "membership",
       _NAV + "overlap"),
    _c("ch5.detect_mm", math.inf, [1000.0, 2000.0],
       "eq. 3.3 sums over the obstacle points detected in a cycle",
       "Every echo shorter than the sonar's range is a detected point.", [5], "reading",
       _NAV + "detect_mm"),
    _c("ch5.t_p_min_s", 0.01, [], "§5.5: t_p = 50 ms", "A decision cycle is never shorter "
       "than one physics step.", [5], "numerics", _NAV + "t_p_min_s"),
    _c("ch5.subgoal_radius", "growing", ["fixed"],
       "§5.8 (lines 2107–2113): 'In the navigation experiments presented in this work, this "
       "problem has been partially compensated by increasing the radius of uncertainty'",
       "The Table 5.1 runs grew the radius with the distance travelled.", [5], "reading",
       _NAV + "subgoal_radius"),
    _c("ch5.subgoal_radius_mm", 400.0, [], "§5.8, Fig. 5.17 (lost)",
       "The radius at the start: the robot's half-diagonal plus a margin.", [5], "map",
       _NAV + "subgoal_radius_mm"),
    _c("ch5.radius_slope", 0.015, [0.0, 0.012], "§5.8, Fig. 5.17 (lost): 25 observations, least "
       "squares", "calibration.fit_radius_slope: the lab robot's odometry error per mm driven, "
       "25 observations of the unmodulated runs.", [5], "noise", _NAV + "radius_slope"),
    _c("ch5.time_limit_factor", 2.0, [1.5, 3.0],
       "Table 5.1: the longest successful t_nav per case (81.9, 153.4, 86.6 s)",
       "An episode fails after twice the thesis's slowest success in its case.", [5],
       "time limit", _NAV + "time_limit_factor"),
    _c("ch5.moving_time_limit_s", 120.0, [], "§5.7, Fig. 5.13: no time is given",
       "Long enough for several approaches of the moving obstacle.", [5], "time limit",
       "fdes_theory.apps.nav_episode:MOVING_TIME_LIMIT_S"),
    _c("ch5.quick_time_limit_s", 20.0, [], "none (the tests' FDES_QUICK flag)",
       "Short runs under test; stored studies never use it.", [3, 5], "time limit",
       "fdes_theory.apps.nav_episode:QUICK_TIME_LIMIT_S"),
    _c("ch5.sensitivity", {"obstacle_mm": ((300.0, 1500.0), (600.0, 2400.0), (600.0, 5000.0)),
                           "subgoal_gap_mm": ((0.0, 600.0), (0.0, 1000.0), (0.0, 1500.0)),
                           "overlap": (0.2, 0.3, 0.45), "detect_mm": (1000.0, 2000.0, math.inf)},
       [], "Fig. 5.4 (lost)", "A narrower and a wider value of each chosen range (one at a "
       "time; the claims study varies them jointly).", [5], "study",
       "fdes_theory.apps.sensitivity:VARIATIONS"),
    _c("ch5.study_factors", {"obstacle_low_mm": (300.0, 900.0),
                             "obstacle_high_mm": (1500.0, 5000.0),
                             "subgoal_gap_mm": (500.0, 1500.0), "angle_low_deg": (0.0, 30.0),
                             "overlap": (0.2, 0.45), "subgoal_radius": ("growing", "fixed")},
       [], "Fig. 5.4 (lost): the sonar's 5 m, §6.4's 600 mm and 15°, δ = 15°, §5.3's L; §5.8",
       "The plausible range of each lost choice; a Latin hypercube spreads the settings "
       "(the engine's options join when the engine has them).", [5], "study",
       "fdes_theory.apps.nav_study:FACTORS"),
    _c("ch5.study_cases", (1, 2, 3), [], "Table 5.1", "Every case of the table.", [5],
       "study", "fdes_theory.apps.nav_study:CASES"),
    _c("ch5.study_moving_case", 4, [], "§5.7, Fig. 5.13", "The moving obstacle's case.", [5],
       "study", "fdes_theory.apps.nav_study:MOVING"),
    # ------------------------------------------------------------------ the robot (3, 5, 6)
    _c("robot.length_mm", 500.0, [508.0], "§5.5: a Pioneer 3-AT",
       "A square body close to the P3-AT's 508 × 497 mm.", [3, 5, 6], "robot",
       _ROBOT + "length_mm"),
    _c("robot.width_mm", 500.0, [497.0], "§5.5: a Pioneer 3-AT", "See robot.length_mm.",
       [3, 5, 6], "robot", _ROBOT + "width_mm"),
    _c("robot.mass_kg", 20.0, [32.0], "§5.5 names a Pioneer 3-AT; only §6.5 (line 2271) gives "
       "a mass, 32 kg, for the pulling robot",
       "The P3-AT's 12 kg plus a payload for Chapters 3 and 5; Chapter 6's robot is built at "
       "§6.5's 32 kg (ch6.robot_mass_kg).", [3, 5], "robot", _ROBOT + "mass_kg"),
    _c("robot.max_speed_mm_s", 700.0, [], "P3-AT firmware limit",
       "Commands are clipped as the firmware does; the thesis's 180 mm/s is below it.",
       [3, 5, 6], "robot", _ROBOT + "max_speed_mm_s"),
    _c("robot.max_omega_deg_s", 300.0, [], "ARIA's rotational limit",
       "Admits the thesis's Ω = θ up to 180°/s.", [3, 5, 6], "robot",
       _ROBOT + "max_omega_deg_s"),
    _c("robot.sonar_mounts", None, ["the 8 front sonars only"],
       "§5.5 (line 1887): a Pioneer 3-AT 'equipped with a sonar ring'; the ring's size is "
       "not printed",
       "None: ARIA's P3-AT mounts (8 front, 8 rear), pushed onto the body edge. The front 8 "
       "alone were tried on the calibrated lab's unmodulated row (seeds 0-2): D_obs I 1867, "
       "II 1702, III 2567 mm against Table 5.1's 2388, 878, 2671; Case II's U behind the "
       "start goes unseen.", [3, 5, 6], "robot",
       _ROBOT + "sonar_mounts"),
    _c("robot.sonar_aria", ((147, -136, -90), (193, -119, -50), (227, -79, -30),
                            (245, -27, -10), (245, 27, 10), (227, 79, 30), (193, 119, 50),
                            (147, 136, 90), (-144, 136, 90), (-189, 119, 130),
                            (-223, 79, 150), (-241, 27, 170), (-241, -27, -170),
                            (-223, -79, -150), (-189, -119, -130), (-144, -136, -90)), [],
       "§5.5: the P3-AT", "ARIA's parameter file for the P3-AT.", [3, 5, 6], "robot",
       "fdes_theory.sim.robot:P3AT_SONAR_ARIA"),
    _c("robot.sonar_range_mm", 5000.0, [], "the Polaroid sonar's 5 m range",
       "No echo reads the range.", [3, 5, 6], "robot", _ROBOT + "sonar_range_mm"),
    _c("robot.beam_half_width_deg", 15.0, [], "a Polaroid beam is about 30° wide",
       "The first echo within ±15°.", [3, 5, 6], "robot", _ROBOT + "beam_half_width_deg"),
    _c("robot.rays_per_beam", 5, [3], "—", "Five rays resolve a 30° beam at lab distances.",
       [3, 5], "numerics", _ROBOT + "rays_per_beam"),
    _c("robot.range_sd_mm", 10.0, [0.0, 50.0], "the thesis gives no sonar noise",
       "Plausible for a Polaroid sonar.", [3, 5, 6], "noise", _ROBOT + "range_sd_mm"),
    _c("robot.dropout_prob", 0.02, [0.0, 0.25], "§5.7 names faulty sensing, gives no rates",
       "A rare lost echo.", [3, 5, 6], "noise", _ROBOT + "dropout_prob"),
    _c("robot.spurious_prob", 0.01, [0.0, 0.25], "§5.7 names faulty sensing, gives no rates",
       "A rare short echo.", [3, 5, 6], "noise", _ROBOT + "spurious_prob"),
    _c("robot.odo_trans_sd_mm_per_m", 10.0, [20.0], "the thesis gives no odometry error",
       "Plausible for gyro-corrected odometry.", [3, 5, 6], "noise",
       _ROBOT + "odo_trans_sd_mm_per_m"),
    _c("robot.odo_rot_sd_deg_per_rev", 2.0, [4.0], "the thesis gives no odometry error",
       "Plausible for gyro-corrected odometry.", [3, 5, 6], "noise",
       _ROBOT + "odo_rot_sd_deg_per_rev"),
    _c("robot.odo_heading_bias_deg_per_m", 0.2, [0.4], "the thesis gives no odometry error",
       "A small systematic drift (unequal wheels).", [3, 5, 6], "noise",
       _ROBOT + "odo_heading_bias_deg_per_m"),
    _c("robot.dead_sonars", (), [], "§5.7", "A fault to inject; none by default.", [5, 6],
       "noise", _ROBOT + "dead_sonars"),
    _c("robot.odo_slip", 0.0, [0.1], "§5.7", "A fault to inject; none by default.", [5, 6],
       "noise", _ROBOT + "odo_slip"),
    _c("sim.contact_gap_s", 0.1, ["one collision per obstacle and trial"],
       "Table 5.1, Table 6.2 count collisions (COL); §5.5, §6.5 describe them at points p₁, p₂",
       "A new contact counts after 0.1 s of separation; the tables also give the trials "
       "with any collision, the count closest to the thesis's events at p₁, p₂.",
       [3, 5, 6], "counting", "fdes_theory.sim.world:_EPISODE_GAP_S"),
    _c("sim.wall_thickness_mm", 200.0, [], "—", "The room's walls are solid 200 mm slabs.",
       [3, 5, 6], "map", "fdes_theory.sim.world:_WALL_THICKNESS_MM"),
    _c("sim.ray_backoff_mm", 20.0, [], "—",
       "Rays start 20 mm inside the transducer so a touching wall still echoes.", [3, 5, 6],
       "numerics", "fdes_theory.sim.world:_RAY_BACKOFF_MM"),
    _c("sim.straight_rad", 1e-9, [], "§5.5, R_cur: a straight step has no finite radius",
       "Steps turning less than this count as straight (infinite radius).", [3, 5],
       "numerics", "fdes_theory.sim.metrics:STRAIGHT_RAD"),
    _c("sim.planner_links", 6, [], "§5.2: a Voronoi graph of the known map",
       "Each Voronoi vertex is also joined to its six nearest visible neighbours.", [3, 5, 6],
       "numerics", "fdes_theory.sim.planner:_LINKS"),

    # ------------------------------------------------------------------ §5.8 localisation
    _c("loc.wall_mm", 150.0, [], "§5.8, Fig. 5.14 (lost): an office floor",
       "Office partition walls.", [5], "map", _LOC + "wall_mm"),
    _c("loc.door_mm", 1400.0, [], "Fig. 5.14 (lost)", "A double door.", [5], "map",
       _LOC + "door_mm"),
    _c("loc.doors_open", False, [True], "Fig. 5.14 (lost)",
       "Open rooms let the coordinator's wandering, not the localiser, decide the runs.", [5],
       "map", _LOC + "doors_open"),
    _c("loc.start", (11000.0, 8200.0, 0.0), [], "Fig. 5.14 (lost)", "In corridor A.", [5],
       "map", _LOC + "start"),
    _c("loc.goal", (21000.0, 16200.0), [], "Fig. 5.14 (lost)", "In corridor B.", [5], "map",
       _LOC + "goal"),
    _c("loc.clearance_mm", 450.0, [], "§5.2", "As the lab's.", [5], "map",
       _LOC + "clearance_mm"),
    _c("loc.subgoal_spacing_mm", 2000.0, [], _ROUTE_TEXT, "Corridors are long and straight.",
       [5], "map", _LOC + "subgoal_spacing_mm"),
    _c("loc.subgoal_radius_mm", 400.0, [], "§5.8, Fig. 5.17", "As the lab's.", [5], "map",
       _LOC + "subgoal_radius_mm"),
    _c("loc.odo_trans_sd_mm_per_m", 20.0, [10.0], "§5.8: odometry drifts; no numbers",
       "A P3-AT without gyro.", [5], "noise", _LOC + "odo_trans_sd_mm_per_m"),
    _c("loc.odo_rot_sd_deg_per_rev", 4.0, [2.0], "§5.8", "A P3-AT without gyro.", [5],
       "noise", _LOC + "odo_rot_sd_deg_per_rev"),
    _c("loc.odo_heading_bias_deg_per_m", 0.4, [0.2], "§5.8", "A P3-AT without gyro.", [5],
       "noise", _LOC + "odo_heading_bias_deg_per_m"),
    _c("loc.search_xy_mm", 600.0, [], "§5.8: a GA (ref. [112]) matches the scan",
       "Differential evolution searches ±600 mm around the corrected pose.", [5],
       "numerics", _LOC + "search_xy_mm"),
    _c("loc.search_theta_deg", 8.0, [], "§5.8", "±8° around the corrected heading.", [5],
       "numerics", _LOC + "search_theta_deg"),
    _c("loc.range_cap_mm", 500.0, [], "§5.8", "A residual counts at most 500 mm (outliers).",
       [5], "numerics", _LOC + "range_cap_mm"),
    _c("loc.popsize", 10, [], "§5.8", "scipy's convention, per parameter.", [5], "numerics",
       _LOC + "popsize"),
    _c("loc.maxiter", 30, [], "§5.8", "Enough to converge within the search box.", [5],
       "numerics", _LOC + "maxiter"),
    _c("loc.trace_steps", 48, [], "§5.8", "Sphere-tracing iterations per predicted ray.", [5],
       "numerics", _LOC + "trace_steps"),
    _c("loc.radius_degree", 1, [2], "§5.8, Fig. 5.17: a fitted model of the error radius",
       "A straight line fits the 25 observations.", [5], "numerics", _LOC + "radius_degree"),
    _c("loc.time_limit_s", 300.0, [], "§5.8 gives no time", "As Chapter 5.", [5],
       "time limit", _LOC + "time_limit_s"),

    # ------------------------------------------------------------------ Chapter 6
    _c("ch6.carry", "predicted", ["executed"],
       "For the predicted vector: the notation list indexes only the expected vectors by "
       "decision cycle, 'ṡ_i(k): the expected fuzzy state vector of F_i at the k-th decision "
       "cycle' (lines 355–356), while s̃̇_i is 'the modified state vector produced by Σ̃_i' "
       "(line 354); §7.3 keeps 'the output states ṡ_i(k−1) and ṡ_ij(k−1)' to initialise the "
       "next frame (line 2391); §4.4: 'The Action execution stage uses Σ̃_i to recalculate the "
       "behavioral states s̃̇_i, which are further used to generate the modulating factors β_i' "
       "(line 1520), and 'The activity state ... is then defuzzified using (4.16)' (line 1592). "
       "For the executed vector: Theorem 1's proof, 'the FDES F_i recalculates the output state "
       "vector' (line 1535); Step 5, 'The modified event matrices in turn alter the state "
       "prediction' (line 1579); 'the final activity state vector' (line 1592)",
       "The text names the executed vector only as an input of β; the one vector it keeps "
       "from cycle to cycle (§7.3's lookup table) is the expected ṡ. The same reading serves "
       "Chapters 5–7. Carrying the executed vector instead locks the Arbiter's choices in: a "
       "behaviour that does not cooperate with the winner is pushed towards low every cycle "
       "and Fig. 6.2 lets it climb one state a cycle, so its prediction seldom reaches high; "
       "near the anchor, anchor-object then seldom reaches the highest activity that fires it "
       "(the Chapter 6 page shows the cycles).",
       [6], "reading", _PULL + "carry"),
    _c("ch6.rescale", "per_behavior", ["per_sensor"],
       "silent (see core.rescale)",
       "The project-wide reading (core.rescale): one factor for all F_ij outputs of a "
       "behaviour, so the eq. 4.13 mean sees them in the unrescaled algebra's proportions. "
       "The Chapter 6 study also runs per_sensor (the earlier default) at the default ranges.",
       [6], "reading", _PULL + "rescale"),
    _c("ch6.far_goal_pix", 50.0, [30.0, 90.0],
       "§6.3, Fig. 6.3 (lost); §6.4: 'The threshold values are chosen as the peak values of "
       "MFs' (line 2267), so 10 pix is a peak of f₁₁",
       "z₁₁, z₂₂ range 10–50 pix (200–1000 mm), equal division (§4.5.5); 30 and 90 pix "
       "bracket it in the study.", [6], "membership", _PULL + "far_goal_pix"),
    _c("ch6.far_object_pix", 90.0, [60.0, 150.0],
       "§6.3, Fig. 6.3 (lost); §6.4: 30 pix is a peak (line 2267)",
       "z₄₁, z₅₁, z₆₁ range 30–90 pix (600–1800 mm); 60 and 150 pix bracket it in the study.",
       [6], "membership", _PULL + "far_object_pix"),
    _c("ch6.angle_deg", (0.0, 30.0), [(15.0, 90.0), (15.0, 180.0)],
       "§6.3, Fig. 6.3 (lost); §6.4: 15° is a peak (line 2267)",
       "Medium at 15°; the alternatives make 15° the peak of the aligned end instead.", [6],
       "membership", _PULL + "angle_deg"),
    _c("ch6.overlap", 0.2, [], "Fig. 6.3 (lost)", "As in Chapter 5.", [6], "membership",
       _PULL + "overlap"),
    _c("ch6.degrees", 0.8, [], "§6.3 prints no d_e", "As in Chapter 5 (§5.3).", [6],
       "membership", _PULL + "degrees"),
    _c("ch6.L", ((0, 0.4, 0.8), (0.4, 0, 0.4), (0.8, 0.4, 0)), [], "§6.3 prints no L",
       "As in Chapter 5 (§5.3).", [6], "membership", _PULL + "L"),
    _c("ch6.W", ((0, 0, 1), (0, 0, 0), (1, 0, 0)), [], "§6.3 prints no W",
       "As in Chapter 5 (§5.3).", [6], "membership", _PULL + "W"),
    _c("ch6.unseen_align_deg", 180.0, [0.0],
       "§6.3: z₂₁ = abs(∠V₃ − ∠V₅) (line 2203); §6.2: V₃ 'is directed to the anchor ... "
       "detected using the pan-tilt camera' (line 2168); no V₃ is defined while the anchor is "
       "not in view",
       "An unseen anchor is taken as not aligned (the largest angle), so go-to-anchor and "
       "anchor-object stay low and swirl-object high until the tape is seen. The alternative 0° "
       "(V₃ falling back to V₅) would call an unseen anchor aligned.", [6], "reading",
       _PULL + "unseen_align_deg"),
    _c("ch6.anchor_memory_s", 1.0, [0.25, 3.0],
       "§6.2–6.3: the anchor is found by the camera (lines 2168, 2203); §6.5: a camera frame "
       "every 250 ms (line 2271)",
       "A sighting of the anchor is trusted for 1 s (four frames), so one missed frame does not "
       "reset z₂₁ and z₂₂ to 'unseen'.", [6], "reading", _PULL + "anchor_memory_s"),
    _c("ch6.search_pan_deg", (0.0, 40.0, -40.0, 80.0, -80.0, 120.0, -120.0, 160.0, -160.0),
       [()],
       "§6.2 (line 2170): 'It is assumed that at the start of navigation, the object is always "
       "within the field-of-view of the camera. If the object is occluded with dynamic "
       "obstacles, the robot uses the previously calculated V5 until the object reappears in "
       "its field of view'",
       "The thesis keeps the last V₅ and assumes the box reappears; the simulated robot can "
       "turn the box out of the camera's 60° view, so while it is lost the camera tries these "
       "pans in turn around the remembered bearing (V₅ keeps its last value meanwhile). () is "
       "the thesis's assumption, no search.", [6], "reading", _PULL + "search_pan_deg"),
    _c("ch6.box_echo_margin_mm", 150.0, [None, 300.0],
       "§6.5 (line 2304): 'The range data corresponding to the target object is identified by "
       "correlating the orientation obtained from the vision data'",
       "The sonars whose beams overlap the camera's view of the box are the box's; near the "
       "box the sonars' mounts see it at other angles than the camera does (parallax), so an "
       "echo within 150 mm of the believed box's footprint is also taken as the box (not an "
       "obstacle for swirl-obstacle). None: the bearing correlation alone.", [6], "reading",
       _PULL + "box_echo_margin_mm"),
    _c("ch6.collision_rule", "contact episodes: a new one after 0.1 s touching nothing; also "
       "reported as trials with any collision and, per episode, a wall or an obstacle (the "
       "robot's body within 30 mm of a wall at the end of the cycle it began in)",
       ["trials with a collision", "episodes at the obstacle only"],
       "Table 6.2 (line 2311) counts 'No. of collisions' over 10 trials; line 2315: 'With "
       "perceptual sequencing method the robot collided with the obstacle at p1. This happened "
       "due to faulty range measurements'",
       "The thesis does not say how a collision is counted; a robot stuck against a wall "
       "touches it again and again, so Table 6.2 is given both as episodes and as trials with "
       "a collision.", [6], "counting", "fdes_theory.apps.pull_episode:run_pull"),
    _c("ch6.anchor_trigger", "anchor-object fires when F₂ is in its top state and β₂ is the "
       "largest weight; one 3000 ms cycle then steers at the anchor, and object-anchored occurs "
       "whether or not the tape held", ["F₂ in its top state alone"],
       "§6.3 (line 2205): 'This behavior occurs only one time, and is activated when it reaches "
       "the highest activity. The corresponding decision cycle is extended until the robot "
       "anchors itself'; §6.5: T_p = 3000 ms (line 2271)",
       "'Highest activity' read as the top state of F₂ with the largest β of the modulator.",
       [6], "reading", "fdes_theory.apps.pull_episode:FDESCoordinator.decide"),
    _c("ch6.sonar_rays", 3, [5], "—", "Three rays per beam are cheaper and enough here.", [6],
       "numerics", _PULL + "sonar_rays"),
    _c("ch6.pix_mm", 20.0, [], "§6.4 prints thresholds in pixels; §5.8: 35.1 m ↔ 1755 pix",
       "The only scale the thesis gives.", [6], "reading", "fdes_theory.apps.pulling:PIX_MM"),
    _c("ch6.pix_mm_sequencing", 20.0, [], "§6.4", "As ch6.pix_mm.", [6], "reading",
       "fdes_theory.apps.sequencing:PIX_MM"),
    _c("ch6.room", (8000.0, 8000.0), [], "Fig. 6.6 (lost): the rooms of the cases",
       "An 8 m square room.", [6], "map", "fdes_theory.apps.pull_cases:ROOM"),
    _c("ch6.start", (4800.0, 3000.0, 180.0), [], "Fig. 6.6 (lost)", "Facing the box.", [6],
       "map", "fdes_theory.apps.pull_cases:START"),
    _c("ch6.box_pose", (2300.0, 3000.0, 150.0), [], "Fig. 6.6 (lost)",
       "The anchor faces −30°, away from the robot.", [6], "map",
       "fdes_theory.apps.pull_cases:BOX_POSE"),
    _c("ch6.goal", (5800.0, 5800.0), [], "Fig. 6.6 (lost)", "Across the room.", [6], "map",
       "fdes_theory.apps.pull_cases:GOAL"),
    _c("ch6.clearance_mm", 450.0, [], "§5.2", "As the lab's.", [6], "map",
       "fdes_theory.apps.pull_cases:CLEARANCE_MM"),
    _c("ch6.subgoal_spacing_mm", 1000.0, [], _ROUTE_TEXT, "As the lab's.", [6], "map",
       "fdes_theory.apps.pull_cases:SUBGOAL_SPACING_MM"),
    _c("ch6.time_limit_s", 180.0, [], "§6.5 gives no time limit",
       "Long enough for a successful anchoring and pull.", [6], "time limit",
       "fdes_theory.apps.pull_episode:max_time_s(default)"),
    _c("ch6.box_length_mm", 400.0, [], "§6.5 gives only the box's 0.5 kg",
       "A small cardboard box.", [6], "scene", _BOX + "length_mm"),
    _c("ch6.box_width_mm", 400.0, [], "§6.5", "A small cardboard box.", [6], "scene",
       _BOX + "width_mm"),
    _c("ch6.floor_mu", 0.5, [], "§6.5", "Cardboard on a lab floor.", [6], "scene",
       _BOX + "floor_mu"),
    _c("ch6.anchor_width_mm", 240.0, [], "§6.5: a strip of tape", "Most of the box's face.",
       [6], "scene", _BOX + "anchor_width_mm"),
    _c("ch6.rope_mm", 350.0, [], "§6.5", "100 mm behind the robot's back.", [6], "scene",
       _BOX + "rope_mm"),
    _c("ch6.fasten_mm", 40.0, [], "§6.3: anchor-object fastens the tape",
       "The robot's front within 40 mm of the tape ...", [6], "scene", _BOX + "fasten_mm"),
    _c("ch6.fasten_deg", 30.0, [], "§6.3", "... and square to it within 30°.", [6], "scene",
       _BOX + "fasten_deg"),
    _c("ch6.camera_fov_deg", 60.0, [], "§6.5: a Bumblebee camera on a pan–tilt unit",
       "A typical field of view.", [6], "robot", _BCAM + "fov_deg"),
    _c("ch6.pan_limit_deg", 150.0, [], "§6.5", "A pan–tilt unit's range.", [6], "robot",
       _BCAM + "pan_limit_deg"),
    _c("ch6.bearing_sd_deg", 1.0, [], "§6.5 gives no camera noise", "A pixel or two.", [6],
       "noise", _BCAM + "bearing_sd_deg"),
    _c("ch6.camera_range_mm", 8000.0, [], "§6.5", "The room's size.", [6], "robot",
       _BCAM + "range_mm"),
    _c("ch6.anchor_view_deg", 35.0, [], "§6.5", "The tape is recognised up to 35° off its "
       "normal.", [6], "robot", _BCAM + "anchor_view_deg"),
    _c("ch6.miss_prob", 0.0, [0.25], "§6.5", "A fault to inject; none by default.", [6],
       "noise", _BCAM + "miss_prob"),
    _c("ch6.false_prob", 0.0, [0.25], "§6.5", "A fault to inject; none by default.", [6],
       "noise", _BCAM + "false_prob"),

    # ------------------------------------------------------------------ Chapter 7
    _c("ch7.feature_range", (0.0, 1.0), [], "§7.4.2, Fig. 7.6 (lost): f_ij^e = f_i1^e",
       "Features are normalised to [0, 1].", [7], "membership", _ATT + "feature_range"),
    _c("ch7.overlap", 0.5, [], "§7.4.2's L_i1 is eq. 4.18–4.19 with λ = 0.5",
       "The overlap the printed L implies.", [7], "membership", _ATT + "overlap"),
    _c("ch7.threshold", 0.75, [], "§7.4.1: objects on a white background",
       "RGB background threshold as a fraction of 255.", [7], "reading",
       _ATT + "threshold"),
    _c("ch7.min_area_px", 60, [], "§7.4.1", "Smaller components are noise.", [7], "reading",
       _ATT + "min_area_px"),
    _c("ch7.track_gate", 0.25, [], "§7.3: the best match by Euclidean distance",
       "The largest feature distance of a tracked match.", [7], "reading",
       _ATT + "track_gate"),
    _c("ch7.cue_cycles", 10, [], "§7.4.3: working-memory cues", "A cue is held 10 cycles.",
       [7], "reading", _ATT + "cue_cycles"),
    _c("ch7.carry", "predicted", ["executed"],
       "§7.3 (line 2391): 'a lookup table is maintained containing the feature vectors "
       "[z_ij(k−1)] and the output states ṡ_i(k−1) and ṡ_ij(k−1) ... estimated in the previous "
       "visual field'; line 2399: Σ̃_i 'is used by F_i to recalculate the strength (s̃_i) ... "
       "Consequently, it is defuzzified to produce a scalar weight value β_i'; line 2389: 'the "
       "effect of a feature ... depends on its previous strength found in the last frame'",
       "The same reading as Chapter 6 (ch6.carry, where both sides are quoted): the table "
       "keeps each object's predicted ṡ_i, and the Arbiter's modified s̃_i gives β only. "
       "Under the executed reading an unattended object keeps the state the deactivating "
       "events pushed towards 'lower', so a cue that moves attention to it starts from there.",
       [7], "reading", _ATT + "carry"),
    _c("ch7.rescale", "per_behavior", ["per_sensor", "none"],
       "silent (see core.rescale); §7.3: F_i 'combines the feature contributions generated by "
       "each F_ij' (line 2363)",
       "Chapter 7 builds its FDESs per frame outside the Modulator, with the same reading as "
       "core.rescale: an object's six F_ij outputs share one factor before eq. 4.13 combines "
       "them, its F_i its own; C_ij on the output before rescaling. The study varies it.",
       [7], "reading", _ATT + "rescale"),
    _c("ch7.cue_match", "nearest", ["similar"],
       "§7.3 (line 2397): 'The best match is determined by calculating the Euclidean distance "
       "between the user defined feature vector and those present in the current visual "
       "field. The objects similar to the user defined specification are considered by the "
       "Arbiter'; for location: 'the objects close to the given location'",
       "'The best match' picks one object; 'the objects similar' may be several. The default "
       "takes the sentence that says how the match is determined; 'similar' favours every "
       "object within cue_feature_radius (cue_location_radius_deg) of the cue, and none if "
       "none is.", [7], "reading", _ATT + "cue_match"),
    _c("ch7.cue_feature_radius", 0.25, [0.1, 0.5], "§7.3 (line 2397): 'objects similar'",
       "Under cue_match 'similar': the feature distance within which an object matches a "
       "feature cue (as track_gate).", [7], "reading", _ATT + "cue_feature_radius"),
    _c("ch7.cue_location_radius_deg", 10.0, [5.0, 20.0],
       "§7.3 (line 2397): 'the objects close to the given location'",
       "Under cue_match 'similar': about half an object's angular size.", [7], "reading",
       _ATT + "cue_location_radius_deg"),
    _c("ch7.novel_until", "learned", ["seen"],
       "§7.3 (line 2395): 'the NN continues learning a new object for N number of decision "
       "cycles'; §7.4.3 (line 2590): 'The novelty bias is automatically activated after the "
       "10th decision cycle'",
       "An object stays novel until it has been learned learn_cycles times, so the novelty "
       "bias favours the objects not yet fully learned; when every object in view is novel it "
       "favours them all, i.e. it does not act (this is why no bias acts in experiment 2's "
       "first cycles). 'seen' (novel until first learned) would move attention after one "
       "cycle, against the 10 learning cycles of line 2590.", [7], "reading",
       _ATT + "novel_until"),
    _c("ch7.clear_on_empty", True, [False],
       "§7.3 (line 2391): the table holds the states 'estimated in the previous visual field'",
       "A frame with no object leaves nothing to match in the next one, so the table is "
       "emptied; False would keep the last non-empty frame's states.", [7], "reading",
       _ATT + "clear_on_empty"),
    _c("ch7.art2_learning", "mean", ["fast"],
       "§7.3 (line 2395): 'To make a generalized representation of an object the ART2 requires "
       "to learn the same object for few decision cycles ... the NN continues learning a new "
       "object for N number of decision cycles to increase robustness of the learned feature "
       "vector'",
       "Repeated learning makes a robust, generalised prototype only if repetitions combine: "
       "the mean of the sights. Under ART2's fast learning the category's own feedback holds "
       "F1 near its first sight, and repetition changes little.", [7], "learning",
       _ART2 + "learning"),
    _c("ch7.scene", "exp. 1: the red disc; exp. 2: the red disc and the yellow card; exp. 3: "
       "a red box, the yellow card, a green book; cues at 75, 85, 100", [],
       "§7.4.3: 'A circular red cardboard is placed on the white background' (line 2578); "
       "'two objects, colored red and yellow, are placed on the white background' (line 2590); "
       "'a red box is placed alone', 'A yellow cardboard is then placed on the left side of "
       "the box', 'a green book is placed on the right side of the red box', cues 'around the "
       "75th', '85th', '100th decision cycle' (lines 2602–2608)",
       "Laid out as the text describes, one object per name: experiment 2's red and yellow "
       "objects are the chapter's red cardboard disc and yellow cardboard.", [7], "scene",
       "fdes_theory.apps.attention:experiment"),
    _c("ch7.red_disc", {"name": "red disc", "shape": "disc", "az_deg": 13.0, "el_deg": -7.0,
                        "width_deg": 16.0, "height_deg": 16.0, "rgb": (205, 45, 35),
                        "texture": "none", "texture_period_deg": 2.0, "texture_depth": 0.0,
                        "appears_at": 0}, [],
       "§7.4.3 (line 2578): 'A circular red cardboard'", "A saturated red disc.", [7],
       "scene", "fdes_theory.apps.attention:RED_DISC"),
    _c("ch7.yellow_card", {"name": "yellow card", "shape": "box", "az_deg": -14.0,
                           "el_deg": 2.0, "width_deg": 10.0, "height_deg": 7.0,
                           "rgb": (245, 215, 50), "texture": "none", "texture_period_deg": 2.0,
                           "texture_depth": 0.0, "appears_at": 0}, [],
       "§7.4.3 (line 2602): 'A yellow cardboard is then placed on the left side of the box'",
       "A yellow card left of the red box (experiment 3); experiment 2 moves it (ch7.scene).",
       [7], "scene", "fdes_theory.apps.attention:YELLOW_CARD"),
    _c("ch7.exp2_yellow_deg", (10.0, 7.0), [(8.0, 6.0), (12.0, 9.0), (16.0, 12.0)],
       "§7.4.3 (line 2590): 'two objects, colored red and yellow' (Fig. 7.9, with their sizes, "
       "is lost)",
       "Experiment 2's yellow object is the yellow cardboard of experiment 3, at its size; the "
       "text gives no size, and the object's area (feature z_i6) changes its bottom-up "
       "strength, so the study varies it.", [7], "scene", _ATT + "exp2_yellow_deg"),
    _c("ch7.exp3_onsets", (22, 44), [(35, 55)],
       "§7.4.3 (line 2602): the box 'is learned around the 20th decision cycle', the yellow "
       "cardboard 'around the 45th', the green book 'around the 65th'; no onsets are given",
       "Chosen before any run, a little after each previous object is learned. An object is "
       "learned learn_cycles cycles after it is first attended, so the learned cycles are the "
       "onsets plus about 10 by construction: the claims check the order and the delay, not "
       "the printed cycles.", [7], "scene", _ATT + "exp3_onsets"),
    _c("ch7.study_seeds", (0, 1, 2, 3, 4), [], "§7.4.3 reports one run of each experiment",
       "Five seeded runs per setting of the Chapter 7 study; a statement about the single "
       "reported run holds for a setting when it holds in more than half of them "
       "(ledger.trial_rule).", [7], "study", "fdes_theory.apps.reproduction:_CH7_SEEDS"),
    _c("ch7.art2_theta", 0.05, ["1/√n"], "ART2 (ref. [134])",
       "The usual 1/√n would zero most of the six normalised features.", [7], "learning",
       _ART2 + "theta"),
    _c("ch7.art2_rho", 0.995, [], "§7.3: a new object is a new cluster",
       "A vigilance that separates the experiments' objects.", [7], "learning",
       _ART2 + "rho"),
    _c("ch7.art2_e", 1e-9, [], "ART2", "Guards the normalisations against 0/0.", [7],
       "numerics", _ART2 + "e"),
    _c("ch7.art2_f1_iterations", 10, [], "ART2", "F1 settles within ten passes.", [7],
       "numerics", _ART2 + "f1_iterations"),
    _c("ch7.camera_pan_limits_deg", (-90.0, 90.0), [], "§7.4.2: a pan–tilt camera",
       "A pan–tilt unit's range.", [7], "robot", _CAM + "pan_limits_deg"),
    _c("ch7.camera_tilt_limits_deg", (-30.0, 30.0), [], "§7.4.2", "A pan–tilt unit's range.",
       [7], "robot", _CAM + "tilt_limits_deg"),
    _c("ch7.noise_sd", 0.02, [], "§7.4 gives no image noise", "Pixel noise on the 0…1 scale.",
       [7], "noise", _CAM + "noise_sd"),
    _c("ch7.illumination_sd", 0.02, [], "§7.4", "A per-frame gain 1 + N(0, sd).", [7],
       "noise", _CAM + "illumination_sd"),
    _c("ch7.glare_probability", 0.03, [], "§7.4", "A rare glare stripe.", [7], "noise",
       _CAM + "glare_probability"),
    _c("ch7.glare_width_px", 6, [], "§7.4", "A narrow glare stripe.", [7], "noise",
       _CAM + "glare_width_px"),
    _c("ch7.reference_area_px", 10000, [], "§7.4.1: the area feature",
       "Areas are normalised by 10 000 pixels.", [7], "reading",
       "fdes_theory.vision:REFERENCE_AREA_PX"),
)

#: Every value taken from the thesis as printed.
_PRINTED = (
    Printed(_NAV + "initial_state", (0.1, 0.9, 0.1), "§5.3"),
    Printed(_NAV + "degrees", 0.8, "§5.3"),
    Printed(_NAV + "delta_deg", 15.0, "§5.3"),
    Printed(_NAV + "L", ((0, 0.4, 0.8), (0.4, 0, 0.4), (0.8, 0.4, 0)), "§5.3"),
    Printed(_NAV + "W", ((0, 0, 1), (0, 0, 0), (1, 0, 0)), "§5.3"),
    Printed(_NAV + "kappa", 1.0, "§5.5: Ω = κθ"),
    Printed(_NAV + "v_max_mm_s", 180.0, "§5.5: v = 180 − |Ω|"),
    Printed(_NAV + "t_p_s", 0.05, "§5.5"),
    Printed(_CH3 + "sonar_range", 5000.0, "§3.2: the sonar's 5 m range"),
    Printed("fdes_theory.apps.nav_episode:LONGEST_SUCCESS_S",
            {"I": 81.930, "II": 153.441, "III": 86.598}, "Table 5.1: the longest t_nav of a "
                                                         "success per case"),
    Printed("fdes_theory.apps.calibration:TARGETS", {
        "I": {"D_obs_mm": 2388.0, "D_tra_mm": 8204.0, "t_nav_s": 43.953, "COL": 1.0},
        "II": {"D_obs_mm": 878.0, "D_tra_mm": 8519.0, "t_nav_s": 68.530, "COL": 2.0},
        "III": {"D_obs_mm": 2671.0, "D_tra_mm": 8730.0, "t_nav_s": 49.617, "COL": 2.0}},
            "Table 5.1, the unmodulated rows"),
    Printed("fdes_theory.apps.nav_study:THESIS_TABLE", {
        ("I", "unmodulated"): (2388, 8204, 43953, 1, 34),
        ("I", "des"): (2599, 9320, 52865, 0, 78), ("I", "arbitration"): None,
        ("I", "fdes"): (2017, 8437, 81930, 0, 45),
        ("II", "unmodulated"): (878, 8519, 68530, 2, 122),
        ("II", "des"): (1277, 26347, 153441, 0, 167), ("II", "arbitration"): None,
        ("II", "fdes"): (1554, 10591, 124601, 0, 97),
        ("III", "unmodulated"): (2671, 8730, 49617, 2, 119), ("III", "des"): None,
        ("III", "arbitration"): None, ("III", "fdes"): (2948, 9382, 86598, 0, 77)},
            "Table 5.1"),
    Printed(_PULL + "initial_state", (0.1, 0.9, 0.1), "§6.3"),
    Printed(_PULL + "delta_deg", 15.0, "§6.3"),
    Printed(_PULL + "kappa", 1.0, "§6.5"),
    Printed(_PULL + "v_max_mm_s", 180.0, "§6.5"),
    Printed(_PULL + "t_anchoring_s", 0.25, "§6.5"),
    Printed(_PULL + "t_anchor_object_s", 3.0, "§6.5"),
    Printed(_PULL + "t_navigate_s", 0.05, "§6.5"),
    Printed(_PULL + "robot_mass_kg", 32.0, "§6.5 (line 2271): 'The robot is weighed about 32 kg'"),
    Printed(_PULL + "near_goal_pix", 10.0, "§6.4"),
    Printed(_PULL + "near_object_pix", 30.0, "§6.4"),
    Printed(_PULL + "aligned_deg", 15.0, "§6.4"),
    Printed(_BOX + "mass_kg", 0.5, "§6.5"),
    Printed("fdes_theory.apps.pull_episode:THESIS_TABLE_6_2",
            {"fdes": (0.9, 0), "sequencing": (0.6, 4)}, "Table 6.2"),
    Printed(_ATT + "n_states", 5, "§7.4.2"),
    Printed(_ATT + "up", (4, 4, 3, 2, 1, 1), "§7.4.2, Fig. 7.5"),
    Printed(_ATT + "up_overall", 1, "§7.4.2, Fig. 7.5(d)"),
    Printed(_ATT + "down", 1, "§7.4.2, Fig. 7.5"),
    Printed(_ATT + "reversed_features", (2,), "§7.4.2: f_i3 is reversed"),
    Printed(_ATT + "default_state", (0.9, 0.1, 0.1, 0.1, 0.1),
            "§7.4.2 (printed with six entries; see the errata)"),
    Printed(_ATT + "delta_deg", 0.0, "§7.4.2"),
    Printed(_ATT + "fov_deg", 63.0, "§7.4.2"),
    Printed(_ATT + "width_px", 320, "§7.4.2"),
    Printed(_ATT + "height_px", 240, "§7.4.2"),
    Printed(_ATT + "learn_cycles", 10, "§7.4.3: 2N cycles (§7.3 says N; see the errata)"),
    Printed(_CAM + "fov_deg", 63.0, "§7.4.2"),
    Printed(_CAM + "width_px", 320, "§7.4.2"),
    Printed(_CAM + "height_px", 240, "§7.4.2"),
    Printed(_ART2 + "a", 10.0, "Carpenter & Grossberg (1987), the thesis's ref. [134]"),
    Printed(_ART2 + "b", 10.0, "Carpenter & Grossberg (1987)"),
    Printed(_ART2 + "c", 0.1, "Carpenter & Grossberg (1987)"),
    Printed(_ART2 + "d", 0.9, "Carpenter & Grossberg (1987)"),
    Printed("fdes_theory.apps.attention:PRINTED_L",
            ((0, 0.125, 0.375, 0.65625, 0.9375), (0.125, 0, 0.125, 0.375, 0.65625),
             (0.375, 0.125, 0, 0.125, 0.375), (0.65625, 0.375, 0.125, 0, 0.125),
             (0.9375, 0.65625, 0.375, 0.125, 0)), "§7.4.2: L_i1"),
    Printed(_LOC + "width_mm", 35100.0, "§5.8: 1755 pix × 20 mm"),
    Printed(_LOC + "height_mm", 23760.0, "§5.8: 1188 pix × 20 mm"),
    Printed(_LOC + "pixel_mm", 20.0, "§5.8"),
    Printed(_LOC + "gain", 0.5, "§5.8: xE = 0.5 xE' + 0.5 (x_odo − x_loc)"),
    Printed(_LOC + "fix_distance_mm", 2000.0, "§5.8: after more than 2 m"),
    Printed(_LOC + "n_observations", 25, "§5.8, Fig. 5.17"),
)

#: Module-level constants that are names, labels or implementation handles, not values a
#: result depends on, with the reason (the ledger test skips them).
NOT_CHOICES = {
    "fdes_theory.sim.world:ROBOT": "a pymunk collision type (a label)",
    "fdes_theory.sim.world:OBSTACLE": "a pymunk collision type (a label)",
    "fdes_theory.sim.world:_ROBOT_GROUP": "a pymunk shape-filter group (a label)",
    "fdes_theory.sim.world:_CHUNK": "a buffer size; no result depends on it",
    "fdes_theory.sim.world:_STREAMS": "keys of the random streams (labels)",
    "fdes_theory.sim.pulling:OBSTACLE": "a pymunk collision type (a label)",
    "fdes_theory.sim.pulling:BOX": "a pymunk collision type (a label)",
    "fdes_theory.sim.pulling:_CAMERA_STREAM": "the key of the camera's random stream",
    "fdes_theory.sim.pulling:_GRAVITY_MM_S2": "standard gravity, a physical constant",
    "fdes_theory.apps.nav_episode:_INF": "infinity",
    "fdes_theory.sim.raycast:DBL_MIN": "chipmunk's DBL_MIN guard (the cast gives its bits)",
    "fdes_theory.sim._raycast_kernel:_DBL_MIN": "the same guard in the compiled form",
    "fdes_theory.sim.raycast:_FIELDS": "the width of the cast's plane table (layout)",
    "fdes_theory.apps.ch3_results:CH3_CONTROLLERS": "method names and numbers",
    "fdes_theory.apps.nav_episode:CH3_CONTROLLERS": "method names and numbers",
    "fdes_theory.apps.attention:_W1": "part of the printed W of §7.4.2 (PRINTED_W)",
    "fdes_theory.apps.attention:_W3": "part of the printed W of §7.4.2 (PRINTED_W)",
    "fdes_theory.apps.attention:_W4": "part of the printed W of §7.4.2 (PRINTED_W)",
    "fdes_theory.apps.attention:_W5": "part of the printed W of §7.4.2 (PRINTED_W)",
    "fdes_theory.apps.attention:PRINTED_W": "the printed W of §7.4.2 (tested in test_attention)",
    "fdes_theory.apps.pulling:TABLE_6_1": "Table 6.1 as printed (tested in test_pulling)",
    "fdes_theory.apps.attention:_TINY": "2**-511, the underflow guard of rescale='none' "
                                        "(as the modulator's)",
    "fdes_theory.apps.pulling:SEARCH_PAN_DEG": "the default of PullParams.search_pan_deg "
                                               "(registered as ch6.search_pan_deg)",
    "fdes_theory.apps.sequencing:TRANSITIONS": "the machine of Fig. 6.5 (§6.4's events)",
    "fdes_theory.apps.sequencing:BEHAVIOUR_OF": "names of §6.4's states",
    "fdes_theory.apps.ch3_results:THESIS": "§3.4.3's statements (the claims register)",
    "fdes_theory.apps.calibration:_NUMBER": "case names to case numbers (labels)",
}

#: The parameter sets whose every field must be registered (``module:Class``).
PARAMETER_SETS = (
    "fdes_theory.apps.navigation:NavParams",
    "fdes_theory.apps.cases:LabParams",
    "fdes_theory.apps.fuzzy_schemas:Ch3Params",
    "fdes_theory.apps.pulling:PullParams",
    "fdes_theory.apps.attention:AttentionParams",
    "fdes_theory.apps.localization:LocParams",
    "fdes_theory.art2:ART2Params",
    "fdes_theory.sim.robot:RobotSpec",
    "fdes_theory.sim.camera:CameraSpec",
    "fdes_theory.sim.pulling:BoxSpec",
    "fdes_theory.sim.pulling:BearingCameraSpec",
)


def _index(entries, key):
    out = {}
    for e in entries:
        k = getattr(e, key)
        if k in out:
            raise FDESValueError(f"{key}: {k!r} is registered twice")
        out[k] = e
    return out


CHOICES: dict[str, Choice] = _index(_CHOICES, "name")
PRINTED: dict[str, Printed] = _index(_PRINTED, "where")
_BY_WHERE: dict[str, Choice] = {}
for _ch in _CHOICES:
    _BY_WHERE.setdefault(_ch.where, _ch)


def choice(name: str) -> Choice:
    """The registered :class:`Choice` called ``name``."""
    if not isinstance(name, str):
        raise FDESTypeError(f"name: expected a choice's name, got {type(name).__name__}")
    try:
        return CHOICES[name]
    except KeyError:
        raise FDESValueError(f"name: no choice {name!r} is registered") from None


def value(name: str):
    """The value of the choice called ``name``."""
    return choice(name).value


def resolve(where: str):
    """What ``where`` names: ``(kind, object)`` with kind ``"field"``, ``"constant"``,
    ``"parameter"`` or ``"callable"``, and the code's value (for a callable, the callable).

    Examples
    --------
    >>> resolve("fdes_theory.apps.navigation:NavParams.overlap")
    ('field', 0.2)
    >>> resolve("fdes_theory.apps.nav_episode:max_time_s(default)")
    ('parameter', 300.0)
    """
    module, _, path = where.partition(":")
    if not path:
        raise FDESValueError(f"where: expected 'module:name', got {where!r}")
    obj = importlib.import_module(module)
    param = None
    if path.endswith(")"):
        path, _, param = path[:-1].partition("(")
    parts = path.split(".")
    for k, part in enumerate(parts):
        if (k == len(parts) - 1 and inspect.isclass(obj) and dataclasses.is_dataclass(obj)
                and part in {f.name for f in dataclasses.fields(obj)}):
            f = {f.name: f for f in dataclasses.fields(obj)}[part]
            if f.default is not dataclasses.MISSING:
                return "field", f.default
            if f.default_factory is not dataclasses.MISSING:
                return "field", f.default_factory()
            raise FDESValueError(f"where: {where!r} has no default")
        if not hasattr(obj, part):
            raise FDESValueError(f"where: {where!r} does not exist ({part!r} is missing)")
        obj = getattr(obj, part)
    if param is not None:
        default = inspect.signature(obj).parameters[param].default
        return "parameter", default
    if callable(obj) and not isinstance(obj, type(None)):
        return "callable", obj
    return "constant", obj


def data(v):
    """``v`` as JSON-ready data: tuples as lists, membership functions as their breakpoints,
    dataclasses as dicts, infinities as strings.

    Examples
    --------
    >>> data((1.0, math.inf, (2, 3)))
    [1.0, 'inf', [2, 3]]
    """
    if isinstance(v, PiecewiseLinear):
        return {"xs": data(tuple(v.xs)), "ys": data(tuple(v.ys))}
    if dataclasses.is_dataclass(v) and not isinstance(v, type):
        return {f.name: data(getattr(v, f.name)) for f in dataclasses.fields(v) if f.init}
    if isinstance(v, dict):
        return {str(k): data(x) for k, x in v.items()}
    if isinstance(v, list | tuple):
        return [data(x) for x in v]
    if hasattr(v, "tolist"):
        return data(v.tolist())
    if isinstance(v, float) and not math.isfinite(v):
        return str(v)
    return v


def _shown(v) -> str:
    """A short text for a value in a table."""
    if isinstance(v, str):
        return v
    if isinstance(v, tuple) and v and all(isinstance(f, PiecewiseLinear) for f in v):
        peaks = [float(f.xs[max(range(len(f.ys)), key=lambda k: f.ys[k])]) for f in v]
        return f"{len(v)} sets peaking at " + ", ".join(f"{p:g}" for p in peaks)
    text = str(data(v))
    return text if len(text) <= 80 else text[:77] + "…"


def table(chapter: int | None = None) -> list[dict]:
    """The registered choices (of one chapter), as rows for the book and the CLI.

    Each row: ``name, value, alternatives, thesis, why, used_by, kind, where``
    (values as :func:`data`), plus ``shown``, a short text of the value.
    """
    rows = []
    for c in _CHOICES:
        if chapter is not None and chapter not in c.used_by:
            continue
        rows.append({"name": c.name, "value": data(c.value),
                     "alternatives": data(c.alternatives), "thesis": c.thesis, "why": c.why,
                     "used_by": list(c.used_by), "kind": c.kind, "where": c.where,
                     "shown": _shown(c.value)})
    return rows


def parameters(parameter_set: str) -> list[dict]:
    """One row per field of a parameter set (``"module:Class"``): printed or chosen, and why.

    Rows: ``field, value`` (the code's default, :func:`data`), ``source`` (``"printed"``,
    ``"chosen"`` or ``"part"`` for a nested parameter set), ``where`` (the section it is
    printed in, or the choice's name) and ``why``.
    """
    module, _, name = parameter_set.partition(":")
    cls = getattr(importlib.import_module(module), name)
    rows = []
    for f in dataclasses.fields(cls):
        if not f.init:
            continue
        where = f"{parameter_set}.{f.name}"
        _, v = resolve(where)
        if where in PRINTED:
            rows.append({"field": f.name, "value": data(v), "shown": _shown(v),
                         "source": "printed", "where": PRINTED[where].section, "why": ""})
        elif where in _BY_WHERE:
            c = _BY_WHERE[where]
            rows.append({"field": f.name, "value": data(v), "shown": _shown(v),
                         "source": "chosen", "where": c.name, "why": c.why})
        elif dataclasses.is_dataclass(v):
            rows.append({"field": f.name, "value": type(v).__name__, "shown": type(v).__name__,
                         "source": "part", "where": f"{type(v).__module__}:"
                                                    f"{type(v).__name__}", "why": ""})
        else:
            rows.append({"field": f.name, "value": data(v), "shown": _shown(v),
                         "source": "unregistered", "where": "", "why": ""})
    return rows
