"""Shared pieces of the demo steps."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

__all__ = ["StepResult", "Context", "DESIGN_FILTER", "SHIPPED_DESIGNS"]

#: The shipped design the demo flies on ``saturn_v_class``: schedule targets, bending
#: filter and the blended second rate gyro (``lvctl/examples/``).
DESIGN_FILTER = "saturn_v_filter_blended.toml"

#: Bundled vehicle -> the design shipped for it (``lvctl/examples/``), made by ``lvctl
#: codesign`` for that vehicle; a vehicle not listed (or a modified copy) is co-designed.
SHIPPED_DESIGNS = {"saturn_v_class": DESIGN_FILTER}


@dataclass(frozen=True)
class StepResult:
    """What a demo step produced.

    Attributes
    ----------
    name : str
        Step name.
    lines : tuple of str
        Markdown lines for the report section.
    summary : tuple of (str, str)
        ``(quantity, value)`` rows for the printed summary table.
    files : tuple of str
        Files written, relative to the output folder.
    ok : bool
        False when a requirement the step checks failed.
    """

    name: str
    lines: tuple[str, ...] = ()
    summary: tuple[tuple[str, str], ...] = ()
    files: tuple[str, ...] = ()
    ok: bool = True


@dataclass
class Context:
    """Mutable state passed from step to step (the vehicle, the products so far)."""

    vehicle_name: str
    out: Path
    fast: bool = False
    products: dict = field(default_factory=dict)
    final: Path | None = None  #: where ``out`` lands when the demo finishes
    feed: str | None = None  #: POGO feed-system file (``--feed``)
    trajectory: str | None = None  #: pitch-program CSV flown instead of optimising one

    def path(self, *parts: str) -> Path:
        """A path in the (temporary) output folder, its parent created."""
        p = self.out.joinpath(*parts)
        p.parent.mkdir(parents=True, exist_ok=True)
        return p

    def rel(self, p: Path) -> str:
        """``p`` relative to the output folder."""
        return str(Path(p).relative_to(self.out))
