"""Checks before work: refuse a job whose arrays would not fit in memory, before allocating."""

from __future__ import annotations

import os

from lvctl.errors import InputError

__all__ = ["available_memory_bytes", "require_memory", "SAMPLE_TIME_RANGE_S"]

#: Control periods accepted (filter files and ``--sample-time-s``), s: flight computers
#: run their control loops at 10 Hz to a few kHz (the bundled designs at 40 Hz); 1e-4 s
#: is 10 kHz, 0.5 s is 2 Hz (slower, a rigid-body loop at 0.1 to 0.3 Hz is closed with
#: too little phase left).
SAMPLE_TIME_RANGE_S = (1.0e-4, 0.5)


def available_memory_bytes() -> int | None:
    """Memory the machine has available now (``None`` where the platform does not say)."""
    try:
        with open("/proc/meminfo", encoding="ascii") as fh:
            for line in fh:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    try:
        return int(os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE"))
    except (ValueError, OSError, AttributeError):
        return None


def require_memory(n_bytes: float, what: str, *, fraction: float = 0.5) -> None:
    """Raise :class:`InputError` when ``n_bytes`` exceed ``fraction`` of the available memory.

    Parameters
    ----------
    n_bytes : float
        Estimated peak size of the job's arrays.
    what : str
        The job and the option that sizes it, e.g. ``"--n 1000000000 profiles x 561
        altitudes"``.
    fraction : float
        Share of the available memory a job may take.
    """
    avail = available_memory_bytes()
    if avail is not None and n_bytes > fraction * avail:
        raise InputError(f"{what} needs about {n_bytes / 2**30:.3g} GB of memory; this machine "
                         f"has {avail / 2**30:.3g} GB available (at most "
                         f"{100 * fraction:g} % is used): ask for less")
