"""Writing results: atomically, so that an interrupted or failed write leaves no half-written file; tables whose
columns never run together; progress bars only on a terminal.

`table(head, rows)` is the one table printer of the commands (every column as wide as its widest cell, columns
separated by two spaces whatever a value's length). `progress_bar` is the one progress bar: drawn on standard error
when it is a terminal (and the user did not ask for quiet), a no-op otherwise, so that a redirected ``2> log`` holds
the command's messages and no bar.
"""

from __future__ import annotations

import contextlib
import os
import sys
import tempfile
from collections.abc import Container, Iterable, Iterator, Sequence
from pathlib import Path
from typing import Any, TextIO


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


GAP = "  "  # between two columns of every table: values of any length never run together


def table(head: Sequence[str], rows: Iterable[Sequence[str]], right: Container[int] = ()) -> str:
    """`head`, a rule of dashes and `rows` as text: each column as wide as its widest cell, columns separated by
    `GAP`, the columns numbered in `right` aligned right (numbers), trailing spaces dropped."""
    body = [list(map(str, r)) for r in rows]
    widths = [max([len(h), *(len(r[i]) for r in body)]) for i, h in enumerate(head)]

    def line(cells: Sequence[str]) -> str:
        return GAP.join(c.rjust(w) if i in right else c.ljust(w)
                        for i, (c, w) in enumerate(zip(cells, widths, strict=True))).rstrip()

    return "\n".join([line(head), line(["-" * w for w in widths]), *map(line, body)])


def show_progress(quiet: bool = False) -> bool:
    """Whether a command draws a progress bar: only when standard error is a terminal and `quiet` is not set."""
    return not quiet and sys.stderr.isatty()


def progress_bar(items: Iterable[Any] | None = None, *, total: int | None = None, desc: str, unit: str,
                 quiet: bool = False, **options: Any) -> Any:
    """A tqdm bar on standard error over `items` (or to `update` by hand), disabled (a no-op that still iterates,
    updates and closes) unless `show_progress(quiet)`; `options` go to tqdm (``delay``, ``leave``, ...)."""
    from tqdm import tqdm

    options.setdefault("leave", False)
    return tqdm(items, total=total, desc=desc, unit=unit, file=sys.stderr, disable=not show_progress(quiet),
                **options)
