"""Run the demo steps in order, with progress, and write the report."""

from __future__ import annotations

import time
from pathlib import Path

from lvctl.cli._demo import steps
from lvctl.cli._demo.common import Context, StepResult
from lvctl.io import atomic_write, atomic_write_dir

__all__ = ["run_demo", "STEPS"]

STEPS = (
    ("vehicles", steps.vehicles),
    ("pitch program", steps.trajectory),
    ("design", steps.design),
    ("autopilot", steps.schedule),
    ("bending filter", steps.bending_filter),
    ("stability", steps.stability),
    ("winds", steps.winds),
    ("loads", steps.loads),
    ("pogo", steps.pogo),
)


def run_demo(out: str | Path, *, vehicle: str = "saturn_v_class", fast: bool = False,
             progress: bool = True, feed: str | None = None,
             trajectory: str | None = None) -> list[StepResult]:
    """Run the whole pipeline into ``out``; return the step results.

    Parameters
    ----------
    out : path-like
        Output folder; replaced atomically (files of a failed run never appear).
    vehicle : str
        Bundled vehicle (or file) to run the pipeline on.
    fast : bool
        Coarser grids (for tests).
    progress : bool
        Print a line per step with its time.
    feed : str, optional
        POGO feed-system file (default: the bundled one of a bundled vehicle; without
        either, the POGO step is skipped with a note).
    trajectory : str, optional
        Pitch-program CSV (``lvctl optimise-pitch``) flown instead of optimising one.
    """
    results: list[StepResult] = []
    t_all = time.perf_counter()
    with atomic_write_dir(out) as tmp:
        ctx = Context(vehicle_name=vehicle, out=Path(tmp), fast=fast, final=Path(out),
                      feed=feed, trajectory=trajectory)
        for i, (name, fn) in enumerate(STEPS, start=1):
            t0 = time.perf_counter()
            if progress:
                print(f"[{i}/{len(STEPS)}] {name} ...", flush=True)
            r = fn(ctx)
            results.append(r)
            if progress:
                print(f"      {name} done in {time.perf_counter() - t0:.1f} s"
                      + ("" if r.ok else "  (requirement not met)"), flush=True)
        elapsed = time.perf_counter() - t_all
        _report(ctx, results, elapsed)
    if progress:
        _print_summary(results, elapsed, Path(out))
    return results


def _report(ctx: Context, results: list[StepResult], elapsed: float) -> None:
    lines = [f"# lvctl demo: {ctx.vehicle_name}", "",
             f"The whole pipeline in {elapsed:.1f} s. Every file named here is in this folder.",
             ""]
    lines += ["## Summary", "", "| quantity | value |", "|---|---|"]
    for r in results:
        for q, v in r.summary:
            lines.append(f"| {q} | {v} |")
    for r in results:
        lines += ["", f"## {r.name}" + ("" if r.ok else " (requirement not met)"), ""]
        lines += list(r.lines)
        if r.files:
            lines += [""] + [f"* [{f}]({f})" for f in r.files]
    with atomic_write(ctx.path("report.md")) as fh:
        fh.write("\n".join(lines) + "\n")


def _print_summary(results: list[StepResult], elapsed: float, out: Path) -> None:
    rows = [(q, v) for r in results for q, v in r.summary]
    w = max((len(q) for q, _ in rows), default=10)
    print()
    print(f"{'quantity':<{w}}  value")
    print(f"{'-' * w}  {'-' * 30}")
    for q, v in rows:
        print(f"{q:<{w}}  {v}")
    bad = [r.name for r in results if not r.ok]
    print(f"\ndemo finished in {elapsed:.1f} s; report: {out / 'report.md'}"
          + (f"; requirements not met in: {', '.join(bad)}" if bad else ""))
