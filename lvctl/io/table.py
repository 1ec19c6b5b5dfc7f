"""CSV tables with units in the header.

The format lvctl reads and writes everywhere::

    # lvctl gain schedule            <- optional comment lines: free text, or
    # vehicle: saturn_v_class        <- "key: value" metadata
    time_s,a0,a1_s,g2_s2_per_m       <- one header line; units are name suffixes
    0.0,0.501,1.039,0.0
    ...

Every cell below the header must be a finite number. Errors name the file,
the column and the line.
"""

from __future__ import annotations

import csv
import re
import math
import os
import unicodedata
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from lvctl.core.toml import read_text
from lvctl.errors import InputError
from lvctl.io.atomic import atomic_write

__all__ = ["Table", "read_table", "write_table"]


@dataclass(frozen=True)
class Table:
    """A numeric CSV table.

    Attributes
    ----------
    columns : dict of str to ndarray
        Column name (with its unit suffix) to values, in file order.
    meta : dict of str to str
        ``key: value`` pairs from the leading comment lines.
    path : str
        The file read ("" for an in-memory table).
    lines : ndarray of int
        The file line number of each data row (1-based), for error messages.
    """

    columns: dict[str, np.ndarray]
    meta: dict[str, str] = field(default_factory=dict)
    path: str = ""
    lines: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=int))

    def __getitem__(self, name: str) -> np.ndarray:
        """Return the column ``name``."""
        try:
            return self.columns[name]
        except KeyError:
            raise InputError(f"{self.path or 'table'}: no column {name!r}") from None

    def __contains__(self, name: object) -> bool:
        """Tell whether the table has a column ``name``."""
        return name in self.columns

    @property
    def n_rows(self) -> int:
        """Number of data rows."""
        return int(len(self.lines))

    def _where(self, row: int) -> str:
        line = int(self.lines[row]) if row < len(self.lines) else row + 1
        return f"{self.path or 'table'}, line {line} (data row {row + 1})"

    def require_increasing(self, name: str) -> None:
        """Raise :class:`InputError` unless column ``name`` strictly increases."""
        v = self[name]
        bad = np.nonzero(np.diff(v) <= 0)[0]
        if bad.size:
            r = int(bad[0]) + 1
            raise InputError(
                f"{self._where(r)}: column {name!r} must increase strictly, "
                f"got {float(v[r])!r} after {float(v[r - 1])!r}"
            )

    def require_range(self, name: str, lo: float = -math.inf, hi: float = math.inf) -> None:
        """Raise :class:`InputError` if a value of ``name`` lies outside ``[lo, hi]``."""
        v = self[name]
        bad = np.nonzero((v < lo) | (v > hi))[0]
        if bad.size:  # every row refused, in file order
            raise InputError(self.rows_message(
                bad, lambda r: f"column {name!r} = {float(v[r])!r} is outside [{lo}, {hi}]"))

    def rows_message(self, rows, problem) -> str:
        """One message naming each row of ``rows`` (file order) with ``problem(row)``."""
        rows = [int(r) for r in rows]
        shown = [f"{self._where(r)}: {problem(r)}" for r in rows[:MAX_CELL_PROBLEMS]]
        more = len(rows) - len(shown)
        return "\n".join(shown) + (f"\n... and {more} more row(s) in {self.path or 'table'}"
                                    if more else "")


def read_table(
    path: str | os.PathLike,
    *,
    required: Sequence[str] = (),
    one_of: Sequence[Sequence[str]] = (),
    min_rows: int = 1,
) -> Table:
    """Read a numeric CSV table written in lvctl's format.

    Parameters
    ----------
    path : path-like
        The CSV file.
    required : sequence of str
        Columns that must be present.
    one_of : sequence of sequence of str
        Alternative groups of columns: at least one group must be wholly present
        (e.g. ``[("speed_m_s", "direction_deg"), ("east_m_s", "north_m_s")]``).
    min_rows : int
        Fewest data rows accepted.

    Returns
    -------
    Table

    Raises
    ------
    InputError
        Missing file or column, a TOML file (its first line ``key = value`` or
        ``[table]``), a header column without a name, a cell that is not a finite number
        in ASCII decimal notation (unit strings such as ``"12 m/s"`` and non-breaking
        spaces included), ragged rows, too few rows.
    """
    p = Path(path)
    name = str(p)
    text, problems = read_text(p, what="table")
    if problems:
        raise InputError(f"{name}: {problems[0]}")
    meta: dict[str, str] = {}
    header: list[str] | None = None
    header_line = 0
    rows: list[list[str]] = []
    lines: list[int] = []
    for lineno, line, row in _rows(text, name):
        if header is None:
            first = row[0].strip() if row else ""
            if not row or first.startswith("#"):
                comment = ",".join(row).lstrip("#").strip()
                if ":" in comment:
                    k, v = comment.split(":", 1)
                    meta[k.strip()] = v.strip()
                continue
            toml = toml_line_problem(line)
            if toml:
                raise InputError(f"{name}, line {lineno}: {toml}")
            header = [h.strip() for h in row]
            header_line = lineno
            continue
        if not row or all(not c.strip() for c in row):
            continue
        if row[0].strip().startswith("#"):
            continue
        if len(row) != len(header):
            raise InputError(
                f"{name}, line {lineno}: {len(row)} cells but the header has {len(header)}"
            )
        rows.append(row)
        lines.append(lineno)
    if header is None:
        raise InputError(f"{name}: no header line")
    if "" in header:
        j = header.index("")
        raise InputError(f"{name}, line {header_line}: header column {j + 1} of {len(header)} "
                         "has no name (a trailing or doubled ',' in the header?)")
    dup = sorted({h for h in header if header.count(h) > 1})
    if dup:
        raise InputError(f"{name}: duplicate column(s) {dup}")
    missing = [c for c in required if c not in header]
    if missing:
        raise InputError(f"{name}: missing column(s) {missing}; the header has {header}")
    if one_of and not any(all(c in header for c in grp) for grp in one_of):
        alts = " or ".join("(" + ", ".join(g) + ")" for g in one_of)
        raise InputError(f"{name}: needs columns {alts}; the header has {header}")
    if len(rows) < min_rows:
        raise InputError(f"{name}: {len(rows)} data rows, at least {min_rows} needed")
    cols: dict[str, np.ndarray] = {}
    bad: list[tuple[int, int, str]] = []  # (line, column, problem): every cell refused
    for j, h in enumerate(header):
        vals = np.empty(len(rows))
        for i, row in enumerate(rows):
            cell = row[j].strip(BLANKS)
            try:
                v = number_cell(cell)
            except ValueError as exc:
                bad.append((lines[i], j, f"{name}, line {lines[i]}: column {h!r} has {cell!r}, "
                                         f"{exc}"))
                continue
            if not math.isfinite(v):
                bad.append((lines[i], j, f"{name}, line {lines[i]}: column {h!r} is {cell!r}"))
                continue
            vals[i] = v
        cols[h] = vals
    if bad:  # each row's refused cells, in file order
        bad.sort()
        shown = [b[2] for b in bad[:MAX_CELL_PROBLEMS]]
        more = len(bad) - len(shown)
        raise InputError("\n".join(shown) + (f"\n... and {more} more refused cell(s) in {name}"
                                              if more else ""))
    return Table(columns=cols, meta=meta, path=name, lines=np.asarray(lines, dtype=int))


#: Refused cells listed in one message (the rest are counted).
MAX_CELL_PROBLEMS = 20


#: Longest line of a table accepted (the csv module's field limit).
MAX_LINE_CHARS = 131072

#: A number cell: ASCII decimal notation (no ``1_0``, no non-ASCII digits), or inf/nan
#: (refused afterwards as not finite, with that message).
_NUMBER = re.compile(r"[+-]?(?:(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?|inf|infinity|nan)\Z",
                     re.IGNORECASE | re.ASCII)
#: The blanks a number cell may carry around its number: ASCII space and tab only. A
#: non-breaking space (U+00A0, pasted from a document or a spreadsheet) or another Unicode
#: space is refused, not stripped: it is invisible, and what else was pasted with it is
#: unknown.
BLANKS = " \t"
#: A line of TOML rather than a CSV header: ``key = value``, ``[table]`` or ``[[array]]``.
_TOML_LINE = re.compile(r"\s*(?:\[\[?\s*[\w.\-\"' ]+\]\]?|[\w.\-\"']+\s*=(?!=).*)\s*\Z",
                        re.ASCII)


def number_cell(cell: str) -> float:
    """The number a CSV cell holds: ASCII decimal notation (inf and nan included).

    Parameters
    ----------
    cell : str
        The cell, with the ASCII blanks around it already removed (:data:`BLANKS`).

    Returns
    -------
    float

    Raises
    ------
    ValueError
        The reason, to follow ``column 'x' has '...',`` in the caller's message.
    """
    if _NUMBER.match(cell):
        return float(cell)
    odd = next((c for c in cell if c.isspace() and c not in BLANKS), None)
    if odd is not None:
        what = unicodedata.name(odd, "Unicode space").lower()
        raise ValueError(f"which holds a {what} (U+{ord(odd):04X}): a number cell may "
                         "hold only ASCII spaces around its digits (retype the cell)")
    raise ValueError("not a number (units belong in the header, e.g. speed_m_s)")


def toml_line_problem(line: str) -> str | None:
    """A message when ``line``, where a CSV header is expected, is a line of TOML.

    Parameters
    ----------
    line : str
        The first line below a table's comments.

    Returns
    -------
    str or None
        What is wrong (the caller adds the file and line), None for a possible header.
    """
    if "," in line.split("=", 1)[0] or not _TOML_LINE.match(line):
        return None
    return (f"{line.strip()[:60]!r} is a TOML line (key = value or [table]): this looks like "
            "a TOML file (a vehicle or filter file?), not a CSV table, whose first line "
            "below its comments names the columns (e.g. time_s,a0)")


def _rows(text: str, name: str) -> Iterable[tuple[int, str, list[str]]]:
    for i, line in enumerate(text.splitlines(), start=1):
        if len(line) > MAX_LINE_CHARS:
            raise InputError(f"{name}, line {i}: {len(line)} characters, longer than any "
                             f"table line ({MAX_LINE_CHARS})")
        try:
            yield i, line, next(csv.reader([line])) if line.strip() else []
        except csv.Error as exc:
            raise InputError(f"{name}, line {i}: not a CSV line ({exc})") from None


def write_table(
    path: str | os.PathLike,
    columns: Mapping[str, Iterable[float]],
    *,
    meta: Mapping[str, object] | None = None,
    comment: str | None = None,
    fmt: str = "{:.12g}",
) -> Path:
    """Write columns to CSV atomically, units in the header names.

    Parameters
    ----------
    path : path-like
        Destination; written through a temporary file and moved into place.
    columns : mapping of str to array-like
        Column name (with unit suffix, e.g. ``time_s``) to values; equal lengths.
    meta : mapping, optional
        Written as ``# key: value`` lines above the header.
    comment : str, optional
        Free-text comment line(s) at the top (each line of a multi-line text is written
        as its own comment line).
    fmt : str
        Number format; the default keeps 12 significant digits.

    Returns
    -------
    pathlib.Path
        The path written.
    """
    names = list(columns)
    data = [np.atleast_1d(np.asarray(columns[n], dtype=float)) for n in names]
    n = {len(d) for d in data}
    if len(n) > 1:
        lens = {k: len(d) for k, d in zip(names, data, strict=True)}
        raise InputError(f"{path}: columns of unequal length {lens}")
    with atomic_write(path) as fh:
        if comment:
            for line in str(comment).splitlines():  # every line a comment line
                fh.write(f"# {line}\n")
        for k, v in (meta or {}).items():
            fh.write(f"# {k}: {v}\n")
        w = csv.writer(fh, lineterminator="\n")
        w.writerow(names)
        for row in zip(*data, strict=True):
            w.writerow([fmt.format(x) for x in row])
    return Path(path)
