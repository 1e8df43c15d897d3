"""The simulation does not depend on numpy's choice of SIMD code for the CPU.

numpy runs its transcendental functions (sin, cos, arctan2, hypot, exp, log, power, ...)
in SIMD code chosen by the CPU (SVML on AVX-512 machines) and its dot products through
a BLAS whose kernels differ by CPU; their last bits differ, and over an episode a
last-bit difference grows into a different trajectory. The simulation loops of every
chapter use none of them: scalars go through :mod:`math` (the C library), distances are
√(dx² + dy²) from correctly rounded + × and sqrt, sums run in a fixed order. What is
checked here:

1. one short seeded episode of each chapter (Chapter 3 and 5 navigation, faults,
   Chapter 6 pulling, Chapter 7 attention, §5.8 localisation), map and set-up included,
   calls none of those functions (tests/sim/dispatch.py wraps them; the operators ``@``
   and ``**`` and ``ndarray.dot`` are checked in the source);
2. the same episodes give the stored sha256 of their logs, bit for bit
   (trajectory_digests.json, made by ``python tests/sim/trajectories.py --write``):
   CI's AVX-512 machine checks them there;
3. they still do with numpy's SIMD code switched off (``NPY_DISABLE_CPU_FEATURES`` with
   every dispatch target this CPU supports), and with numba's compiled kernels off.

What the promise rests on besides: the C library (glibc's libm picks FMA code on CPUs
with AVX2 and FMA, which pymunk's chipmunk uses too), the locked numpy, scipy and pymunk,
and numba without fast-math (IEEE results on every CPU it compiles for).
"""

import ast
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from dispatch import recorded
from trajectories import STORE, digest, episodes

import fdes_theory

HERE = Path(__file__).resolve().parent
STORED = json.loads(STORE.read_text())
PACKAGE = Path(fdes_theory.__file__).resolve().parent

# scipy's differential evolution (the §5.8 scan matcher) rounds log2 of its population
# size, 30, up to a power of two (32) once per fix: no last bit moves ceil(4.907).
ALLOWED = {("np.log2", "_differentialevolution.py")}


def _clear_caches():
    """Forget every cached map, route and layout, so set-up runs (and is checked) again."""
    for name, mod in list(sys.modules.items()):
        if name.startswith("fdes_theory"):
            for value in list(vars(mod).values()):
                if callable(getattr(value, "cache_clear", None)):
                    value.cache_clear()


def test_every_chapter_has_a_stored_digest():
    assert sorted(STORED) == sorted(episodes())


@pytest.fixture(scope="module")
def compiled_kernels():
    """Load numba's kernels (where installed) before numpy's functions are wrapped: numba
    looks them up when it first compiles or loads a kernel."""
    from fdes_theory.apps.nav_episode import run

    run(5, 1, "fdes", 0, time_limit_s=0.2)


@pytest.mark.parametrize("name", sorted(episodes()))
def test_episode_calls_no_dispatch_dependent_function_and_gives_its_stored_digest(
        name, compiled_kernels):
    run = episodes()[name]
    _clear_caches()
    with recorded() as calls:
        log = run()
    bad = [(label, stack) for label, stack in calls
           if not any(label == a and any(f.startswith(b) for f in stack) for a, b in ALLOWED)]
    assert not bad, "\n".join(f"{label}: {' <- '.join(reversed(stack))}"
                               for label, stack in bad[:5])
    assert digest(log) == STORED[name]


def _supported_dispatch_targets():
    from numpy._core._multiarray_umath import __cpu_dispatch__, __cpu_features__

    return [t for t in __cpu_dispatch__ if __cpu_features__.get(t)]


def _digests_in_a_subprocess(env):
    code = ("import json, sys; sys.path[:0] = [sys.argv[1]]; from trajectories import digests;"
            " print(json.dumps(digests()))")
    run = subprocess.run([sys.executable, "-c", code, str(HERE)], capture_output=True,
                         text=True, env={**os.environ, **env}, timeout=900)
    assert run.returncode == 0, run.stderr[-2000:]
    return json.loads(run.stdout.strip().splitlines()[-1])


def test_digests_are_the_same_with_numpys_simd_code_switched_off():
    off = _supported_dispatch_targets()
    if not off:
        pytest.skip("numpy dispatches no SIMD code beyond its baseline on this CPU")
    got = _digests_in_a_subprocess({"NPY_DISABLE_CPU_FEATURES": " ".join(off)})
    assert got == STORED, f"NPY_DISABLE_CPU_FEATURES={' '.join(off)}"


def test_digests_are_the_same_without_the_compiled_kernels():
    pytest.importorskip("numba")
    assert _digests_in_a_subprocess({"FDES_NUMBA": "0"}) == STORED


# --------------------------------------------------------------------------- the source

# every module a simulation loop may run (the engine's included, whatever its files are
# called); not the ones that only explain, plot, teach or enumerate
NOT_IN_LOOPS = {"infer.py", "plotting.py", "classroom.py", "cli.py", "textbook.py",
                "taxonomy.py", "strategies.py", "explain.py", "model.py", "crisp.py",
                "__main__.py"}
LOOP_MODULES = sorted(p for p in PACKAGE.rglob("*.py") if p.name not in NOT_IN_LOOPS)
# integer arithmetic: the operation count of §4.4.1, (2M + J)·N³
ALLOWED_POW = {"operation_count"}


def _offences(path: Path):
    tree = ast.parse(path.read_text())
    owner = {}                       # node -> the innermost function around it
    for fn in ast.walk(tree):
        if isinstance(fn, ast.FunctionDef | ast.AsyncFunctionDef):
            for node in ast.walk(fn):
                owner[node] = fn.name    # inner functions come later and win
    for node in ast.walk(tree):
        name = owner.get(node, "<module>")
        if isinstance(node, ast.BinOp) and isinstance(node.op, ast.MatMult):
            yield f"{path.name}:{node.lineno} {name}: @ (BLAS)"
        elif (isinstance(node, ast.BinOp) and isinstance(node.op, ast.Pow)
              and not (isinstance(node.right, ast.Constant) and node.right.value == 2)
              and name not in ALLOWED_POW):
            yield f"{path.name}:{node.lineno} {name}: ** (np.power on arrays)"
        elif (isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute)
              and node.func.attr == "dot"):
            yield f"{path.name}:{node.lineno} {name}: .dot() (BLAS)"


def test_the_simulation_source_has_no_matmul_dot_or_power_operators():
    # x ** 2 is np.square on an array (exact); any other power is np.power (SIMD code)
    found = sorted({o for p in LOOP_MODULES for o in _offences(p)})
    assert not found, found
