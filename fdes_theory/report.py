"""Tables for the book, generated from the registers (nothing here computes a result).

Each function returns Markdown text (MyST: tables, ``$math$`` and ``{doc}`` links),
which a notebook shows with ``IPython.display.Markdown``.

Examples
--------
>>> print(markdown_table([{"a": 1, "b": "x"}], ["a", "b"]))
| a | b |
|---|---|
| 1 | x |
"""

from __future__ import annotations

from collections import Counter

from . import choices as ch

__all__ = ["choices_table", "markdown_table", "notebook_link", "parameter_table",
           "scorecard_counts", "scorecard_table", "shares_table"]


def _cell(v) -> str:
    return str(v).replace("|", "\\|").replace("\n", " ")


def markdown_table(rows, columns, headers=None) -> str:
    """A Markdown table of ``rows`` (dicts) with the given ``columns``."""
    headers = columns if headers is None else headers
    lines = ["| " + " | ".join(headers) + " |", "|" + "---|" * len(headers)]
    lines += ["| " + " | ".join(_cell(r[c]) for c in columns) + " |" for r in rows]
    return "\n".join(lines)


def parameter_table(parameter_set: str) -> str:
    """A chapter's parameter table: every field, its value, printed (where) or chosen (why)."""
    rows = []
    for r in ch.parameters(parameter_set):
        source = {"printed": f"printed, {r['where']}", "chosen": f"chosen (`{r['where']}`)",
                  "part": f"see `{r['where']}`"}.get(r["source"], "unregistered")
        rows.append({"field": f"`{r['field']}`", "value": r["shown"], "source": source,
                     "why": r["why"]})
    return markdown_table(rows, ["field", "value", "source", "why"])


def choices_table(chapter: int | None = None) -> str:
    """The register of choices (of one chapter) as a table: name, value, thesis, why."""
    rows = [{**r, "name": f"`{r['name']}`",
             "alternatives": ", ".join(map(str, r["alternatives"])) or "–"}
            for r in ch.table(chapter)]
    return markdown_table(rows, ["name", "shown", "alternatives", "thesis", "why"],
                          ["choice", "value", "alternatives", "the thesis", "why"])


def notebook_link(name: str) -> str:
    """A ``{doc}`` link to a book page named by a claim's ``notebook`` field."""
    page = name if name in ("errata", "intro") else f"notebooks/{name}"
    return f"{{doc}}`/{page}`"


def scorecard_counts(rows) -> str:
    """Claims per chapter by verdict, as a table."""
    chapters = sorted({r["chapter"] for r in rows})
    out = []
    for c in chapters:
        n = Counter(r["verdict"] for r in rows if r["chapter"] == c)
        out.append({"chapter": c, "claims": sum(n.values()), "holds": n["holds"],
                    "fails": n["fails"], "undecided": n["undecided"]})
    return markdown_table(out, ["chapter", "claims", "holds", "fails", "undecided"])


def scorecard_table(rows) -> str:
    """One line per claim: section, claim, verdict, share of settings, evidence, where shown."""
    out = []
    for r in rows:
        share = "–" if r["share_of_settings"] is None else f"{r['share_of_settings']:.0%}"
        out.append({"id": f"`{r['id']}`", "section": r["section"], "text": r["text"],
                    "verdict": f"**{r['verdict']}**", "share": share,
                    "evidence": r["evidence"], "sensitive": ", ".join(r["sensitive_to"]) or "–",
                    "page": notebook_link(r["notebook"])})
    return markdown_table(out, ["id", "section", "text", "verdict", "share", "sensitive",
                                "evidence", "page"],
                          ["claim", "section", "the thesis says", "verdict",
                           "share of settings", "most sensitive to", "evidence", "shown in"])


def verdicts_table(verdicts, *, section: bool = True) -> str:
    """A chapter's claims as :func:`fdes_theory.claims.evaluate` gives them: the claim, its
    section (``section=False`` leaves it out), the verdict on the default reconstruction,
    the share of settings in which it holds, and the evidence.

    Examples
    --------
    >>> v = [{"text": "x holds", "section": "§1", "verdict": "holds",
    ...       "share_of_settings": 0.5, "evidence": "2 of 4"}]
    >>> print(verdicts_table(v))
    | claim | section | default | share of settings | evidence |
    |---|---|---|---|---|
    | x holds | §1 | **holds** | 50% | 2 of 4 |
    """
    rows = [{"text": v["text"], "section": v["section"], "verdict": f"**{v['verdict']}**",
             "share": "–" if v["share_of_settings"] is None else f"{v['share_of_settings']:.0%}",
             "evidence": v["evidence"]} for v in verdicts]
    keys = ["text", *(["section"] if section else []), "verdict", "share", "evidence"]
    heads = ["claim", *(["section"] if section else []), "default", "share of settings",
             "evidence"]
    return markdown_table(rows, keys, heads)


def shares_table(chapter: int, study: dict) -> str:
    """For each study claim of ``chapter``, the share of settings in which it holds, for each
    value of each option the study varies (one column per option value)."""
    from . import claims as cl

    mine = [c for c in cl.CLAIMS if isinstance(c, cl.StudyClaim) and c.chapter == chapter]
    shares = {c.id: cl.by_option(c, study) for c in mine}
    columns = sorted({(o, v) for s in shares.values() for o, vs in s.items() for v in vs})
    rows = []
    for c in mine:
        row = {"claim": f"`{c.id}`"}
        for o, v in columns:
            x = shares[c.id].get(o, {}).get(v)
            row[f"{o}={v}"] = "–" if x is None else f"{x:.0%}"
        rows.append(row)
    keys = ["claim", *[f"{o}={v}" for o, v in columns]]
    return markdown_table(rows, keys, ["claim", *[f"{o} = {v}" for o, v in columns]])
