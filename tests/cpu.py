"""numpy's AVX-512 code on this machine: which AVX-512 targets numpy was built with, which of
them this CPU runs, and the ``NPY_DISABLE_CPU_FEATURES`` value that switches them all off.

numpy compiles some loops (sin, cos, arctan2, hypot, ...) for several targets and picks one
at import by what the CPU supports (``__cpu_features__``), among those it was built with
(``__cpu_dispatch__``). A CPU without AVX-512 (many AMD and laptop CPUs) runs none of the
AVX-512 targets, whatever ``__cpu_dispatch__`` lists.

``python tests/cpu.py`` prints the value for ``NPY_DISABLE_CPU_FEATURES`` (``make
test-noavx512`` uses it); ``python tests/cpu.py --in-use`` says which of them this CPU runs
(CI prints it, so a run's log says which kind of machine it was). numpy accepts only
names of targets it dispatches, and switching off a target the CPU lacks changes nothing,
so the same value serves both kinds of CPU.
"""

from __future__ import annotations


def _umath():
    try:
        from numpy._core import _multiarray_umath as umath
    except ImportError:  # numpy < 2
        from numpy.core import _multiarray_umath as umath
    return umath


def avx512_targets() -> list[str]:
    """numpy's dispatched AVX-512 targets: compiled in, whether or not this CPU has them."""
    return [t for t in _umath().__cpu_dispatch__ if t == "X86_V4" or t.startswith("AVX512")]


def avx512_in_use() -> list[str]:
    """The AVX-512 targets this process runs: dispatched, supported by the CPU, not disabled."""
    features = _umath().__cpu_features__
    return [t for t in avx512_targets() if features.get(t)]


if __name__ == "__main__":
    import sys

    if sys.argv[1:] == ["--in-use"]:
        print("numpy's AVX-512 code this CPU runs:", " ".join(avx512_in_use()) or "none")
    else:
        print(" ".join(avx512_targets()))
