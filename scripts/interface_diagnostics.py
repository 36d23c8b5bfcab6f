#!/usr/bin/python3
"""How consistent a hybrid run's two regions are across the MPS/BEM interface.

    /usr/bin/python3 scripts/interface_diagnostics.py OUTDIR [--period T] [--from T0]
                     [--x X0 X1 DX]

OUTDIR is a hybrid run whose frames hold `kind`, `group`, `velocity` and `pressure` (the
default output.fields) and whose time.output_interval resolves the wave period (10 frames per
period or more). The report:

1. Horizontal velocity u and dynamic pressure P + rho g z at a few stations along the tank: the
   interface row's (the lower region's solution handed to the row) against the fluid layers 1,
   2 and 4 spacings above it, as the amplitude and phase lag of a harmonic fit at the wave's
   period.
   Potential flow is continuous across the interface: the fluid just above should move in phase
   with the row, with an amplitude larger by cosh(k(z + h)) / cosh(k(z_row + h)) only.
2. The interface's energy budget, period by period: the power the MPS pressure sends into the
   lower region, -sum_row (P + rho g z) w l0, against the rate of change of the lower region's
   kinetic energy rho/2 int phi w dx (interface.csv). In a lossless exchange the two agree; their
   difference is energy lost (positive) or made (negative) in the exchange itself.

The period defaults to the wave maker's, or for a standing wave to linear theory's.
"""
import argparse
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import hywave_io  # noqa: E402
import waves  # noqa: E402

RHO, G = 1000.0, 9.81
INTERFACE_GROUP = 0
FLUID, WALL = 0, 1


def harmonic(t, y, omega):
    """Least-squares fit y = A cos(omega t - phase) + c -> (A, phase, c); NaNs are skipped."""
    t, y = np.asarray(t, float), np.asarray(y, float)
    ok = np.isfinite(y)
    if ok.sum() < 4:
        return float("nan"), float("nan"), float("nan")
    c, a, b = waves.harmonic_fit(t[ok], y[ok], omega)
    return float(math.hypot(a, b)), float(math.atan2(b, a)), float(c)


def wrap(a):
    """An angle difference in (-pi, pi]."""
    return (a + math.pi) % (2.0 * math.pi) - math.pi


def energy_budget(t, power_in, e_lower, period):
    """Per whole period from t[0]: (mean power sent into the lower region, rate of change of its
    energy, their difference = loss in the exchange), each in W per metre of width."""
    out = []
    t = np.asarray(t, float)
    k = 0
    while t[0] + (k + 1) * period <= t[-1] + 1e-9:
        s = (t >= t[0] + k * period - 1e-9) & (t <= t[0] + (k + 1) * period + 1e-9)
        ts = t[s]
        span = ts[-1] - ts[0]
        p = float(np.trapz(np.asarray(power_in)[s], ts) / span)
        de = float((np.asarray(e_lower)[s][-1] - np.asarray(e_lower)[s][0]) / span)
        out.append((p, de, p - de))
        k += 1
    return out


def read_run(outdir, xs, layers, t0):
    """Time series at stations xs: the row's u, w, dynamic pressure; each fluid layer's u and
    dynamic pressure (mean over particles within 2.6 spacings of x and half a spacing of the
    layer's height above the row); and per frame the power into the lower region."""
    l0 = float(hywave_io.read_case_value(outdir, "spacing"))
    frames = [(t, p) for t, p in hywave_io.read_pvd(outdir) if t >= t0 - 1e-9]
    rec = {"t": [], "row_u": [], "row_w": [], "row_p": [], "power": []}
    for n in layers:
        rec[f"u{n}"], rec[f"p{n}"] = [], []
    for t, path in frames:
        f = hywave_io.read_vtu(path)
        for name in ("kind", "group", "velocity", "pressure"):
            if name not in f:
                raise SystemExit(f"{path}: the frame has no '{name}' array (see output.fields)")
        kind, group, v = f["kind"], f["group"], f["velocity"]
        pdyn = f["pressure"] + RHO * G * f.z
        row = (kind == WALL) & (group == INTERFACE_GROUP)
        if not row.any():
            raise SystemExit(f"{path}: no interface row (is {outdir} a hybrid run?)")
        o = np.argsort(f.x[row])
        rx = f.x[row][o]
        rz = np.interp(xs, rx, f.z[row][o])
        rec["t"].append(t)
        rec["row_u"].append(np.interp(xs, rx, v[row, 0][o]))
        rec["row_w"].append(np.interp(xs, rx, v[row, 1][o]))
        rec["row_p"].append(np.interp(xs, rx, pdyn[row][o]))
        rec["power"].append(-float(np.sum(pdyn[row] * v[row, 1])) * l0)
        fluid = kind == FLUID
        for n in layers:
            us, ps = [], []
            for x, z0 in zip(xs, rz):
                s = (fluid & (np.abs(f.x - x) < 2.6 * l0) & (f.z > z0 + (n - 0.5) * l0)
                     & (f.z < z0 + (n + 0.5) * l0))
                us.append(v[s, 0].mean() if s.any() else np.nan)
                ps.append(pdyn[s].mean() if s.any() else np.nan)
            rec[f"u{n}"].append(us)
            rec[f"p{n}"].append(ps)
    return l0, {k: np.array(v) for k, v in rec.items()}


def lower_region_energy(outdir, times):
    """rho/2 int phi w dx over the interface at each of `times` (from interface.csv)."""
    cols, a = hywave_io.read_csv_table(os.path.join(outdir, "interface.csv"))
    c = {name: a[:, i] for i, name in enumerate(cols)}
    out = []
    for t in times:
        s = np.abs(c["t"] - t) < 1e-9
        out.append(0.5 * RHO * np.trapz(c["phi"][s] * c["w"][s], c["x"][s]) if s.any() else np.nan)
    return np.array(out)


def default_period(outdir):
    wave_maker = hywave_io.read_case_value(outdir, "wavemaker.period")
    if wave_maker is not None:  # the resolved case has a wavemaker block only when it has one
        return float(wave_maker)
    mode = hywave_io.read_case_value(outdir, "geometry.channel.standing_wave.mode")
    if mode is None:
        raise SystemExit(f"{outdir}: no wave maker and no standing wave: give --period")
    length = float(hywave_io.read_case_value(outdir, "geometry.channel.length"))
    depth = float(hywave_io.read_case_value(outdir, "geometry.channel.depth"))
    k = int(mode) * math.pi / length
    return 2.0 * math.pi / math.sqrt(G * k * math.tanh(k * depth))


LAYERS = (1, 2, 4)


def analyse(outdir, period=None, t0=None, xs=None):
    """Everything the report prints, as a dict: per station the row's and each layer's
    amplitude and phase of u and of the dynamic pressure, potential flow's amplitude ratio of u,
    the mean lag per layer (stations where the row's |u| is over 30 % of its largest), and the
    energy budget per period."""
    period = period or default_period(outdir)
    t0 = t0 if t0 is not None else 2.0 * period
    length = float(hywave_io.read_case_value(outdir, "geometry.channel.length"))
    depth = float(hywave_io.read_case_value(outdir, "geometry.channel.depth"))
    d = float(hywave_io.read_case_value(outdir, "interface.depth"))
    xs = np.asarray(xs if xs is not None else np.linspace(0.1 * length, 0.9 * length, 10))
    l0, r = read_run(outdir, xs, LAYERS, t0)
    t = r["t"]
    if len(t) < 10 or t[-1] - t[0] < period:
        raise SystemExit(f"{outdir}: fewer than one period of frames after t = {t0} s")
    om = 2.0 * math.pi / period
    k = waves.dispersion(period, depth)["k"]
    below = depth - d - 0.5 * l0  # the row stands near z = -d - l0/2
    stations = []
    for j, x in enumerate(xs):
        st = {"x": float(x)}
        st["row_u"] = harmonic(t, r["row_u"][:, j], om)[:2]
        st["row_p"] = harmonic(t, r["row_p"][:, j], om)[:2]
        for n in LAYERS:
            st[f"u{n}"] = harmonic(t, r[f"u{n}"][:, j], om)[:2]
            st[f"p{n}"] = harmonic(t, r[f"p{n}"][:, j], om)[:2]
            st[f"theory{n}"] = math.cosh(k * (below + n * l0)) / math.cosh(k * below)
        stations.append(st)
    largest = max(st["row_u"][0] for st in stations)
    strong = [st for st in stations if st["row_u"][0] > 0.3 * largest]
    mean_lag = {n: float(np.mean([wrap(st[f"u{n}"][1] - st["row_u"][1]) for st in strong]))
                for n in LAYERS}
    mean_ratio = {n: float(np.mean([st[f"u{n}"][0] / st["row_u"][0] for st in strong]))
                  for n in LAYERS}
    e_lower = lower_region_energy(outdir, t)
    budget = energy_budget(t, r["power"], e_lower, period)
    return {"period": period, "k": k, "l0": l0, "t": (float(t[0]), float(t[-1])),
            "stations": stations, "mean_lag": mean_lag, "mean_ratio": mean_ratio,
            "theory_ratio": {n: stations[0][f"theory{n}"] for n in LAYERS},
            "budget": budget, "e_lower_max": float(np.nanmax(e_lower)),
            "mean_loss": float(np.mean([b[2] for b in budget])) if budget else float("nan")}


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("outdir")
    ap.add_argument("--period", type=float, help="wave period [s] (default: from the case)")
    ap.add_argument("--from", dest="t0", type=float, default=None,
                    help="start of the analysis [s] (default: two periods)")
    ap.add_argument("--x", nargs=3, type=float, metavar=("X0", "X1", "DX"),
                    help="stations along the tank [m] (default: 10 over the middle 80 %%)")
    a = ap.parse_args(argv[1:])
    xs = np.arange(a.x[0], a.x[1] + 1e-9, a.x[2]) if a.x else None
    res = analyse(a.outdir, a.period, a.t0, xs)
    print(f"# {a.outdir}: period {res['period']:.4f} s, k {res['k']:.3f} 1/m, l0 {res['l0']} m, "
          f"frames from t = {res['t'][0]:.2f} to {res['t'][1]:.2f} s")
    print()
    print("Horizontal velocity: amplitude [mm/s] and phase lag behind the row's [rad]; "
          "ratio = amplitude over the row's, against potential flow's cosh ratio")
    print()
    print("| x [m] | row |u| | " + " | ".join(f"layer {n}: |u|, lag, ratio (theory)" for n in LAYERS)
          + " |")
    print("|---:|---:|" + "---:|" * len(LAYERS))
    for st in res["stations"]:
        au, pu = st["row_u"]
        cells = [f"{1000 * st[f'u{n}'][0]:.1f}, {wrap(st[f'u{n}'][1] - pu):+.3f}, "
                 f"{st[f'u{n}'][0] / au:.3f} ({st[f'theory{n}']:.3f})" for n in LAYERS]
        print(f"| {st['x']:.3f} | {1000 * au:.1f} | " + " | ".join(cells) + " |")
    print()
    for n in LAYERS:
        print(f"- layer {n}: mean phase lag behind the row {res['mean_lag'][n]:+.3f} rad, mean "
              f"amplitude ratio {res['mean_ratio'][n]:.3f} (potential flow {res['theory_ratio'][n]:.3f}) "
              "(stations where the row's |u| is over 30 % of its largest)")
    print()
    print("Dynamic pressure P + rho g z: amplitude [Pa] and phase lag behind the row's [rad]")
    print()
    print("| x [m] | row | " + " | ".join(f"layer {n}" for n in LAYERS) + " |")
    print("|---:|---:|" + "---:|" * len(LAYERS))
    for st in res["stations"]:
        ap_, pp = st["row_p"]
        cells = [f"{st[f'p{n}'][0]:.1f}, {wrap(st[f'p{n}'][1] - pp):+.3f}" for n in LAYERS]
        print(f"| {st['x']:.3f} | {ap_:.1f} | " + " | ".join(cells) + " |")
    print()
    print("Energy exchanged through the interface, per period [W/m]")
    print()
    print("| period from t [s] | power sent by the MPS pressure | lower region's energy rate | "
          "lost in the exchange |")
    print("|---:|---:|---:|---:|")
    for i, (p, de, loss) in enumerate(res["budget"]):
        print(f"| {res['t'][0] + i * res['period']:.2f} | {p:+.4f} | {de:+.4f} | {loss:+.4f} |")
    print()
    print(f"- mean loss in the exchange: {res['mean_loss']:+.4f} W/m; lower region's largest "
          f"energy {res['e_lower_max']:.4f} J/m")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
