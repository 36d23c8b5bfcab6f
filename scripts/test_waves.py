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


if __name__ == "__main__":
    unittest.main()
