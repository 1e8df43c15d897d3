"""Sphinx configuration for the fdes_theory book (built fully offline by `make book`)."""

from pathlib import Path

from sphinx.util import logging

_HERE = Path(__file__).resolve().parent

project = "fdes_theory"
author = "fdes_theory contributors"
copyright = "fdes_theory contributors"

extensions = ["myst_nb", "sphinx.ext.autodoc", "sphinx.ext.napoleon"]  # + mathjax (default)

# --- API reference (book/api.md): numpydoc docstrings through napoleon ------
napoleon_google_docstring = False
napoleon_numpy_docstring = True
napoleon_use_rtype = False
autodoc_member_order = "bysource"
autodoc_typehints = "none"  # the docstrings describe the types
autodoc_default_options = {"show-inheritance": True}

# The notebooks live in the top-level notebooks/ folder; book/notebooks is a
# relative symlink to it (../notebooks), which Sphinx follows.
exclude_patterns = [
    "_build",
    "**/.ipynb_checkpoints",
    "notebooks/_*",  # scratch / placeholder files
    "notebooks/README.md",
    "notebooks/**.ipynb",  # MyST .md is the source of truth (jupytext-paired .ipynb skipped)
]

# --- MyST / MyST-NB -------------------------------------------------------
myst_enable_extensions = ["dollarmath", "amsmath", "colon_fence"]

# Markdown printed by a cell (IPython.display.Markdown) is parsed as MyST: tables and $math$.
nb_render_markdown_format = "myst"
nb_execution_mode = "force"
nb_execution_raise_on_error = True
nb_execution_show_tb = True
nb_execution_timeout = 600
# Never pull the ipywidgets embed scripts from a CDN (the book must stay offline).
nb_ipywidgets_js = {}

# --- HTML -----------------------------------------------------------------
html_title = "fdes_theory"
html_theme = "sphinx_book_theme"
html_static_path = ["_static"]
html_theme_options = {
    # nothing that links to or loads from an external service
    "launch_buttons": {},
    "use_repository_button": False,
    "use_issues_button": False,
    "use_edit_page_button": False,
    "use_source_button": False,
    "use_download_button": True,
    "use_fullscreen_button": True,
    "icon_links": [],
}

# MathJax 3 served from the book itself: the files it uses are kept in book/_static/mathjax/
# with their licence (SOURCE.txt there says which and where from). Relative to _static.
mathjax_path = "mathjax/tex-mml-chtml.js"


def _escape_bars(app, what, name, obj, options, lines):
    """Docstrings write |x| for magnitudes; reST would read a substitution. Escape the bars
    outside literal and doctest blocks (which show them as they are)."""
    literal_indent = None
    in_doctest = False
    for k, line in enumerate(lines):
        stripped = line.lstrip()
        indent = len(line) - len(stripped)
        if not stripped:
            in_doctest = False
            continue
        if literal_indent is not None:
            if indent > literal_indent:
                continue
            literal_indent = None
        if stripped.startswith(">>>"):
            in_doctest = True
        if in_doctest:
            continue
        if stripped.endswith("::"):
            literal_indent = indent
        if "|" in line:
            lines[k] = line.replace("|", "\\|")


def setup(app):
    app.connect("autodoc-process-docstring", _escape_bars, priority=600)
    if not (_HERE / "_static" / mathjax_path).is_file():
        logging.getLogger(__name__).warning(
            "book/_static/%s is missing: restore book/_static/mathjax/ from the repository",
            mathjax_path,
        )
