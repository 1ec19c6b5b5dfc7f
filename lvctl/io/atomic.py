"""Atomic file writes: a file appears whole or not at all."""

from __future__ import annotations

import contextlib
import os
import shutil
import tempfile
from collections.abc import Iterator
from pathlib import Path

__all__ = ["atomic_write", "atomic_write_dir"]


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


@contextlib.contextmanager
def atomic_write(path: str | os.PathLike, *, mode: str = "w", newline: str | None = "") -> Iterator:
    """Open a temporary file beside ``path`` and move it into place on success.

    Parameters
    ----------
    path : path-like
        Destination. Its parent folder is created if missing.
    mode : {"w", "wb"}
        Text or binary.
    newline : str or None
        Passed to :func:`open` in text mode ("" suits the csv module).

    Yields
    ------
    file object
        Write to it; if the block raises, the destination is left untouched.
    """
    dest = Path(path)
    dest.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{dest.name}.", suffix=".tmp", dir=dest.parent)
    os.chmod(tmp, 0o666 & ~_umask())  # mkstemp makes 0600; give the usual file mode
    try:
        kwargs = {} if "b" in mode else {"encoding": "utf-8", "newline": newline}
        with os.fdopen(fd, mode, **kwargs) as fh:
            yield fh
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, dest)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise


@contextlib.contextmanager
def atomic_write_dir(path: str | os.PathLike) -> Iterator[Path]:
    """Build an output folder in a temporary sibling and swap it in on success.

    Files already in ``path`` that the block does not rewrite are kept; the
    block's files replace them one by one with :func:`os.replace` only after the
    whole block succeeded, so a failed run leaves the folder as it was.

    Parameters
    ----------
    path : str or os.PathLike
        The output folder.

    Yields
    ------
    pathlib.Path
        The temporary folder to write into.
    """
    dest = Path(path)
    dest.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{dest.name}.", dir=dest.parent))
    os.chmod(tmp, 0o777 & ~_umask())
    try:
        yield tmp
        dest.mkdir(parents=True, exist_ok=True)
        for src in sorted(tmp.rglob("*")):
            rel = src.relative_to(tmp)
            target = dest / rel
            if src.is_dir():
                target.mkdir(parents=True, exist_ok=True)
            else:
                target.parent.mkdir(parents=True, exist_ok=True)
                os.replace(src, target)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
