"""Every python example of docs/*.md runs, in order, as a reader would paste them.

As tests/project/test_readme_examples.py does for the README: the ```python blocks of one page
run in order in one namespace (a later block uses what an earlier one defined), in a
temporary working directory (examples write files), with matplotlib's Agg backend.
A failure names the page, the block number and its line. A block preceded by the
line ``<!-- docs-test: slow -->`` runs only with ``-m slow``; keep that for a long
block whose calls a faster block of the docs already runs.
"""

import re
from pathlib import Path

import matplotlib
import pytest

matplotlib.use("Agg")

ROOT = Path(__file__).resolve().parents[2]
DOCS = ROOT / "docs"

SLOW_MARK = "<!-- docs-test: slow -->"
_OPEN = re.compile(r"^```python[ \t]*$")
_CLOSE = re.compile(r"^```[ \t]*$")


class DocExampleError(AssertionError):
    """A python block of a markdown page raised."""


def python_blocks(text):
    """The ```python blocks of a markdown text: (line of the fence, code, slow) each."""
    blocks, lines, i = [], text.splitlines(), 0
    while i < len(lines):
        if _OPEN.match(lines[i]):
            start = i
            j = i + 1
            while j < len(lines) and not _CLOSE.match(lines[j]):
                j += 1
            if j == len(lines):
                raise DocExampleError(f"line {start + 1}: ```python block is never closed")
            slow = start > 0 and lines[start - 1].strip() == SLOW_MARK
            blocks.append((start + 1, "\n".join(lines[start + 1:j]) + "\n", slow))
            i = j
        i += 1
    return blocks


def run_blocks(name, blocks, *, include_slow=False):
    """Run the blocks in order in one namespace; the namespace, or DocExampleError."""
    ns = {"__name__": f"docs_example_{Path(name).stem}"}
    for k, (line, code, slow) in enumerate(blocks):
        if slow and not include_slow:
            continue
        where = f"{name}: python block {k} (line {line})"
        try:
            exec(compile(code, where, "exec"), ns)  # noqa: S102
        except Exception as exc:
            raise DocExampleError(f"{where} raised {type(exc).__name__}: {exc}") from exc
    return ns


def _pages():
    return sorted(p for p in DOCS.glob("*.md") if python_blocks(p.read_text()))


PAGES = _pages()


def _run_page(path, tmp_path, monkeypatch, *, include_slow):
    monkeypatch.chdir(tmp_path)                # examples write files (gains.csv, plots)
    # the ascent example solves in CasADi's virtual machine (same optimum, tested in
    # tests/unit/test_trajectory_kernels.py) instead of compiling the kernels once (10-20 s)
    monkeypatch.setenv("LVCTL_COMPILE_KERNELS", "0")
    import matplotlib.pyplot as plt

    try:
        return run_blocks(f"docs/{path.name}", python_blocks(path.read_text()),
                          include_slow=include_slow)
    finally:
        plt.close("all")


@pytest.mark.parametrize("path", PAGES, ids=[p.name for p in PAGES])
def test_docs_python_examples_run(path, tmp_path, monkeypatch):
    _run_page(path, tmp_path, monkeypatch, include_slow=False)


_SLOW_PAGES = [p for p in PAGES if any(b[2] for b in python_blocks(p.read_text()))]


@pytest.mark.slow
@pytest.mark.parametrize("path", _SLOW_PAGES, ids=[p.name for p in _SLOW_PAGES])
def test_docs_python_examples_run_with_slow_blocks(path, tmp_path, monkeypatch):
    _run_page(path, tmp_path, monkeypatch, include_slow=True)


def test_every_docs_python_block_is_collected():
    # an independent, looser count of python fences: a fence the parser would miss
    # (indented, trailing text, ```py) would otherwise be silently skipped
    loose = re.compile(r"^\s*```\s*(python3?|py)\b", re.I | re.M)
    pages = set()
    for p in sorted(DOCS.glob("*.md")):
        text = p.read_text()
        n = len(loose.findall(text))
        assert n == len(python_blocks(text)), \
            f"docs/{p.name}: {n} python fences, {len(python_blocks(text))} collected"
        if n:
            pages.add(p.name)
    assert pages == {p.name for p in PAGES}
    assert len(pages) >= 10
    # a block skipped by default must be covered by the slow test
    assert {p.name for p in _SLOW_PAGES} <= pages


def test_docs_python_blocks_are_python():
    # shell commands and sketches belong in ```sh / ```console / ```text blocks
    for p in PAGES:
        for line, code, _ in python_blocks(p.read_text()):
            compile(code, f"docs/{p.name} line {line}", "exec")  # a SyntaxError fails
            first = code.lstrip().split(maxsplit=1)[0] if code.strip() else ""
            assert first not in {"$", "lvctl", "python", "python3", "pip"}, \
                f"docs/{p.name} line {line}: a shell command in a ```python block"


def test_runner_reports_a_broken_block(tmp_path, monkeypatch):
    page = tmp_path / "broken.md"
    page.write_text("# A page\n\n```python\nx = 1\n```\n\ntext\n\n```sh\nlvctl --help\n```\n\n"
                    "```python\ny = x + undefined_name\n```\n\n```python\nz = 3\n```\n")
    blocks = python_blocks(page.read_text())
    assert [b[0] for b in blocks] == [3, 13, 17]
    with pytest.raises(DocExampleError, match=r"broken\.md: python block 1 \(line 13\) raised "
                                              r"NameError: name 'undefined_name'"):
        _run_page(page, tmp_path, monkeypatch, include_slow=False)
    # the namespace is shared in order: block 0's x reaches a later block
    page.write_text("```python\nx = 1\n```\n\n```python\nassert x == 1\ny = 2\n```\n")
    assert _run_page(page, tmp_path, monkeypatch, include_slow=False)["y"] == 2
    # a slow-marked block runs only on request; an unclosed fence is an error
    page.write_text(f"{SLOW_MARK}\n```python\nraise RuntimeError('long')\n```\n")
    assert "x" not in _run_page(page, tmp_path, monkeypatch, include_slow=False)
    with pytest.raises(DocExampleError, match="RuntimeError: long"):
        _run_page(page, tmp_path, monkeypatch, include_slow=True)
    with pytest.raises(DocExampleError, match="never closed"):
        python_blocks("```python\nx = 1\n")

