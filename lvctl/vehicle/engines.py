"""Engines of a stage at their positions, and the roll-axis data of a vehicle file.

A stage may list its engines (``[[stages.engines]]``): where each gimbal sits in the
gimbal plane (``y_m``, ``z_m`` from the roll axis, body axes of docs/conventions.md),
its share of the stage's thrust, and whether it gimbals. Pitch and yaw need only the
gimballed share (``gimballed_fraction``); roll control by differential gimballing needs
the positions, and the engine mixing (:mod:`lvctl.models.mixing`) re-allocates the
commands after an engine out from them.

References
----------
.. [1] Sleeper (1966), p. 17: the S-IC's four outboard F-1 engines gimbal, the centre one
   is fixed (80 % of the thrust for control).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from lvctl.vehicle._reader import MAX_NAME_CHARS, Problems, fmt_value

__all__ = ["Engine", "check_engines", "MAX_ENGINE_RADII"]

#: Farthest engine gimbal from the roll axis accepted, in body radii: strap-on boosters
#: sit just outside the core (H-IIA SRBs at about 1.5 radii, Soyuz's at about 2); 4 radii
#: is a body beside the body, no vehicle.
MAX_ENGINE_RADII = 4.0


@dataclass(frozen=True)
class Engine:
    """One engine of a stage.

    Attributes
    ----------
    y_m, z_m : float
        Position of the engine's gimbal in the gimbal plane, from the roll axis, along
        the body axes ``+y`` (yaw plane) and ``+z`` (pitch plane).
    thrust_fraction : float
        Share of the stage's thrust (the shares of all engines add up to 1).
    gimballed : bool
        Whether the engine gimbals (in both planes, each axis to the actuator's limit).
    name : str
        Label in reports (default: the engine's number, 1 for the first; no other engine
        of the stage may be named so).
    """

    y_m: float = field(metadata={})
    z_m: float = field(metadata={})
    thrust_fraction: float = field(metadata={"positive": True, "max": 1.0})
    gimballed: bool = field(default=True, metadata={})
    name: str = field(default="", metadata={"max_chars": MAX_NAME_CHARS})


def check_engines(stage, radius_m: float | None, path: str, problems: Problems) -> None:
    """Cross-checks of a stage's engines: shares add up, gimballed share, inside the body.

    Parameters
    ----------
    stage : lvctl.vehicle.schema.Stage
    radius_m : float or None
        Body radius (engines' gimbals lie inside it), None when unknown.
    path : str
        Field path of the stage (``stages[0]``).
    problems : Problems
        Where problems are added.
    """
    eng = stage.engines
    if not eng:
        return
    share = sum(e.thrust_fraction for e in eng)
    if abs(share - 1.0) > 1e-6:
        problems.add(f"{path}.engines", "thrust_fraction of the engines must add up to 1",
                     round(share, 9))
    gshare = sum(e.thrust_fraction for e in eng if e.gimballed)
    if abs(gshare - stage.gimballed_fraction) > 1e-6:
        problems.add(f"{path}.engines", "the gimballed engines' thrust_fraction must add up "
                     f"to the stage's gimballed_fraction = {fmt_value(stage.gimballed_fraction)}",
                     round(gshare, 9))
    if radius_m is not None:  # strap-on boosters sit outside the core, not this far
        for i, e in enumerate(eng):
            r = float(np.hypot(e.y_m, e.z_m))
            if r > MAX_ENGINE_RADII * radius_m:
                problems.add(f"{path}.engines[{i}]", f"gimbal {r:.6g} m from the roll axis, "
                             f"more than {MAX_ENGINE_RADII:g} body radii ({radius_m:.6g} m): "
                             "no engine or strap-on booster sits that far out", (e.y_m, e.z_m))
    for i, e in enumerate(eng):
        if "," in e.name or e.name != e.name.strip():
            problems.add(f"{path}.engines[{i}].name", "must not hold a comma or begin or end "
                         "with a space (--engine-out takes names separated by commas)", e.name)
    names = [e.name for e in eng if e.name]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        problems.add(f"{path}.engines", "engine names must be distinct", dup)
        return
    # an unnamed engine is named by its number (1, 2, ...): --engine-out and the reports
    # would take an engine named "3" and the unnamed third engine for one
    for i, e in enumerate(eng):
        if not e.name:
            j = next((k for k, f in enumerate(eng) if f.name == str(i + 1)), None)
            if j is not None:
                problems.add(f"{path}.engines[{i}].name", f"missing: an unnamed engine is "
                             f"named by its number, {i + 1}, which is the name of "
                             f"{path}.engines[{j}] (name every engine, or none)", e.name)
