"""Targets of `mvrank validate`: a library adapter, the exact reference, or a user's code (``--callable``).

`load_target` takes ``opencv`` / ``pycolmap`` / ``poselib`` (`mvrank.reference.targets`; a library that is not
installed gives a target whose every vector is *not applicable*, with the ImportError as the reason), ``exact``
(`mvrank.reference.reference`), or a callable spec:

- ``MODULE[:ATTR]``: a module found on ``sys.path`` *or in the current folder* (the folder is put in front of
  ``sys.path`` for that import only, as ``python -c "import MODULE"`` would), e.g. ``mygeom`` or
  ``mypackage.geometry:Solver``;
- ``PATH.py[:ATTR]``: a file, imported by path (`importlib.util.spec_from_file_location`) as a module named after
  the file, with its folder in front of ``sys.path`` while it runs (so that it can import its neighbours).

`from_object` turns what was loaded (a module, an object or a dict offering protocol tasks by name, or one task
function) into a `Target`, and checks its declarations (``NOT_APPLICABLE``, ``CAPABILITIES``: see
`mvrank.reference.protocol`). Every problem is a `TargetError` whose one-line message names ``--callable``, the
spec, and what was wrong.
"""

from __future__ import annotations

import difflib
import importlib
import importlib.util
import os
import re
import sys
import types
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from mvrank.reference.conventions import Conventions
from mvrank.reference.protocol import CAPABILITIES, TASKS

LIBRARIES = ("opencv", "pycolmap", "poselib")
_ATTR = re.compile(r"[A-Za-z_]\w*(\.[A-Za-z_]\w*)*\Z")


class TargetError(ValueError):
    """A ``--callable`` that cannot be loaded, offers no task of the protocol, or declares something wrong."""


@dataclass
class Target:
    """What a target offers: its task functions, whether it takes exact inputs, why it lacks the others, and the
    solvers it declares it lacks (``CAPABILITIES``)."""

    name: str
    version: str
    tasks: dict[str, Callable[..., Any]]
    exact: bool = False
    not_applicable: dict[str, str] = field(default_factory=dict)
    missing: str | None = None  # the reason the whole target is unavailable (library not installed)
    conventions: Conventions = field(default_factory=Conventions)
    capabilities: dict[str, bool] = field(default_factory=dict)  # as declared; a capability left out is True

    def reason(self, task: str) -> str:
        if self.missing:
            return self.missing
        return self.not_applicable.get(task, f"{self.name} offers no {task}()")

    def has(self, capability: str) -> bool:
        """Whether the target claims the solver (True unless ``CAPABILITIES`` says False)."""
        return self.capabilities.get(capability, True)

    @property
    def declared(self) -> bool:
        """Whether the target declares ``CAPABILITIES`` at all."""
        return bool(self.capabilities)


def _capabilities(value: Any) -> dict[str, bool]:
    """The checked ``CAPABILITIES`` declaration (`mvrank.reference.protocol`); None → {}."""
    if value is None:
        return {}
    example = "{'minimal': False, 'nonlinear': False}"
    if not isinstance(value, Mapping):
        raise TargetError(f"CAPABILITIES must be a dict such as {example}, not a {type(value).__name__} "
                          f"({_short(value)})")
    for key, flag in value.items():
        if key not in CAPABILITIES:
            raise TargetError(f"CAPABILITIES: unknown capability {_short(key)}; the known ones are "
                              + ", ".join(f"{k!r} ({what})" for k, (_, what) in CAPABILITIES.items()))
        if not isinstance(flag, bool):
            raise TargetError(f"CAPABILITIES[{key!r}] must be True or False, not {_short(flag)}")
    return dict(value)


def _not_applicable(value: Any) -> dict[str, str]:
    """The checked ``NOT_APPLICABLE`` declaration: task → reason; None → {}."""
    if value is None:
        return {}
    if not isinstance(value, Mapping):
        raise TargetError(f"NOT_APPLICABLE must be a dict of task → reason, not a {type(value).__name__}")
    for task, why in value.items():
        if task not in TASKS:
            raise TargetError(f"NOT_APPLICABLE: {_short(task)} is not a task of the protocol"
                              + _did_you_mean(str(task)))
        if not isinstance(why, str):
            raise TargetError(f"NOT_APPLICABLE[{task!r}] must be a string (the reason), not {_short(why)}")
    return dict(value)


def _short(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def _did_you_mean(name: str) -> str:
    close = difflib.get_close_matches(name, TASKS, n=1, cutoff=0.75)
    return f" (did you mean {close[0]}?)" if close else ""


def _public_callables(obj: Any) -> list[str]:
    names = obj.keys() if isinstance(obj, Mapping) else dir(obj)
    get = obj.get if isinstance(obj, Mapping) else lambda k: getattr(obj, k, None)
    return [n for n in names if isinstance(n, str) and not n.startswith("_") and callable(get(n))
            and not isinstance(get(n), type)]


def _no_tasks(obj: Any) -> TargetError:
    """The error for an object with no protocol task, naming its near misses (``Essential``, ``triangulate_``)."""
    hints = [f"{n}() → {close[0]}" for n in _public_callables(obj)
             if (close := difflib.get_close_matches(n.lower(), TASKS, n=1, cutoff=0.75)) and n not in TASKS]
    what = ("a dict" if isinstance(obj, Mapping) else f"module {obj.__name__}" if isinstance(obj, types.ModuleType)
            else f"a {type(obj).__name__}")
    return TargetError(f"{what} offers none of the protocol's tasks ({', '.join(TASKS)})"
                       + (f"; rename {', '.join(hints[:3])}" if hints else
                          "; define functions with these names (see mvrank.reference.protocol)"))


def _target(name: str, obj: Any) -> Target:
    """`from_object` without the name in its messages."""
    if callable(obj) and not isinstance(obj, types.ModuleType | type | Mapping) and hasattr(obj, "__name__"):
        if obj.__name__ not in TASKS:
            raise TargetError(f"the function {obj.__name__}() is not a task of the protocol"
                              f"{_did_you_mean(obj.__name__)}: name it after its task ({', '.join(TASKS)}), or "
                              "give the module that holds the tasks")
        return Target(name, "", {obj.__name__: obj}, bool(getattr(obj, "MVRANK_EXACT", False)),
                      capabilities=_capabilities(getattr(obj, "CAPABILITIES", None)))
    get = obj.get if isinstance(obj, Mapping) else lambda k: getattr(obj, k, None)
    tasks = {t: f for t in TASKS if callable(f := get(t))}
    if not tasks:
        raise _no_tasks(obj)
    version = get("version")
    try:
        version = version() if callable(version) else version
    except Exception as exc:
        raise TargetError(f"version() raised {type(exc).__name__}: {exc}") from exc
    return Target(name, str(version or ""), tasks, bool(get("MVRANK_EXACT")), _not_applicable(get("NOT_APPLICABLE")),
                  capabilities=_capabilities(get("CAPABILITIES")))


def from_object(name: str, obj: Any) -> Target:
    """The target of an object: a module, object or dict offering protocol tasks by name, or one task function.
    Raises `TargetError` ("NAME: what is wrong") when it offers no task or declares something invalid."""
    try:
        return _target(name, obj)
    except TargetError as exc:
        raise TargetError(f"{name}: {exc}") from None


def split_spec(spec: str) -> tuple[str, str]:
    """``MODULE[:ATTR]`` / ``PATH[:ATTR]`` → (module or path, attribute path or ''). A colon followed by anything
    but a dotted name (a Windows drive, ``C:\\x``) is part of the path."""
    head, sep, tail = spec.rpartition(":")
    if sep and head and _ATTR.match(tail):
        return head, tail
    return spec, ""


def is_path(where: str) -> bool:
    """Whether a ``--callable`` names a file rather than a module: it ends in ``.py`` or holds a path separator."""
    return where.endswith(".py") or "/" in where or os.sep in where or bool(os.altsep and os.altsep in where)


def _one_line(exc: BaseException) -> str:
    text = " ".join(str(exc).split())
    return f"{type(exc).__name__}: {text[:300]}" if text else type(exc).__name__


def _import_module(name: str) -> types.ModuleType:
    """`importlib.import_module` with the current folder in front of ``sys.path`` for this import."""
    cwd = os.getcwd()
    sys.path.insert(0, cwd)
    importlib.invalidate_caches()  # a file written since the folder was last listed
    try:
        return importlib.import_module(name)
    except ModuleNotFoundError as exc:
        top = name.partition(".")[0]
        if exc.name in (name, top):
            hint = f"./{name.replace('.', '/')}.py"
            raise TargetError(f"no module named {exc.name!r} in the current folder ({cwd}) or on sys.path; give "
                              f"a file path such as {hint}, or run mvrank validate in the folder that holds it"
                              ) from None
        raise TargetError(f"importing {name!r} failed: {_one_line(exc)}") from None
    except Exception as exc:  # a syntax error, an exception at import time: the user's module, one line
        raise TargetError(f"importing {name!r} raised {_one_line(exc)}") from None
    finally:
        sys.path.remove(cwd)  # the first occurrence: ours


def _same_file(module: Any, path: Path) -> bool:
    origin = getattr(module, "__file__", None) or getattr(module, "origin", None)
    return bool(origin) and Path(origin).resolve() == path


def _module_name(path: Path) -> str:
    """The file's own name, unless a module of that name exists elsewhere (``json.py``, ``random.py``, an
    installed package): registering the file under it would shadow that module, so a private name is used."""
    stem = path.stem
    private = "_mvrank_callable_" + re.sub(r"\W", "_", stem)
    if not stem.isidentifier():
        return private
    if stem in sys.modules:
        return stem if _same_file(sys.modules[stem], path) else private
    try:
        found = importlib.util.find_spec(stem)
    except (ImportError, ValueError):
        return private
    return stem if found is None or _same_file(found, path) else private


def _import_path(where: str) -> types.ModuleType:
    """The module of the file `where`, imported by path under the file's name (or a private name when that
    name is taken by another module)."""
    path = Path(where).expanduser()
    if not path.exists():
        raise TargetError(f"no such file {where!r} (from the current folder {os.getcwd()})")
    if path.is_dir():
        raise TargetError(f"{where!r} is a folder: give a .py file, or run in its parent folder with "
                          f"--callable {path.resolve().name}")
    if path.suffix != ".py":
        raise TargetError(f"{where!r} is not a .py file")
    path = path.resolve()
    name, n = _module_name(path), 1
    while name in sys.modules:
        if _same_file(sys.modules[name], path):  # imported before
            return sys.modules[name]
        name, n = f"{_module_name(path)}_{n}", n + 1
    spec = importlib.util.spec_from_file_location(name, path)
    if spec is None or spec.loader is None:
        raise TargetError(f"{where!r} cannot be imported as a module")
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module  # dataclasses and pickling look modules up by name
    folder = str(path.parent)
    sys.path.insert(0, folder)
    try:
        spec.loader.exec_module(module)
    except Exception as exc:
        del sys.modules[name]
        raise TargetError(f"importing {where!r} raised {_one_line(exc)}") from None
    finally:
        sys.path.remove(folder)
    return module


def load_callable(spec: str) -> Any:
    """The object a ``--callable`` spec names (a module, or an attribute of one); `TargetError` without the
    ``--callable SPEC:`` prefix otherwise."""
    where, attr = split_spec(spec)
    if not where:
        raise TargetError("empty module name: give MODULE[:ATTR] or PATH.py[:ATTR]")
    if is_path(where):
        obj: Any = _import_path(where)
    else:
        if not _ATTR.match(where):
            raise TargetError(f"{where!r} is neither a module name (letters, digits, _ and dots) nor a .py file")
        obj = _import_module(where)
    for part in filter(None, attr.split(".")):
        if not hasattr(obj, part):
            raise TargetError(f"{getattr(obj, '__name__', where)} has no attribute {part!r}"
                              + (f" (it has {', '.join(_public_callables(obj)[:6])})"
                                 if _public_callables(obj) else ""))
        obj = getattr(obj, part)
    return obj


def load_target(spec: str, conventions: Conventions | None = None) -> Target:
    """``opencv`` / ``pycolmap`` / ``poselib`` / ``exact``, or a callable (``MODULE[:ATTR]``, ``PATH.py[:ATTR]``).

    `conventions` (a callable's way of writing poses and rotations) apply to a callable only: the library
    adapters map their library's conventions themselves."""
    if conventions is not None and not conventions.is_protocol and (spec in LIBRARIES or spec == "exact"):
        raise TargetError(f"{spec}: --poses / --rotation describe a --callable; the {spec} target maps its own")
    if spec in LIBRARIES:
        try:
            module = importlib.import_module(f"mvrank.reference.targets.{spec}")
        except ImportError as exc:
            return Target(spec, "", {}, missing=f"{spec} is not installed ({exc}); pip install 'mvrank[validate]'")
        return from_object(spec, module)
    if spec == "exact":
        return from_object("exact", importlib.import_module("mvrank.reference.reference"))
    try:
        target = _target(spec, load_callable(spec))
    except TargetError as exc:
        raise TargetError(f"--callable {spec}: {exc}") from None
    if conventions is not None and not conventions.is_protocol:
        if target.exact:
            raise TargetError(f"--callable {spec}: an exact target (MVRANK_EXACT) takes the protocol's conventions")
        target.conventions = conventions
    return target
