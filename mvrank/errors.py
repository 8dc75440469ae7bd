"""Errors that reach the user as one line naming the field path and what was wrong.

`InputError("cameras[2].R[1][0]", 'expected a number, got "abc"')` prints as
``cameras[2].R[1][0]: expected a number, got "abc"``; the CLI turns it into exit status 2.
"""

from __future__ import annotations

from collections.abc import Iterable


class MvrankError(Exception):
    """Base class of every error mvrank raises on purpose."""


class InputError(MvrankError):
    """Bad input: `field` is a path such as ``cameras[2].R[1][0]`` (or ``file``)."""

    def __init__(self, field: str, message: str) -> None:
        super().__init__(f"{field}: {message}")
        self.field = field
        self.message = message


class PixelScaleError(InputError):
    """A view whose image coordinates cannot be read in pixels, under a noise model in pixels
    (`mvrank.scene.Scene.pixel_scale_problem`): `why` says what is unknown, `fix` how a scene file states it; the
    message is ``why: fix``. Callers with other words for the fix (`mvrank.testing`) use `why` alone."""

    def __init__(self, field: str, why: str, fix: str) -> None:
        super().__init__(field, f"{why}: {fix}")
        self.why = why
        self.fix = fix


def field_path(parts: Iterable[str | int], root: str = "") -> str:
    """Render a JSON path: ``("cameras", 2, "R", 1, 0)`` → ``cameras[2].R[1][0]``."""
    out = root
    for part in parts:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += f".{part}" if out else str(part)
    return out or "scene"
