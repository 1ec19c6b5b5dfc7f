"""The sign-off report: margin tables, the guidance table, loop plots and a summary.

A leaf of the layers (it may import :mod:`lvctl.plot`); the sign-off itself is
:func:`lvctl.signoff.run.vehicle_signoff`.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from lvctl.io import atomic_write_dir, write_table
from lvctl.plot import save_figure
from lvctl.plot.stability import bode_figure, nichols_figure, nyquist_figure
from lvctl.signoff.run import VehicleSignoff, summary_text

__all__ = ["write_report"]


def _guidance_table(so: VehicleSignoff) -> dict:
    G = so.guidance

    def first(pairs, i):
        return pairs[0][i] if pairs else math.nan

    return {
        "time_s": [g.t_s for g in G], "spectral_radius": [g.spectral_radius for g in G],
        "stable": [float(g.stable) for g in G], "min_abs_gm_db": [g.min_abs_gm_db for g in G],
        "gm_hz": [first(sorted(g.gm_db, key=lambda x: abs(x[1])), 0) for g in G],
        "min_pm_deg": [g.min_pm_deg for g in G],
        "pm_hz": [first(sorted(g.pm_deg, key=lambda x: abs(x[1])), 0) for g in G],
        "k_z_rad_per_m": [g.k_z for g in G], "k_v_rad_s_per_m": [g.k_v for g in G],
    }


def write_report(so: VehicleSignoff, directory, *, plots: bool = True) -> list[Path]:
    """Write margin tables (CSV), guidance table, plots and a summary into ``directory``.

    Files: ``margins_<case>.csv`` per case, ``guidance.csv`` (if run),
    ``bode.png``, ``nyquist.png``, ``nichols.png`` (nominal case, coloured by flight
    time), ``summary.txt``. Written atomically (the folder is swapped in at the end).

    Parameters
    ----------
    so : VehicleSignoff
    directory : path-like
    plots : bool

    Returns
    -------
    list of pathlib.Path
        Files written (in the final folder).
    """
    names = []
    with atomic_write_dir(directory) as tmp:
        for label, r in so.control.items():
            r.to_csv(tmp / f"margins_{label}.csv")
            names.append(f"margins_{label}.csv")
        if so.guidance:
            gl = so.guidance_law
            gt = {k: np.nan_to_num(np.asarray(v, dtype=float), nan=-1.0, posinf=999.0,
                                   neginf=-999.0) for k, v in _guidance_table(so).items()}
            write_table(tmp / "guidance.csv", gt, comment="lvctl guidance loop",
                        meta={"law": "drift guidance theta_c = -(k_z z + k_v z_dot)",
                              "T_g_s": so.guidance[0].result.T_g, "N": gl.n_ratio,
                              "omega_rad_s": gl.omega_rad_s, "damping": gl.damping,
                              "missing": "margin 999 (no crossover), frequency -1"})
            names.append("guidance.csv")
        if plots:
            r = so.nominal
            for nm, fn in (("bode", bode_figure), ("nyquist", nyquist_figure),
                           ("nichols", nichols_figure)):
                fig = fn(list(r.response), freq_hz=r.freq_hz, t_s=list(r.t_s),
                         title=f"{nm.capitalize()}: loop at beta_cmd, T_c = {r.loops.dt:g} s")
                save_figure(fig, tmp / f"{nm}.png")
                names.append(f"{nm}.png")
        (tmp / "summary.txt").write_text(summary_text(so))
        names.append("summary.txt")
    return [Path(directory) / n for n in names]
