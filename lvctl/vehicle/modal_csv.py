"""Modal data as CSV: bring the modes of your own finite-element model.

Long format, one row per (mode, flight time, station), units in the header names as in
every lvctl table (:mod:`lvctl.io.table`)::

    # lvctl modal data                          <- optional comment lines: free text,
    # vehicle: saturn_v_class                   <- or "key: value" metadata
    mode,kind,time_s,freq_hz,generalized_mass_kg,damping,station_m,shape,slope_per_m
    bending_1,bending,0.0,1.103038,1045763.75,0.01,0.0,1.0,-0.0219
    bending_1,bending,0.0,1.103038,1045763.75,0.01,2.0002,0.956,-0.0218
    ...

* ``mode`` names the mode and ``kind`` is ``bending`` or ``axial`` (one kind per mode);
  the modes keep the order of their first rows (bending modes are used in that order).
* The rows of one mode give its flight times in increasing order, the rows of one time
  together, stations strictly increasing, and the same stations at every time.
* ``freq_hz``, ``generalized_mass_kg`` and ``damping`` belong to (mode, time): repeated
  on each of its rows, equal on all of them.
* ``shape`` is the deflection (lvctl's normalisation is ``+1`` at the gimbal, ``x = 0``;
  the generalized mass must match whatever normalisation is used) and ``slope_per_m``
  its slope, forward positive.

* Bounds: at most :data:`lvctl.vehicle.schema.MAX_MODES` modes of each kind (as
  ``structure.beam.n_modes``), ``freq_hz`` at most
  :data:`lvctl.vehicle.plausible.MAX_MODE_FREQ_HZ`; number cells in ASCII decimal notation
  (a non-breaking or other Unicode space is refused, not stripped). A vehicle that reads
  the file (``[structure] modes_csv``) also refuses times past the end of its flight and a
  generalized mass that does not match the shape
  (:data:`lvctl.vehicle.plausible.GENERALIZED_MASS_RATIO`).

Every problem of a file is reported at once, each naming the file, the line, the column
and the value. Numbers are written in Python's shortest round-trip form, so a table
written and read back is equal.
"""

from __future__ import annotations

import csv
import math
import os
from collections.abc import Iterable, Mapping
from pathlib import Path

import numpy as np

from lvctl.core.toml import read_text
from lvctl.errors import InputError
from lvctl.io.atomic import atomic_write
from lvctl.io.table import BLANKS, MAX_LINE_CHARS, number_cell, toml_line_problem
from lvctl.vehicle.plausible import MAX_MODE_FREQ_HZ, MODE_FREQ_REASON
from lvctl.vehicle.schema import MAX_MODES, ModeTable

__all__ = ["MODAL_COLUMNS", "read_modal_csv", "write_modal_csv", "modal_csv_problems"]

#: Columns of a modal-data CSV, in the order written.
MODAL_COLUMNS = ("mode", "kind", "time_s", "freq_hz", "generalized_mass_kg", "damping",
                 "station_m", "shape", "slope_per_m")
_KINDS = ("bending", "axial")
#: ``column: (low, high, low included, below, above)`` for the bounded numeric columns.
_BOUNDS = {
    "time_s": (0.0, math.inf, True, "must not be negative", ""),
    "freq_hz": (0.0, MAX_MODE_FREQ_HZ, False, "must be positive", MODE_FREQ_REASON),
    "generalized_mass_kg": (0.0, math.inf, False, "must be positive", ""),
    "damping": (0.0, 1.0, True, "must lie in [0, 1)", "must lie in [0, 1): a damping ratio "
                "of 1 or more is critically damped or over-damped, no vibration mode"),
}
_PER_TIME = ("freq_hz", "generalized_mass_kg", "damping")
_RTOL = 1e-9  # equal values of one (mode, time), and equal stations at every time
#: Problems listed in one message (the rest are counted).
MAX_PROBLEMS = 50


class _Row:
    __slots__ = ("line", "mode", "kind", "v")

    def __init__(self, line: int, mode: str, kind: str, v: dict[str, float]):
        self.line, self.mode, self.kind, self.v = line, mode, kind, v


def _close(a: float, b: float) -> bool:
    return abs(a - b) <= _RTOL * max(abs(a), abs(b), 1.0)


def _list(xs: Iterable[float], n: int = 5) -> str:
    xs = list(xs)
    text = ", ".join(f"{x:g}" for x in xs[:n])
    return text + (f", ... ({len(xs)} in all)" if len(xs) > n else "")


def _parse(name: str, text: str, problems: list[str]) -> tuple[list[_Row], set[str] | None]:
    """Header and cells: the rows whose cells are all good, and the modes of bad rows.

    The second item is None when a bad row names no mode (then no mode's structure can
    be judged until the cells are right).
    """
    header: list[str] | None = None
    rows: list[_Row] = []
    bad_modes: set[str] | None = set()

    def bad_row(cells: list[str]) -> None:
        nonlocal bad_modes
        j = header.index("mode") if header and "mode" in header else 0
        mode = cells[j].strip() if j < len(cells) else ""
        if not mode or bad_modes is None:
            bad_modes = None
        else:
            bad_modes.add(mode)

    for lineno, line in enumerate(text.splitlines(), start=1):
        if len(line) > MAX_LINE_CHARS:
            problems.append(f"{name}, line {lineno}: {len(line)} characters, longer than any "
                            f"table line ({MAX_LINE_CHARS})")
            bad_modes = None
            continue
        if not line.strip():
            continue
        if line.lstrip().startswith("#"):
            continue
        if header is None and toml_line_problem(line):
            problems.append(f"{name}, line {lineno}: {toml_line_problem(line)}")
            return [], None
        if "\x00" in line:
            problems.append(f"{name}, line {lineno}: a NUL byte (column "
                            f"{line.count(',', 0, line.index(chr(0))) + 1}): not a text CSV")
            bad_modes = None
            continue
        try:
            cells = next(csv.reader([line]))
        except csv.Error as exc:
            problems.append(f"{name}, line {lineno}: not a CSV row ({exc})")
            bad_modes = None
            continue
        if header is None:
            header = [h.strip() for h in cells]
            bad = _header_problems(header)
            if bad:
                problems.extend(f"{name}, line {lineno}: {b}" for b in bad)
                return [], None
            continue
        if len(cells) != len(header):
            problems.append(f"{name}, line {lineno}: {len(cells)} cells but the header has "
                            f"{len(header)}")
            bad_row(cells)
            continue
        row = _cells(name, lineno, dict(zip(header, (c.strip(BLANKS) for c in cells),
                                            strict=True)), problems)
        if row is None:
            bad_row(cells)
        else:
            rows.append(row)
    if header is None:
        problems.append(f"{name}: empty file: no header line (expected "
                        f"{','.join(MODAL_COLUMNS)})")
    elif not rows and not problems:
        problems.append(f"{name}: no data rows below the header")
    return rows, bad_modes


def _header_problems(header: list[str]) -> list[str]:
    out = []
    dup = sorted({h for h in header if header.count(h) > 1})
    if dup:
        out.append(f"duplicate column(s) {dup}")
    missing = [c for c in MODAL_COLUMNS if c not in header]
    unknown = [h for h in header if h not in MODAL_COLUMNS]
    if missing:
        out.append(f"missing column(s) {missing}; the header has {header}")
    if unknown:
        out.append(f"unknown column(s) {unknown} (the columns are {', '.join(MODAL_COLUMNS)}; "
                   "units belong in the names, e.g. freq_hz)")
    return out


def _cells(name: str, lineno: int, cells: dict[str, str], problems: list[str]) -> _Row | None:
    where = f"{name}, line {lineno}"
    ok = True
    mode, kind = cells["mode"].strip(), cells["kind"].strip()
    if not mode:
        problems.append(f"{where}: column 'mode' is empty (name the mode, e.g. bending_1)")
        ok = False
    if kind not in _KINDS:
        problems.append(f"{where}: column 'kind' has {kind!r}: the kind is 'bending' or "
                        "'axial'")
        ok = False
    v: dict[str, float] = {}
    for col in MODAL_COLUMNS[2:]:
        cell = cells[col]
        try:
            x = number_cell(cell)
        except ValueError as exc:
            why = str(exc).replace("e.g. speed_m_s", "e.g. freq_hz")
            problems.append(f"{where}: column {col!r} has {cell!r}, {why}")
            ok = False
            continue
        if not math.isfinite(x):
            problems.append(f"{where}: column {col!r} has {cell!r}: must be a finite number")
            ok = False
            continue
        if col in _BOUNDS:
            lo, hi, closed, below, above = _BOUNDS[col]
            if x > hi or x < lo or (x == lo and not closed) or (col == "damping" and x >= hi):
                what = above if x >= hi else below
                problems.append(f"{where}: column {col!r} has {cell!r}: {what}")
                ok = False
        v[col] = x
    return _Row(lineno, mode, kind, v) if ok else None


def _mode_table(name: str, mode: str, rows: list[_Row], problems: list[str]) -> ModeTable | None:
    """One mode's rows (file order, all cells good) into a table, or its problems."""
    n0 = len(problems)
    where = f"{name}: mode {mode!r}"
    kinds = {r.kind for r in rows}
    if len(kinds) > 1:
        r = next(r for r in rows if r.kind != rows[0].kind)
        problems.append(f"{name}, line {r.line}: column 'kind' has {r.kind!r} but mode {mode!r} "
                        f"is {rows[0].kind!r} on line {rows[0].line} (one kind per mode)")
    blocks: list[list[_Row]] = []
    for r in rows:
        t = r.v["time_s"]
        if blocks and t == blocks[-1][0].v["time_s"]:
            blocks[-1].append(r)
            continue
        if blocks and t < blocks[-1][0].v["time_s"]:
            prev = blocks[-1][0]
            seen = any(b[0].v["time_s"] == t for b in blocks)
            problems.append(
                f"{name}, line {r.line}: column 'time_s' has {t!r} after {prev.v['time_s']!r} "
                f"(line {prev.line}) for mode {mode!r}: "
                + ("the rows of one time must be together" if seen else
                   "times must increase (rows of one time together, times in increasing "
                   "order)"))
            return None
        blocks.append([r])
    for b in blocks:
        first = b[0]
        for r in b[1:]:
            for col in _PER_TIME:
                if not _close(r.v[col], first.v[col]):
                    problems.append(
                        f"{name}, line {r.line}: column {col!r} has {r.v[col]!r} but line "
                        f"{first.line} has {first.v[col]!r} for mode {mode!r} at time_s = "
                        f"{first.v['time_s']!r} (one value per mode and time)")
        for a, r in zip(b, b[1:], strict=False):
            if not r.v["station_m"] > a.v["station_m"]:
                problems.append(
                    f"{name}, line {r.line}: column 'station_m' has {r.v['station_m']!r} after "
                    f"{a.v['station_m']!r} (line {a.line}) for mode {mode!r} at time_s = "
                    f"{first.v['time_s']!r}: stations must increase strictly")
                break
    if len(problems) > n0:
        return None
    x = [r.v["station_m"] for r in blocks[0]]
    if len(x) < 2:
        problems.append(f"{where}: 1 station (line {rows[0].line}); a mode shape needs at "
                        "least 2")
        return None
    t0 = blocks[0][0].v["time_s"]
    for b in blocks[1:]:
        xb = [r.v["station_m"] for r in b]
        if len(xb) == len(x) and all(_close(p, q) for p, q in zip(xb, x, strict=True)):
            continue
        missing = [p for p in x if not any(_close(p, q) for q in xb)]
        extra = [q for q in xb if not any(_close(p, q) for p in x)]
        t = b[0].v["time_s"]
        text = []
        if missing:
            text.append(f"station_m {_list(missing)} missing")
        if extra:
            text.append(f"station_m {_list(extra)} not at time_s = {t0!r}")
        problems.append(
            f"{name}, lines {b[0].line}-{b[-1].line}: mode {mode!r} at time_s = {t!r}: "
            f"{'; '.join(text) or 'stations differ'} (every time needs the stations of "
            f"time_s = {t0!r}, lines {blocks[0][0].line}-{blocks[0][-1].line})")
    if len(problems) > n0:
        return None

    def col(c):
        return tuple(float(b[0].v[c]) for b in blocks)

    def rows_of(c):
        return tuple(tuple(float(r.v[c]) for r in b) for b in blocks)

    return ModeTable(name=mode, t_s=col("time_s"), freq_hz=col("freq_hz"),
                     generalized_mass_kg=col("generalized_mass_kg"), damping=col("damping"),
                     x_m=tuple(float(v) for v in x), shape=rows_of("shape"),
                     slope_per_m=rows_of("slope_per_m"), kind=rows[0].kind)


def modal_csv_problems(path: str | os.PathLike) -> tuple[tuple[ModeTable, ...], list[str]]:
    """Read a modal-data CSV; return ``(modes, problems)``, ``modes`` empty on a problem.

    Parameters
    ----------
    path : path-like
        The CSV file.

    Returns
    -------
    (tuple of ModeTable, list of str)
        Every problem found, each naming the file, the line, the column and the value.
    """
    name = str(path)
    text, bad = read_text(Path(path), what="modal-data CSV")
    if bad:
        return (), [f"{name}: {b}" for b in bad]
    problems: list[str] = []
    rows, bad_modes = _parse(name, text, problems)
    groups: dict[str, list[_Row]] = {}
    for r in rows:
        groups.setdefault(r.mode, []).append(r)
    for kind in _KINDS:
        firsts = [rs[0] for rs in groups.values() if rs[0].kind == kind]
        if len(firsts) > MAX_MODES:
            r = firsts[MAX_MODES]
            problems.append(f"{name}, line {r.line}: column 'mode' has {r.mode!r}, {kind} mode "
                            f"{MAX_MODES + 1} of {len(firsts)}: a vehicle keeps at most "
                            f"{MAX_MODES} {kind} modes (as structure.beam.n_modes)")
            return (), problems
    modes = []
    for mode, rs in groups.items():
        if bad_modes is None or mode in bad_modes:
            continue  # its structure is judged once its cells are right
        mt = _mode_table(name, mode, rs, problems)
        if mt is not None:
            modes.append(mt)
    return (tuple(modes), []) if not problems else ((), problems)


def _message(path: str | os.PathLike, problems: list[str]) -> str:
    """One message for a list of problems (the first :data:`MAX_PROBLEMS` of them)."""
    shown = problems[:MAX_PROBLEMS]
    more = len(problems) - len(shown)
    head = [f"{len(problems)} problem(s) in {path}:"] if len(problems) > 1 else []
    tail = [f"... and {more} more problem(s)"] if more else []
    return "\n".join(head + shown + tail)


def read_modal_csv(path: str | os.PathLike) -> tuple[ModeTable, ...]:
    """Read modal data (one row per mode, flight time and station) from a CSV file.

    Parameters
    ----------
    path : path-like
        The CSV file (format in :mod:`lvctl.vehicle.modal_csv`).

    Returns
    -------
    tuple of ModeTable
        In the order of each mode's first row.

    Raises
    ------
    InputError
        Listing every problem, each naming the file, the line, the column and the value:
        a missing, empty or non-UTF-8 file, a TOML file, a line over
        :data:`lvctl.io.table.MAX_LINE_CHARS` characters, a missing or unknown column, a
        cell that is not a finite ASCII-decimal number or outside its range, an unknown
        kind, more than :data:`lvctl.vehicle.schema.MAX_MODES` modes of a kind, times that
        do not increase, values of one (mode, time) that differ, stations missing at a
        time.
    """
    modes, problems = modal_csv_problems(path)
    if problems:
        raise InputError(_message(path, problems))
    return modes


def _check_modes(modes, where: str) -> list[ModeTable]:
    modes = list(modes)
    if not modes:
        raise InputError(f"{where}: no modes to write")
    names = []
    for i, m in enumerate(modes):
        if not isinstance(m, ModeTable):
            raise InputError(f"{where}: modes[{i}] is a {type(m).__name__}, not a ModeTable")
        label = f"{where}: modes[{i}] ({m.name!r})"
        if not m.name or m.name != m.name.strip() or m.name.startswith("#") or \
                any(c in m.name for c in "\r\n"):
            raise InputError(f"{label}: a mode name is non-empty text without surrounding "
                             "spaces, line breaks or a leading '#'")
        if m.kind not in _KINDS:
            raise InputError(f"{label}: kind {m.kind!r} is not 'bending' or 'axial'")
        nt, nx = len(m.t_s), len(m.x_m)
        for c in _PER_TIME:
            if len(getattr(m, c)) != nt:
                raise InputError(f"{label}: {c} has {len(getattr(m, c))} values for {nt} times")
        for c in ("shape", "slope_per_m"):
            if np.shape(np.asarray(getattr(m, c), dtype=float)) != (nt, nx):
                raise InputError(f"{label}: {c} is not {nt} times x {nx} stations")
        names.append(m.name)
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise InputError(f"{where}: duplicate mode name(s) {dup}")
    return modes


def write_modal_csv(modes: Iterable[ModeTable], path: str | os.PathLike, *,
                    meta: Mapping[str, object] | None = None) -> Path:
    """Write modal tables to a CSV file (atomically) that :func:`read_modal_csv` reads back.

    Parameters
    ----------
    modes : iterable of ModeTable
        The modes, written in order.
    path : path-like
        Destination.
    meta : mapping, optional
        Written as ``# key: value`` lines above the header (e.g. the vehicle's name).

    Returns
    -------
    pathlib.Path
        The path written.

    Raises
    ------
    InputError
        No modes, duplicate names, a name the reader would not read back, or tables of
        inconsistent sizes.
    """
    modes = _check_modes(modes, str(path))
    with atomic_write(path) as fh:
        fh.write("# lvctl modal data: one row per mode, flight time and station\n")
        for k, v in (meta or {}).items():
            fh.write(f"# {k}: {v}\n")
        w = csv.writer(fh, lineterminator="\n")
        w.writerow(MODAL_COLUMNS)
        for m in modes:
            shape = np.asarray(m.shape, dtype=float)
            slope = np.asarray(m.slope_per_m, dtype=float)
            for k, t in enumerate(m.t_s):
                per_t = [repr(float(t)), repr(float(m.freq_hz[k])),
                         repr(float(m.generalized_mass_kg[k])), repr(float(m.damping[k]))]
                for j, x in enumerate(m.x_m):
                    w.writerow([m.name, m.kind, *per_t, repr(float(x)),
                                repr(float(shape[k, j])), repr(float(slope[k, j]))])
    return Path(path)
