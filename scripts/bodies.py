#!/usr/bin/python3
"""Floating-body analysis of a hywave output folder (bodies.csv).

  bodies.py OUTDIR [--build build] [--json]           decay analysis + linear theory per body
  bodies.py OUTDIR --plot FILE.png                     sway / heave / roll time series

Decay: the body's heave (z of G) and roll (theta) are fitted, over the window where the motion
is above 5 % of its first swing, with a damped cosine q_eq + a exp(-zeta w_n t) cos(w_d t + phi),
w_d = w_n sqrt(1 - zeta^2); the natural period is 2 pi / w_n. Theory: tools/hywave_radiation
(the project's frequency-domain radiation BEM) for the hull at rest, in the case's depth, with
the body's mass, inertia and centre of gravity: the natural period where
T = 2 pi sqrt((M + A(2 pi / T)) / C) and the damping ratio B / (2 w (M + A)) there.
"""

import argparse
import json
import os
import subprocess
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import hywave_io  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
COLUMNS = ["t", "body", "x", "z", "theta", "u", "w", "omega", "fx", "fz", "my", "mooring_fx",
           "deck_water"]


def read_bodies(outdir):
    """bodies.csv -> {name: {column: array}} (names from bodies.json)."""
    path = os.path.join(outdir, "bodies.csv")
    header, data = hywave_io.read_csv_table(path)
    with open(os.path.join(outdir, "bodies.json")) as f:
        meta = json.load(f)["bodies"]
    out = {}
    for key, info in meta.items():
        rows = data[data[:, header.index("body")] == int(key)]
        out[info["name"]] = {c: rows[:, i] for i, c in enumerate(header)}
        out[info["name"]]["meta"] = info
    return out


def read_case(outdir):
    import yaml
    with open(os.path.join(outdir, "case.yaml")) as f:
        return yaml.safe_load(f)


def decay_fit(t, q, t_start=0.0, t_end=None, floor=0.05):
    """Damped-cosine fit of a free decay. Returns a dict with the natural and damped periods, the
    damping ratio, the equilibrium, the first swing and the fitted curve; None when the motion
    shows fewer than 1.5 oscillations."""
    from scipy.optimize import curve_fit
    m = t >= t_start
    if t_end is not None:
        m &= t <= t_end
    t, q = t[m], q[m]
    if len(t) < 20:
        return None
    q_end = np.mean(q[t > t[0] + 0.7 * (t[-1] - t[0])])
    dev = q - q_end
    first = np.max(np.abs(dev[: max(3, len(dev) // 4)]))
    # Window: up to the last time the motion exceeds `floor` of its first swing.
    big = np.nonzero(np.abs(dev) > floor * first)[0]
    t_stop = t[big[-1]] if len(big) else t[-1]
    w = t <= t_stop
    # First guess of the frequency from the zero crossings of the deviation.
    s = np.sign(dev[w])
    cross = np.nonzero(s[1:] * s[:-1] < 0)[0]
    if len(cross) < 3:
        return None
    tc = t[w][cross]
    period0 = 2.0 * np.mean(np.diff(tc))

    def model(tt, qe, a, zeta, wn, phi):
        wd = wn * np.sqrt(max(1.0 - zeta ** 2, 1e-6))
        return qe + a * np.exp(-zeta * wn * (tt - t[0])) * np.cos(wd * (tt - t[0]) + phi)

    p0 = [q_end, dev[0] if abs(dev[0]) > 0 else first, 0.05, 2 * np.pi / period0, 0.0]
    try:
        p, _ = curve_fit(model, t[w], q[w], p0=p0, maxfev=20000)
    except RuntimeError:
        return None
    qe, a, zeta, wn, phi = p
    if wn < 0:
        wn = -wn
    zeta = abs(zeta)
    return {"period_natural": 2 * np.pi / wn,
            "period_damped": 2 * np.pi / (wn * np.sqrt(max(1 - zeta ** 2, 1e-6))),
            "zeta": zeta, "equilibrium": qe, "first_swing": first, "t_fit": (t[0], t_stop),
            "zero_crossing_period": period0, "n_crossings": int(len(cross)),
            "t": t[w], "fit": model(t[w], *p)}


def theory(outdir, build="build", body_index=0):
    """Linear natural periods and damping of a body of the run, from tools/hywave_radiation."""
    c = read_case(outdir)
    b = c["bodies"][body_index]
    depth = float(c["geometry"]["channel"]["depth"])
    hull = ";".join(f"{x!r},{z!r}" for x, z in b["hull"])
    tool = os.path.join(ROOT, build, "tools", "hywave_radiation")
    with open(os.path.join(outdir, "bodies.json")) as f:
        mass = float(json.load(f)["bodies"][str(body_index)]["mass"])
    cmd = [tool, "--hull", hull, "--depth", repr(depth), "--mass", repr(mass),
           "--inertia", repr(float(b["inertia"])),
           "--cog", f"{float(b['center_of_gravity'][0])!r},{float(b['center_of_gravity'][1])!r}",
           "--rho", repr(float(c["fluid"]["density"])), "--g", repr(float(c["gravity"])),
           "--natural"]
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)}: {p.stderr.strip()}")
    out = json.loads(p.stdout)
    out["command"] = [os.path.relpath(cmd[0], ROOT)] + cmd[1:]
    return out


def analyse(outdir, build="build"):
    res = {}
    th = theory(outdir, build)
    for name, d in read_bodies(outdir).items():
        r = {"theory": th["natural"], "equilibrium_mass": th.get("equilibrium_mass"),
             "mass": th.get("mass")}
        for dof, col in (("heave", "z"), ("roll", "theta")):
            f = decay_fit(d["t"], d[col])
            if f is None:
                continue
            f = {k: v for k, v in f.items() if k not in ("t", "fit")}
            tn = th["natural"][dof]["period"]
            f["period_error"] = f["period_natural"] / tn - 1.0
            f["zeta_theory"] = th["natural"][dof]["damping_ratio"]
            r[dof] = f
        res[name] = r
    return res


def plot_motions(outdir, png, title=None, reference=None):
    """Sway, heave and roll of every body (like the seed paper's Fig. 11); `reference` is an
    optional {dof: (t, values, label)} to overlay."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    bodies = read_bodies(outdir)
    fig, axes = plt.subplots(4, 1, figsize=(8, 8), sharex=True)
    for name, d in bodies.items():
        x0, z0 = d["x"][0], d["z"][0]
        axes[0].plot(d["t"], 1e3 * (d["x"] - x0), lw=1, label=name)
        axes[1].plot(d["t"], 1e3 * (d["z"] - z0), lw=1)
        axes[2].plot(d["t"], np.degrees(d["theta"]), lw=1)
        axes[3].plot(d["t"], d["deck_water"], lw=1)
    for ax, lab in zip(axes, ["sway [mm]", "heave [mm]", "roll [deg]", "water on deck [kg/m]"]):
        ax.set_ylabel(lab)
        ax.grid(alpha=0.3)
    if reference:
        for k, (t, v, lab) in reference.items():
            axes[k].plot(t, v, "k--", lw=0.8, label=lab)
            axes[k].legend(fontsize=7)
    axes[0].legend(fontsize=7)
    axes[-1].set_xlabel("t [s]")
    if title:
        axes[0].set_title(title)
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    plt.close(fig)


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("outdir")
    ap.add_argument("--build", default="build")
    ap.add_argument("--plot", help="write the motions' time series to this PNG")
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args(argv)
    if a.plot:
        plot_motions(a.outdir, a.plot, title=os.path.basename(os.path.normpath(a.outdir)))
        return 0
    res = analyse(a.outdir, a.build)
    if a.json:
        print(json.dumps(res, indent=2, default=float))
        return 0
    for name, r in res.items():
        print(f"body {name}:")
        for dof in ("heave", "roll"):
            if dof not in r:
                print(f"  {dof}: no decay found")
                continue
            f = r[dof]
            print(f"  {dof}: natural period {f['period_natural']:.4f} s (theory "
                  f"{r['theory'][dof]['period']:.4f} s, {100 * f['period_error']:+.2f} %), "
                  f"damping ratio {f['zeta']:.4f} (theory {f['zeta_theory']:.4f}), "
                  f"equilibrium {f['equilibrium']:.5g}, fit over t = {f['t_fit'][0]:.2f}-"
                  f"{f['t_fit'][1]:.2f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
