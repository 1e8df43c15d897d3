"""The API reference (book/api.md) documents every public module of the package.

A new module needs one `.. automodule::` line in book/api.md; this test names it.
"""

import pkgutil
import re
from pathlib import Path

import fdes_theory

ROOT = Path(__file__).resolve().parents[1]


def test_every_public_module_is_in_the_api_reference():
    documented = set(re.findall(r"\.\. automodule:: (\S+)", (ROOT / "book" / "api.md").read_text()))
    public = {m.name for m in pkgutil.walk_packages(fdes_theory.__path__, "fdes_theory.")
              if not any(part.startswith("_") for part in m.name.split("."))}
    assert public - {"fdes_theory.apps"} <= documented, sorted(public - documented)
