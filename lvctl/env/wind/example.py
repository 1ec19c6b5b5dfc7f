"""The small SYNTHETIC example ensemble shipped with lvctl.

No measured Jimsphere set ships with lvctl. The example is eight labelled
synthetic soundings (2-16 km, 25 m steps, Jimsphere-like resolution) in the
measured-profile format of :mod:`lvctl.env.wind.measured`
(``altitude_m,speed_m_s,direction_deg``), files
``lvctl/env/data/wind_synthetic_example_NN.csv``. They are regenerated
exactly by :func:`make_example_ensemble` (seeded) and exist to exercise the
readers, the split, the spectra and Mori's construction; their statistics are
invented, not climatology.

Model: a winter-like westerly jet ``u(h) = 10 + 45 exp(-((h - 11.5 km)/3.5 km)^2)``
m/s toward east, ``v = 3`` m/s toward north, plus on each component a
large-scale day-to-day variation (von Karman, sigma 10 m/s, L 3 km) and
small-scale turbulence (von Karman, sigma 1.5 m/s, L 300 m).
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np

from lvctl.env.wind.ensemble import WindEnsemble, generate_ensemble
from lvctl.env.wind.envelope import DATA_DIR
from lvctl.env.wind.measured import read_ensemble_dir, read_vector_profile
from lvctl.env.wind.profile import VectorWindProfile, WindProfile, uniform_grid
from lvctl.env.wind.spectrum import VonKarmanSpectrum
from lvctl.io.table import write_table

__all__ = [
    "EXAMPLE_PATTERN",
    "EXAMPLE_SEED",
    "make_example_ensemble",
    "write_example_ensemble",
    "example_vector_profiles",
    "example_ensemble",
]

EXAMPLE_PATTERN = "wind_synthetic_example_*.csv"
EXAMPLE_SEED = 1966
_N = 8
_LARGE = VonKarmanSpectrum(10.0, 3000.0)
_SMALL = VonKarmanSpectrum(1.5, 300.0)


def _spectrum(k):
    return _LARGE(k) + _SMALL(k)


def make_example_ensemble(
    n_profiles: int = _N, *, seed: int = EXAMPLE_SEED
) -> list[VectorWindProfile]:
    """Generate the synthetic vector soundings (seeded, reproducible)."""
    h = uniform_grid(2000.0, 16000.0, 25.0)
    u_mean = WindProfile(h, 10.0 + 45.0 * np.exp(-(((h - 11500.0) / 3500.0) ** 2)))
    v_mean = WindProfile(h, np.full_like(h, 3.0))
    rng = np.random.default_rng(seed)
    su, sv = rng.integers(0, 2**31, size=2)
    u = generate_ensemble(n_profiles, spectrum=_spectrum, altitude_m=h, mean=u_mean, seed=int(su))
    v = generate_ensemble(n_profiles, spectrum=_spectrum, altitude_m=h, mean=v_mean, seed=int(sv))
    return [
        VectorWindProfile(h, u.wind_m_s[i], v.wind_m_s[i], label=f"SYNTHETIC example {i + 1:02d}")
        for i in range(n_profiles)
    ]


def write_example_ensemble(folder: str | os.PathLike = DATA_DIR) -> list[Path]:
    """Write the example soundings (speed/direction, 3 decimals) into ``folder``."""
    out = []
    for i, p in enumerate(make_example_ensemble()):
        path = Path(folder) / f"wind_synthetic_example_{i + 1:02d}.csv"
        write_table(
            path,
            {
                "altitude_m": p.altitude_m,
                "speed_m_s": p.speed_m_s,
                "direction_deg": p.direction_deg,
            },
            meta={"label": p.label, "seed": EXAMPLE_SEED, "member": i + 1,
                  "generator": "lvctl.env.wind.example.make_example_ensemble"},
            comment="SYNTHETIC wind sounding - NOT MEASURED DATA (lvctl example; see "
            "lvctl/env/wind/example.py for the model)",
            fmt="{:.3f}",
        )
        out.append(path)
    return out


def example_vector_profiles() -> list[VectorWindProfile]:
    """Read the shipped synthetic soundings as vector profiles."""
    return [read_vector_profile(p) for p in sorted(DATA_DIR.glob(EXAMPLE_PATTERN))]


def example_ensemble(*, azimuth_deg: float = 90.0, step_m: float = 25.0) -> WindEnsemble:
    """Return the shipped synthetic soundings projected on a flight plane (default due east).

    Parameters
    ----------
    azimuth_deg : float
        Launch azimuth of the flight plane, clockwise from north.
    step_m : float
        Altitude step of the resampled profiles.
    """
    ens = read_ensemble_dir(
        DATA_DIR, azimuth_deg=azimuth_deg, step_m=step_m, pattern=EXAMPLE_PATTERN
    )
    return WindEnsemble(ens.altitude_m, ens.wind_m_s, labels=ens.labels,
                        label="SYNTHETIC example ensemble (lvctl, not measured)")
