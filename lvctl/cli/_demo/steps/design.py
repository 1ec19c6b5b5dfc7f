"""Demo step: the vehicle's own design (schedule targets and bending filter).

A bundled vehicle with a design shipped for it (:data:`SHIPPED_DESIGNS`, e.g.
``saturn_v_class`` and ``lvctl/examples/saturn_v_filter_blended.toml``, made by ``lvctl
codesign`` for that vehicle) flies that design. Any other vehicle, or a modified copy,
gets a design of its own: ``lvctl codesign`` along the demo's pitch program within the
stated budget below, never another vehicle's filter or gains.
"""

from __future__ import annotations

import time

from lvctl.cli._demo.common import SHIPPED_DESIGNS, Context, StepResult

__all__ = ["design", "BUDGET", "BUDGET_FAST"]

#: Co-design budget of the demo for a vehicle without a shipped design (CodesignJob
#: fields; ``search`` holds CodesignOptions fields). ``lvctl codesign`` defaults search
#: much longer; the demo says so and the design is signed off like any other. Every core
#: scores the generations (the same design as on one).
BUDGET = {"slices": 16, "schedule_slices": 150, "dispersions": True,
          "search": {"design_slices": 6, "maxiter": 6, "popsize": 6,
                     "polish_evaluations": 60, "refine_rounds": 1, "workers": -1}}
BUDGET_FAST = {"slices": 8, "schedule_slices": 40, "dispersions": False,
               "search": {"design_slices": 4, "maxiter": 3, "popsize": 4,
                          "polish_evaluations": 20, "refine_rounds": 1}}


def _shipped_for(v):
    """``(file name, design)`` shipped for ``v`` when it is that bundled vehicle, else None."""
    from lvctl import examples
    from lvctl.design.filter_file import read_filter
    from lvctl.errors import VehicleError
    from lvctl.vehicle import check_same_vehicle

    name = SHIPPED_DESIGNS.get(v.name)
    if name is None or v.name not in examples.names():
        return None
    path = examples.path(v.name).with_name(name)
    if not path.is_file():
        return None
    try:
        check_same_vehicle(v, examples.load(v.name), source=v.name)
    except VehicleError:
        return None  # a modified copy: its own design
    return name, read_filter(path)


def design(ctx: Context) -> StepResult:
    """Use the shipped design of the bundled vehicle, or co-design one within a budget."""
    from lvctl.design import CodesignJob, CodesignOptions, codesign_vehicle
    from lvctl.design.filter_file import write_filter
    from lvctl.models import with_trajectory

    v = ctx.products["vehicle"]
    shipped = _shipped_for(v)
    if shipped is not None:
        name, ff = shipped
        ctx.products["design_filter"] = ff
        ctx.products["shipped_design"] = v.name == "saturn_v_class"  # its baffled variant too
        return StepResult(
            name="Design", lines=(f"`{v.name}` flies the design shipped with it "
                                  f"(`lvctl/examples/{name}`, made by `lvctl codesign` for "
                                  "this vehicle).",),
            summary=(("design", f"shipped with {v.name} ({name})"),))
    budget = BUDGET_FAST if ctx.fast else BUDGET
    job = CodesignJob(**{k: b for k, b in budget.items() if k != "search"},
                      search=CodesignOptions(**budget["search"]))
    t0 = time.perf_counter()
    d = codesign_vehicle(with_trajectory(v, ctx.products["trajectory"]), job=job)
    dt = time.perf_counter() - t0
    out = ctx.path("design", "codesign_filter.toml")
    write_filter(out, d.filter_file)
    ctx.products["design_filter"] = d.filter_file
    r = d.result
    s = budget["search"]
    lines = (
        f"`{v.name}` has no design shipped with it: co-designed here (`lvctl codesign` along "
        f"the pitch program above) within the demo's budget: {job.slices} slices, "
        f"{'the default dispersions' if job.dispersions else 'the nominal plant only'}, "
        f"differential evolution {s['maxiter']} generations x {s['popsize']}, "
        f"{s['polish_evaluations']} polishing evaluations ({dt:.0f} s). `lvctl codesign` "
        "searches much longer by default; run it for a design to fly.",
        f"Worst slack {float(r.worst_slack):+.3f} on the design grid "
        f"({'meets' if d.meets else 'does NOT meet'} the requirements there); the sign-off "
        "below checks it at every slice.",
    )
    return StepResult(name="Design", lines=lines, files=(ctx.rel(out),),
                      summary=(("design", f"co-designed in {dt:.0f} s (demo budget), worst "
                                f"slack {float(r.worst_slack):+.3f} -> design/"
                                "codesign_filter.toml"),))
