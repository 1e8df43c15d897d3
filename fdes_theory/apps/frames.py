"""Writing camera frames to a directory without touching files the toolkit did not write.

A directory of frames holds a marker file, ``.fdes_frames``, listing the files
this module wrote there. Writing into a directory that holds any other file is
refused unless ``force`` is given (and even then only the frame files are
written; nothing else is removed). The frames of an earlier run, listed in the
marker, are replaced.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import FDESError

__all__ = ["MARKER", "check_frames_dir", "frame_name", "write_frames"]

MARKER = ".fdes_frames"


def frame_name(cycle: int) -> str:
    """The file name of a cycle's frame, e.g. ``frame_007.png``."""
    return f"frame_{cycle:03d}.png"


def _ours(directory: Path) -> set[str]:
    marker = directory / MARKER
    if not marker.is_file():
        return set()
    return {line.strip() for line in marker.read_text(encoding="utf-8").splitlines()
            if line.strip()} | {MARKER}


def check_frames_dir(directory, *, force: bool = False) -> None:
    """Raise unless ``directory`` is absent, empty, or holds only files written here."""
    d = Path(directory)
    if d.exists() and not d.is_dir():
        raise FDESError(f"--frames: {d} exists and is not a directory")
    if not d.exists() or force:
        return
    foreign = sorted(p.name for p in d.iterdir() if p.name not in _ours(d))
    if foreign:
        raise FDESError(f"--frames: {d} holds files this command did not write "
                        f"({foreign[0]}{', ...' if len(foreign) > 1 else ''}); "
                        "add --force to write into it anyway")


def write_frames(directory, frames) -> list[Path]:
    """Write ``(cycle, RGB uint8 frame)`` pairs as PNG files; returns the paths written."""
    from PIL import Image  # pillow comes with matplotlib

    d = Path(directory)
    d.mkdir(parents=True, exist_ok=True)
    for old in sorted(_ours(d) - {MARKER}):   # frames of an earlier run, written here
        (d / old).unlink(missing_ok=True)
    written, names = [], set()
    for cycle, frame in frames:
        path = d / frame_name(int(cycle))
        Image.fromarray(np.asarray(frame, dtype=np.uint8)).save(path)
        names.add(path.name)
        written.append(path)
    (d / MARKER).write_text("\n".join(sorted(names)) + "\n", encoding="utf-8")
    return written
