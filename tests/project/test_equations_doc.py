"""docs/equations.md: every implementing name imports, every cited test exists, no cell is empty.

The tables are parsed as markdown (cells split on unescaped ``|``); in the ``Implemented by``
and ``Checked by`` columns every inline-code span is a reference. Test modules are read with
``ast``, never imported.
"""

import ast
import importlib
import re
from dataclasses import dataclass
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
DOC = ROOT / "docs" / "equations.md"
HEADER = ("Eq.", "What", "Implemented by", "Checked by")
PAPERS = ("Mori (1999)", "Ryan & Scoggins (1966)", "Sleeper (1966)", "Baron (1961)",
          "Hopkins & Davis (1972)")
TEST_REF = re.compile(r"^(tests/[\w/]+\.py)::(test_\w+)$")


@dataclass(frozen=True)
class Row:
    section: str
    line: int
    cells: tuple[str, ...]


def split_row(line: str) -> list[str]:
    """Cells of a markdown table row (``\\|`` is a literal pipe)."""
    body = line.strip()
    if body.startswith("|"):
        body = body[1:]
    if body.endswith("|") and not body.endswith("\\|"):
        body = body[:-1]
    return [c.strip() for c in re.split(r"(?<!\\)\|", body)]


def parse_tables(text: str) -> list[Row]:
    """Rows of every table whose header is ``HEADER``, tagged with their ``##`` section."""
    rows, section, in_table = [], "", False
    lines = text.splitlines()
    for n, line in enumerate(lines, start=1):
        if line.startswith("## "):
            section, in_table = line[3:].strip(), False
            continue
        if not line.lstrip().startswith("|"):
            in_table = False
            continue
        cells = split_row(line)
        if tuple(cells) == HEADER:
            in_table = True
            continue
        if in_table and all(re.fullmatch(r":?-{3,}:?", c) for c in cells):
            continue
        if in_table:
            rows.append(Row(section, n, tuple(cells)))
    return rows


def refs(cell: str) -> list[str]:
    """Inline-code spans of a cell."""
    return re.findall(r"`([^`]+)`", cell)


def resolve(name: str):
    """Import the longest module prefix of a dotted name, then follow the attributes."""
    if not re.fullmatch(r"lvctl(\.\w+)+", name):
        raise ValueError(f"{name!r} is not a dotted lvctl name")
    parts = name.split(".")
    for i in range(len(parts), 0, -1):
        mod = ".".join(parts[:i])
        try:
            obj = importlib.import_module(mod)
        except ModuleNotFoundError as exc:
            if exc.name and (mod == exc.name or mod.startswith(exc.name + ".")):
                continue  # this prefix is not a module: try a shorter one
            raise
        for attr in parts[i:]:
            obj = getattr(obj, attr)
        return obj
    raise ModuleNotFoundError(name)


def defines_test(ref: str, root: Path = ROOT) -> bool:
    """``tests/x.py::test_y``: the file exists and defines ``test_y`` at module level."""
    m = TEST_REF.match(ref)
    if m is None:
        return False
    path = root / m.group(1)
    if not path.is_file():
        return False
    tree = ast.parse(path.read_text(), filename=str(path))
    return any(isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef))
               and node.name == m.group(2) for node in tree.body)


def problems(rows: list[Row], root: Path = ROOT) -> list[str]:
    """Everything wrong with the rows: wrong cell count, empty cell, bad name, missing test."""
    out = []
    for r in rows:
        where = f"line {r.line} ({r.section})"
        if len(r.cells) != len(HEADER):
            out.append(f"{where}: {len(r.cells)} cells, expected {len(HEADER)}")
            continue
        for head, cell in zip(HEADER, r.cells, strict=True):
            if not cell:
                out.append(f"{where}: empty {head!r} cell")
        impl, check = r.cells[2], r.cells[3]
        if r.cells[2] and not refs(impl):
            out.append(f"{where}: no name in 'Implemented by'")
        for name in refs(impl):
            try:
                resolve(name)
            except (ImportError, AttributeError, ValueError) as exc:
                out.append(f"{where}: {name!r} does not resolve ({type(exc).__name__}: {exc})")
        if r.cells[3] and not refs(check):
            out.append(f"{where}: no test in 'Checked by'")
        for ref in refs(check):
            if not defines_test(ref, root):
                out.append(f"{where}: {ref!r} is not a test function of an existing file")
    return out


@pytest.fixture(scope="module")
def rows():
    return parse_tables(DOC.read_text())


def test_one_table_per_paper(rows):
    sections = [r.section for r in rows]
    for paper in PAPERS:
        assert any(s.startswith(paper) for s in sections), f"no table rows under {paper!r}"
    for paper in PAPERS:
        eqs = [r.cells[0] for r in rows if r.section.startswith(paper)]
        assert len(eqs) == len(set(eqs)), f"{paper}: an equation is listed twice: {eqs}"


def test_no_empty_cells(rows):
    bad = [p for p in problems(rows) if "cells" in p or "empty" in p]
    assert not bad, "\n".join(bad)


def test_every_implementing_name_resolves(rows):
    bad = [p for p in problems(rows) if "resolve" in p or "no name" in p]
    assert not bad, "\n".join(bad)


def test_every_checking_test_exists(rows):
    bad = [p for p in problems(rows) if "test function" in p or "no test" in p]
    assert not bad, "\n".join(bad)


def test_every_paper_equation_test_is_cited(rows):
    cited = {ref for r in rows for ref in refs(r.cells[3])}
    path = ROOT / "tests" / "reference" / "test_paper_equations.py"
    tree = ast.parse(path.read_text())
    own = {f"tests/reference/test_paper_equations.py::{n.name}" for n in tree.body
           if isinstance(n, ast.FunctionDef) and n.name.startswith("test_")}
    assert own, "tests/reference/test_paper_equations.py defines no tests"
    assert not own - cited, f"not cited in docs/equations.md: {sorted(own - cited)}"


# --- the checker itself: a typo must fail ------------------------------------------------

GOOD = (
    "## Mori (1999)\n\n"
    "| Eq. | What | Implemented by | Checked by |\n"
    "|---|---|---|---|\n"
    "| 26 | bilinear `\\|D\\|` | `lvctl.filters.digital.bilinear` | "
    "`tests/unit/test_filters_digital.py::test_bilinear_rejects_bad_input` |\n"
)


def test_checker_accepts_a_good_row():
    rows = parse_tables(GOOD)
    assert len(rows) == 1 and rows[0].cells[0] == "26" and len(rows[0].cells) == 4
    assert rows[0].cells[1] == "bilinear `\\|D\\|`", "an escaped pipe stays in its cell"
    assert problems(rows) == []


@pytest.mark.parametrize(
    ("old", "new", "expect"),
    [
        ("lvctl.filters.digital.bilinear", "lvctl.filters.digital.bilinearr", "does not resolve"),
        ("lvctl.filters.digital.bilinear", "lvctl.filters.digitl.bilinear", "does not resolve"),
        ("lvctl.filters.digital.bilinear", "numpy.linalg.eig", "does not resolve"),
        ("test_bilinear_rejects_bad_input", "test_bilinear_rejects_bad_inputs", "not a test"),
        ("tests/unit/test_filters_digital.py", "tests/test_filters_digitl.py", "not a test"),
        ("| 26 |", "|  |", "empty 'Eq.' cell"),
        ("| bilinear `\\|D\\|` |", "| |", "empty 'What' cell"),
        ("`lvctl.filters.digital.bilinear`", "", "empty 'Implemented by' cell"),
        ("`lvctl.filters.digital.bilinear`", "bilinear", "no name in 'Implemented by'"),
        ("`tests/unit/test_filters_digital.py::test_bilinear_rejects_bad_input`", "",
         "empty 'Checked by' cell"),
        ("| 26 |", "| 26 | extra |", "5 cells"),
    ],
)
def test_checker_rejects_a_bad_row(old, new, expect):
    bad = GOOD.replace(old, new, 1)
    assert bad != GOOD, "the substitution must change the row"
    found = problems(parse_tables(bad))
    assert any(expect in p for p in found), f"{expect!r} not reported; got {found}"


def test_checker_finds_tests_only_at_module_level(tmp_path):
    (tmp_path / "tests").mkdir()
    (tmp_path / "tests" / "test_x.py").write_text(
        "def test_top():\n    pass\n\n\nclass TestC:\n    def test_inner(self):\n        pass\n")
    assert defines_test("tests/test_x.py::test_top", tmp_path)
    assert not defines_test("tests/test_x.py::test_inner", tmp_path)
    assert not defines_test("tests/test_x.py::helper", tmp_path), "not a test name"
