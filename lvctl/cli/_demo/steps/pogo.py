"""Demo step: POGO stability with the vehicle's bundled feed system."""

from __future__ import annotations

import argparse

from lvctl.cli._demo.common import Context, StepResult

__all__ = ["pogo"]


def pogo(ctx: Context) -> StepResult:
    """Run ``lvctl pogo`` on the vehicle (bundled feed) into ``pogo/``."""
    from lvctl.cli import cmd_pogo
    from lvctl.io import read_table
    from lvctl.pogo.vehicle_modes import bundled_feed_path

    if ctx.feed is None and bundled_feed_path(ctx.vehicle_name) is None:
        note = (f"No feed-system file for `{ctx.vehicle_name}`: POGO not checked (give "
                "`lvctl demo --feed FEED.toml`; `lvctl pogo --help` describes the file).")
        return StepResult(name="POGO", lines=(note,),
                          summary=(("POGO", "not checked: no feed file (--feed)"),))
    out = ctx.path("pogo", "x").parent
    args = argparse.Namespace(vehicle=ctx.vehicle_name, feed=ctx.feed, out=str(out),
                              times=5 if ctx.fast else 9, map_times=4 if ctx.fast else 7,
                              map_bubbles=5 if ctx.fast else 13, no_plots=False,
                              shown_out=str((ctx.final or ctx.out) / "pogo"))
    cmd_pogo.run(args)
    files = sorted(str(p.relative_to(ctx.out)) for p in out.rglob("*") if p.is_file())
    lines, unstable = [], []
    for f in files:
        if "/stability_" in f and f.endswith(".csv"):
            tab = read_table(ctx.out / f)
            n_bad = int((tab["unstable_poles"] > 0).sum()) if "unstable_poles" in tab else 0
            lines.append(f"* {f}: {tab.n_rows} flight times, {n_bad} with unstable POGO roots")
            if n_bad:
                unstable.append(f)
    return StepResult(name="POGO", lines=tuple(lines), files=tuple(files),
                      summary=(("POGO", f"{len(lines)} mode(s) analysed, "
                                f"{len(unstable)} with unstable flight times"),))
