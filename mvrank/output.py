"""Writing results: atomically, so that an interrupted or failed write leaves no half-written file."""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import TextIO


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike[str], suffix: str = "") -> Iterator[Path]:
    """A temporary file name beside `path` (ending in `suffix`), for writers that want a name rather than a stream
    (matplotlib's ``savefig``): renamed onto `path` when the block ends without an exception, removed when it does
    not, so `path` is either the old file or the whole new one. The file gets the usual permissions (0666 less the
    umask), not the 0600 of a temporary file."""
    target = Path(path)
    folder = target.parent if str(target.parent) else Path(".")
    fd, tmp = tempfile.mkstemp(dir=folder, prefix=f".{target.name}.", suffix=suffix)
    os.close(fd)
    try:
        yield Path(tmp)
        mask = os.umask(0)
        os.umask(mask)
        os.chmod(tmp, 0o666 & ~mask)
        os.replace(tmp, target)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


@contextlib.contextmanager
def atomic_writer(path: str | os.PathLike[str]) -> Iterator[TextIO]:
    """A text file to write `path` through (`atomic_path`): `path` is either the old file or the whole new one."""
    with atomic_path(path) as tmp, open(tmp, "w", encoding="utf-8") as fh:
        yield fh


def write_atomically(path: str | os.PathLike[str], text: str) -> None:
    """Write `text` to `path` atomically (`atomic_writer`)."""
    with atomic_writer(path) as fh:
        fh.write(text)
