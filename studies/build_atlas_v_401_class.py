"""Build the bundled ``atlas_v_401_class`` vehicle from components (lvctl.vehicle.build).

An Atlas V 401 class first-stage flight: the Common Core Booster (one RD-180, two
gimballed chambers, LOX/RP-1) carrying a Centaur, a payload and a 4 m fairing as
masses. Provenance: [P] a public figure (Atlas V Launch Services User's Guide, 2010,
and public RD-180 / Centaur data, rounded as quoted); [H] handbook material or
propellant property; [R] reconstructed here (not published, or not known to us to the
digit), with the reason. Run with ``--write`` to write ``lvctl/examples/atlas_v_401_class.toml``.

Not modelled: the RD-180's throttling (the flown booster throttles down through
maximum dynamic pressure and near burnout, so it burns about 250 s; at full thrust
the same propellant lasts 224 s), the strap-on variants (401: none), the Centaur's
own flight.

References
----------
.. [1] United Launch Alliance, "Atlas V Launch Services User's Guide" (March 2010),
   section 1 and appendix (vehicle description).
.. [2] Abramson, H. N. (ed.), NASA SP-106 (1966), ch. 6 (slosh).
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

from lvctl.vehicle import Actuator, LoadStation, Mission, Sensors, Target
from lvctl.vehicle.build import (
    AeroTable,
    Engines,
    MassItem,
    Outline,
    ShellSegment,
    StageSpec,
    Tank,
    VehicleSpec,
    build_vehicle,
)

# ---- public figures -------------------------------------------------------------
THRUST_SL_N = 3.827e6   # [P] RD-180 sea level, 860,200 lbf
THRUST_VAC_N = 4.152e6  # [P] RD-180 vacuum, 933,400 lbf
ISP_SL_S = 311.3        # [P] RD-180
ISP_VAC_S = 337.8       # [P] RD-180
RD180_KG = 5480.0       # [P] RD-180 dry mass (rounded public figure)
CCB_D_M = 3.81          # [P] Common Core Booster diameter (12.5 ft)
CCB_L_M = 32.46         # [P] Common Core Booster length (106.5 ft)
CCB_PROP_KG = 284089.0  # [P] CCB propellant (user's guide)
CCB_INERT_KG = 21054.0  # [P] CCB inert mass, RD-180 included (user's guide; ~21 t)
MIXTURE = 2.72          # [P] RD-180 oxidiser/fuel mass ratio
CENTAUR_D_M = 3.05      # [P] Centaur diameter (10 ft)
CENTAUR_L_M = 12.68     # [P] Centaur length
CENTAUR_KG = 20830.0 + 2247.0  # [P] Centaur propellant + single-engine dry mass
RHO_LOX, RHO_RP1 = 1141.0, 810.0  # [H] kg/m^3 at their storage temperatures
E_AL, RHO_AL = 73.0e9, 2840.0     # [H] 2219 aluminium (the CCB's isogrid tanks)
E_STEEL = 193.0e9                 # [H] 301 stainless (Centaur balloon tanks)

# ---- reconstructed layout (stations from the RD-180 gimbal plane) ---------------
R_CCB = CCB_D_M / 2
R_TANK = R_CCB - 0.005          # [R] inner radius
FUEL = (3.0, 11.8)              # [R] RP-1 tank ends: 8.31 m of liquid + ullage
LOX = (13.8, 30.4)              # [R] LOX tank ends: 16.05 m of liquid + ullage
ISA = (CCB_L_M, 35.6)           # [R] interstage adapter, conical 3.81 -> 3.05 m
CENTAUR = (ISA[1], ISA[1] + CENTAUR_L_M)
FAIRING = (44.9, 58.3)          # [R] 4 m large payload fairing (4.2 m), ~58 m stack
R_PLF = 2.1                     # [R] fairing radius
NOSE_AFT = 52.0                 # [R] fairing's conical nose from here to the tip
T_SKIN = 0.007                  # [R] smeared isogrid thickness (stiffness and mass)
RESIDUAL = 0.01                 # [R] unusable share of each tank's load


def shell_kg(seg: ShellSegment) -> float:
    """Mass of a shell segment, 2 pi r t rho l."""
    t = seg.thickness_m if seg.mass_thickness_m is None else seg.mass_thickness_m
    return 2 * math.pi * seg.radius_m * t * seg.density_kg_m3 * (seg.fwd_m - seg.aft_m)


def spec(*, accelerometer_m: float = 26.0) -> VehicleSpec:
    """The components of the Atlas V 401 class vehicle.

    ``accelerometer_m``: the accelerometer's station, at the lift-off instantaneous
    centre of rotation (as Sleeper's Saturn V, sta. 137 ft) so that the gimbal force
    does not reach it: :func:`main` computes it from a first build.
    """
    lox = CCB_PROP_KG * MIXTURE / (1 + MIXTURE)
    fuel = CCB_PROP_KG - lox
    shell = (
        ShellSegment(aft_m=0.0, fwd_m=CCB_L_M, radius_m=R_CCB, thickness_m=T_SKIN,
                     youngs_modulus_Pa=E_AL, density_kg_m3=RHO_AL, stage="CCB"),
        ShellSegment(aft_m=ISA[0], fwd_m=ISA[1], radius_m=0.5 * (R_CCB + CENTAUR_D_M / 2),
                     thickness_m=0.004, youngs_modulus_Pa=E_AL, density_kg_m3=RHO_AL,
                     stage="CCB"),
        ShellSegment(aft_m=CENTAUR[0], fwd_m=FAIRING[0], radius_m=CENTAUR_D_M / 2,
                     thickness_m=0.0005, youngs_modulus_Pa=E_STEEL, density_kg_m3=7900.0,
                     mass_thickness_m=0.0),
        ShellSegment(aft_m=FAIRING[0], fwd_m=FAIRING[1], radius_m=R_PLF, thickness_m=0.003,
                     youngs_modulus_Pa=E_AL, density_kg_m3=RHO_AL, mass_thickness_m=0.0),
    )
    structure = CCB_INERT_KG - RD180_KG - shell_kg(shell[0])
    engines = Engines(count=1, thrust_vac_N=THRUST_VAC_N, thrust_sl_N=THRUST_SL_N,
                      isp_vac_s=ISP_VAC_S, isp_sl_s=ISP_SL_S, mass_kg=RD180_KG,
                      gimballed=1, gimbal_station_m=0.0, cg_aft_m=1.2,
                      radius_of_gyration_m=0.8)
    stage = StageSpec(name="CCB", aft_m=0.0, fwd_m=CCB_L_M, structure_mass_kg=structure,
                      engines=engines)
    tanks = (
        Tank(name="lox", stage="CCB", aft_m=LOX[0], fwd_m=LOX[1], radius_m=R_TANK,
             density_kg_m3=RHO_LOX, load_kg=lox, residual_kg=RESIDUAL * lox,
             bulkhead_ratio=0.7071, slosh_damping=0.01),
        Tank(name="rp1", stage="CCB", aft_m=FUEL[0], fwd_m=FUEL[1], radius_m=R_TANK,
             density_kg_m3=RHO_RP1, load_kg=fuel, residual_kg=RESIDUAL * fuel,
             bulkhead_ratio=0.7071, slosh_damping=0.01),
    )
    masses = (
        MassItem(name="centaur", mass_kg=CENTAUR_KG, aft_m=CENTAUR[0], fwd_m=CENTAUR[1],
                 radius_m=CENTAUR_D_M / 2),
        MassItem(name="payload", mass_kg=5000.0, aft_m=48.5, fwd_m=52.5, radius_m=1.5),
        MassItem(name="fairing", mass_kg=2100.0, aft_m=FAIRING[0], fwd_m=FAIRING[1],
                 radius_m=R_PLF),
    )
    outline = Outline(
        station_m=(0.0, CCB_L_M, ISA[1], FAIRING[0], FAIRING[0] + 1.2, NOSE_AFT, FAIRING[1]),
        radius_m=(R_CCB, R_CCB, CENTAUR_D_M / 2, CENTAUR_D_M / 2, R_PLF, R_PLF, 0.0))
    aero = AeroTable(mach=(0.0, 0.6, 0.9, 1.0, 1.2, 1.5, 2.0, 3.0, 5.0, 10.0),
                     ca=(0.30, 0.30, 0.42, 0.58, 0.56, 0.48, 0.40, 0.30, 0.25, 0.23))
    sources = (
        ("stages[0].engines.thrust_vac_N", "[P] RD-180 4.152 MN (933,400 lbf), user's guide"),
        ("stages[0].engines.thrust_sl_N", "[P] RD-180 3.827 MN (860,200 lbf)"),
        ("stages[0].engines.isp_vac_s", "[P] RD-180 337.8 s"),
        ("stages[0].engines.isp_sl_s", "[P] RD-180 311.3 s"),
        ("stages[0].engines.mass_kg", "[P] RD-180 dry mass 5,480 kg"),
        ("stages[0].engines.gimballed", "[P] both chambers gimbal (one engine, 1 of 1)"),
        ("stages[0].engines.cg_aft_m", "[R] RD-180 centre of mass 1.2 m below the gimbal; "
         "radius of gyration 0.8 m [R]"),
        ("stages[0].structure_mass_kg", f"[R] CCB inert 21,054 kg [P] - RD-180 5,480 kg [P] "
         f"- CCB shell {shell_kg(shell[0]):.0f} kg (shell[0])"),
        ("stages[0].fwd_m", "[P] CCB length 32.46 m"),
        ("tanks[0].load_kg", "[P] CCB propellant 284,089 kg x O/F 2.72 [P] / 3.72"),
        ("tanks[1].load_kg", "[P] CCB propellant 284,089 kg / 3.72"),
        ("tanks[0].aft_m", "[R] LOX forward, RP-1 aft (the CCB's order), lengths from the "
         "loads at 1141 / 810 kg/m^3 [H] plus ullage"),
        ("tanks[0].residual_kg", "[R] 1 % of each load unusable"),
        ("tanks[0].bulkhead_ratio", "[R] ellipsoidal domes 1/sqrt(2); damping 0.01 [R] "
         "(baffled)"),
        ("shell[0].thickness_m", "[R] 7 mm smeared isogrid; E 73 GPa, 2840 kg/m^3 [H] 2219 "
         "aluminium; radius [P] 3.81 m / 2"),
        ("shell[1].thickness_m", "[R] interstage adapter 4 mm aluminium"),
        ("shell[2].thickness_m", "[R] Centaur balloon tank 0.5 mm stainless [H] (stiffness "
         "only; its mass is masses[0])"),
        ("shell[3].thickness_m", "[R] fairing 3 mm aluminium equivalent (stiffness only; "
         "mass masses[2])"),
        ("masses[0].mass_kg", "[P] Centaur 20,830 kg propellant + 2,247 kg dry; 3.05 m x "
         "12.68 m [P]"),
        ("masses[1].mass_kg", "[R] a 5 t payload with its adapter (401 to GTO: 4.75 t [P])"),
        ("masses[2].mass_kg", "[R] 4 m large payload fairing about 2.1 t, 4.2 m x 13.4 m"),
        ("reference_diameter_m", "[P] CCB diameter 3.81 m"),
        ("outline", "[R] CCB 3.81 m [P], conical interstage to the 3.05 m Centaur [P], "
         "fairing boat-tail to 4.2 m, conical nose 52.0-58.3 m; stack ~58 m [R]"),
        ("aero.ca", "[R] generic power-on axial-force coefficient with a transonic peak"),
        ("actuator", "[R] electro-hydraulic TVC; gimbal limit 8 deg [R], rate 20 deg/s [R]"),
        ("sensors", "[R] inertial navigation unit on the Centaur, rate gyros on the CCB; "
         "accelerometer at the lift-off instantaneous centre of rotation x_cg + I / (m "
         "x_cg) of the built mass table (Sleeper's placement)"),
        ("mission", "[R] limits; axial limit 80 m/s^2 as the full-thrust model reaches 7.8 g "
         "(the flown booster throttles to about 5 g); Cape Canaveral SLC-41 28.58 N [P]"),
    )
    return VehicleSpec(
        name="atlas_v_401_class",
        description="Atlas V 401 class first-stage flight (Common Core Booster, one RD-180; "
                    "Centaur, payload and 4 m fairing as masses), built from components",
        stages=(stage,), tanks=tanks, shell=shell, masses=masses, outline=outline,
        aero=aero,
        actuator=Actuator(lag_rate_per_s=20.0, freq_hz=10.0, damping=0.5,
                          position_limit_rad=round(math.radians(8.0), 6),
                          rate_limit_rad_s=round(math.radians(20.0), 6)),
        sensors=Sensors(attitude_gyro_m=46.0, rate_gyro_m=30.0,
                        accelerometer_m=round(accelerometer_m, 3)),
        load_stations=(LoadStation(name="ccb_isa", station_m=CCB_L_M),
                       LoadStation(name="intertank", station_m=12.8)),
        mission=Mission(max_q_Pa=45000.0, max_q_alpha_Pa_rad=4000.0,
                        max_axial_accel_m_s2=80.0, launch_latitude_rad=round(
                            math.radians(28.58), 6),
                        launch_azimuth_rad=round(math.radians(90.0), 6),
                        target=TARGET),
        reference_diameter_m=CCB_D_M,
        sources=sources,
    )


TARGET = Target(kind="burnout", altitude_m=95000.0, speed_m_s=4300.0, gamma_rad=0.35)
OUT = Path(__file__).resolve().parents[1] / "lvctl" / "examples" / "atlas_v_401_class.toml"


def main(*, write: bool = False) -> dict:
    """Build the vehicle, print its main numbers, optionally write the file."""
    first = build_vehicle(spec()).vehicle.stages[0].mass
    m0, x0, i0 = first.mass_kg[0], first.x_cg_m[0], first.pitch_inertia_kg_m2[0]
    built = build_vehicle(spec(accelerometer_m=x0 + i0 / (m0 * x0)))
    v = built.vehicle
    st = v.stages[0]
    m = st.mass
    print(v.summary())
    print(f"burn {st.t_burnout_s:.1f} s at {st.mass_flow_vac_kg_s:.1f} kg/s; mass "
          f"{m.mass_kg[0]:.0f} -> {m.mass_kg[-1]:.0f} kg; x_cg {m.x_cg_m[0]:.2f} -> "
          f"{m.x_cg_m[-1]:.2f} m; T/W {st.thrust_sl_N / (m.mass_kg[0] * 9.80665):.3f}")
    for s in v.slosh:
        print(f"slosh {s.name}: {s.mass_kg[0]:.0f} kg at {s.station_m[0]:.2f} m, "
              f"{s.freq_hz[0]:.3f} -> {s.freq_hz[-1]:.3f} Hz")
    if write:
        built.write(OUT)
        print(f"wrote {OUT}")
    return {"vehicle": v, "text": built.text}


if __name__ == "__main__":
    main(write="--write" in sys.argv)
