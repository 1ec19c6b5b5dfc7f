"""Four configurations, damping superposition and interaction (Hopkins & Davis 1972).

References
----------
.. [1] Hopkins, A. S. & Davis, W. F., "Interaction of the Space Shuttle control
   system with pogo", NASA (1972), eq. 25-27, figs. 13, 24-25.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy.optimize import linear_sum_assignment

from lvctl.errors import InputError
from lvctl.pogo.coupled import CONFIGURATIONS, CoupledModel, assemble_coupled
from lvctl.pogo.descriptor import PogoPencil, _equilibrate
from lvctl.stability.pencil import PencilModes, quadratic_eigen

__all__ = ["InteractionTable", "interaction_table", "interaction_coefficient"]


def _roots(p: PogoPencil) -> PencilModes:
    return quadratic_eigen(*_equilibrate(p.M, p.D, p.K), names=p.names)


def _reference_roots(model: CoupledModel) -> tuple[list[str], np.ndarray]:
    """Input modes: flexible structural roots and closed-end feedline roots (neither active)."""
    names, roots = [], []
    for m in model.modes:
        if m.freq_hz > 0:
            w = 2 * np.pi * m.freq_hz
            names.append(m.name)
            roots.append(complex(-m.damping * w, w * np.sqrt(1 - m.damping**2)))
    for sl in model.slosh:
        w = 2 * np.pi * sl.freq_hz
        names.append(sl.name)
        roots.append(complex(-sl.damping * w, w * np.sqrt(1 - sl.damping**2)))
    fl = model.feedline
    M = np.diag([fl.inertance_upper_kg_m4, 0.0, fl.inertance_lower_kg_m4, 0.0])
    D = np.diag([fl.line_resistance_Pa_s_m3, 0.0, fl.line_resistance_Pa_s_m3, 0.0])
    D[1, [0, 1, 2]] = [-1.0, fl.line_compliance_m3_Pa, 1.0]
    D[3, [2, 3]] = [-1.0, fl.cavitation_compliance_m3_Pa]
    K = np.zeros((4, 4))
    K[0, 1], K[2, [1, 3]] = 1.0, [-1.0, 1.0]
    fr = quadratic_eigen(*_equilibrate(M, D, K))
    osc = fr.eigenvalues[fr.eigenvalues.imag > 1e-9]
    for i, s in enumerate(sorted(osc, key=abs)):
        names.append(f"F{i + 1}")
        roots.append(s)
    return names, np.array(roots)


def _match(ref: np.ndarray, roots: np.ndarray) -> np.ndarray:
    """Root of ``roots`` (upper half plane) assigned to each reference root."""
    cand = roots[roots.imag > 1e-9]
    if cand.size < ref.size:
        raise InputError("interaction_table: fewer oscillatory roots than input modes")
    cost = np.abs(cand[None, :] - ref[:, None]) / np.abs(ref[:, None])
    row, col = linear_sum_assignment(cost)
    out = np.empty(ref.size, dtype=complex)
    out[row] = cand[col]
    return out


def interaction_coefficient(zeta_0, zeta_p, zeta_c, zeta_pc):
    """``IC = 1 - zeta_PC / (zeta_P + zeta_C - zeta_0)``.

    Positive: the combined system is less stable than the linear combination
    predicts; small compared with 1: superposition holds.

    Parameters
    ----------
    zeta_0 : float
        Damping of the structure alone.
    zeta_p : float
        With POGO (feed and engine) only.
    zeta_c : float
        With control only.
    zeta_pc : float
        With both.

    References
    ----------
    Hopkins & Davis (1972), eq. 26-27 (eq. 27 is garbled in the OCR; this form is
    the one consistent with its sign statement and with "interaction coefficients
    of 0.03 ... 0.03 percent error in fraction of critical damping" at 1 % damping).
    """
    lin = np.asarray(zeta_p) + np.asarray(zeta_c) - np.asarray(zeta_0)
    with np.errstate(divide="ignore", invalid="ignore"):
        return 1.0 - np.asarray(zeta_pc) / lin


@dataclass(frozen=True)
class InteractionTable:
    """Damping of each input mode in the four configurations.

    Attributes
    ----------
    names : tuple of str
        Input modes (flexible structural modes, feedline modes ``F1, F2``).
    freq_hz : ndarray
        Frequencies in the "both" configuration.
    zeta_0, zeta_p, zeta_c, zeta_pc : ndarray
        Damping: neither, pogo only, control only, both (H&D eq. 25).
    zeta_linear : ndarray
        ``zeta_P + zeta_C - zeta_0`` (H&D eq. 26).
    ic : ndarray
        Interaction coefficient (H&D eq. 27).
    """

    names: tuple[str, ...]
    freq_hz: np.ndarray
    zeta_0: np.ndarray
    zeta_p: np.ndarray
    zeta_c: np.ndarray
    zeta_pc: np.ndarray
    zeta_linear: np.ndarray
    ic: np.ndarray

    def row(self, name: str) -> dict[str, float]:
        """All values of the mode ``name``."""
        i = self.names.index(name)
        return {k: float(getattr(self, k)[i]) for k in
                ("freq_hz", "zeta_0", "zeta_p", "zeta_c", "zeta_pc", "zeta_linear", "ic")}


def interaction_table(
    model: CoupledModel, *, modes: Sequence[str] | None = None
) -> InteractionTable:
    """Four configurations, damping superposition and interaction coefficients.

    Roots are matched to the input modes by assignment (relative distance in the
    s-plane); near crossings of close roots the assignment, like the superposition,
    loses meaning (Hopkins & Davis, "Interaction").

    Parameters
    ----------
    model : CoupledModel
        The model.
    modes : sequence of str, optional
        Input modes to report (default all flexible and feedline modes).

    Returns
    -------
    InteractionTable
        Per-mode damping and interaction.

    References
    ----------
    Hopkins & Davis (1972), eq. 25-27, fig. 13.
    """
    names, ref = _reference_roots(model)
    z = {}
    s_both = None
    for cfg in CONFIGURATIONS:
        p = assemble_coupled(model, pogo=cfg in ("pogo", "both"),
                             control=cfg in ("control", "both"))
        s = _match(ref, _roots(p).eigenvalues)
        z[cfg] = -s.real / np.abs(s)
        if cfg == "both":
            s_both = s
    keep = np.array([modes is None or n in modes for n in names])
    lin = z["pogo"] + z["control"] - z["neither"]
    return InteractionTable(
        names=tuple(n for n, k in zip(names, keep, strict=True) if k),
        freq_hz=(np.abs(s_both) / (2 * np.pi))[keep],
        zeta_0=z["neither"][keep], zeta_p=z["pogo"][keep], zeta_c=z["control"][keep],
        zeta_pc=z["both"][keep], zeta_linear=lin[keep],
        ic=interaction_coefficient(z["neither"], z["pogo"], z["control"], z["both"])[keep],
    )
