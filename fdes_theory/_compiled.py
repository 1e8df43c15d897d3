"""numba is optional: the compiled kernels' modules, where they can be had.

The kernels (``_packed_kernel``, ``sim._raycast_kernel``, ``sim._clearance_kernel``,
``apps._nav_kernel``) import numba; each caller looks its module up once through
:func:`compiled_module` and runs its plain numpy or Python form where that gives None.
"""

from __future__ import annotations

import importlib
import os

__all__ = ["compiled_module"]


def compiled_module(name: str):
    """The module ``fdes_theory.<name>``, or None when numba is not installed (the
    ``fast`` extra) or ``FDES_NUMBA=0`` switches it off.

    Examples
    --------
    >>> m = compiled_module("sim._clearance_kernel")
    >>> m is None or callable(m.kernel)
    True
    """
    if os.environ.get("FDES_NUMBA", "1") == "0":
        return None
    try:
        return importlib.import_module(f"fdes_theory.{name}")
    except ImportError as err:  # numba is an optional extra; any other failure is a bug
        if (err.name or "").partition(".")[0] != "numba":
            raise
        return None
