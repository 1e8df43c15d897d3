"""Parallel sweeps: one function over many tasks, on local processes or a Dask cluster.

A Monte Carlo reproduction or a parameter sweep is a list of independent
tasks (seed × case × coordinator × parameters), each a pure function call
that carries its own seed. :func:`sweep` runs them

- in this process when ``workers=1``;
- on local worker processes by default (:class:`concurrent.futures.ProcessPoolExecutor`);
- on an existing Dask distributed cluster when ``scheduler`` is its address
  (``"tcp://host:port"``; install the ``dask`` extra).

and returns the results in task order, so the result does not depend on
where or in which order the tasks ran: the same tasks give the same list,
whatever the number of workers. A tqdm progress bar shows how far it is (on stderr,
or as a widget in Jupyter).

"The same numbers" holds across machines too, wherever :func:`reproducibility_key`
agrees: the simulation loops use none of numpy's CPU-dispatched functions (its SIMD
sin, arctan2, hypot, ... whose last bits differ between CPUs, see :func:`fingerprint`),
so a seeded study re-runs bit for bit on any x86-64 CPU with AVX2 and FMA, AVX-512 or
not, given the same locked numpy, scipy, pymunk and networkx and the same C library
(``tests/sim/test_cpu_independence.py``).

Examples
--------
>>> sweep(abs, [-3, 1, -2], workers=1, progress=False)
[3, 1, 2]
"""

from __future__ import annotations

import hashlib
import math
import os
import sys
from collections.abc import Callable, Iterable
from concurrent.futures import ProcessPoolExecutor, as_completed

from .errors import FDESTypeError, FDESValueError, count

__all__ = ["default_workers", "fingerprint", "reproducibility_key", "sweep"]

CONNECT_TIMEOUT = "10s"   # how long to wait for a Dask scheduler


def fingerprint() -> str:
    """A digest of this machine's numpy floating point: its SIMD transcendental functions
    (and libm's) on a fixed sample of inputs.

    It changes with the CPU features numpy dispatches to (AVX-512 or not, for example).
    Seeded simulations no longer depend on it: their loops call none of these numpy
    functions (see :func:`reproducibility_key`, which is what a stored study records).
    It stays as a diagnostic of the machine.

    Examples
    --------
    >>> len(fingerprint()), fingerprint() == fingerprint()
    (16, True)
    """
    import numpy as np

    x, y = np.random.default_rng(20061215).uniform(-1e4, 1e4, (2, 2048))
    small = x / 1e3                                     # [−10, 10]
    parts = [np.sin(x), np.cos(x), np.sin(small), np.exp(small), np.log(np.abs(y) + 1.0),
             np.arctan2(y, x), np.hypot(x, y), np.degrees(x), np.radians(x)]
    libm = [f(v) for v in x[:256].tolist() for f in (math.sin, math.cos, math.atan)]
    digest = hashlib.sha256(b"".join(p.tobytes() for p in parts))
    digest.update(np.array(libm).tobytes())
    return digest.hexdigest()[:16]


def reproducibility_key() -> str:
    """A digest of what a seeded run's numbers depend on; equal keys, equal numbers.

    The machine's architecture, Python's minor version, the versions of numpy (its random
    generators), scipy, pymunk (chipmunk) and networkx, and the C library's ``math``
    functions on a fixed sample (glibc picks FMA code for them on CPUs with AVX2 and FMA,
    and chipmunk calls them too). Not numpy's SIMD code: the simulation does not use it,
    so two x86-64 machines with and without AVX-512 and the locked packages share a key.
    A stored study records it (``degrade --json``), and the book re-runs stored trials
    expecting identical results wherever the key matches.

    Examples
    --------
    >>> len(reproducibility_key()), reproducibility_key() == reproducibility_key()
    (16, True)
    """
    import importlib.metadata as md
    import platform
    import random
    import struct

    def version(name):
        try:
            return md.version(name)
        except md.PackageNotFoundError:  # pragma: no cover - not installed
            return "-"

    parts = [platform.machine(), "{}.{}".format(*sys.version_info[:2]),
             *(f"{n} {version(n)}" for n in ("numpy", "scipy", "pymunk", "networkx"))]
    xs = [random.Random(20061215).uniform(-50.0, 50.0) for _ in range(4096)]
    values = [f(x) for x in xs for f in (math.sin, math.cos, math.atan, math.exp)]
    values += [math.atan2(a, b) for a, b in zip(xs, xs[::-1], strict=True)]
    values += [math.log(abs(x) + 1.0) for x in xs] + [math.asin(x / 50.0) for x in xs]
    digest = hashlib.sha256("|".join(parts).encode())
    digest.update(struct.pack(f"{len(values)}d", *values))
    return digest.hexdigest()[:16]


def default_workers() -> int:
    """The number of CPU cores this process may use."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


class _Progress:
    """A tqdm progress bar of ``total`` tasks, ``label: done/total tasks |bar| time``.

    :mod:`tqdm.auto` draws a widget in Jupyter and a bar on a terminal (or any stream,
    ``stderr`` by default); closed, it leaves its last state on a line of its own.
    Disabled (or with no task) it draws nothing.
    """

    def __init__(self, total: int, label: str, enabled: bool, stream=None):
        from tqdm.auto import tqdm

        self.total, self.label, self.done = total, label, 0
        self.enabled = enabled and total > 0
        self.bar = tqdm(total=total, desc=label, unit="task", disable=not self.enabled,
                        file=sys.stderr if stream is None else stream, leave=True,
                        dynamic_ncols=True,
                        bar_format="{desc}: {n_fmt}/{total_fmt} tasks |{bar}| "
                                   "{elapsed}<{remaining}")

    def update(self, k: int = 1):
        self.done += k
        self.bar.update(k)
        if self.done >= self.total:
            self.close()

    def close(self):
        self.bar.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def sweep(func: Callable, tasks: Iterable, *, workers: int | None = None,
          scheduler: str | None = None, progress: bool = True,
          label: str = "sweep") -> list:
    """``[func(t) for t in tasks]``, computed in parallel, in task order.

    Parameters
    ----------
    func
        A function of one task. For worker processes and clusters it must be
        picklable (defined at the top level of a module), and so must the
        tasks and results.
    tasks
        The tasks; each should carry everything its result depends on
        (including its random seed), so the results do not depend on which
        worker ran it.
    workers
        Local worker processes; default: every core this process may use.
        ``1`` runs the tasks one after another in this process. With a
        ``scheduler`` it is ignored (the cluster has its own workers).
    scheduler
        The address of a running Dask distributed scheduler, such as
        ``"tcp://10.0.0.5:8786"``: the tasks run on that cluster.
    progress
        Show a progress bar (tqdm: ``label: done/total tasks``, elapsed and remaining
        time) on stderr, or as a widget in Jupyter; ``False``: nothing.

    Returns
    -------
    list
        One result per task, in the order of ``tasks``.

    Examples
    --------
    >>> sweep(len, ["ab", "c"], workers=1, progress=False)
    [2, 1]
    """
    if not callable(func):
        raise FDESTypeError(f"func: expected a callable, got {type(func).__name__}")
    if isinstance(tasks, str | bytes) or not isinstance(tasks, Iterable):
        raise FDESTypeError(f"tasks: expected an iterable of tasks, got {type(tasks).__name__}")
    tasks = list(tasks)
    if scheduler is not None:
        if not isinstance(scheduler, str) or "://" not in scheduler:
            raise FDESValueError(f"scheduler: expected a Dask scheduler address such as "
                                 f"'tcp://host:8786', got {scheduler!r}")
        with _Progress(len(tasks), label, progress) as bar:
            return _dask(func, tasks, scheduler, bar)
    workers = default_workers() if workers is None else count(workers, "workers", least=1)
    with _Progress(len(tasks), label, progress) as bar:
        if workers == 1 or len(tasks) <= 1:
            out = []
            for t in tasks:
                out.append(func(t))
                bar.update()
            return out
        results = [None] * len(tasks)
        with ProcessPoolExecutor(max_workers=min(workers, len(tasks))) as pool:
            futures = {pool.submit(func, t): k for k, t in enumerate(tasks)}
            for f in as_completed(futures):
                results[futures[f]] = f.result()
                bar.update()
        return results


def _dask(func, tasks, address, bar) -> list:
    try:
        from distributed import Client
        from distributed import as_completed as dask_completed
    except ImportError:  # pragma: no cover - depends on the installation
        raise FDESValueError("scheduler: Dask is not installed; pip install "
                             "'fdes_theory[dask]' (dask[distributed])") from None
    try:
        client = Client(address, timeout=CONNECT_TIMEOUT, set_as_default=False)
    except OSError as exc:
        raise FDESValueError(f"scheduler: cannot reach a Dask scheduler at {address} "
                             f"({exc})") from None
    try:
        # pure=False: equal tasks still run (and count) separately
        futures = client.map(func, tasks, pure=False)
        with client.as_current():
            for _ in dask_completed(futures):
                bar.update()
        return client.gather(futures)
    finally:
        client.close()
