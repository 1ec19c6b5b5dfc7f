"""Physical plausibility of a vehicle file: values no launch vehicle has are refused.

The schema (:mod:`lvctl.vehicle.schema`) checks types, signs and table shapes; the
checks here refuse values that read well but describe no vehicle that flies (engines
heavier than the stack, a slosh mode at 1 MHz, a beam of stiffness 1e300) before an
analysis turns them into non-finite matrices or a silently wrong result. Each bound
is a module constant with its physical reason; each problem names the field and the
value. :meth:`lvctl.vehicle.Vehicle._plausible` runs them with its own checks.
"""

from __future__ import annotations

import numpy as np

from lvctl.vehicle._reader import Problems, fmt_value

__all__ = ["MIN_FINENESS", "MAX_SLOSH_FREQ_HZ", "MAX_ACTUATOR_FREQ_HZ", "MAX_MODE_FREQ_HZ",
           "EI_RANGE_NM2", "EA_RANGE_N", "MAX_CN_ALPHA_PER_RAD", "GENERALIZED_MASS_RATIO",
           "TIME_TOL_S", "plausible_checks"]

#: Smallest length / diameter accepted: a stubbier body is no beam (the bending model
#: assumes a slender body) and no launch vehicle is that stubby (flown ones: 5 to 25;
#: Saturn V 9.5, H-1 16.5).
MIN_FINENESS = 2.0
#: Highest slosh frequency accepted, Hz. The first slosh mode of a tank of radius R
#: under axial acceleration a is sqrt(1.84 a / R) / (2 pi): 0.1 to 2 Hz in flown tanks;
#: 20 Hz needs a tank of a few centimetres at tens of g.
MAX_SLOSH_FREQ_HZ = 20.0
#: Highest actuator (servo) natural frequency accepted, Hz. Hydraulic TVC servos that
#: move an engine reach 5 to 30 Hz (Saturn V 8 Hz, Sleeper); 200 Hz is beyond any,
#: and above the Nyquist frequency of flight computers (10 Hz to a few kHz).
MAX_ACTUATOR_FREQ_HZ = 200.0
#: Highest structural-mode frequency accepted in modal tables (``structure.modes``, a
#: ``modes_csv``), Hz. The first bending modes of launch vehicles lie at 1 to 20 Hz
#: (Saturn V 1.1 Hz), axial (POGO) modes at 5 to 60 Hz; the twentieth bending mode of the
#: bundled vehicles' beams lies at 250 to 1000 Hz (H-1 class 990 Hz). 10 kHz is twice the
#: Nyquist frequency of the fastest flight computer accepted (1e-4 s,
#: :data:`lvctl.core.limits.SAMPLE_TIME_RANGE_S`) and 50 times the fastest actuator: no
#: loop sees a mode above it, and a value there (1e9 Hz) is a typing or unit error that
#: makes every model stiff.
MAX_MODE_FREQ_HZ = 1.0e4
#: Why a mode above :data:`MAX_MODE_FREQ_HZ` is refused (the vehicle and modal-CSV readers).
MODE_FREQ_REASON = (f"above {MAX_MODE_FREQ_HZ:g} Hz, beyond any launch-vehicle mode (first "
                    "modes lie at 1 to 60 Hz, a twentieth below a few kHz)")
#: Bending stiffness accepted, N m^2. A thin-walled cylinder has EI = E pi R^3 t: a
#: 10 cm rocket of 1 mm aluminium (E = 70 GPa) has 2.7e4, a 10 m stage of 3 cm steel
#: (E = 200 GPa) 2.4e12 (Saturn V's file: 1.6e10 to 2e11); [1e3, 1e14] holds a 2 cm
#: composite tube and a 20 m steel shell 10 cm thick (6e13). Outside it the beam
#: modes are not finite numbers, or are not modes of a launch vehicle.
EI_RANGE_NM2 = (1.0e3, 1.0e14)
#: Axial stiffness accepted, N. EA = E 2 pi R t: 2e7 for the 10 cm aluminium rocket,
#: 1.3e12 for the 20 m steel shell (Saturn V's file: 1.9e9 to 1.4e10).
EA_RANGE_N = (1.0e5, 1.0e14)
#: Largest normal-force slope accepted, per rad (referred to the reference area).
#: Slender-body theory gives 2 for a nose; flares and fins bring a vehicle to 5 to 20
#: (Saturn V 5); 100 is no vehicle (a value in per degree would be smaller, not larger).
MAX_CN_ALPHA_PER_RAD = 100.0
#: Largest roll-damping derivative accepted, |C_lp| per rad (roll torque over q S D per
#: radian of p D / 2V). Bodies of revolution have about 0.01, finned rockets 1 to 50
#: (the fins' normal-force slope times their span in diameters, squared); 1000 is no
#: vehicle (a dimensional L_p in N m s/rad would be 1e6 or more).
MAX_CLP_PER_RAD = 1000.0
#: Generalized mass accepted, as a fraction of (stack mass) x (largest shape value)^2.
#: The generalized mass is the integral of m shape^2 along the body: at most the stack
#: mass times the shape's peak squared, whatever the normalisation (lvctl's beam modes,
#: +1 at the gimbal: 0.1 to 0.5). A local mode (a payload on its adapter) moves a small
#: part of the mass: 1e-6 is a part a millionth of the stack. Above 10 (a margin for
#: stations that miss the peak) or below 1e-6, the shape and the generalized mass do
#: not describe one mode (1e300 kg, or shapes of 1e300, overflow every model).
GENERALIZED_MASS_RATIO = (1.0e-6, 10.0)
#: Slack on "within the flight" for table times, s (a table written by lvctl ends at
#: the stage's end time to the digits printed).
TIME_TOL_S = 1e-6


def _first(values, bad) -> int | None:
    """Index of the first value for which ``bad`` holds (None: none)."""
    return next((j for j, x in enumerate(values) if bad(x)), None)


def plausible_checks(v, problems: Problems):
    """The plausibility checks of vehicle ``v`` (callables, each run on its own).

    Parameters
    ----------
    v : lvctl.Vehicle
        The vehicle being read (possibly partial: a check that needs an unreadable
        field fails and is skipped by :meth:`lvctl.vehicle.Vehicle._check`).
    problems : Problems
        Where each problem is recorded.
    """
    def fineness() -> None:
        g = v.geometry
        if g.length_m < MIN_FINENESS * g.diameter_m:
            problems.add("geometry.diameter_m", f"length / diameter is "
                         f"{g.length_m / g.diameter_m:.3g} (geometry.length_m = "
                         f"{fmt_value(g.length_m)} m): below {MIN_FINENESS:g} a body is no "
                         "slender beam and no launch vehicle", g.diameter_m)

    def engines(i: int) -> None:
        st = v.stages[i]
        m = [float(x) for x in st.mass.mass_kg]
        k = int(np.argmin(m))
        if st.engine_mass_kg >= m[k]:
            problems.add(f"stages[{i}].engine_mass_kg", f"the gimballed engines outweigh the "
                         f"whole stack ({m[k]:.6g} kg at {fmt_value(st.mass.t_s[k])} s, "
                         f"stages[{i}].mass.mass_kg[{k}], engines included)", st.engine_mass_kg)

    def slosh(i: int) -> None:
        s = v.slosh[i]
        for k, (t, m) in enumerate(zip(s.t_s, s.mass_kg, strict=True)):
            stack = v.at(t).mass_kg
            if m >= stack:
                problems.add(f"slosh[{i}].mass_kg[{k}]", f"above the stack mass at "
                             f"{fmt_value(t)} s ({stack:.6g} kg): a slosh mass is part of "
                             "the propellant", m)
                break
        k = _first(s.freq_hz, lambda f: f > MAX_SLOSH_FREQ_HZ)
        if k is not None:
            problems.add(f"slosh[{i}].freq_hz[{k}]", f"above {MAX_SLOSH_FREQ_HZ:g} Hz: the "
                         "first slosh mode of a tank is sqrt(1.84 a / R) / (2 pi), 0.1 to "
                         "2 Hz in flown tanks", s.freq_hz[k])

    def actuator() -> None:
        f = v.actuator.freq_hz
        if f > MAX_ACTUATOR_FREQ_HZ:
            problems.add("actuator.freq_hz", f"above {MAX_ACTUATOR_FREQ_HZ:g} Hz: servos "
                         "that move an engine reach 5 to 30 Hz (a value in rad/s? the file "
                         "is in Hz)", f)

    def nominal() -> None:
        n = v.nominal
        if n is None:
            return
        i = max(range(len(v.stages)), key=lambda j: v.stages[j].t_burnout_s)
        last = float(v.stages[i].t_burnout_s)
        k = _first(n.t_s, lambda t: t > last + 1e-6)
        if k is not None:
            problems.add(f"nominal.t_s[{k}]", f"past the last burnout at {fmt_value(last)} s "
                         f"(stages[{i}].t_burnout_s; the table runs to {fmt_value(n.t_s[-1])} "
                         "s): there is no thrust, and no autopilot control, to analyse there",
                         n.t_s[k])

    def flight() -> tuple[float, str]:
        """The end of the flight and the field that says so."""
        i = max(range(len(v.stages)), key=lambda j: v.stages[j].t_end_s)
        return float(v.stages[i].t_end_s), f"stages[{i}].t_end_s"

    def beam_times(key: str) -> None:
        st = getattr(v, key, None)
        b = st.beam if st is not None else None
        if b is None:
            return
        end, field = flight()
        t = [float(bm.t_s) for bm in b.mass]
        k = _first(t, lambda x: x > end + TIME_TOL_S)
        if k is not None:
            problems.add(f"{key}.beam.mass[{k}].t_s", f"past the end of the flight at "
                         f"{fmt_value(end)} s ({field}): the beam's mass snapshots span "
                         f"{fmt_value(t[0])}-{fmt_value(t[-1])} s, the flight "
                         f"0-{fmt_value(end)} s", t[k])

    def mode_tables(key: str) -> None:
        st = getattr(v, key, None)
        modes = st.modes if st is not None else None
        if modes is None:
            return
        end, field = flight()
        for i, m in enumerate(modes):
            k = _first(m.freq_hz, lambda f: f > MAX_MODE_FREQ_HZ)
            if k is not None:
                problems.add(f"{key}.modes[{i}].freq_hz[{k}]", MODE_FREQ_REASON,
                             m.freq_hz[k])
            k = _first(m.t_s, lambda x: x > end + TIME_TOL_S)
            if k is not None:
                problems.add(f"{key}.modes[{i}].t_s[{k}]", f"past the end of the flight "
                             f"at {fmt_value(end)} s ({field}): the table runs "
                             f"{fmt_value(m.t_s[0])}-{fmt_value(m.t_s[-1])} s, the flight "
                             f"0-{fmt_value(end)} s", m.t_s[k])
            generalized_mass(i, m, key)

    def generalized_mass(i: int, m, key: str = "structure") -> None:
        lo, hi = GENERALIZED_MASS_RATIO
        for k, (t, gm) in enumerate(zip(m.t_s, m.generalized_mass_kg, strict=True)):
            peak = max(abs(float(x)) for x in m.shape[k])
            if peak == 0.0:
                problems.add(f"{key}.modes[{i}].shape[{k}]", f"zero at every station at "
                             f"{fmt_value(t)} s: a mode that moves nothing")
                return
            ref = v.at(min(float(t), flight()[0])).mass_kg * peak * peak
            if not np.isfinite(ref):
                problems.add(f"{key}.modes[{i}].shape[{k}]", f"peaks at {peak:.6g}, whose "
                             "square is not a finite number (normalise the shape, e.g. to +1 "
                             "at the gimbal, and the generalized mass with it)")
                return
            if not lo <= gm / ref <= hi:
                problems.add(f"{key}.modes[{i}].generalized_mass_kg[{k}]", f"is "
                             f"{gm / ref:.3g} times the stack mass at {fmt_value(t)} s times "
                             f"the shape's peak squared ({ref:.6g} kg): a generalized mass, "
                             f"the integral of m shape^2, lies within [{lo:g}, {hi:g}] times "
                             "that (the shape and the generalized mass share one "
                             "normalisation)", gm)
                return

    def stiffness(key: str) -> None:
        st = getattr(v, key, None)
        b = st.beam if st is not None else None
        if b is None:
            return
        for name, (lo, hi), unit in (("EI_Nm2", EI_RANGE_NM2, "N m^2"),
                                     ("EA_N", EA_RANGE_N, "N")):
            values = getattr(b, name)
            k = None if values is None else _first(values, lambda x, lo=lo, hi=hi:
                                                   not lo <= x <= hi)
            if k is not None:
                problems.add(f"{key}.beam.{name}[{k}]", f"outside [{lo:g}, {hi:g}] "
                             f"{unit}, the stiffness of any launch-vehicle shell (from a "
                             "10 cm aluminium rocket to a 20 m steel stage)", values[k])

    def axes_data(i: int) -> None:
        mt = v.stages[i].mass
        if mt.roll_inertia_kg_m2 is not None:  # perpendicular-axis theorem
            iy = mt.pitch_inertia_kg_m2
            iz = mt.yaw_inertia_kg_m2 or iy
            k = _first([r - a - b for r, a, b in zip(mt.roll_inertia_kg_m2, iy, iz,
                                                     strict=True)], lambda d: d > 0)
            if k is not None:
                problems.add(f"stages[{i}].mass.roll_inertia_kg_m2[{k}]", f"exceeds pitch + yaw "
                             f"inertia {fmt_value(iy[k] + iz[k])} kg m^2: no body has "
                             "I_xx > I_yy + I_zz", mt.roll_inertia_kg_m2[k])
        if i == 0 and v.aero.clp_per_rad > 0:
            problems.add("aero.clp_per_rad", "must be <= 0: C_lp < 0 damps roll (a positive "
                         "value would drive it; a sign error?)", v.aero.clp_per_rad)
        elif i == 0 and v.aero.clp_per_rad < -MAX_CLP_PER_RAD:
            problems.add("aero.clp_per_rad", f"beyond -{MAX_CLP_PER_RAD:g} per rad: C_lp is "
                         "the coefficient of roll torque over q S D per radian of p D / 2V, "
                         "about -0.01 for a body and -1 to -50 with fins (a dimensional L_p "
                         "in N m s/rad?)", v.aero.clp_per_rad)

    def aero() -> None:
        a = v.aero
        lim = MAX_CN_ALPHA_PER_RAD
        why = (f"beyond {lim:g} per rad: slender bodies have about 2, flared or finned "
               "vehicles 5 to 20")
        if a.distributed is None:
            k = _first(a.cn_alpha_per_rad, lambda c: c > lim)
            if k is not None:
                problems.add(f"aero.cn_alpha_per_rad[{k}]", why, a.cn_alpha_per_rad[k])
            return
        for i, row in enumerate(a.distributed.cn_alpha_per_rad):
            j = _first(row, lambda c: abs(c) > lim)
            if j is not None:
                problems.add(f"aero.distributed.cn_alpha_per_rad[{i}][{j}]", why, row[j])
                return
            if sum(row) > lim:
                problems.add(f"aero.distributed.cn_alpha_per_rad[{i}]", f"sums to "
                             f"{sum(row):.6g}: {why}")
                return

    yield fineness
    for i in range(len(v.stages) if isinstance(v.stages, tuple) else 0):
        yield lambda i=i: engines(i)
    for i in range(len(v.slosh) if isinstance(v.slosh, tuple) else 0):
        yield lambda i=i: slosh(i)
    yield actuator
    yield nominal
    for key in ("structure", "structure_yaw"):
        yield lambda key=key: beam_times(key)
        yield lambda key=key: mode_tables(key)
        yield lambda key=key: stiffness(key)
    yield aero
    for i in range(len(v.stages) if isinstance(v.stages, tuple) else 0):
        yield lambda i=i: axes_data(i)
