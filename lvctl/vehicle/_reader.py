"""Generic reader from TOML mappings into frozen dataclasses.

The schema *is* the dataclasses of :mod:`lvctl.vehicle.schema`: field types give
the expected TOML types, field metadata the constraints. Every problem found is
collected with its field path (``stages[1].thrust_vac_N``) and value, so that a
user sees all of them at once.
"""

from __future__ import annotations

import dataclasses
import math
import types
import typing
import unicodedata
from collections.abc import Mapping
from typing import Any, Union

__all__ = ["Problems", "read_dataclass", "to_mapping", "fmt_value", "is_partial",
           "text_problem", "MAX_NAME_CHARS", "MAX_TEXT_CHARS", "MODE_DAMPING"]

#: Longest name accepted (vehicle, stage, tank, mode, load station), characters: a name
#: labels a table column, a plot legend and a one-line summary; 200 is a sentence.
MAX_NAME_CHARS = 200
#: Longest free text accepted (a description, a path), characters: a page of text.
MAX_TEXT_CHARS = 4000
#: A mode's damping ratio (field metadata): in [0, 1); 1 is critically damped, above it
#: over-damped, no vibration mode (structural damping is 0.005 to 0.05, baffled slosh 0.1).
MODE_DAMPING = {"min": 0.0, "max": 1.0, "max_open": True,
                "max_why": "a damping ratio of 1 or more is critically damped or over-damped: "
                           "no vibration mode"}
#: Unicode categories refused in names: control characters (NUL, newline, escape),
#: format characters (the bidirectional overrides that make a name print reversed,
#: zero-width characters) and line / paragraph separators.
_HIDDEN = ("Cc", "Cf", "Zl", "Zp", "Cs")


class Problems(list):
    """A list of problem messages, each ``path: message (got value)``."""

    def add(self, path: str, message: str, value: object = dataclasses.MISSING) -> None:
        """Record one problem at ``path`` (a problem already recorded is not repeated)."""
        got = "" if value is dataclasses.MISSING else f" (got {fmt_value(value)})"
        line = f"{path or '<top>'}: {message}{got}"
        if line not in self:
            self.append(line)


def _plain(value: object) -> object:
    """Numpy scalars and arrays as plain Python numbers and lists (for messages)."""
    if hasattr(value, "tolist") and type(value).__module__ == "numpy":
        return value.tolist()
    if isinstance(value, (tuple, list)):
        return type(value)(_plain(v) for v in value)
    return value


def fmt_value(value: object) -> str:
    """Short printable form of a value for an error message (plain numbers, no numpy)."""
    text = repr(_plain(value))
    return text if len(text) <= 60 else text[:57] + "..."


_PARTIAL = "_lvctl_partial"


def is_partial(value: object) -> bool:
    """True for an object (or a tuple holding one) built from a table with problems.

    Such objects exist only while a file is read, so that the cross-field checks of
    the tables around a bad field still run and every problem is reported in one pass;
    a reader that recorded problems raises, so none reaches a user.
    """
    if isinstance(value, tuple):
        return any(is_partial(v) for v in value)
    return bool(getattr(value, _PARTIAL, False))


class _Bad:
    """Stands for a field that could not be read: any use of it raises.

    Any use raises ``TypeError`` (``AttributeError`` for an attribute). A check that
    touches a bad field is therefore skipped (its problem is already recorded) instead
    of reporting a consequence of it, and ``is None`` tests stay false, so that an
    unreadable optional field is not taken for an absent one.
    """

    __slots__ = ()

    def __repr__(self) -> str:
        return "<unreadable>"

    def __bool__(self) -> bool:
        raise TypeError("unreadable field")

    def __getattr__(self, name: str) -> Any:
        raise AttributeError("unreadable field")

    def __len__(self) -> int:
        raise TypeError("unreadable field")

    def __iter__(self):
        raise TypeError("unreadable field")

    def __float__(self) -> float:
        raise TypeError("unreadable field")


_BAD = _Bad()


def _partial(cls: type, kwargs: dict[str, Any], bad: set[str]) -> Any:
    """An instance of ``cls`` with the fields that were read (``_BAD`` where unreadable)."""
    obj = object.__new__(cls)
    for f in dataclasses.fields(cls):
        if f.name in bad:
            v = _BAD
        elif f.name in kwargs:
            v = kwargs[f.name]
        elif f.default is not dataclasses.MISSING:
            v = f.default
        elif f.default_factory is not dataclasses.MISSING:
            v = f.default_factory()
        else:
            v = None
        object.__setattr__(obj, f.name, v)
    object.__setattr__(obj, _PARTIAL, True)
    return obj


def _join(path: str, key: str) -> str:
    return f"{path}.{key}" if path else key


def _unwrap_optional(tp: Any) -> tuple[Any, bool]:
    origin = typing.get_origin(tp)
    if origin in (Union, types.UnionType):
        args = [a for a in typing.get_args(tp) if a is not type(None)]
        if len(args) == 1 and len(typing.get_args(tp)) == 2:
            return args[0], True
    return tp, False


def text_problem(value: str, *, max_chars: int = MAX_NAME_CHARS,
                 multiline: bool = False) -> str | None:
    """What is wrong with a name or text (``None``: nothing).

    A name is one printable line of at most ``max_chars`` characters; a ``multiline``
    text may also hold newlines and tabs.
    """
    if len(value) > max_chars:
        return f"{len(value)} characters, more than {max_chars}"
    for i, ch in enumerate(value):
        if multiline and ch in "\n\t":
            continue
        if unicodedata.category(ch) in _HIDDEN:
            what = unicodedata.name(ch, "a control character")
            return (f"character {i + 1} is U+{ord(ch):04X} ({what}), which does not print"
                    + ("" if multiline else ": a name is one line of printable text"))
    return None


def _number(value: object, path: str, problems: Problems, meta: Mapping) -> float | None:
    if isinstance(value, bool) or not isinstance(value, int | float):
        kind = "a string" if isinstance(value, str) else type(value).__name__
        problems.add(path, f"expected a number, found {kind}", value)
        return None
    v = float(value)
    if not math.isfinite(v):
        problems.add(path, "must be finite", value)
        return None
    lo, hi = meta.get("min"), meta.get("max")
    if meta.get("positive") and not v > 0:
        problems.add(path, "must be positive", value)
    elif meta.get("nonnegative") and v < 0:
        problems.add(path, "must not be negative", value)
    if lo is not None and v < lo:
        problems.add(path, f"must be >= {lo}", value)
    if hi is not None and meta.get("max_open") and v >= hi:
        problems.add(path, f"must be < {hi}" + (f" ({meta['max_why']})" if meta.get("max_why")
                                                 else ""), value)
    elif hi is not None and v > hi:
        problems.add(path, f"must be <= {hi}", value)
    return v


def _read(value: object, tp: Any, path: str, problems: Problems, meta: Mapping) -> Any:
    tp, _ = _unwrap_optional(tp)
    if dataclasses.is_dataclass(tp):
        return read_dataclass(tp, value, path, problems)
    if tp is float:
        return _number(value, path, problems, meta)
    if tp is int:
        if isinstance(value, bool) or not isinstance(value, int):
            problems.add(path, "expected an integer", value)
            return None
        return int(_number(value, path, problems, meta) or 0)
    if tp is str:
        if not isinstance(value, str):
            problems.add(path, "expected a string", value)
            return None
        choices = meta.get("choices")
        if choices and value not in choices:
            problems.add(path, f"must be one of {list(choices)}", value)
        bad = text_problem(value, max_chars=meta.get("max_chars", MAX_NAME_CHARS),
                           multiline=bool(meta.get("multiline")))
        if bad:
            problems.add(path, bad, value)
        return value
    if tp is bool:
        if not isinstance(value, bool):
            problems.add(path, "expected true or false", value)
            return None
        return value
    origin = typing.get_origin(tp)
    if origin is tuple:
        (item_tp, _ellipsis) = typing.get_args(tp)
        if not isinstance(value, list):
            problems.add(path, "expected an array", value)
            return None
        if not value and not meta.get("allow_empty"):
            problems.add(path, "must not be empty", value)
            return None
        items = [_read(v, item_tp, f"{path}[{i}]", problems, meta) for i, v in enumerate(value)]
        if any(i is None for i in items):
            return None
        if any(is_partial(i) for i in items):
            return tuple(items)
        if meta.get("increasing") and item_tp is float:
            for i in range(1, len(items)):
                if not items[i] > items[i - 1]:
                    problems.add(
                        f"{path}[{i}]",
                        f"must increase strictly (after {fmt_value(items[i - 1])})",
                        items[i],
                    )
                    break
        return tuple(items)
    raise TypeError(f"unsupported schema type {tp!r} at {path}")  # a schema bug, not user input


def read_dataclass(cls: type, data: object, path: str, problems: Problems) -> Any:
    """Build ``cls`` from a mapping, recording every problem in ``problems``.

    Returns ``None`` when the data is not a table. When a problem in a field prevents
    construction, returns a partial instance (:func:`is_partial`) with the fields that
    were read, so that the cross-field checks of this table and of the tables around it
    still run: a file's problems are all reported in one pass. After construction the
    instance's ``_check(path, problems)`` hook, if defined, adds cross-field checks; on
    a partial instance, a check that needs a missing field is skipped.
    """
    if not isinstance(data, Mapping):
        problems.add(path, f"expected a table for {cls.__name__}", data)
        return None
    fields = {f.name: f for f in dataclasses.fields(cls) if f.init}
    for key in data:
        if key not in fields:
            known = ", ".join(sorted(fields))
            problems.add(_join(path, key), f"unknown key (known: {known})")
    kwargs: dict[str, Any] = {}
    bad: set[str] = set()
    ok = True
    hints = typing.get_type_hints(cls)
    for name, f in fields.items():
        fpath = _join(path, name)
        _, optional = _unwrap_optional(hints[name])
        if name not in data:
            has_default = (
                f.default is not dataclasses.MISSING or f.default_factory is not dataclasses.MISSING
            )
            if not has_default:
                problems.add(fpath, "missing required field")
                bad.add(name)
                ok = False
            continue
        value = _read(data[name], hints[name], fpath, problems, f.metadata)
        if value is None:  # a value given in the file that could not be read
            bad.add(name)
            ok = False
        elif is_partial(value):
            ok = False
        kwargs[name] = value
    obj = cls(**kwargs) if ok else _partial(cls, kwargs, bad)
    check = getattr(obj, "_check", None)
    if check is not None:
        n_before = len(problems)
        try:
            check(path, problems)
        except (ArithmeticError, ValueError, IndexError, TypeError, AttributeError, KeyError):
            # cross-field checks on values already reported as bad (or missing from a
            # partial table) may fail; the problems recorded so far say what is wrong
            if not n_before:
                raise
    return obj


def to_mapping(obj: Any) -> Any:
    """Turn a schema dataclass back into plain TOML-able data (``None`` omitted)."""
    if dataclasses.is_dataclass(obj):
        out = {}
        for f in dataclasses.fields(obj):
            if not f.init:
                continue
            v = getattr(obj, f.name)
            if v is None:
                continue
            out[f.name] = to_mapping(v)
        return out
    if isinstance(obj, tuple):
        return [to_mapping(v) for v in obj]
    return obj
