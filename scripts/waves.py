#!/usr/bin/python3
"""Regular-wave analysis of a hywave run: linear dispersion, wavelength and wave height from the
gauge array (probes named eta_<x in mm>).

For each gauge, eta(t) is fitted by least squares with a0 + a cos(wt) + b sin(wt) over a window
that starts when the steady wave train has arrived (end of the ramp + travel at the group
velocity + one period) and ends before the reflection from the far wall returns. The phase
atan2(b, a) grows along the tank as k x; its slope over the gauges gives k and the wavelength.

With --standing, the period of the standing-wave mode a sloshing case starts from
(geometry.channel.standing_wave), from the mode's amplitude in the gauge records.

With --reflection X1,X2, the incident and reflected wave amplitudes and the reflection coefficient
at the gauges nearest x = X1 and X2 by the two-gauge method of Goda & Suzuki (1976), over the
window --window T0,T1 (default: from when the wave reflected at the far wall has passed both
gauges, plus one period, to the end of the record).

With --reflection-array X1,X2, the same from every gauge in x = X1..X2 by least squares over the
array (Mansard & Funke 1980), the wavenumber fitted to the array.

With --second-harmonics X1,X2, the second harmonic of a piston wave over the gauges in x = X1..X2
split into the part bound to the first-order wave and a free wave of frequency 2 omega (what
Madsen's second-order paddle motion, wavemaker.second_order, removes), with the expected values.

With --drift T0,T1 [--x-range X1,X2], the fluid particles' mean horizontal velocity between the
frames nearest T0 and T1, by initial depth, against the Stokes drift of linear theory.

Usage: waves.py OUTDIR [--json] [--standing] [--reflection X1,X2 | --reflection-array X1,X2 |
                --second-harmonics X1,X2 | --drift T0,T1 [--x-range X1,X2]] [--window T0,T1]
"""
import json
import math
import os
import sys

import numpy as np
import scipy.optimize
import yaml

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import hywave_io  # noqa: E402


def dispersion(period, depth, g=9.81):
    """Linear theory: omega^2 = g k tanh(k h). Returns k, wavelength, phase and group speed."""
    omega = 2 * math.pi / period
    k = omega * omega / g  # deep water start
    for _ in range(100):
        f = g * k * math.tanh(k * depth) - omega * omega
        df = g * math.tanh(k * depth) + g * k * depth / math.cosh(k * depth) ** 2
        k_new = k - f / df
        if abs(k_new - k) < 1e-14 * k:
            k = k_new
            break
        k = k_new
    c = omega / k
    kh = k * depth
    cg = 0.5 * c * (1 + 2 * kh / math.sinh(2 * kh))
    return {"k": k, "wavelength": 2 * math.pi / k, "c": c, "cg": cg, "kh": kh}


def stokes3_wavelength(period, depth, height, g=9.81):
    """Wavelength of a Stokes wave of height H to third order (first definition of the phase
    speed: zero Eulerian mean current), for comparing a steep simulated wave with more than
    linear theory:  c^2 = (g/k) tanh(kh) [1 + (ka)^2 (8 + cosh 4kh - 2 tanh^2 kh) / (8 sinh^4 kh)],
    a = H/2 (e.g. Dean & Dalrymple, Water Wave Mechanics, sec. 11.4; Fenton 1985).
    Deep water: omega = sqrt(g k) (1 + (ka)^2 / 2). Solved for k by bisection at fixed omega."""
    omega = 2 * math.pi / period
    a = 0.5 * height

    def residual(k):
        kh = k * depth
        d = (8 + math.cosh(4 * kh) - 2 * math.tanh(kh) ** 2) / (8 * math.sinh(kh) ** 4)
        return g * k * math.tanh(kh) * (1 + (k * a) ** 2 * d) - omega * omega

    k_lin = dispersion(period, depth, g)["k"]
    lo, hi = 0.5 * k_lin, k_lin
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if residual(mid) > 0:
            hi = mid
        else:
            lo = mid
    return 2 * math.pi / (0.5 * (lo + hi))


def harmonics_fit(t, eta, omega, n):
    """Least-squares a0 + sum_{j=1..n} A_j cos(j w t) + B_j sin(j w t) fitted to eta(t) (the
    harmonics together, so that over a window that is not whole periods one's estimate is not
    biased by the others); returns (a0, [A_j + i B_j for j = 1..n])."""
    cols = [np.ones_like(t)]
    for j in range(1, n + 1):
        cols += [np.cos(j * omega * t), np.sin(j * omega * t)]
    coef, *_ = np.linalg.lstsq(np.column_stack(cols), eta, rcond=None)
    return coef[0], [complex(coef[2 * j - 1], coef[2 * j]) for j in range(1, n + 1)]


def harmonic_fit(t, eta, omega):
    """Least-squares a0 + A cos(wt) + B sin(wt) fitted to eta(t); returns (a0, A, B)."""
    a0, (z,) = harmonics_fit(t, eta, omega, 1)
    return a0, z.real, z.imag


def harmonic(t, eta, omega):
    """harmonic_fit's (A, B)."""
    return harmonic_fit(t, eta, omega)[1:]


def harmonics(t, eta, omega, n=3):
    """harmonics_fit's complex amplitudes z_j = A_j + i B_j, j = 1..n."""
    return harmonics_fit(t, eta, omega, n)[1]


def goda_suzuki(t, eta1, eta2, period, dx, depth, g=9.81):
    """Incident and reflected amplitudes of a regular wave from two gauges dx apart (gauge 2 at
    x1 + dx, the incident wave travelling towards +x): Goda & Suzuki (1976), "Estimation of
    incident and reflected waves in random wave experiments", Proc. 15th ICCE, eq. (5)-(6), at
    the single frequency of the wave maker. With eta_j = A_j cos(wt) + B_j sin(wt) (least
    squares over the record) and the linear wavenumber k,
        a_I = sqrt((A2 - A1 cos kdx - B1 sin kdx)^2 + (B2 + A1 sin kdx - B1 cos kdx)^2) / (2 |sin kdx|)
        a_R = sqrt((A2 - A1 cos kdx + B1 sin kdx)^2 + (B2 - A1 sin kdx - B1 cos kdx)^2) / (2 |sin kdx|)
    (complex amplitudes Z_j = A_j + i B_j of e^{-iwt}: Z1 = I + R, Z2 = I e^{ikdx} + R e^{-ikdx}).
    Goda & Suzuki advise 0.05 < dx/L < 0.45, away from the singular dx = n L/2; the result holds
    a "spacing_ok" flag for it. Returns a dict: incident, reflected [m], kr [-], k, dx_over_L."""
    omega = 2 * math.pi / period
    k = dispersion(period, depth, g)["k"]
    a1, b1 = harmonic(np.asarray(t), np.asarray(eta1), omega)
    a2, b2 = harmonic(np.asarray(t), np.asarray(eta2), omega)
    c, s = math.cos(k * dx), math.sin(k * dx)
    den = 2 * abs(s)
    ai = math.hypot(a2 - a1 * c - b1 * s, b2 + a1 * s - b1 * c) / den
    ar = math.hypot(a2 - a1 * c + b1 * s, b2 - a1 * s - b1 * c) / den
    ratio = (dx * k / (2 * math.pi)) % 0.5
    return {"incident": ai, "reflected": ar, "kr": ar / ai if ai > 0 else float("nan"),
            "k": k, "dx_over_L": dx * k / (2 * math.pi), "spacing_ok": 0.05 < ratio < 0.45}


def wave_setup(outdir):
    """The regular-wave channel of a run, from OUTDIR/case.yaml: period, depth, length,
    ramp_periods, g, and the paddle's stroke (None for a plunger) and second_order switch."""
    with open(os.path.join(outdir, "case.yaml")) as f:
        case = yaml.safe_load(f)
    wm = case["wavemaker"]
    ch = case["geometry"]["channel"]
    return {"period": float(wm["period"]), "depth": float(ch["depth"]),
            "length": float(ch["length"]), "ramp_periods": float(wm.get("ramp_periods", 2.0)),
            "g": float(case.get("gravity", 9.81)),
            "stroke": float(wm["stroke"]) if "stroke" in wm else None,
            "second_order": bool(wm.get("second_order", False))}


def reflected_arrival(setup, x, margin_periods):
    """When the steady train, reflected at the right wall, has passed x: ramp + (2 length - x)/c_g
    + margin_periods periods [s] (setup: wave_setup's dict)."""
    period = setup["period"]
    cg = dispersion(period, setup["depth"], setup["g"])["cg"]
    return ((setup["ramp_periods"] + margin_periods) * period
            + (2 * setup["length"] - x) / cg)


def reflection(outdir, x1, x2, window=None):
    """goda_suzuki() at the gauges of OUTDIR nearest x1 and x2, period, depth and tank from its
    case.yaml. Default window: from when the wave reflected at the right wall has passed the
    farther-back gauge (reflected_arrival) plus one period, to the end of the record."""
    w = wave_setup(outdir)
    period, depth, g = w["period"], w["depth"], w["g"]
    pr = hywave_io.read_probes(outdir)
    cols = gauge_columns(pr)
    if len(cols) < 2:
        raise SystemExit("waves.py: --reflection needs a gauge array (gauges: in the case)")
    (xa, na) = min(cols, key=lambda c: abs(c[0] - x1))
    (xb, nb) = min(cols, key=lambda c: abs(c[0] - x2))
    if xa == xb:
        raise SystemExit("waves.py: the two gauges nearest X1 and X2 are the same gauge")
    if xb < xa:
        (xa, na), (xb, nb) = (xb, nb), (xa, na)
    t = pr["t"]
    if window is None:
        window = (reflected_arrival(w, xa, 1.0), t[-1])
    m = (t >= window[0]) & (t <= window[1]) & np.isfinite(pr[na]) & np.isfinite(pr[nb])
    if m.sum() < 20 or window[1] - window[0] < 2 * period:
        raise SystemExit(f"waves.py: the window [{window[0]:.2f}, {window[1]:.2f}] s holds less "
                         f"than two periods of record (ends at {t[-1]:.2f} s); give --window")
    res = goda_suzuki(t[m], pr[na][m], pr[nb][m], period, xb - xa, depth, g)
    res.update({"x1": xa, "x2": xb, "window": [float(window[0]), float(window[1])]})
    return res


def separate_waves(x, z, k):
    """Least-squares incident and reflected complex amplitudes (I, R) of a regular wave from its
    complex harmonic amplitudes z_j at gauges x_j: z_j = I e^{i k x_j} + R e^{-i k x_j} (the
    convention of goda_suzuki). Returns (I, R, rms residual)."""
    x = np.asarray(x, dtype=float)
    M = np.column_stack([np.exp(1j * k * x), np.exp(-1j * k * x)])
    coef, *_ = np.linalg.lstsq(M, np.asarray(z), rcond=None)
    res = np.asarray(z) - M @ coef
    return coef[0], coef[1], float(np.sqrt(np.mean(np.abs(res) ** 2)))


def separate_array(x, z, k_linear, fit_k=True):
    """separate_waves() over a gauge array, with the wavenumber fitted when fit_k: a scan of the
    real k within 20 % of k_linear for the least residual, then Nelder-Mead over the complex
    k + i alpha (alpha: the waves' spatial decay rate, the incident wave decaying towards +x and
    the reflected one towards -x). Returns a dict: incident and reflected amplitudes at the
    array's middle, kr, k, decay_rate, k_linear, residual (rms misfit relative to the incident
    amplitude), kr_uncertainty (residual / sqrt(gauges)), height_decay_per_wavelength
    (1 - H(x + L)/H(x) from decay_rate)."""
    xs = np.asarray(x, dtype=float)
    k = k_linear
    if fit_k:
        ks = np.linspace(0.8 * k_linear, 1.2 * k_linear, 401)
        k0 = ks[int(np.argmin([separate_waves(xs, z, q)[2] for q in ks]))]
        opt = scipy.optimize.minimize(lambda v: separate_waves(xs, z, complex(v[0], v[1]))[2],
                                      [k0, 0.0], method="Nelder-Mead",
                                      options={"xatol": 1e-7 * k_linear, "fatol": 1e-14})
        k = complex(opt.x[0], opt.x[1])
    inc, ref, rms = separate_waves(xs, z, k)
    # at the array's middle (with a decay rate, I and R are the amplitudes at x = 0)
    decay = math.exp(-complex(k).imag * 0.5 * (xs.min() + xs.max()))
    inc_m, ref_m = abs(inc) * decay, abs(ref) / decay
    k_re, alpha = complex(k).real, complex(k).imag
    return {"incident": inc_m, "reflected": ref_m, "kr": ref_m / inc_m, "k": k_re,
            "decay_rate": alpha, "k_linear": k_linear, "residual": rms / inc_m,
            # the least-squares error of R relative to I (scripts/test_waves.py)
            "kr_uncertainty": rms / inc_m / math.sqrt(len(xs)),
            "height_decay_per_wavelength": 1 - math.exp(-2 * math.pi * alpha / k_re)}


def array_gauges(probes, x_lo, x_hi, minimum):
    """The gauge columns [(x, name), ...] of a probes record in [x_lo, x_hi]; at least minimum."""
    cols = [(gx, n) for gx, n in gauge_columns(probes) if x_lo - 1e-9 <= gx <= x_hi + 1e-9]
    if len(cols) < minimum:
        raise SystemExit(f"waves.py: fewer than {minimum} gauges in [{x_lo}, {x_hi}] m")
    return cols


def window_mask(probes, cols, window, period):
    """The samples of a probes record in window (t0, t1), finite at every gauge of cols; the
    window must hold two periods and 20 samples."""
    t = probes["t"]
    m = (t >= window[0] - 1e-9) & (t <= window[1] + 1e-9)
    for _, n in cols:
        m &= np.isfinite(probes[n])
    if m.sum() < 20 or window[1] - window[0] < 2 * period - 1e-9:
        raise SystemExit(f"waves.py: the window [{window[0]:.2f}, {window[1]:.2f}] s holds less "
                         f"than two periods of record (ends at {t[-1]:.2f} s)")
    return m


def gauge_harmonics(probes, cols, mask, omega):
    """Complex harmonic amplitudes a + ib (harmonic()) at frequency omega of the gauges cols
    [(x, name), ...] of a probes record over its samples mask: an array, one per gauge."""
    t = probes["t"][mask]
    return np.array([complex(*harmonic(t, probes[n][mask], omega)) for _, n in cols])


def reflection_array(outdir, x_lo, x_hi, window=None, margin_periods=1.0, fit_k=True):
    """Incident and reflected waves over all gauges of OUTDIR in [x_lo, x_hi], by least squares
    over the array: the multi-gauge form of Goda & Suzuki's two-gauge method (Mansard & Funke
    1980, "The measurement of incident and reflected spectra using a least squares method",
    Proc. 17th ICCE), separate_array(). Each gauge's harmonic amplitude at the wave maker's
    frequency is fitted over the window. With fit_k the complex wavenumber is fitted to the
    array, so that neither the simulation's own wavelength error (with the linear k a phase error
    dk x over the array reads as reflection) nor its height loss along the array counts as
    reflection. Default window: from when the wave reflected at the right wall has passed x_lo
    (reflected_arrival with margin_periods) to the end of the record. Returns separate_array's
    dict with gauges, x_range, span_over_L and window."""
    w = wave_setup(outdir)
    period = w["period"]
    pr = hywave_io.read_probes(outdir)
    cols = array_gauges(pr, x_lo, x_hi, 3)
    t = pr["t"]
    if window is None:
        window = (reflected_arrival(w, x_lo, margin_periods), t[-1])
    m = window_mask(pr, cols, window, period)
    omega = 2 * math.pi / period
    xs = np.array([gx for gx, _ in cols])
    z = gauge_harmonics(pr, cols, m, omega)
    res = separate_array(xs, z, dispersion(period, w["depth"], w["g"])["k"], fit_k)
    res.update({"gauges": len(cols), "x_range": [float(xs.min()), float(xs.max())],
                "span_over_L": float((xs.max() - xs.min()) * res["k"] / (2 * math.pi)),
                "window": [float(window[0]), float(window[1])]})
    return res


def height_history(t, eta, period):
    """Wave height of each wave-maker period: the harmonic amplitude (2 |a + ib|) of eta over
    consecutive windows of one period, with their mid times. Returns (t_mid, H) arrays."""
    omega = 2.0 * math.pi / period
    t_mid, heights = [], []
    t0 = t[0]
    while t0 + period <= t[-1] + 1e-9:
        m = (t >= t0) & (t < t0 + period)
        if np.count_nonzero(m) >= 8:
            a, b = harmonic(t[m], eta[m], omega)
            t_mid.append(t0 + 0.5 * period)
            heights.append(2.0 * math.hypot(a, b))
        t0 += period
    return np.array(t_mid), np.array(heights)


def incident_history(probes, cols, period, k):
    """Incident wave height of each wave-maker period over a gauge array cols [(x, name), ...]:
    per period, the gauges' harmonic amplitudes (gauge_harmonics) split into the incident and the
    reflected wave with the (complex) wavenumber k (separate_waves; k from separate_array over a
    longer window), the incident amplitude at the array's middle, times 2. Against the height of
    single gauges it leaves out the reflected wave and averages the gauges' noise over the array.
    Returns (t_mid, H) arrays."""
    xs = np.array([gx for gx, _ in cols])
    at_middle = math.exp(-complex(k).imag * 0.5 * (xs.min() + xs.max()))
    finite = np.logical_and.reduce([np.isfinite(probes[n]) for _, n in cols])
    omega = 2.0 * math.pi / period
    t_mid, heights = [], []
    t = probes["t"]
    t0 = t[0]
    while t0 + period <= t[-1] + 1e-9:
        m = finite & (t >= t0 - 1e-9) & (t < t0 + period - 1e-9)
        if np.count_nonzero(m) >= 8:
            inc, _, _ = separate_waves(xs, gauge_harmonics(probes, cols, m, omega), k)
            t_mid.append(t0 + 0.5 * period)
            heights.append(2.0 * abs(inc) * at_middle)
        t0 += period
    return np.array(t_mid), np.array(heights)


def linear_trend(t, y):
    """Least-squares line through (t, y): (slope, its standard error from the residuals' scatter,
    n - 2 degrees of freedom)."""
    t, y = np.asarray(t, dtype=float), np.asarray(y, dtype=float)
    slope, icpt = np.polyfit(t, y, 1)
    res = y - (slope * t + icpt)
    se = math.sqrt(np.sum(res ** 2) / (len(t) - 2) / np.sum((t - t.mean()) ** 2))
    return float(slope), se


def stokes_drift(period, depth, amplitude, z, g=9.81):
    """Lagrangian mean velocity of a linear progressive wave of amplitude a at depth z (inviscid,
    no Eulerian mean flow; Stokes 1847): u_s(z) = omega k a^2 cosh(2k(z + h)) / (2 sinh^2(kh))
    [m/s]. Its depth integral is the mass transport omega a^2 / (2 tanh kh) = E / (rho c)."""
    d = dispersion(period, depth, g)
    k, omega = d["k"], 2 * math.pi / period
    z = np.asarray(z, dtype=float)
    return omega * k * amplitude ** 2 * np.cosh(2 * k * (z + depth)) / (2 * math.sinh(k * depth) ** 2)


def current_wavenumber(period, depth, current, g=9.81):
    """Wavenumber of a wave of fixed absolute frequency omega on a uniform current U (Doppler:
    omega = k U + sqrt(g k tanh kh)); U > 0 follows the wave and lengthens it."""
    omega = 2 * math.pi / period
    k = dispersion(period, depth, g)["k"]
    for _ in range(100):
        sig = math.sqrt(g * k * math.tanh(k * depth))
        f = k * current + sig - omega
        dsig = 0.5 * g * (math.tanh(k * depth) + k * depth / math.cosh(k * depth) ** 2) / sig
        k_new = k - f / (current + dsig)
        if abs(k_new - k) < 1e-14 * k:
            return k_new
        k = k_new
    return k


def drift_profile(ids0, x0, z0, ids1, x1, dt, x_range, z_edges):
    """Mean horizontal velocity of the particles of ids0 (positions x0, z0 at the first time)
    over dt, from their horizontal positions x1 at the second time (ids1; particles missing
    there are left out), binned by their first depth in z_edges, for first x in x_range.
    Returns [(z_lo, z_hi, mean velocity or nan, count), ...]. Over a time much longer than a
    period the orbital motion averages out and this is the Lagrangian mean (drift) velocity."""
    later = dict(zip(np.asarray(ids1).tolist(), np.asarray(x1, dtype=float).tolist()))
    x0, z0 = np.asarray(x0, dtype=float), np.asarray(z0, dtype=float)
    inside = (x0 >= x_range[0]) & (x0 < x_range[1])
    rows = []
    for lo, hi in zip(z_edges[:-1], z_edges[1:]):
        sel = np.nonzero(inside & (z0 >= lo) & (z0 < hi))[0]
        d = [later[int(ids0[i])] - x0[i] for i in sel if int(ids0[i]) in later]
        rows.append((lo, hi, float(np.mean(d)) / dt if d else float("nan"), len(d)))
    return rows


def lagrangian_drift(outdir, t0, t1, x_range, dz=0.02):
    """drift_profile() of a run's fluid particles between its frames nearest t0 and t1, in depth
    bands of dz from the bottom to the crest, with the Stokes drift of linear theory at the
    band's middle for the height measured over the gauges in x_range (the window t0..t1). A
    model whose surface particles drift much faster than Stokes carries an Eulerian mean
    current, which lengthens its waves by Doppler (current_wavenumber)."""
    w = wave_setup(outdir)
    a, b = hywave_io.frame_at(outdir, time=t0), hywave_io.frame_at(outdir, time=t1)
    if not b.time > a.time:
        raise SystemExit(f"waves.py: {outdir}: the frames nearest t = {t0:g} and {t1:g} s are both "
                         f"at t = {a.time:g} s; give two times that have frames between them")
    fa = np.asarray(a.arrays["kind"]) == 0
    fb = np.asarray(b.arrays["kind"]) == 0
    top = float(np.max(np.asarray(a.z)[fa]))
    edges = list(np.arange(-w["depth"], top + dz, dz))
    rows = drift_profile(np.asarray(a.arrays["id"])[fa], np.asarray(a.x)[fa], np.asarray(a.z)[fa],
                         np.asarray(b.arrays["id"])[fb], np.asarray(b.x)[fb], b.time - a.time,
                         x_range, edges)
    pr = hywave_io.read_probes(outdir)
    cols = array_gauges(pr, x_range[0], x_range[1], 1)
    m = (pr["t"] >= a.time) & (pr["t"] <= b.time)
    omega = 2 * math.pi / w["period"]
    amp = float(np.mean(np.abs(gauge_harmonics(pr, cols, m, omega))))
    out = []
    k = dispersion(w["period"], w["depth"], w["g"])["k"]
    h = w["depth"]
    mids = np.minimum([0.5 * (lo + hi) for lo, hi, _, _ in rows], 0.0)
    stokes = stokes_drift(w["period"], h, amp, mids, w["g"])
    current, any_band = 0.0, False
    for (lo, hi, u, n), zm, us in zip(rows, mids, stokes):
        out.append({"z_lo": lo, "z_hi": hi, "u": u, "count": n, "stokes": float(us)})
        if n and lo < 0.0:
            # Stewart & Joy (1974): a weak sheared current U(z) Doppler-shifts the wave as a
            # uniform one of 2k int U cosh(2k(z + h)) dz / sinh(2kh) over the depth (the weight
            # integrates to 1); depths without particles (a hybrid run's lower region, potential
            # flow) carry no mean current
            wz = 2 * k * math.cosh(2 * k * (zm + h)) / math.sinh(2 * k * h) * (min(hi, 0.0) - lo)
            current += (u - us) * wz
            any_band = True
    current = current if any_band else float("nan")
    k_cur = current_wavenumber(w["period"], h, current, w["g"]) if np.isfinite(current) else current
    return {"t0": a.time, "t1": b.time, "x_range": list(x_range), "amplitude": amp,
            "bands": out, "eulerian_current": current, "k_current_over_linear": k_cur / k}


def piston_transfer(kh):
    """Biesel's H/S of a piston (src/hywave/wavemakers/linear_theory.hpp, eq. 2)."""
    return 2 * (math.cosh(2 * kh) - 1) / (math.sinh(2 * kh) + 2 * kh)


def madsen_amplitude(kh, height, depth):
    """Madsen's (1971) second-order piston amplitude B [m] for the first-order wave of height
    H (src/hywave/wavemakers/second_order.hpp, eq. 1)."""
    return (height ** 2 / (32 * depth)
            * (3 * math.cosh(kh) / math.sinh(kh) ** 3 - 2 / piston_transfer(kh)))


def stokes_second_harmonic(k, amplitude, depth):
    """Bound second-harmonic amplitude of Stokes' second-order wave (second_order.hpp, eq. 2)."""
    kh = k * depth
    return (0.25 * k * amplitude ** 2 * math.cosh(kh) * (2 + math.cosh(2 * kh))
            / math.sinh(kh) ** 3)


def separate_second_harmonic(x, z2, k_bound, k_free):
    """Least-squares bound and free complex amplitudes (Ab, Af) of the second harmonic from its
    complex amplitudes z2_j at gauges x_j: z2_j = Ab e^{i k_bound x_j} + Af e^{i k_free x_j}
    (the convention of harmonic(): a wave a cos(kx - wt) has z = a e^{ikx}). Returns (Ab, Af,
    rms residual)."""
    x = np.asarray(x, dtype=float)
    M = np.column_stack([np.exp(1j * k_bound * x), np.exp(1j * k_free * x)])
    coef, *_ = np.linalg.lstsq(M, np.asarray(z2), rcond=None)
    res = np.asarray(z2) - M @ coef
    return coef[0], coef[1], float(np.sqrt(np.mean(np.abs(res) ** 2)))


def second_harmonics(outdir, x_lo, x_hi, window=None, margin_periods=2.0):
    """The second harmonic of a regular piston wave over the gauges of OUTDIR in [x_lo, x_hi],
    split into the part bound to the first-order wave (wavenumber 2 k1, k1 fitted to the
    array's first harmonic by separate_array) and a free wave of frequency 2 omega (its linear
    wavenumber k2, 4 omega^2 = g k2 tanh k2 h): the free part is what Madsen's second-order
    paddle motion removes. Default window: from when the slowest part, the free second
    harmonic's front (group velocity at 2 omega), has passed x_hi after the ramp, plus
    margin_periods, to the end of the record, trimmed to whole periods. Returns a dict: gauges,
    x_range, window, a1 (first-harmonic incident amplitude), k1_over_linear, bound, free (the
    amplitudes |Ab|, |Af|, at x = 0), free_phase (arg Af/Ab [rad]; a first-order piston's
    free wave starts in antiphase), residual (rms misfit / |Ab|), z2_min, z2_max (the second
    harmonic's amplitude range along the array), bound_stokes (Stokes' a2 for a1), k1, k2,
    and from the case: second_order, B (Madsen's amplitude for the stroke's Biesel height),
    free_first_order (the free wave Madsen's theory expects without the correction: the piston
    transfer at 2 omega times B) and free_expected (that, or 0 with the correction)."""
    w = wave_setup(outdir)
    if w["stroke"] is None:
        raise SystemExit("waves.py: second harmonics need a piston wave maker (the case has no "
                         "stroke)")
    period, depth, g = w["period"], w["depth"], w["g"]
    first = dispersion(period, depth, g)
    second = dispersion(period / 2, depth, g)
    pr = hywave_io.read_probes(outdir)
    cols = array_gauges(pr, x_lo, x_hi, 4)
    t = pr["t"]
    if window is None:
        t0 = (w["ramp_periods"] + margin_periods) * period + x_hi / second["cg"]
        n = math.floor((t[-1] - t0) / period + 1e-9)
        window = (t[-1] - n * period, t[-1])
    m = window_mask(pr, cols, window, period)
    omega = 2 * math.pi / period
    xs = np.array([gx for gx, _ in cols])
    z = np.array([harmonics(t[m], pr[name][m], omega) for _, name in cols])
    lin = separate_array(xs, z[:, 0], first["k"], fit_k=True)
    k1 = lin["k"]
    bound, free, rms = separate_second_harmonic(xs, z[:, 1], 2 * k1, second["k"])
    kh = first["kh"]
    B = madsen_amplitude(kh, piston_transfer(kh) * w["stroke"], depth)
    free_first_order = piston_transfer(second["kh"]) * B
    return {"gauges": len(cols), "x_range": [float(xs.min()), float(xs.max())],
            "window": [float(window[0]), float(window[1])],
            "a1": lin["incident"], "k1": k1, "k1_over_linear": k1 / first["k"],
            "k2": second["k"], "bound": abs(bound), "free": abs(free),
            "free_phase": float(np.angle(free / bound)), "residual": rms / abs(bound),
            "z2_min": float(np.min(np.abs(z[:, 1]))), "z2_max": float(np.max(np.abs(z[:, 1]))),
            "bound_stokes": stokes_second_harmonic(first["k"], lin["incident"], depth),
            "second_order": w["second_order"], "B": B, "free_first_order": free_first_order,
            "free_expected": 0.0 if w["second_order"] else free_first_order,
            "x": xs.tolist(), "z2": [abs(v) for v in z[:, 1]]}


def gauge_columns(probes):
    cols = []
    for name in probes:
        if name.startswith("eta_") and name[4:].isdigit():
            cols.append((int(name[4:]) / 1000.0, name))
    return sorted(cols)


def height_decay(xs, hs, wavelength):
    """1 - H(x + L)/H(x) from a least-squares fit of log H along the gauges at xs [m] (heights
    hs > 0), per wavelength L [m]: the height lost per wavelength (negative: the wave grows)."""
    slope, _ = np.polyfit(xs, np.log(hs), 1)
    return float(1 - math.exp(slope * wavelength))


def analyse(outdir, period, depth, length, ramp_periods, g=9.81, margin_periods=1.0,
            until_end=False):
    """Per-gauge sinusoid fits and the wavelength and height decay along the gauge array. Each
    gauge's window runs from the steady train's arrival (ramp + travel at the group velocity +
    margin_periods) to the return of the far wall's reflection, or with until_end to the end of
    the record (a tank with an absorbing zone, whose small reflection is then inside the windows:
    measure it with reflection())."""
    pr = hywave_io.read_probes(outdir)
    t = pr["t"]
    theory = dispersion(period, depth, g)
    cg = theory["cg"]
    omega = 2 * math.pi / period
    rows = []
    for x, name in gauge_columns(pr):
        t0 = ramp_periods * period + x / cg + margin_periods * period
        t1 = t[-1] if until_end else min(t[-1], (2 * length - x) / cg - 0.5 * period)
        m = (t >= t0) & (t <= t1) & np.isfinite(pr[name])
        if t1 - t0 < 2 * period or m.sum() < 20:
            continue
        tt, ee = t[m], pr[name][m]
        A = np.column_stack([np.ones_like(tt), np.cos(omega * tt), np.sin(omega * tt)])
        coef, *_ = np.linalg.lstsq(A, ee, rcond=None)
        amp = math.hypot(coef[1], coef[2])
        rows.append({"x": x, "t0": t0, "t1": t1, "amplitude": amp, "height": 2 * amp,
                     "phase": math.atan2(coef[2], coef[1]), "mean": coef[0],
                     "crest_to_trough": float(np.max(ee) - np.min(ee))})
    result = {"theory": theory, "gauges": rows, "period": period, "depth": depth}
    if len(rows) >= 3:
        xs = np.array([r["x"] for r in rows])
        ph = np.unwrap(np.array([r["phase"] for r in rows]))
        k, b = np.polyfit(xs, ph, 1)
        resid = ph - (k * xs + b)
        result["k"] = float(k)
        result["wavelength"] = float(2 * math.pi / k) if k > 0 else float("nan")
        result["wavelength_error"] = result["wavelength"] / theory["wavelength"] - 1
        result["phase_rms_residual"] = float(np.sqrt(np.mean(resid ** 2)))
        result["x_range"] = [float(xs.min()), float(xs.max())]
        # Height decay: linear fit of log(H) along x, expressed per wavelength.
        hs = np.array([r["height"] for r in rows])
        result["mean_height"] = float(hs.mean())
        if np.all(hs > 0):
            result["height_decay_per_wavelength"] = height_decay(xs, hs, theory["wavelength"])
            # Nonlinear share of the wavelength: third-order Stokes at the mean measured height.
            lam3 = stokes3_wavelength(period, depth, float(hs.mean()), g)
            result["stokes3_wavelength"] = lam3
            result["wavelength_error_stokes3"] = result["wavelength"] / lam3 - 1
    return result


def standing_wave(outdir, mode, length, depth, g=9.81):
    """Period of a standing-wave mode from the gauge array: the mode's amplitude
    a(t) = least-squares coefficient of cos(mode pi x / length) in the gauge records, then the
    single frequency whose sinusoid fits a(t) best. Returns measured and linear-theory periods."""
    pr = hywave_io.read_probes(outdir)
    t = pr["t"]
    cols = gauge_columns(pr)
    xs = np.array([x for x, _ in cols])
    E = np.column_stack([pr[name] for _, name in cols])
    ok = np.all(np.isfinite(E), axis=1)
    t, E = t[ok], E[ok]
    k = mode * math.pi / length
    M = np.column_stack([np.ones_like(xs)] +
                        [np.cos(m * math.pi * xs / length) for m in range(1, max(6, mode + 2))])
    amp = np.linalg.lstsq(M, E.T, rcond=None)[0][mode]
    omega_th = math.sqrt(g * k * math.tanh(k * depth))
    best = None
    for om in np.linspace(0.7 * omega_th, 1.3 * omega_th, 3001):
        X = np.column_stack([np.ones_like(t), np.cos(om * t), np.sin(om * t)])
        c, *_ = np.linalg.lstsq(X, amp, rcond=None)
        r = float(np.sum((X @ c - amp) ** 2))
        if best is None or r < best[0]:
            best = (r, om, math.hypot(c[1], c[2]))
    return {"period": 2 * math.pi / best[1], "period_theory": 2 * math.pi / omega_th,
            "period_error": omega_th / best[1] - 1, "amplitude": best[2],
            "rms_misfit": math.sqrt(best[0] / len(t)), "t": t, "mode_amplitude": amp}


def standing_wave_run(outdir):
    """standing_wave() for a sloshing run, its mode, tank and gravity read from OUTDIR/case.yaml."""
    with open(os.path.join(outdir, "case.yaml")) as f:
        case = yaml.safe_load(f)
    ch = case["geometry"]["channel"]
    mode = int(ch.get("standing_wave", {}).get("mode", 1))
    res = standing_wave(outdir, mode, float(ch["length"]), float(ch["depth"]),
                        float(case.get("gravity", 9.81)))
    res["mode"] = mode
    return res


def pressure_residuals(x, z, p, x_range, z_range, box=0.1):
    """One frame's particles (x, z [m], pressure p [Pa]): those with x and z in the ranges are
    split into boxes `box` wide along x; in each box p is fitted with a quadratic in (x, z) (the
    wave's and the hydrostatic pressure are smooth on that scale). Returns the residuals."""
    sel = (x >= x_range[0]) & (x <= x_range[1]) & (z >= z_range[0]) & (z <= z_range[1])
    x, z, p = x[sel], z[sel], p[sel]
    res = []
    for xb in np.arange(x_range[0], x_range[1], box):
        m = (x >= xb) & (x < xb + box)
        if m.sum() < 12:
            continue
        dx, dz = x[m] - (xb + 0.5 * box), z[m] - z[m].mean()
        A = np.column_stack([np.ones_like(dx), dx, dz, dx * dz, dx * dx, dz * dz])
        coef, *_ = np.linalg.lstsq(A, p[m], rcond=None)
        res.append(p[m] - A @ coef)
    return np.concatenate(res) if res else np.zeros(0)


def pressure_noise(outdir, x_range, z_range, t0, t1=None, box=0.1):
    """Particle pressure noise of a run: the RMS [Pa] of pressure_residuals of the fluid particles
    over every frame between t0 and t1 [s] (nan: no data)."""
    res = []
    for tf, path in hywave_io.read_pvd(outdir):
        if tf < t0 or (t1 is not None and tf > t1):
            continue
        f = hywave_io.read_vtu(path)
        fl = f["kind"] == 0
        res.append(pressure_residuals(f.x[fl], f.z[fl], f["pressure"][fl], x_range, z_range, box))
    r = np.concatenate(res) if res else np.zeros(0)
    return float(np.sqrt(np.mean(r ** 2))) if r.size else float("nan")


def analyse_run(outdir, margin_periods=1.0, until_end=False):
    w = wave_setup(outdir)
    return analyse(outdir, w["period"], w["depth"], w["length"], w["ramp_periods"], w["g"],
                   margin_periods, until_end)


def pair_argument(argv, flag):
    """The two numbers "A,B" after flag in argv, or None without the flag."""
    if flag not in argv:
        return None
    a, b = (float(v) for v in argv[argv.index(flag) + 1].split(","))
    return a, b


def main(argv):
    if len(argv) < 2:
        print(__doc__)
        return 2
    if "--second-harmonics" in argv:
        r = second_harmonics(argv[1], *pair_argument(argv, "--second-harmonics"),
                             pair_argument(argv, "--window"))
        if "--json" in argv:
            print(json.dumps(r, indent=2))
            return 0
        print(f"{r['gauges']} gauges at x = {r['x_range'][0]:.3f}-{r['x_range'][1]:.3f} m, window "
              f"[{r['window'][0]:.2f}, {r['window'][1]:.2f}] s: first harmonic {1e3 * r['a1']:.2f} "
              f"mm (k {100 * (r['k1_over_linear'] - 1):+.2f} % from linear theory); second "
              f"harmonic bound {1e3 * r['bound']:.3f} mm (Stokes {1e3 * r['bound_stokes']:.3f}), "
              f"free {1e3 * r['free']:.3f} mm (Madsen: {1e3 * r['free_expected']:.3f}; second_order "
              f"{'on' if r['second_order'] else 'off'}), free phase "
              f"{math.degrees(r['free_phase']):+.0f} deg, residual {100 * r['residual']:.0f} %")
        return 0
    if "--drift" in argv:
        t0, t1 = pair_argument(argv, "--drift")
        xr = pair_argument(argv, "--x-range") or (0.0, float("inf"))
        r = lagrangian_drift(argv[1], t0, t1, xr)
        if "--json" in argv:
            print(json.dumps(r, indent=2))
            return 0
        print(f"fluid particles' mean horizontal velocity, frames t = {r['t0']:.2f}-{r['t1']:.2f} s, "
              f"x in [{xr[0]:g}, {xr[1]:g}) m; Stokes drift for the gauges' amplitude "
              f"{1e3 * r['amplitude']:.2f} mm:")
        for b in r["bands"]:
            if b["count"]:
                print(f"  z {b['z_lo']:+.3f} to {b['z_hi']:+.3f} m: {1e3 * b['u']:+7.2f} mm/s "
                      f"(Stokes {1e3 * b['stokes']:+6.2f}; {b['count']} particles)")
        print(f"Eulerian mean (drift - Stokes) weighted as the wave feels it (Stewart & Joy 1974): "
              f"{1e3 * r['eulerian_current']:+.2f} mm/s; on it linear theory's k would be "
              f"{100 * (r['k_current_over_linear'] - 1):+.2f} % off the still-water k")
        return 0
    if "--reflection-array" in argv:
        r = reflection_array(argv[1], *pair_argument(argv, "--reflection-array"),
                             pair_argument(argv, "--window"))
        if "--json" in argv:
            print(json.dumps(r, indent=2))
            return 0
        print(f"{r['gauges']} gauges at x = {r['x_range'][0]:.3f}-{r['x_range'][1]:.3f} m "
              f"({r['span_over_L']:.2f} wavelengths), window [{r['window'][0]:.2f}, "
              f"{r['window'][1]:.2f}] s: incident H = {2e3 * r['incident']:.2f} mm, reflected H = "
              f"{2e3 * r['reflected']:.2f} mm, Kr = {r['kr']:.3f}; k = {r['k']:.4f} 1/m "
              f"({100 * (r['k'] / r['k_linear'] - 1):+.2f} % from linear theory), height decay "
              f"{100 * r['height_decay_per_wavelength']:+.2f} % per wavelength, residual "
              f"{100 * r['residual']:.1f} % of the incident amplitude")
        return 0
    if "--reflection" in argv:
        r = reflection(argv[1], *pair_argument(argv, "--reflection"),
                       pair_argument(argv, "--window"))
        if "--json" in argv:
            print(json.dumps(r, indent=2))
            return 0
        print(f"Goda & Suzuki at x = {r['x1']:.3f} and {r['x2']:.3f} m (dx/L = {r['dx_over_L']:.3f}"
              f"{'' if r['spacing_ok'] else ', outside 0.05-0.45: unreliable'}), window "
              f"[{r['window'][0]:.2f}, {r['window'][1]:.2f}] s: incident H = "
              f"{2e3 * r['incident']:.2f} mm, reflected H = {2e3 * r['reflected']:.2f} mm, "
              f"Kr = {r['kr']:.3f}")
        return 0
    if "--standing" in argv:
        r = standing_wave_run(argv[1])
        print(f"standing wave mode {r['mode']}: period {r['period']:.4f} s, linear theory "
              f"{r['period_theory']:.4f} s (error {100 * r['period_error']:+.2f} %), "
              f"amplitude {1e3 * r['amplitude']:.2f} mm")
        return 0
    res = analyse_run(argv[1])
    if "--json" in argv:
        print(json.dumps(res, indent=2))
        return 0
    th = res["theory"]
    print(f"linear theory: L = {th['wavelength']:.4f} m, kh = {th['kh']:.3f}, cg = {th['cg']:.3f} m/s")
    for r in res["gauges"]:
        print(f"  x = {r['x']:.2f} m  H = {1e3 * r['height']:.2f} mm  window [{r['t0']:.1f}, {r['t1']:.1f}] s")
    if "wavelength" in res:
        print(f"simulated: L = {res['wavelength']:.4f} m over x in {res['x_range']} "
              f"(error {100 * res['wavelength_error']:+.2f} %, phase rms residual "
              f"{res['phase_rms_residual']:.3f} rad)")
        if "stokes3_wavelength" in res:
            print(f"third-order Stokes at the mean height {1e3 * res['mean_height']:.1f} mm: "
                  f"L = {res['stokes3_wavelength']:.4f} m (error {100 * res['wavelength_error_stokes3']:+.2f} %)")
        if "height_decay_per_wavelength" in res:
            print(f"height decay: {100 * res['height_decay_per_wavelength']:.2f} % per wavelength")
    else:
        print("not enough gauges with a clean window")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
