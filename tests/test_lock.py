"""The lock (requirements/lock.txt, `make lock`) agrees with pyproject.toml: every dependency and
every extra's requirement is pinned there, with hashes, at a version inside its range, and the
lock names no package index (pip's own configuration decides where packages come from)."""

import re
import tomllib
from pathlib import Path

import pytest
from packaging.markers import default_environment
from packaging.requirements import Requirement
from packaging.utils import canonicalize_name
from packaging.version import Version

ROOT = Path(__file__).resolve().parents[1]
LOCK = ROOT / "requirements" / "lock.txt"
PROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
# The environment the lock was resolved for (Makefile: lock).
LOCKED_FOR = dict(default_environment(), python_version="3.11", python_full_version="3.11.0",
                  sys_platform="linux", platform_system="Linux", platform_machine="x86_64",
                  os_name="posix", implementation_name="cpython",
                  platform_python_implementation="CPython")


def entries(text):
    """{name: (version, [hashes])} of a hashed requirements file (continuation lines joined)."""
    out = {}
    for line in text.replace("\\\n", " ").splitlines():
        line = line.strip()
        if not line or line.startswith("#"):   # uv writes its comments on lines of their own
            continue
        spec, *options = line.split(" --hash=")
        req = Requirement(spec.strip())
        (pin,) = req.specifier   # exactly one ==
        assert pin.operator == "==", line
        out[canonicalize_name(req.name)] = (Version(pin.version), [o.strip() for o in options])
    return out


PINS = entries(LOCK.read_text())
REQUIREMENTS = [(None, r) for r in PROJECT["dependencies"]] + [
    (extra, r) for extra, reqs in PROJECT["optional-dependencies"].items() for r in reqs]


def test_the_lock_pins_every_package_with_hashes():
    assert len(PINS) > 50
    for name, (_, hashes) in PINS.items():
        assert hashes and all(re.fullmatch(r"sha256:[0-9a-f]{64}", h) for h in hashes), name


@pytest.mark.parametrize("extra, requirement", REQUIREMENTS,
                         ids=[f"{e or 'dependencies'}:{r}" for e, r in REQUIREMENTS])
def test_every_requirement_of_pyproject_is_pinned_inside_its_range(extra, requirement):
    req = Requirement(requirement)
    if req.marker is not None and not req.marker.evaluate(LOCKED_FOR):
        pytest.skip(f"{requirement}: not for CPython 3.11 on x86-64 Linux")
    name = canonicalize_name(req.name)
    assert name in PINS, (
        f"{requirement} ({extra or 'dependencies'}) is not in {LOCK.name}: make lock")
    version, _ = PINS[name]
    assert req.specifier.contains(version, prereleases=True), (
        f"{LOCK.name} pins {name}=={version}, outside {requirement}: make lock")


def test_the_makefile_installs_and_locks_the_extras_of_pyproject():
    makefile = (ROOT / "Makefile").read_text()
    (extras,) = re.findall(r"^EXTRAS\s*:=\s*(\S+)$", makefile, re.M)
    installed = set(extras.split(","))
    assert installed <= set(PROJECT["optional-dependencies"])
    # the extras left out (faudes, dask) ask for nothing the installed ones do not
    others = {r for e, reqs in PROJECT["optional-dependencies"].items() if e not in installed
              for r in reqs}
    wanted = {r for e in installed for r in PROJECT["optional-dependencies"][e]}
    assert others <= wanted


def test_the_lock_names_no_index_or_host():
    text = LOCK.read_text()
    assert not re.search(r"^\s*-(-index-url|-extra-index-url|-find-links|i|f)\b", text, re.M)
    assert "://" not in text and "file:" not in text
