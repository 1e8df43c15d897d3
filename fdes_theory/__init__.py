"""fdes_theory: fuzzy discrete event systems for behaviour coordination.

A runnable companion to R. Huq, *Behavior-based robot control using fuzzy
discrete event systems* (PhD thesis, Memorial University, 2006).
"""

from .errors import FDESError, exact

__all__ = ["FDESError", "exact"]
__version__ = "0.1.0"
