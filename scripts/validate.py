#!/usr/bin/python3
"""Run the hywave validation cases, compute their metrics and write docs/VALIDATION.md.

  validate.py [--build DIR] [--quick] [--only NAME] [--rerun] [--end-time T] [--threads N]

Cases (NAME): hydrostatic, dambreak, bem. Runs go to out/validation/<run> (--quick:
out/validation/quick/<run>). A run is reused when its summary.json is newer than the case file
and the hywave binary and it was made with the same arguments, unless --rerun. Figures go to
docs/figures/, the report to docs/VALIDATION.md.

--quick uses coarser and shorter settings, for development; the default is the full set.
--end-time caps every run's simulated time (development only; the report says so).

Exit status: non-zero when a run or tool failed (the report is still written with what there
is). PASS/FAIL of the metrics never changes the exit status; the report states them.
"""

import argparse
import datetime
import glob
import json
import math
import os
import platform
import re
import shlex
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
ROOT = os.path.dirname(HERE)

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import yaml  # noqa: E402

import hywave_io  # noqa: E402
import interface_diagnostics  # noqa: E402
from report_format import fmt_s, pf  # noqa: E402
import render  # noqa: E402
import waves  # noqa: E402
import bodies  # noqa: E402
from concurrent.futures import ThreadPoolExecutor  # noqa: E402

CASES = ["hydrostatic", "dambreak", "bem", "sloshing", "channel", "floating", "wavemakers",
         "damping", "interface_depth", "interface", "channel_options", "long_channel",
         "absorber", "shallow_heights", "fine_heights", "second_order"]

# Targets (fixed by the validation plan, not by the results).
HYDRO_BOTTOM_REL_TOL = 0.02
HYDRO_SLOPE_TOL = 0.02
HYDRO_R2_MIN = 0.999
HYDRO_FLAT_TOL_SPACINGS = 0.5
DAMBREAK_REL_TOL = 0.05
DAMBREAK_T_MAX = 3.0
WAVELENGTH_REL_TOL = 0.02   # issue target: within 2% of linear theory (aim 1%)
SLOSH_PERIOD_TOL = 0.02     # the same accuracy for a standing wave's period
FLOAT_DRAFT_TOL = 0.02      # issue 4: a box of density rho/2 floats at half its height within 2%
FLOAT_FORCE_TOL = 0.01      # a fixed box feels the weight of the water it displaces within 1%
FLOAT_PERIOD_TOL = 0.05     # heave natural period within 5% of linear theory
STEADY_TOL = 0.05           # issue 6: wave height steady over the last 30 of 60 periods
DAMBREAK_L = 0.146          # column width [m] of examples/dambreak.yaml
HYDRO_DEPTH = 0.5           # water depth [m] of examples/hydrostatic.yaml, surface at z = 0
# The settled variant of the hydrostatic tank (information only).
HYDRO_SETTLE_SET = {"time.settle": 1.5, "time.settle_damping": 0.15}
# A channel sweep case runs only if `hywave check` estimates under this. The long-period cases
# (T = 1.2 s, h = 0.8 m, 8.8 m tank; T = 1.4 s) estimate 20-25 min and ran 40-46 min on one
# thread at f1b4cee; they are the issue's range, so the budget admits them.
SWEEP_RUN_BUDGET_S = 3600.0
FINE_RUN_BUDGET_S = 600.0   # the finest dam-break resolution runs only if estimated under this

SETTINGS = {
    # name: dict of settings per mode
    "full": {
        "channel": {"end": 10.0, "spacing": 0.01, "sweep_end": 12.0, "pure_mps": True,
                    # resolution study: the paper's spacing (its 31,204 hybrid particles)
                    "fine": [("examples/channel_T0.7_h0.5.yaml", 0.005, 8.0)],
                    # the steep T = 0.7 s wave again at 2/5 of the plunger's stroke, where the
                    # amplitude dispersion is small, to show the model's linear dispersion
                    # (and at the fine spacing: how much of the error is discretisation)
                    "small": [("examples/channel_T0.7_h0.5.yaml", 0.01, 0.01, 10.0),
                              ("examples/channel_T0.7_h0.5.yaml", 0.01, 0.005, 8.0)]},
        "sloshing": {"end": 4.0, "spacings": [0.01, 0.005]},
        "hydrostatic": {"set": {}, "end": 2.0, "avg": (1.0, 2.0)},
        "dambreak": {"end": 0.4, "spacings": [0.0073, 0.00365], "optional": [0.001825],
                     "primary": 0.00365},
        "floating": {"spacing": 0.005, "eq_end": 3.0, "decay_end": 5.0, "green_end": 10.0,
                     "green_spacing": 0.01},
        "wavemakers": {"periods": 60, "spacing": 0.01},
        "damping": {"end": 4.0, "spacing": 0.01},
        "interface_depth": {"end": 10.0, "spacing": 0.01, "depths": [0.15, 0.25]},
        "interface": {"sloshing_end": 4.0, "spacing": 0.01, "output_interval": 0.01},
        # five wavelengths of the T = 1 s wave between the plunger and the absorber; the ramped
        # train's front spreads as it travels: 5 m and 7.5 m from the plunger its
        # height is complete only 3-4 periods after the group velocity's arrival (measured), so
        # each gauge's window starts 4 periods after it
        "long_channel": {"end": 24.0, "spacing": 0.01, "margin_periods": 4.0},
        # the window: from when the wave reflected at the far wall has passed the array, plus
        # 4 periods (the train's front spreads), then 10 periods
        "absorber": {"spacing": 0.01, "margin_periods": 4.0, "window_periods": 10},
        # kh = 0.5: a 9 m tank (27k fluid particles), so a shorter window than the absorber's;
        # the flap (-6 % at 0.01 m) again at fine_spacing (48k fluid particles, 64 min on 2
        # threads)
        "shallow_heights": {"spacing": 0.01, "margin_periods": 2.0, "window_periods": 4,
                            "fine_spacing": 0.0075},
        # the absorber section's kh = 3 runs at half its spacing (6 particles per wave height)
        "fine_heights": {"spacing": 0.005, "margin_periods": 4.0, "window_periods": 10},
        "second_order": {"spacing": 0.01, "end": 30.0, "margin_periods": 2.0},
        "channel_options": {"end": 10.0, "spacing": 0.01,
                            # a second case (e.g. examples/channel_T0.7_h0.5.yaml) gets only
                            # the rows of CHANNEL_OPTIONS in second_rows
                            "cases": ["examples/channel_T1.0_h0.5.yaml"],
                            "second_rows": [0, 2], "repeat": True},
    },
    "quick": {
        # quick spacings are whole fractions of every interface depth (0.1, 0.15, 0.2, 0.25 m)
        "channel": {"end": 7.0, "spacing": 0.025, "sweep_end": 7.0, "pure_mps": False},
        "sloshing": {"end": 2.5, "spacings": [0.01]},
        "hydrostatic": {"set": {"spacing": 0.02}, "end": 1.0, "avg": (0.5, 1.0)},
        "dambreak": {"end": 0.26, "spacings": [0.0073], "optional": [], "primary": 0.0073},
        "floating": {"spacing": 0.01, "eq_end": 2.0, "decay_end": 4.0, "green_end": 4.0,
                     "green_spacing": 0.025},
        "wavemakers": {"periods": 12, "spacing": 0.02},
        "damping": {"end": 2.5, "spacing": 0.025},
        "interface_depth": {"end": 7.0, "spacing": 0.025, "depths": [0.15, 0.25]},
        "interface": {"sloshing_end": 2.5, "spacing": 0.025, "output_interval": 0.02},
        "long_channel": {"end": 10.0, "spacing": 0.025, "margin_periods": 4.0},
        "absorber": {"spacing": 0.02, "margin_periods": 2.0, "window_periods": 4},
        "shallow_heights": {"spacing": 0.02, "margin_periods": 2.0, "window_periods": 4,
                            "fine_spacing": 0.015},
        "fine_heights": {"spacing": 0.01, "margin_periods": 2.0, "window_periods": 4},
        "second_order": {"spacing": 0.02, "end": 16.5, "margin_periods": 2.0},
        "channel_options": {"end": 7.0, "spacing": 0.025,
                            "cases": ["examples/channel_T1.0_h0.5.yaml"], "second_rows": [],
                            "repeat": False},
    },
}

# The options on the hybrid channel (issue 6's table): label, --set overrides.
CHANNEL_OPTIONS = [
    ("hybrid, defaults (dummy_velocity = potential, relaxation = slow)", {}),
    ("dummy_velocity = row, relaxation = ends (the defaults before)",
     {"interface.dummy_velocity": "row", "interface.relaxation": "ends"}),
    ("interface.relaxation = ends", {"interface.relaxation": "ends"}),
    ("mps.shifting = fickian", {"mps.shifting": "fickian"}),
]
# The long channel's rows: label, --set overrides.
LONG_CHANNEL_OPTIONS = [
    ("hybrid, defaults (dummy_velocity = potential, relaxation = slow)", {}),
    ("dummy_velocity = row, relaxation = ends (the defaults before)",
     {"interface.dummy_velocity": "row", "interface.relaxation": "ends"}),
]

# The long channel's reflection check: Goda-Suzuki gauge pairs (first gauge x, second x + dx) in
# front of the absorber (which starts at 8.0 m).
LONG_REFLECTION_X = [6.5, 7.0, 7.5]
LONG_REFLECTION_DX = 0.4
# ... and the array method's gauges (one wavelength in front of the zone), its window from the
# far wall's reflection plus one period
LONG_REFLECTION_ARRAY = (6.4, 7.9)
LONG_REFLECTION_MARGIN = 1.0

# The absorber's reflection (issue 6: kr under 5 % for kh = 1-3): examples/piston_reflection.yaml
# at each kh of ABSORBER_KH in h = 0.3 m, for each wave maker of ABSORBER_OPTIONS. The tank is
# 0.6 m + 2.75 wavelengths (gauges over one wavelength from 0.6 m, a quarter wavelength of gap,
# the zone's 1.5 wavelengths).
ABSORBER_CASE = "examples/piston_reflection.yaml"
ABSORBER_DEPTH = 0.3
ABSORBER_KH = [1.0, 2.0, 3.0]
# Rows: label, run-name prefix, --set overrides (the wave maker and the zone).
ABSORBER_OPTIONS = [("piston, default zone", "absorber", {}),
                    ("flap (hinge at the bottom), default zone", "absorber_flap",
                     {"wavemaker.type": "flap"})]
# The same set-up at the bottom of issue 6's kh range for the heights (kh = 0.5).
SHALLOW_KH = [0.5]
SHALLOW_ZONE_WAVELENGTHS = 1.0
# ... and at its top (kh = 3) at a finer spacing, with gauges from near the paddle for the
# height along the tank (FINE_PROFILE), and the mean current over the array (waves.py --drift).
FINE_KH = [3.0]
FINE_GAUGES_FROM = 0.1
FINE_PROFILE = [0.2, 0.4, 0.6, 0.8, 1.0, 1.2]
ABSORBER_TARGET_H = 0.03    # the example's Biesel target height [m]
BIESEL_TOL = 0.05           # issue 6: piston and flap heights within 5 % of the Biesel target
ABSORBER_KR_MAX = 0.05

# Madsen's second-order piston correction (examples/piston_second_order.yaml): the free second
# harmonic over the gauges with the correction at most this fraction of the one without it, and
# without it within SECOND_FREE_TOL of Madsen's expectation (the piston transfer at 2 omega times
# B); the bound harmonic within SECOND_BOUND_TOL of Stokes' for the measured first harmonic.
SECOND_ARRAY = (0.4, 2.6)
SECOND_FREE_RATIO_MAX = 1.0 / 3.0
SECOND_FREE_TOL = 0.35
SECOND_BOUND_TOL = 0.2

# The run-to-run scatter of the height decay: the potential row again with dt_max 1 % smaller
# (a change that should not matter).
CHANNEL_REPEAT = ("defaults, time.dt_max = 0.99e-3 (repeat)", {"time.dt_max": 0.00099})

# Issue 6's study of the options that damp (or pump) a wave, on the sloshing tank: each row is
# examples/sloshing.yaml with these --set overrides (label, overrides).
DAMPING_OPTIONS = [
    ("hybrid, defaults", {}),
    ("interface.dummy_velocity = row, relaxation = ends (the defaults before)",
     {"interface.dummy_velocity": "row", "interface.relaxation": "ends"}),
    ("interface.relaxation = everywhere", {"interface.relaxation": "everywhere"}),
    ("interface.relaxation_time = 0 (no relaxation)", {"interface.relaxation_time": 0}),
    ("interface.smoothing = running_average (the paper's)", {"interface.smoothing": "running_average"}),
    ("interface.smoothing = savitzky_golay", {"interface.smoothing": "savitzky_golay"}),
    ("interface.smoothing_width = 31", {"interface.smoothing_width": 31}),
    ("interface.coupling = explicit (the paper's)", {"interface.coupling": "explicit"}),
    ("pressure.relaxation = 0.01", {"pressure.relaxation": 0.01}),
    ("pressure.relaxation = 0.1", {"pressure.relaxation": 0.1}),
    ("mps.shifting = fickian", {"mps.shifting": "fickian"}),
    ("fluid.kinematic_viscosity = 0", {"fluid.kinematic_viscosity": 0}),
    ("pure MPS, defaults", {"hybrid": "false"}),
    ("pure MPS, pressure.relaxation = 0.01", {"hybrid": "false", "pressure.relaxation": 0.01}),
    ("pure MPS, mps.shifting = fickian", {"hybrid": "false", "mps.shifting": "fickian"}),
]


def parse_duration(text):
    """'1h41m', '5m38s', '13s' -> seconds."""
    total, found = 0.0, False
    for num, unit in re.findall(r"([0-9.]+)([hms])", text):
        total += float(num) * {"h": 3600, "m": 60, "s": 1}[unit]
        found = True
    return total if found else None


class Runner:
    def __init__(self, args):
        self.args = args
        self.build = os.path.abspath(args.build)
        self.hywave = os.path.join(self.build, "hywave")
        self.mode = "quick" if args.quick else "full"
        base = os.path.join(ROOT, "out", "validation")
        self.out_base = os.path.join(base, "quick") if args.quick else base
        self.failures = []   # (name, message)
        self.env = dict(os.environ, OMP_NUM_THREADS=str(args.threads))

    def cmd(self, case_file, outdir, end, sets):
        c = [self.hywave, "run", case_file, "-o", outdir, "--end-time", repr(end),
             "--threads", str(self.args.threads), "--force"]  # validate.py owns out/validation
        for k, v in sets.items():
            c += ["--set", f"{k}={v}"]
        return c

    def check_estimate(self, case_file, end, sets):
        c = [self.hywave, "check", case_file, "--set", f"time.end={end!r}"]
        for k, v in sets.items():
            c += ["--set", f"{k}={v}"]
        p = subprocess.run(c, capture_output=True, text=True, env=self.env)
        m = re.search(r"estimated wall time: (\S+)", p.stdout)
        return parse_duration(m.group(1)) if m else None

    def run(self, name, case_file, end, sets):
        """Run (or reuse) one case; returns (outdir, summary or None, ran: bool)."""
        case_file = os.path.join(ROOT, case_file)
        outdir = os.path.join(self.out_base, name)
        cmd = self.cmd(case_file, outdir, end, sets)
        stamp = os.path.join(outdir, "validate_args.json")
        summary_path = os.path.join(outdir, "summary.json")
        # The command as reported and stamped leaves out --force (the run log already sits in the
        # folder when hywave starts, so validate.py always passes it).
        rel_cmd = [os.path.relpath(a, ROOT) if os.path.isabs(a) else a for a in cmd
                   if a != "--force"]
        if not self.args.rerun and os.path.exists(summary_path) and os.path.exists(stamp):
            try:
                with open(stamp) as f:
                    same = json.load(f) == rel_cmd
            except (OSError, ValueError):
                same = False
            newer = os.path.getmtime(summary_path) > max(os.path.getmtime(case_file),
                                                          os.path.getmtime(self.hywave))
            if same and newer:
                s = hywave_io.read_summary(outdir)
                print(f"[validate] {name}: reusing {os.path.relpath(outdir, ROOT)}", flush=True)
                self._note_status(name, s)
                return outdir, s, rel_cmd
        os.makedirs(outdir, exist_ok=True)
        print(f"[validate] {name}: {' '.join(shlex.quote(a) for a in rel_cmd)}", flush=True)
        t0 = time.time()
        with open(os.path.join(outdir, "hywave.log"), "w") as log:
            p = subprocess.run(cmd, stdout=log, stderr=subprocess.STDOUT, env=self.env, cwd=ROOT)
        print(f"[validate] {name}: exit {p.returncode} after {time.time() - t0:.1f} s", flush=True)
        s = None
        if os.path.exists(summary_path) and os.path.getmtime(summary_path) >= t0 - 1:
            s = hywave_io.read_summary(outdir)
            # A failed run is reused too: the same binary and case give the same failure.
            with open(stamp, "w") as f:
                json.dump(rel_cmd, f)
        if s is None:
            self.failures.append((name, f"hywave exited {p.returncode} without a summary.json "
                                        f"(see {os.path.relpath(outdir, ROOT)}/hywave.log)"))
        else:
            self._note_status(name, s)
        return outdir, s, rel_cmd

    def _note_status(self, name, s):
        if s.get("status") != "completed":
            self.failures.append((name, f"status {s.get('status')!r}: {s.get('message')}"))


def run_info_lines(label, outdir, s, cmd):
    if s is None:
        return [f"- {label}: **no summary** (run failed to start or crashed)", ""]
    n = s.get("n_particles", {})
    spacing = hywave_io.read_case_value(outdir, "spacing")
    return [
        f"- {label}: `{' '.join(shlex.quote(a) for a in cmd)}`",
        f"  - status: {s.get('status')} ({s.get('message')})",
        f"  - spacing {spacing} m; particles: {n.get('fluid')} fluid, {n.get('wall')} wall, "
        f"{n.get('dummy')} dummy, {n.get('total')} total",
        f"  - simulated to t = {s.get('t_end')} s in {s.get('n_steps')} steps; wall time "
        f"{fmt_s(s.get('wall_time_s'))} on {s.get('threads', '?')} thread(s); "
        f"{s.get('us_per_particle_step', float('nan')):.3g} us per particle-step; "
        f"mean PPE iterations {s.get('ppe_iterations_mean', float('nan')):.1f}; "
        f"lost particles {s.get('lost_particles')}",
        "",
    ]


# ---------------------------------------------------------------------------------------------
def save_figure(fig, figdir, name, alt, dpi=120):
    """Write fig to docs/figures/<name>, close it, and return the report lines that show it."""
    fn = os.path.join(figdir, name)
    fig.tight_layout()
    fig.savefig(fn, dpi=dpi)
    plt.close(fig)
    return [f"![{alt}](figures/{name})", ""]


def hydrostatic_metrics(outdir, s, t0, t1):
    """Metric rows (name, value, target, ok) of a still-tank run, and the data the figures use;
    None when the run has no probe data in the window."""
    rho = float(hywave_io.read_case_value(outdir, "fluid.density", 1000.0))
    g = float(hywave_io.read_case_value(outdir, "gravity", 9.81))
    spacing = float(hywave_io.read_case_value(outdir, "spacing"))
    pr = hywave_io.read_probes(outdir)
    defs = hywave_io.read_probe_defs(outdir)
    t = pr["t"]
    win = (t >= t0 - 1e-9) & (t <= t1 + 1e-9)
    if not win.any():
        return None
    res = []
    # Bottom pressure.
    p_ref = rho * g * HYDRO_DEPTH
    pb = pr["p_bottom"][win]
    pb_mean = float(np.nanmean(pb))
    rel = abs(pb_mean - p_ref) / p_ref
    res.append(("mean bottom pressure p_bottom", f"{pb_mean:.1f} Pa vs rho g h = {p_ref:.1f} Pa: "
                f"relative error {100 * rel:.2f} %", f"< {100 * HYDRO_BOTTOM_REL_TOL:g} %",
                rel < HYDRO_BOTTOM_REL_TOL))
    # Linearity in depth.
    pdefs = [d for d in defs if d.get("kind") == "pressure"]
    depth = np.array([-float(d["z"]) for d in pdefs])  # calm surface at z = 0
    pmean = np.array([float(np.nanmean(pr[d["name"]][win])) for d in pdefs])
    a, b = np.polyfit(depth, pmean, 1)
    fit = a * depth + b
    ss_res = float(np.sum((pmean - fit) ** 2))
    ss_tot = float(np.sum((pmean - pmean.mean()) ** 2))
    r2 = 1.0 - ss_res / ss_tot if ss_tot > 0 else float("nan")
    slope_rel = a / (rho * g)
    res.append(("slope of p(depth) / (rho g)", f"{slope_rel:.4f} (intercept {b:.1f} Pa)",
                f"within 1 +- {HYDRO_SLOPE_TOL:g}", abs(slope_rel - 1) < HYDRO_SLOPE_TOL))
    res.append(("R^2 of the linear fit", f"{r2:.6f}", f"> {HYDRO_R2_MIN:g}",
                bool(np.isfinite(r2) and r2 > HYDRO_R2_MIN)))
    # Flatness.
    edefs = [d for d in defs if d.get("kind") == "elevation"]
    eta_all = np.concatenate([pr[d["name"]] for d in edefs]) if edefs else np.zeros(0)
    n_nan = int(np.sum(~np.isfinite(eta_all)))
    eta_max = float(np.nanmax(np.abs(eta_all))) if eta_all.size and n_nan < eta_all.size else float("nan")
    res.append(("max abs(eta) over t and elevation probes",
                f"{1e3 * eta_max:.2f} mm = {eta_max / spacing:.3f} spacing"
                + (f" ({n_nan} missing samples)" if n_nan else ""),
                f"< {HYDRO_FLAT_TOL_SPACINGS:g} spacing",
                bool(np.isfinite(eta_max) and eta_max < HYDRO_FLAT_TOL_SPACINGS * spacing)))
    # Spatial flatness: how far the surface departs from its own mean level at the same time.
    if edefs:
        E = np.vstack([pr[d["name"]] for d in edefs])
        dev = np.abs(E - np.nanmean(E, axis=0))
        flat = float(np.nanmax(dev)) if np.isfinite(dev).any() else float("nan")
        res.append(("max over t of abs(eta - mean eta over the probes) (spatial flatness)",
                    f"{1e3 * flat:.2f} mm = {flat / spacing:.3f} spacing",
                    f"< {HYDRO_FLAT_TOL_SPACINGS:g} spacing",
                    bool(np.isfinite(flat) and flat < HYDRO_FLAT_TOL_SPACINGS * spacing)))
    lost = s.get("lost_particles")
    res.append(("lost particles", f"{lost}", "= 0", lost == 0))
    return {"res": res, "rho": rho, "g": g, "pr": pr, "t": t, "win": win, "pdefs": pdefs,
            "depth": depth, "pmean": pmean, "a": a, "b": b, "slope_rel": slope_rel, "p_ref": p_ref}


def run_jobs(r, jobs, run_args):
    """Runs (or reuses) the jobs, r.args.jobs at a time: [(job, (outdir, summary, cmd)), ...] in
    the jobs' order; run_args(job) gives Runner.run's (name, case_file, end, sets)."""
    with ThreadPoolExecutor(max_workers=max(1, r.args.jobs)) as pool:
        return list(pool.map(lambda j: (j, r.run(*run_args(j))), jobs))


def run_failure(summ):
    """Why a run's summary is not a completed run's, or None when it is."""
    if summ is not None and summ.get("status") == "completed":
        return None
    return summ.get("message", "no summary") if summ else "no summary"


def commands_lines(results):
    """The report's line quoting the commands of run_jobs' results."""
    return ["", "Commands: `" + "`, `".join(" ".join(c) for (_, (_, _, c)) in results) + "`", ""]


def validate_hydrostatic(r, figdir):
    cfg = SETTINGS[r.mode]["hydrostatic"]
    end = r.args.end_time if r.args.end_time else cfg["end"]
    t0, t1 = cfg["avg"]
    if r.args.end_time:
        t0, t1 = end / 2, end
    outdir, s, cmd = r.run("hydrostatic", "examples/hydrostatic.yaml", end, cfg["set"])
    lines = ["## Hydrostatic tank", "",
             "Still water 1 m long, h = 0.5 m deep (examples/hydrostatic.yaml), at rest.", ""]
    lines += run_info_lines("run", outdir, s, cmd)
    if s is None or not os.path.exists(os.path.join(outdir, "probes.csv")):
        return lines + ["No probe data: metrics not computed.", ""]
    m = hydrostatic_metrics(outdir, s, t0, t1)
    if m is None:
        return lines + ["The run does not reach the averaging window: metrics not computed.", ""]
    res, rho, g, pr, t, win = m["res"], m["rho"], m["g"], m["pr"], m["t"], m["win"]
    pdefs, depth, pmean, a, b, slope_rel = (m["pdefs"], m["depth"], m["pmean"], m["a"], m["b"],
                                            m["slope_rel"])
    lines += [f"Time window for the means: t in [{t0:g}, {t1:g}] s ({int(win.sum())} samples); "
              f"rho = {rho:g} kg/m^3, g = {g:g} m/s^2, rho g h = {rho * g * HYDRO_DEPTH:.1f} Pa.", ""]
    p_ref = m["p_ref"]
    lines += ["| metric | value | target | result |", "|---|---|---|---|"]
    lines += [f"| {m} | {v} | {tg} | **{pf(ok)}** |" for m, v, tg, ok in res]
    lines += ["", "Time-mean pressure of each probe:", "",
              "| probe | depth [m] | mean p [Pa] | rho g depth [Pa] | rel. diff |", "|---|---:|---:|---:|---:|"]
    for d, dep, pm in zip(pdefs, depth, pmean):
        ref = rho * g * dep
        lines.append(f"| {d['name']} | {dep:.3f} | {pm:.1f} | {ref:.1f} | {100 * (pm - ref) / ref:+.2f} % |")
    lines.append("")

    # Figures.
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.2))
    dd = np.linspace(0, max(depth.max(), HYDRO_DEPTH), 50)
    ax1.plot(rho * g * dd, dd, "k-", label="rho g depth")
    ax1.plot(a * dd + b, dd, "C1--", lw=1, label=f"fit: slope/(rho g) = {slope_rel:.4f}")
    ax1.plot(pmean, depth, "o", color="C0", label=f"simulation, mean over [{t0:g}, {t1:g}] s")
    ax1.invert_yaxis()
    ax1.set_xlabel("pressure [Pa]")
    ax1.set_ylabel("depth below calm surface [m]")
    ax1.set_title("Hydrostatic: pressure vs depth")
    ax1.legend(fontsize=8)
    ax1.grid(alpha=0.3)
    ax2.plot(t, pr["p_bottom"], "C0-", lw=0.8, label="p_bottom (simulation)")
    ax2.axhline(p_ref, color="k", lw=1, label="rho g h")
    ax2.axvspan(t0, t1, color="0.9", zorder=0, label="averaging window")
    ax2.set_xlabel("t [s]")
    ax2.set_ylabel("pressure [Pa]")
    ax2.set_title("Hydrostatic: bottom pressure (x = 0.5 m)")
    lo, hi = np.nanpercentile(pr["p_bottom"], [1, 99])
    ax2.set_ylim(min(lo, p_ref) - 0.1 * p_ref, max(hi, p_ref) + 0.1 * p_ref)
    ax2.legend(fontsize=8)
    ax2.grid(alpha=0.3)
    lines += save_figure(fig, figdir, "hydrostatic.png", "hydrostatic")

    # Information: the same tank with the initial lattice settled before t = 0 (time.settle).
    sets = dict(cfg["set"], **HYDRO_SETTLE_SET)
    outdir2, s2, cmd2 = r.run("hydrostatic_settled", "examples/hydrostatic.yaml", end, sets)
    lines += ["Information, not a target: the same tank with its initial lattice settled before "
              "t = 0 (`time.settle` = {settle:g} s, `time.settle_damping` = {damp:g} s; "
              "docs/case-format.md).".format(settle=HYDRO_SETTLE_SET["time.settle"],
                                             damp=HYDRO_SETTLE_SET["time.settle_damping"]), ""]
    lines += run_info_lines("run", outdir2, s2, cmd2)
    m2 = hydrostatic_metrics(outdir2, s2, t0, t1) if s2 is not None else None
    if m2 is None:
        return lines + ["No probe data in the window for the settled run.", ""]
    lines += ["| metric | value | target | result |", "|---|---|---|---|"]
    lines += [f"| {mm} | {v} | {tg} | {pf(ok)} |" for mm, v, tg, ok in m2["res"]]
    lines.append("")
    return lines


# ---------------------------------------------------------------------------------------------
def front_errors(T, Z, ref_T, ref_Z):
    """Relative error of the simulated Z(T) at reference points 0 < T <= T_MAX inside the run."""
    sel = (ref_T > 0) & (ref_T <= DAMBREAK_T_MAX + 1e-12)
    rT, rZ = ref_T[sel], ref_Z[sel]
    ok = np.isfinite(Z)
    T, Z = T[ok], Z[ok]
    cover = (rT >= T.min()) & (rT <= T.max()) if T.size else np.zeros_like(rT, bool)
    zs = np.interp(rT[cover], T, Z) if cover.any() else np.zeros(0)
    rel = np.abs(zs - rZ[cover]) / rZ[cover]
    return rel, int(cover.sum()), int(sel.sum())


def read_reference(path):
    src, T, Z = [], [], []
    with open(path) as f:
        for line in f:
            line = line.strip()
            if not line or line.startswith("#") or line.startswith("source,"):
                continue
            a, b, c = line.split(",")
            src.append(a)
            T.append(float(b))
            Z.append(float(c))
    src = np.array(src)
    return {s: (np.array(T)[src == s], np.array(Z)[src == s]) for s in dict.fromkeys(src)}


REF_LABELS = {"martin_moyce": "Martin & Moyce (1952), experiment",
              "koshizuka_oka": "Koshizuka & Oka (1996), MPS"}


def validate_dambreak(r, figdir):
    cfg = SETTINGS[r.mode]["dambreak"]
    end = r.args.end_time if r.args.end_time else cfg["end"]
    refs = read_reference(os.path.join(ROOT, "examples", "data", "dambreak_front.csv"))
    lines = ["## Dam break: surge front", "",
             f"Collapsing water column L = {DAMBREAK_L} m wide, 2L high (examples/dambreak.yaml). "
             "T = t sqrt(2 g / L), Z = x_front / L; the simulated Z(T) is interpolated linearly "
             f"at each reference T with 0 < T <= {DAMBREAK_T_MAX:g}. Reference data: "
             "examples/data/dambreak_front.csv.", ""]
    case_file = os.path.join(ROOT, "examples/dambreak.yaml")
    runs = []

    def do_run(sp):
        name = "dambreak" if sp == 0.00365 else f"dambreak_dx{sp:g}"
        sets = {} if sp == 0.00365 else {"spacing": sp}
        outdir, s, cmd = r.run(name, "examples/dambreak.yaml", end, sets)
        run_lines = run_info_lines(f"spacing {sp} m", outdir, s, cmd)
        if s is not None and os.path.exists(os.path.join(outdir, "probes.csv")):
            g = float(hywave_io.read_case_value(outdir, "gravity", 9.81))
            pr = hywave_io.read_probes(outdir)
            runs.append((sp, outdir, s, pr["t"] * np.sqrt(2 * g / DAMBREAK_L),
                         pr["front"] / DAMBREAK_L))
        return s, run_lines

    info = []
    primary_summary = None
    for sp in cfg["spacings"]:
        s, run_lines = do_run(sp)
        info += run_lines
        if sp == cfg["primary"]:
            primary_summary = s
    for sp in cfg["optional"]:
        if r.args.end_time:
            continue
        est = r.check_estimate(case_file, end, {"spacing": sp})
        # `hywave check` times a few early steps; the step shrinks later in the run. Scale its
        # estimate by what the primary run actually took against its own estimate.
        ratio = None
        if primary_summary and primary_summary.get("wall_time_s") and primary_summary.get("t_end"):
            est_p = r.check_estimate(case_file, end, {"spacing": cfg["primary"]})
            if est_p:
                ratio = primary_summary["wall_time_s"] / (est_p * primary_summary["t_end"] / end)
        scaled = est * max(1.0, ratio) if (est is not None and ratio) else est
        note = (f"`hywave check` estimates {fmt_s(est)}"
                + (f", scaled by {max(1.0, ratio):.2f} (actual/estimated wall time of the spacing "
                   f"{cfg['primary']:g} m run: {ratio:.2f}, at least 1) = {fmt_s(scaled)}"
                   if ratio else ""))
        if scaled is not None and scaled <= FINE_RUN_BUDGET_S:
            lines += [f"Spacing {sp} m included: {note} (limit {fmt_s(FINE_RUN_BUDGET_S)}).", ""]
            s, run_lines = do_run(sp)
            info += run_lines
        else:
            lines += [f"Spacing {sp} m **left out**: {note}, over the "
                      f"{fmt_s(FINE_RUN_BUDGET_S)} limit.", ""]
    lines += info

    if not runs:
        return lines + ["No front data: metrics not computed.", ""]

    lines += ["| spacing [m] | reference | points compared | max rel. error | mean rel. error | "
              f"max < {100 * DAMBREAK_REL_TOL:g} % | mean < {100 * DAMBREAK_REL_TOL:g} % |",
              "|---:|---|---:|---:|---:|---|---|"]
    primary = cfg["primary"]
    for sp, outdir, s, T, Z in runs:
        for key, (rT, rZ) in refs.items():
            rel, n, ntot = front_errors(T, Z, rT, rZ)
            if n == 0:
                lines.append(f"| {sp:g} | {REF_LABELS.get(key, key)} | 0 of {ntot} | - | - | - | - |")
                continue
            mx, mn = float(rel.max()), float(rel.mean())
            tag = "" if sp == primary else " (study)"
            lines.append(f"| {sp:g}{tag} | {REF_LABELS.get(key, key)} | {n} of {ntot} | "
                         f"{100 * mx:.2f} % | {100 * mn:.2f} % | **{pf(mx < DAMBREAK_REL_TOL)}** | "
                         f"**{pf(mn < DAMBREAK_REL_TOL)}** |")
    lines += ["", f"The targets apply to the primary resolution (spacing {primary:g} m); the "
              "other rows are the resolution study. A reference point beyond the simulated time "
              "is not compared (\"points compared\").", ""]

    # Information only (not a target): how much of the difference is a delay of the release.
    # Published computations of this case commonly run ahead of Martin & Moyce's front, which is
    # attributed to the finite time their column took to be released; the best delay dT of the
    # simulated curve, Z_sim(T - dT), shows whether shape and speed agree once that is allowed.
    prim = [x for x in runs if x[0] == primary]
    if prim:
        _, _, _, T, Z = prim[0]
        lines += ["Information, not a target: the simulated curve delayed by the dT that "
                  "minimises the mean relative error, Z_sim(T - dT), against each reference "
                  f"(spacing {primary:g} m):", "",
                  "| reference | best dT | t equivalent [ms] | max rel. error | mean rel. error |",
                  "|---|---:|---:|---:|---:|"]
        g = float(hywave_io.read_case_value(prim[0][1], "gravity", 9.81))
        for key, (rT, rZ) in refs.items():
            best = None
            for dT in np.arange(0.0, 0.801, 0.01):
                # the column stays at rest during the delay
                rel, n, _ = front_errors(np.concatenate([[0.0], T + dT]),
                                         np.concatenate([[Z[0]], Z]), rT, rZ)
                if n and (best is None or rel.mean() < best[1]):
                    best = (dT, float(rel.mean()), float(rel.max()))
            if best:
                lines.append(f"| {REF_LABELS.get(key, key)} | {best[0]:.2f} | "
                             f"{1e3 * best[0] / np.sqrt(2 * g / DAMBREAK_L):.0f} | "
                             f"{100 * best[2]:.2f} % | {100 * best[1]:.2f} % |")
        lines.append("")

    # Z(T) figure.
    fig, ax = plt.subplots(figsize=(7, 5))
    for i, (sp, outdir, s, T, Z) in enumerate(runs):
        ax.plot(T, Z, "-", color=f"C{i}", lw=1.5, label=f"hywave, spacing {sp:g} m "
                f"(L/{DAMBREAK_L / sp:.0f})")
    marks = {"martin_moyce": ("ks", "none"), "koshizuka_oka": ("k^", "k")}
    for key, (rT, rZ) in refs.items():
        m, fc = marks.get(key, ("kx", "k"))
        ax.plot(rT, rZ, m, mfc=fc, ms=6, label=REF_LABELS.get(key, key))
    ax.axvline(DAMBREAK_T_MAX, color="0.6", ls=":", lw=1)
    ax.set_xlabel("T = t sqrt(2g/L)")
    ax.set_ylabel("Z = x_front / L")
    ax.set_xlim(0, max(3.5, max(float(np.nanmax(T)) for _, _, _, T, _ in runs)))
    ax.set_title("Dam break: surge front position")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    lines += save_figure(fig, figdir, "dambreak_front.png", "dam-break front")

    # Snapshot at t = 0.2 s (nearest frame) of the primary run, else the finest one available.
    pick = [x for x in runs if x[0] == primary] or runs[-1:]
    sp, outdir = pick[0][0], pick[0][1]
    fn = os.path.join(figdir, "dambreak_snapshot.png")
    try:
        fr = render.render(outdir, fn, time=0.2, field="pressure",
                           window=[-0.01, 4 * DAMBREAK_L + 0.01, -0.01, 2 * DAMBREAK_L + 0.02])
        lines += [f"Snapshot of the pressure field, spacing {sp:g} m, frame at t = {fr.time:.3f} s "
                  "(the frame nearest 0.2 s; dummy particles grey), drawn by scripts/render.py:", "",
                  f"![dam-break snapshot](figures/{os.path.basename(fn)})", ""]
    except (OSError, ValueError) as e:
        lines += [f"Snapshot not drawn: {e}", ""]
    return lines


# ---------------------------------------------------------------------------------------------
def validate_bem(r):
    tool = os.path.join(r.build, "tools", "bem_convergence")
    lines = ["## BEM convergence (lower region)", "",
             f"Output of `{os.path.relpath(tool, ROOT)}` (default arguments):", ""]
    if not os.path.exists(tool):
        r.failures.append(("bem", f"{tool} not found"))
        return lines + [f"**Not run**: {os.path.relpath(tool, ROOT)} not found.", ""]
    print(f"[validate] bem: {os.path.relpath(tool, ROOT)}", flush=True)
    p = subprocess.run([tool], capture_output=True, text=True, env=r.env)
    if p.returncode != 0:
        r.failures.append(("bem", f"bem_convergence exited {p.returncode}"))
        lines += [f"**bem_convergence exited {p.returncode}**", "", "```", p.stderr.strip(), "```", ""]
    lines += [p.stdout.strip(), ""]
    return lines


# ---------------------------------------------------------------------------------------------
# ---------------------------------------------------------------------------------------------
# Wave channel: wavelength against linear theory, wave-height decay, hybrid against pure MPS.

TABLE1 = [  # (case file, paper's linear solution [m], paper's hybrid result [m])
    ("examples/channel_T1.0_h0.15.yaml", 1.09, 1.08),
    ("examples/channel_T1.0_h0.5.yaml", 1.51, 1.49),
    ("examples/channel_T0.7_h0.5.yaml", 0.76, 0.77),
]
SWEEP = [  # other periods and depths in the range of the issue: (T, h, d)
    (0.6, 0.3, 0.1), (0.8, 0.6, 0.15), (1.2, 0.8, 0.2), (1.4, 0.5, 0.2),
]


def channel_run_name(case_file, sets):
    base = os.path.splitext(os.path.basename(case_file))[0]
    tag = "".join(f"_{k.split('.')[-1]}{v}" for k, v in sorted(sets.items()))
    return base + tag


def validate_sloshing(r, figdir):
    cfg = SETTINGS[r.mode]["sloshing"]
    case_file = "examples/sloshing.yaml"
    lines = ["## Sloshing: a standing wave's period (hybrid and pure MPS)", "",
             "The second mode of a closed tank 1 m long and 0.5 m deep (`examples/sloshing.yaml`), "
             "started from the surface a cos(2 pi x / 1 m), a = 0.02 m, at rest. Its period checks "
             "the dispersion relation of the whole coupled model without a wave maker or "
             "reflections: the mode's amplitude is taken from the gauge array each 0.01 s and the "
             "best-fitting single frequency gives the period (`scripts/waves.py --standing`). "
             "Linear theory: 0.8018 s. Hybrid runs put the interface at d = 0.15 m.", ""]
    jobs = []
    for l0 in cfg["spacings"]:
        for label, sets in (("hybrid, implicit coupling", {}),
                            ("hybrid, explicit coupling (paper)", {"interface.coupling": "explicit"}),
                            ("pure MPS", {"hybrid": "false"})):
            if l0 < 0.01 and label.startswith("pure"):
                continue
            sets = dict(sets, spacing=l0)
            jobs.append((label, l0, channel_run_name(case_file, sets), sets))
    results = run_jobs(r, jobs, lambda j: (j[2], case_file, cfg["end"], j[3]))
    lines += ["| model | l0 [m] | particles | period [s] | error | result | mode amplitude at the end "
              "[mm] | wall time |", "|---|---:|---:|---:|---:|---|---:|---:|"]
    plots = []
    for (label, l0, name, sets), (outdir, summ, cmd) in results:
        msg = run_failure(summ)
        if msg is not None:
            lines.append(f"| {label} | {l0} | - | - | - | FAIL (run: {msg}) | - | - |")
            continue
        res = waves.standing_wave_run(outdir)
        ok = abs(res["period_error"]) <= SLOSH_PERIOD_TOL
        amp_end = float(np.max(np.abs(res["mode_amplitude"][res["t"] > res["t"][-1] - 0.8])))
        lines.append(f"| {label} | {l0} | {summ['n_particles']['total']} | {res['period']:.4f} | "
                     f"{100 * res['period_error']:+.2f}% | {pf(ok)} (< {100 * SLOSH_PERIOD_TOL:.0f}%) "
                     f"| {1e3 * amp_end:.1f} | {fmt_s(summ['wall_time_s'])} |")
        plots.append((f"{label}, l0 = {l0} m", res))
    lines += commands_lines(results)
    try:
        fig, ax = plt.subplots(figsize=(8, 3.5))
        for lab, res in plots:
            ax.plot(res["t"], 1e3 * res["mode_amplitude"], lw=1, label=lab)
        t = np.linspace(0, cfg["end"], 800)
        T = plots[0][1]["period_theory"] if plots else 0.8018
        ax.plot(t, 20 * np.cos(2 * np.pi * t / T), "k--", lw=0.8, label="linear theory")
        ax.set_xlabel("t [s]")
        ax.set_ylabel("mode-2 amplitude [mm]")
        ax.legend(fontsize=7)
        ax.set_title("Sloshing, mode 2, 1 m x 0.5 m tank")
        lines += save_figure(fig, figdir, "sloshing.png", "sloshing", dpi=110)
    except Exception as e:  # noqa: BLE001
        lines += [f"(plot failed: {e})", ""]
    return lines


def validate_channel(r, figdir):
    cfg = SETTINGS[r.mode]["channel"]
    lines = ["## Wave channel (hybrid MPS-BEM)", "",
             "Regular waves from the plunger wave maker in a 2D channel (seed paper, Fig. 4, "
             "Table 1). The wavelength is measured from the gauge array: each gauge's record is "
             "fitted with a sinusoid of the wave maker's period over a window after the steady "
             "wave train has arrived and before the far wall's reflection returns (group "
             "velocity of linear theory); the phase's slope along x gives k (scripts/waves.py).",
             ""]
    jobs = []
    for case_file, _, _ in TABLE1:
        sets = {"spacing": cfg["spacing"]}
        jobs.append((channel_run_name(case_file, {}), case_file, cfg["end"], sets))
    for case_file, sp, end in cfg.get("fine", []):
        sets = {"spacing": sp}
        jobs.append((channel_run_name(case_file, sets), case_file, end, sets))
    for case_file, amp, sp, end in cfg.get("small", []):
        sets = {"spacing": sp, "wavemaker.amplitude": amp}
        tag = {"wavemaker.amplitude": amp} if sp == cfg["spacing"] else sets
        jobs.append((channel_run_name(case_file, tag), case_file, end, sets))
    sweep = [] if r.args.no_sweep else SWEEP
    if r.args.no_sweep:
        lines += ["The period/depth sweep (T, h, d) = " + ", ".join(str(x) for x in SWEEP) +
                  " was **not run** for this report (`--no-sweep`).", ""]
    for T, h, d in sweep:
        L = waves.dispersion(T, h)["wavelength"]
        length = max(5.0, round(4.0 * L, 1))
        sets = {"spacing": cfg["spacing"], "wavemaker.period": T, "geometry.channel.depth": h,
                "interface.depth": d, "geometry.channel.length": length,
                "gauges.to": round(length - 0.1, 2)}
        if d - 0.055 < 0.08:  # keep the wedge's lowest point (draft + 2.5 cm) 3 cm above z = -d
            sets["wavemaker.draft"] = round(d - 0.055, 3)
        est = r.check_estimate(os.path.join(ROOT, "examples/channel_T1.0_h0.5.yaml"),
                               cfg["sweep_end"], sets)
        if est is not None and est > SWEEP_RUN_BUDGET_S:
            lines += [f"Sweep case (T, h, d) = ({T}, {h}, {d}) **left out**: `hywave check` "
                      f"estimates {fmt_s(est)} for it (tank {length:g} m), over the "
                      f"{fmt_s(SWEEP_RUN_BUDGET_S)} limit per sweep run.", ""]
            continue
        jobs.append((f"sweep_T{T}_h{h}_d{d}", "examples/channel_T1.0_h0.5.yaml", cfg["sweep_end"],
                     sets))
    if cfg["pure_mps"]:
        jobs.append(("channel_T1.0_h0.5_pure_mps", "examples/channel_T1.0_h0.5.yaml", cfg["end"],
                     {"spacing": cfg["spacing"], "hybrid": "false"}))
    results = run_jobs(r, jobs, lambda j: j)

    analysed = {}
    for (name, case_file, end, sets), (outdir, s, cmd) in results:
        res = None
        if s is not None and os.path.exists(os.path.join(outdir, "probes.csv")):
            try:
                res = waves.analyse_run(outdir)
            except Exception as e:  # noqa: BLE001 - reported in the table
                res = {"error": str(e)}
        analysed[name] = (outdir, s, res, cmd)
    lines += ["| run | T [s] | h [m] | d [m] | hybrid | l0 [m] | particles | L theory [m] | "
              "L measured [m] | error | result | mean H [mm] | error vs 3rd-order Stokes | "
              "height decay per wavelength | wall time |",
              "|---|---:|---:|---:|---|---:|---:|---:|---:|---:|---|---:|---:|---:|---:|"]
    for name, (outdir, s, res, cmd) in analysed.items():
        case = {}
        try:
            import yaml
            with open(os.path.join(outdir, "case.yaml")) as f:
                case = yaml.safe_load(f)
        except (OSError, ImportError):
            pass
        T = case.get("wavemaker", {}).get("period", float("nan"))
        h = case.get("geometry", {}).get("channel", {}).get("depth", float("nan"))
        hyb = case.get("hybrid", False)
        d = case.get("interface", {}).get("depth", float("nan")) if hyb else h
        l0 = float(case.get("spacing", float("nan")))
        npart = s["n_particles"]["total"] if s else "-"
        wall = fmt_s(s["wall_time_s"]) if s else "-"
        if res and "wavelength" in res:
            err = res["wavelength_error"]
            ok = abs(err) < WAVELENGTH_REL_TOL
            decay = res.get("height_decay_per_wavelength", float("nan"))
            e3 = res.get("wavelength_error_stokes3", float("nan"))
            lines.append(f"| {name} | {T:g} | {h:g} | {d:g} | {hyb} | {l0:g} | {npart} | "
                         f"{res['theory']['wavelength']:.4f} | {res['wavelength']:.4f} | "
                         f"{100 * err:+.2f} % | **{pf(ok)}** | "
                         f"{1e3 * res.get('mean_height', float('nan')):.1f} | {100 * e3:+.2f} % | "
                         f"{100 * decay:.2f} % | {wall} |")
        else:
            why = (res or {}).get("error", "no clean gauge window" if s else "run failed")
            status = s.get("status") if s else "no summary"
            lines.append(f"| {name} | {T} | {h} | {d} | {hyb} | {l0:g} | {npart} | - | - | - | "
                         f"**FAIL** ({status}; {why}) | - | - | - | {wall} |")
    lines += ["", f"Target: wavelength within {100 * WAVELENGTH_REL_TOL:g} % of linear theory. "
              "Mean H: the wave height averaged over the analysed gauges. The waves of a 2.5 cm "
              "plunger are steep enough for their nonlinearity to lengthen them measurably, so the "
              "table also gives the error against third-order Stokes theory at the mean measured "
              "height (scripts/waves.py, stokes3_wavelength): information on how much of the "
              "difference is physics rather than discretisation, not a target. "
              "Height decay: 1 - H(x + L)/H(x) from a fit of log H along the analysed gauges.", ""]

    # Paper comparison (Table 1).
    lines += ["Seed paper's Table 1 for comparison:", "",
              "| case | paper: linear | paper: hybrid | hywave |", "|---|---:|---:|---:|"]
    for case_file, lin, hyb in TABLE1:
        name = channel_run_name(case_file, {})
        res = analysed.get(name, (None, None, None, None))[2]
        got = f"{res['wavelength']:.3f} m" if res and "wavelength" in res else "-"
        lines.append(f"| {os.path.basename(case_file)} | {lin} m | {hyb} m | {got} |")
    lines.append("")

    # Hybrid vs pure MPS.
    hyb = analysed.get("channel_T1.0_h0.5")
    pure = analysed.get("channel_T1.0_h0.5_pure_mps")
    if hyb and pure and hyb[1] and pure[1]:
        hs, ps = hyb[1], pure[1]
        lines += ["Hybrid against pure MPS on the same tank (T = 1.0 s, h = 0.5 m), same spacing "
                  "and simulated time:", "",
                  "| | particles | steps | wall time | us per particle-step |", "|---|---:|---:|---:|---:|",
                  f"| hybrid (d = 0.15 m) | {hs['n_particles']['total']} | {hs['n_steps']} | "
                  f"{fmt_s(hs['wall_time_s'])} | {hs['us_per_particle_step']:.2f} |",
                  f"| pure MPS | {ps['n_particles']['total']} | {ps['n_steps']} | "
                  f"{fmt_s(ps['wall_time_s'])} | {ps['us_per_particle_step']:.2f} |", "",
                  f"Wall-time ratio pure/hybrid: **{ps['wall_time_s'] / hs['wall_time_s']:.2f}** "
                  f"(paper: 69 h 50 min / 11 h 40 min = 6.0, with 101,234 and 31,204 particles).", ""]
        for label, (od, s, res, _) in (("hybrid", hyb), ("pure MPS", pure)):
            if res and res.get("gauges"):
                g = {round(x["x"], 2): x["height"] for x in res["gauges"]}
                pairs = ", ".join(f"H({x:g} m) = {1e3 * v:.1f} mm" for x, v in sorted(g.items())
                                  if abs(x * 2 - round(x * 2)) < 1e-9)
                lines.append(f"- wave heights, {label}: {pairs}")
        lines.append("")

    # Figures: gauge records and interface potential of the T = 1.0 s hybrid run.
    if hyb and hyb[1]:
        od = hyb[0]
        pr = hywave_io.read_probes(od)
        fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(10, 7))
        for x in (1.0, 2.0, 3.0, 4.0):
            key = f"eta_{int(round(1000 * x))}"
            if key in pr:
                ax1.plot(pr["t"], 1e3 * pr[key], lw=0.8, label=f"x = {x:g} m")
        ax1.set_xlabel("t [s]")
        ax1.set_ylabel("elevation [mm]")
        ax1.set_title("Gauge records, hybrid channel T = 1.0 s, h = 0.5 m")
        ax1.legend(fontsize=8)
        ax1.grid(alpha=0.3)
        ip = os.path.join(od, "interface.csv")
        if os.path.exists(ip):
            d = np.genfromtxt(ip, delimiter=",", names=True)
            times = np.unique(d["t"])
            for tq in (4.0, 6.0, 8.0):
                if times.size and times.max() >= tq:
                    t0 = times[np.argmin(abs(times - tq))]
                    m = d["t"] == t0
                    ax2.plot(d["x"][m], d["phi"][m] - d["phi"][m].mean(), lw=1, label=f"t = {t0:.1f} s")
        ax2.set_xlabel("x [m]")
        ax2.set_ylabel("phi - mean [m^2/s]")
        ax2.set_title("Velocity potential along the interface (cf. the paper's Fig. 7)")
        ax2.legend(fontsize=8)
        ax2.grid(alpha=0.3)
        lines += save_figure(fig, figdir, "channel.png", "channel", dpi=110)
    return lines


def validate_floating(r, figdir):
    """Issue 4: equilibrium, fixed-box force, heave and roll decay against linear theory, and the
    paper's green-water case in hybrid and pure MPS."""
    cfg = SETTINGS[r.mode]["floating"]
    l0 = cfg["spacing"]
    heave_case, roll_case = "examples/floating_heave_decay.yaml", "examples/floating_roll_decay.yaml"
    green_case = "examples/floating_greenwater.yaml"
    B, H, rho_b, x_g = 0.3, 0.15, 500.0, 2.0  # the box of the decay examples
    draft = H * rho_b / 1000.0
    # A pressure probe beside the body at the depth of its bottom gives the level that the
    # fluid's own hydrostatic pressure implies there (the MPS level sits a fraction of l0 off the
    # particles' nominal z = 0).
    side_probe = f"[{{name: p_side, kind: pressure, x: 1.0, z: {-draft}}}]"
    at_rest = {"spacing": l0, "bodies.0.initial.offset": "[0,0]", "probes": side_probe}
    fixed = {"spacing": l0, "bodies.0.initial.offset": "[0,0]",
             "bodies.0.motion": "{sway: fixed, heave: fixed, roll: fixed}",
             "time.settle": 1.5, "time.settle_damping": 0.15, "probes": side_probe}
    jobs = [("equilibrium", heave_case, cfg["eq_end"], at_rest),
            ("fixed", heave_case, cfg["eq_end"], fixed),
            ("heave", heave_case, cfg["decay_end"], {"spacing": l0}),
            ("roll", roll_case, cfg["decay_end"], {"spacing": l0}),
            ("green_hybrid", green_case, cfg["green_end"], {"spacing": cfg["green_spacing"]}),
            ("green_pure", green_case, cfg["green_end"],
             {"spacing": cfg["green_spacing"], "hybrid": "false"})]
    with ThreadPoolExecutor(max_workers=max(1, r.args.jobs)) as pool:
        res = dict(pool.map(lambda j: (j[0], r.run(f"floating_{j[0]}", j[1], j[2], j[3])), jobs))
    lines = ["## Floating bodies", "",
             "Rigid hulls of wall particles (`src/hywave/bodies/rigid_body.hpp`): loads from the "
             "pressure on the hull, Newton-Euler motion with the discrete added mass stabilising "
             "the coupling. The box of `examples/floating_heave_decay.yaml`: 0.3 m wide, 0.15 m "
             "high, density 500 kg/m^3, in the middle of a 4 m hybrid channel (h = 0.5 m, "
             f"interface at z = -0.15 m), l0 = {l0} m (60 x 30 particles for the box at 0.005 m). "
             "Linear theory from `build/tools/hywave_radiation`, the project's frequency-domain "
             "radiation BEM (`src/hywave/bem/radiation.hpp`, verified by energy balance, "
             "reciprocity and convergence in tests/verification/test_radiation.cpp).", ""]

    def ok_run(name):
        outdir, summ, cmd = res[name]
        if summ is None or summ.get("status") != "completed":
            lines.append(f"- {name}: **run failed**: {summ.get('message') if summ else 'no summary'}")
            lines.append("")
            return None
        return outdir

    rows = ["| check | measured | target | result |", "|---|---|---|---|"]
    # Equilibrium: the box at rest at half its height, released: where does it float?
    d = ok_run("equilibrium")
    if d:
        b = bodies.read_bodies(d)["box"]
        pr = hywave_io.read_probes(d)
        m = b["t"] >= 1.0
        draft_meas = draft - np.mean(b["z"][m])
        err = draft_meas / draft - 1
        eta_p = float(np.mean(pr["p_side"][pr["t"] >= 1.0])) / 9810.0 - draft
        err_local = (draft_meas + eta_p) / draft - 1
        drift = abs(np.mean(b["x"][m]) - x_g)
        roll = float(np.max(np.abs(b["theta"])))
        rows.append(f"| equilibrium draft of the rho/2 box below the nominal level z = 0 (mean over "
                    f"t >= 1 s) | {1e3 * draft_meas:.2f} mm ({100 * err:+.2f} % of H/2 = "
                    f"{1e3 * draft:.1f} mm) | within {100 * FLOAT_DRAFT_TOL:.0f} % | "
                    f"{pf(abs(err) <= FLOAT_DRAFT_TOL)} |")
        # The visible free surface away from the body: the top of the highest fluid particle
        # (centre + l0/2) in each 1 cm column 0.3-1.6 m and 2.4-3.7 m, in every frame from 1 s.
        drafts = []
        for tt, path in hywave_io.read_pvd(d):
            if tt < 1.0:
                continue
            fr = hywave_io.read_vtu(path)
            fl = fr["kind"].astype(int) == 0
            tops = []
            for xc in np.concatenate([np.arange(0.3, 1.6, 0.01), np.arange(2.4, 3.7, 0.01)]):
                m = fl & (np.abs(fr.x - xc) < l0)
                if m.any():
                    tops.append(fr.z[m].max() + 0.5 * l0)
            drafts.append(np.mean(tops) - (np.interp(tt, b["t"], b["z"]) - H / 2))
        if drafts:
            dv = float(np.mean(drafts))
            ev = dv / draft - 1
            rows.append(f"| the same draft below the visible free surface away from the box (top of the "
                        f"fluid particles, {len(drafts)} frames from t = 1 s) | {1e3 * dv:.2f} mm "
                        f"({100 * ev:+.2f} %) | within {100 * FLOAT_DRAFT_TOL:.0f} % | "
                        f"{pf(abs(ev) <= FLOAT_DRAFT_TOL)} |")
        rows.append(f"| the same draft below the level of the fluid's hydrostatic pressure beside "
                    f"it ({1e3 * eta_p:+.2f} mm) | {1e3 * (draft_meas + eta_p):.2f} mm "
                    f"({100 * err_local:+.2f} %) | within {100 * FLOAT_DRAFT_TOL:.0f} % | "
                    f"{pf(abs(err_local) <= FLOAT_DRAFT_TOL)} |")
        rows.append(f"| mean sway drift / largest roll | {1e3 * drift:.2f} mm / "
                    f"{np.degrees(roll):.2f} deg | < 2 l0 / < 3 deg | "
                    f"{pf(drift < 2 * l0 and np.degrees(roll) < 3)} |")
    d = ok_run("fixed")
    if d:
        b = bodies.read_bodies(d)["box"]
        pr = hywave_io.read_probes(d)
        m = b["t"] >= 0.5
        fz = float(np.mean(b["fz"][m]))
        nominal = 1000.0 * 9.81 * B * draft
        # The level the fluid's own pressure implies beside the body, at the depth of its bottom.
        eta_p = float(np.mean(pr["p_side"][pr["t"] >= 0.5])) / 9810.0 - draft
        local = 1000.0 * 9.81 * B * (draft + eta_p)
        err = fz / local - 1
        rows.append(f"| fixed box: vertical force / weight of displaced water (level from the "
                    f"fluid's pressure beside it, {1e3 * eta_p:+.2f} mm) | {fz:.2f} / {local:.2f} N/m "
                    f"({100 * err:+.2f} %) | within {100 * FLOAT_FORCE_TOL:.0f} % | "
                    f"{pf(abs(err) <= FLOAT_FORCE_TOL)} |")
        rows.append(f"| fixed box: vertical force / nominal rho g B D (calm level z = 0) | {fz:.2f} / "
                    f"{nominal:.2f} N/m ({100 * (fz / nominal - 1):+.2f} %) | (information: the "
                    f"MPS hydrostatic level bias) | - |")
    decay_fig = []
    for name, dof, col in (("heave", "heave", "z"), ("roll", "roll", "theta")):
        d = ok_run(name)
        if not d:
            continue
        th = bodies.theory(d, os.path.relpath(r.build, ROOT))
        b = bodies.read_bodies(d)["box"]
        f = bodies.decay_fit(b["t"], b[col])
        tn, zt = th["natural"][dof]["period"], th["natural"][dof]["damping_ratio"]
        if f is None:
            rows.append(f"| {dof} decay | no decay found | - | FAIL |")
            continue
        e = f["period_natural"] / tn - 1
        target = f"within {100 * FLOAT_PERIOD_TOL:.0f} %" if dof == "heave" else "compared"
        ok = pf(abs(e) <= FLOAT_PERIOD_TOL) if dof == "heave" else "-"
        rows.append(f"| {dof} natural period (damped-cosine fit, t = {f['t_fit'][0]:.2f}-"
                    f"{f['t_fit'][1]:.2f} s) | {f['period_natural']:.4f} s vs theory {tn:.4f} s "
                    f"({100 * e:+.2f} %) | {target} | {ok} |")
        rows.append(f"| {dof} damping ratio | {f['zeta']:.3f} vs linear radiation damping "
                    f"{zt:.3f} | compared | - |")
        decay_fig.append((dof, col, b, f, th["natural"][dof]))
    lines += rows + [""]
    lines += ["Commands:", ""] + [f"- {k}: `{' '.join(v[2])}`" for k, v in res.items()] + [""]
    if decay_fig:
        fig, axes = plt.subplots(len(decay_fig), 1, figsize=(8, 3 * len(decay_fig)))
        axes = np.atleast_1d(axes)
        for ax, (dof, col, b, f, nat) in zip(axes, decay_fig):
            scale, unit = (1e3, "mm") if col == "z" else (np.degrees(1), "deg")
            ax.plot(b["t"], scale * b[col], lw=1, label="hywave")
            # Linear theory from the same start: damped cosine with theory's period and damping.
            wn, zeta = 2 * np.pi / nat["period"], nat["damping_ratio"]
            wd = wn * np.sqrt(1 - zeta ** 2)
            tt = b["t"]
            q0 = b[col][0] - f["equilibrium"]
            lin = f["equilibrium"] + q0 * np.exp(-zeta * wn * tt) * (
                np.cos(wd * tt) + zeta * wn / wd * np.sin(wd * tt))
            ax.plot(tt, scale * lin, "k--", lw=0.8, label="linear theory (radiation BEM)")
            ax.plot(f["t"], scale * f["fit"], "r:", lw=0.8, label="damped-cosine fit")
            ax.set_ylabel(f"{dof} [{unit}]")
            ax.legend(fontsize=7)
            ax.grid(alpha=0.3)
        axes[-1].set_xlabel("t [s]")
        axes[0].set_title(f"Free decay of the 0.3 m x 0.15 m box, l0 = {l0} m")
        lines += save_figure(fig, figdir, "floating_decay.png", "heave and roll decay")
    # The paper's case: motions (Fig. 11) and close-ups (Fig. 10).
    lines += ["### Green water on a moored hull (the seed paper's Figs. 9-11)", "",
              "`examples/floating_greenwater.yaml`: the T = 1.0 s plunger channel with a 0.4 m x "
              "0.1 m hull of freeboard 10 mm (density 900 kg/m^3) in its middle, two horizontal springs, l0 = "
              f"{cfg['green_spacing']} m, {cfg['green_end']:g} s, hybrid and pure MPS.", "",
              "| model | particles | wall time | max sway [mm] | heave range [mm] | max roll [deg] "
              "| max water on deck [kg/m] |", "|---|---:|---:|---:|---:|---:|---:|"]
    greens = []
    for name, label in (("green_hybrid", "hybrid"), ("green_pure", "pure MPS")):
        d = ok_run(name)
        if not d:
            continue
        summ = res[name][1]
        b = bodies.read_bodies(d)["hull"]
        greens.append((label, d, b))
        lines.append(f"| {label} | {summ['n_particles']['total']} | {fmt_s(summ['wall_time_s'])} | "
                     f"{1e3 * np.max(np.abs(b['x'] - b['x'][0])):.1f} | "
                     f"{1e3 * (np.max(b['z']) - np.min(b['z'])):.1f} | "
                     f"{np.degrees(np.max(np.abs(b['theta']))):.2f} | {np.max(b['deck_water']):.2f} |")
    lines.append("")
    if greens:
        fig, axes = plt.subplots(4, 1, figsize=(8, 8), sharex=True)
        for label, d, b in greens:
            axes[0].plot(b["t"], 1e3 * (b["x"] - b["x"][0]), lw=1, label=label)
            axes[1].plot(b["t"], 1e3 * (b["z"] - b["z"][0]), lw=1, label=label)
            axes[2].plot(b["t"], np.degrees(b["theta"]), lw=1, label=label)
            axes[3].plot(b["t"], b["deck_water"], lw=1, label=label)
        for ax, lab in zip(axes, ["sway [mm]", "heave [mm]", "roll [deg]", "water on deck [kg/m]"]):
            ax.set_ylabel(lab)
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7)
        axes[-1].set_xlabel("t [s]")
        axes[0].set_title("Moored hull in T = 1.0 s waves (cf. the seed paper's Fig. 11)")
        lines += save_figure(fig, figdir, "floating_greenwater_motions.png", "hull motions")
        # Close-ups (cf. Fig. 10): the first shipping of water and the most water on deck in
        # each model.
        shots = []
        for label, d, b in greens:
            tag = label.split()[0].lower()
            first = np.nonzero(b["deck_water"] > 0.5)[0]
            if len(first) and label == greens[0][0]:
                shots.append((d, float(b["t"][first[0]]), f"{label}: water first ships onto the deck",
                              f"floating_greenwater_first_{tag}.png"))
            k = int(np.argmax(b["deck_water"]))
            shots.append((d, float(b["t"][k]), f"{label}: most water on deck",
                          f"floating_greenwater_deck_{tag}.png"))
        for d, tt, what, nm in shots:
            try:
                render.render(d, os.path.join(figdir, nm), time=tt, field="velocity",
                              window=[1.9, 3.1, -0.2, 0.15], title=f"{what}, t = {tt:.2f} s")
                lines += [f"![{what}](figures/{nm})", ""]
            except Exception as e:  # noqa: BLE001
                lines += [f"(snapshot failed: {e})", ""]
    return lines


def validate_wavemakers(r, figdir):
    """Issue 6: a 60-period piston run with the absorber; is its height steady?"""
    cfg = SETTINGS[r.mode]["wavemakers"]
    case_file = "examples/piston_longrun.yaml"
    T, depth = 1.028, 0.2
    n = cfg["periods"]
    outdir, summ, cmd = r.run("piston_longrun", case_file, round(n * T + 0.02, 3),
                              {"spacing": cfg["spacing"]})
    half = n // 2
    q = half + (n - half) // 2
    lines = ["## Wave makers: a long regular-wave run with the absorber", "",
             f"`{case_file}`: piston waves, kh = 1 (T = {T} s, h = {depth:g} m), Biesel target "
             f"height 30 mm, default absorber over the last 1.5 wavelengths of the 5 m channel, "
             f"pure MPS at l0 = {cfg['spacing']} m, {n} periods. The height of each period at a "
             "station is the incident wave's over the gauges within half a linear wavelength of "
             "it (`scripts/waves.py`, `incident_history`): per period, each gauge's harmonic "
             "amplitude, split by least squares into the incident and the reflected wave with the "
             f"complex wavenumber that `separate_array` fits over periods {half}-{n}, the incident "
             "height at the array's middle: it leaves out the reflection's standing pattern and "
             "averages the single gauges' noise (3 particles per wave height here).", ""]
    lines += run_info_lines("run", outdir, summ, cmd)
    if summ is None or summ.get("status") != "completed":
        return lines + ["**run failed**", ""]
    rows = [f"| station (gauges) | Biesel target | mean H, periods 10-{half} | mean H, {half}-{q} "
            f"| mean H, {q}-{n} | change between the last two | trend over the last {n - half} "
            "(standard error) | spread of single periods | result |",
            "|---|---:|---:|---:|---:|---:|---:|---:|---|"]
    pr = hywave_io.read_probes(outdir)
    L = waves.dispersion(T, depth)["wavelength"]
    hist = []
    # (station, judged): the first, next to the paddle, shows where the heights' changes start
    for x, judged in ((0.6, False), (1.0, True), (2.0, True)):
        cols = waves.array_gauges(pr, x - L / 2, x + L / 2, 3)
        xs = np.array([gx for gx, _ in cols])
        fit = waves.reflection_array(outdir, x - L / 2, x + L / 2, window=(half * T, n * T))
        tm, h = waves.incident_history(pr, cols, T, complex(fit["k"], fit["decay_rate"]))
        p = tm / T

        def mean(a, b):
            return float(np.mean(h[(p >= a) & (p < b)]))
        last = (p >= half) & (p < n)
        slope, se = waves.linear_trend(p[last], h[last])  # per period
        ml = float(np.mean(h[last]))
        trend, trend_se = slope * (n - half) / ml, se * (n - half) / ml
        change = mean(q, n) / mean(half, q) - 1
        ok = abs(change) <= STEADY_TOL and abs(trend) <= STEADY_TOL
        label = f"x = {0.5 * (xs.min() + xs.max()):.2f} m ({len(cols)}, {xs.min():.2f}-{xs.max():.2f} m)"
        verdict = (f"{pf(ok)} (change and trend within {100 * STEADY_TOL:.0f} %)" if judged
                   else "information (next to the paddle)")
        rows.append(f"| {label} | 30.0 mm | {1e3 * mean(10, half):.2f} mm | "
                    f"{1e3 * mean(half, q):.2f} mm | {1e3 * mean(q, n):.2f} mm | "
                    f"{100 * change:+.1f} % | {100 * trend:+.1f} % ({100 * trend_se:.1f} %) | "
                    f"{100 * np.std(h[last]) / ml:.1f} % | {verdict} |")
        hist.append((label, p, h))
    lines += ["Steadiness is judged on the means of the last two quarters and the linear trend "
              "over the last half; the trend's standard error (from the scatter of single periods "
              "about the line) says how much of it the noise can make.", ""]
    lines += rows + [""]
    # the same periods' heights from single gauges near x = 2 m, averaged over them (the measure
    # of this section before the array's)
    near = [n_ for gx, n_ in waves.gauge_columns(pr) if abs(gx - 2.0) <= 0.1 + 1e-9]
    single = [waves.height_history(pr["t"], pr[c] - np.mean(pr[c]), T) for c in near]
    tm1, h1 = single[0][0], np.mean([h for _, h in single], axis=0)
    m1 = (tm1 >= half * T) & (tm1 < n * T)
    lines += [f"For comparison, the mean of the {len(near)} single gauges within 0.1 m of x = 2 m "
              f"scatters by {100 * np.std(h1[m1]) / np.mean(h1[m1]):.1f} % from period to period "
              f"over periods {half}-{n}.", ""]
    try:
        d = waves.lagrangian_drift(outdir, half * T, n * T, (1.0, 2.5))
        lines += [f"Mean current over x = 1.0-2.5 m between the frames at {d['t0']:.2f} and "
                  f"{d['t1']:.2f} s (`waves.py --drift`: the particles' mean drift less linear "
                  f"Stokes drift, weighted as the wave feels it): {1e3 * d['eulerian_current']:+.1f} "
                  f"mm/s, on which linear theory's wavenumber is "
                  f"{100 * (d['k_current_over_linear'] - 1):+.1f} % off still water's.", ""]
    except (Exception, SystemExit) as e:  # noqa: BLE001 - reported in the text
        lines += [f"Mean current: not measured ({e}).", ""]
    fig, ax = plt.subplots(figsize=(8, 3.5))
    for label, p, h in hist:
        ax.plot(p, 1e3 * h, "o-", ms=2, lw=0.8, label=label)
    ax.axhline(30, color="k", ls="--", lw=0.8, label="Biesel target")
    ax.set_xlabel("wave-maker periods")
    ax.set_ylabel("incident wave height [mm]")
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    ax.set_title("Piston waves with the absorber: height per period")
    lines += save_figure(fig, figdir, "piston_longrun_height.png", "wave height per period")
    return lines


def damping_metrics(outdir, g=9.81, rho=1000.0):
    """Period error, amplitude decay rate and pressure noise of a sloshing run (with the
    standing-wave analysis they start from, under "standing").

    Decay: a(t) = A exp(-sigma t) cos(omega t + phi) + c fitted to the mode's amplitude (least
    squares, scipy). Pressure noise: in every particle frame from t = 0.5 s on, the fluid
    particles away from the free surface (z < -2 l0) are fitted with the smooth field
    P = c0 + c1 z + c2 cos(k x) cosh(k (z + h)) / cosh(k h) + c3 x (hydrostatic, the mode's
    linear dynamic pressure, a tilt); the RMS of the residual, over rho g a, is the noise."""
    from scipy.optimize import least_squares
    res = waves.standing_wave_run(outdir)
    t, a = res["t"], res["mode_amplitude"]
    om = 2 * math.pi / res["period"]
    fit = least_squares(lambda p: p[0] * np.exp(-p[1] * t) * np.cos(p[2] * t + p[3]) + p[4] - a,
                        [a[0], 0.05, om, 0.0, 0.0]).x
    sigma, omega = fit[1], fit[2]
    period = 2 * math.pi / omega
    length = float(hywave_io.read_case_value(outdir, "geometry.channel.length"))
    depth = float(hywave_io.read_case_value(outdir, "geometry.channel.depth"))
    mode = int(hywave_io.read_case_value(outdir, "geometry.channel.standing_wave.mode"))
    amp0 = float(hywave_io.read_case_value(outdir, "geometry.channel.standing_wave.amplitude"))
    l0 = float(hywave_io.read_case_value(outdir, "spacing"))
    k = mode * math.pi / length
    noise = []
    for tf, path in hywave_io.read_pvd(outdir):
        if tf < 0.5:
            continue
        f = hywave_io.read_vtu(path)
        sel = (f["kind"] == 0) & (f.z < -2 * l0)
        x, z, p = f.x[sel], f.z[sel], f["pressure"][sel]
        M = np.column_stack([np.ones_like(x), z, np.cos(k * x) * np.cosh(k * (z + depth)) /
                             np.cosh(k * depth), x])
        c, *_ = np.linalg.lstsq(M, p, rcond=None)
        noise.append(float(np.sqrt(np.mean((M @ c - p) ** 2))))
    return {"standing": res, "period": period, "period_theory": res["period_theory"],
            "period_error": period / res["period_theory"] - 1, "sigma": sigma,
            "loss_per_period": 1 - math.exp(-sigma * period),
            "noise": float(np.mean(noise)) / (rho * g * amp0) if noise else float("nan")}


def validate_damping(r, figdir):
    """Issue 6: which options damp the waves, measured on the sloshing tank (cheap, no wave maker,
    no reflections): decay rate of the standing wave, its period, pressure noise, cost."""
    cfg = SETTINGS[r.mode]["damping"]
    case_file = "examples/sloshing.yaml"
    lines = ["## Wave damping: the options, on a standing wave", "",
             "The mode-2 standing wave of `examples/sloshing.yaml` (1 m x 0.5 m tank, a = 20 mm, "
             f"hybrid d = 0.15 m), l0 = {cfg['spacing']} m, {cfg['end']} s, once per option "
             "(each row is the case with the `--set` overrides named). A wave in a closed tank "
             "should keep its amplitude (the viscous decay of this wave is 2 nu k^2 = 8e-5 /s), so "
             "the decay rate sigma of a(t) = A exp(-sigma t) cos(omega t + phi), fitted to the mode's "
             "amplitude, is the model's numerical damping (negative: the model pumps energy in). "
             "Pressure noise: RMS of the fluid pressure about a smooth fit (hydrostatic + the "
             "mode's linear pressure + a tilt), over rho g a, mean over the frames from t = 0.5 s. "
             "Cost: wall time per particle and step, 1 thread, on this shared machine (indicative). "
             "The fit's uncertainty on sigma is about +-0.02 /s (5 periods).", ""]
    jobs = []
    for label, sets in DAMPING_OPTIONS:
        sets = dict(sets, spacing=cfg["spacing"])
        jobs.append((label, "damping_" + channel_run_name(case_file, sets), sets))
    results = run_jobs(r, jobs, lambda j: (j[1], case_file, cfg["end"], j[2]))
    lines += ["| option | period error | sigma [1/s] | amplitude loss per period | pressure noise "
              "[rho g a] | us per particle-step | status |", "|---|---:|---:|---:|---:|---:|---|"]
    series = []
    for (label, name, sets), (outdir, summ, cmd) in results:
        msg = run_failure(summ)
        if msg is not None:
            lines.append(f"| {label} | - | - | - | - | - | failed: {msg} |")
            continue
        m = damping_metrics(outdir)
        lines.append(f"| {label} | {100 * m['period_error']:+.2f} % | {m['sigma']:+.3f} | "
                     f"{100 * m['loss_per_period']:+.2f} % | {m['noise']:.3f} | "
                     f"{summ.get('us_per_particle_step', float('nan')):.2f} | completed |")
        series.append((label, m["standing"]))
    lines += commands_lines(results)
    try:
        fig, ax = plt.subplots(figsize=(9, 4))
        for lab, res in series[:8]:
            ax.plot(res["t"], 1e3 * res["mode_amplitude"], lw=0.9, label=lab)
        ax.set_xlabel("t [s]")
        ax.set_ylabel("mode-2 amplitude [mm]")
        ax.legend(fontsize=6, ncol=2)
        ax.set_title("Standing wave under each option (first eight rows)")
        lines += save_figure(fig, figdir, "damping.png", "damping options", dpi=110)
    except Exception as e:  # noqa: BLE001
        lines += [f"(plot failed: {e})", ""]
    return lines


def validate_interface_depth(r):
    """The hybrid T = 1.0 s, h = 0.5 m channel with the interface at several depths d, and pure
    MPS (d = h): how the wave's height loss and wavelength depend on where the lower region
    starts, and what each costs. The d = 0.15 m and pure-MPS runs are the channel section's
    (same name and arguments, so validate.py reuses them when they are current)."""
    cfg = SETTINGS[r.mode]["interface_depth"]
    case_file = "examples/channel_T1.0_h0.5.yaml"
    lines = ["## Wave damping against the interface depth (hybrid T = 1.0 s channel)", "",
             f"`{case_file}` (h = 0.5 m, plunger A = 2.5 cm), l0 = {cfg['spacing']} m, "
             f"{cfg['end']:g} s, with `interface.depth` d as listed; d = h is pure MPS "
             "(`hybrid=false`). Wavelength and height decay per wavelength from the gauge array as "
             "in the channel section (scripts/waves.py). The lower region's share of the wave's "
             "kinetic energy, sinh(2k(h - d)) / sinh(2kh) from linear theory, says how much of the "
             "wave the BEM carries. Wall time on 1 thread of this shared machine (indicative; "
             "runs two at a time).", ""]
    jobs = []
    for d in cfg["depths"]:
        sets = {"spacing": cfg["spacing"]}
        name = channel_run_name(case_file, {})
        if abs(d - 0.15) > 1e-12:
            sets["interface.depth"] = d
            name = channel_run_name(case_file, {"interface.depth": d})
        jobs.append((d, name, sets))
    if r.mode != "quick":
        jobs.append((0.5, "channel_T1.0_h0.5_pure_mps", {"spacing": cfg["spacing"], "hybrid": "false"}))
    results = run_jobs(r, jobs, lambda j: (j[1], case_file, cfg["end"], j[2]))
    lines += ["| d [m] | lower region's kinetic-energy share | particles | wall time | wavelength error | "
              "height decay per wavelength | mean H [mm] | status |",
              "|---:|---:|---:|---:|---:|---:|---:|---|"]
    for (d, name, sets), (outdir, summ, cmd) in results:
        h = float(hywave_io.read_case_value(outdir, "geometry.channel.depth", 0.5))
        k = waves.dispersion(float(hywave_io.read_case_value(outdir, "wavemaker.period", 1.0)),
                             h)["k"]
        share = math.sinh(2 * k * (h - d)) / math.sinh(2 * k * h)
        msg = run_failure(summ)
        if msg is not None:
            lines.append(f"| {d:g} | {share:.3f} | - | - | - | - | - | failed: {msg} |")
            continue
        try:
            res = waves.analyse_run(outdir)
        except Exception as e:  # noqa: BLE001 - reported in the table
            res = {"error": str(e)}
        if "wavelength" not in res:
            lines.append(f"| {d:g} | {share:.3f} | {summ['n_particles']['total']} | "
                         f"{fmt_s(summ['wall_time_s'])} | - | - | - | analysis: "
                         f"{res.get('error', 'no clean gauge window')} |")
            continue
        lines.append(f"| {d:g} | {share:.3f} | {summ['n_particles']['total']} | "
                     f"{fmt_s(summ['wall_time_s'])} | {100 * res['wavelength_error']:+.2f} % | "
                     f"{100 * res.get('height_decay_per_wavelength', float('nan')):.2f} % | "
                     f"{1e3 * res.get('mean_height', float('nan')):.1f} | completed |")
    lines += commands_lines(results)
    return lines


def validate_interface(r):
    """How consistent the two regions are across the interface (scripts/interface_diagnostics.py):
    the fluid's horizontal velocity just above the row against the row's, and the energy the
    exchange itself loses, on the sloshing tank (frames at a fine interval) and on the channel
    section's T = 1.0 s, h = 0.5 m run (reused when current)."""
    diag = interface_diagnostics  # short name for the many uses below
    cfg = SETTINGS[r.mode]["interface"]
    ch = SETTINGS[r.mode]["channel"]
    channel_case = "examples/channel_T1.0_h0.5.yaml"
    jobs = [("sloshing", f"interface_sloshing_spacing{cfg['spacing']:g}", "examples/sloshing.yaml",
             cfg["sloshing_end"], {"spacing": cfg["spacing"],
                                   "time.output_interval": cfg["output_interval"]}),
            ("channel T1.0 h0.5", channel_run_name(channel_case, {}), channel_case, ch["end"],
             {"spacing": ch["spacing"]})]
    results = run_jobs(r, jobs, lambda j: (j[1], j[2], j[3], j[4]))
    lines = ["## Across the interface: the fluid above the row against the lower region", "",
             "In potential flow the velocity is continuous across z = -d: the fluid just above the "
             "interface row should oscillate in phase with the row's horizontal velocity u (the "
             "lower region's dphi/dx, which the row carries), with an amplitude larger only by "
             "cosh(k(z + h)) / cosh(k(z_row + h)). `scripts/interface_diagnostics.py` fits a "
             "sinusoid at the wave's period to u of the row and of the fluid layers 1, 2 and 4 "
             "spacings above it at ten stations along the tank (those where the row's |u| is over "
             "30 % of its largest are averaged) and, period by period, compares the power the MPS "
             "pressure sends into the lower region, -sum_row (P + rho g z) w l0, with the rate of "
             "change of the lower region's energy rho/2 int phi w dx: their difference is energy "
             "the exchange itself loses. Sloshing: `examples/sloshing.yaml` (mode 2, a = 20 mm, "
             f"d = 0.15 m), l0 = {cfg['spacing']} m, {cfg['sloshing_end']:g} s, frames every "
             f"{cfg['output_interval']} s; channel: the channel section's run (frames every 0.1 s, "
             "analysed from t = 4 s, stations 1.0-2.8 m).", "",
             "| run | u lag behind the row, layers 1 / 2 / 4 [rad] | u amplitude over the row's, "
             "layers 1 / 2 / 4 (potential flow) | power sent by the MPS pressure [W/m] | "
             "lost in the exchange [W/m] | lower region's peak energy [J/m] | status |",
             "|---|---:|---:|---:|---:|---:|---|"]
    for (label, name, case_file, end, sets), (outdir, summ, cmd) in results:
        msg = run_failure(summ)
        if msg is not None:
            lines.append(f"| {label} | - | - | - | - | - | failed: {msg} |")
            continue
        try:
            if label == "sloshing":
                res = diag.analyse(outdir)
            else:
                res = diag.analyse(outdir, t0=4.0, xs=np.arange(1.0, 2.8 + 1e-9, 0.2))
        except (Exception, SystemExit) as e:  # noqa: BLE001 - reported in the table
            lines.append(f"| {label} | - | - | - | - | - | analysis: {e} |")
            continue
        lags = " / ".join(f"{res['mean_lag'][n]:+.3f}" for n in diag.LAYERS)
        ratios = " / ".join(f"{res['mean_ratio'][n]:.3f} ({res['theory_ratio'][n]:.3f})"
                            for n in diag.LAYERS)
        sent = float(np.mean([b[0] for b in res["budget"]]))
        lines.append(f"| {label} | {lags} | {ratios} | {sent:+.4f} | {res['mean_loss']:+.4f} | "
                     f"{res['e_lower_max']:.4f} | completed |")
    lines += commands_lines(results)
    return lines


def validate_channel_options(r):
    """Issue 6's table: each option on the hybrid plunger channel, with the wavelength error, the
    height loss per wavelength along the gauge array, the particle pressure noise and the cost.
    Runs are named options_* (their own folders: the channel section's runs are not touched)."""
    cfg = SETTINGS[r.mode]["channel_options"]
    lines = ["## Wave damping along the channel: the options", "",
             f"The hybrid plunger channel{'s' if len(cfg['cases']) > 1 else ''} "
             f"({', '.join('`' + c + '`' for c in cfg['cases'])}), l0 = {cfg['spacing']} m, {cfg['end']:g} s, once "
             "per option (each row is the case with the `--set` overrides named). Wavelength error "
             "(against linear theory) and height decay per wavelength, 1 - H(x + L)/H(x), from the "
             "gauge array's window between the steady train's arrival and the far wall's "
             "reflection, as in the channel section (scripts/waves.py; the analysed gauges span "
             "0.4 to 2.6 m, i.e. 1.45 wavelengths at T = 1 s; negative: the wave grows; the repeat row "
             "with dt_max 1 % smaller shows the metrics' run-to-run scatter). "
             "Pressure noise: RMS of the fluid particles' pressure about a local quadratic fit in "
             "(x, z) over 0.1 m boxes, for 1.0 < x < 2.8 m and -d < z < -0.03 m, in every frame "
             "from t = 4 s, over rho g H / 2 (waves.pressure_noise). Cost: wall time per particle "
             "and step, 1 thread, two runs at a time on this shared machine (indicative). Target "
             "(issue 6): height loss under 1 % per wavelength at T = 1 s.", ""]
    jobs = []
    for ci, case_file in enumerate(cfg["cases"]):
        opts = CHANNEL_OPTIONS if ci == 0 else [CHANNEL_OPTIONS[i] for i in cfg["second_rows"]]
        if ci == 0 and cfg["repeat"]:
            opts = opts + [CHANNEL_REPEAT]
        for label, sets in opts:
            sets = dict(sets, spacing=cfg["spacing"])
            jobs.append((case_file, label, "options_" + channel_run_name(case_file, sets), sets))
    results = run_jobs(r, jobs, lambda j: (j[2], j[0], cfg["end"], j[3]))
    lines += ["| case | option | wavelength error | height decay per wavelength | mean H [mm] | "
              "pressure noise [rho g H/2] | us per particle-step | status |",
              "|---|---|---:|---:|---:|---:|---:|---|"]
    for (case_file, label, name, sets), (outdir, summ, cmd) in results:
        case = os.path.basename(case_file).replace(".yaml", "")
        msg = run_failure(summ)
        if msg is not None:
            lines.append(f"| {case} | {label} | - | - | - | - | - | failed: {msg} |")
            continue
        try:
            res = waves.analyse_run(outdir)
            d = float(hywave_io.read_case_value(outdir, "interface.depth", 0.15))
            noise = waves.pressure_noise(outdir, (1.0, 2.8), (-d, -0.03), 4.0)
            rel = noise / (1000.0 * 9.81 * 0.5 * res["mean_height"])
        except Exception as e:  # noqa: BLE001 - reported in the table
            lines.append(f"| {case} | {label} | - | - | - | - | - | analysis: {e} |")
            continue
        lines.append(f"| {case} | {label} | {100 * res['wavelength_error']:+.2f} % | "
                     f"{100 * res.get('height_decay_per_wavelength', float('nan')):+.2f} % | "
                     f"{1e3 * res['mean_height']:.1f} | {rel:.3f} | "
                     f"{summ.get('us_per_particle_step', float('nan')):.2f} | completed |")
    lines += commands_lines(results)
    return lines


def validate_long_channel(r, figdir):
    """Issue 6's height-loss target: the T = 1 s, h = 0.5 m hybrid wave over five wavelengths, in
    a tank lengthened with an absorbing zone (examples/channel_T1.0_h0.5_long.yaml)."""
    cfg = SETTINGS[r.mode]["long_channel"]
    case_file = "examples/channel_T1.0_h0.5_long.yaml"
    lines = ["## Wave height over five wavelengths (long hybrid channel)", "",
             f"`{case_file}`: the Table 1 wave (T = 1.0 s, h = 0.5 m, plunger A = 2.5 cm, d = "
             "0.15 m) in a 10.3 m tank whose last 2.3 m are the absorbing zone, gauges every 0.1 m "
             f"from 0.5 m to 8.0 m; l0 = {cfg['spacing']} m, {cfg['end']:g} s, 1 thread per run. "
             "Each gauge's height is the sinusoid fitted over its window from the steady train's "
             "arrival (end of the ramp + travel at the group velocity + "
             f"{cfg['margin_periods']:g} periods: the train's front spreads as it travels, and 5 m "
             "and 7.5 m from the plunger the height was complete only 3-4 periods after the group "
             "velocity's arrival) to the end of the run, if that is at least two periods "
             "(scripts/waves.py, `until_end`: the absorber's small reflection (kr in the table) is "
             "inside the far gauges' windows), so the far gauges of a short run drop out; the "
             "height decay per "
             "wavelength is 1 - H(x + L)/H(x) from a fit of log H along the gauges, over all of "
             "them (the five wavelengths) and over the first and the second half. Target (issue "
             "6): under 1 % per wavelength. Reflection: the absorber's reflection coefficient kr by "
             "the two-gauge method of Goda & Suzuki (1976; scripts/waves.py, `reflection`) for "
             f"the gauge pairs {', '.join(f'{a:g}/{a + LONG_REFLECTION_DX:g} m' for a in LONG_REFLECTION_X)} "
             f"(dx = {LONG_REFLECTION_DX:g} m, dx/L = 0.26; kh = 2.08), over the record from when "
             "the wave reflected at the far wall has passed the pair to the end of the run; mean "
             "of the pairs and their range. Target (issue 6): kr under 5 %.", ""]
    jobs = [(label, "long_" + channel_run_name(case_file, dict(sets, spacing=cfg["spacing"])),
             dict(sets, spacing=cfg["spacing"])) for label, sets in LONG_CHANNEL_OPTIONS]
    results = run_jobs(r, jobs, lambda j: (j[1], case_file, cfg["end"], j[2]))
    lines += ["| option | gauges | wavelength error | height decay per wavelength, all / first / "
              "second half | H at the first / last gauge [mm] | target | reflection kr | wall time | "
              "status |",
              "|---|---:|---:|---:|---:|---|---:|---:|---|"]
    series = []
    for (label, name, sets), (outdir, summ, cmd) in results:
        msg = run_failure(summ)
        if msg is not None:
            lines.append(f"| {label} | - | - | - | - | - | - | - | failed: {msg} |")
            continue
        try:
            # To the end of the record: the absorber's reflection (kr below) is inside the
            # windows of the far gauges, rather than the far gauges left out.
            res = waves.analyse_run(outdir, margin_periods=cfg["margin_periods"], until_end=True)
            g = res["gauges"]
            xs = np.array([q["x"] for q in g])
            hs = np.array([q["height"] for q in g])
            L = res["theory"]["wavelength"]
            mid = 0.5 * (xs.min() + xs.max())
            d_all = res["height_decay_per_wavelength"]
            d1 = waves.height_decay(xs[xs <= mid], hs[xs <= mid], L)
            d2 = waves.height_decay(xs[xs >= mid], hs[xs >= mid], L)
        except Exception as e:  # noqa: BLE001 - reported in the table
            lines.append(f"| {label} | - | - | - | - | - | - | - | analysis: {e} |")
            continue
        try:
            krs = [waves.reflection(outdir, a, a + LONG_REFLECTION_DX)["kr"]
                   for a in LONG_REFLECTION_X]
            kr = (f"{100 * np.mean(krs):.1f} % ({100 * min(krs):.1f}-{100 * max(krs):.1f}) "
                  f"{'PASS' if np.mean(krs) < 0.05 else '**FAIL**'}")
        except (Exception, SystemExit) as e:  # noqa: BLE001 - reported in the table
            kr = f"- ({e})"
        ok = "PASS" if d_all < 0.01 else "**FAIL**"
        lines.append(f"| {label} | {len(g)} ({xs.min():.1f}-{xs.max():.1f} m) | "
                     f"{100 * res['wavelength_error']:+.2f} % | {100 * d_all:+.2f} % / "
                     f"{100 * d1:+.2f} % / {100 * d2:+.2f} % | {1e3 * hs[0]:.1f} / {1e3 * hs[-1]:.1f} | "
                     f"{ok} | {kr} | {fmt_s(summ['wall_time_s'])} | completed |")
        series.append((label, xs, hs))
    lines += commands_lines(results)
    if series:
        try:
            fig, ax = plt.subplots(figsize=(9, 3.5))
            for lab, xs, hs in series:
                ax.plot(xs, 1e3 * hs, ".-", lw=0.8, ms=3, label=lab)
            ax.set_xlabel("x [m]")
            ax.set_ylabel("wave height H [mm]")
            ax.legend(fontsize=7)
            ax.set_title("Wave height along the long hybrid channel (T = 1 s, h = 0.5 m)")
            lines += save_figure(fig, figdir, "long_channel.png", "wave height along the tank")
        except Exception as e:  # noqa: BLE001
            lines += [f"(plot failed: {e})", ""]
    return lines


def absorber_case(kh, depth=ABSORBER_DEPTH, g=9.81, zone_wavelengths=1.5):
    """The piston_reflection set-up at kh: period, wavelength, tank length (0.6 m, one wavelength
    of gauges, a quarter wavelength of gap, the zone of `zone_wavelengths`), the last gauge, and
    the wave_setup dict of waves.py (the example's ramp of 2 periods)."""
    k = kh / depth
    period = round(2 * math.pi / math.sqrt(g * k * math.tanh(kh)), 4)
    L = 2 * math.pi / k
    length = round(0.6 + (1.25 + zone_wavelengths) * L, 2)
    return {"period": period, "wavelength": L, "length": length,
            "x_hi": round(0.6 + round(L / 0.05) * 0.05, 2),
            "setup": {"period": period, "depth": depth, "length": length, "ramp_periods": 2.0,
                      "g": g}}


def kr_cell(res):
    """A reflection_array result's kr with its uncertainty, for the report's tables."""
    return f"{100 * res['kr']:.1f} ± {100 * res['kr_uncertainty']:.1f} %"


def absorber_table(r, cfg, khs, zone_wavelengths=None, extra_sets=None, options=None):
    """Runs (or reuses) piston_reflection at each kh of `khs` for each wave maker of `options`
    (default ABSORBER_OPTIONS; the zone `zone_wavelengths` long, or the default 1.5 wavelengths) and
    returns the report's table (with its commands line) and, for the runs that could be
    analysed, (label, kh, outdir, absorber_case's dict, reflection_array's result)."""
    jobs = []
    for label, prefix, sets in options or ABSORBER_OPTIONS:
        for kh in khs:
            a = absorber_case(kh, zone_wavelengths=zone_wavelengths or 1.5)
            t_end = (waves.reflected_arrival(a["setup"], 0.6, cfg["margin_periods"])
                     + cfg["window_periods"] * a["period"])
            run_sets = dict(sets, spacing=cfg["spacing"])
            run_sets.update({"wavemaker.period": a["period"], "geometry.channel.length": a["length"],
                             "gauges.to": a["x_hi"]})
            if zone_wavelengths:
                run_sets["absorber.length"] = round(zone_wavelengths * a["wavelength"], 3)
            run_sets.update(extra_sets or {})
            name = f"{prefix}_kh{kh:g}_spacing{cfg['spacing']:g}"
            jobs.append(((label, kh, a), name, run_sets, round(t_end + 0.02, 2)))
    # the longest runs first, so that the jobs share the cores to the end
    order = sorted(range(len(jobs)), key=lambda i: -jobs[i][0][2]["length"])
    done = dict(zip(order, run_jobs(r, [jobs[i] for i in order],
                                    lambda j: (j[1], ABSORBER_CASE, j[3], j[2]))))
    results = [done[i] for i in range(len(jobs))]
    lines = ["| wave maker, zone | kh | period | wavelength | gauges | window | incident H (vs "
             f"Biesel {1e3 * ABSORBER_TARGET_H:g} mm) | k fitted vs linear | "
             "height decay per wavelength | residual | kr | result | wall time |",
             "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|---:|"]
    plot = []
    for ((label, kh, a), name, sets, end), (outdir, summ, cmd) in results:
        if zone_wavelengths:
            label = label.replace("default zone", f"zone {zone_wavelengths:g} wavelength")
        msg = run_failure(summ)
        if msg is not None:
            lines.append(f"| {label} | {kh:g} | - | - | - | - | - | - | - | - | - | failed: {msg} | - |")
            continue
        try:
            res = waves.reflection_array(outdir, 0.6, a["x_hi"],
                                         margin_periods=cfg["margin_periods"])
        except (Exception, SystemExit) as e:  # noqa: BLE001 - reported in the table
            lines.append(f"| {label} | {kh:g} | - | - | - | - | - | - | - | - | - | analysis: {e} | - |")
            continue
        ok = res["kr"] < ABSORBER_KR_MAX
        h_err = 2 * res["incident"] / ABSORBER_TARGET_H - 1
        h_ok = abs(h_err) <= BIESEL_TOL
        lines.append(f"| {label} | {kh:g} | {a['period']:.4f} s | {a['wavelength']:.3f} m | "
                     f"{res['gauges']} ({res['x_range'][0]:.2f}-{res['x_range'][1]:.2f} m) | "
                     f"{res['window'][0]:.1f}-{res['window'][1]:.1f} s | "
                     f"{2e3 * res['incident']:.1f} mm ({100 * h_err:+.1f} %, {pf(h_ok)}) | "
                     f"{100 * (res['k'] / res['k_linear'] - 1):+.1f} % | "
                     f"{100 * res['height_decay_per_wavelength']:+.1f} % | "
                     f"{100 * res['residual']:.1f} % | {kr_cell(res)} | {pf(ok)} | "
                     f"{fmt_s(summ['wall_time_s'])} |")
        plot.append((label, kh, outdir, a, res))
    return lines + commands_lines(results), plot


def validate_shallow_heights(r):
    """Issue 6: piston and flap heights against Biesel at the bottom of the kh range (0.5), by the
    absorber section's set-up and analysis."""
    cfg = SETTINGS[r.mode]["shallow_heights"]
    a = absorber_case(SHALLOW_KH[0], zone_wavelengths=SHALLOW_ZONE_WAVELENGTHS)
    full = SETTINGS[r.mode]["absorber"]
    extra = (full["margin_periods"] + full["window_periods"] - cfg["margin_periods"]
             - cfg["window_periods"]) * a["period"]
    lines = [f"## Piston and flap heights at kh = {', '.join(f'{k:g}' for k in SHALLOW_KH)}", "",
             f"The absorber section's set-up (`{ABSORBER_CASE}`, h = {ABSORBER_DEPTH:g} m, Biesel "
             f"target 30 mm, pure MPS at l0 = {cfg['spacing']} m, tank 0.6 m + "
             f"{1.25 + SHALLOW_ZONE_WAVELENGTHS:g} wavelengths: gauges every 0.05 m over one "
             "wavelength from 0.6 m, a quarter wavelength of gap), "
             f"its zone {SHALLOW_ZONE_WAVELENGTHS:g} wavelength long (`absorber.length`; the default "
             "1.5 would be over half the tank, which the loader refuses), and its analysis "
             "(`reflection_array`: incident and reflected waves "
             "over the array, the complex wavenumber fitted), at the long-wave end of issue 6's "
             f"kh = 0.5-3 (T = {a['period']:.4f} s, L = {a['wavelength']:.2f} m: a "
             f"{a['length']:.2f} m tank). The window starts when the wave reflected at the far wall "
             f"has passed the first gauge, plus {cfg['margin_periods']:g} periods, and lasts "
             f"{cfg['window_periods']} periods (the absorber section's "
             f"{full['margin_periods']:g} + {full['window_periods']} periods would add "
             f"{extra:.0f} s to each run). The wave is shallow (Ursell number H L^2 / h^3 = "
             f"{ABSORBER_TARGET_H * a['wavelength'] ** 2 / ABSORBER_DEPTH ** 3:.0f}): the "
             "incident height is the first harmonic's, as Biesel's transfer function gives it; "
             "the first-order piston radiates a free second harmonic here (Madsen), which the "
             f"harmonic fit leaves out. Target (issue 6): within {100 * BIESEL_TOL:.0f} % of "
             "Biesel; kr for information.", ""]
    table, plot = absorber_table(r, cfg, SHALLOW_KH, SHALLOW_ZONE_WAVELENGTHS)
    lines += table
    fine = dict(cfg, spacing=cfg["fine_spacing"])
    flap = [o for o in ABSORBER_OPTIONS if o[2].get("wavemaker.type") == "flap"]
    lines += [f"The flap again at l0 = {fine['spacing']} m "
              f"({ABSORBER_TARGET_H / fine['spacing']:.0f} particles per wave height instead of "
              f"{ABSORBER_TARGET_H / cfg['spacing']:.0f}), the same tank, zone, window and "
              "analysis:", ""]
    table, fine_plot = absorber_table(r, fine, SHALLOW_KH, SHALLOW_ZONE_WAVELENGTHS, options=flap)
    lines += table
    # Where the height goes: the incident height at the array's middle carried back to the
    # paddle by the array's own fitted decay rate (what the paddle made, against what reached the
    # array).
    rows = []
    for (label, _, _, _, res), spacing in ([(p, cfg["spacing"]) for p in plot]
                                           + [(p, fine["spacing"]) for p in fine_plot]):
        mid = 0.5 * (res["x_range"][0] + res["x_range"][1])
        at_paddle = res["incident"] * math.exp(res["decay_rate"] * mid)
        rows.append(f"| {label}, l0 = {spacing} m | {2e3 * res['incident']:.1f} mm (x = {mid:.2f} m) "
                    f"| {100 * res['height_decay_per_wavelength']:+.1f} % | {2e3 * at_paddle:.1f} mm "
                    f"({100 * (2 * at_paddle / ABSORBER_TARGET_H - 1):+.1f} %) |")
    if rows:
        lines += ["Information, not a target: the incident height carried back from the array's "
                  "middle to the paddle (x = 0) by the decay the array fits, i.e. the height the "
                  "paddle made, against Biesel's 30 mm:", "",
                  "| run | incident H at the array's middle | decay per wavelength | at the paddle |",
                  "|---|---:|---:|---:|"] + rows + [""]
    return lines


def validate_fine_heights(r):
    """Issue 6: piston and flap heights at kh = 3 at a finer spacing than the absorber section's,
    by its set-up and analysis, with the height of single gauges along the tank."""
    cfg = SETTINGS[r.mode]["fine_heights"]
    coarse = SETTINGS[r.mode]["absorber"]["spacing"]
    kh_list = ", ".join(f"{k:g}" for k in FINE_KH)
    lines = [f"## Piston and flap heights at kh = {kh_list}, l0 = {cfg['spacing']} m", "",
             f"The absorber section's kh = {kh_list} runs (`{ABSORBER_CASE}`, h = "
             f"{ABSORBER_DEPTH:g} m, Biesel target 30 mm, pure MPS, default zone; its analysis "
             f"over the gauges 0.6 m to one wavelength further, window from the far wall's "
             f"reflection plus {cfg['margin_periods']:g} periods for {cfg['window_periods']} "
             f"periods) at l0 = {cfg['spacing']} m instead of {coarse} m: "
             f"{ABSORBER_TARGET_H / cfg['spacing']:.0f} particles per wave height instead of "
             f"{ABSORBER_TARGET_H / coarse:.0f}. The gauges start at {FINE_GAUGES_FROM:g} m, so "
             "that the second table gives the height of single gauges along the tank (the "
             "harmonic's amplitude over the same window, times 2; incident and reflected waves "
             "not separated), and the mean current over the array: the fluid particles' mean "
             "drift by depth between the frames nearest the window's ends, less linear theory's "
             "Stokes drift, weighted as the wave feels it (`waves.py --drift`, Stewart & Joy "
             "1974), with the wavenumber linear theory gives on that current (a following current "
             "lengthens the wave). Target (issue 6): within "
             f"{100 * BIESEL_TOL:.0f} % of Biesel.", ""]
    table, plot = absorber_table(r, cfg, FINE_KH, extra_sets={"gauges.from": FINE_GAUGES_FROM})
    lines += table
    if plot:
        lines += ["| wave maker, kh | " + " | ".join(f"H at x = {x:g} m" for x in FINE_PROFILE)
                  + " | mean current over the array (frames) | k on it vs linear |",
                  "|---|" + "---:|" * len(FINE_PROFILE) + "---:|---:|"]
        for label, kh, outdir, a, res in plot:
            window = res["window"]
            try:
                d = waves.lagrangian_drift(outdir, window[0], window[1], (0.6, a["x_hi"]))
                drift = [f"{1e3 * d['eulerian_current']:+.1f} mm/s ({d['t0']:.1f}-{d['t1']:.1f} s)",
                         f"{100 * (d['k_current_over_linear'] - 1):+.1f} %"]
            except (Exception, SystemExit) as e:  # noqa: BLE001 - reported in the table
                drift = [f"analysis: {e}", "-"]
            pr = hywave_io.read_probes(outdir)
            names = dict((round(gx, 3), n) for gx, n in waves.gauge_columns(pr))
            cols = [(x, names[round(x, 3)]) for x in FINE_PROFILE if round(x, 3) in names]
            m = (pr["t"] >= window[0] - 1e-9) & (pr["t"] <= window[1] + 1e-9)
            amps = dict(zip((x for x, _ in cols),
                            np.abs(waves.gauge_harmonics(pr, cols, m, 2 * math.pi / a["period"]))))
            cells = [f"{2e3 * amps[x]:.1f} mm" if x in amps else "-" for x in FINE_PROFILE]
            lines.append(f"| {label}, kh = {kh:g} | " + " | ".join(cells + drift) + " |")
        lines.append("")
    return lines


def validate_absorber(r, figdir):
    """Issue 6: the absorbing zone's reflection coefficient and the wave height against Biesel for
    kh = 1-3 (piston and flap waves, pure MPS), and the reflection by the same array method in
    front of the long hybrid channel's zone."""
    cfg = SETTINGS[r.mode]["absorber"]
    lines = ["## Absorbing zone: reflection for kh = 1-3; piston and flap heights", "",
             f"`{ABSORBER_CASE}`: regular piston and flap waves in h = {ABSORBER_DEPTH:g} m, Biesel target "
             f"height 30 mm, pure MPS at l0 = {cfg['spacing']} m, for kh = "
             f"{', '.join(f'{k:g}' for k in ABSORBER_KH)} (the period set for kh). The tank is 0.6 m "
             "+ 2.75 wavelengths: gauges every 0.05 m over one wavelength from 0.6 m, a quarter "
             "wavelength of gap, then the zone (by default the last 1.5 wavelengths, strength 2 "
             "omega at the wall). The incident and reflected waves are separated by least squares "
             "over the gauge array (Mansard & Funke 1980, the array form of Goda & Suzuki's two "
             "gauges; scripts/waves.py, `reflection_array`), the complex wavenumber fitted to the "
             "array (so that the simulation's own wavelength error and its height loss along the "
             "array are not read as reflection), over a window from when the wave reflected at "
             f"the far wall has passed the first gauge, plus {cfg['margin_periods']:g} periods "
             f"(the train's front spreads), for {cfg['window_periods']} periods. The residual is "
             "the rms misfit of the gauges' harmonic amplitudes, relative to the incident "
             "amplitude: with N gauges, kr's own uncertainty is about residual / sqrt(N) (the "
             "least-squares error of the reflected amplitude; scripts/test_waves.py). "
             f"Targets (issue 6): kr under {100 * ABSORBER_KR_MAX:.0f} %; the incident height "
             f"(at the array's middle, one to two wavelengths from the paddle) within "
             f"{100 * BIESEL_TOL:.0f} % of the Biesel target.", ""]
    table, plot = absorber_table(r, cfg, ABSORBER_KH)
    lines += table
    # the long hybrid channel (the long_channel case's runs, if present): the same array method
    # over the last wavelength before its zone; each run labelled by its resolved interface
    # options (the defaults changed after some of these runs were made)
    long_rows = []
    for outdir in sorted(glob.glob(os.path.join(r.out_base, "long_channel_T1.0_h0.5_long_*"))):
        summ = hywave_io.read_summary(outdir) if os.path.exists(
            os.path.join(outdir, "summary.json")) else None
        if run_failure(summ) is not None:
            continue
        try:
            with open(os.path.join(outdir, "case.yaml")) as f:
                itf = yaml.safe_load(f).get("interface", {})
            label = (f"dummy_velocity = {itf.get('dummy_velocity', '?')}, relaxation = "
                     f"{itf.get('relaxation', '?')} ({os.path.basename(outdir)})")
            res = waves.reflection_array(outdir, *LONG_REFLECTION_ARRAY,
                                         margin_periods=LONG_REFLECTION_MARGIN)
        except (Exception, SystemExit) as e:  # noqa: BLE001
            long_rows.append(f"| {os.path.basename(outdir)} | analysis: {e} | | | | |")
            continue
        long_rows.append(f"| {label} | {res['gauges']} ({res['x_range'][0]:.1f}-"
                         f"{res['x_range'][1]:.1f} m) | {res['window'][0]:.1f}-{res['window'][1]:.1f} s"
                         f" | {100 * res['height_decay_per_wavelength']:+.1f} % | "
                         f"{100 * res['residual']:.1f} % | {kr_cell(res)} |")
    if long_rows:
        lines += ["The long hybrid channel (section \"Wave height over five wavelengths\"; kh = "
                  "2.08, T = 1 s, h = 0.5 m, its zone 2.3 m = 1.5 wavelengths from 8.0 m), the same "
                  "method over its gauges in front of the zone, the window from the far wall's "
                  "reflection plus one period to the end of its 24 s run (about 4 periods, so a "
                  "larger uncertainty):", "",
                  "| run | gauges | window | height decay per wavelength | residual | kr |",
                  "|---|---:|---:|---:|---:|---:|"] + long_rows + [""]
    if plot:
        fig, ax = plt.subplots(figsize=(5, 3.2))
        for lab in dict.fromkeys(p[0] for p in plot):
            pts = [(kh, res["kr"]) for l2, kh, _, _, res in plot if l2 == lab]
            ax.plot([p[0] for p in pts], [100 * p[1] for p in pts], "o-", label=lab)
        ax.axhline(100 * ABSORBER_KR_MAX, color="k", ls="--", lw=0.8, label="target")
        ax.set_xlabel("kh")
        ax.set_ylabel("reflection coefficient kr [%]")
        ax.set_ylim(bottom=0)
        ax.legend(fontsize=7)
        ax.grid(alpha=0.3)
        ax.set_title("Absorbing zone: reflection of piston and flap waves")
        lines += save_figure(fig, figdir, "absorber_reflection.png", "reflection against kh")
    return lines


def validate_second_order(r, figdir):
    """Issue 6: Madsen's second-order piston correction; the free second harmonic with and
    without it, separated from the bound one over the gauge array."""
    cfg = SETTINGS[r.mode]["second_order"]
    case_file = "examples/piston_second_order.yaml"
    lines = ["## Second-order piston motion (Madsen 1971): the free second harmonic", "",
             f"`{case_file}`: piston waves of kh = 0.6 (T = 1.5804 s, h = 0.2 m, linear wavelength "
             "2.09 m), Biesel target height 30 mm, default absorber, pure MPS at l0 = "
             f"{cfg['spacing']} m, run with `wavemaker.second_order` false and true. At each gauge "
             f"in x = {SECOND_ARRAY[0]:g}-{SECOND_ARRAY[1]:g} m the first three harmonics are "
             "fitted together over a window of whole periods that starts when the free second "
             "harmonic's front (group velocity at 2 omega, 0.73 m/s) has passed the last gauge "
             f"after the ramp, plus {cfg['margin_periods']:g} periods, and ends with the record. "
             "The first harmonic gives the array's own wavenumber k1 (`separate_array`); the "
             "second is split by least squares into a part bound to it (wavenumber 2 k1) and a "
             "free wave (k2 = 7.21 /m, linear theory at 2 omega): `scripts/waves.py`, "
             "`second_harmonics`. Expected: the bound part is Stokes' a2 (`second_order.hpp`, eq. "
             "2) for the measured first-order amplitude; without the correction the free part is "
             "Madsen's B times the piston's transfer function at 2 omega (in antiphase with the "
             "bound one at the paddle), with it zero. Targets (set after a trial of the same "
             "runs to 16.5 s, whose 4-period window gave 2.36 and 1.17 mm: the records are noisy "
             "at 3 particles per wave height, so the window was lengthened to 30 s): free part "
             f"with the correction at most {SECOND_FREE_RATIO_MAX:.2f} of the one without; "
             f"without it within {100 * SECOND_FREE_TOL:.0f} % of Madsen's expectation; bound "
             f"part within {100 * SECOND_BOUND_TOL:.0f} % of Stokes'.", ""]
    jobs = [(("first order only", False), f"second_order_off_spacing{cfg['spacing']:g}",
             {"spacing": cfg["spacing"], "wavemaker.second_order": "false"}),
            (("Madsen's second order", True), f"second_order_on_spacing{cfg['spacing']:g}",
             {"spacing": cfg["spacing"], "wavemaker.second_order": "true"})]
    results = run_jobs(r, jobs, lambda j: (j[1], case_file, cfg["end"], j[2]))
    lines += ["| paddle motion | window | a1 (k1 vs linear) | bound a2 (Stokes) | free (expected) | "
              "free phase vs bound at x = 0 | residual | second harmonic along the array | "
              "result | wall time |", "|---|---:|---:|---:|---:|---:|---:|---:|---|---:|"]
    got = {}
    for ((label, on), name, sets), (outdir, summ, cmd) in results:
        msg = run_failure(summ)
        if msg is not None:
            lines.append(f"| {label} | - | - | - | - | - | - | - | failed: {msg} | - |")
            continue
        try:
            res = waves.second_harmonics(outdir, *SECOND_ARRAY,
                                         margin_periods=cfg["margin_periods"])
        except (Exception, SystemExit) as e:  # noqa: BLE001 - reported in the table
            lines.append(f"| {label} | - | - | - | - | - | - | - | analysis: {e} | - |")
            continue
        got[on] = res
        expected = res["free_expected"]
        bound_ok = abs(res["bound"] / res["bound_stokes"] - 1) <= SECOND_BOUND_TOL
        ok_text = f"bound {pf(bound_ok)}"
        if not on:  # the corrected run's free part is judged against this one's, below
            free_ok = abs(res["free"] / expected - 1) <= SECOND_FREE_TOL
            ok_text = f"free {pf(free_ok)}, " + ok_text
        lines.append(f"| {label} | {res['window'][0]:.1f}-{res['window'][1]:.1f} s | "
                     f"{1e3 * res['a1']:.2f} mm ({100 * (res['k1_over_linear'] - 1):+.1f} %) | "
                     f"{1e3 * res['bound']:.2f} mm ({1e3 * res['bound_stokes']:.2f} mm) | "
                     f"{1e3 * res['free']:.2f} mm ({1e3 * expected:.2f} mm) | "
                     f"{math.degrees(res['free_phase']):+.0f} deg | {100 * res['residual']:.0f} % | "
                     f"{1e3 * res['z2_min']:.2f}-{1e3 * res['z2_max']:.2f} mm | {ok_text} | "
                     f"{fmt_s(summ['wall_time_s'])} |")
    lines += [""]
    if True in got and False in got:
        ratio = got[True]["free"] / got[False]["free"]
        ok = ratio <= SECOND_FREE_RATIO_MAX
        lines += [f"Madsen's B for this stroke: {1e3 * got[True]['B']:.3f} mm ("
                  f"{100 * got[True]['B'] / got[True]['a1']:.1f} % of the first harmonic's "
                  f"amplitude a1). Free second harmonic with the correction / without: "
                  f"{got[True]['free'] * 1e3:.2f} / "
                  f"{got[False]['free'] * 1e3:.2f} mm = {ratio:.2f}: {pf(ok)} (target at most "
                  f"{SECOND_FREE_RATIO_MAX:.2f}).", ""]
    lines += commands_lines(results)
    if got:
        fig, ax = plt.subplots(figsize=(6, 3.4))
        for on, res in sorted(got.items()):
            ax.plot(res["x"], 1e3 * np.array(res["z2"]), "o", ms=3,
                    label=("with" if on else "without") + " the correction (gauges)")
        res = got.get(False) or got.get(True)
        xs = np.linspace(SECOND_ARRAY[0], SECOND_ARRAY[1], 200)
        a2 = res["bound_stokes"]
        beat = np.abs(a2 * np.exp(2j * res["k1"] * xs)
                      - res["free_first_order"] * np.exp(1j * res["k2"] * xs))
        ax.plot(xs, 1e3 * beat, "-", lw=0.9, label="theory without (Stokes a2, Madsen's free wave)")
        ax.axhline(1e3 * a2, color="k", ls="--", lw=0.8, label="theory with (Stokes a2)")
        ax.set_xlabel("x [m]")
        ax.set_ylabel("second-harmonic amplitude [mm]")
        ax.set_ylim(bottom=0)
        ax.legend(fontsize=7)
        ax.grid(alpha=0.3)
        ax.set_title("Piston waves kh = 0.6: second harmonic along the tank")
        lines += save_figure(fig, figdir, "piston_second_order.png", "second-harmonic amplitude "
                             "along the tank with and without the correction")
    return lines


def machine_lines(r):
    cpu = "?"
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    # The CPUs this process may use (nproc would report OMP_NUM_THREADS when that is set).
    nproc = str(len(os.sched_getaffinity(0)))
    try:
        version = subprocess.run([r.hywave, "--version"], capture_output=True, text=True).stdout.strip()
    except OSError:
        version = "? (binary not found)"
    try:
        rev = subprocess.run(["git", "-C", ROOT, "describe", "--always", "--dirty"],
                             capture_output=True, text=True).stdout.strip()
    except OSError:
        rev = "?"
    return [
        f"- command: `{' '.join(shlex.quote(a) for a in ['scripts/validate.py'] + sys.argv[1:])}`",
        f"- date: {datetime.datetime.now().astimezone().strftime('%Y-%m-%d %H:%M %Z')}",
        f"- machine: {platform.node()}, nproc {nproc}, CPU {cpu}; runs with "
        f"{r.args.threads} OpenMP thread(s)",
        f"- hywave: {version} (git {rev})",
        f"- mode: **{r.mode}**"
        + (" (coarser, shorter settings)" if r.mode == "quick" else "")
        + (f", simulated time capped at {r.args.end_time:g} s" if r.args.end_time else "")
        + ("; development run, not a validation result" if r.mode == "quick" or r.args.end_time
           else ""),
    ]


def previous_sections(report):
    """{case: (lines, provenance)} of an existing report, split at its
    <!-- case: NAME | provenance --> markers; a report written before the markers existed is
    split at its '## ' headings by the titles each case writes, with that report's date and git
    revision as the provenance of every section."""
    try:
        with open(report) as f:
            text = f.read().splitlines()
    except OSError:
        return {}
    header = "; ".join(ln[2:] for ln in text if ln.startswith("- date:") or ln.startswith("- hywave:"))
    out, cur = {}, None
    if any(ln.startswith("<!-- case: ") for ln in text):
        for ln in text:
            m = re.match(r"<!-- (/?)case: (\w+)(?: \| (.*))? -->", ln)
            if m:
                cur = None if m.group(1) else m.group(2)
                if cur:
                    out[cur] = ([], m.group(3) or header)
            elif cur:
                out[cur][0].append(ln)
    else:
        titles = {"## Hydrostatic": "hydrostatic", "## Dam break": "dambreak", "## BEM": "bem",
                  "## Sloshing": "sloshing", "## Wave channel": "channel",
                  "## Floating": "floating"}
        for ln in text:
            if ln.startswith("## "):
                cur = next((v for k, v in titles.items() if ln.startswith(k)), None)
                if cur:
                    out.setdefault(cur, ([], header))
            if cur:
                out[cur][0].append(ln)
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default="build", help="CMake build folder (default: build)")
    ap.add_argument("--quick", action="store_true", help="coarser, shorter settings (development)")
    ap.add_argument("--only", choices=CASES, action="append",
                    help="run only this case (repeatable)")
    ap.add_argument("--rerun", action="store_true", help="run again even when results are current")
    ap.add_argument("--no-sweep", action="store_true",
                    help="channel: only the Table 1 cases and the pure-MPS comparison")
    ap.add_argument("--end-time", type=float, help="development: cap every run's simulated time [s]")
    ap.add_argument("--threads", type=int, default=1, help="OpenMP threads per run (default 1)")
    ap.add_argument("--jobs", type=int, default=2, help="runs at once where a case has several")
    ap.add_argument("--report", default=os.path.join(ROOT, "docs", "VALIDATION.md"),
                    help="report to write (default docs/VALIDATION.md)")
    args = ap.parse_args(argv)
    r = Runner(args)
    if not os.path.exists(r.hywave):
        print(f"validate.py: {r.hywave} not found; build first (make build)", file=sys.stderr)
        return 2
    report = os.path.abspath(args.report)
    figdir = os.path.join(os.path.dirname(report), "figures")
    os.makedirs(figdir, exist_ok=True)
    only = args.only or CASES
    t_start = time.time()

    # Sections of the existing report, by case, so that a run with --only replaces its own
    # sections and keeps the others (each says where its runs and commands came from).
    kept = previous_sections(report) if args.only else {}
    body = []
    here = "; ".join(ln[2:] for ln in machine_lines(r) if ln.startswith("- date:") or
                     ln.startswith("- hywave:"))
    for name in CASES:
        if name not in only:
            if name in kept:
                lines, prov = kept[name]
                body += [f"<!-- case: {name} | {prov} -->"] + lines + [f"<!-- /case: {name} -->"]
            continue
        body.append(f"<!-- case: {name} | {here} -->")
        try:
            if name == "hydrostatic":
                body += validate_hydrostatic(r, figdir)
            elif name == "dambreak":
                body += validate_dambreak(r, figdir)
            elif name == "bem":
                body += validate_bem(r)
            elif name == "sloshing":
                body += validate_sloshing(r, figdir)
            elif name == "channel":
                body += validate_channel(r, figdir)
            elif name == "floating":
                body += validate_floating(r, figdir)
            elif name == "wavemakers":
                body += validate_wavemakers(r, figdir)
            elif name == "damping":
                body += validate_damping(r, figdir)
            elif name == "interface_depth":
                body += validate_interface_depth(r)
            elif name == "interface":
                body += validate_interface(r)
            elif name == "channel_options":
                body += validate_channel_options(r)
            elif name == "long_channel":
                body += validate_long_channel(r, figdir)
            elif name == "absorber":
                body += validate_absorber(r, figdir)
            elif name == "shallow_heights":
                body += validate_shallow_heights(r)
            elif name == "fine_heights":
                body += validate_fine_heights(r)
            elif name == "second_order":
                body += validate_second_order(r, figdir)
        except Exception as e:  # keep the report going; a broken case is a failure
            r.failures.append((name, f"validate.py error: {type(e).__name__}: {e}"))
            body += [f"## {name}", "", f"**validate.py failed on this case**: `{type(e).__name__}: {e}`", ""]
        body.append(f"<!-- /case: {name} -->")

    head = ["<!-- Generated by scripts/validate.py; never edit by hand: rerun the script. -->", "",
            "# hywave validation", "",
            "Generated by `scripts/validate.py`; do not edit by hand.", ""]
    head += machine_lines(r)
    head += [f"- cases: {', '.join(only)}; report written in {fmt_s(time.time() - t_start)} "
             "(including runs made this time)"]
    for k in CASES:
        if k in kept and k not in only:
            head += [f"- section {k} kept from an earlier report ({kept[k][1]}); its runs and "
                     "commands are quoted in it"]
    head += [""]
    if r.failures:
        head += ["**Failed runs:**", ""] + [f"- {n}: {m}" for n, m in r.failures] + [""]
    else:
        head += ["All runs completed (PASS/FAIL of the metrics is given per case).", ""]
    with open(report, "w") as f:
        f.write("\n".join(head + body).rstrip() + "\n")
    print(f"[validate] wrote {os.path.relpath(report, ROOT)} and figures in "
          f"{os.path.relpath(figdir, ROOT)}/")
    if r.failures:
        for n, m in r.failures:
            print(f"validate.py: {n}: {m}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
