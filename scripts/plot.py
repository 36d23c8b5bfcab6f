#!/usr/bin/python3
"""PNG plots of every time series a hywave run wrote.

  plot.py OUTDIR -o DIR

- probes.csv: pressure probes in one figure [Pa], elevation probes in another [mm] (a gauge
  array of more than 8 gauges as a space-time map, x against t, colour the elevation), the
  surge front [m];
- interface.csv (hybrid runs): the interface potential along x at a few times, and as a
  space-time map;
- bodies.csv: sway, heave, roll and water on deck of every body (scripts/bodies.py).
Every axis is labelled with its unit; the files written are listed on stdout.
"""

import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import hywave_io  # noqa: E402


def _save(fig, path, written):
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    written.append(path)


def plot_probes(outdir, dest, written):
    if not os.path.exists(os.path.join(outdir, "probes.csv")):
        return
    pr = hywave_io.read_probes(outdir)
    defs = {d["name"]: d for d in hywave_io.read_probe_defs(outdir)}
    t = pr["t"]
    by_kind = {}
    for name, d in defs.items():
        if name in pr:
            by_kind.setdefault(d["kind"], []).append(name)
    if by_kind.get("pressure"):
        fig, ax = plt.subplots(figsize=(8, 3.5))
        for n in by_kind["pressure"]:
            ax.plot(t, pr[n], lw=1, label=f"{n} (x = {defs[n]['x']:g} m, z = {defs[n]['z']:g} m)")
        ax.set_xlabel("t [s]")
        ax.set_ylabel("pressure [Pa]")
        ax.legend(fontsize=7)
        ax.grid(alpha=0.3)
        _save(fig, os.path.join(dest, "probes_pressure.png"), written)
    names = by_kind.get("elevation", [])
    if names:
        xs = np.array([defs[n]["x"] for n in names])
        order = np.argsort(xs)
        names = [names[i] for i in order]
        xs = xs[order]
        if len(names) > 8:
            eta = np.array([pr[n] for n in names])  # gauges x time
            fig, ax = plt.subplots(figsize=(8, 4))
            lim = np.nanpercentile(np.abs(eta), 99.5) * 1e3 or 1.0
            im = ax.pcolormesh(t, xs, 1e3 * eta, cmap="RdBu_r", vmin=-lim, vmax=lim,
                               shading="nearest")
            fig.colorbar(im, ax=ax).set_label("elevation [mm]")
            ax.set_xlabel("t [s]")
            ax.set_ylabel("x [m]")
            ax.set_title("free-surface elevation at the gauges")
            _save(fig, os.path.join(dest, "probes_elevation_map.png"), written)
            picks = [names[i] for i in np.linspace(0, len(names) - 1, 4).astype(int)]
        else:
            picks = names
        fig, ax = plt.subplots(figsize=(8, 3.5))
        for n in picks:
            ax.plot(t, 1e3 * pr[n], lw=1, label=f"{n} (x = {defs[n]['x']:g} m)")
        ax.set_xlabel("t [s]")
        ax.set_ylabel("elevation [mm]")
        ax.legend(fontsize=7)
        ax.grid(alpha=0.3)
        _save(fig, os.path.join(dest, "probes_elevation.png"), written)
    if by_kind.get("front"):
        fig, ax = plt.subplots(figsize=(8, 3.5))
        for n in by_kind["front"]:
            ax.plot(t, pr[n], lw=1, label=n)
        ax.set_xlabel("t [s]")
        ax.set_ylabel("front position x [m]")
        ax.legend(fontsize=7)
        ax.grid(alpha=0.3)
        _save(fig, os.path.join(dest, "probes_front.png"), written)


def plot_interface(outdir, dest, written):
    path = os.path.join(outdir, "interface.csv")
    if not os.path.exists(path):
        return
    _, data = hywave_io.read_csv_table(path)
    if data.size == 0:
        return
    t, x, phi = data[:, 0], data[:, 1], data[:, 2]
    times = np.unique(t)
    nodes = np.sum(t == times[0])
    if len(t) != nodes * len(times):
        return
    X = x.reshape(len(times), nodes)
    P = phi.reshape(len(times), nodes)
    fig, ax = plt.subplots(figsize=(8, 3.5))
    for k in np.linspace(0, len(times) - 1, min(5, len(times))).astype(int):
        ax.plot(X[k], P[k], lw=1, label=f"t = {times[k]:.2f} s")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("interface potential [m^2/s]")
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    _save(fig, os.path.join(dest, "interface_potential.png"), written)
    fig, ax = plt.subplots(figsize=(8, 4))
    lim = np.nanpercentile(np.abs(P), 99.5) or 1.0
    im = ax.pcolormesh(X[0], times, P, cmap="RdBu_r", vmin=-lim, vmax=lim, shading="nearest")
    fig.colorbar(im, ax=ax).set_label("potential [m^2/s]")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("t [s]")
    ax.set_title("interface potential (seed paper, Fig. 7)")
    _save(fig, os.path.join(dest, "interface_potential_map.png"), written)


def plot_bodies(outdir, dest, written):
    if not os.path.exists(os.path.join(outdir, "bodies.csv")):
        return
    import bodies
    path = os.path.join(dest, "bodies.png")
    bodies.plot_motions(outdir, path, title=os.path.basename(os.path.normpath(outdir)))
    written.append(path)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("outdir", help="hywave output folder")
    ap.add_argument("-o", "--output", required=True, help="folder for the PNG files")
    a = ap.parse_args(argv)
    if not os.path.exists(os.path.join(a.outdir, "summary.json")) and \
            not os.path.exists(os.path.join(a.outdir, "probes.csv")):
        print(f"plot.py: {a.outdir}: not a hywave output folder (no probes.csv)", file=sys.stderr)
        return 1
    os.makedirs(a.output, exist_ok=True)
    written = []
    try:
        plot_probes(a.outdir, a.output, written)
        plot_interface(a.outdir, a.output, written)
        plot_bodies(a.outdir, a.output, written)
    except (OSError, ValueError) as e:
        print(f"plot.py: {e}", file=sys.stderr)
        return 1
    for w in written:
        print(f"plot.py: wrote {w}")
    if not written:
        print("plot.py: the run wrote no time series", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
