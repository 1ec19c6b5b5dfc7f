"""Benchmark: 1000 wind profiles of 150 s at 100 Hz through a 31-state closed loop.

``saturn_v_class`` with 9 bending modes, 2 slosh masses, the third-order actuator and a
two-state forward filter (Sleeper's lag and a 20 rad/s low-pass): 31 closed-loop states,
time-varying coefficients in 150 one-second slices, five load outputs (alpha, beta,
q*alpha, bending moments at two stations). The vehicle's nominal starts at 1 s; its
first point is held back to 0.45 s so that the window 0.45-150.45 s is 150 s (15000
steps). Prints, in one run:

* the batched simulator's time (model construction and wind mapping apart) and its peak
  traced memory (tracemalloc) and the process's maximum resident set size;
* a loop over python-control's ``forced_response`` doing the same time-varying run
  (one call per slice per profile, state carried over), on a sample of profiles, scaled
  to 1000, and the ratio; also a single frozen ``forced_response`` call per profile;
* ``solve_ivp`` (RK45, rtol 1e-8, restarted at each slice) per profile, sampled, scaled,
  and the ratio; and the agreement of both baselines with the batched peaks.

Run: ``OPENBLAS_NUM_THREADS=1 .venv/bin/python benchmarks/ensemble.py``
"""

from __future__ import annotations

import resource
import time
import tracemalloc
import types

import control
import numpy as np
from scipy.integrate import solve_ivp

from lvctl import examples
from lvctl.env.wind import VonKarmanSpectrum, example_ensemble, generate_ensemble
from lvctl.filters import low_pass_1, sleeper_lag_filter
from lvctl.loads import load_model, simulate_batch, sleeper_autopilot
from lvctl.signoff.vehicle_loops import FilterSet

N_PROFILES = 1000
OUTPUTS = ["alpha", "beta", "q_alpha", "M_sta120", "M_sta231"]


def build():
    v = examples.load("saturn_v_class")
    nom = v.nominal

    def ext(a):
        a = np.asarray(a, dtype=float)
        return np.concatenate([[a[0]], a])

    traj = types.SimpleNamespace(t_s=np.concatenate([[0.45], nom.t_s]),
                                 altitude_m=ext(nom.altitude_m), speed_m_s=ext(nom.speed_m_s),
                                 gamma_rad=ext(nom.gamma_rad))
    gains, _ = sleeper_autopilot()
    filt = FilterSet(forward=sleeper_lag_filter() * low_pass_1(corner_hz=20.0 / (2 * np.pi)))
    m = load_model(v, gains=gains, filters=filt, t_span=(0.45, 150.45), dt_s=0.01,
                   n_modes=9, trajectory=traj)
    return m.select(OUTPUTS)


def forced_response_ltv(m, u):
    """Same time-varying run with python-control: one forced_response per slice."""
    x = np.zeros(m.n_states)
    peaks = np.zeros(len(m.output_names))
    for s in range(m.slice_start.size):
        k0, n = int(m.slice_start[s]), int(m.slice_steps[s])
        sys = control.ss(m.A[s], m.B[s], m.C[s], m.D[s])
        r = control.forced_response(sys, T=m.t_s[k0:k0 + n + 1], U=u[k0:k0 + n + 1], X0=x)
        y = np.atleast_2d(r.outputs)
        peaks = np.maximum(peaks, np.abs(y[:, :n] if s < m.slice_start.size - 1 else y).max(1))
        x = np.atleast_2d(r.states)[:, -1]
    return peaks


def solve_ivp_ltv(m, u):
    """Same run with solve_ivp (RK45), restarted at each slice, outputs on the grid."""
    x = np.zeros(m.n_states)
    peaks = np.zeros(len(m.output_names))
    t = m.t_s
    for s in range(m.slice_start.size):
        k0, n = int(m.slice_start[s]), int(m.slice_steps[s])
        ts, us = t[k0:k0 + n + 1], u[k0:k0 + n + 1]
        A, b = m.A[s], m.B[s][:, 0]
        sol = solve_ivp(lambda tt, xx, A=A, b=b, ts=ts, us=us: A @ xx + b * np.interp(tt, ts, us),
                        (ts[0], ts[-1]), x, t_eval=ts, rtol=1e-8, atol=1e-12)
        y = m.C[s] @ sol.y + m.D[s] @ us[None, :]
        peaks = np.maximum(peaks, np.abs(y).max(1))
        x = sol.y[:, -1]
    return peaks


def main() -> dict:
    t0 = time.perf_counter()
    m = build()
    t_model = time.perf_counter() - t0
    base = example_ensemble()
    ens = generate_ensemble(N_PROFILES, spectrum=VonKarmanSpectrum(sigma_m_s=6.0, length_m=1500.0),
                            altitude_m=base.altitude_m, mean=base.mean(), seed=1)
    t0 = time.perf_counter()
    aw = m.alpha_w(ens)
    t_wind = time.perf_counter() - t0
    print(f"model: {m.n_states} closed-loop states, {m.slice_start.size} slices, "
          f"{m.t_s.size - 1} steps of {m.dt_s} s, {len(m.output_names)} outputs; built in "
          f"{t_model:.2f} s; alpha_w of {N_PROFILES} profiles mapped in {t_wind:.2f} s")
    simulate_batch(m, aw[:2], times=False)  # warm-up (imports, caches)
    tracemalloc.start()
    t0 = time.perf_counter()
    res = simulate_batch(m, aw, times=False)
    t_batch = time.perf_counter() - t0
    _, peak_mem = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024**2  # GB (Linux: KiB)
    print(f"batched: {N_PROFILES} profiles in {t_batch:.3f} s; traced peak memory "
          f"{peak_mem / 1024**3:.3f} GB (alpha_w itself {aw.nbytes / 1024**3:.3f} GB); "
          f"process max RSS {rss:.2f} GB")
    ns_fr, ns_ivp = 3, 1
    t0 = time.perf_counter()
    fr = [forced_response_ltv(m, aw[i]) for i in range(ns_fr)]
    t_fr = (time.perf_counter() - t0) / ns_fr * N_PROFILES
    t0 = time.perf_counter()
    frozen = control.ss(m.A[70], m.B[70], m.C[70], m.D[70])
    for i in range(ns_fr):
        control.forced_response(frozen, T=m.t_s, U=aw[i])
    t_fr1 = (time.perf_counter() - t0) / ns_fr * N_PROFILES
    t0 = time.perf_counter()
    iv = [solve_ivp_ltv(m, aw[i]) for i in range(ns_ivp)]
    t_ivp = (time.perf_counter() - t0) / ns_ivp * N_PROFILES
    d_fr = max(np.abs(fr[i] - res.peak[i]).max() / np.abs(res.peak[i]).max() for i in range(ns_fr))
    d_iv = max(np.abs(iv[i] - res.peak[i]).max() / np.abs(res.peak[i]).max() for i in range(ns_ivp))
    print(f"forced_response per slice (time-varying), {ns_fr} profiles sampled: "
          f"{t_fr:.1f} s for {N_PROFILES} -> ratio {t_fr / t_batch:.0f}x "
          f"(peaks agree to {d_fr:.1e})")
    print(f"forced_response, one frozen call per profile: {t_fr1:.1f} s for {N_PROFILES} -> "
          f"ratio {t_fr1 / t_batch:.0f}x")
    print(f"solve_ivp RK45 per profile, {ns_ivp} sampled: {t_ivp:.1f} s for {N_PROFILES} -> "
          f"ratio {t_ivp / t_batch:.0f}x (peaks agree to {d_iv:.1e})")
    ok = {"time < 2 s": t_batch < 2.0, "memory < 2 GB": max(peak_mem / 1024**3, rss) < 2.0,
          "forced_response >= 40x": t_fr / t_batch >= 40,
          "solve_ivp >= 250x": t_ivp / t_batch >= 250,
          ">= 30 states": m.n_states >= 30}
    print("targets: " + ", ".join(f"{k}: {'yes' if v else 'NO'}" for k, v in ok.items()))
    return {"t_batch_s": t_batch, "peak_mem_GB": peak_mem / 1024**3, "rss_GB": rss,
            "ratio_forced_response": t_fr / t_batch, "ratio_solve_ivp": t_ivp / t_batch, "ok": ok}


if __name__ == "__main__":
    main()
