"""Figures for the notebooks and the book. Importing this module draws nothing."""

from __future__ import annotations

import networkx as nx
import numpy as np

from .errors import fuzzy_array

__all__ = ["draw_map", "draw_structure", "plot_actions", "plot_arbiter",
           "plot_attention_frames", "plot_attention_traces", "plot_claims_map", "plot_episode",
           "plot_localization", "plot_memberships", "plot_pull_episode", "plot_scorecard"]


def draw_structure(g: nx.MultiDiGraph, state=None, *, ax=None, events=None, cmap="Blues"):
    """Draw a structure as a state graph, nodes coloured by the membership in ``state``.

    States are labelled 1…N and events α¹…αᴱ as in the thesis. ``events``
    (one possibility per event) adds ``|value`` to the edge labels. Returns the
    matplotlib Axes.
    """
    import matplotlib.pyplot as plt

    n = g.number_of_nodes()
    if ax is None:
        _, ax = plt.subplots(figsize=(2.4 * n + 1, 3.2))
    pos = {k: (float(k), 0.0) for k in g.nodes}
    colours = [0.0] * n if state is None else [float(v) for v in fuzzy_array(state, "state")]
    nx.draw_networkx_nodes(g, pos, ax=ax, node_color=colours, cmap=cmap, vmin=0, vmax=1,
                           edgecolors="black", node_size=900)
    labels = {k: f"{k + 1}" if state is None else f"{k + 1}|{colours[k]:.2g}" for k in g.nodes}
    nx.draw_networkx_labels(g, pos, labels, ax=ax, font_size=9)
    by_pair: dict[tuple[int, int], list[int]] = {}
    for a, b, e in g.edges(data="event"):
        by_pair.setdefault((a, b), []).append(e)
    for (a, b), evs in by_pair.items():
        rad = 0.35  # arc3 bends to the right of travel: a → b below when b > a, above when b < a
        text = ",".join(f"α{e + 1}" + ("" if events is None else f"|{float(events[e]):.2g}")
                        for e in sorted(evs))
        if a == b:
            ax.annotate(text, (a, 0.28), ha="center", fontsize=8)
            ax.add_patch(plt.Circle((a, 0.16), 0.12, fill=False, lw=1))
            continue
        nx.draw_networkx_edges(g, pos, [(a, b)], ax=ax, connectionstyle=f"arc3,rad={rad}",
                               arrows=True, node_size=900, arrowstyle="-|>")
        up = -1 if b > a else 1
        ax.annotate(text, ((a + b) / 2, up * rad * abs(b - a) * 0.5 + (0.06 if b > a else -0.1)),
                    ha="center", fontsize=8)
    ax.set_xlim(-0.6, n - 0.4)
    ax.set_ylim(-0.7, 0.6)
    ax.set_axis_off()
    return ax


def plot_memberships(mfs, lo, hi, *, ax=None, labels=None):
    """Plot membership functions over the reading range [lo, hi]; returns the Axes."""
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(figsize=(5, 2.4))
    z = np.linspace(lo, hi, 401)
    for k, f in enumerate(mfs):
        ax.plot(z, f(z), label=(labels or [f"$f^{{{k + 1}}}$" for k in range(len(mfs))])[k])
    ax.set_ylim(-0.03, 1.05)
    ax.set_xlabel("reading $z$")
    ax.set_ylabel("possibility")
    ax.legend(loc="center right", fontsize=8)
    return ax


def plot_actions(magnitudes, angles_deg, *, beta=None, names=None, ax=None):
    """Draw behaviour actions |A_i|∠θ_i as arrows and, given β, their weighted sum (eq. 4.1)."""
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(figsize=(3.6, 3.6))
    mags = np.asarray(magnitudes, float)
    th = np.radians(np.asarray(angles_deg, float))
    w = np.ones_like(mags) if beta is None else np.asarray(beta, float)
    for k in range(len(mags)):
        x, y = w[k] * mags[k] * np.cos(th[k]), w[k] * mags[k] * np.sin(th[k])
        ax.annotate("", (x, y), (0, 0), arrowprops=dict(arrowstyle="->", color=f"C{k}"))
        ax.text(x, y, (names or [f"$\\beta_{k + 1}A_{k + 1}$" for k in range(len(mags))])[k],
                color=f"C{k}", fontsize=9)
    if beta is not None:
        z = (w * mags * np.exp(1j * th)).sum()
        ax.annotate("", (z.real, z.imag), (0, 0), arrowprops=dict(arrowstyle="-|>", lw=2))
        ax.text(z.real, z.imag, "  $A$", fontsize=10)
    r = max(1.0, float(np.abs((w * mags * np.exp(1j * th)).sum())) * 1.15)
    ax.set_xlim(-0.1 * r, r)
    ax.set_ylim(-0.1 * r, r)
    ax.set_aspect("equal")
    ax.grid(alpha=0.3)
    return ax


def draw_map(world_map, *, ax=None, known=None):
    """Draw a :class:`~fdes_theory.sim.world.Map`: walls and obstacles; ``known`` ones dark."""
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(figsize=(4, 5))
    known_set = set() if known is None else {p.points for p in known.obstacles}
    for poly in world_map.obstacles:
        pts = np.array(poly.points + (poly.points[0],))
        dark = poly.points in known_set or known is None
        ax.fill(*pts.T, color="0.35" if dark else "tab:orange", alpha=0.9 if dark else 0.7)
    ax.plot([0, world_map.width_mm, world_map.width_mm, 0, 0],
            [0, 0, world_map.height_mm, world_map.height_mm, 0], color="k", lw=2)
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    return ax


def plot_episode(ep, scenario, *, names=None):
    """Trajectory on the map, the weights β over time, and O_a·C_a with the speed."""
    import matplotlib.pyplot as plt

    a = ep.arrays()
    fig, (m, b, o) = plt.subplots(1, 3, figsize=(13, 4.6),
                                  gridspec_kw={"width_ratios": [1, 1.3, 1.3]})
    draw_map(scenario.world, ax=m, known=scenario.known)
    for mover in scenario.world.moving:
        m.plot(*np.array(mover.waypoints).T, "m--", lw=1.5, label="moving obstacle's path")
    m.plot(*ep.route.T, "r.", ms=5, label="subgoals")
    m.plot(*a["pose"][:, :2].T, "b-", lw=1.2, label="robot")
    m.plot(*scenario.start[:2], "go")
    m.plot(*scenario.goal, "r*", ms=12)
    m.set_title(f"case {ep.case}, {ep.coordinator}: "
                f"{'reached' if ep.reached else 'not reached'}, {ep.collisions} collisions",
                fontsize=9)
    labels = names or [f"$\\beta_{k + 1}$" for k in range(a["beta"].shape[1])]
    for k in range(a["beta"].shape[1]):
        b.plot(a["time_s"], a["beta"][:, k], lw=0.8, label=labels[k])
    b.set_xlabel("time (s)")
    b.set_ylabel("weight")
    b.legend(fontsize=8, loc="upper right")
    o.plot(a["time_s"], a["oc"], lw=0.8, label="$O_a C_a$")
    o.plot(a["time_s"], a["v"] / 180, lw=0.8, label="v / 180 mm/s")
    o.set_xlabel("time (s)")
    o.set_ylim(-0.05, 1.05)
    o.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    return fig


def contact_starts(ep, *, touch_mm: float = 1.0) -> np.ndarray:
    """Indices of the decision cycles at which the robot comes into contact with something.

    A contact is a cycle whose logged clearance is below ``touch_mm`` after one that was
    not. The simulator counts collisions at every physics step; the log samples the
    clearance once a cycle, so a touch that begins and ends within one cycle is missed
    here (the figure titles give the simulator's count).

    Examples
    --------
    >>> from types import SimpleNamespace
    >>> ep = SimpleNamespace(arrays=lambda: {"clearance": np.array([50, 0.0, 0.0, 30, 0.2])})
    >>> contact_starts(ep).tolist()
    [1, 4]
    """
    c = np.asarray(ep.arrays()["clearance"], dtype=float)
    touching = c < touch_mm
    return np.flatnonzero(touching & ~np.concatenate([[False], touching[:-1]]))


def plot_methods(episodes, scenario, *, titles=None, weights=None, weight_names=None):
    """Fig. 3.12–3.16 in one row: each episode's path on the map, then one's weights.

    Parameters
    ----------
    episodes
        Episodes of the same case (one per method), drawn side by side; the cycles at
        which contact begins (:func:`contact_starts`) are marked with a red cross.
    scenario
        Their :class:`~fdes_theory.apps.cases.Case`.
    titles
        One title per episode (default: its coordinator's name).
    weights
        Index of the episode whose weights β over time fill the last panel (as
        Fig. 3.16); None: no such panel.
    weight_names
        Labels of the weights.
    """
    import matplotlib.pyplot as plt

    eps = list(episodes)
    extra = weights is not None
    fig, axes = plt.subplots(1, len(eps) + extra, figsize=(3.3 * len(eps) + 4.2 * extra, 4.4),
                             gridspec_kw={"width_ratios": [1] * len(eps) + [1.6] * extra})
    axes = np.atleast_1d(axes)
    for k, (ax, ep) in enumerate(zip(axes, eps, strict=False)):
        a = ep.arrays()
        draw_map(scenario.world, ax=ax, known=scenario.known)
        ax.plot(*ep.route.T, "r.", ms=4)
        ax.plot(*a["pose"][:, :2].T, "b-", lw=1.0)
        hits = contact_starts(ep)
        if hits.size:
            ax.plot(*a["pose"][hits, :2].T, "x", color="red", ms=7, mew=2, label="contact")
            ax.legend(fontsize=7, loc="upper left")
        ax.plot(*scenario.start[:2], "go")
        ax.plot(*scenario.goal, "r*", ms=10)
        name = ep.coordinator if titles is None else titles[k]
        ax.set_title(f"{name}: {'reached' if ep.reached else 'not reached'},\n"
                     f"{ep.collisions} collisions", fontsize=8)
        ax.tick_params(labelsize=6)
        ax.set_xlabel("x (mm)", fontsize=7)
        ax.set_ylabel("y (mm)" if k == 0 else "", fontsize=7)
    if extra:
        ep, b = eps[weights], axes[-1]
        a = ep.arrays()
        labels = weight_names or [f"$\\beta_{k + 1}$" for k in range(a["beta"].shape[1])]
        for k in range(a["beta"].shape[1]):
            b.plot(a["time_s"], a["beta"][:, k], lw=0.8, label=labels[k])
        b.set_xlabel("time (s)")
        b.set_ylabel("weight")
        b.set_ylim(0, 1)
        b.set_title(f"weights of {ep.coordinator if titles is None else titles[weights]}",
                    fontsize=8)
        b.legend(fontsize=7, loc="upper right", ncol=2)
    fig.suptitle(f"case {scenario.name}: {scenario.description}", fontsize=9)
    fig.tight_layout()
    return fig


def plot_pull_episode(ep, scenario, *, names=None):
    """Chapter 6: the robot's and the box's paths, and β_1…β_6 over the decision cycles.

    The dotted line marks the cycle at which *object-anchored* occurred.
    """
    import matplotlib.pyplot as plt

    a = ep.arrays()
    fig, (m, b) = plt.subplots(1, 2, figsize=(12, 4.6), gridspec_kw={"width_ratios": [1, 1.6]})
    draw_map(scenario.world, ax=m, known=scenario.known)
    for mover in scenario.world.moving:
        m.plot(*np.array(mover.waypoints).T, "m--", lw=1.5)
    m.plot(*ep.route.T, "r.", ms=5, label="subgoals")
    m.plot(*a["pose"][:, :2].T, "b-", lw=1.2, label="robot")
    m.plot(*a["box_pose"][:, :2].T, "-", color="tab:red", lw=1.2, label="box")
    m.plot(*scenario.start[:2], "go")
    m.plot(*scenario.goal, "r*", ms=12)
    m.legend(fontsize=7, loc="upper left")
    met = ep.metrics
    m.set_title(f"case {ep.case}, {ep.method}: anchored {met['anchoring_success']}, "
                f"goal {met['goal_reached']}, {met['collisions']} collisions", fontsize=9)
    labels = names or [f"$\\beta_{k + 1}$" for k in range(a["beta"].shape[1])]
    cycles = np.arange(len(a["beta"]))
    for k in range(a["beta"].shape[1]):
        b.plot(cycles, a["beta"][:, k], lw=0.8, label=labels[k])
    if a["anchored"].any():
        b.axvline(int(np.argmax(a["anchored"])), color="k", ls=":", lw=1)
    b.set_xlabel("decision cycle")
    b.set_ylabel("modulating factor")
    b.legend(fontsize=7, loc="upper right", ncol=2)
    fig.tight_layout()
    return fig


def plot_arbiter(episodes, *, titles=None, near_mm: float = 100.0):
    """Chapter 6's anchoring cycles, one panel per FDES episode: the activity state where
    F₂'s predicted and executed vectors and F₆'s predicted vector are largest (0 low,
    1 medium, 2 high), the cycles in which B₂ cooperated (dots), β₂, and the cycles with the
    anchor in view within ``near_mm`` and 15° (shaded)."""
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(len(episodes), 1, figsize=(12, 2.4 * len(episodes)), squeeze=False)
    for ax, ep, title in zip(axes[:, 0], episodes, titles or [None] * len(episodes),
                             strict=True):
        a = ep.arrays()
        k = np.flatnonzero(~a["anchored"])
        near = np.array([ep.z[j][(2, 2)] <= near_mm and ep.z[j][(2, 1)] < 15.0 for j in k])
        for j in np.flatnonzero(near):
            ax.axvspan(j - 0.5, j + 0.5, color="0.9", lw=0)
        ax.step(k, a["levels"][k, 5] + 0.06, where="mid", color="tab:gray", lw=1,
                label="F6 predicted")
        ax.step(k, a["levels"][k, 1], where="mid", color="tab:blue", lw=1.4,
                label="F2 predicted")
        ax.step(k, a["executed_levels"][k, 1] - 0.06, where="mid", color="tab:orange", lw=1,
                ls="--", label="F2 executed")
        coop = np.flatnonzero(a["cooperative"][k, 1])
        ax.plot(k[coop], np.full(len(coop), 2.25), "k.", ms=3, label="B2 cooperates")
        ax.plot(k, a["beta"][k, 1] * 2, color="tab:green", lw=0.8, label="2·β2")
        ax.set_yticks([0, 1, 2], ["low", "medium", "high"])
        ax.set_ylim(-0.3, 2.45)
        ax.set_xlim(-0.5, len(k) - 0.5)
        ax.set_title(title or f"seed {ep.seed}", fontsize=9)
        ax.legend(fontsize=7, loc="lower right", ncol=5)
    axes[-1, 0].set_xlabel("anchoring decision cycle (shaded: the anchor within reach)")
    fig.tight_layout()
    return fig


def plot_attention_frames(run, cycles, title=""):
    """Chapter 7: the kept camera frames of an experiment run at ``cycles``, each titled with
    the attended object and the bias that chose it (cf. Fig. 7.7, 7.9, 7.11)."""
    import matplotlib.pyplot as plt

    frames = dict(run.frames)
    rows = (len(cycles) + 5) // 6
    fig, axes = plt.subplots(rows, 6, figsize=(14, 2.3 * rows), squeeze=False)
    for ax in axes.flat[len(cycles):]:
        ax.axis("off")
    for ax, k in zip(axes.flat, cycles, strict=False):
        r = run.records[k]
        ax.imshow(frames[k])
        ax.axis("off")
        ax.set_title(f"{k}: {r.attended_name or '-'}\n({r.bias})", fontsize=8)
        ax.plot([159.5], [119.5], "k+", ms=8)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return fig


def plot_attention_traces(runs, title="", *, labels=None):
    """Chapter 7: (a) the attended object's weight, (b) O_a and C_a, (c) the pan and tilt
    commands over the decision cycles of one or more experiment runs (cf. Fig. 7.8, 7.10,
    7.12); grey lines where the first run's attended object or bias changes."""
    import matplotlib.pyplot as plt

    runs = runs if isinstance(runs, list | tuple) else [runs]
    labels = labels or [None] * len(runs)
    fig, axes = plt.subplots(1, 3, figsize=(14, 2.8))
    for run, label in zip(runs, labels, strict=True):
        k = np.arange(len(run.records))
        tag = "" if label is None else f" ({label})"
        axes[0].plot(k, run.trace("weight"), ".-", ms=3, label=label)
        axes[1].plot(k, run.trace("Oa"), ".-", ms=3, label="$O_a$" + tag)
        axes[1].plot(k, run.trace("Ca"), ".-", ms=3, label="$C_a$" + tag)
        axes[2].plot(k, run.trace("pan_deg"), ".-", ms=3, label="pan" + tag)
        axes[2].plot(k, run.trace("tilt_deg"), ".-", ms=3, label="tilt" + tag)
    for ax, t in zip(axes, ("(a) weight of the attended object",
                            "(b) average observability, controllability",
                            "(c) commands (deg)"), strict=True):
        ax.set_title(t, fontsize=9)
        ax.set_xlabel("decision cycle", fontsize=8)
        if ax is not axes[0] or labels[0] is not None:
            ax.legend(fontsize=7)
        recs = runs[0].records
        for i in range(1, len(recs)):
            if (recs[i].attended_name, recs[i].bias) != (recs[i - 1].attended_name,
                                                         recs[i - 1].bias):
                ax.axvline(i, color="0.85", lw=0.8, zorder=0)
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return fig


def animate_paths(scenario, paths, *, frames: int = 40, labels=None, title=""):
    """An animation of robots (and boxes) moving over ``scenario``'s map.

    ``paths`` are arrays of positions, shape (K, 2) or (K, ≥2), one per mover,
    all sampled on the same K decision cycles; ``frames`` of them are shown.
    Returns ``(fig, FuncAnimation)``; see :func:`animation_html` to embed it.
    """
    import matplotlib.pyplot as plt
    from matplotlib.animation import FuncAnimation

    paths = [np.asarray(p, dtype=float)[:, :2] for p in paths]
    k = len(paths[0])
    idx = np.unique(np.linspace(0, k - 1, max(2, frames)).round().astype(int))
    fig, ax = plt.subplots(figsize=(3.6, 4.2), dpi=72)
    draw_map(scenario.world, ax=ax, known=scenario.known)
    ax.plot(*scenario.goal, "r*", ms=10)
    trails = [ax.plot([], [], "-", lw=1.2, label=None if labels is None else labels[i])[0]
              for i in range(len(paths))]
    heads = [ax.plot([], [], "o", color=t.get_color(), ms=5)[0] for t in trails]
    if labels is not None:
        ax.legend(fontsize=7, loc="upper left")
    text = ax.set_title(title, fontsize=8)

    def update(j):
        n = idx[j]
        for p, t, h in zip(paths, trails, heads):
            t.set_data(p[:n + 1, 0], p[:n + 1, 1])
            h.set_data(p[n:n + 1, 0], p[n:n + 1, 1])
        text.set_text(f"{title} cycle {n}")
        return (*trails, *heads, text)

    return fig, FuncAnimation(fig, update, frames=len(idx), blit=False)


def animation_html(anim, *, fps: float = 5.0) -> str:
    """A matplotlib animation as an ``<img>`` holding an animated GIF, for offline pages.

    ``Animation.to_jshtml`` loads its button icons from a CDN; this needs nothing
    beyond Pillow (a matplotlib dependency), so the book reads offline.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import matplotlib.pyplot as plt
    >>> from matplotlib.animation import FuncAnimation
    >>> fig, ax = plt.subplots(figsize=(1, 1), dpi=20)
    >>> line, = ax.plot([0, 1], [0, 0])
    >>> anim = FuncAnimation(fig, lambda k: line.set_ydata([k, k]), frames=3)
    >>> animation_html(anim)[:32]
    '<img src="data:image/gif;base64,'
    >>> plt.close(fig)
    """
    import base64
    import tempfile
    from pathlib import Path

    from matplotlib.animation import PillowWriter

    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "animation.gif"
        anim.save(path, writer=PillowWriter(fps=fps))
        data = base64.b64encode(path.read_bytes()).decode("ascii")
    return f'<img src="data:image/gif;base64,{data}" alt="animation">'


def plot_localization(lr, scenario, *, ax=None, title=None):
    """§5.8: one run on the large map: the true path, the believed path, the fixes p1, p2, ….

    ``lr`` is a :class:`~fdes_theory.apps.localization.LocRun`. Returns the Axes.
    """
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(figsize=(9, 6.3))
    a = lr.episode.arrays()
    draw_map(scenario.world, ax=ax)
    ax.plot(*lr.episode.route.T, "r.", ms=6, label="subgoals")
    ax.plot(*a["pose"][:, :2].T, "b-", lw=1.2, label="true path")
    ax.plot(*a["estimate"][:, :2].T, "c--", lw=0.9, label="believed path")
    for k, f in enumerate(lr.fixes):
        ax.plot(*f.true[:2], "kx", ms=6)
        ax.annotate(f"$p_{{{k + 1}}}$", f.true[:2], fontsize=7, xytext=(3, 3),
                    textcoords="offset points")
    ax.plot(*scenario.start[:2], "go")
    ax.plot(*scenario.goal, "r*", ms=12)
    m = lr.episode.metrics
    ax.set_title(title or f"{lr.mode}, seed {lr.episode.seed}: "
                 f"{'reached' if m['reached'] else 'not reached'}, {m['COL']} collisions",
                 fontsize=9)
    ax.legend(fontsize=7, loc="upper left")
    return ax


def plot_claims_map(verdicts, settings, *, factors=None, title=""):
    """The claims map: claims × settings, green where a claim holds, red where it fails,
    grey where it cannot be decided; the default setting's column is framed; the right
    panel gives each claim's share of the decided settings where it holds.

    ``verdicts`` are the rows of ``nav_study.verdicts`` (or ``ch3_study.verdicts``): each
    with ``text``, ``per_setting`` and ``share_of_settings``. With ``factors`` (names of
    numeric options in ``settings[i]["options"]``) a third panel shows, per claim and
    factor, the share where it holds in the upper half of the factor's range minus the
    share in the lower half: what the claim depends on.

    Examples
    --------
    >>> v = [{"text": "a", "per_setting": [True, False, None], "share_of_settings": 0.5}]
    >>> s = [{"options": {"x": 1.0}, "default": True}, {"options": {"x": 2.0}},
    ...      {"options": {"x": 3.0}}]
    >>> fig = plot_claims_map(v, s, factors=["x"])
    >>> len(fig.axes)
    3
    """
    import matplotlib.pyplot as plt
    from matplotlib.colors import ListedColormap
    from matplotlib.patches import Rectangle

    m, n = len(verdicts), len(settings)
    grid = np.array([[np.nan if v is None else float(v) for v in c["per_setting"]]
                     for c in verdicts]).reshape(m, n)
    panels = [max(4.0, 0.28 * n), 1.6] + ([0.5 * len(factors) + 1.0] if factors else [])
    fig, axes = plt.subplots(1, len(panels), figsize=(sum(panels) + 4.0, 0.5 * m + 1.6),
                             gridspec_kw={"width_ratios": panels}, squeeze=False)
    axes = axes[0]
    ax = axes[0]
    show = np.where(np.isnan(grid), 0.5, grid)
    ax.imshow(show, cmap=ListedColormap(["#d62728", "#bbbbbb", "#2ca02c"]), vmin=0, vmax=1,
              aspect="auto")
    ax.set_yticks(range(m), [c["text"] for c in verdicts], fontsize=8)
    ax.set_xticks(range(n), ["default" if s.get("default") else str(i)
                             for i, s in enumerate(settings)], fontsize=7, rotation=90)
    ax.set_xlabel("setting (default, then the design's points)")
    for j, s in enumerate(settings):
        if s.get("default"):
            ax.add_patch(Rectangle((j - 0.5, -0.5), 1, m, fill=False, lw=2.5, ec="black"))
    ax.set_title(title or "holds (green) / fails (red) / undecided (grey)", fontsize=9)
    share = [np.nan if c["share_of_settings"] is None else c["share_of_settings"]
             for c in verdicts]
    ax = axes[1]
    ax.barh(range(m), share, color="#2ca02c")
    ax.set_xlim(0, 1)
    ax.set_ylim(m - 0.5, -0.5)
    ax.set_yticks([])
    ax.set_xlabel("share of settings")
    for i, v in enumerate(share):
        ax.text(0.02 if v != v else min(v, 0.8) + 0.02, i,
                "–" if v != v else f"{v:.0%}", va="center", fontsize=8)
    if factors:
        ax = axes[2]
        eff = np.full((m, len(factors)), np.nan)
        for k, name in enumerate(factors):
            x = np.array([float(s["options"][name]) for s in settings])
            upper = x > np.median(x)
            for i in range(m):
                g = grid[i]
                hi, lo = g[upper & ~np.isnan(g)], g[~upper & ~np.isnan(g)]
                if len(hi) and len(lo):
                    eff[i, k] = hi.mean() - lo.mean()
        ax.imshow(np.nan_to_num(eff), cmap="coolwarm_r", vmin=-1, vmax=1, aspect="auto")
        for i in range(m):
            for k in range(len(factors)):
                if eff[i, k] == eff[i, k]:
                    ax.text(k, i, f"{eff[i, k]:+.1f}", ha="center", va="center", fontsize=7)
        ax.set_xticks(range(len(factors)), factors, fontsize=7, rotation=90)
        ax.set_yticks([])
        ax.set_title("upper − lower half", fontsize=8)
    fig.tight_layout()
    return fig


_VERDICT_COLOURS = {"holds": "#2a9d8f", "fails": "#e76f51", "undecided": "#bdbdbd"}


def plot_scorecard(rows, *, ax=None):
    """The claims at a glance: one square per claim, a row per chapter, coloured by verdict.

    A study claim whose study varies the open choices is filled from the bottom in
    proportion to the share of settings in which it holds (``rows`` from
    :func:`fdes_theory.claims.scorecard`).
    """
    import matplotlib.pyplot as plt
    from matplotlib.patches import Patch, Rectangle

    chapters = sorted({r["chapter"] for r in rows})
    width = max(sum(r["chapter"] == c for r in rows) for c in chapters)
    if ax is None:
        _, ax = plt.subplots(figsize=(min(14, 1.5 + 0.42 * width), 0.6 + 0.55 * len(chapters)))
    for y, c in enumerate(chapters):
        mine = [r for r in rows if r["chapter"] == c]
        for x, r in enumerate(mine):
            colour = _VERDICT_COLOURS[r["verdict"]]
            share = r["share_of_settings"]
            ax.add_patch(Rectangle((x, -y), 0.9, 0.8, facecolor=colour if share is None
                                   else "white", edgecolor=colour, lw=1.2))
            if share is not None:
                ax.add_patch(Rectangle((x, -y), 0.9, 0.8 * share, facecolor=colour, lw=0))
    ax.set_xlim(-0.2, width + 0.1)
    ax.set_ylim(-len(chapters) + 0.8, 1.0)
    held = {c: (sum(r["chapter"] == c and r["verdict"] == "holds" for r in rows),
                sum(r["chapter"] == c for r in rows)) for c in chapters}
    ax.set_yticks([0.4 - y for y in range(len(chapters))],
                  [f"Chapter {c}: {held[c][0]} of {held[c][1]} hold" for c in chapters])
    ax.set_xticks([])
    for side in ("top", "right", "bottom", "left"):
        ax.spines[side].set_visible(False)
    ax.legend(handles=[Patch(color=v, label=k) for k, v in _VERDICT_COLOURS.items()],
              loc="upper left", bbox_to_anchor=(1.0, 1.0), fontsize=8, frameon=False)
    return ax
