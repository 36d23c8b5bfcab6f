#!/usr/bin/python3
"""Render a particle snapshot of a hywave output folder to a PNG.

  render.py OUTDIR [--time T | --frame N] [--field pressure|velocity|kind]
            [--window x0,x1,z0,z1] -o FILE.png

Fluid and wall particles are coloured by the field (velocity: magnitude); dummy particles are
drawn grey. Markers are sized so that a particle covers about one spacing l0 at the plotted
scale. Without --time/--frame the last frame is drawn; --time picks the nearest frame.
"""

import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.colors import BoundaryNorm, ListedColormap  # noqa: E402

import hywave_io  # noqa: E402

KIND_FLUID, KIND_WALL, KIND_DUMMY = 0, 1, 2


def parse_window(text):
    try:
        v = [float(s) for s in text.split(",")]
    except ValueError:
        v = []
    if len(v) != 4 or not (v[0] < v[1] and v[2] < v[3]):
        raise argparse.ArgumentTypeError("--window wants x0,x1,z0,z1 with x0 < x1 and z0 < z1")
    return v


def render(outdir, out_png, time=None, frame=None, field="pressure", window=None, title=None,
           dpi=150, width_in=8.0):
    fr = hywave_io.frame_at(outdir, time=time, frame=frame)
    x, z = fr.x, fr.z
    # A case may leave arrays out of its frames (output.fields): without kind every particle is
    # drawn alike; a missing colouring field is an error worth a clear message.
    kind = fr["kind"].astype(int) if "kind" in fr else np.full(len(x), KIND_FLUID)
    needed = {"pressure": "pressure", "velocity": "velocity", "kind": "kind"}.get(field)
    if needed and needed not in fr:
        raise SystemExit(f"render.py: the frames hold no '{needed}' array (output.fields of the case)")
    spacing = hywave_io.read_case_value(outdir, "spacing")
    name = hywave_io.read_case_value(outdir, "name", os.path.basename(os.path.normpath(outdir)))
    if not isinstance(spacing, float):
        # Fall back to the nearest-neighbour distance of the first particles.
        spacing = float(np.median(np.diff(np.unique(np.round(x, 9)))[:50]))

    if window is None:
        pad = spacing
        window = [x.min() - pad, x.max() + pad, z.min() - pad, z.max() + pad]
    x0, x1, z0, z1 = window

    if field == "pressure":
        values, label, cmap = fr["pressure"], "pressure [Pa]", "viridis"
    elif field == "velocity":
        v = fr["velocity"]
        values, label, cmap = np.hypot(v[:, 0], v[:, 1]), "speed |u| [m/s]", "plasma"
    elif field == "kind":
        values, label = kind, "particle kind"
        cmap = ListedColormap(["tab:blue", "tab:brown", "0.6"])
    else:
        raise ValueError(f"unknown field {field!r}")

    inside = (x >= x0 - spacing) & (x <= x1 + spacing) & (z >= z0 - spacing) & (z <= z1 + spacing)
    aspect = (z1 - z0) / (x1 - x0)
    fig_w = width_in
    ax_w_in = fig_w * 0.72  # roughly the width of the axes once the colour bar is placed
    fig_h = max(2.5, min(12.0, ax_w_in * aspect + 1.3))
    fig, ax = plt.subplots(figsize=(fig_w, fig_h), dpi=dpi)
    ax.set_xlim(x0, x1)
    ax.set_ylim(z0, z1)
    ax.set_aspect("equal")
    fig.canvas.draw()
    # Marker area in points^2 so that the diameter is one spacing at this scale.
    bbox = ax.get_window_extent()
    pts_per_m = min(bbox.width / (x1 - x0), bbox.height / (z1 - z0)) * 72.0 / fig.dpi
    size = (spacing * pts_per_m) ** 2

    colored = inside & ((kind != KIND_DUMMY) | (field == "kind"))
    grey = inside & (kind == KIND_DUMMY) & (field != "kind")
    ax.scatter(x[grey], z[grey], s=size, c="0.7", marker="s", linewidths=0, label="dummy")
    if field == "kind":
        norm = BoundaryNorm([-0.5, 0.5, 1.5, 2.5], 3)
        sc = ax.scatter(x[colored], z[colored], s=size, c=values[colored], cmap=cmap, norm=norm,
                        marker="o", linewidths=0)
        cb = fig.colorbar(sc, ax=ax, ticks=[0, 1, 2], shrink=0.9)
        cb.ax.set_yticklabels(["fluid", "wall", "dummy"])
    else:
        vals = values[colored]
        vmin = float(np.min(vals)) if vals.size else 0.0
        vmax = float(np.max(vals)) if vals.size else 1.0
        if field == "pressure" and vals.size:
            # Robust range: isolated spikes should not wash out the field.
            vmin = max(0.0, vmin) if vmin >= 0 else float(np.percentile(vals, 0.5))
            vmax = float(np.percentile(vals, 99.5))
        if vmax <= vmin:
            vmax = vmin + 1.0
        sc = ax.scatter(x[colored], z[colored], s=size, c=vals, cmap=cmap, vmin=vmin, vmax=vmax,
                        marker="o", linewidths=0)
        cb = fig.colorbar(sc, ax=ax, shrink=0.9, extend="max" if field == "pressure" else "neither")
        cb.set_label(label)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("z [m]")
    if title is None:
        title = f"{name}: t = {fr.time:.3f} s ({field})"
    ax.set_title(title)
    fig.tight_layout()
    os.makedirs(os.path.dirname(os.path.abspath(out_png)), exist_ok=True)
    fig.savefig(out_png)
    plt.close(fig)
    return fr


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("outdir", help="hywave output folder (with particles.pvd)")
    g = ap.add_mutually_exclusive_group()
    g.add_argument("--time", type=float, help="time [s]; the nearest frame is drawn")
    g.add_argument("--frame", type=int, help="frame index in particles.pvd (negative: from the end)")
    ap.add_argument("--field", choices=["pressure", "velocity", "kind"], default="pressure")
    ap.add_argument("--window", type=parse_window, help="x0,x1,z0,z1 in metres")
    ap.add_argument("--title", help="plot title (default: case name and time)")
    ap.add_argument("--dpi", type=int, default=150)
    ap.add_argument("-o", "--output", required=True, help="PNG file to write")
    a = ap.parse_args(argv)
    try:
        fr = render(a.outdir, a.output, time=a.time, frame=a.frame, field=a.field,
                    window=a.window, title=a.title, dpi=a.dpi)
    except (OSError, ValueError) as e:
        print(f"render.py: {e}", file=sys.stderr)
        return 1
    print(f"render.py: wrote {a.output} (t = {fr.time:.4f} s, {os.path.basename(fr.path)})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
