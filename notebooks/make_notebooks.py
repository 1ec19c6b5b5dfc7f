"""Write the tutorial notebooks (outputs stripped) from the cell sources below.

Run ``python notebooks/make_notebooks.py`` after editing; the test suite executes
every notebook in this folder.
"""

from __future__ import annotations

from pathlib import Path

import nbformat
from nbformat.v4 import new_code_cell, new_markdown_cell, new_notebook

HERE = Path(__file__).resolve().parent

NOTEBOOKS = {
    "01_getting_started": [
        ("md", "# Getting started with lvctl\n\nLoad a bundled vehicle, look at its "
               "properties along the flight, and linearise the flexible model at maximum "
               "dynamic pressure."),
        ("code", "import numpy as np\nfrom lvctl import examples\n"
                 "v = examples.load('saturn_v_class')\nprint(v.summary())"),
        ("code", "s = v.at(75.0)\nprint(f'mass {s.mass_kg:,.0f} kg, x_cg {s.x_cg_m:.2f} m, '\n"
                 "      f'I {s.pitch_inertia_kg_m2:.3g} kg m^2, slosh {[x.name for x in s.slosh]}')"),
        ("code", "from lvctl.plot import plot_vehicle\nfig = plot_vehicle(v)"),
        ("md", "The flexible model linearised at maximum q: a named `control.StateSpace`."),
        ("code", "from lvctl.models import linearize\n"
                 "t_q = float(v.nominal.t_s[np.argmax(v.nominal.q_Pa)])\n"
                 "sys = linearize(v, t_q)\n"
                 "print(sys.state_labels)\nprint(sys.output_labels)\n"
                 "ev = np.linalg.eigvals(sys.A)\n"
                 "print('oscillatory modes [Hz]:', np.round(np.sort(abs(ev[ev.imag > 0]) / 2 / np.pi), 3))"),
    ],
    "02_pitch_program": [
        ("md", "# Pitch program\n\nOptimise the zero-lift-turn ascent of saturn_v_class to "
               "its burnout target with a design mean wind (Mori section 3), then fly the "
               "exported step program with scipy."),
        ("code", "import numpy as np\nfrom lvctl import examples\n"
                 "from lvctl.env.wind import example_ensemble\n"
                 "from lvctl.trajectory import AscentOptions, optimise_ascent, simulate_ascent\n"
                 "v = examples.load('saturn_v_class')\n"
                 "wind = example_ensemble().mean()\n"
                 "sol = optimise_ascent(v, wind=wind, options=AscentOptions(n_intervals=60))\n"
                 "print(sol.stats['return_status'], sol.final['altitude_m'], sol.final['speed_m_s'])"),
        ("code", "from lvctl.plot.trajectory import plot_ascent\nfig = plot_ascent(sol)"),
        ("code", "sim = simulate_ascent(v, sol.program, wind=wind)\n"
                 "print('scipy flight of the step program, burnout altitude and speed:',\n"
                 "      sim.final[0], sim.final[2])"),
        ("md", "A wind the optimiser has never seen compiles nothing: the compiled kernels "
               "take the vehicle's numbers and the wind table as run-time inputs, so one "
               "library (built once per machine) serves them all. `stats['kernels']` says "
               "where they came from."),
        ("code", "import time\n"
                 "alt = np.linspace(0.0, 28000.0, 281)\n"
                 "jet = (alt, -30.0 * np.exp(-((alt - 11000.0) / 4000.0) ** 2))\n"
                 "t0 = time.perf_counter()\n"
                 "sol2 = optimise_ascent(v, wind=jet, options=AscentOptions(n_intervals=60))\n"
                 "print(sol2.stats['kernels'], f'{time.perf_counter() - t0:.2f} s',\n"
                 "      sol2.final['mass_kg'] - sol.final['mass_kg'], 'kg more than the mean wind')"),
    ],
    "03_gains_and_filters": [
        ("md", "# Autopilot gains and bending filters\n\nDesign the drift-minimum gain "
               "schedule along the nominal trajectory, export it to CSV, and build a "
               "bending filter with its 25 ms digital implementation."),
        ("code", "import numpy as np\nfrom lvctl import examples\n"
                 "from lvctl.autopilot import rigid_coefficients, design_schedule, GainSchedule\n"
                 "v = examples.load('saturn_v_class')\n"
                 "t = np.linspace(2, 150, 60)\n"
                 "c = rigid_coefficients(v, t_s=t)\n"
                 "sched = design_schedule(c, omega_c=0.8, zeta_c=0.5, law='drift-minimum',\n"
                 "                        accelerometer_station_m=v.sensors.accelerometer_m)\n"
                 "print(sched.deviations())"),
        ("code", "import tempfile, pathlib\n"
                 "path = pathlib.Path(tempfile.mkdtemp()) / 'gains.csv'\n"
                 "sched.to_csv(path)\nprint(path.read_text().splitlines()[:7])\n"
                 "assert GainSchedule.from_csv(path).same_as(sched)"),
        ("code", "from lvctl.plot.autopilot import plot_schedule\nfig = plot_schedule(sched)"),
        ("code", "from lvctl.filters import notch, low_pass_2, cascade, bilinear, digital_accuracy\n"
                 "f = cascade(notch(freq_hz=1.25, depth_db=-20, width_hz=0.5), "
                 "low_pass_2(freq_hz=3.0, damping=0.5))\n"
                 "fd = bilinear(f, 0.025, prewarp_hz=1.25)\n"
                 "acc = digital_accuracy(f, 0.025, prewarp_hz=1.25)\n"
                 "print(fd)\nprint('accurate (1 dB, 5 deg) up to', acc.band_hz, 'Hz')"),
    ],
    "04_stability": [
        ("md", "# Stability\n\nMargins of the sampled-data loop of saturn_v_class with the "
               "shipped design (bending filter, the schedule it was co-designed with, its "
               "`[schedule]` targets, and a second rate gyro blended against bending mode 1) "
               "at a few slices, a Nyquist plot coloured by flight "
               "time, and a (tiny) co-design search."),
        ("code", "import numpy as np\nfrom lvctl import examples\n"
                 "from lvctl.design.filter_file import read_filter\n"
                 "from lvctl.signoff.run import vehicle_signoff\n"
                 "v = examples.load('saturn_v_class')\n"
                 "t = np.linspace(2, 150, 40)\n"
                 "ff = read_filter(examples.path('saturn_v_class').with_name('saturn_v_filter_blended.toml'))\n"
                 "sched = ff.schedule.design(v, t)  # the targets the filter was co-designed with\n"
                 "vb = ff.flown_on(v)  # with the design's second rate gyro, blended against mode 1\n"
                 "so = vehicle_signoff(vb, sched, np.linspace(20, 140, 6), filter=ff.forward_filter(),\n"
                 "                     channel_filters=ff.channel_filters(), sample_time_s=0.025)\n"
                 "tab = so.nominal.table()\n"
                 "for k in range(len(tab['time_s'])):\n"
                 "    print(f\"t={tab['time_s'][k]:6.1f} s stable={bool(tab['stable'][k])} \"\n"
                 "          f\"min|GM|={tab['min_abs_gm_db'][k]:.2f} dB PM={tab['min_pm_deg'][k]:.1f} deg\")"),
        ("code", "from lvctl.plot.stability import nyquist_figure\n"
                 "loops = so.nominal.loops\n"
                 "fig = nyquist_figure([loops.statespace(k) for k in range(len(loops))],\n"
                 "                     t_s=loops.t_s)"),
        ("code", "# co-design: schedule targets and forward filter searched together (a few\n"
                 "# evaluations here; lvctl codesign runs the real search)\n"
                 "from lvctl.design.codesign import CodesignSpace, codesign\n"
                 "from lvctl.design.templates import DEFAULT_DISPERSIONS, saturn_template\n"
                 "space = CodesignSpace(knots_t_s=(1.0, 75.0, 150.0))\n"
                 "r = codesign(v, [30.0, 75.0, 120.0], template=saturn_template(second_lead=True),\n"
                 "             space=space, dispersions=DEFAULT_DISPERSIONS[:1], maxiter=2, popsize=2)\n"
                 "print('omega_c', r.omega_c_rad_s.round(3), 'zeta_c', r.zeta_c.round(3),\n"
                 "      'worst slack', round(r.worst_slack, 3), 'stable', r.stable.all())"),
        ("code", "# the alternative with Sleeper's gyros only: the baffled-tank design signed off\n"
                 "# at its design slosh damping and at Sleeper's 0.005 (same slices)\n"
                 "from lvctl.vehicle import with_slosh_damping\n"
                 "fb = read_filter(examples.path('saturn_v_class').with_name('saturn_v_filter_baffled.toml'))\n"
                 "zb = fb.design['slosh_damping']\n"
                 "gb = fb.schedule.design(v, t)\n"
                 "for z in (zb, 0.005):\n"
                 "    sb = vehicle_signoff(with_slosh_damping(v, z), gb, np.linspace(20, 140, 6),\n"
                 "                         filter=fb.forward_filter(), channel_filters=fb.channel_filters())\n"
                 "    print(f'slosh damping {z}: meets every requirement: {sb.meets}')"),
    ],
    "05_loads": [
        ("md", "# Wind loads\n\nFly saturn_v_class with Sleeper's autopilot through a seeded "
               "ensemble of winds and look at the bending-moment envelope."),
        ("code", "import numpy as np\nfrom lvctl import examples\n"
                 "from lvctl.env.wind import VonKarmanSpectrum, example_ensemble, generate_ensemble\n"
                 "from lvctl.loads import load_model, simulate_batch, percentile_loads, "
                 "sleeper_autopilot, station_envelope\n"
                 "v = examples.load('saturn_v_class')\n"
                 "gains, filters = sleeper_autopilot()\n"
                 "model = load_model(v, gains=gains, filters=filters, t_span=(40.0, 100.0), dt_s=0.02)\n"
                 "base = example_ensemble()\n"
                 "ens = generate_ensemble(50, spectrum=VonKarmanSpectrum(sigma_m_s=6.0, length_m=1500.0),\n"
                 "                        altitude_m=base.altitude_m, mean=base.mean(), seed=1)\n"
                 "res = simulate_batch(model, model.alpha_w(ens, ramp_s=5.0), settle_s=5.0)\n"
                 "pct = percentile_loads(res, (99.0,))\n"
                 "print('99 % bending moment at sta120:', pct.of('M_sta120', 99.0), 'N m')"),
        ("code", "import tempfile, pathlib\nfrom IPython.display import Image\n"
                 "from lvctl.plot.loads import plot_envelope\n"
                 "png = pathlib.Path(tempfile.mkdtemp()) / 'envelope.png'\n"
                 "plot_envelope(station_envelope(res), png)\nImage(filename=str(png))"),
    ],
    "06_pogo": [
        ("md", "# POGO\n\nMori's single-mode loop: resonant bubble frequencies (his Table 1) "
               "and the POGO stability of saturn_v_class with its bundled feed system."),
        ("code", "from lvctl.pogo import resonant_bubble_frequency\n"
                 "for name, f, tau in [('PMP-1 LOX', 22.0, 0.26e-2), ('PMP-2 fuel', 32.0, 1.72e-2),\n"
                 "                     ('MP LOX', 17.5, 0.26e-2)]:\n"
                 "    print(name, round(float(resonant_bubble_frequency(f, tau)), 2), 'Hz')"),
        ("code", "import tempfile\nfrom lvctl.cli.main import main\n"
                 "out = tempfile.mkdtemp()\n"
                 "rc = main(['pogo', 'saturn_v_class', '--out', out, '--times', '4',\n"
                 "           '--map-times', '3', '--map-bubbles', '4', '--no-plots'])\n"
                 "print('exit code', rc)\nimport os; print(sorted(os.listdir(out)))"),
    ],
    "07_flight": [
        ("md", "# Flight verification\n\nFly the shipped saturn_v_class design through the whole "
               "nonlinear ascent (the optimiser's point-mass ascent with the flexible vehicle's "
               "attitude, bending, slosh and actuator, the 25 ms digital flight software, the drift "
               "guidance after max q), a small dispersed Monte Carlo, and a time-domain stability "
               "margin beside the sign-off's (docs/flight.md)."),
        ("code", "import pathlib, tempfile\nimport numpy as np\nfrom lvctl import examples\n"
                 "from lvctl.design.filter_file import read_filter\n"
                 "from lvctl.env.wind import example_ensemble\n"
                 "from lvctl.flight import RunSet, flight_plan, fly, read_pitch_plan\n"
                 "from lvctl.models import read_trajectory\n"
                 "from lvctl.trajectory import AscentOptions, optimise_ascent\n"
                 "v = examples.load('saturn_v_class')\n"
                 "wind = example_ensemble().mean()  # the design mean wind (SYNTHETIC example)\n"
                 "sol = optimise_ascent(v, wind=wind, options=AscentOptions(n_intervals=60))\n"
                 "csv = pathlib.Path(tempfile.mkdtemp()) / 'pitch.csv'\n"
                 "sol.to_csv(csv, wind=(wind.altitude_m, wind.wind_m_s))  # as optimise-pitch --wind\n"
                 "pitch = read_pitch_plan(csv)\n"
                 "ff = read_filter(examples.path('saturn_v_class').with_name('saturn_v_filter_blended.toml'))\n"
                 "sched = ff.schedule.design(v, np.linspace(1.0, 149.0, 60), trajectory=read_trajectory(csv))\n"
                 "plan = flight_plan(v, pitch, sched, filter=ff)  # built once, flown many times\n"
                 "print(f'T_c {plan.sample_time_s} s, flown to {plan.t_end_s:.1f} s, guidance from '\n"
                 "      f'{plan.guidance_start_s:.1f} s, {plan.model.n_states} states')"),
        ("md", "The nominal vehicle in the design mean wind it was programmed for, against the "
               "program's own burnout state."),
        ("code", "nominal = RunSet(n=1, wind_altitude_m=pitch.design_wind[0], wind_m_s=pitch.design_wind[1])\n"
                 "res = fly(plan, nominal, record_every_s=0.1)\n"
                 "target = pitch.state_at(res.t_end_s)\n"
                 "for k in ('altitude_m', 'speed_m_s'):\n"
                 "    print(f\"{k}: {res.final[k][0]:.1f} against {target[k]:.1f} \"\n"
                 "          f\"({100 * (res.final[k][0] / target[k] - 1):+.3f} %)\")\n"
                 "print(f\"gamma: {np.degrees(res.final['gamma_rad'][0] - target['gamma_rad']):+.3f} deg; \"\n"
                 "      f\"peak gimbal {np.degrees(res.peaks['beta_rad'][0]):.2f} deg\")"),
        ("code", "from lvctl.plot.flight import envelope_figure\n"
                 "fig = envelope_figure(res, title='saturn_v_class, nominal')"),
        ("md", "Ten dispersed runs (the example dispersion file, ten SYNTHETIC wind profiles about "
               "the mean) through max q; run 0 is the nominal vehicle."),
        ("code", "from lvctl.flight import (draw_runs, example_dispersions_path, monte_carlo,\n"
                 "                          read_dispersions, run_winds)\n"
                 "short = flight_plan(v, pitch, sched, filter=ff, t_end_s=70.0)\n"
                 "spec = read_dispersions(example_dispersions_path())\n"
                 "winds = run_winds(10, n_runs=11, seed=1, azimuth_deg=90.0, mean=pitch.design_wind)\n"
                 "runs, draws = draw_runs(spec, short, 11, seed=1, winds=winds)\n"
                 "mc = monte_carlo(short, runs, draws=draws, workers=1)\n"
                 "print(mc.summary())\n"
                 "fig = envelope_figure(mc.flights, title='saturn_v_class, 10 dispersed runs')"),
        ("md", "Time-domain margins at max q with the coefficients frozen: the gain factor or "
               "delay at which the simulated response starts to grow, beside the sign-off's "
               "frequency-domain margins of the same slice."),
        ("code", "from lvctl.flight import td_margins\n"
                 "tab = td_margins(plan, [72.0], time_varying=False, window_periods=4.0, min_window_s=20.0)\n"
                 "r = tab.rows[0]\n"
                 "print(f'GM low  {r.gm_fd_low_db:6.2f} dB (sign-off) {r.gm_td_low_db:6.2f} dB (simulation)')\n"
                 "print(f'GM high {r.gm_fd_high_db:6.2f} dB (sign-off) {r.gm_td_high_db:6.2f} dB (simulation)')\n"
                 "print(f'delay   {1e3 * r.delay_fd_s:6.1f} ms (sign-off) {1e3 * r.delay_td_s:6.1f} ms (simulation)')"),
    ],
    "08_three_axes": [
        ("md", "# Three axes\n\nThe yaw and roll channels of saturn_v_class beside the pitch plane "
               "(docs/three_axes.md): the schedule with yaw and roll gains, the engine mixing and "
               "its engine out, the sign-off of each axis at a few slices, and the multi-loop check "
               "(loop-at-a-time margins with the other loops closed, the multivariable disk margin)."),
        ("code", "import numpy as np\nimport lvctl\n"
                 "from lvctl.autopilot import roll_gains, with_axes\n"
                 "from lvctl.design import read_filter\n"
                 "from lvctl.models import yaw_plane\n"
                 "v = lvctl.load_vehicle('saturn_v_class')\n"
                 "ff = read_filter(lvctl.examples.path('saturn_v_class').with_name('saturn_v_filter_blended.toml'))\n"
                 "t = np.linspace(1.0, 150.45, 150)\n"
                 "pitch = ff.schedule.design(v, t)              # the filter file's [schedule] targets\n"
                 "yaw = ff.schedule.design(yaw_plane(v), t)     # the same design on the yaw-plane data\n"
                 "roll = roll_gains(v, t, omega_rad_s=pitch.omega_c_rad_s, zeta=pitch.zeta_c)\n"
                 "sched = with_axes(pitch, yaw=yaw, roll=roll)  # = lvctl schedule --targets ... --axes all\n"
                 "print('yaw gains = pitch gains (axisymmetric):', np.allclose(yaw.a0, pitch.a0, rtol=1e-12))\n"
                 "print(f'a0_roll {roll[0].min():.4f}-{roll[0].max():.4f}, '\n"
                 "      f'a1_roll_s {roll[1].min():.4f}-{roll[1].max():.4f} s')"),
        ("md", "The engine mixing: the four gimballed F-1 engines produce pitch, yaw and roll; "
               "after an engine out the commands are re-allocated over the engines left, and with "
               "one left the axes couple (`R = B P` is no longer the identity)."),
        ("code", "from lvctl.models import engine_mixer\n"
                 "for out in [(), ('2',), ('1', '2'), ('1', '2', '3')]:\n"
                 "    m = engine_mixer(v, engines_out=out)\n"
                 "    R = m.realised\n"
                 "    print(f\"out {','.join(out) or '-':6s} thrust left {m.thrust_left:.2f}  \"\n"
                 "          f\"R = I: {np.allclose(R, np.eye(3))!s:5s} authority [deg] \"\n"
                 "          f\"{np.degrees(m.authority_rad()).round(2)}\")"),
        ("md", "Sign-off of the three axes at six slices (no guidance loop here), then the "
               "multi-loop table: with `R = I` each loop with the others closed is the loop itself, "
               "and the multi-loop disk margin is the smallest single-loop one."),
        ("code", "from lvctl.signoff.axes import axes_signoff\n"
                 "ts = np.linspace(10.0, 140.0, 6)\n"
                 "vb = ff.flown_on(v)  # the design's second rate gyro, blended against bending mode 1\n"
                 "kw = dict(axes=('pitch', 'yaw', 'roll'), filter=ff.forward_filter(),\n"
                 "          channel_filters=ff.channel_filters(), prewarp_hz=ff.prewarp_hz, guidance=None)\n"
                 "so = axes_signoff(vb, sched, ts, **kw)\n"
                 "ml = so.multiloop\n"
                 "print('meets:', so.meets, '  R =', ml.realised.tolist())\n"
                 "print('   t_s  stable  DM multi  DM pitch  DM yaw  DM roll  |GM| pitch  PM pitch  |GM| roll  PM roll')\n"
                 "lp, lr = ml.loop_at_a_time['pitch'].slices, ml.loop_at_a_time['roll'].slices\n"
                 "for k, tk in enumerate(ml.t_s):\n"
                 "    d = ml.single_disk_margin\n"
                 "    print(f'{tk:6.1f}  {ml.stable[k]!s:6s}  {ml.disk_margin[k]:8.3f}  {d[\"pitch\"][k]:8.3f}  '\n"
                 "          f'{d[\"yaw\"][k]:6.3f}  {d[\"roll\"][k]:7.3f}  {lp[k].min_abs_gm_db:10.2f}  '\n"
                 "          f'{lp[k].min_pm_deg:8.1f}  {lr[k].min_abs_gm_db:9.2f}  {lr[k].min_pm_deg:7.1f}')"),
        ("code", "import io\nimport matplotlib.pyplot as plt\nfrom IPython.display import Image\n"
                 "from lvctl.plot.stability import bode_figure\n"
                 "r = so.axes['roll'].nominal\n"
                 "fig = bode_figure(list(r.response), freq_hz=r.freq_hz, t_s=list(r.t_s),\n"
                 "                  title='roll loop at beta_roll_cmd, T_c = 0.025 s')\n"
                 "buf = io.BytesIO()\nfig.savefig(buf, format='png')  # lvctl figures carry no pyplot state\n"
                 "Image(buf.getvalue())"),
        ("md", "Engine 2 out for the whole window (frozen time): thrust and gimballed share fall, "
               "the mixing is re-allocated over engines 1, 3 and 4 (still `R = I`), and the "
               "nominal gains fly a loop 2.5 dB weaker. The thrust line leaves the roll axis and "
               "needs a trim."),
        ("code", "from lvctl.models import thrust_offset_trim, with_engines_out\n"
                 "vo = with_engines_out(vb, ['2'])\n"
                 "trim = np.degrees(thrust_offset_trim(vo, ts))\n"
                 "print(f'trim up to {abs(trim[:, 0]).max():.2f} deg pitch, {abs(trim[:, 1]).max():.2f} deg yaw')\n"
                 "so2 = axes_signoff(vo, sched, ts, **kw)\n"
                 "print('engine 2 out meets:', so2.meets)\n"
                 "for a in ('pitch', 'roll'):\n"
                 "    S = so2.multiloop.loop_at_a_time[a].slices\n"
                 "    print(f'{a} with the others closed: worst |GM| {min(s.min_abs_gm_db for s in S):.2f} dB, '\n"
                 "          f'worst PM {min(s.min_pm_deg for s in S):.1f} deg')\n"
                 "fig, ax = plt.subplots(figsize=(7, 3.5))\n"
                 "ax.plot(ts, ml.disk_margin, 'o-', label='multi-loop, every engine')\n"
                 "ax.plot(ts, so2.multiloop.disk_margin, 's--', label='multi-loop, engine 2 out')\n"
                 "ax.plot(ts, ml.single_disk_margin['roll'], '^:', label='roll loop alone, every engine')\n"
                 "ax.set_xlabel('flight time (s)'); ax.set_ylabel('balanced disk margin')\n"
                 "ax.legend(loc='lower left', fontsize=8); ax.grid(True)"),
        ("md", "The three axes flown (`lvctl fly --axes all`): the nonlinear pitch flight along "
               "the vehicle's `[nominal]`, the yaw plane and the roll axis beside it, the three "
               "commands through the engine mixing. A 5 m/s crosswind gust of 1 s at 30 s and a "
               "roll torque of 1e5 N m from 20 s: yaw attitude, sideslip and lateral drift, and "
               "the roll angle the roll law holds."),
        ("code", "from lvctl.flight import RunSet, flight_plan, fly, pitch_plan_from_nominal\n"
                 "plan3 = flight_plan(v, pitch_plan_from_nominal(v), sched, filter=ff, t_end_s=60.0,\n"
                 "                    axes='all')\n"
                 "gust = np.where((plan3.t_s >= 30.0) & (plan3.t_s < 31.0), 5.0, 0.0)[:, None]  # along +y\n"
                 "res3 = fly(plan3, RunSet(n=1, crosswind_gust_m_s=gust, roll_torque_Nm=1e5,\n"
                 "                         roll_torque_from_s=20.0), record_every_s=0.1)\n"
                 "pk = {k: float(x[0]) for k, x in res3.peaks.items()}\n"
                 "print(f\"yaw gimbal {np.degrees(pk['beta_yaw_rad']):.3f} deg, sideslip \"\n"
                 "      f\"{np.degrees(pk['alpha_y_rad']):.3f} deg, roll {np.degrees(pk['phi_rad']):.2f} deg\")\n"
                 "o = res3.outputs\n"
                 "fig, axs = plt.subplots(3, 1, figsize=(7, 6), sharex=True)\n"
                 "axs[0].plot(res3.t_s, np.degrees(o['psi_rad'][:, 0]), label='yaw attitude')\n"
                 "axs[0].plot(res3.t_s, np.degrees(o['beta_yaw'][:, 0]), label='yaw gimbal')\n"
                 "axs[0].set_ylabel('deg'); axs[0].legend(fontsize=8)\n"
                 "axs[1].plot(res3.t_s, o['y_m'][:, 0]); axs[1].set_ylabel('lateral drift (m)')\n"
                 "axs[2].plot(res3.t_s, np.degrees(o['phi_rad'][:, 0])); axs[2].set_ylabel('roll (deg)')\n"
                 "axs[2].set_xlabel('flight time (s)')\n"
                 "for a in axs: a.grid(True)"),
    ],
}


def main() -> None:
    for name, cells in NOTEBOOKS.items():
        nb = new_notebook(cells=[new_markdown_cell(src) if kind == "md" else new_code_cell(src)
                                 for kind, src in cells])
        nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3",
                                     "language": "python"}
        nbformat.write(nb, HERE / f"{name}.ipynb")
        print("wrote", HERE / f"{name}.ipynb")


if __name__ == "__main__":
    main()
