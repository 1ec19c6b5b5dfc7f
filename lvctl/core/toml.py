"""One TOML reader for every lvctl input file: vehicles, filter files, feed files.

:func:`read_toml` turns every way a file can be unreadable into a list of problems
naming the file (and, for a bad value, the key path and the value): missing, a folder,
no permission, bytes that are not UTF-8 or a byte-order mark, a TOML syntax error (with
its line), nesting deeper than :data:`MAX_DEPTH`, integers too large to be a float, and
an empty document.
"""

from __future__ import annotations

import os
import sys
import tomllib
from pathlib import Path

__all__ = ["MAX_DEPTH", "MAX_FILE_BYTES", "read_text", "read_toml", "toml_problems",
           "tracking_inputs", "is_input", "inputs_within"]

#: Deepest nesting of tables and arrays accepted (lvctl's formats need 4).
MAX_DEPTH = 16
#: Largest input file read, bytes (lvctl's bundled files are under 200 kB).
MAX_FILE_BYTES = 64 * 2**20
_FLOAT_MAX = sys.float_info.max


def toml_problems(data, *, max_depth: int = MAX_DEPTH) -> list[str]:
    """Problems of a parsed document that no schema should meet: depth, huge integers.

    Parameters
    ----------
    data : dict
        Parsed TOML.
    max_depth : int
        Deepest nesting accepted.

    Returns
    -------
    list of str
        ``"<key path> = <value>: <problem>"`` per problem (empty when none).
    """
    out: list[str] = []
    stack = [("", data, 0)]
    while stack:
        path, v, depth = stack.pop()
        if depth > max_depth:
            out.append(f"{path or '<document>'}: nested deeper than {max_depth} levels")
            continue
        if isinstance(v, dict):
            stack.extend((f"{path}.{k}" if path else str(k), x, depth + 1) for k, x in v.items())
        elif isinstance(v, list):
            stack.extend((f"{path}[{i}]", x, depth + 1) for i, x in enumerate(v))
        elif isinstance(v, int) and not isinstance(v, bool) and abs(v) > _FLOAT_MAX:
            digits = len(str(abs(v))) if abs(v).bit_length() < 14000 else "> 4000"
            out.append(f"{path} = an integer of {digits} digits: too large for a float")
    return sorted(out)


#: Files read by the running command (resolved paths), while :func:`tracking_inputs`
#: is active: an output may not replace one of them (``lvctl.io.atomic_outputs``).
_INPUTS: set[Path] | None = None


class tracking_inputs:  # noqa: N801 - used as a context manager
    """Record the files :func:`read_text` reads inside the block (one CLI command)."""

    def __enter__(self) -> set[Path]:
        global _INPUTS
        self._old, _INPUTS = _INPUTS, set()
        return _INPUTS

    def __exit__(self, *exc) -> None:
        global _INPUTS
        _INPUTS = self._old


def is_input(path: str | os.PathLike) -> bool:
    """True when the running command read ``path`` (see :func:`tracking_inputs`)."""
    if not _INPUTS:
        return False
    try:
        return Path(path).resolve() in _INPUTS
    except OSError:
        return False


def inputs_within(folder: str | os.PathLike) -> list[Path]:
    """Files the running command read that lie inside ``folder``."""
    if not _INPUTS:
        return []
    try:
        root = Path(folder).resolve()
    except OSError:
        return []
    return sorted(p for p in _INPUTS if root == p.parent or root in p.parents)


def _is_fifo(p: Path) -> bool:
    import stat

    return stat.S_ISFIFO(p.stat().st_mode)


def read_text(path: str | os.PathLike, *, what: str = "file") -> tuple[str | None, list[str]]:
    """Read a UTF-8 text file; return ``(text, problems)`` with ``text`` None on a problem.

    Shared by every reader of lvctl's input files (TOML here, CSV in
    :func:`lvctl.io.read_table`): a folder, a missing or unreadable file, a file larger
    than :data:`MAX_FILE_BYTES`, a byte-order mark and bytes that are not UTF-8 are each
    one problem, which does not repeat the path.
    """
    p = Path(path)
    if "\0" in str(p):
        return None, ["the file name contains a NUL character"]
    try:
        if p.is_dir():
            return None, [f"is a folder, not a {what}"]
        size = p.stat().st_size
        if size > MAX_FILE_BYTES:
            return None, [f"{size} bytes: larger than any {what} ({MAX_FILE_BYTES} bytes)"]
        if p.exists() and not p.is_file() and not _is_fifo(p):
            return None, [f"is not a regular file (a device?), not a {what}"]
        with open(p, "rb") as fh:  # capped: a pipe or device has no size to check first
            raw = fh.read(MAX_FILE_BYTES + 1)
        if _INPUTS is not None:
            _INPUTS.add(p.resolve())
        if len(raw) > MAX_FILE_BYTES:
            return None, [f"more than {MAX_FILE_BYTES} bytes: larger than any {what}"]
    except FileNotFoundError:
        return None, ["no such file"]
    except OSError as exc:
        return None, [f"cannot read: {exc.strerror or exc}"]
    if raw.startswith(b"\xef\xbb\xbf"):
        return None, ["starts with a byte-order mark (save it as UTF-8 without BOM)"]
    try:
        return raw.decode("utf-8"), []
    except UnicodeDecodeError as exc:
        return None, [f"not a text file (byte {exc.start} is not UTF-8)"]


def read_toml(path: str | os.PathLike, *, what: str = "file") -> tuple[dict | None, list[str]]:
    """Read a TOML file; return ``(data, problems)`` with ``data`` None on a problem.

    Parameters
    ----------
    path : path-like
    what : str
        What the file is (for messages, e.g. ``"filter file"``).

    Returns
    -------
    (dict or None, list of str)
        Problems do not repeat the path; the caller's error class adds it.
    """
    text, problems = read_text(path, what=what)
    if problems:
        return None, problems
    if not text.strip():
        return None, [f"empty {what}"]
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        return None, [f"TOML syntax error: {exc}"]
    except RecursionError:
        return None, [f"nested deeper than {MAX_DEPTH} levels"]
    except ValueError as exc:  # e.g. an integer beyond Python's digit limit
        return None, [f"unreadable value: {exc}"]
    bad = toml_problems(data)
    return (None, bad) if bad else (data, [])
