"""Chapter 2's taxonomy of behaviour coordination mechanisms (§2.2, Table 2.1, Fig. 2.4).

Table 2.1 sorts 40 published methods into 20 coordination classes; each class
is a path of characteristics: arbitration (classes 1–9) or command fusion
(10–20), with or without memory, single level or multilevel, and the decision
technique (priority, winner-take-all, voting, superposition, utility, context
rules in crisp or fuzzy logic, off-line learning, differential equations).
Fig. 2.4, the classification drawn as a tree, is lost from the text; it is
rebuilt here from the table by :func:`classification_graph`.

Examples
--------
>>> len(CLASSES), len(METHODS)
(20, 40)
>>> CLASSES[6].path()
('arbitration', 'without memory', 'single level', 'priority')
>>> [m.name for m in methods_in(1)][:2]
['Universal Plans', 'Situated Control Rules']
"""

from __future__ import annotations

from dataclasses import dataclass

import networkx as nx

from .errors import FDESValueError

__all__ = ["CLASSES", "FDES_PROPERTIES", "METHODS", "MEMORY_CITED", "CoordinationClass",
           "Method", "classification_graph", "draw_taxonomy", "methods_in", "tree_layout"]


@dataclass(frozen=True)
class CoordinationClass:
    """One coordination class of Table 2.1 (its characteristics column)."""

    number: int
    fusion: bool
    """True for command fusion (classes 10–20), False for arbitration (1–9)."""
    memory: bool
    multilevel: bool
    technique: str
    """The decision technique, e.g. ``"priority"`` or ``"context rule, fuzzy logic"``."""

    def path(self) -> tuple[str, str, str, str]:
        """The characteristics from the root of the classification to the class."""
        return ("command fusion" if self.fusion else "arbitration",
                "with memory" if self.memory else "without memory",
                "multilevel" if self.multilevel else "single level",
                self.technique)


@dataclass(frozen=True)
class Method:
    """A method of Table 2.1: its name, year, the thesis's reference number, its class."""

    name: str
    year: int
    ref: int
    cls: int


_CR, _CF = "context rule, crisp logic", "context rule, fuzzy logic"
_C = [  # number, fusion, memory, multilevel, technique  (Table 2.1, characteristics column)
    (1, False, True, False, _CR), (2, False, True, False, "winner-take-all"),
    (3, False, True, True, _CR), (4, False, False, False, _CR),
    (5, False, False, False, "winner-take-all"), (6, False, False, False, "priority"),
    (7, False, False, False, "utility"), (8, False, False, True, _CR),
    (9, False, False, True, "priority"), (10, True, True, False, "voting"),
    (11, True, True, False, "superposition, off-line learning"),
    (12, True, True, False, "superposition, differential equation"),
    (13, True, True, False, "superposition, " + _CR), (14, True, False, True, "voting"),
    (15, True, False, True, "superposition, " + _CF), (16, True, False, False, "utility"),
    (17, True, False, False, "voting"),
    (18, True, False, False, "superposition, off-line learning"),
    (19, True, False, False, "superposition, " + _CF),
    (20, True, False, False, "superposition, " + _CR),
]
#: The 20 classes, keyed by number.
CLASSES = {c[0]: CoordinationClass(*c) for c in _C}

_M = [  # name, year, reference, class  (Table 2.1, first two columns; years 19xx/20xx)
    ("Universal Plans", 1987, 13, 1), ("Situated Control Rules", 1989, 16, 1),
    ("Task Control Architecture", 1994, 24, 1), ("Discrete Event System", 1994, 35, 1),
    ("Hybrid Automata", 2000, 39, 1), ("Activation Networks", 1990, 34, 2),
    ("RAP", 1987, 22, 3), ("Temporal Sequencing", 1994, 36, 3), ("AASBA", 2002, 60, 3),
    ("Reactive Planning", 1987, 14, 4), ("Inter-behavior Bidding", 1994, 37, 5),
    ("Subsumption Architecture", 1986, 11, 6), ("Reflexive Control", 1986, 21, 6),
    ("Pengi", 1987, 12, 6), ("GAPPS", 1988, 15, 6), ("Supervenience Architecture", 1991, 17, 6),
    ("SSS Architecture", 1992, 76, 6), ("Bayesian Decision Analysis", 1997, 38, 7),
    ("Conditional Sequencing", 1994, 18, 8), ("Behavior Mediation", 1987, 23, 9),
    ("Action Voting", 1995, 61, 10), ("Emotion-based", 2002, 63, 11),
    ("Dynamical Systems", 1992, 42, 12), ("Multi-objective", 2001, 62, 13),
    ("Layered DAMN", 1993, 64, 14), ("Decision-theoretic", 1998, 33, 14),
    ("Fuzzy Activity", 1994, 65, 15), ("Context & activity", 2004, 52, 15),
    ("Utility Fusion", 1998, 66, 16), ("DAMN", 1989, 77, 17), ("Fuzzy DAMN", 1995, 45, 17),
    ("Action Map", 1997, 44, 17), ("Neuro-fuzzy", 2005, 55, 18), ("Fuzzy Context", 1993, 68, 19),
    ("Fuzzy Motives", 1997, 49, 19), ("Modular Fuzzy", 1997, 67, 19),
    ("Action & Activity", 2000, 50, 19), ("Fuzzy Management", 2003, 51, 19),
    ("Potential Fields", 1986, 40, 20), ("Motor Schema", 1987, 78, 20),
]
#: The methods of Table 2.1, in the table's order.
METHODS = tuple(Method(*m) for m in _M)

#: §2.2's lists of references "with memory" and "without memory", as printed.
MEMORY_CITED = {
    True: (34, 35, 42, 44, 60, 62, 63),
    False: (11, 14, 18, 23, 33, 37, 38, 40, 52, 55, 66, 68, 77),
}

#: §2.5: the properties the thesis asks of a coordinator, which the FDES approach provides.
FDES_PROPERTIES = (
    "arbitration and command fusion together (competitive and cooperative behaviours)",
    "a model of the world states",
    "multi-valued logic for uncertain sensing",
    "persistent behaviour selection (memory)",
    "hierarchical decision making (multilevel)",
    "decision analysis (observability, controllability)",
    "modularity",
)


def methods_in(number: int) -> tuple[Method, ...]:
    """The methods of coordination class ``number`` (1–20)."""
    if isinstance(number, bool) or not isinstance(number, int) or not 1 <= number <= 20:
        raise FDESValueError(f"number: expected a class number 1–20, got {number!r}")
    return tuple(m for m in METHODS if m.cls == number)


def classification_graph(*, with_methods: bool = False) -> nx.DiGraph:
    """Fig. 2.4 rebuilt from Table 2.1: a tree from the root to the 20 classes.

    Nodes are tuples of characteristics (the root is ``()``); a class's node is
    its :meth:`CoordinationClass.path` and carries ``number``. With
    ``with_methods=True`` every method hangs below its class (node attribute
    ``method``). Every node has a ``label``.

    Examples
    --------
    >>> g = classification_graph()
    >>> nx.is_tree(g), sum(1 for _, d in g.nodes(data=True) if "number" in d)
    (True, 20)
    >>> sorted(g.successors(()))
    [('arbitration',), ('command fusion',)]
    """
    g = nx.DiGraph()
    g.add_node((), label="behaviour coordination")
    for c in CLASSES.values():
        path = c.path()
        for k in range(1, len(path) + 1):
            node = path[:k]
            if node not in g:
                g.add_node(node, label=path[k - 1])
            g.add_edge(path[:k - 1], node)
        g.nodes[path]["number"] = c.number
        g.nodes[path]["label"] = f"{c.number}: {c.technique}"
        if with_methods:
            for m in methods_in(c.number):
                leaf = (*path, m.name)
                g.add_node(leaf, label=f"{m.name} '{m.year % 100:02d}", method=m)
                g.add_edge(path, leaf)
    return g


def tree_layout(g: nx.DiGraph, root=()) -> dict:
    """Positions for a tree drawn top-down: leaves evenly spaced, parents centred above.

    Examples
    --------
    >>> pos = tree_layout(nx.DiGraph([("r", "a"), ("r", "b")]), "r")
    >>> pos["r"], pos["a"], pos["b"]
    ((0.5, 0), (0.0, -1), (1.0, -1))
    """
    pos, next_x = {}, [0.0]

    def place(node, depth):
        kids = list(g.successors(node))
        if not kids:
            pos[node] = (next_x[0], -depth)
            next_x[0] += 1.0
        else:
            for k in kids:
                place(k, depth + 1)
            pos[node] = (sum(pos[k][0] for k in kids) / len(kids), -depth)

    place(root, 0)
    return pos


def draw_taxonomy(ax=None, *, highlight=(1, 19)):
    """Draw :func:`classification_graph` with matplotlib; ``highlight`` marks classes.

    The defaults mark class 1 (the crisp DES approach of [35]) and class 19
    (fuzzy context rules), the two families the FDES approach brings together.
    Returns the axes.
    """
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(figsize=(11, 6.5))
    g = classification_graph()
    pos = tree_layout(g)
    fusion = {n: bool(n) and n[0] == "command fusion" for n in g}
    colours = ["#f4c27a" if g.nodes[n].get("number") in highlight else
               ("#9ecae1" if fusion[n] else "#c7e9c0") if n else "#dddddd" for n in g]
    nx.draw_networkx_edges(g, pos, ax=ax, arrows=False, edge_color="#888888")
    nx.draw_networkx_nodes(g, pos, ax=ax, node_color=colours, node_size=260,
                           edgecolors="#444444", linewidths=0.6)
    for n, (x, y) in pos.items():
        leaf = "number" in g.nodes[n]
        label = g.nodes[n]["label"] if leaf or not n else g.nodes[n]["label"].replace(" ", "\n")
        ax.text(x, y - (0.12 if leaf else -0.14), label, fontsize=8,
                ha="right" if leaf else "center", va="top" if leaf else "bottom",
                rotation=60 if leaf else 0, rotation_mode="anchor")
    ax.set_ylim(-5.6, 0.5)
    ax.set_axis_off()
    return ax
