"""Every notebook (and the errata page) executes without error, and twice gives the same text.

The book build executes them too; this keeps `make test` honest on its own.
"""

import os
from pathlib import Path

import jupytext
import pytest
from nbclient import NotebookClient

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOKS = sorted((ROOT / "notebooks").glob("*.md")) + [ROOT / "book" / "errata.md"]
NOTEBOOKS += [ROOT / "book" / f"{page}.md"
              for page in ("scorecard", "intro", "taxonomy", "hypothesis", "exercises")]


def execute(path):
    os.environ["FDES_QUICK"] = "1"  # the kernel inherits it: simulations are shortened
    nb = jupytext.read(path)
    NotebookClient(nb, timeout=600, kernel_name="python3",
                   resources={"metadata": {"path": str(path.parent)}}).execute()
    return nb


def text_outputs(nb):
    """Per cell: all printed text joined (the kernel may split one print into several
    stream messages), then each displayed value's text."""
    out = []
    for cell in nb.cells:
        outputs = cell.get("outputs", [])
        out.append("".join(o["text"] for o in outputs if o.get("output_type") == "stream"))
        out += [o["data"]["text/plain"] for o in outputs
                if "data" in o and "text/plain" in o["data"]]
    return out


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.name)
def test_notebook_runs_and_is_reproducible(path):
    first = execute(path)
    errors = [o for c in first.cells for o in c.get("outputs", [])
              if o.get("output_type") == "error"]
    assert not errors
    assert any(text_outputs(first)), f"{path.name} printed nothing"
    assert text_outputs(execute(path)) == text_outputs(first)


def test_drawing_functions_produce_figures():
    import matplotlib

    matplotlib.use("Agg")
    from fdes_theory import plotting
    from fdes_theory.membership import partition
    from fdes_theory.structure import reach_structure

    g = reach_structure(4, up=2)
    ax = plotting.draw_structure(g, [0.1, 0.5, 1.0, 0.0], events=[0.2, 0.4, 0.6, 0.8])
    assert len(ax.collections) >= 1 and ax.texts
    ax = plotting.plot_memberships(partition(0, 1, 3), 0, 1)
    assert len(ax.lines) == 3
    ax = plotting.plot_actions([1, 1], [0, 90], beta=[0.5, 1.0])
    assert ax.texts
