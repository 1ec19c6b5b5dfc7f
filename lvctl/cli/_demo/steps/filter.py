"""Demo step: the bending filter, continuous and 25 ms digital."""

from __future__ import annotations

from lvctl.cli._demo.common import SHIPPED_DESIGNS, Context, StepResult

__all__ = ["bending_filter"]


def bending_filter(ctx: Context) -> StepResult:
    """Read the designed filter, implement it digitally, report its accuracy and plot it."""
    from lvctl.filters import bilinear, difference_equation, digital_accuracy
    from lvctl.design.filter_file import write_filter
    from lvctl.plot.common import save_figure
    from lvctl.plot.filters import filter_bode_figure

    ff = ctx.products["design_filter"]  # the vehicle's own design (step "design")
    dt = ff.sample_time_s or 0.025
    fwd = ff.forward_filter()
    fd = bilinear(fwd, dt)
    acc = digital_accuracy(fwd, dt)
    de = difference_equation(fd)
    out = ctx.path("filters", "bending_filter.toml")
    write_filter(out, ff)
    png = ctx.path("filters", "bending_filter_bode.png")
    save_figure(filter_bode_figure(fwd, sample_time_s=dt), png)
    ctx.products["filter_file"] = ff
    design = ff.design or {}
    shipped = [n for n in SHIPPED_DESIGNS.values() if ff.path.endswith(n)]
    where = (f"shipped as `lvctl/examples/{shipped[0]}` (the search takes minutes, longer "
             "than this demo)" if shipped else "co-designed in the step above")
    lines = [
        f"Forward filter of {len(ff.forward)} sections "
        f"({', '.join(sec.kind for sec in ff.forward)}) and channel filters "
        f"{sorted(ff.channels)}; designed across flight ({design.get('tool', 'lvctl')}), "
        f"{where}.",
        f"Digital implementation at {dt * 1e3:.0f} ms by the bilinear transform (Mori eq. 26): "
        f"order {len(de.a) - 1} difference equation; the digital response stays within 1 dB "
        f"and 5 deg of the continuous one up to {acc.band_hz:.2f} Hz (Mori: about "
        f"1/(8T) = {1 / (8 * dt):.1f} Hz).",
        f"Design note recorded with the filter: {design.get('note', '-')}.",
    ]
    return StepResult(name="Bending filter", lines=tuple(lines),
                      files=(ctx.rel(out), ctx.rel(png)),
                      summary=(("bending filter", f"{len(ff.forward)} forward sections, "
                                f"{dt * 1e3:.0f} ms digital, accurate to {acc.band_hz:.2f} Hz"),))
