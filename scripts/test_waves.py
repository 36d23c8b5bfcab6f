#!/usr/bin/python3
"""Tests of scripts/waves.py on synthetic records (run by ctest -L unit)."""
import math
import os
import sys
import unittest

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import waves  # noqa: E402


class GodaSuzuki(unittest.TestCase):
    def synthetic(self, a_i, a_r, dx, period=1.3, depth=0.4, phase_r=0.7, noise=0.0):
        k = waves.dispersion(period, depth)["k"]
        w = 2 * math.pi / period
        t = np.arange(0.0, 20 * period, 0.01)
        x1, x2 = 2.0, 2.0 + dx

        def eta(x):
            return (a_i * np.cos(k * x - w * t + 0.3) + a_r * np.cos(k * x + w * t + phase_r)
                    + 0.002 + noise * np.sin(5.3 * w * t + x))
        return t, eta(x1), eta(x2), period, depth

    def test_recovers_incident_and_reflected_amplitudes(self):
        for a_i, a_r, dx, ph in [(0.02, 0.004, 0.3, 0.7), (0.015, 0.0, 0.5, 0.0),
                                 (0.01, 0.009, 0.2, 2.5), (0.03, 0.0015, 0.7, -1.2)]:
            t, e1, e2, period, depth = self.synthetic(a_i, a_r, dx, phase_r=ph)
            r = waves.goda_suzuki(t, e1, e2, period, dx, depth)
            self.assertTrue(r["spacing_ok"], r)
            self.assertAlmostEqual(r["incident"] / a_i, 1.0, delta=0.01)
            self.assertLess(abs(r["reflected"] - a_r), 0.01 * a_i)
            if a_r > 0:
                self.assertAlmostEqual(r["reflected"] / a_r, 1.0, delta=0.01)
                self.assertAlmostEqual(r["kr"], a_r / a_i, delta=0.01 * a_r / a_i)

    def test_direction_matters(self):
        # A wave travelling towards -x is all "reflected".
        t, e1, e2, period, depth = self.synthetic(0.0, 0.02, 0.3)
        r = waves.goda_suzuki(t, e1, e2, period, 0.3, depth)
        self.assertLess(r["incident"], 1e-4)
        self.assertAlmostEqual(r["reflected"], 0.02, delta=2e-4)

    def test_higher_harmonic_noise_is_rejected(self):
        t, e1, e2, period, depth = self.synthetic(0.02, 0.005, 0.3, noise=0.003)
        r = waves.goda_suzuki(t, e1, e2, period, 0.3, depth)
        self.assertAlmostEqual(r["incident"] / 0.02, 1.0, delta=0.01)
        self.assertAlmostEqual(r["reflected"] / 0.005, 1.0, delta=0.01)

    def test_singular_spacing_is_flagged(self):
        period, depth = 1.3, 0.4
        half = waves.dispersion(period, depth)["wavelength"] / 2
        t, e1, e2, _, _ = self.synthetic(0.02, 0.004, half * 1.01)
        self.assertFalse(waves.goda_suzuki(t, e1, e2, period, half * 1.01, depth)["spacing_ok"])


class ReflectionArray(unittest.TestCase):
    """waves.separate_array on synthetic gauge arrays: a wave whose wavenumber is 3 % off
    linear theory and which loses 4 % of its height per wavelength, with a 4 % reflection."""

    def amplitudes(self, kr, dk=0.03, loss=0.04, noise=0.0, seed=0):
        period, depth = 0.79, 0.3
        k_lin = waves.dispersion(period, depth)["k"]
        k = k_lin * (1 + dk)
        alpha = -math.log(1 - loss) * k / (2 * math.pi)  # amplitude decay rate [1/m]
        x = np.arange(0.6, 1.55 + 1e-9, 0.05)
        xm = 0.5 * (x.min() + x.max())
        inc = 0.015 * np.exp(1j * k * x - alpha * (x - xm))
        ref = kr * 0.015 * np.exp(-1j * k * x + alpha * (x - xm) + 1.1j)
        rng = np.random.default_rng(seed)
        z = inc + ref + noise * (rng.standard_normal(x.size) + 1j * rng.standard_normal(x.size))
        return x, z, k_lin, k, alpha

    def test_recovers_reflection_wavenumber_and_decay(self):
        for kr in (0.0, 0.02, 0.04, 0.1):
            x, z, k_lin, k, alpha = self.amplitudes(kr)
            r = waves.separate_array(x, z, k_lin)
            self.assertAlmostEqual(r["kr"], kr, delta=1e-4)
            self.assertAlmostEqual(r["incident"], 0.015, delta=1e-6)
            self.assertAlmostEqual(r["k"] / k, 1.0, delta=1e-5)
            self.assertAlmostEqual(r["decay_rate"] / alpha, 1.0, delta=1e-3)
            self.assertLess(r["residual"], 1e-6)

    def test_linear_wavenumber_reads_the_error_as_reflection(self):
        # the same array analysed with the linear k and no decay: kr is wrong by more than the
        # 1 % that fitting k removes
        x, z, k_lin, _, _ = self.amplitudes(0.0)
        r = waves.separate_array(x, z, k_lin, fit_k=False)
        self.assertGreater(r["kr"], 0.01)

    def test_noise_gives_the_stated_uncertainty(self):
        # with N gauges and complex noise of rms sigma per gauge (the fit's residual), kr scatters
        # by about sigma / (a sqrt(N)), the least-squares error of R; no bias
        errs = []
        for seed in range(40):
            x, z, k_lin, _, _ = self.amplitudes(0.04, noise=0.0005, seed=seed)
            errs.append(waves.separate_array(x, z, k_lin)["kr"] - 0.04)
        bound = 0.0005 * math.sqrt(2) / (0.015 * math.sqrt(len(x)))
        self.assertLess(np.sqrt(np.mean(np.square(errs))), 1.5 * bound)
        self.assertLess(abs(np.mean(errs)), 0.5 * bound)


class IncidentHistory(unittest.TestCase):
    """waves.incident_history on a synthetic gauge array: an incident wave whose amplitude grows
    by 20 % over the record and which loses 3 % per wavelength, with a 5 % reflection (which puts
    a +-5 % standing pattern on single gauges)."""

    def probes(self, noise=0.0, seed=0):
        period, depth = 1.028, 0.2
        k = waves.dispersion(period, depth)["k"] * 0.96
        alpha = -math.log(0.97) * k / (2 * math.pi)
        w = 2 * math.pi / period
        t = np.arange(0.0, 30 * period, 0.02)
        amp = 0.015 * (1 + 0.2 * t / t[-1])
        rng = np.random.default_rng(seed)
        pr, cols = {"t": t}, []
        for j, x in enumerate(np.arange(0.7, 1.3 + 1e-9, 0.05)):
            name = f"eta_{j}"
            pr[name] = (amp * np.exp(-alpha * (x - 1.0)) * np.cos(k * x - w * t)
                        + 0.05 * 0.015 * np.cos(k * x + w * t + 0.4)
                        + noise * rng.standard_normal(t.size))
            cols.append((x, name))
        return pr, cols, period, complex(k, alpha), lambda tm: 2 * 0.015 * (1 + 0.2 * tm / t[-1])

    def test_follows_the_incident_height(self):
        pr, cols, period, k, height = self.probes()
        tm, h = waves.incident_history(pr, cols, period, k)
        self.assertEqual(len(tm), 29)  # whole periods only
        np.testing.assert_allclose(h, height(tm), rtol=2e-3)
        # a single gauge reads the standing pattern of the reflection
        _, h1 = waves.height_history(pr["t"], pr["eta_0"], period)
        self.assertGreater(np.max(np.abs(h1 / height(tm) - 1)), 0.02)

    def test_trend_and_its_error(self):
        slopes, errs = [], []
        for seed in range(100):
            pr, cols, period, k, height = self.probes(noise=0.003, seed=seed)
            tm, h = waves.incident_history(pr, cols, period, k)
            slope, se = waves.linear_trend(tm, h)
            slopes.append(slope)
            errs.append(se)
        true = 2 * 0.015 * 0.2 / pr["t"][-1]
        self.assertAlmostEqual(np.mean(slopes) / true, 1.0, delta=0.05)
        # the stated standard error is the slopes' actual scatter
        self.assertAlmostEqual(np.std(slopes) / np.mean(errs), 1.0, delta=0.25)


class PressureNoise(unittest.TestCase):
    """waves.pressure_residuals: a smooth wave field leaves (almost) nothing; added noise is
    recovered at its RMS."""

    def field(self, seed):
        rng = np.random.default_rng(seed)
        x, z = np.meshgrid(np.arange(0.0, 3.0, 0.01), np.arange(-0.15, 0.0, 0.01))
        x = x.ravel() + 0.002 * rng.standard_normal(x.size)  # particles off the lattice
        z = z.ravel() + 0.002 * rng.standard_normal(z.size)
        k = 2 * math.pi / 1.5
        p = 1000 * 9.81 * (0.0 - z) + 150.0 * np.cos(k * x) * np.exp(k * z)
        return x, z, p, rng

    def test_smooth_wave_leaves_little(self):
        x, z, p, _ = self.field(1)
        r = waves.pressure_residuals(x, z, p, (1.0, 2.8), (-0.15, -0.03))
        self.assertGreater(r.size, 1000)
        # the quadratic misses the wave's cubic part: ~(k box)^3/48 of 150 Pa
        self.assertLess(np.sqrt(np.mean(r ** 2)), 0.5)

    def test_noise_is_recovered(self):
        x, z, p, rng = self.field(2)
        p = p + 20.0 * rng.standard_normal(p.size)
        r = waves.pressure_residuals(x, z, p, (1.0, 2.8), (-0.15, -0.03))
        # six coefficients per box of ~120 particles take ~5 % of the variance; the RMS of 2151
        # samples scatters by ~1.5 %
        self.assertAlmostEqual(np.sqrt(np.mean(r ** 2)) / 20.0, 0.975, delta=0.05)


class SecondHarmonics(unittest.TestCase):
    """waves.harmonics and separate_second_harmonic on a synthetic second-order wave train: a
    first harmonic, its bound second harmonic (wavenumber 2k) and a free one (k2), gauges every
    0.05 m over 2.2 m, and the closed forms against second_order.hpp's values."""

    def records(self, bound, free, phase, noise=0.0, seed=3):
        period, depth = 1.5804, 0.2
        w = 2 * math.pi / period
        k = waves.dispersion(period, depth)["k"]
        k2 = waves.dispersion(period / 2, depth)["k"]
        t = np.arange(10.0, 10.0 + 4 * period, 0.02)
        xs = np.arange(0.4, 2.6001, 0.05)
        rng = np.random.default_rng(seed)
        z = []
        for x in xs:
            eta = (0.015 * np.cos(k * x - w * t) + bound * np.cos(2 * k * x - 2 * w * t)
                   + free * np.cos(k2 * x - 2 * w * t + phase)
                   + 0.0004 * np.cos(3 * k * x - 3 * w * t) + 0.001
                   + noise * rng.standard_normal(t.size))
            z.append(waves.harmonics(t, eta, w))
        return xs, np.array(z), k, k2

    def test_bound_and_free_are_separated(self):
        for bound, free, phase in [(0.003, 0.002, math.pi), (0.003, 0.0, 0.0),
                                   (0.002, 0.0015, 1.0)]:
            xs, z, k, k2 = self.records(bound, free, phase)
            self.assertAlmostEqual(abs(z[0, 0]), 0.015, delta=1e-9)
            b, f, rms = waves.separate_second_harmonic(xs, z[:, 1], 2 * k, k2)
            self.assertAlmostEqual(abs(b), bound, delta=1e-9)
            self.assertAlmostEqual(abs(f), free, delta=1e-9)
            self.assertLess(rms, 1e-9)
            if free > 0:
                self.assertAlmostEqual(float(np.angle(f / b)), math.atan2(math.sin(phase),
                                                                          math.cos(phase)),
                                       delta=1e-6)
            if phase == math.pi:
                # antiphase at x = 0 (a first-order piston's free wave): over the 2.6 m half beat
                # (pi / (k2 - 2k)) the two come into phase at the last gauge
                self.assertAlmostEqual(np.max(np.abs(z[:, 1])), bound + free, delta=1e-5)
                self.assertAlmostEqual(math.pi / (k2 - 2 * k), 2.6, delta=0.01)

    def test_gauge_noise_leaves_a_small_error(self):
        # 0.5 mm of white noise per sample: over 316 samples a gauge's second-harmonic estimate
        # scatters by about 0.5 sqrt(2/316) = 0.04 mm, and the two-wave fit over 45 gauges
        # brings that to under 0.01 mm for each part
        xs, z, k, k2 = self.records(0.003, 0.0, 0.0, noise=0.0005)
        b, f, _ = waves.separate_second_harmonic(xs, z[:, 1], 2 * k, k2)
        self.assertAlmostEqual(abs(b), 0.003, delta=5e-5)
        self.assertLess(abs(f), 5e-5)

    def test_closed_forms_match_the_solver(self):
        # the values that tests/unit/test_wavemakers.cpp pins for the C++ closed forms
        self.assertAlmostEqual(waves.madsen_amplitude(0.6, 0.03, 0.2), 1.468029e-3, delta=1e-9)
        self.assertAlmostEqual(waves.stokes_second_harmonic(5.0, 0.015, 0.2), 1.540751e-3,
                               delta=1e-9)
        self.assertAlmostEqual(waves.piston_transfer(1.0), 0.9817893073130344, delta=1e-14)


class Drift(unittest.TestCase):
    def test_stokes_drift_carries_the_waves_mass_transport(self):
        # int u_s dz over the depth = E / (rho c) = g a^2 / (2 c) (Stokes drift, linear theory)
        for period, depth, a in [(1.0, 0.5, 0.015), (2.2858, 0.3, 0.015), (0.6359, 0.3, 0.01)]:
            d = waves.dispersion(period, depth)
            z = np.linspace(-depth, 0.0, 20001)
            u = waves.stokes_drift(period, depth, a, z)
            flux = float(np.sum(0.5 * (u[1:] + u[:-1]) * np.diff(z)))
            self.assertAlmostEqual(flux / (9.81 * a * a / (2 * d["c"])), 1.0, delta=1e-6)
            self.assertGreater(u[-1], u[0])  # largest at the surface

    def test_current_wavenumber_is_dopplers(self):
        period, depth = 0.6359, 0.3
        d = waves.dispersion(period, depth)
        self.assertAlmostEqual(waves.current_wavenumber(period, depth, 0.0) / d["k"], 1.0, delta=1e-12)
        omega = 2 * math.pi / period
        for u in (-0.05, 0.02, 0.1):
            k = waves.current_wavenumber(period, depth, u)
            self.assertAlmostEqual(k * u + math.sqrt(9.81 * k * math.tanh(k * depth)), omega, delta=1e-9)
            # a following current lengthens the wave; a weak one by dk/k = -U/cg to first order
            self.assertEqual(k < d["k"], u > 0)
        k = waves.current_wavenumber(period, depth, 0.002)
        self.assertAlmostEqual((k / d["k"] - 1) / (-0.002 / d["cg"]), 1.0, delta=0.01)

    def test_drift_profile_bins_by_first_depth(self):
        rng = np.random.default_rng(3)
        n = 4000
        x0 = rng.uniform(0.0, 2.0, n)
        z0 = rng.uniform(-0.3, 0.0, n)
        dt = 5.0
        u = np.where(z0 > -0.1, 0.04, -0.01)  # a surface current over a return flow
        ids = np.arange(n) + 100
        order = rng.permutation(n)  # the second frame lists the particles in another order
        x1 = (x0 + u * dt)[order]
        drop = ids[order][:10]  # particles gone by the second frame are left out
        keep = ~np.isin(ids[order], drop)
        rows = waves.drift_profile(ids, x0, z0, ids[order][keep], x1[keep], dt, (0.5, 1.5),
                                   [-0.3, -0.2, -0.1, 0.0])
        self.assertEqual([r[:2] for r in rows], [(-0.3, -0.2), (-0.2, -0.1), (-0.1, 0.0)])
        for (lo, hi, mean, count), want in zip(rows, (-0.01, -0.01, 0.04)):
            self.assertAlmostEqual(mean, want, delta=1e-12)
            sel = (x0 >= 0.5) & (x0 < 1.5) & (z0 >= lo) & (z0 < hi) & ~np.isin(ids, drop)
            self.assertEqual(count, int(sel.sum()))


if __name__ == "__main__":
    unittest.main()
