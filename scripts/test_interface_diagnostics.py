#!/usr/bin/python3
"""Tests of scripts/interface_diagnostics.py on synthetic records (run by ctest -L unit)."""
import math
import os
import sys
import unittest

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import interface_diagnostics as diag  # noqa: E402


class Harmonic(unittest.TestCase):
    def test_recovers_amplitude_phase_and_mean(self):
        om = 2 * math.pi / 0.8
        t = np.arange(0.0, 3.2, 0.01)
        for amp, ph, mean in [(0.05, 0.3, 0.0), (12.0, -2.0, 1470.0), (1e-3, 3.0, -0.2)]:
            y = amp * np.cos(om * t - ph) + mean
            y[7] = np.nan  # a frame without a sample is skipped
            a, p, c = diag.harmonic(t, y, om)
            self.assertAlmostEqual(a / amp, 1.0, delta=1e-9)
            self.assertAlmostEqual(diag.wrap(p - ph), 0.0, delta=1e-9)
            self.assertAlmostEqual(c, mean, delta=1e-9 * max(1.0, abs(mean)))

    def test_phase_lag_sign(self):
        # y1 reaches its crest 0.25 rad after y2: wrap(phase1 - phase2) is y1's lag, +0.25 rad.
        om = 2 * math.pi
        t = np.arange(0.0, 4.0, 0.02)
        _, p1, _ = diag.harmonic(t, np.cos(om * t - 1.0), om)
        _, p2, _ = diag.harmonic(t, np.cos(om * t - 1.0 + 0.25), om)
        self.assertAlmostEqual(diag.wrap(p1 - p2), 0.25, delta=1e-9)


class EnergyBudget(unittest.TestCase):
    def test_lossless_exchange_balances(self):
        # The lower region's energy E = E0 sin^2(omega t) fed exactly by the power dE/dt.
        period, e0 = 0.8, 0.11
        om = 2 * math.pi / period
        t = np.arange(0.0, 4 * period + 1e-9, 0.001)
        e = e0 * np.sin(om * t) ** 2
        power = e0 * om * np.sin(2 * om * t)
        for p, de, loss in diag.energy_budget(t, power, e, period):
            self.assertAlmostEqual(loss, 0.0, delta=1e-5)
            self.assertAlmostEqual(p, de, delta=1e-5)

    def test_a_leak_shows_as_loss(self):
        # 0.04 W/m sent but not stored (the lower region's energy decays less than it gets).
        period = 0.8
        om = 2 * math.pi / period
        t = np.arange(0.0, 3 * period + 1e-9, 0.001)
        e = 0.1 * np.sin(om * t) ** 2 * np.exp(-0.05 * t)
        de_dt = np.gradient(e, t)
        budget = diag.energy_budget(t, de_dt + 0.04, e, period)
        self.assertEqual(len(budget), 3)
        for _, _, loss in budget:
            self.assertAlmostEqual(loss, 0.04, delta=1e-4)


if __name__ == "__main__":
    unittest.main()
